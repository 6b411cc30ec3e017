"""``hooksim estimate``: the sea state over a log of the ship's motions (a bag's ``ship/pose``, or a CSV),
window by window, with the uncertainties, and against the truth where a bag has ``sea_state/true``.

The windowing, the report and the plot are ``hooksim_core.onboard.estimate_log``; reading a bag is
``hooksim_ros.bag.motions``.  Everything heavy is imported inside the handler (``hooksim --help`` stays fast).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from typing import TYPE_CHECKING, Any

from hooksim_core.cli import (
    add_description_args,
    add_model_args,
    bounded_float,
    finite_float,
    load_descriptions,
    positive_float,
    print_json,
)
from hooksim_core.errors import InputError

if TYPE_CHECKING:
    from hooksim_core.onboard.estimate_log import WindowEstimate
    from hooksim_core.onboard.wave_estimation import EstimatorSettings

# The estimator's settings a user tunes, as options: (option, EstimatorSettings field, argparse type,
# default, help).  The defaults are EstimatorSettings' (tests/test_cli_estimate.py checks that they agree;
# importing the estimator here would slow down every 'hooksim --help').
ESTIMATOR_OPTIONS: tuple[tuple[str, str, Any, float, str, str], ...] = (
    (
        "--segment-s",
        "segment_s",
        positive_float,
        200.0,
        "S",
        "Welch segment length [s]: the frequency resolution is 2 pi / segment [rad/s]; longer resolves a "
        "narrow roll peak better, shorter averages more segments",
    ),
    ("--overlap", "overlap", bounded_float(0.0, 0.95, "-"), 0.5, "F", "overlap of the Welch segments [-]"),
    (
        "--min-duration-s",
        "min_duration_s",
        positive_float,
        600.0,
        "S",
        "shortest stretch of samples without a gap that a window needs to be estimated [s], at least two "
        "segments",
    ),
    (
        "--max-gap-s",
        "max_gap_s",
        positive_float,
        1.0,
        "S",
        "largest step between samples that is not a gap [s]",
    ),
    (
        "--lowest-omega",
        "lowest_omega_rad_s",
        bounded_float(0.05, 1.0, "rad/s"),
        0.2,
        "RAD_S",
        "lower end of the fitted band [rad/s]: swell longer than 2 pi / this is not sought",
    ),
    (
        "--max-misfit",
        "max_misfit",
        positive_float,
        3.0,
        "X",
        "mean deviance per bin and channel above which an estimate is flagged 'misfit' [-]",
    ),
)
HEAVE_NOISE_M = 0.05  # SensorNoise().heave_m
ATTITUDE_NOISE_DEG = 0.01  # SensorNoise().roll_rad and .pitch_rad, in degrees


def estimator_settings(args: argparse.Namespace) -> EstimatorSettings:
    """EstimatorSettings from the options (one-line errors naming the options for the combinations)."""
    from hooksim_core.onboard.motion_records import SensorNoise
    from hooksim_core.onboard.wave_estimation import EstimatorSettings

    if args.min_duration_s < 2.0 * args.segment_s:
        raise InputError(
            f"--min-duration-s {args.min_duration_s:g} s must be at least two --segment-s "
            f"({2.0 * args.segment_s:g} s)"
        )
    if args.window_s < args.min_duration_s:
        raise InputError(
            f"--window-s {args.window_s:g} s is shorter than --min-duration-s {args.min_duration_s:g} s: "
            "no window could be estimated"
        )
    angle = math.radians(args.attitude_noise_deg)
    noise = SensorNoise(heave_m=args.heave_noise_m, roll_rad=angle, pitch_rad=angle)
    tuned = {field: getattr(args, field) for _, field, *_ in ESTIMATOR_OPTIONS}
    return EstimatorSettings(noise=noise, **tuned)


def _chosen_spectra(windows: list[WindowEstimate], at_s: float | None) -> WindowEstimate | None:
    """The window whose spectra are plotted: the one with spectra ending nearest ``at_s`` [s] (None: the
    last with spectra); None if no window has any."""
    candidates = [w for w in windows if w.estimate.spectra is not None]
    if not candidates:
        return None
    if at_s is None:
        return candidates[-1]
    return min(candidates, key=lambda w: abs(w.end_s - at_s))


def _overall_line(windows: list[WindowEstimate]) -> str:
    """How many windows were estimated, flagged or refused, and the median errors against the truth."""
    from statistics import median

    from hooksim_core.onboard.estimate_log import ERROR_KEYS, truth_errors

    usable = [w for w in windows if w.estimate.usable]
    numbered = sum(1 for w in windows if w.estimate.sea_state is not None)
    line = (
        f"{len(windows)} windows: {len(usable)} ok, {numbered - len(usable)} flagged, "
        f"{len(windows) - numbered} without an estimate"
    )
    errors = [truth_errors(w.estimate.sea_state, w.truth) for w in usable if w.truth and w.estimate.sea_state]
    if errors:
        hs, tp, direction = (median(abs(e[key]) for e in errors) for key in ERROR_KEYS)
        line += (
            f"; against the truth (ok windows): median |dHs| {hs:.1f} %, |dTp| {tp:.1f} %, "
            f"|ddir| {direction:.0f} deg"
        )
    return line


def cmd_estimate(args: argparse.Namespace) -> int:
    from dataclasses import asdict
    from pathlib import Path

    from hooksim_core.model.description import LiftConfig
    from hooksim_core.onboard.estimate_log import (
        StampedLift,
        estimate_log,
        plot_estimates,
        window_ends,
        window_line,
        window_summary,
    )
    from hooksim_core.onboard.motion_records import read_motions_csv
    from hooksim_core.progress import ProgressBar
    from hooksim_core.waves.sea_state import EarthSeaState

    settings = estimator_settings(args)
    data, base_lift = load_descriptions(args)
    lifts: list[StampedLift] = []
    truths: list[EarthSeaState] = []
    invalid_lifts = 0
    if args.bag:
        from hooksim_ros.bag.motions import read_bag_motions

        source = {"bag": args.bag}
        motions = read_bag_motions(args.bag)
        record, lifts, truths, invalid_lifts = (
            motions.record,
            motions.lifts,
            motions.truths,
            motions.invalid_lifts,
        )
    else:
        source = {"csv": args.csv}
        record = read_motions_csv(args.csv)
    ends = window_ends(record.time_s, args.window_s, args.step_s)
    default_lift = LiftConfig.of(base_lift)
    say = sys.stderr if args.json else sys.stdout
    print(data.describe(), file=say, flush=True)
    lift_file = args.lift or "the case study's"
    if not lifts:
        where = "no lift/config in the bag" if args.bag else "a CSV holds no lift"
        print(
            f"{where}: every window with the lift of --lift ({lift_file}): {default_lift.describe()}",
            file=say,
        )
    if invalid_lifts:
        print(f"hooksim: warning: {invalid_lifts} invalid lift/config message(s) left out", file=sys.stderr)
    response = data.linear_response()
    bar = ProgressBar("estimate", enabled=not args.quiet)
    start = time.perf_counter()
    windows = estimate_log(
        record,
        ends,
        args.window_s,
        lambda config: data.model(config.applied_to(base_lift)),
        response,
        default_lift,
        lifts,
        truths,
        settings,
        progress=bar,
    )
    bar.close()
    wall_s = time.perf_counter() - start
    if args.plot:
        name = Path(args.bag or args.csv).name
        title = (
            f"{name}: the sea state from the ship's motions, windows of {args.window_s:g} s "
            f"every {args.step_s:g} s"
        )
        plot_estimates(args.plot, windows, _chosen_spectra(windows, args.plot_window), title)
    if args.json:
        print_json(
            {
                "source": source,
                "samples": len(record),
                "window_s": args.window_s,
                "step_s": args.step_s,
                "settings": asdict(settings),
                "default_lift": default_lift.to_dict(),
                "invalid_lifts": invalid_lifts,
                "estimates": [window_summary(w) for w in windows],
                "wall_s": wall_s,
                "model": data.provenance(),
            }
        )
    else:
        for window in windows:
            print(window_line(window))
        print(_overall_line(windows))
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    est = sub.add_parser(
        "estimate",
        help="the sea state over a log of the ship's motions (a bag's ship/pose, or a CSV)",
        description="Estimate the sea state (Hs, Tp, mean direction, spreading, gamma, each with its "
        "standard deviation, a quality and a reason) from the ship's heave, roll and pitch, in windows of "
        "--window-s ending every --step-s, from the first full window to the end of the log "
        "(docs/wave-estimation.md). "
        "From a bag: ship/pose (heave = position.z, roll/pitch/yaw from the quaternion, header stamps), the "
        "lift of lift/config in force at each window's start, and the truth from sea_state/true when the "
        "bag has it (the errors are printed too). Directions are where the waves come FROM: nautical "
        "(clockwise from North) and ENU (counter-clockwise from East, as in hooksim_msgs/SeaState).",
    )
    source = est.add_mutually_exclusive_group(required=True)
    source.add_argument("--bag", metavar="FILE.mcap", help="an MCAP bag with ship/pose")
    source.add_argument(
        "--csv",
        metavar="MOTIONS.csv",
        help="a CSV with columns time_s, heave_m, roll_rad, pitch_rad, yaw_rad (SI)",
    )
    est.add_argument(
        "--window-s",
        type=positive_float,
        default=1200.0,
        metavar="S",
        help="window length [s] (default 1200)",
    )
    est.add_argument(
        "--step-s",
        type=positive_float,
        default=60.0,
        metavar="S",
        help="time between window ends [s] (default 60)",
    )
    est.add_argument(
        "--json", action="store_true", help="print JSON (SI units: m, s, rad; degrees where named _deg)"
    )
    est.add_argument(
        "--plot",
        metavar="OUT.png",
        help="write a figure: measured vs fitted auto-spectra of heave, roll and pitch of one window, and "
        "the estimates against time with their +-2 sigma bands (and the truth)",
    )
    est.add_argument(
        "--plot-window",
        type=finite_float,
        metavar="T",
        help="with --plot: the spectra of the window ending nearest T [s] (default: the last window with "
        "spectra)",
    )
    est.add_argument("--quiet", action="store_true", help="no progress on stderr")
    add_description_args(est)
    add_model_args(est)
    group = est.add_argument_group("estimator settings (docs/wave-estimation.md)")
    for option, field, kind, default, metavar, text in ESTIMATOR_OPTIONS:
        group.add_argument(
            option,
            dest=field,
            type=kind,
            default=default,
            metavar=metavar,
            help=f"{text} (default {default:g})",
        )
    group.add_argument(
        "--heave-noise-m",
        type=bounded_float(0.0, 1.0, "m"),
        default=HEAVE_NOISE_M,
        metavar="M",
        help=f"the MRU's white heave noise, one standard deviation [m] (default {HEAVE_NOISE_M:g})",
    )
    group.add_argument(
        "--attitude-noise-deg",
        type=bounded_float(0.0, 1.0, "deg"),
        default=ATTITUDE_NOISE_DEG,
        metavar="DEG",
        help="the MRU's white roll and pitch noise, one standard deviation [deg] "
        f"(default {ATTITUDE_NOISE_DEG:g})",
    )
    est.set_defaults(handler=cmd_estimate)
