"""The hull as transverse sections: the ``Hull``, its validity checks, and :func:`make_hull` from arrays.

A hull is a set of transverse sections (stations) along the ship; each section is a polyline of (y, z) points
in metres, either a half section (y >= 0, keel to deck edge, mirrored) or a full closed contour.  The file
format ``hooksim-offsets/1`` is read and written by :mod:`hooksim_core.io.offsets`.

Coordinates of the hull (sections, x): x forward from any origin (conventionally the aft perpendicular), y to
port, z up from the baseline.  Only differences of x matter to the hydrostatics: the ship's CG is placed above
the centre of buoyancy of the upright ship (see :mod:`hooksim_core.hydro.hydrostatics`).

Every defect raises :class:`~hooksim_core.errors.InputError` with one line that names what is wrong (and, read
from a file, the file and the line).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError

SECTION_KINDS = ("symmetric", "full")
MIN_STATIONS = 2
MIN_POINTS = {"symmetric": 2, "full": 4}  # a full contour: a triangle plus its closing point
CLOSE_TOL_M = 1.0e-6  # a full contour is closed when its last point is within this of its first [m]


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


def format_number(x: float) -> str:
    """``x`` as messages quote it: every digit (repr), or nan/inf."""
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


def check_section(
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
                f"{line_of(i)}{what}: half-breadth y = {format_number(points[i, 0])} is negative: "
                f"a symmetric section gives the port side only, y >= 0 [{unit}] "
                "(use 'sections full' for a whole contour)"
            )
        if points[0, 0] != 0.0:
            raise InputError(
                f"{line_of(0)}{what} does not start on the centreline: y = {format_number(points[0, 0])}, "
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
                f"{line_of(n - 1)}{what} is not closed: its last point ({format_number(points[-1, 0])}, "
                f"{format_number(points[-1, 1])}) is {gap:.6g} {unit} from its first "
                f"({format_number(points[0, 0])}, "
                f"{format_number(points[0, 1])}); a full section must end where it starts"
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


def build_hull(
    name: str,
    source: str,
    symmetric: bool,
    x: npt.NDArray[np.float64],
    sections: Sequence[npt.NDArray[np.float64]],
) -> Hull:
    """The ``Hull`` of checked sections (:func:`check_section`) at stations ``x`` [m], shape (n,); each
    section an (m, 2) array of (y, z) [m]; ``source`` names where they came from (a file, or ``name``)."""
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
            f"{name}: station {i} at x = {format_number(x[i])} does not follow station {i - 1} at "
            f"x = {format_number(x[i - 1])}: stations must be strictly ascending in x [m]"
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
        check_section(
            pts,
            symmetric,
            where=lambda i: f"point {i}",
            what=f"station {k} (x = {format_number(x[k])})",
            line_of=lambda i: f"{name}: ",
        )
        sections.append(pts)
    return build_hull(name, name, symmetric, x, sections)


# --------------------------------------------------------------------------------------------------------
# The file format
# --------------------------------------------------------------------------------------------------------
