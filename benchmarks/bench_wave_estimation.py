"""Validation benchmark of the wave estimator (issue 16): the ship as a wave buoy on simulated motions.

For every case of a matrix (Hs x Tp x encounter angle x spreading s, with the case-study load hanging and
without), 20-minute MRU records come from the coupled simulation (``simulated_motions``: nonlinear roll and
load, linear heave and pitch) with the default sensor noise (``SensorNoise``: 5 cm heave, 0.01 deg roll and
pitch, constant roll/pitch biases), and the estimator is run on each with its default settings.  The seeds
of the records are ``--seed-base`` + k: the settings were tuned on seeds 1000+ (``--seed-base 1000``), the
reported figures use the default seeds 1 .. n, which the tuning never saw.

Bimodal seas: a wind sea (Hs 2 m, Tp 8 s, s 5) with a swell (Hs 1 or 2 m, Tp 14 s, s 25) from 60, 120 or
180 deg away, at six headings, the load hanging: the combined Hs and each system's direction where its
energy is at least a third of the total (the targets: 15 % median, 30 deg).

Reported (text, and JSON with --json): per group (unimodal beam to quartering; head and following seas
separately) the median and 90th percentile of |dHs|/Hs, |dTp|/Tp and |direction error|, the share of cases
refused or flagged, the coverage of the stated uncertainty (how often the truth lies within +-1 and +-2
sigma; the targets are about 68 % and 90-98 % for +-2 sigma), and the estimator's cost per window (CPU time
of one core, against the simulation of the same window measured in the same run).

Run: .venv/bin/python benchmarks/bench_wave_estimation.py [--quick] [--seeds 2] [--seed-base 1] [--json]
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import sys
import time
import warnings
from dataclasses import dataclass

import numpy as np

from hooksim_core.case_study import load_descriptions
from hooksim_core.onboard.motion_records import simulated_motions
from hooksim_core.onboard.wave_estimation import EstimatorSettings, WaveEstimate, estimate_sea_state
from hooksim_core.waves.headings import ship_yaw_for_encounter_angle, wrap_pi
from hooksim_core.waves.linear_response import FrequencyRangeWarning
from hooksim_core.waves.sea_state import EarthSeaState

WINDOW_S = 1200.0
FULL = {
    "hs_m": (1.0, 2.0, 3.0),
    "tp_s": (6.0, 8.0, 10.0, 12.0, 14.0),
    "mu_deg": tuple(range(0, 360, 30)),
    "spreading": (2.0, 5.0, 15.0),
}
QUICK = {"hs_m": (2.0,), "tp_s": (8.0, 12.0), "mu_deg": (0, 60, 90, 150, 180, 240), "spreading": (5.0,)}
BIMODAL = {
    "swell_hs_m": (1.0, 2.0),
    "swell_offset_deg": (60.0, 120.0, 180.0),
    "mu_deg": (0, 60, 90, 150, 180, 240),
}
BIMODAL_QUICK = {"swell_hs_m": (1.5,), "swell_offset_deg": (90.0, 180.0), "mu_deg": (60, 150)}


def sector(mu_deg: float) -> str:
    """Head (mu within 30 deg of 180), following (within 30 deg of 0) or beam to quartering."""
    off = abs(wrap_pi(math.radians(mu_deg)))  # 0 = following, pi = head
    if off < math.radians(30.0) - 1e-9:
        return "following"
    if off > math.radians(150.0) + 1e-9:
        return "head"
    return "beam-quartering"


@dataclass
class Case:
    group: str
    load: bool
    truth: EarthSeaState
    hs_m: float = math.nan
    tp_s: float = math.nan
    direction_error_deg: float = math.nan
    z_hs: float = math.nan
    z_tp: float = math.nan
    z_dir: float = math.nan
    quality: str = ""
    misfit: float = math.nan
    n_systems: int = 0
    cpu_s: float = math.nan


WIND_SEA_FROM = math.radians(
    -135.0
)  # ENU "from": waves from the South-West; the ship turns to meet them at mu


def _estimate(model, response, settings, record, case: Case) -> WaveEstimate:
    start = time.process_time()
    estimate = estimate_sea_state(record, model, response, settings)
    case.cpu_s = time.process_time() - start
    case.quality, case.misfit, case.n_systems = estimate.quality, estimate.misfit, len(estimate.systems)
    return estimate


def run(
    matrix: dict, n_seeds: int, seed_base: int, loads: tuple[bool, ...], settings: EstimatorSettings
) -> tuple[list[Case], float]:
    """The unimodal matrix: every (Hs, Tp, mu, s) with and without the load."""
    vessel_data, lift = load_descriptions(None, None)
    response = vessel_data.linear_response()
    cases: list[Case] = []
    sim_cpu = 0.0
    for load in loads:
        model = vessel_data.model(lift if load else lift.without_load())
        for hs, tp, mu_deg, s in itertools.product(*matrix.values()):
            truth = EarthSeaState(hs, tp, WIND_SEA_FROM, s, 3.3)
            yaw = ship_yaw_for_encounter_angle(WIND_SEA_FROM, math.radians(mu_deg))
            start = time.process_time()
            records = simulated_motions(
                model, response, truth, yaw, WINDOW_S, [seed_base + k for k in range(n_seeds)]
            )
            sim_cpu += time.process_time() - start
            for record in records:
                case = Case(sector(mu_deg), load, truth)
                estimate = _estimate(model, response, settings, record, case)
                if estimate.sea_state is not None and estimate.uncertainty is not None:
                    e, u = estimate.sea_state, estimate.uncertainty
                    case.hs_m, case.tp_s = e.hs_m, e.tp_s
                    error = math.degrees(wrap_pi(e.direction_from_rad - WIND_SEA_FROM))
                    case.direction_error_deg = error
                    case.z_hs = (e.hs_m - hs) / u.hs_m
                    case.z_tp = (e.tp_s - tp) / u.tp_s
                    case.z_dir = math.radians(error) / u.direction_rad
                cases.append(case)
    return cases, sim_cpu


def run_bimodal(matrix: dict, n_seeds: int, seed_base: int, settings: EstimatorSettings) -> dict:
    """Wind sea (Hs 2 m, Tp 8 s, s 5) and swell (Tp 14 s, s 25) from another direction, the load hanging:
    the combined Hs, and each system's direction where its energy is at least a third of the total."""
    vessel_data, lift = load_descriptions(None, None)
    response = vessel_data.linear_response()
    model = vessel_data.model(lift)
    hs_errors, direction_errors, two_found, n = [], [], 0, 0
    for swell_hs, offset_deg, mu_deg in itertools.product(*matrix.values()):
        wind = EarthSeaState(2.0, 8.0, WIND_SEA_FROM, 5.0, 3.3)
        swell = EarthSeaState(swell_hs, 14.0, wrap_pi(WIND_SEA_FROM + math.radians(offset_deg)), 25.0, 3.3)
        total = math.hypot(wind.hs_m, swell.hs_m)
        yaw = ship_yaw_for_encounter_angle(WIND_SEA_FROM, math.radians(mu_deg))
        seeds = [seed_base + k for k in range(n_seeds)]
        for record in simulated_motions(model, response, [wind, swell], yaw, WINDOW_S, seeds):
            n += 1
            estimate = _estimate(model, response, settings, record, Case("bimodal", True, wind))
            if estimate.sea_state is None:
                continue
            hs_errors.append(abs(estimate.sea_state.hs_m - total) / total)
            two_found += len(estimate.systems) == 2
            for truth in (wind, swell):
                if truth.hs_m**2 < total**2 / 3.0:
                    continue
                # the fitted system nearest in period stands for this one
                fitted = min(estimate.systems, key=lambda k: abs(math.log(k.tp_s / truth.tp_s)))
                error = wrap_pi(fitted.direction_from_rad - truth.direction_from_rad)
                direction_errors.append(abs(math.degrees(error)))
    return {
        "cases": n,
        "two_systems_found": two_found,
        "combined_hs_rel": _percentiles(hs_errors),
        "system_direction_deg": _percentiles(direction_errors),
    }


def _percentiles(values: list[float]) -> dict:
    if not values:
        return {"median": math.nan, "p90": math.nan}
    return {"median": float(np.median(values)), "p90": float(np.percentile(values, 90))}


def summary(cases: list[Case]) -> dict:
    done = [c for c in cases if math.isfinite(c.hs_m)]
    out: dict = {"cases": len(cases), "estimated": len(done)}
    out["not_ok"] = sum(c.quality != "ok" for c in cases)
    if not done:
        return out
    hs = np.array([abs(c.hs_m - c.truth.hs_m) / c.truth.hs_m for c in done])
    tp = np.array([abs(c.tp_s - c.truth.tp_s) / c.truth.tp_s for c in done])
    direction = np.array([abs(c.direction_error_deg) for c in done])
    for name, values in (("hs_rel", hs), ("tp_rel", tp), ("direction_deg", direction)):
        out[name] = {"median": float(np.median(values)), "p90": float(np.percentile(values, 90))}
    out["hs_bias_rel"] = float(np.median([(c.hs_m - c.truth.hs_m) / c.truth.hs_m for c in done]))
    out["misfit"] = {
        "median": float(np.median([c.misfit for c in done])),
        "p95": float(np.percentile([c.misfit for c in done], 95)),
    }
    out["two_systems_found"] = sum(c.n_systems == 2 for c in done)
    z = np.abs(np.array([[c.z_hs, c.z_tp, c.z_dir] for c in done]))
    for k, name in enumerate(("hs", "tp", "direction")):
        finite = z[np.isfinite(z[:, k]), k]
        out[f"coverage_{name}"] = {
            "1sigma": float(np.mean(finite <= 1.0)) if finite.size else math.nan,
            "2sigma": float(np.mean(finite <= 2.0)) if finite.size else math.nan,
            # the factor on sigma that would make +-2 sigma cover 95 % of these cases
            "inflation_for_95": float(np.percentile(finite, 95) / 2.0) if finite.size else math.nan,
        }
    return out


ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def main() -> None:
    if any(os.environ.get(name) != value for name, value in ONE_THREAD.items()):
        # One core, as the estimator runs on board beside the other nodes and as its cost target is stated;
        # it must be set before numpy starts OpenBLAS, whose idle threads spin (0.44 instead of 0.16 s).
        os.execve(sys.executable, [sys.executable, *sys.argv], {**os.environ, **ONE_THREAD})
    warnings.simplefilter("ignore", FrequencyRangeWarning)  # the 6 s seas reach past the database's 2 rad/s
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="a small matrix (a few minutes)")
    parser.add_argument("--seeds", type=int, default=2, help="records per case [-] (default 2)")
    parser.add_argument("--seed-base", type=int, default=1, help="first record seed [-] (default 1)")
    parser.add_argument("--no-load", action="store_true", help="only the ship without the load")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument(
        "--setting",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="an estimator setting other than its default (EstimatorSettings field, float), for tuning",
    )
    args = parser.parse_args()
    matrix = QUICK if args.quick else FULL
    loads = (False,) if args.no_load else (True, False)
    start = time.perf_counter()
    overrides = dict(item.split("=", 1) for item in args.setting)
    settings = EstimatorSettings(**{name: float(value) for name, value in overrides.items()})
    cases, sim_cpu = run(matrix, args.seeds, args.seed_base, loads, settings)
    result: dict = {
        "window_s": WINDOW_S,
        "seeds": args.seeds,
        "seed_base": args.seed_base,
        "settings": overrides,
    }
    for group in ("beam-quartering", "head", "following"):
        for load in loads:
            chosen = [c for c in cases if c.group == group and c.load == load]
            if chosen:
                result[f"{group} {'with' if load else 'without'} load"] = summary(chosen)
    result["bimodal"] = run_bimodal(
        BIMODAL_QUICK if args.quick else BIMODAL, args.seeds, args.seed_base, settings
    )
    cpu = np.array([c.cpu_s for c in cases])
    result["estimate_cpu_s"] = {"median": float(np.median(cpu)), "p90": float(np.percentile(cpu, 90))}
    result["simulation_cpu_s_per_window"] = sim_cpu / len(cases)
    result["wall_s"] = time.perf_counter() - start
    if args.json:
        print(json.dumps(result, indent=2))
        return
    for key, value in result.items():
        if isinstance(value, dict) and "estimated" in value:
            print(f"{key}: {value['estimated']}/{value['cases']} estimated, {value['not_ok']} not ok")
            if "hs_rel" in value:
                for name in ("hs_rel", "tp_rel", "direction_deg"):
                    scale = 100.0 if name.endswith("rel") else 1.0
                    unit = "%" if name.endswith("rel") else "deg"
                    print(
                        f"  |{name}| median {scale * value[name]['median']:.1f} {unit}, "
                        f"p90 {scale * value[name]['p90']:.1f} {unit}"
                    )
                print(f"  Hs bias (median) {100 * value['hs_bias_rel']:+.1f} %")
                for name in ("hs", "tp", "direction"):
                    cov = value[f"coverage_{name}"]
                    one, two = 100 * cov["1sigma"], 100 * cov["2sigma"]
                    print(f"  coverage {name}: +-1 sigma {one:.0f} %, +-2 sigma {two:.0f} %")
        else:
            print(f"{key}: {value}")


if __name__ == "__main__":
    main()
