"""Summaries and the DAF from the integrator's statistics: calm water gives the static values."""

import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.analyses.results import (
    dynamic_amplification_factor,
    pooled_summary,
    realisation_summary,
    static_bending_moment_upright_nm,
)
from hooksim_core.model.dynamics import N_INPUTS, BatchState, build_model, integrate
from hooksim_core.model.linear import static_equilibrium


def test_calm_water_at_equilibrium_gives_the_static_values():
    vessel, lift = case_study.vessel(), case_study.lift()
    model = build_model(vessel, lift)
    y0 = np.zeros(6)
    y0[:3] = static_equilibrium(model)
    state = BatchState.start(np.vstack([y0, y0]))
    integrate(model, np.zeros((2 * 500 + 1, N_INPUTS, 2)), 0.2, state, record=False, accumulate=True)
    summary = realisation_summary(state.stats[0])
    assert summary["rms_velocity_relative_m_s"] == pytest.approx(0.0, abs=1e-9)
    assert summary["rms_velocity_absolute_m_s"] == pytest.approx(0.0, abs=1e-9)
    assert summary["max_rope_tension_n"] == pytest.approx(lift.load_mass_kg * 9.80665, rel=1e-9)
    assert summary["max_roll_deg"] == pytest.approx(abs(math.degrees(y0[0])), rel=1e-6)
    # Heeled by the off-centre load by 0.08 deg, the DAF is 1 to within that heel's effect.
    assert dynamic_amplification_factor(state.stats, lift) == pytest.approx(1.0, abs=3e-3)
    assert pooled_summary(state.stats)["max_bending_moment_nm"] == summary["max_bending_moment_nm"]
    assert static_bending_moment_upright_nm(lift) == pytest.approx(85e3 * 9.80665 * math.hypot(11.55, 9.18))
