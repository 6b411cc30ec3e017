"""Compile the numba kernels of the live simulation into their on-disk cache (the Makefile's numba-cache
step runs this after it drops stale kernels), so that the first ``make demo`` after a change of the core does
not compile them inside the running suite, where the demo's nodes compete for the same two cores.

    python tools/warm_numba_cache.py
"""

from __future__ import annotations

import math
import time

from hooksim_core import case_study
from hooksim_core.onboard.live import LiveSimulation
from hooksim_core.waves.sea_state import EarthSeaState


def main() -> None:
    start = time.perf_counter()
    data = case_study.load_vessel_data(None)
    simulation = LiveSimulation(
        vessel=data.vessel,
        lift=case_study.lift(),
        sea=EarthSeaState(hs_m=2.0, tp_s=9.0, direction_from_rad=-math.radians(75.0)),
        ship_yaw_rad=0.0,
        response=data.linear_response(),
        output_period_s=0.5,
        model_kwargs=data.lever_kwargs(),
    )
    for _ in range(4):
        simulation.step()
    print(f"warm_numba_cache: the live simulation's kernels compiled in {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
