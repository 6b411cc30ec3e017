"""The linearised frequency response against closed forms."""

import dataclasses

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.model.dynamics import I_DDSWAY, I_ROLL_MOMENT, N_INPUTS, build_model
from hooksim_core.model.frequency_domain import coupled_response, linearise
from hooksim_core.model.linear import natural_modes


@pytest.fixture(scope="module")
def vessel():
    return case_study.vessel()


def test_roll_under_a_harmonic_moment_without_load_is_the_1dof_oscillator(vessel):
    model = build_model(vessel, case_study.lift().without_load())
    lin = linearise(model)
    omega = np.linspace(0.1, 1.5, 57)
    transfer = np.zeros((N_INPUTS, omega.size), dtype=complex)
    transfer[I_ROLL_MOMENT] = 1e7 * np.exp(0.3j)
    phi = coupled_response(lin, omega, transfer)[0]
    stiffness = model.lever_table_m[1, 0, 0] / model.params[17] * vessel.mass_kg * 9.80665
    expected = transfer[I_ROLL_MOMENT] / (
        stiffness - omega**2 * vessel.roll_inertia_kgm2 - 1j * omega * vessel.roll_damping_linear_nms
    )
    assert phi == pytest.approx(expected, rel=1e-6)


def test_resonances_with_the_load_sit_at_the_natural_frequencies(vessel):
    # Light tugger damping: at 30 % of critical the upper (mostly pendulum) peak is washed out of the roll.
    lift = dataclasses.replace(case_study.lift(), tugger_damping_ratio=0.02)
    model = build_model(vessel, lift)
    lin = linearise(model)
    omega = np.linspace(0.2, 0.9, 1401)
    transfer = np.zeros((N_INPUTS, omega.size), dtype=complex)
    transfer[I_ROLL_MOMENT] = 1e7
    phi = np.abs(coupled_response(lin, omega, transfer)[0])
    peaks = omega[1:-1][(phi[1:-1] > phi[:-2]) & (phi[1:-1] > phi[2:])]
    modes = natural_modes(model).frequencies_rad_s
    # Two roll peaks (the beta mode is not excited by a roll moment); damping shifts them a little.
    assert len(peaks) == 2
    assert peaks == pytest.approx([modes[0], modes[2]], abs=0.01)


def test_sway_acceleration_swings_the_load_like_a_pendulum(vessel):
    # Ship roll held by a huge inertia: alpha responds to the tip's sway acceleration as a damped pendulum.
    heavy = type(vessel)(**{**vessel.__dict__, "roll_inertia_kgm2": vessel.roll_inertia_kgm2 * 1e9})
    lift = case_study.lift()
    lin = linearise(build_model(heavy, lift))
    omega = np.array([0.3, 0.5, 0.7])
    transfer = np.zeros((N_INPUTS, omega.size), dtype=complex)
    transfer[I_DDSWAY] = 1.0
    alpha = coupled_response(lin, omega, transfer)[1]
    w0 = lift.pendulum_frequency_rad_s
    zeta = lift.tugger_damping_ratio
    # l alpha'' + 2 zeta w0 l alpha' + g alpha = -a_sway  ->  alpha = -(1/l) / (w0^2 - w^2 - 2i zeta w0 w)
    expected = -(1 / lift.rope_length_m) / (w0**2 - omega**2 - 2j * zeta * w0 * omega)
    assert alpha == pytest.approx(expected, rel=2e-3)
