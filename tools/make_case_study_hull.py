"""Generate the case-study hull ``hooksim_core/data/case_study_hull.offsets`` from parametric sections.

The paper gives no hull lines, only GM and the draught (docs/case-study.md reconstructs the main dimensions).
This script makes a plausible heavy-lift hull of those dimensions: L_pp 150 m, B 27.5 m, design draught
T 9.0 m, depth to the (flat, uncambered) deck D 14.5 m (freeboard 5.5 m), 41 stations from the AP (x = 0)
to the FP (x = 150 m), half sections (port side) from the keel on the centreline to the deck edge.

How each section is made (``section()``):

* a flat bottom from the keel on the centreline to the half-width f at the keel height z_k;
* a super-elliptic bilge (|dy / a|^m + |dz / c|^m = 1), tangent to the bottom at (f, z_k) and vertical at its
  top (b_c, z_c = z_k + c), a = b_c - f; in the parallel midbody a circle of radius 2.2 m (m = 2), towards the
  ends m -> 1.1 (nearly V-shaped);
* a side y(z) = b_c + (b_deck - b_c) t^1.3, t = (z - z_c) / (D - z_c), from the bilge (vertical tangent) to
  the deck edge (b_deck, D): vertical in the midbody, flaring out at the ends; it is smooth through the
  waterline, and the offsets are placed at z = T +- 0.75 m, T +- 2.25 m, ... so that no vertex (knuckle)
  lies near the waterline (a knuckle at the waterline would bend the GZ curve at small heel).

Along the ship, xi runs from 0 at the ends of the parallel midbody (x = 62.0 ... 79.0 m) to 1 at the AP or
FP: b_c = B/2 (1 - xi^n_b), f = (B/2 - 2.2)(1 - xi^n_f), c = 2.2 + (0.5 (T - z_k) - 2.2) xi^0.5,
m = 2 - 0.9 xi, z_k = a keel rise (a 4 m cut-up at the AP, a 1 m rounded forefoot), and b_deck =
B/2 (1 - k xi^n_d) (a wide transom, 0.9 B at the deck at the AP; a flared bow, 0.5 B at the FP).  The
exponents are in ``AFT`` and ``FORE``.

The parameters were chosen by hand for a body plan that looks like a 20-knot heavy-lift ship (block
coefficient 0.63, waterplane coefficient 0.76, LCB 0.7 % L aft of amidships, marked flare at both ends), and
then the forward end of the parallel midbody was adjusted (to 0.1 m) until the hull displaces 24,000 t of
seawater (1025 kg/m^3) at the paper's draught of 9.01 m (23,970 t at 9.0 m).  With that flare the classic
results hold: a wave crest amidships lowers the righting lever, a trough raises it
(``tests/test_hull_lever_table.py``).  The vessel's KG and GZ curve are computed from this file by
``tools/make_case_study_gz.py``.  Offsets are written to 0.1 mm.

Usage::

    python tools/make_case_study_hull.py            # print the offsets file
    python tools/make_case_study_hull.py --write    # write hooksim_core/data/case_study_hull.offsets
    python tools/make_case_study_hull.py --check    # exit 1 if the shipped file is not the generated one
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from hooksim_core.case_study import HULL_FILE as CASE_STUDY_HULL_FILE  # noqa: E402
from hooksim_core.hydro.hull import make_hull  # noqa: E402
from hooksim_core.io.offsets import format_offsets  # noqa: E402

HULL_FILE = REPO / "hooksim_core" / "data" / CASE_STUDY_HULL_FILE

LENGTH_PP_M = 150.0
BREADTH_M = 27.5
DRAUGHT_M = 9.0  # design waterline: the side offsets are placed symmetrically about it
DEPTH_M = 14.5  # baseline to the deck edge
N_STATIONS = 41
BILGE_M = 2.2  # bilge radius of the parallel midbody
RUN_END_M = 62.0  # aft end of the parallel midbody (x from the AP)
ENTRANCE_START_M = 79.0  # forward end of the parallel midbody
N_BILGE_POINTS = 10
SIDE_SPACING_M = 1.5  # vertical spacing of the side offsets, at DRAUGHT_M +- 0.75, +- 2.25, ... [m]
SIDE_EXPONENT = 1.3
BILGE_HEIGHT_FRACTION = 0.5  # bilge height c at the very ends, as a fraction of the local draught T - z_k
M_END = 1.1

AFT = {"n_b": 2.0, "n_f": 0.5, "keel_rise_m": 4.0, "n_rise": 2.0, "deck_k": 0.1, "n_deck": 3.0}
FORE = {"n_b": 1.6, "n_f": 0.3, "keel_rise_m": 1.0, "n_rise": 6.0, "deck_k": 0.5, "n_deck": 2.5}


def section(b_c: float, f: float, c: float, m: float, z_keel: float, b_deck: float) -> np.ndarray:
    """Half section (y, z) [m] from the keel on the centreline to the deck edge (see the module doc)."""
    z_c = z_keel + c
    pts = [(0.0, z_keel)]
    if f > 1e-9:
        pts.append((f, z_keel))
    a = b_c - f
    if a > 1e-9:
        for t in np.linspace(0.0, 0.5 * math.pi, N_BILGE_POINTS + 1)[1:]:
            pts.append((f + a * math.sin(t) ** (2.0 / m), z_keel + c - c * math.cos(t) ** (2.0 / m)))
    else:
        pts.append((f, z_c))
    levels = [DRAUGHT_M + SIDE_SPACING_M * (k + 0.5) for k in range(-8, 8)]
    for z in [z for z in levels if z_c + 0.3 < z < DEPTH_M - 0.3] + [DEPTH_M]:
        t = (z - z_c) / (DEPTH_M - z_c)
        pts.append((b_c + (b_deck - b_c) * t**SIDE_EXPONENT, z))
    p = np.array(pts)
    keep = [0] + [i for i in range(1, len(p)) if np.hypot(*(p[i] - p[i - 1])) > 1e-9]
    return p[keep]


def section_parameters(x: float) -> tuple[float, float, float, float, float, float]:
    """(b_c, f, c, m, z_keel, b_deck) [m, m, m, -, m, m] of the section at x from the AP [m]."""
    half = 0.5 * BREADTH_M
    if RUN_END_M <= x <= ENTRANCE_START_M:
        return half, half - BILGE_M, BILGE_M, 2.0, 0.0, half
    if x < RUN_END_M:
        xi, end = (RUN_END_M - x) / RUN_END_M, AFT
    else:
        xi, end = (x - ENTRANCE_START_M) / (LENGTH_PP_M - ENTRANCE_START_M), FORE
    b_c = half * (1.0 - xi ** end["n_b"])
    f = min((half - BILGE_M) * (1.0 - xi ** end["n_f"]), b_c)
    z_keel = end["keel_rise_m"] * xi ** end["n_rise"]
    c = BILGE_M + (BILGE_HEIGHT_FRACTION * (DRAUGHT_M - z_keel) - BILGE_M) * xi**0.5
    m = 2.0 - (2.0 - M_END) * xi
    b_deck = max(b_c, half * (1.0 - end["deck_k"] * xi ** end["n_deck"]))
    return b_c, f, c, m, z_keel, b_deck


def offsets_text() -> str:
    """The generated offsets file."""
    x = np.linspace(0.0, LENGTH_PP_M, N_STATIONS)
    sections = [np.round(section(*section_parameters(xi)), 4) + 0.0 for xi in x]
    hull = make_hull(x, sections, symmetric=True, name="case-study heavy-lift hull (parametric, OMAE 2014)")
    header = "\n".join(
        [
            "hooksim hull offsets: the case-study heavy-lift hull (docs/case-study.md), parametric.",
            "Generated by tools/make_case_study_hull.py (do not edit by hand; regenerate with --write).",
            f"L_pp {LENGTH_PP_M} m (stations from the AP, x = 0, to the FP), B {BREADTH_M} m, "
            f"depth to the deck {DEPTH_M} m,",
            f"{N_STATIONS} stations, half sections (port side), keel on the centreline to the deck edge.",
            "Displaces 24,000 t of seawater (1025 kg/m^3) at 9.01 m draught; format: docs/hull-format.md.",
        ]
    )
    return format_offsets(hull, header_comment=header, digits=4)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--write", action="store_true", help=f"write {HULL_FILE.name}")
    group.add_argument("--check", action="store_true", help=f"check that {HULL_FILE.name} is current")
    args = parser.parse_args(argv)
    text = offsets_text()
    if not (args.write or args.check):
        sys.stdout.write(text)
        return 0
    if args.check:
        current = HULL_FILE.read_text(encoding="utf-8") if HULL_FILE.exists() else ""
        if current != text:
            print(f"{HULL_FILE}: not current; run {sys.argv[0]} --write")
            return 1
        return 0
    HULL_FILE.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
