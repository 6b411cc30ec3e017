"""The method's claim, quantified (issue 7): minimal coordinates against the approach the paper argues
against, ship and load as free bodies joined by a stiff rope spring.

Both models get the same prescribed ship motions and roll moment (one synthesised beam-sea realisation of
the case study) and are integrated with the same fixed-step RK4.  For each, the largest step whose
load-velocity RMS (earth frame) is within 0.5 % of the model's own converged value is found
by halving; the wall time at that step is the cost of that accuracy.  The free-body model is in numba too
(a fair fight: same compiler, same integrator, one realisation), with a steel wire rope of axial stiffness
EA / l (EA = 1e9 N) and 2 % of critical axial damping; its tugger damping acts on the load's velocity across
the rope relative to the tip, as the minimal model's does on the pendulum angles.

Run: .venv/bin/python benchmarks/bench_method.py [--duration 1800]
"""

from __future__ import annotations

import argparse
import json
import math
import time
import warnings

import numpy as np
from numba import njit

from hooksim_core import case_study
from hooksim_core.analyses.capability_search import velocity_rms
from hooksim_core.analyses.studies import ANALYSIS_GAMMA, ANALYSIS_SPREADING_EXPONENT
from hooksim_core.model.description import GRAVITY_M_S2
from hooksim_core.model.dynamics import BatchState, build_model, integrate
from hooksim_core.model.linear import static_equilibrium
from hooksim_core.waves.seaway import SeaState, TimeGrid
from hooksim_core.waves.synthesis import BatchSynthesis

ROPE_EA_N = 1.0e9
AXIAL_DAMPING_RATIO = 0.02
TOLERANCE = 0.005


@njit(cache=True)
def _free_body_rates(s, u, p, table, heel_step):
    """s = (phi, phi', r_M (3), v_M (3)) in the earth frame; u one input sample; returns ds/dt."""
    xst, yst, zst, rope, m, ixx, ms, dl, dq, k, c_axial, c_tug, g = p
    phi, dphi = s[0], s[1]
    pitch, yaw, dpitch, dyaw = u[3], u[4], u[8], u[9]
    c, sn = math.cos(phi), math.sin(phi)
    # Tip: r_ES + (I + W) Rx r_ST, W = skew(0, pitch, yaw); its velocity to first order in pitch and yaw.
    t0, t1, t2 = xst, c * yst - sn * zst, sn * yst + c * zst
    dt0, dt1, dt2 = 0.0, -dphi * t2, dphi * t1
    w0, w1, w2 = pitch * t2 - yaw * t1, yaw * t0, -pitch * t0
    dw0, dw1, dw2 = dpitch * t2 - dyaw * t1, dyaw * t0, -dpitch * t0
    wd0, wd1, wd2 = pitch * dt2 - yaw * dt1, yaw * dt0, -pitch * dt0
    tip = (u[0] + t0 + w0, u[1] + t1 + w1, u[2] + t2 + w2)
    vtip = (u[5] + dt0 + dw0 + wd0, u[6] + dt1 + dw1 + wd1, u[7] + dt2 + dw2 + wd2)
    d0, d1, d2 = s[2] - tip[0], s[3] - tip[1], s[4] - tip[2]
    v0, v1, v2 = s[5] - vtip[0], s[6] - vtip[1], s[7] - vtip[2]
    length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    e0, e1, e2 = d0 / length, d1 / length, d2 / length
    along = v0 * e0 + v1 * e1 + v2 * e2
    tension = k * (length - rope) + c_axial * along
    if tension < 0.0:
        tension = 0.0  # a rope does not push
    f0, f1, f2 = -tension * e0, -tension * e1, -tension * e2
    # Tugger lines: across the rope, relative to the ship (its rotation (phi', pitch', yaw') included).
    r0 = v0 - (dpitch * d2 - dyaw * d1) - along * e0
    r1 = v1 - (dyaw * d0 - dphi * d2) - along * e1
    r2 = v2 - (dphi * d1 - dpitch * d0) - along * e2
    f0 -= c_tug * r0
    f1 -= c_tug * r1
    f2 -= c_tug * r2
    # Righting lever: the calm-water table, linear in heel, odd.
    a = abs(phi) / heel_step
    i = min(int(a), table.shape[0] - 2)
    h = table[i] + (table[i + 1] - table[i]) * (a - i)
    h = h if phi >= 0.0 else -h
    # Roll of the ship alone about the earth xi axis: the rope pulls the tip with -f (reaction).
    arm1, arm2 = tip[1] - u[1], tip[2] - u[2]
    moment = arm1 * (-f2) - arm2 * (-f1)
    ddphi = (u[15] - dl * dphi - dq * dphi * abs(dphi) - ms * (g + u[12]) * h + moment) / ixx
    out = np.empty(8)
    out[0], out[1] = dphi, ddphi
    out[2], out[3], out[4] = s[5], s[6], s[7]
    out[5], out[6], out[7] = f0 / m, f1 / m, (f2 - m * g) / m
    return out


@njit(cache=True)
def _free_body_run(s, inputs, sub, dt, p, table, heel_step):
    """RK4 with ``sub`` steps per input step; inputs (2 n + 1, N_INPUTS) at dt_in / 2 where dt_in = sub * dt,
    linearly interpolated between samples.  Returns the earth-frame load velocity's running sums (3), sums
    of squares (3) and the count."""
    acc = np.zeros(7)
    n = (inputs.shape[0] - 1) // 2
    for j in range(n):
        for q in range(sub):
            frac0 = q / sub
            u0 = inputs[2 * j] + (inputs[2 * j + 2] - inputs[2 * j]) * frac0
            um = inputs[2 * j] + (inputs[2 * j + 2] - inputs[2 * j]) * (frac0 + 0.5 / sub)
            u1 = inputs[2 * j] + (inputs[2 * j + 2] - inputs[2 * j]) * (frac0 + 1.0 / sub)
            if sub == 1:
                um = inputs[2 * j + 1]
            k1 = _free_body_rates(s, u0, p, table, heel_step)
            k2 = _free_body_rates(s + 0.5 * dt * k1, um, p, table, heel_step)
            k3 = _free_body_rates(s + 0.5 * dt * k2, um, p, table, heel_step)
            k4 = _free_body_rates(s + dt * k3, u1, p, table, heel_step)
            s = s + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        for c in range(3):
            v = s[5 + c]
            acc[c] += v
            acc[3 + c] += v * v
        acc[6] += 1.0
    return acc


def minimal_rms(model, inputs: np.ndarray, dt: float) -> tuple[float, float]:
    state = BatchState.start(np.concatenate([static_equilibrium(model), np.zeros(3)]))
    start = time.perf_counter()
    integrate(model, inputs[:, :, None], dt, state, record=False, accumulate=True)
    wall = time.perf_counter() - start
    return float(velocity_rms(state.stats[0], "absolute")), wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=1800.0, help="simulated time [s]")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    vessel, lift = case_study.vessel(), case_study.lift()
    model = build_model(vessel, lift)
    response = case_study.linear_response()
    sea = SeaState(2.0, 9.5, math.radians(90), ANALYSIS_SPREADING_EXPONENT, ANALYSIS_GAMMA)
    results = {"duration_s": args.duration, "tolerance": TOLERANCE}
    # Minimal coordinates: inputs on the stage grid of each step.
    rms = {}
    minimal_rms(model, np.zeros((5, 18)), 0.2)  # compile outside the timings
    for dt in (0.4, 0.2, 0.1, 0.05, 0.025):
        grid = TimeGrid.for_duration(args.duration, dt)
        inputs = BatchSynthesis(response, sea, vessel.length_pp_m, 0, grid).inputs([0])[0][:, :, 0]
        rms[dt] = minimal_rms(model, np.ascontiguousarray(inputs), dt)
    reference = rms[0.025][0]
    chosen = max(dt for dt in rms if abs(rms[dt][0] / reference - 1) <= TOLERANCE)
    results["minimal"] = {
        "rms_converged_m_s": reference,
        "step_s": chosen,
        "wall_s": minimal_rms(model, np.ascontiguousarray(
            BatchSynthesis(response, sea, vessel.length_pp_m, 0, TimeGrid.for_duration(args.duration, chosen))
            .inputs([0])[0][:, :, 0]), chosen)[1],
    }  # fmt: skip
    # Free bodies with a stiff rope: inputs at 0.2 s, interpolated within; the step must resolve the rope.
    grid = TimeGrid.for_duration(args.duration, 0.2)
    inputs = np.ascontiguousarray(
        BatchSynthesis(response, sea, vessel.length_pp_m, 0, grid).inputs([0])[0][:, :, 0]
    )
    k = ROPE_EA_N / lift.rope_length_m
    m = lift.load_mass_kg
    p = np.array([*lift.crane_tip_ship_m, lift.rope_length_m, m, vessel.roll_inertia_kgm2, vessel.mass_kg,
                  vessel.roll_damping_linear_nms, vessel.roll_damping_quadratic_nms2, k,
                  2 * AXIAL_DAMPING_RATIO * math.sqrt(k * m), 2 * lift.tugger_damping_ratio * m *
                  lift.pendulum_frequency_rad_s, GRAVITY_M_S2])  # fmt: skip
    table = model.lever_table_m[:, 0, 0].copy()
    heel_step = float(model.params[17])
    y_st = static_equilibrium(model)
    phi0 = y_st[0]
    tip = np.array(
        [0.0, math.cos(phi0) * p[1] - math.sin(phi0) * p[2], math.sin(phi0) * p[1] + math.cos(phi0) * p[2]]
    )
    s0 = np.zeros(8)
    s0[0] = phi0
    s0[2:5] = tip + np.array([p[0], 0.0, -lift.rope_length_m - m * GRAVITY_M_S2 / k])
    _free_body_run(s0.copy(), inputs[:5], 1, 0.2, p, table, heel_step)  # compile outside the timings
    free = {}
    for sub in (4, 8, 16, 32, 64):
        start = time.perf_counter()
        acc = _free_body_run(s0.copy(), inputs, sub, 0.2 / sub, p, table, heel_step)
        wall = time.perf_counter() - start
        count = acc[6]
        var = acc[3:6] / count - (acc[0:3] / count) ** 2
        free[0.2 / sub] = (float(math.sqrt(max(var.sum(), 0.0))), wall)
    ref_free = free[min(free)][0]
    ok = [dt for dt in free if abs(free[dt][0] / ref_free - 1) <= TOLERANCE and math.isfinite(free[dt][0])]
    step = max(ok) if ok else min(free)
    results["free_bodies_stiff_rope"] = {
        "rope_axial_frequency_rad_s": math.sqrt(k / m),
        "rms_converged_m_s": ref_free,
        "step_s": step,
        "wall_s": free[step][1],
        "rms_by_step": {f"{dt:g}": v[0] for dt, v in sorted(free.items())},
    }
    # The minimal kernel advances 16 SIMD lanes at once: alone, one realisation pays for all 16.
    results["speedup_minimal_vs_stiff_rope_one_realisation"] = free[step][1] / results["minimal"]["wall_s"]
    results["speedup_minimal_vs_stiff_rope_per_realisation_in_a_batch_of_16"] = (
        16 * free[step][1] / results["minimal"]["wall_s"]
    )
    results["models_agree_rms_relative"] = abs(ref_free / reference - 1)
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
