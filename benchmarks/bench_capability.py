"""The paper's workload (issue 7): both capability diagrams, 2 criteria x 3 Tp x 36 headings x 5 seeds x
10,000 s, limiting Hs to 1 cm, inputs synthesised inside the timing.  Prints simulated time, simulations
and wall time as JSON, and the ratio against the paper's figure (over a year in under 15 min).

Run: .venv/bin/python benchmarks/bench_capability.py [--headings-step-deg 10] [--seeds 5]
"""

from __future__ import annotations

import argparse
import json
import time
import warnings

import numpy as np

from hooksim_core import case_study
from hooksim_core.analyses.capability_search import Criterion
from hooksim_core.analyses.studies import capability
from hooksim_core.case_study import load_vessel_data

PAPER_WALL_S = 15 * 60.0
PAPER_SIMULATED_S = 365.25 * 86400.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--headings-step-deg", type=float, default=10.0)
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--duration", type=float, default=10_000.0)
    args = parser.parse_args()
    warnings.simplefilter("ignore")  # the frequency-range note of the Tp = 7 s sea states
    data = load_vessel_data(None)
    model = data.model(case_study.lift())  # the lever table in waves: cached, as in use
    response = data.linear_response()
    capability(model, response, [9.5], [1.5], [Criterion("relative", 0.2)], 1, 200.0)
    start = time.perf_counter()
    result = capability(
        model,
        response,
        [7.0, 9.5, 12.0],
        np.radians(np.arange(0.0, 360.0, args.headings_step_deg)),
        [Criterion("relative", 0.2), Criterion("absolute", 0.2)],
        n_seeds=args.seeds,
        duration_s=args.duration,
    )
    wall = time.perf_counter() - start
    print(
        json.dumps(
            {
                "cells": int(result.evaluations.size),
                "simulations": result.simulations,
                "evaluations_per_cell_mean": float(result.evaluations.mean()),
                "simulated_s": result.simulated_s,
                "simulated_years": result.simulated_s / PAPER_SIMULATED_S,
                "wall_s": wall,
                "real_time_factor": result.simulated_s / wall,
                "speedup_vs_paper_wall": PAPER_WALL_S / wall,
                "speedup_vs_paper_per_simulated_second": (result.simulated_s / wall)
                / (PAPER_SIMULATED_S / PAPER_WALL_S),
                "stiff_spring_comparison": "benchmarks/bench_method.py",
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
