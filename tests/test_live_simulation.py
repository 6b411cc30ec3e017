"""The live simulation of the ROS simulator node (hooksim_core.onboard.live), without ROS."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.model.description import GRAVITY_M_S2
from hooksim_core.model.dynamics import BatchState, build_model, integrate
from hooksim_core.model.linear import static_equilibrium
from hooksim_core.onboard.live import (
    LiveSimulation,
    attitude_matrix,
    load_world,
    quaternion_zyx,
    ship_kinematics,
)
from hooksim_core.waves.sea_state import EarthSeaState

VESSEL, LIFT = case_study.vessel(), case_study.lift()
SEA = EarthSeaState(hs_m=2.0, tp_s=9.0, direction_from_rad=-math.radians(75.0))


@pytest.fixture(scope="module")
def response():
    from hooksim_core.waves.linear_response import closed_form_response

    return closed_form_response(VESSEL)


def live(response, **kwargs) -> LiveSimulation:
    args = {"vessel": VESSEL, "lift": LIFT, "sea": SEA, "ship_yaw_rad": 0.0, "seed": 3, "response": response}
    args.update(kwargs)
    return LiveSimulation(**args)


def test_chunks_equal_one_long_run(response) -> None:
    """One output period per chunk gives the numbers of one integrate() call over the whole time."""
    sim = live(response, output_period_s=0.2)
    samples = [sim.step() for _ in range(50)]
    assert sim.time_s == pytest.approx(10.0)
    model = build_model(VESSEL, LIFT)
    y = np.zeros(6)
    y[:3] = static_equilibrium(model)
    state = BatchState.start(y[None, :])
    times = np.arange(2 * 50 + 1) * 0.1
    fresh = live(response, output_period_s=0.2)
    outputs = integrate(model, fresh.inputs_at(times), 0.2, state, record=True, threads=1)
    np.testing.assert_allclose(np.array([s.outputs for s in samples]), outputs[0], rtol=1e-12, atol=1e-9)


def test_output_period_sets_the_step(response) -> None:
    assert (live(response, output_period_s=0.05).dt_s, live(response, output_period_s=0.05).n_steps) == (
        0.05,
        1,
    )
    sim = live(response, output_period_s=0.5)
    assert sim.n_steps == 3 and sim.dt_s == pytest.approx(0.5 / 3)


def test_sea_state_change_blends_without_a_jump(response) -> None:
    """Hs 1 -> 3 m: the load position changes per sample by no more than the motion itself does."""
    sim = live(
        response, sea=EarthSeaState(1.0, 8.0, -math.radians(75)), output_period_s=0.05, blend_time_s=30.0
    )
    before = np.array([load_world(sim.step())[0] for _ in range(1200)])
    sim.set_sea(EarthSeaState(3.0, 10.0, -math.radians(60)))
    during = np.array([load_world(sim.step())[0] for _ in range(600)])
    assert not sim.blending
    after = np.array([load_world(sim.step())[0] for _ in range(1200)])
    step = {
        k: np.max(np.linalg.norm(np.diff(v, axis=0), axis=1))
        for k, v in (("before", before), ("during", during), ("after", after))
    }
    assert step["during"] <= 1.05 * max(step["before"], step["after"])
    jump = np.linalg.norm(during[0] - before[-1])
    assert jump <= 1.05 * max(step["before"], step["after"])
    assert np.std(after[:, 1]) > 1.5 * np.std(before[:, 1])  # the bigger sea did arrive


def test_heading_change_turns_smoothly(response) -> None:
    sim = live(response, output_period_s=0.1, blend_time_s=20.0)
    sim.step()
    sim.set_sea(SEA, ship_yaw_rad=math.radians(90.0))
    yaws = [sim.step().ship_yaw_rad for _ in range(300)]
    assert yaws[0] == pytest.approx(0.0, abs=1e-9)
    assert yaws[-1] == pytest.approx(math.radians(90.0))
    assert np.max(np.abs(np.diff(yaws))) < math.radians(90.0) / 200 * 1.6 * 2


def test_calm_water_holds_the_static_equilibrium(response) -> None:
    sim = live(response, sea=EarthSeaState(0.0, 8.0, 0.0))
    sample = [sim.step() for _ in range(20)][-1]
    kin = ship_kinematics(sample)
    # The load hangs 1 m to port: the ship heels to port (phi < 0) and the accelerometer at the CG sees
    # gravity tilted: R^T (0, 0, g) = g (0, sin phi, cos phi) (REP-145: specific force, +g up at rest).
    phi = kin.roll_rad
    assert -0.01 < phi < 0.0
    np.testing.assert_allclose(
        kin.specific_force_body_m_s2, GRAVITY_M_S2 * np.array([0.0, math.sin(phi), math.cos(phi)]), atol=1e-9
    )
    np.testing.assert_allclose(kin.angular_velocity_body_rad_s, 0.0, atol=1e-9)
    np.testing.assert_allclose(kin.position_world_m, 0.0, atol=1e-12)
    position, velocity = load_world(sample)
    np.testing.assert_allclose(velocity, 0.0, atol=1e-9)
    assert position[2] == pytest.approx(LIFT.crane_tip_ship_m[2] - LIFT.rope_length_m, abs=0.2)


def test_world_frame_is_the_earth_frame_turned_by_the_heading(response) -> None:
    east = live(response, sea=EarthSeaState(0.0, 8.0, 0.0), ship_yaw_rad=0.0).step()
    north = live(response, sea=EarthSeaState(0.0, 8.0, 0.0), ship_yaw_rad=math.pi / 2).step()
    pe, pn = load_world(east)[0], load_world(north)[0]
    # The crane is aft (x = -46 m): heading North puts the load south of the CG.
    assert pe[0] == pytest.approx(-46.0, abs=0.5) and pn[1] == pytest.approx(-46.0, abs=0.5)
    assert ship_kinematics(north).yaw_rad == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("angles", [(0.1, -0.05, 0.3), (0.0, 0.0, math.pi), (-0.2, 0.1, -2.0)])
def test_quaternion_matches_the_attitude_matrix(angles) -> None:
    x, y, z, w = quaternion_zyx(*angles)
    assert x * x + y * y + z * z + w * w == pytest.approx(1.0)
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    np.testing.assert_allclose(r, attitude_matrix(*angles), atol=1e-12)


def test_divergence_is_reported_and_the_state_reinitialised(response) -> None:
    sim = live(response, output_period_s=0.2, swing_limit_rad=1e-4)  # any swing "diverges"
    samples = [sim.step() for _ in range(30)]
    diverged = [s for s in samples if s.diverged]
    assert diverged and "swing" in diverged[0].diverged
    assert sim.divergences == len(diverged)
    assert all(np.isfinite(s.outputs).all() for s in samples)
    assert sim.time_s == pytest.approx(6.0)


def test_invalid_sea_states_are_refused(response) -> None:
    sim = live(response)
    with pytest.raises(InputError, match="steep"):
        sim.set_sea(EarthSeaState(10.0, 3.0, 0.0))
    with pytest.raises(InputError):
        sim.set_sea(EarthSeaState(-1.0, 8.0, 0.0))
    assert sim.sea == SEA and not sim.blending


def test_lookahead_synthesis_gives_the_same_run(response) -> None:
    """Inputs synthesised 25 chunks at a time: the same numbers as one chunk at a time, also across a
    sea-state change (which drops the buffer)."""
    runs = []
    for lookahead in (1, 25):
        sim = live(response, output_period_s=0.05, lookahead=lookahead, blend_time_s=5.0)
        samples = [sim.step() for _ in range(60)]
        sim.set_sea(EarthSeaState(2.5, 9.5, -1.0))
        samples += [sim.step() for _ in range(140)]
        runs.append(np.array([s.outputs for s in samples]))
    np.testing.assert_allclose(runs[1], runs[0], rtol=1e-12, atol=1e-12)


def test_ship_kinematics_matches_the_matrix_form(response) -> None:
    sim = live(response, output_period_s=0.1, ship_yaw_rad=0.7)
    sample = [sim.step() for _ in range(100)][-1]
    sample.yaw_rate_rad_s = 0.01
    kin = ship_kinematics(sample)
    u, o = sample.inputs, sample.outputs
    from hooksim_core.model.dynamics import (
        I_DDHEAVE,
        I_DDSURGE,
        I_DHEAVE,
        I_DSURGE,
        I_HEAVE,
        I_PITCH,
        I_SURGE,
        I_YAW,
    )
    from hooksim_core.onboard.live import rz

    r = attitude_matrix(o[0], u[I_PITCH], 0.7 + u[I_YAW])
    to_world = rz(0.7)
    velocity = to_world @ u[I_DSURGE : I_DHEAVE + 1]
    acceleration = to_world @ u[I_DDSURGE : I_DDHEAVE + 1]
    np.testing.assert_allclose(kin.position_world_m, to_world @ u[I_SURGE : I_HEAVE + 1], atol=1e-12)
    np.testing.assert_allclose(kin.velocity_body_m_s, r.T @ velocity, atol=1e-12)
    np.testing.assert_allclose(
        kin.specific_force_body_m_s2, r.T @ (acceleration + [0.0, 0.0, GRAVITY_M_S2]), atol=1e-12
    )
    x, y, z, w = kin.orientation_xyzw
    assert kin.yaw_rad == pytest.approx(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
    assert np.any(np.abs(kin.angular_velocity_body_rad_s) > 1e-4)  # the ship does move
