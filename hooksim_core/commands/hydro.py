"""``hooksim hydro``: the hydrodynamic database (compute with Capytaine, import, info, plot).

``compute`` and ``import --capytaine`` need the optional ``hydro`` extra; ``info`` and ``plot`` read our
own npz format with numpy only.
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
import time
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from hooksim_core.cli import add_roll_linearisation_arg, finite_float, positive_float, print_json
from hooksim_core.errors import InputError

if TYPE_CHECKING:
    from hooksim_core.hydro.database import HydroDatabase
    from hooksim_core.io.capytaine import HullSections
    from hooksim_core.model.description import Vessel

DEFAULT_HEADINGS = "0:360:15"
PLOT_HEADINGS = "0,45,90,135,180"


def _vessel(args: argparse.Namespace) -> Vessel:
    from hooksim_core.case_study import load_vessel_data

    return load_vessel_data(args.vessel).vessel


def _vessel_toml(args: argparse.Namespace) -> tuple[dict, str]:
    """The raw vessel TOML (for what the Vessel object does not keep: the dry radii) and its name."""
    import tomllib

    from hooksim_core.case_study import DATA_DIR, VESSEL_FILE

    if args.vessel is None:
        return tomllib.loads((DATA_DIR / VESSEL_FILE).read_text("utf-8")), f"<embedded {VESSEL_FILE}>"
    with open(args.vessel, "rb") as handle:  # load_vessel has checked it already
        return tomllib.load(handle), args.vessel


def _dry_radii(args: argparse.Namespace) -> tuple[float, float, float]:
    """Dry radii of gyration (r_xx, r_yy, r_zz) [m]: --radii-m, else the vessel file's radii_of_gyration_m."""
    if args.radii_m is not None:
        return tuple(args.radii_m)
    data, source = _vessel_toml(args)
    radii = data.get("mass", {}).get("radii_of_gyration_m")
    if radii is None:
        raise InputError(
            f"{source}: no mass.radii_of_gyration_m: the BEM mass matrix needs the dry radii (r_xx, r_yy, "
            "r_zz); give them with --radii-m"
        )
    return float(radii[0]), float(radii[1]), float(radii[2])


def _mass_matrix(args: argparse.Namespace, vessel: Vessel) -> npt.NDArray[np.float64]:
    from hooksim_core.hydro.database import rigid_body_mass_matrix

    return rigid_body_mass_matrix(
        vessel.mass_kg, _dry_radii(args), vessel.product_inertia_xy_kgm2, vessel.product_inertia_xz_kgm2
    )


def _hull_sections(args: argparse.Namespace, vessel: Vessel) -> HullSections:
    """--hull vessel (the vessel file's [hull] offsets, else the parametric hull), parametric, or a file."""
    from hooksim_core.io.capytaine import hull_sections_from_hull, parametric_hull

    def parametric() -> HullSections:
        return parametric_hull(
            vessel.length_pp_m,
            vessel.breadth_m,
            vessel.draught_m,
            vessel.mass_kg / args.rho,
            vessel.kg_m + vessel.gm_m,
        )

    if args.hull == "parametric":
        return parametric()
    if args.hull == "vessel":
        from hooksim_core.case_study import load_vessel_data

        hull = load_vessel_data(args.vessel).hull()
        return parametric() if hull is None else hull_sections_from_hull(hull)
    from hooksim_core.io.offsets import load_hull

    return hull_sections_from_hull(load_hull(args.hull))


def _compute_command(args: argparse.Namespace) -> str:
    parts = ["hooksim", "hydro", "compute"]
    if args.vessel:
        parts += ["--vessel", args.vessel]
    parts += ["--out", args.out, "--hull", args.hull]
    parts += ["--omega-min", f"{args.omega_min:g}", "--omega-max", f"{args.omega_max:g}"]
    parts += ["--n-omega", str(args.n_omega), "--headings-deg", args.headings_deg]
    parts += ["--panel-size-m", f"{args.panel_size_m:g}", "--cg-from", args.cg_from]
    if args.no_lid:
        parts.append("--no-lid")
    if args.radii_m is not None:
        parts += ["--radii-m", *(f"{r:g}" for r in args.radii_m)]
    return shlex.join(parts)


def cmd_compute(args: argparse.Namespace) -> int:
    from hooksim_core.io.capytaine import compute_database, parse_headings_deg, require
    from hooksim_core.io.hydro_npz import save_database

    require("capytaine")
    if args.quiet:
        import logging

        logging.getLogger("capytaine").setLevel(logging.ERROR)
    if not args.omega_max > args.omega_min:
        raise InputError(f"--omega-max {args.omega_max} must be above --omega-min {args.omega_min} [rad/s]")
    if args.n_omega < 2:
        raise InputError(f"--n-omega {args.n_omega} must be >= 2")
    _check_write_vessel(args)
    vessel = _vessel(args)
    sections = _hull_sections(args, vessel)
    omega = np.linspace(args.omega_min, args.omega_max, args.n_omega)
    heading = parse_headings_deg(args.headings_deg)
    start = time.perf_counter()

    def progress(i: int, n: int, w: float, seconds: float) -> None:
        if args.quiet:
            return
        elapsed = time.perf_counter() - start
        left = elapsed / i * (n - i)
        print(
            f"hydro compute: {i:3d}/{n} omega {w:.3f} rad/s ({seconds:.1f} s; "
            f"about {left / 60.0:.1f} min left)",
            file=sys.stderr,
            flush=True,
        )

    if not args.quiet:
        print(
            f"hydro compute: {vessel.name}; hull: {sections.description.get('hull', '?')}; "
            f"{omega.size} frequencies x {heading.size} headings",
            file=sys.stderr,
        )
    db = compute_database(
        sections,
        draught_m=vessel.draught_m,
        mass_kg=vessel.mass_kg,
        mass_matrix=_mass_matrix(args, vessel),
        gm_m=vessel.gm_m if args.cg_from == "gm" else None,
        kg_m=vessel.kg_m,
        omega_rad_s=omega,
        heading_rad=heading,
        panel_size_m=args.panel_size_m,
        lid=not args.no_lid,
        rho=args.rho,
        progress=progress,
        command=_compute_command(args),
    )
    path = save_database(db, args.out)
    mesh = db.provenance["mesh"]
    print(
        f"wrote {path}: {db.n_omega} frequencies, {db.n_heading} headings, {mesh['hull_panels']} hull + "
        f"{mesh['lid_panels']} lid panels, {db.provenance['wall_time_s']:.0f} s",
        file=sys.stderr if args.quiet else sys.stdout,
    )
    _write_vessel(args, str(path))
    return 0


def _load_db(args: argparse.Namespace) -> HydroDatabase:
    """--db, else the database the vessel file (default: the case study's) names."""
    from hooksim_core.case_study import load_vessel_data
    from hooksim_core.io.hydro_npz import load_database

    return load_vessel_data(args.vessel).hydro_database() if args.db is None else load_database(args.db)


def _check_write_vessel(args: argparse.Namespace) -> None:
    """--write-vessel needs a vessel file (checked before the long work)."""
    if args.write_vessel and args.vessel is None:
        raise InputError("--write-vessel needs --vessel FILE: the vessel file to name the database in")


def _write_vessel(args: argparse.Namespace, database: str) -> None:
    """--write-vessel: the vessel file names the database just written."""
    if not args.write_vessel:
        return
    from hooksim_core.io.toml import write_vessel_database_file

    written = write_vessel_database_file(args.vessel, database)
    print(f"{args.vessel}: [hydrodynamics] database_file = {written!r}")


def cmd_info(args: argparse.Namespace) -> int:
    from hooksim_core.hydro.database import summary

    db = _load_db(args)
    info = summary(db, _vessel(args), roll_amplitude_rad=math.radians(args.roll_linearisation_deg))
    if args.json:
        print_json(info)
        return 0
    w = db.omega_rad_s
    print(f"{info['source']} ({info['format']})")
    print(f"  frequencies: {w.size} from {w[0]:.3f} to {w[-1]:.3f} rad/s")
    mirrored = " (mirrored to 360 deg)" if info["headings_mirrored"] else ""
    print(f"  headings: {db.n_heading}: {', '.join(f'{h:g}' for h in info['heading_deg'])} deg{mirrored}")
    depth = "deep" if info["water_depth_m"] is None else f"{info['water_depth_m']:g} m"
    print(f"  water depth {depth}, rho {db.rho:g} kg/m^3, g {db.g:g} m/s^2, {db.time_convention}")
    print(
        f"  heave RAO at {info['low_freq_rad_s']:.3f} rad/s, head seas: {info['heave_rao_low_freq']:.4f} m/m"
    )
    print(f"  pitch RAO / wave slope there: {info['pitch_rao_low_freq_per_wave_slope']:.4f}")
    w_n = info["roll_natural_rad_s"]
    print(f"  roll natural frequency sqrt(C44 / (I44 + A44)): {'-' if w_n is None else f'{w_n:.4f}'} rad/s")
    print(
        f"  roll RAO peak in beam seas: {info['roll_peak_beam_deg_per_m']:.2f} deg/m at "
        f"{info['roll_peak_beam_rad_s']:.3f} rad/s (d_Q linearised at {args.roll_linearisation_deg:g} deg)"
    )
    prov = info["provenance"]
    if prov:
        print(
            "  provenance: "
            + ", ".join(f"{k}={prov[k]}" for k in ("tool", "tool_version", "date") if k in prov)
        )
        if "command" in prov:
            print(f"  command: {prov['command']}")
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    from hooksim_core.analyses.plots import pyplot, save_figure

    plt = pyplot()

    from hooksim_core.hydro.database import (
        DOF_NAMES,
        ROLL,
        frequency_response,
        interpolate_radiation,
        refined_omega,
    )
    from hooksim_core.io.capytaine import parse_headings_deg

    db = _load_db(args)
    vessel = _vessel(args)
    heading = parse_headings_deg(args.headings_deg)
    response = frequency_response(
        db, vessel, None, heading, roll_amplitude_rad=math.radians(args.roll_linearisation_deg)
    )
    w = response.omega_rad_s
    fig, axes = plt.subplots(3, 3, figsize=(13, 10), sharex=True)
    units = ("m/m", "m/m", "m/m", "deg/m", "deg/m", "deg/m")
    for k, ax in enumerate(axes.flat[:6]):
        scale = 1.0 if k < 3 else math.degrees(1.0)
        for m, mu in enumerate(heading):
            ax.plot(w, scale * np.abs(response.motion[:, m, k]), label=f"{math.degrees(mu):g} deg")
        ax.set_title(f"{DOF_NAMES[k]} at the CG")
        ax.set_ylabel(f"|RAO| [{units[k]}]")
    ax = axes.flat[6]
    for m, mu in enumerate(heading):
        ax.plot(w, np.abs(response.roll_exciting_moment[:, m]) / 1e6, label=f"{math.degrees(mu):g} deg")
    ax.set_title("exciting roll moment n_e,sy")
    ax.set_ylabel("|n_e,sy| [MN m/m]")
    a, b = interpolate_radiation(db, refined_omega(db))
    ax = axes.flat[7]
    ax.plot(w, a[:, ROLL, ROLL] / 1e9, label="A44")
    ax.set_title("roll added inertia A44 (reference point)")
    ax.set_ylabel("A44 [1e9 kg m^2]")
    ax = axes.flat[8]
    ax.plot(w, b[:, ROLL, ROLL] / 1e9, label="B44 (radiation)")
    ax.set_title("roll radiation damping B44")
    ax.set_ylabel("B44 [1e9 kg m^2/s]")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("wave frequency omega [rad/s]")
    axes.flat[0].legend(title="encounter angle", fontsize=8)
    fig.suptitle(f"{db.source}: RAOs at the CG, unit wave amplitude")
    fig.tight_layout()
    save_figure(fig, args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


def cmd_import(args: argparse.Namespace) -> int:
    from hooksim_core.io.hydro_npz import save_database

    _check_write_vessel(args)
    vessel = _vessel(args)
    mass = _mass_matrix(args, vessel)
    if args.wamit:
        from hooksim_core.io.wamit import read_wamit

        db = read_wamit(
            args.wamit,
            mass_matrix=mass,
            origin_m=args.origin_m,
            phase_origin_m=args.phase_origin_m,
            ulen=args.ulen,
            rho=args.rho,
            g=args.g,
            water_depth_m=args.water_depth_m,
            period_column=args.period_column,
        )
    else:
        from hooksim_core.io.capytaine import read_netcdf

        db = read_netcdf(args.capytaine, mass_matrix=mass, cg_m=args.cg_m)
    path = save_database(db, args.out)
    print(f"wrote {path}: {db.n_omega} frequencies, {db.n_heading} headings, referred to the CG")
    _write_vessel(args, str(path))
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    hydro = sub.add_parser(
        "hydro",
        help="hydrodynamic database: compute (Capytaine), import (WAMIT, Capytaine), info, plot",
        description="The frequency-domain hydrodynamic database of the vessel (docs/hydro.md): added mass, "
        "radiation damping and wave excitation per frequency [rad/s] and encounter angle [deg] "
        "(0 = following, 90 = beam from starboard, 180 = head seas), and the RAOs and exciting roll "
        "moment derived from it.",
    )
    hydro.set_defaults(handler=lambda args: hydro.print_help() or 0)
    commands = hydro.add_subparsers(title="hydro commands", metavar="COMMAND")

    def vessel_arg(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--vessel",
            metavar="FILE",
            help="vessel file (hooksim-vessel/1 TOML); default: the case-study vessel",
        )

    def db_arg(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--db",
            metavar="FILE.npz",
            help="database (hooksim-hydro/1 npz); default: the one the vessel file names in "
            "[hydrodynamics] database_file (the case study's without --vessel)",
        )

    def write_vessel_arg(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--write-vessel",
            action="store_true",
            help="also set [hydrodynamics] database_file of the --vessel file to the database written "
            "(relative to the vessel file; the rest of the file is kept)",
        )

    def radii_arg(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--radii-m",
            nargs=3,
            type=positive_float,
            metavar=("RXX", "RYY", "RZZ"),
            help="dry radii of gyration about the CG for the mass matrix [m]; default: the vessel file's "
            "mass.radii_of_gyration_m",
        )

    compute = commands.add_parser(
        "compute",
        help="solve radiation and diffraction with Capytaine and write a database (needs hooksim[hydro])",
        description="Mesh the hull (with a lid against irregular frequencies), solve the radiation (6 DOF) "
        "and diffraction problems with Capytaine for every frequency and heading, and write the database "
        "referred to the CG.  Needs the optional hydro extra: pip install 'hooksim[hydro]'.  Prints one "
        "progress line per frequency on stderr.",
    )
    vessel_arg(compute)
    compute.add_argument("--out", required=True, metavar="DB.npz", help="database file to write (npz)")
    write_vessel_arg(compute)
    compute.add_argument(
        "--hull",
        default="vessel",
        metavar="vessel|parametric|FILE",
        help="hull geometry: 'vessel' = the vessel file's [hull] offsets if it names one, else the "
        "parametric hull; 'parametric' = a box-like hull with bilge radius and fined ends of the vessel's "
        "L, B, T, displacement and KM = KG + GM; or a hooksim-offsets/1 file (default: vessel)",
    )
    compute.add_argument(
        "--omega-min", type=positive_float, default=0.2, help="lowest frequency [rad/s] (0.2)"
    )
    compute.add_argument(
        "--omega-max", type=positive_float, default=2.0, help="highest frequency [rad/s] (2.0)"
    )
    compute.add_argument(
        "--n-omega", type=int, default=46, help="number of evenly spaced frequencies [-] (46)"
    )
    compute.add_argument(
        "--headings-deg",
        default=DEFAULT_HEADINGS,
        metavar="START:STOP:STEP|LIST",
        help="encounter angles [deg], start:stop:step with stop excluded, or a comma list "
        f"({DEFAULT_HEADINGS})",
    )
    compute.add_argument(
        "--panel-size-m",
        type=positive_float,
        default=2.0,
        help="target panel edge length of the mesh [m] (2.0)",
    )
    compute.add_argument("--no-lid", action="store_true", help="no lid (irregular frequencies stay in)")
    compute.add_argument(
        "--cg-from",
        choices=("gm", "kg"),
        default="gm",
        help="CG height: 'gm' = where the mesh's roll stiffness equals m g GM of the vessel, 'kg' = the "
        "vessel's KG [m] (default gm)",
    )
    compute.add_argument("--rho", type=positive_float, default=1025.0, help="water density [kg/m^3] (1025)")
    radii_arg(compute)
    compute.add_argument(
        "--quiet", action="store_true", help="no progress lines (and Capytaine's warnings off)"
    )
    compute.set_defaults(handler=cmd_compute)

    info = commands.add_parser(
        "info",
        help="grids and key numbers of a database [rad/s, deg, m/m, deg/m]",
        description="Print the frequency [rad/s] and heading [deg] grids and the key numbers: heave RAO at "
        "the lowest frequency in head seas [m/m], roll natural frequency sqrt(C44 / (I44 + A44)) [rad/s], "
        "roll RAO peak in beam seas [deg/m].",
    )
    db_arg(info)
    vessel_arg(info)
    add_roll_linearisation_arg(info)
    info.add_argument("--json", action="store_true", help="print JSON (SI units; deep water as null)")
    info.set_defaults(handler=cmd_info)

    plot = commands.add_parser(
        "plot",
        help="draw the RAOs per DOF and heading (PNG)",
        description="Draw |RAO| of the six DOFs at the CG [m/m, deg/m], the exciting roll moment [MN m/m] "
        "and the roll added inertia and damping against the wave frequency [rad/s], one curve per heading.",
    )
    db_arg(plot)
    vessel_arg(plot)
    add_roll_linearisation_arg(plot)
    plot.add_argument("--out", required=True, metavar="FILE.png", help="image to write")
    plot.add_argument(
        "--headings-deg",
        default=PLOT_HEADINGS,
        metavar="LIST|START:STOP:STEP",
        help=f"encounter angles to draw [deg] ({PLOT_HEADINGS})",
    )
    plot.set_defaults(handler=cmd_plot)

    imp = commands.add_parser(
        "import",
        help="convert WAMIT (.1/.3/.hst) or Capytaine NetCDF results into a database",
        description="Read another solver's results, convert them to our conventions (e^{-i w t}, SI units, "
        "referred to the CG) and write a hooksim-hydro/1 database.  The mass matrix comes from the vessel "
        "(mass and dry radii of gyration).",
    )
    source = imp.add_mutually_exclusive_group(required=True)
    source.add_argument("--wamit", metavar="STEM", help="WAMIT files STEM.1, STEM.3 and STEM.hst")
    source.add_argument("--capytaine", metavar="FILE.nc", help="Capytaine NetCDF (needs hooksim[hydro])")
    imp.add_argument("--out", required=True, metavar="DB.npz", help="database file to write (npz)")
    vessel_arg(imp)
    write_vessel_arg(imp)
    radii_arg(imp)
    imp.add_argument(
        "--origin-m",
        nargs=3,
        type=finite_float,
        default=(0.0, 0.0, 0.0),
        metavar=("X", "Y", "Z"),
        help="WAMIT's body origin in the ship frame, relative to the CG [m] (default 0 0 0)",
    )
    imp.add_argument(
        "--phase-origin-m",
        nargs=2,
        type=finite_float,
        metavar=("X", "Y"),
        help="WAMIT's global origin (phase reference) in the ship frame [m] (default: the body origin)",
    )
    imp.add_argument(
        "--cg-m",
        nargs=3,
        type=finite_float,
        metavar=("X", "Y", "Z"),
        help="the CG in Capytaine's coordinates (z = 0 on the free surface) [m]; default: the dataset's "
        "center_of_mass",
    )
    imp.add_argument("--ulen", type=positive_float, default=1.0, help="WAMIT's length scale ULEN [m] (1)")
    imp.add_argument(
        "--rho", type=positive_float, default=1025.0, help="water density of the run [kg/m^3] (1025)"
    )
    imp.add_argument("--g", type=positive_float, default=9.80665, help="gravity of the run [m/s^2] (9.80665)")
    imp.add_argument(
        "--water-depth-m", type=positive_float, default=math.inf, help="water depth of the run [m] (deep)"
    )
    imp.add_argument(
        "--period-column",
        choices=("period", "omega"),
        default="period",
        help="what WAMIT's first column holds: the period [s] or omega [rad/s] (default period)",
    )
    imp.set_defaults(handler=cmd_import)
