"""The hull as an offsets table: the plain-text format ``hooksim-offsets/1``, its loader, the ``Hull``.

A hull is a set of transverse sections (stations) along the ship; each section is a polyline of (y, z) points
in metres.  The format is documented field by field in ``docs/hull-format.md``; the embedded case study
(``hooksim_core/data/case_study_hull.offsets``, written by ``tools/make_case_study_hull.py``) is the example::

    hooksim-offsets/1
    name  box barge                # optional
    units m                        # m or mm
    sections symmetric             # symmetric: half-breadths y >= 0, keel to deck edge; full: closed contours
    station 0.0                    # x [m], strictly ascending
      0.0   0.0                    # y z: half-breadth, height above the baseline
      10.0  0.0
      10.0  8.0                    # deck edge; the deck closes the section straight across
    station 100.0
      ...

Coordinates of the hull (sections, x): x forward from any origin (conventionally the aft perpendicular), y to
port, z up from the baseline.  Only differences of x matter to the hydrostatics: the ship's CG is placed above
the centre of buoyancy of the upright ship (see :mod:`hooksim_core.hydro.hydrostatics`).

Every defect raises :class:`~hooksim_core.errors.InputError` with one line that names the file, the line and
what is wrong, e.g.::

    hull.offsets: line 12: station 40.0 does not start on the centreline: y = 0.5, must be 0 [m] ...
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError, read_text

OFFSETS_FORMAT = "hooksim-offsets/1"
UNITS_TO_M = {"m": 1.0, "mm": 1.0e-3}
SECTION_KINDS = ("symmetric", "full")
MIN_STATIONS = 2
MIN_POINTS = {"symmetric": 2, "full": 4}  # a full contour: a triangle plus its closing point
CLOSE_TOL_M = 1.0e-6  # a full contour is closed when its last point is within this of its first [m]
_DOC = "see docs/hull-format.md"


@dataclass(frozen=True, eq=False)
class Hull:
    """A hull described by transverse sections (SI units, baseline coordinates).

    Attributes
    ----------
    name : str
    source : str
        The file it was read from (for messages), or a description.
    symmetric : bool
        True: each section was given as a half section (port side, y >= 0, keel to deck edge) and is mirrored
        about the centre plane; False: each section is a full closed contour.
    x_m : np.ndarray, shape (n_st,)
        Station positions, strictly ascending [m] (x forward; any origin, conventionally the AP).
    sections_yz_m : tuple of np.ndarray, each of shape (n_points_i, 2)
        The sections as given: columns (y, z) [m], y to port, z up from the baseline.
    polygons_yz_m : np.ndarray, shape (n_st, n_vertices, 2)
        Each section as a closed polygon, counter-clockwise in (y, z) (seen from aft), the last vertex
        equal to the first; shorter polygons are padded by repeating their closing vertex (zero-length
        edges) [m].
        A half section is closed by its mirror image and the straight deck line between the two deck edges.
    deck_edges_yz_m : np.ndarray, shape (n_st, 2, 2)
        The deck edges of each section, [starboard, port] x (y, z) [m]: the last point of a half section and
        its mirror image; for a full contour the outermost vertices at the section's greatest height.
    """

    name: str
    source: str
    symmetric: bool
    x_m: npt.NDArray[np.float64] = field(repr=False)
    sections_yz_m: tuple[npt.NDArray[np.float64], ...] = field(repr=False)
    polygons_yz_m: npt.NDArray[np.float64] = field(repr=False)
    deck_edges_yz_m: npt.NDArray[np.float64] = field(repr=False)

    @property
    def n_stations(self) -> int:
        return int(self.x_m.size)

    @property
    def length_m(self) -> float:
        """Distance from the first to the last station [m]."""
        return float(self.x_m[-1] - self.x_m[0])

    @property
    def depth_m(self) -> float:
        """Highest point of the hull above the baseline [m]."""
        return float(self.polygons_yz_m[:, :, 1].max())

    @property
    def max_breadth_m(self) -> float:
        """Greatest breadth of any section [m]."""
        y = self.polygons_yz_m[:, :, 0]
        return float((y.max(axis=1) - y.min(axis=1)).max())


# --------------------------------------------------------------------------------------------------------
# Geometry checks (shared by the file loader and by make_hull)
# --------------------------------------------------------------------------------------------------------


def _first_self_intersection(points: npt.NDArray[np.float64], closed: bool) -> tuple[int, int] | None:
    """Indices (i, j), i < j, of two edges (edge i joins point i and i + 1) that intersect, or None.

    Non-adjacent edges must not touch; adjacent edges share their common point but must not fold back onto
    each other (collinear, opposite directions).  For a closed contour (last point = first) the last and the
    first edge are adjacent too.  Zero-length edges are ignored.  Vectorised over all pairs of edges.
    """
    p, q = points[:-1], points[1:]
    n = len(p)
    if n < 2:
        return None
    d = q - p
    i, j = np.triu_indices(n, k=1)
    live = np.any(d[i] != 0.0, axis=1) & np.any(d[j] != 0.0, axis=1)
    adjacent = (j == i + 1) | (closed & (i == 0) & (j == n - 1))

    def orient(
        a: npt.NDArray[np.float64], b: npt.NDArray[np.float64], c: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]:
        return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])

    def within(
        a: npt.NDArray[np.float64], b: npt.NDArray[np.float64], c: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.bool_]:
        """c on the segment ab, if collinear."""
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        return np.all((lo <= c) & (c <= hi), axis=1)

    pi, qi, pj, qj = p[i], q[i], p[j], q[j]
    d1, d2, d3, d4 = orient(pj, qj, pi), orient(pj, qj, qi), orient(pi, qi, pj), orient(pi, qi, qj)
    proper = (d1 * d2 < 0.0) & (d3 * d4 < 0.0)
    touch = (
        ((d1 == 0.0) & within(pj, qj, pi))
        | ((d2 == 0.0) & within(pj, qj, qi))
        | ((d3 == 0.0) & within(pi, qi, pj))
        | ((d4 == 0.0) & within(pi, qi, qj))
    )
    cross = d[i, 0] * d[j, 1] - d[i, 1] * d[j, 0]
    fold = (cross == 0.0) & (np.sum(d[i] * d[j], axis=1) < 0.0)
    hit = live & np.where(adjacent, fold, proper | touch)
    if not hit.any():
        return None
    k = int(np.argmax(hit))
    return int(i[k]), int(j[k])


def _fmt(x: float) -> str:
    return repr(float(x)) if math.isfinite(x) else str(x)


def _signed_area(poly: npt.NDArray[np.float64]) -> float:
    y, z = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(y[:-1] * z[1:] - y[1:] * z[:-1]))


def _closed_polygon(points: npt.NDArray[np.float64], symmetric: bool) -> npt.NDArray[np.float64]:
    """The section as a closed counter-clockwise polygon (last vertex = first)."""
    if symmetric:
        port = points
        starboard = points[::-1] * np.array([-1.0, 1.0])
        if port[0, 0] == 0.0:  # the keel point lies on the centreline: do not repeat it
            starboard = starboard[:-1]
        # starboard side from its deck edge down to the keel, port side up to its deck edge, deck back across
        poly = np.concatenate([starboard, port, starboard[:1]])
    else:
        poly = np.array(points, dtype=float)
        poly[-1] = poly[0]
        if _signed_area(poly) < 0.0:
            poly = poly[::-1].copy()
    return poly


def _deck_edges(points: npt.NDArray[np.float64], symmetric: bool) -> npt.NDArray[np.float64]:
    if symmetric:
        y, z = points[-1]
        return np.array([[-y, z], [y, z]])
    top = points[:, 1].max()
    at_top = points[points[:, 1] >= top - 1.0e-3]
    return np.array([at_top[np.argmin(at_top[:, 0])], at_top[np.argmax(at_top[:, 0])]])


def _check_section(
    points: npt.NDArray[np.float64],
    symmetric: bool,
    where: Callable[[int], str],
    what: str,
    line_of: Callable[[int], str],
    unit: str = "m",
    metres_per_unit: float = 1.0,
) -> None:
    """Raise InputError for the first defect of one section.

    ``points`` are in the file's unit ``unit`` (``metres_per_unit`` m each), so that messages quote the
    numbers as written.  ``where(i)`` names point i of the section (a file line, or an index), ``what`` names
    the section (``station 40.0``), ``line_of(i)`` is the prefix of a message about point i.
    """
    kind = "symmetric" if symmetric else "full"
    n = len(points)
    if n < MIN_POINTS[kind]:
        need = (
            "at least 2 points (keel on the centreline, deck edge)"
            if symmetric
            else "at least 4 points (a triangle and its closing point equal to the first)"
        )
        raise InputError(
            f"{line_of(0)}{what} has {n} point{'s' if n != 1 else ''}: a {kind} section needs {need}"
        )
    if symmetric:
        negative = np.flatnonzero(points[:, 0] < 0.0)
        if negative.size:
            i = int(negative[0])
            raise InputError(
                f"{line_of(i)}{what}: half-breadth y = {_fmt(points[i, 0])} is negative: a symmetric section "
                f"gives the port side only, y >= 0 [{unit}] (use 'sections full' for a whole contour)"
            )
        if points[0, 0] != 0.0:
            raise InputError(
                f"{line_of(0)}{what} does not start on the centreline: y = {_fmt(points[0, 0])}, "
                f"must be 0 [{unit}] (a half section runs from the keel on the centreline to the deck edge)"
            )
        # the polyline together with the half deck closing it to the centreline must not cross itself
        closing = np.vstack([points, [[0.0, points[-1, 1]]]]) if points[-1, 0] != 0.0 else points
        hit = _first_self_intersection(closing, closed=False)
        if hit is not None:
            i, j = hit
            edge = (
                f"the deck line from the deck edge ({where(n - 1)}) to the centreline"
                if j >= n - 1
                else f"the segment {where(j)} to {where(j + 1)}"
            )
            raise InputError(
                f"{line_of(i)}{what} crosses itself: the segment {where(i)} to {where(i + 1)} meets {edge}; "
                "a section must be a simple polyline from keel to deck edge"
            )
    else:
        gap = float(np.hypot(*(points[-1] - points[0])))
        if gap * metres_per_unit > CLOSE_TOL_M:
            raise InputError(
                f"{line_of(n - 1)}{what} is not closed: its last point ({_fmt(points[-1, 0])}, "
                f"{_fmt(points[-1, 1])}) is {gap:.6g} {unit} from its first ({_fmt(points[0, 0])}, "
                f"{_fmt(points[0, 1])}); a full section must end where it starts"
            )
        hit = _first_self_intersection(points, closed=True)
        if hit is not None:
            i, j = hit
            raise InputError(
                f"{line_of(i)}{what} crosses itself: the segment {where(i)} to {where(i + 1)} meets the "
                f"segment {where(j)} to {where(j + 1)}; a section must be a simple closed contour"
            )
        if abs(_signed_area(points)) == 0.0:
            raise InputError(f"{line_of(0)}{what} encloses no area; a full section must enclose its hull")


def _build(
    name: str,
    source: str,
    symmetric: bool,
    x: npt.NDArray[np.float64],
    sections: Sequence[npt.NDArray[np.float64]],
) -> Hull:
    polygons = [_closed_polygon(p, symmetric) for p in sections]
    n_vertices = max(len(p) for p in polygons)
    padded = np.empty((len(polygons), n_vertices, 2))
    for i, p in enumerate(polygons):
        padded[i, : len(p)] = p
        padded[i, len(p) :] = p[-1]
    decks = np.array([_deck_edges(p, symmetric) for p in sections])
    for a in (x, padded, decks, *sections):
        a.setflags(write=False)
    return Hull(
        name=name,
        source=source,
        symmetric=symmetric,
        x_m=x,
        sections_yz_m=tuple(sections),
        polygons_yz_m=padded,
        deck_edges_yz_m=decks,
    )


def make_hull(
    x_m: Sequence[float] | npt.NDArray[np.float64],
    sections_yz_m: Sequence[Sequence[Sequence[float]] | npt.NDArray[np.float64]],
    *,
    symmetric: bool = True,
    name: str = "hull",
) -> Hull:
    """A hull from arrays (for scripts and tests), validated like a file.

    Parameters
    ----------
    x_m : sequence of float, shape (n_st,)
        Station positions, strictly ascending [m].
    sections_yz_m : sequence of arrays of shape (n_points_i, 2)
        (y, z) points of each section [m]: half sections (y >= 0, keel on the centreline first, deck edge
        last) when ``symmetric``, else closed contours (last point = first).
    symmetric : bool
    name : str

    Raises
    ------
    InputError
        As :func:`load_hull`, naming the station index and the point index instead of a file line.
    """
    x = np.array(x_m, dtype=float)
    if x.ndim != 1 or x.size < MIN_STATIONS:
        raise InputError(f"{name}: {x.size} stations: a hull needs at least {MIN_STATIONS} stations")
    if len(sections_yz_m) != x.size:
        raise InputError(f"{name}: {x.size} station positions but {len(sections_yz_m)} sections")
    if not np.all(np.isfinite(x)):
        raise InputError(f"{name}: station positions must be finite numbers [m]")
    steps = np.diff(x)
    if np.any(steps <= 0.0):
        i = int(np.argmax(steps <= 0.0)) + 1
        raise InputError(
            f"{name}: station {i} at x = {_fmt(x[i])} does not follow station {i - 1} at "
            f"x = {_fmt(x[i - 1])}: stations must be strictly ascending in x [m]"
        )
    sections = []
    for k, raw in enumerate(sections_yz_m):
        pts = np.array(raw, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise InputError(
                f"{name}: station {k}: points must have 2 columns (y, z) [m], got shape {pts.shape}"
            )
        if not np.all(np.isfinite(pts)):
            raise InputError(f"{name}: station {k}: points must be finite numbers [m]")
        _check_section(
            pts,
            symmetric,
            where=lambda i: f"point {i}",
            what=f"station {k} (x = {_fmt(x[k])})",
            line_of=lambda i: f"{name}: ",
        )
        sections.append(pts)
    return _build(name, name, symmetric, x, sections)


# --------------------------------------------------------------------------------------------------------
# The file format
# --------------------------------------------------------------------------------------------------------


def _number(token: str, source: str, lineno: int, what: str) -> float:
    try:
        value = float(token)
    except ValueError:
        raise InputError(f"{source}: line {lineno}: {what} {token!r} is not a number") from None
    if not math.isfinite(value):
        raise InputError(f"{source}: line {lineno}: {what} {token!r} is not a finite number")
    return value


def parse_offsets(text: str, source: str) -> Hull:
    """Parse the text of a ``hooksim-offsets/1`` file (``source`` names it in messages)."""
    header: tuple[int, str] | None = None
    name: str | None = None
    units: float | None = None
    unit_name = "m"
    kind: str | None = None
    stations: list[tuple[int, float, list[tuple[int, float, float]]]] = []

    def err(lineno: int, message: str) -> InputError:
        return InputError(f"{source}: line {lineno}: {message}")

    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        tokens = line.split()
        if header is None:
            if tokens[0] == OFFSETS_FORMAT and len(tokens) == 1:
                header = (lineno, tokens[0])
                continue
            if tokens[0].startswith("hooksim-offsets/"):
                raise err(
                    lineno,
                    f"{tokens[0]!r} is an unknown format version: this hooksim reads {OFFSETS_FORMAT!r} "
                    "(a newer hooksim may read this file)",
                )
            raise err(
                lineno,
                f"expected the header line {OFFSETS_FORMAT!r} before anything else, got {line!r}; {_DOC}",
            )
        key = tokens[0]
        if key == "name":
            if stations:
                raise err(lineno, "'name' must come before the first 'station'")
            name = line[len("name") :].strip() or None
            continue
        if key == "units":
            if stations:
                raise err(lineno, "'units' must come before the first 'station'")
            if len(tokens) != 2 or tokens[1] not in UNITS_TO_M:
                given = " ".join(tokens[1:]) or "nothing"
                raise err(
                    lineno,
                    f"unknown units {given!r}: allowed are {', '.join(repr(u) for u in UNITS_TO_M)} "
                    "(one word, the unit of every y, z and station x)",
                )
            units = UNITS_TO_M[tokens[1]]
            unit_name = tokens[1]
            continue
        if key == "sections":
            if stations:
                raise err(lineno, "'sections' must come before the first 'station'")
            if len(tokens) != 2 or tokens[1] not in SECTION_KINDS:
                given = " ".join(tokens[1:]) or "nothing"
                raise err(
                    lineno,
                    f"unknown section kind {given!r}: allowed are 'symmetric' (half-breadths y >= 0 from the "
                    "keel to the deck edge, mirrored) or 'full' (closed contours)",
                )
            kind = tokens[1]
            continue
        if key == "station":
            if units is None:
                raise err(
                    lineno, f"'station' before the 'units' line: give 'units m' or 'units mm' first; {_DOC}"
                )
            if kind is None:
                raise err(
                    lineno,
                    "'station' before the 'sections' line: give 'sections symmetric' or 'sections full' "
                    "first",
                )
            if len(tokens) != 2:
                raise err(lineno, f"'station' takes one number, its x position, got {line!r}")
            x = _number(tokens[1], source, lineno, "station position")
            stations.append((lineno, x, []))
            continue
        if key[0].isalpha() and key.lower() not in ("nan", "inf", "infinity"):
            raise err(
                lineno,
                f"unknown keyword {key!r}: the lines are 'name', 'units', 'sections', 'station' and "
                f"'y z' rows; {_DOC}",
            )
        # a row of offsets
        if not stations:
            raise err(lineno, f"offsets row {line!r} before the first 'station' line")
        if len(tokens) != 2:
            raise err(
                lineno,
                f"offsets row {line!r} has {len(tokens)} column{'s' if len(tokens) != 1 else ''}: "
                "expected 2 numbers, y (half-breadth or port-positive offset) and z (above the baseline)",
            )
        y = _number(tokens[0], source, lineno, "y")
        z = _number(tokens[1], source, lineno, "z")
        stations[-1][2].append((lineno, y, z))

    if header is None:
        raise InputError(f"{source}: empty file: expected the header line {OFFSETS_FORMAT!r}; {_DOC}")
    if units is None:
        raise InputError(f"{source}: missing 'units' line: give 'units m' or 'units mm'")
    if kind is None:
        raise InputError(f"{source}: missing 'sections' line: give 'sections symmetric' or 'sections full'")
    if len(stations) < MIN_STATIONS:
        raise InputError(
            f"{source}: {len(stations)} station{'s' if len(stations) != 1 else ''}: a hull needs at least "
            f"{MIN_STATIONS} 'station' blocks"
        )
    symmetric = kind == "symmetric"
    xs = np.array([s[1] for s in stations]) * units
    sections = []
    for k, (lineno, x, rows) in enumerate(stations):
        if k > 0 and not x * units > xs[k - 1]:
            prev_line, prev_x = stations[k - 1][0], stations[k - 1][1]
            raise err(
                lineno,
                f"station {_fmt(x)} does not follow station {_fmt(prev_x)} (line {prev_line}): stations "
                "must be strictly ascending in x (forward)",
            )
        pts = np.array([(y, z) for _, y, z in rows], dtype=float).reshape(-1, 2)
        lines = [r[0] for r in rows]

        def where(i: int, lines: list[int] = lines) -> str:
            return f"(line {lines[i]})" if i < len(lines) else "(deck)"

        def line_of(i: int, lines: list[int] = lines, lineno: int = lineno) -> str:
            return f"{source}: line {lines[i] if i < len(lines) else lineno}: "

        _check_section(
            pts,
            symmetric,
            where=where,
            what=f"station {_fmt(x)}",
            line_of=line_of,
            unit=unit_name,
            metres_per_unit=units,
        )
        sections.append(pts * units)
    return _build(name or Path(source).stem, source, symmetric, xs, sections)


def load_hull(path: str | os.PathLike[str], shown_as: str | None = None) -> Hull:
    """Read a ``hooksim-offsets/1`` file.

    Parameters
    ----------
    path : str or os.PathLike
        The file (the embedded case-study hull: :func:`hooksim_core.case_study.hull`).
    shown_as : str or None
        The file's name in messages and ``Hull.source`` (default: ``path`` as given).

    Returns
    -------
    Hull
        In metres, baseline coordinates.

    Raises
    ------
    InputError
        File not found or unreadable, not UTF-8, missing or unknown header, units or section kind, a row
        without exactly 2 numbers, NaN or inf, stations not strictly ascending, too few stations or points, a
        half section not starting on the centreline or with a negative half-breadth, a full section not
        closed, a section crossing itself.  The message names the file and the line.
    """
    source = os.fspath(path) if shown_as is None else shown_as
    return parse_offsets(read_text(Path(path).read_bytes, source, "an offsets file"), source)


def format_offsets(hull: Hull, *, header_comment: str = "", digits: int = 4) -> str:
    """The hull as ``hooksim-offsets/1`` text in metres (``header_comment`` lines are prefixed with '# ')."""
    lines = [f"# {c}" if c else "#" for c in header_comment.splitlines()]
    lines += [
        OFFSETS_FORMAT,
        f"name {hull.name}",
        "units m",
        f"sections {'symmetric' if hull.symmetric else 'full'}",
    ]
    for x, pts in zip(hull.x_m, hull.sections_yz_m, strict=True):
        lines.append(f"station {x:.{digits}f}")
        lines += [f"  {y:.{digits}f} {z:.{digits}f}" for y, z in pts]
    return "\n".join(lines) + "\n"
