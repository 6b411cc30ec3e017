"""The compiled integrator: Eq. 10 limit, energy conservation, solve_ivp, statics, batches, divergence."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hooksim_core import case_study
from hooksim_core.errors import DivergenceError
from hooksim_core.model.description import GRAVITY_M_S2
from hooksim_core.model.dynamics import (
    I_DDHEAVE,
    I_DDPITCH,
    I_DDYAW,
    I_PITCH,
    I_ROLL_MOMENT,
    I_YAW,
    N_INPUTS,
    P_HEEL_STEP,
    STATUS_OK,
    STATUS_SWING_LIMIT,
    BatchState,
    accelerations_py,
    build_model,
    integrate,
    outputs_py,
    without_damping,
)
from hooksim_core.model.linear import static_equilibrium


@pytest.fixture(scope="module")
def vessel():
    return case_study.vessel()


@pytest.fixture(scope="module")
def lift():
    return case_study.lift()


def regular_inputs(t: np.ndarray) -> np.ndarray:
    """A consistent set of harmonic inputs (positions, rates, accelerations), shape (len(t), N_INPUTS)."""
    amplitude = np.array([0.3, 0.5, 0.6, 0.01, 0.005])  # surge, sway, heave [m], pitch, yaw [rad]
    omega = np.array([0.5, 0.55, 0.6, 0.65, 0.45])
    phase = np.array([0.1, 0.7, 1.3, 2.1, 2.9])
    arg = np.outer(t, omega) + phase
    u = np.zeros((len(t), N_INPUTS))
    u[:, 0:5] = amplitude * np.sin(arg)
    u[:, 5:10] = amplitude * omega * np.cos(arg)
    u[:, 10:15] = -amplitude * omega**2 * np.sin(arg)
    u[:, I_ROLL_MOMENT] = 3e7 * np.sin(0.45 * t + 0.4)
    return u


def test_no_load_first_row_is_the_e4rolls_roll_equation(vessel, lift):
    """Eq. 10 (E4-ROLLS) transcribed independently, with I_xz, against the kernel with m = 0."""
    i_xz = 2.0e8
    vessel = type(vessel)(**{**vessel.__dict__, "product_inertia_xz_kgm2": i_xz})
    model = build_model(vessel, lift.without_load())
    rng = np.random.default_rng(1)
    i_xx, m_s = vessel.roll_inertia_kgm2, vessel.mass_kg
    slope = model.lever_table_m[1, 0, 0] / model.params[P_HEEL_STEP]  # linear inside the first cell
    for _ in range(20):
        phi, dphi = rng.uniform(-0.0015, 0.0015), rng.uniform(-0.1, 0.1)
        u = rng.normal(size=N_INPUTS) * 0.01
        u[I_ROLL_MOMENT] = rng.normal() * 1e7
        u[16:] = 0.0  # calm-water lever table
        theta, psi, dd_theta, dd_psi = u[I_PITCH], u[I_YAW], u[I_DDPITCH], u[I_DDYAW]
        n_d = -vessel.roll_damping_linear_nms * dphi - vessel.roll_damping_quadratic_nms2 * dphi * abs(dphi)
        numerator = (
            u[I_ROLL_MOMENT]
            + n_d
            - m_s * (GRAVITY_M_S2 + u[I_DDHEAVE]) * slope * phi
            + i_xz * ((dd_psi + psi * dphi**2) * math.cos(phi) - (dd_theta + theta * dphi**2) * math.sin(phi))
        )
        expected = numerator / (i_xx - i_xz * (psi * math.sin(phi) + theta * math.cos(phi)))
        got = accelerations_py(model, np.array([phi, 0, 0, dphi, 0, 0]), u)
        assert got[0] == pytest.approx(expected, rel=1e-12, abs=1e-15)
        assert got[1] == got[2] == 0.0


def energy(model, out: np.ndarray) -> np.ndarray:
    """Ship roll + load energy for x = 0: kinetic + load potential + integral of the righting moment."""
    vessel, lift = model.vessel, model.lift
    step = model.params[P_HEEL_STEP]
    table = model.lever_table_m[:, 0, 0]
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (table[1:] + table[:-1]) * step)])
    a = np.abs(out[:, 0])
    i = np.minimum((a / step).astype(int), len(table) - 2)
    h_a = table[i] + (table[i + 1] - table[i]) * (a - i * step) / step
    potential_ship = vessel.mass_kg * GRAVITY_M_S2 * (cumulative[i] + 0.5 * (table[i] + h_a) * (a - i * step))
    v = out[:, 9:12]
    return (
        0.5 * vessel.roll_inertia_kgm2 * out[:, 3] ** 2
        + 0.5 * lift.load_mass_kg * np.sum(v * v, axis=1)
        + lift.load_mass_kg * GRAVITY_M_S2 * out[:, 8]
        + potential_ship
    )


def test_energy_is_conserved_without_damping_and_excitation(vessel, lift):
    model = without_damping(build_model(vessel, lift))
    dt, duration = 0.05, 1000.0
    n = int(duration / dt)
    state = BatchState.start([math.radians(8.0), math.radians(15.0), math.radians(10.0), 0.0, 0.05, -0.02])
    out = integrate(model, np.zeros((2 * n + 1, N_INPUTS, 1)), dt, state)[0]
    state.raise_if_diverged()
    e = energy(model, out)
    swing = e.max() - e.min()
    scale = lift.load_mass_kg * GRAVITY_M_S2 * lift.rope_length_m  # energy of the pendulum's scale
    drift = swing / scale
    print(f"relative energy drift over {duration:.0f} s at dt = {dt} s: {drift:.2e}")
    assert drift < 1e-6


def test_integrator_agrees_with_solve_ivp(vessel, lift):
    model = build_model(vessel, lift)
    dt, duration = 0.1, 200.0
    n = int(round(duration / dt))
    y0 = np.array([math.radians(3.0), math.radians(-5.0), math.radians(4.0), 0.01, 0.0, 0.02])
    t_half = np.arange(2 * n + 1) * dt / 2
    state = BatchState.start(y0)
    out = integrate(model, regular_inputs(t_half)[:, :, None], dt, state)[0]
    state.raise_if_diverged()

    def rhs(t, y):
        return np.concatenate([y[3:], accelerations_py(model, y, regular_inputs(np.array([t]))[0])])

    t_nodes = np.arange(n + 1) * dt
    reference = solve_ivp(rhs, (0.0, duration), y0, method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t_nodes)
    assert reference.success
    ours = np.vstack([out[:, :6], state.y])
    error = np.abs(ours - reference.y.T).max(axis=0)
    print("max |state error| per channel:", error)
    # Bound for RK4 at dt = 0.1 s on 200 s of this forcing (the error scales with dt^4).
    assert error[:3].max() < 5e-7  # angles [rad]
    assert error[3:].max() < 5e-7  # rates [rad/s]


def test_static_rope_force_and_foundation_moment(vessel, lift):
    model = build_model(vessel, lift)
    y_st = static_equilibrium(model)
    row = outputs_py(model, np.concatenate([y_st, np.zeros(3)]))
    m, g = lift.load_mass_kg, GRAVITY_M_S2
    assert row[24] == pytest.approx(m * g, rel=1e-9)  # rope tension
    assert np.linalg.norm(row[18:21]) == pytest.approx(m * g, rel=1e-9)
    phi = y_st[0]
    dx, dy, dz = lift.crane_tip_ship_m - lift.crane_foundation_ship_m
    # Hand calculation: the weight m g hangs plumb from the tip; in the ship frame at heel phi it is
    # (0, -m g sin(phi), -m g cos(phi)); its moment about the foundation is (r_tip - r_found) x F.
    expected = (
        m * g * np.array([-dy * math.cos(phi) + dz * math.sin(phi), dx * math.cos(phi), -dx * math.sin(phi)])
    )
    assert row[21:24] == pytest.approx(expected, rel=1e-9, abs=1e-3)
    upright_bending = m * g * math.hypot(dx, dy)
    assert upright_bending == pytest.approx(12.30e6, rel=1e-3)  # 85 t at a lever of 14.75 m


def test_batch_equals_single_and_threads_do_not_matter(vessel, lift):
    model = build_model(vessel, lift)
    dt, n = 0.1, 2000
    t_half = np.arange(2 * n + 1) * dt / 2
    base = regular_inputs(t_half)
    scales = np.array([0.5, 1.0, 1.5, 2.0])
    inputs = base[:, :, None] * scales
    y0 = np.zeros((4, 6))
    runs = {}
    for threads in (1, 2):
        state = BatchState.start(y0)
        runs[threads] = integrate(model, inputs, dt, state, accumulate=True, threads=threads), state
    assert np.array_equal(runs[1][0], runs[2][0])
    assert np.array_equal(runs[1][1].stats, runs[2][1].stats)
    single_state = BatchState.start(y0[2])
    single = integrate(model, inputs[:, :, 2:3], dt, single_state)
    assert np.array_equal(single[0], runs[2][0][2])


def test_chunks_equal_one_long_run(vessel, lift):
    model = build_model(vessel, lift)
    dt, n = 0.1, 1000
    u = regular_inputs(np.arange(2 * n + 1) * dt / 2)[:, :, None]
    whole_state = BatchState.start(np.zeros(6))
    whole = integrate(model, u, dt, whole_state, accumulate=True)
    chunk_state = BatchState.start(np.zeros(6))
    first = integrate(model, u[: n + 1], dt, chunk_state, accumulate=True)
    second = integrate(model, u[n:], dt, chunk_state, accumulate=True)
    assert np.array_equal(np.concatenate([first, second], axis=1), whole)
    assert np.array_equal(chunk_state.y, whole_state.y)
    assert np.array_equal(chunk_state.stats, whole_state.stats)
    assert chunk_state.time_s == pytest.approx(n * dt)


def test_stats_match_the_recorded_series(vessel, lift):
    model = build_model(vessel, lift)
    dt, n = 0.1, 3000
    u = regular_inputs(np.arange(2 * n + 1) * dt / 2)[:, :, None]
    state = BatchState.start(np.zeros(6))
    out = integrate(model, u, dt, state, accumulate=True)[0]
    s = state.stats[0]
    assert s[18] == n
    assert s[3:6] == pytest.approx(np.sum(out[:, 15:18] ** 2, axis=0), rel=1e-12)
    assert s[6:9] == pytest.approx(np.sum(out[:, 9:12], axis=0), rel=1e-9, abs=1e-9)
    assert s[12] == np.abs(out[:, 0]).max()
    assert s[16] == pytest.approx(np.hypot(out[:, 21], out[:, 22]).max(), rel=1e-15)


def test_divergence_is_reported_per_realisation(vessel, lift):
    model = without_damping(build_model(vessel, lift))
    dt, n = 0.1, 600
    u = np.zeros((2 * n + 1, N_INPUTS, 2))
    # Realisation 1: undamped sway at the pendulum frequency throws the load beyond 75 degrees.
    t = np.arange(2 * n + 1) * dt / 2
    w = lift.pendulum_frequency_rad_s
    u[:, 11, 1] = 3.0 * np.sin(w * t)  # sway acceleration [m/s^2]
    u[:, 6, 1] = -3.0 / w * np.cos(w * t)
    state = BatchState.start(np.zeros((2, 6)))
    out = integrate(model, u, dt, state)
    assert state.status[0] == STATUS_OK and np.isfinite(out[0]).all()
    assert state.status[1] == STATUS_SWING_LIMIT
    assert 0.0 < state.failed_at_s[1] < n * dt
    assert np.isnan(out[1, -1]).all()
    with pytest.raises(DivergenceError, match=r"realisation 1: the load swing exceeded"):
        state.raise_if_diverged()


def test_input_scale_equals_scaled_inputs_except_the_crest(vessel, lift):
    model = build_model(vessel, lift)
    dt, n = 0.2, 500
    u = regular_inputs(np.arange(2 * n + 1) * dt / 2)
    u[:, 17] = 37.0  # a crest position: must not be scaled
    factors = np.array([0.5, 1.7])
    scaled = np.repeat(u[:, :, None], 2, axis=2) * factors
    scaled[:, 17, :] = 37.0
    direct_state = BatchState.start(np.zeros((2, 6)))
    direct = integrate(model, scaled, dt, direct_state, accumulate=True)
    scale_state = BatchState.start(np.zeros((2, 6)))
    via_scale = integrate(
        model, np.repeat(u[:, :, None], 2, axis=2), dt, scale_state, accumulate=True, input_scale=factors
    )
    assert np.allclose(via_scale, direct, rtol=1e-12, atol=1e-12)
    assert np.allclose(scale_state.stats, direct_state.stats, rtol=1e-12)
