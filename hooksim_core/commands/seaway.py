"""``hooksim seaway``: seeded realisations of a sea state, their realised Hs and Tp, series and spectra."""

from __future__ import annotations

import argparse
import csv
import math
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from hooksim_core.cli import (
    TP_MAX_S,
    add_model_args,
    angle_deg,
    check_run_size,
    load_vessel,
    nonnegative_int,
    positive_float,
    positive_int,
    print_json,
    time_step,
)
from hooksim_core.errors import InputError

if TYPE_CHECKING:
    from hooksim_core.progress import RunCost
    from hooksim_core.waves.seaway import SeaState

_SPECTRUM_NAMES = {"jonswap": "jonswap", "pierson-moskowitz": "pierson_moskowitz", "pm": "pierson_moskowitz"}


def _number(text: str) -> float:
    """argparse type: any float (NaN and inf included): the sea state's own checks name the quantity."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def _sea_state(args: argparse.Namespace) -> SeaState:
    sea = _given_sea_state(args)
    if sea.tp_s > TP_MAX_S:
        raise InputError(
            f"peak period Tp = {sea.tp_s:g} s is out of range: must be <= {TP_MAX_S:g} [s] (swell)"
        )
    return sea


def _given_sea_state(args: argparse.Namespace) -> SeaState:
    from hooksim_core.waves.seaway import SeaState

    spectrum = _SPECTRUM_NAMES[args.spectrum]
    heading = math.radians(args.heading_deg)
    if args.ts is not None:
        if spectrum != "jonswap":
            raise InputError(
                "--ts (significant wave period, read as T1) is for the JONSWAP spectrum; use --tp"
            )
        return SeaState.from_significant_period(args.hs, args.ts, heading, args.spreading, args.gamma)
    return SeaState(args.hs, args.tp, heading, args.spreading, args.gamma, spectrum, args.spreading_function)


def _stats(
    elevation: npt.NDArray[np.float64], sample_dt_s: float, segment_s: float, hs_target: float
) -> tuple:
    from hooksim_core.waves.seaway import peak_period, realised_spectrum

    m0 = np.var(elevation, axis=-1)
    omega, density = realised_spectrum(elevation, sample_dt_s, segment_s)
    tp = peak_period(omega, density)
    per = [
        {"hs_realised_m": float(4.0 * math.sqrt(v)), "tp_realised_s": float(t), "m0": float(v)}
        for v, t in zip(m0, tp, strict=True)
    ]
    for entry in per:
        entry["hs_target_m"] = hs_target
    pooled_density = density.mean(axis=0)
    pooled = {
        "hs_realised_m": float(4.0 * math.sqrt(m0.mean())),
        "tp_realised_s": float(peak_period(omega, pooled_density)),
        "m0": float(m0.mean()),
        "hs_target_m": hs_target,
        "hs_realised_std_m": float(np.std(4.0 * np.sqrt(m0), ddof=1)) if len(m0) > 1 else 0.0,
    }
    return per, pooled, (omega, density)


def seaway_cost(n_realisations: int, duration_s: float, dt_s: float, out: bool) -> RunCost:
    """What :func:`cmd_seaway` needs: the elevation of every realisation over the run, then its statistics
    (Welch's method: about four copies of the elevation) or, with --out, the first realisation's signals and
    inputs (:meth:`BatchSynthesis.inputs`)."""
    from hooksim_core.model.dynamics import N_INPUTS
    from hooksim_core.progress import RunCost
    from hooksim_core.waves.seaway import TimeGrid
    from hooksim_core.waves.synthesis import N_SIGNALS, fft_seconds, fft_work_bytes

    grid = TimeGrid.for_duration(duration_s, dt_s)
    n = n_realisations
    elevation = 8 * n * grid.n_fft + fft_work_bytes(grid, n, 1)
    stats = 8 * 4 * n * grid.n_samples
    signals = 8 * (N_SIGNALS * grid.n_fft + (N_INPUTS + 2) * grid.n_samples)  # with inputs, elevation, times
    series = signals + fft_work_bytes(grid, 1, N_SIGNALS)
    seconds = fft_seconds(grid, n, 5) + (fft_seconds(grid, 1, N_SIGNALS) if out else 0.0)
    return RunCost(elevation + max(stats, series if out else 0), seconds)


def _plot(
    path: str,
    sea: SeaState,
    omega: npt.NDArray[np.float64],
    density: npt.NDArray[np.float64],
    lo: float,
    hi: float,
    segment_s: float,
) -> None:
    from hooksim_core.analyses.plots import pyplot, save_figure

    plt = pyplot()

    top = min(hi, 4.0 * sea.peak_frequency_rad_s)  # the tail beyond 4 omega_p is flat on a linear scale
    w = np.linspace(0.0, top, 4000)
    fig, ax = plt.subplots(figsize=(7.5, 4.5), layout="constrained")
    for i, d in enumerate(density):
        ax.plot(omega, d, color="0.7", lw=0.6, label="realisations (Welch)" if i == 0 else None)
    ax.plot(omega, density.mean(axis=0), color="C0", lw=1.6, label=f"realised, mean of {len(density)}")
    ax.plot(w, sea.density(w), color="C3", lw=1.6, ls="--", label="target")
    ax.set_xlim(0.0, top)
    ax.set_xlabel("wave frequency ω [rad/s]")
    ax.set_ylabel("spectral density S(ω) [m² s/rad]")
    gamma = sea.gamma_used
    ax.set_title(
        f"Hs = {sea.hs_m:g} m, Tp = {sea.tp_s:.3g} s"
        + (f", γ = {gamma:.3g}" if gamma is not None else "")
        + f"; Welch segments of {segment_s:g} s (resolution {2 * math.pi / segment_s:.3g} rad/s)"
    )
    ax.grid(alpha=0.3)
    ax.legend()
    save_figure(fig, path)


def cmd_seaway(args: argparse.Namespace) -> int:
    from hooksim_core.model.dynamics import INPUT_CHANNELS
    from hooksim_core.waves.seaway import TimeGrid
    from hooksim_core.waves.spectra import period_from_tp
    from hooksim_core.waves.synthesis import BatchSynthesis

    sea = _sea_state(args)
    check_run_size(
        lambda seeds, duration_s: seaway_cost(seeds, duration_s, args.dt, bool(args.out)),
        args.seeds,
        args.duration,
    )
    if args.welch_segment < 10 * args.dt:
        raise InputError(
            f"--welch-segment {args.welch_segment:g}: at least 20 samples of dt/2, {10 * args.dt:g} [s]"
        )
    data = load_vessel(args)
    grid = TimeGrid.for_duration(args.duration, args.dt)
    response = data.linear_response()
    if not args.json:
        print(data.describe(lever=False))
    synthesis = BatchSynthesis(response, sea, data.vessel.length_pp_m, args.seed, grid, args.amplitudes)
    realisations = list(range(args.seeds))
    elevation = synthesis.elevation(realisations)
    segment = min(args.welch_segment, grid.duration_s)
    per, pooled, (omega, density) = _stats(elevation, grid.sample_dt_s, segment, sea.hs_m)
    for r, entry in zip(realisations, per, strict=True):
        entry["seed"] = args.seed
        entry["realisation"] = r
    gamma = sea.gamma_used
    summary = {
        "model": data.provenance(),
        "sea_state": {
            "hs_m": sea.hs_m,
            "tp_s": sea.tp_s,
            "t1_s": period_from_tp(sea.tp_s, "t1", gamma) if gamma is not None else None,
            "tz_s": period_from_tp(sea.tp_s, "tz", gamma) if gamma is not None else None,
            "gamma": gamma,
            "spectrum": sea.spectrum if isinstance(sea.spectrum, str) else "table",
            "heading_deg": args.heading_deg,
            "spreading": sea.spreading_exponent,
            "spreading_function": sea.spreading_function,
        },
        "hs_target_m": sea.hs_m,
        "m0_target_m2": sea.m0_m2,
        "duration_s": grid.duration_s,
        "dt_s": grid.dt_s,
        "amplitudes": args.amplitudes,
        "components": int(synthesis.band[1] - synthesis.band[0] + 1),
        "d_omega_rad_s": grid.d_omega_rad_s,
        "welch_resolution_rad_s": 2.0 * math.pi / segment,
        "response": response.source,
        "realisations": per,
        "pooled": pooled,
    }
    if args.out:
        inputs, elev = synthesis.inputs([realisations[0]])
        with open(args.out, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(("time_s", "elevation_m") + INPUT_CHANNELS)
            for t, e, row in zip(grid.times_s(), elev[:, 0], inputs[:, :, 0], strict=True):
                writer.writerow([f"{t:.4f}", f"{e:.9g}"] + [f"{v:.9g}" for v in row])
    if args.plot:
        lo, hi = sea.band()
        _plot(args.plot, sea, omega, density, lo, hi, segment)
    if args.json:
        print_json(summary)
        return 0
    s = sea.spreading_exponent
    spreading = "long-crested" if s is None else f"{sea.spreading_function} spreading {s:g}"
    print(
        f"Hs {sea.hs_m:g} m, Tp {sea.tp_s:.3f} s" + (f", gamma {gamma:.3g}" if gamma is not None else "")
        + f", heading {args.heading_deg:g} deg, " + spreading
    )  # fmt: skip
    print(
        f"{len(per)} realisations of {grid.duration_s:g} s (seed {args.seed}), "
        f"{summary['components']} components"
    )
    print("  realisation  Hs realised [m]  Tp realised [s]  m0 [m^2]")
    for e in per:
        print(
            f"  {e['realisation']:11d}  {e['hs_realised_m']:15.4f}  {e['tp_realised_s']:15.3f}  {e['m0']:.5f}"
        )
    print(
        f"  {'pooled':>11s}  {pooled['hs_realised_m']:15.4f}  {pooled['tp_realised_s']:15.3f}  "
        f"{pooled['m0']:.5f}"
    )
    if args.out:
        print(f"realisation {realisations[0]} written to {args.out}")
    if args.plot:
        print(f"spectra plotted to {args.plot}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    from hooksim_core.model.dynamics import DEFAULT_DT_S
    from hooksim_core.waves.seaway import DEFAULT_WELCH_SEGMENT_S

    p = sub.add_parser(
        "seaway",
        help="seeded realisations of a sea state: realised Hs and Tp, series, spectra",
        description="Discretise a short-crested sea state (JONSWAP or Pierson-Moskowitz spectrum, cos-2s or "
        "cos-n spreading) into seeded realisations and report the realised significant wave height "
        "4 sqrt(m0) [m] and peak period [s] of the elevation at the CG, per realisation and pooled. "
        "See docs/seaway.md.",
    )
    p.add_argument("--hs", type=_number, required=True, metavar="M", help="significant wave height Hm0 [m]")
    period = p.add_mutually_exclusive_group(required=True)
    period.add_argument("--tp", type=_number, metavar="S", help="peak period Tp [s]")
    period.add_argument(
        "--ts",
        type=_number,
        metavar="S",
        help="the paper's significant wave period T_s [s], read as the mean period T1 = 2 pi m0/m1 (JONSWAP)",
    )
    p.add_argument(
        "--heading-deg",
        type=angle_deg,
        required=True,
        metavar="D",
        help="encounter angle of the mean wave direction [deg]: 0 from astern, 90 from starboard, "
        "180 head seas; -360 .. 360",
    )
    p.add_argument(
        "--spreading",
        type=_number,
        metavar="S",
        help="directional spreading exponent [-] (s of cos^2s(theta/2), or n of cos^n(theta) with "
        "--spreading-function cosn), >= 0; omit or 'inf' for long-crested seas",
    )
    p.add_argument(
        "--spreading-function",
        choices=("cos2s", "cosn"),
        default="cos2s",
        help="spreading function (default cos2s, as in the SeaState message)",
    )
    p.add_argument(
        "--gamma",
        type=_number,
        metavar="G",
        help="JONSWAP peak enhancement factor [-], 1 .. 10; default from Tp/sqrt(Hs) (DNV-RP-C205 3.5.5.5)",
    )
    p.add_argument(
        "--spectrum",
        choices=tuple(_SPECTRUM_NAMES),
        default="jonswap",
        help="frequency spectrum (default jonswap; pierson-moskowitz = pm = ITTC, gamma 1)",
    )
    p.add_argument(
        "--seed", type=nonnegative_int, default=0, metavar="N", help="random seed, integer >= 0 (default 0)"
    )
    p.add_argument(
        "--seeds",
        type=positive_int,
        default=5,
        metavar="N",
        help="number of realisations (indices 0 .. N-1 of the seed) (default 5)",
    )
    p.add_argument(
        "--duration", type=positive_float, default=10_800.0, metavar="S", help="duration [s] (default 3 h)"
    )
    p.add_argument(
        "--dt",
        type=time_step,
        default=DEFAULT_DT_S,
        metavar="S",
        help=f"integrator time step [s], 0.001 .. 1; series are sampled at dt/2 (default {DEFAULT_DT_S})",
    )
    p.add_argument(
        "--amplitudes",
        choices=("deterministic", "rayleigh"),
        default="deterministic",
        help="component amplitudes: sqrt(2 S d omega) (default) or Rayleigh-distributed (Hs then scatters "
        "between realisations as in a measured record)",
    )
    p.add_argument(
        "--welch-segment",
        type=positive_float,
        default=DEFAULT_WELCH_SEGMENT_S,
        metavar="S",
        help=f"segment length of the realised spectrum (Welch) [s] (default {DEFAULT_WELCH_SEGMENT_S:g}); "
        "the frequency resolution is 2 pi / S [rad/s]",
    )
    p.add_argument(
        "--vessel", metavar="FILE", help="vessel file (hooksim-vessel/1 TOML); default: the case-study vessel"
    )
    p.add_argument(
        "--out",
        metavar="FILE.csv",
        help="write the first realisation's elevation at the CG and integrator inputs (time_s, elevation_m, "
        "then the integrator's input channels; SI units, one row per dt/2)",
    )
    p.add_argument(
        "--plot", metavar="FILE.png", help="plot the target spectrum against the realised ones [m^2 s/rad]"
    )
    p.add_argument("--json", action="store_true", help="print JSON (per realisation and pooled)")
    add_model_args(p, lever=False)
    p.set_defaults(handler=cmd_seaway)
