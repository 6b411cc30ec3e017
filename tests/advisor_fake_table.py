"""A stand-in for the analyses' capability-table function, for the advisor's background computation test:
takes about a second, reports progress, returns a flat table (2.5 m everywhere) for the lift it was given."""

from __future__ import annotations

import time

import numpy as np

from hooksim_core.analyses.capability_table import CapabilityTable
from hooksim_core.model.description import LiftConfig


def capability_table(model, response, progress=None) -> CapabilityTable:
    for i in range(5):
        if progress is not None:
            progress(i / 5)
        time.sleep(0.2)
    return CapabilityTable(
        criteria=(("relative", 0.2), ("absolute", 0.2)),
        peak_period_s=np.array([4.0, 16.0]),
        encounter_angle_rad=np.radians([0.0, 90.0, 180.0, 270.0]),
        limiting_hs_m=np.full((2, 2, 4), 2.5),
        vessel=model.vessel.name,
        lift=model.lift.name,
        lift_config=LiftConfig.of(model.lift),
        provenance={"made_by": "tests/advisor_fake_table.py"},
    )
