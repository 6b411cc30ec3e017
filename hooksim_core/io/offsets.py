"""The offsets file format ``hooksim-offsets/1``: reading it into a :class:`~hooksim_core.hydro.hull.Hull`
and writing one.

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

Every defect raises :class:`~hooksim_core.errors.InputError` with one line that names the file, the line and
what is wrong, e.g.::

    hull.offsets: line 12: station 40.0 does not start on the centreline: y = 0.5, must be 0 [m] ...
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from hooksim_core.errors import InputError, read_text
from hooksim_core.hydro.hull import (
    MIN_STATIONS,
    SECTION_KINDS,
    Hull,
    build_hull,
    check_section,
    format_number,
)

OFFSETS_FORMAT = "hooksim-offsets/1"


UNITS_TO_M = {"m": 1.0, "mm": 1.0e-3}


_DOC = "see docs/hull-format.md"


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
                f"station {format_number(x)} does not follow station {format_number(prev_x)} "
                f"(line {prev_line}): stations must be strictly ascending in x (forward)",
            )
        pts = np.array([(y, z) for _, y, z in rows], dtype=float).reshape(-1, 2)
        lines = [r[0] for r in rows]

        def where(i: int, lines: list[int] = lines) -> str:
            return f"(line {lines[i]})" if i < len(lines) else "(deck)"

        def line_of(i: int, lines: list[int] = lines, lineno: int = lineno) -> str:
            return f"{source}: line {lines[i] if i < len(lines) else lineno}: "

        check_section(
            pts,
            symmetric,
            where=where,
            what=f"station {format_number(x)}",
            line_of=line_of,
            unit=unit_name,
            metres_per_unit=units,
        )
        sections.append(pts * units)
    return build_hull(name or Path(source).stem, source, symmetric, xs, sections)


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
