"""``hooksim eigen`` and ``hooksim decay``: the linearised modes and calm-water free decay."""

from __future__ import annotations

import argparse
import csv
import math

from hooksim_core.cli import (
    add_description_args,
    bounded_float,
    check_run_size,
    load_descriptions,
    positive_float,
    print_json,
    time_step,
)


def cmd_eigen(args: argparse.Namespace) -> int:
    from hooksim_core.model.linear import eigen_summary

    data, lift = load_descriptions(args)
    vessel = data.vessel
    summary = eigen_summary(vessel, lift)
    if args.json:
        print_json(summary)
        return 0
    print(f"{vessel.name} with {lift.name}")
    print("natural frequencies [rad/s] (periods [s])")
    for label, key in (("with load", "with_load"), ("without load", "without_load"), ("Eq. 22", "eq22")):
        values = ", ".join(f"{w:.4f} ({2 * math.pi / w:.2f})" for w in summary[key])
        print(f"  {label:13s} {values}")
    print(f"  {'pendulum':13s} {summary['pendulum']:.4f} = sqrt(g/l)")
    print(f"static heel: {summary['static_heel_deg']:.3f} deg (positive = starboard down)")
    return 0


def cmd_decay(args: argparse.Namespace) -> int:
    from hooksim_core.analyses.decay import free_decay, free_decay_cost
    from hooksim_core.model.dynamics import O_ALPHA, OUTPUT_CHANNELS, build_model

    data, lift = load_descriptions(args)
    check_run_size(lambda _, duration_s: free_decay_cost(duration_s, args.dt), None, args.duration)
    vessel = data.vessel
    if args.no_load:
        lift = lift.without_load()
    result = free_decay(
        build_model(vessel, lift),
        math.radians(args.phi0_deg),
        math.radians(args.alpha0_deg),
        duration_s=args.duration,
        dt_s=args.dt,
    )
    if args.out:
        with open(args.out, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(("time_s",) + OUTPUT_CHANNELS)
            for t, row in zip(result.time_s, result.outputs, strict=True):
                writer.writerow([f"{t:.4f}"] + [f"{v:.9g}" for v in row])
    summary = {
        "roll_period_s": None if math.isnan(result.roll_period_s) else result.roll_period_s,
        "log_decrement": None if math.isnan(result.log_decrement) else result.log_decrement,
        "samples": int(len(result.time_s)),
        "static_heel_deg": math.degrees(result.equilibrium_rad[0]),
        "max_abs_alpha_deg": math.degrees(float(abs(result.outputs[:, O_ALPHA]).max())),
        "load": not args.no_load,
    }
    if args.json:
        print_json(summary)
    else:
        print(
            f"free decay from {args.phi0_deg} deg: roll period {result.roll_period_s:.3f} s, "
            f"log decrement {result.log_decrement:.4f}, {summary['samples']} samples"
        )
        if args.out:
            print(f"time series written to {args.out}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    eigen = sub.add_parser(
        "eigen",
        help="natural frequencies of the linearised roll-load system [rad/s]",
        description="Natural frequencies [rad/s] of the roll / load-pendulum system linearised about its "
        "static equilibrium in calm water, with and without the load, the pendulum sqrt(g/l) and the "
        "two coupled frequencies of the paper's Eq. 22 (which assumes x_st = y_st = 0).",
    )
    add_description_args(eigen)
    eigen.add_argument("--json", action="store_true", help="print JSON (frequencies in rad/s, ascending)")
    eigen.set_defaults(handler=cmd_eigen)

    decay = sub.add_parser(
        "decay",
        help="calm-water free-decay test",
        description="Release the ship from its static heel plus PHI0 (and the load from its static swing "
        "plus ALPHA0) in calm water and report the roll period [s] and the logarithmic decrement [-].",
    )
    add_description_args(decay)
    offset = bounded_float(-90.0, 90.0, "deg")
    decay.add_argument("--phi0-deg", type=offset, default=5.0, help="initial heel offset [deg], -90 .. 90")
    decay.add_argument(
        "--alpha0-deg", type=offset, default=0.0, help="initial transverse swing [deg], -90 .. 90"
    )
    decay.add_argument("--duration", type=positive_float, default=300.0, help="simulated time [s]")
    decay.add_argument("--dt", type=time_step, default=0.05, help="time step [s], 0.001 .. 1")
    decay.add_argument("--no-load", action="store_true", help="the ship without the suspended load")
    decay.add_argument("--out", metavar="FILE.csv", help="write the time series (SI units, one row a step)")
    decay.add_argument("--json", action="store_true", help="print JSON")
    decay.set_defaults(handler=cmd_decay)
