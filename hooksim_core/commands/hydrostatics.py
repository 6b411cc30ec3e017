"""``hooksim hydrostatics``: upright hydrostatics and GZ curves of the vessel's hull (calm water, waves)."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from hooksim_core.cli import bounded_float, finite_float, positive_float, print_json
from hooksim_core.errors import InputError

if TYPE_CHECKING:  # numpy is imported when the command runs
    import numpy.typing as npt


def _plot(path: str, summary: dict, vessel_name: str) -> None:
    from hooksim_core.analyses.plots import pyplot, save_figure

    plt = pyplot()

    wave = summary["wave"]
    fig, ax = plt.subplots(figsize=(8.0, 5.0))
    heel = summary["gz"]["heel_deg"]
    ax.plot(heel, summary["gz"]["gz_m"], "k-", lw=2.0, label="calm water")
    ax.plot(
        heel,
        wave["gz_crest_amidships_m"],
        "r--",
        label=f"wave crest amidships (H = {wave['height_m']:.2f} m)",
    )
    ax.plot(
        heel,
        wave["gz_trough_amidships_m"],
        "b-.",
        label=f"wave trough amidships (H = {wave['height_m']:.2f} m)",
    )
    deck = summary["deck_edge_immersion_deg"]
    if deck is not None:
        ax.axvline(deck, color="0.5", ls=":", lw=1.0, label=f"deck-edge immersion {deck:.1f} deg (calm)")
    ax.axhline(0.0, color="0.3", lw=0.5)
    ax.set_xlabel("heel angle phi [deg] (starboard down)")
    ax.set_ylabel("righting lever GZ about the CG [m]")
    ax.set_title(
        f"{vessel_name}\nGM {summary['gm_m']:.3f} m, KG {summary['kg_m']:.3f} m, "
        f"{summary['displacement_t']:.0f} t; wave length L = {wave['length_m']:.1f} m",
        fontsize=9,
    )
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    save_figure(fig, path)


def cmd_hydrostatics(args: argparse.Namespace) -> int:
    import numpy as np

    from hooksim_core.case_study import load_vessel_data
    from hooksim_core.hydro.hydrostatics import gz_curve, lever_in_wave
    from hooksim_core.io.offsets import load_hull
    from hooksim_core.waves.seaway import MAX_STEEPNESS

    data = load_vessel_data(args.vessel)
    vessel = data.vessel
    hull = load_hull(args.hull) if args.hull else data.hull()
    if hull is None:
        raise InputError(
            f'{args.vessel}: no [hull] table: give the hull as [hull] offsets_file = "<file>.offsets" '
            "(relative to the vessel file; see docs/hull-format.md) or --hull FILE"
        )
    height = args.wave_height_m if args.wave_height_m is not None else vessel.length_pp_m / 25.0
    if height < 0.0:
        raise InputError(f"--wave-height-m {height}: must be >= 0 [m]")
    if height > MAX_STEEPNESS * vessel.length_pp_m:
        raise InputError(
            f"--wave-height-m {height:g}: at most L_pp / 7 = {MAX_STEEPNESS * vessel.length_pp_m:.3g} [m] "
            "(a steeper wave of length L_pp breaks)"
        )
    curve = gz_curve(hull, vessel, args.heel_max_deg, args.heel_step_deg, free_trim=not args.fixed_trim)
    fc = curve.condition
    up = fc.upright
    gz_max, gz_max_heel = curve.maximum()
    amidships = 0.5 * (hull.x_m[0] + hull.x_m[-1]) - fc.lcg_m  # from the CG, forward
    crest, trough = (
        lever_in_wave(hull, vessel, curve.heel_rad, height, x_c, free_trim=not args.fixed_trim)
        for x_c in (amidships, amidships + 0.5 * vessel.length_pp_m)
    )
    deck = curve.deck_edge_immersion_rad

    def r(values: npt.ArrayLike, digits: int = 4) -> list[float]:
        return [round(float(v), digits) + 0.0 for v in np.asarray(values)]

    summary = {
        "vessel": vessel.name,
        "hull": hull.source,
        "displacement_t": up.displacement_t,
        "draught_m": up.draught_m,
        "lcb_m": up.lcb_m,
        "kb_m": up.kb_m,
        "bm_m": up.bm_m,
        "km_m": up.km_m,
        "kg_m": vessel.kg_m,
        "gm_m": fc.gm_m,
        "gm_vessel_file_m": vessel.gm_m,
        "waterplane_area_m2": up.waterplane_area_m2,
        "lcf_m": up.lcf_m,
        "bml_m": up.bml_m,
        "block_coefficient": up.block_coefficient,
        "free_trim": curve.free_trim,
        "deck_edge_immersion_deg": None if math.isnan(deck) else math.degrees(deck),
        "gz_max_m": gz_max,
        "gz_max_heel_deg": math.degrees(gz_max_heel),
        "gz": {"heel_deg": r(curve.heel_deg, 6), "gz_m": r(curve.gz_m)},
        "wave": {
            "length_m": vessel.length_pp_m,
            "height_m": height,
            "crest_amidships_from_cg_m": amidships,
            "gz_crest_amidships_m": r(crest),
            "gz_trough_amidships_m": r(trough),
        },
    }
    if args.plot:
        _plot(args.plot, summary, vessel.name)
    if args.json:
        print_json(summary)
        return 0
    print(f"{vessel.name}; hull {hull.source}")
    print(
        f"  displacement {up.displacement_t:.1f} t at draught {up.draught_m:.3f} m (even keel), "
        f"Cb {up.block_coefficient:.3f}, LCB {up.lcb_m:.2f} m"
    )
    print(
        f"  KB {up.kb_m:.3f} m, BM {up.bm_m:.3f} m, KM {up.km_m:.3f} m, KG {vessel.kg_m:.3f} m, "
        f"GM {fc.gm_m:.3f} m (vessel file: {vessel.gm_m:.3f} m)"
    )
    deck_text = "beyond the curve" if math.isnan(deck) else f"{math.degrees(deck):.1f} deg"
    print(
        f"  deck-edge immersion {deck_text}, GZ max {gz_max:.3f} m at {math.degrees(gz_max_heel):.1f} deg, "
        f"{'free trim' if curve.free_trim else 'fixed trim'}"
    )
    print(f"  heel [deg]   GZ calm [m]   crest / trough amidships, H = {height:.2f} m [m]")
    for h, g, c, t in zip(curve.heel_deg, curve.gz_m, crest, trough, strict=True):
        print(f"  {h:9.2f}   {g:11.4f}   {c:8.4f} / {t:.4f}")
    if args.plot:
        print(f"plot written to {args.plot}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "hydrostatics",
        help="hydrostatics and GZ curves of the vessel's hull [m, t, deg]",
        description="Upright hydrostatics of the vessel's hull at the draught where it displaces the "
        "vessel's mass (displacement [t], KB, BM, KM [m], GM = KM - KG [m]), the calm-water GZ curve about "
        "the CG with displacement balanced at every heel, and the GZ curves with a wave crest and a wave "
        "trough amidships (a static wave of length L_pp, the equivalent wave of the lever table).",
    )
    p.add_argument(
        "--vessel", metavar="FILE", help="vessel file (hooksim-vessel/1 TOML); default: the case-study vessel"
    )
    p.add_argument(
        "--hull",
        metavar="FILE",
        help="hull offsets file (hooksim-offsets/1); default: the vessel file's [hull] offsets_file",
    )
    p.add_argument(
        "--heel-max-deg", type=positive_float, default=60.0, help="largest heel of the curves [deg]"
    )
    p.add_argument(
        "--heel-step-deg",
        type=bounded_float(0.1, 89.0, "deg"),
        default=2.5,
        help="heel step of the curves [deg], 0.1 .. 89",
    )
    p.add_argument(
        "--wave-height-m",
        type=finite_float,
        default=None,
        help="crest-to-trough height of the wave of length L_pp for the crest/trough curves [m], "
        "0 .. L_pp / 7 (default: L_pp / 25)",
    )
    p.add_argument(
        "--fixed-trim", action="store_true", help="balance sinkage only, no free trim (default: free trim)"
    )
    p.add_argument("--json", action="store_true", help="print JSON (SI units: t, m, m^2; angles in deg)")
    p.add_argument(
        "--plot", metavar="FILE.png", help="draw the calm-water, crest and trough GZ curves to FILE.png"
    )
    p.set_defaults(handler=cmd_hydrostatics)
