"""Readers for WAMIT's numeric output files: ``.1`` (added mass, damping), ``.3`` (excitation), ``.4``
(motion RAOs) and ``.hst`` (hydrostatic stiffness), into :class:`~hooksim_core.hydro.database.HydroDatabase`.

The files (WAMIT User Manual, chapters 3 and 5) are whitespace-separated numbers, one record a line::

    .1    PER  I  J  Abar_ij  Bbar_ij        (PER = -1: zero frequency, PER = 0: infinite: PER I J Abar)
    .3    PER  BETA  I  Mod  Pha  Re  Im    (exciting force; .3fk/.3sc have the same layout)
    .4    PER  BETA  I  Mod  Pha  Re  Im    (motions)
    .hst  I  J  Cbar_ij

PER is the period [s] (WAMIT's default IPEROUT = 1; ``period_column="omega"`` reads it as w [rad/s]),
BETA the wave heading [deg] (direction of propagation from +x towards +y: our encounter angle),
I, J the modes 1-6 (surge, sway, heave, roll, pitch, yaw about the body origin); A_ij is the force in
mode I due to the motion of mode J.  WAMIT omits coefficients that vanish by symmetry: an absent (I, J)
is zero, but every period must list the same set (a shorter period means a truncated file).

Conversions on input:

- Non-dimensionalisation with the length ULEN = L, density rho, gravity g and wave amplitude A = 1 m.
  With r the number of rotational modes among the indices (0, 1 or 2), fixed by the units:
  A_ij = Abar rho L^(3+r),  B_ij = Bbar rho w L^(3+r),  C_ij = Cbar rho g L^(2+r),
  X_i = Xbar rho g A L^(2+r),  xi_i = xibar A / L^r.
- Time convention: WAMIT writes Re{(U + iV) e^{+i w t}}; we store e^{-i w t}: the complex conjugate.
- Frame: WAMIT refers moments and motions to the body origin and phases to the incident wave at the
  global origin X = Y = 0; both are given in the ship frame (relative to the CG) and the database is
  moved to the CG (:func:`~hooksim_core.hydro.database.shift_reference_point`).

Every defect raises :class:`~hooksim_core.errors.InputError` naming the file and line: a wrong number of
columns (a truncated row), a token that is not a number, NaN or infinite values, modes outside 1-6, a
record given twice, periods or headings missing from some records, .1 and .3 files on different periods.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError
from hooksim_core.hydro.database import (
    DOF_NAMES,
    HydroDatabase,
    normalise_heading,
    rigid_body_transform,
    shift_reference_point,
    wavenumber,
)

PERIOD_COLUMNS = ("period", "omega")
_REL_TOL = 1e-5  # values printed with 6-7 significant digits match to this


def _n_rot(*modes: int) -> int:
    """How many of the (1-based) modes are rotations (4, 5, 6)."""
    return sum(1 for m in modes if m >= 4)


@dataclass(frozen=True)
class _Row:
    line: int
    values: tuple[float, ...]


def _read_rows(path: str | os.PathLike[str], columns: dict[int, str], what: str) -> list[_Row]:
    """The numeric rows of a file; ``columns`` maps an allowed column count to its layout (for messages)."""
    source = str(path)
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{source}: file not found")
    try:
        text = p.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{source}: cannot read {what} ({exc})") from None
    rows = []
    layouts = " or ".join(f"{n} ({layout})" for n, layout in columns.items())
    for lineno, line in enumerate(text.splitlines(), start=1):
        tokens = line.split()
        if not tokens:
            continue
        if len(tokens) not in columns:
            raise InputError(
                f"{source}: line {lineno}: {len(tokens)} columns, a {what} row has {layouts} "
                "(a truncated or merged row?)"
            )
        values = []
        for k, token in enumerate(tokens, start=1):
            try:
                value = float(token.replace("D", "E").replace("d", "e"))
            except ValueError:
                raise InputError(f"{source}: line {lineno}: column {k} {token!r} is not a number") from None
            if not math.isfinite(value):
                raise InputError(f"{source}: line {lineno}: column {k} is {token} (NaN or infinite)")
            values.append(value)
        rows.append(_Row(lineno, tuple(values)))
    if not rows:
        raise InputError(f"{source}: no {what} rows (empty file)")
    return rows


def _mode(source: str, row: _Row, column: int, name: str) -> int:
    value = row.values[column]
    if value != int(value) or not 1 <= value <= 6:
        raise InputError(
            f"{source}: line {row.line}: {name} = {value:g} is not a rigid-body mode 1-6 "
            "(several bodies or generalised modes are not supported)"
        )
    return int(value)


def _omega(source: str, row: _Row, per: float, period_column: str) -> float:
    if period_column not in PERIOD_COLUMNS:
        raise InputError(f"period_column {period_column!r} must be one of {PERIOD_COLUMNS}")
    if not per > 0.0:
        raise InputError(f"{source}: line {row.line}: PER = {per:g} must be > 0")
    return 2.0 * math.pi / per if period_column == "period" else per


def _group_key(
    values: npt.NDArray[np.float64], source: str, what: str
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    """Unique values (within the print precision) of a column and the index of each row's value."""
    order = np.argsort(values)
    sorted_v = values[order]
    starts = np.concatenate([[True], np.abs(np.diff(sorted_v)) > _REL_TOL * np.abs(sorted_v[1:])])
    group_sorted = np.cumsum(starts) - 1
    index = np.empty(values.size, dtype=int)
    index[order] = group_sorted
    unique = np.array([sorted_v[group_sorted == g].mean() for g in range(int(group_sorted[-1]) + 1)])
    return unique, index


def read_wamit_1(
    path: str | os.PathLike[str], *, ulen: float = 1.0, rho: float = 1025.0, period_column: str = "period"
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Added mass and radiation damping from a WAMIT ``.1`` file.

    Returns
    -------
    omega_rad_s : np.ndarray, shape (n_w,)
        Ascending [rad/s] (the PER = -1 and PER = 0 limits are skipped).
    added_mass, radiation_damping : np.ndarray, shape (n_w, 6, 6)
        Dimensional, [i, j] = force on mode i per acceleration (velocity) of mode j about the body origin.
    """
    source = str(path)
    rows = _read_rows(path, {5: "PER I J A B", 4: "PER I J A, for PER = -1 or 0 only"}, "WAMIT .1")
    regular = []
    for row in rows:
        per = row.values[0]
        i, j = _mode(source, row, 1, "I"), _mode(source, row, 2, "J")
        if per in (-1.0, 0.0):
            continue  # zero- and infinite-frequency added mass: not part of the database
        if len(row.values) != 5:
            raise InputError(
                f"{source}: line {row.line}: 4 columns at PER = {per:g}: a row has 5 (PER I J A B)"
            )
        regular.append((row, _omega(source, row, per, period_column), i, j))
    if not regular:
        raise InputError(f"{source}: no rows at a finite, non-zero period")
    omegas, index = _group_key(np.array([r[1] for r in regular]), source, ".1")
    n_w = omegas.size
    a = np.zeros((n_w, 6, 6))
    b = np.zeros((n_w, 6, 6))
    seen: dict[tuple[int, int, int], int] = {}
    pairs: list[set[tuple[int, int]]] = [set() for _ in range(n_w)]
    for (row, _, i, j), w in zip(regular, index, strict=True):
        key = (int(w), i, j)
        if key in seen:
            raise InputError(
                f"{source}: line {row.line}: (I, J) = ({i}, {j}) at PER = {row.values[0]:g} is given twice "
                f"(also line {seen[key]})"
            )
        seen[key] = row.line
        pairs[w].add((i, j))
        k = 3 + _n_rot(i, j)
        a[w, i - 1, j - 1] = row.values[3] * rho * ulen**k
        b[w, i - 1, j - 1] = row.values[4] * rho * ulen**k * omegas[w]
    _check_same_sets(source, pairs, omegas, period_column, "(I, J)")
    for m in range(1, 7):
        if (m, m) not in pairs[0]:
            raise InputError(f"{source}: no diagonal entry (I, J) = ({m}, {m}) ({DOF_NAMES[m - 1]})")
    return omegas, a, b


def _per_text(omega: float, period_column: str) -> str:
    return f"PER = {2.0 * math.pi / omega:.6g} s" if period_column == "period" else f"PER = {omega:.6g} rad/s"


def _check_same_sets(
    source: str, sets: list[set], omegas: npt.NDArray[np.float64], period_column: str, what: str
) -> None:
    union = set().union(*sets)
    for w, s in enumerate(sets):
        missing = sorted(union - s)
        if missing:
            shown = ", ".join(str(m) for m in missing[:6]) + (" ..." if len(missing) > 6 else "")
            raise InputError(
                f"{source}: {_per_text(omegas[w], period_column)} lacks {len(missing)} of the {len(union)} "
                f"{what} records the other periods have: {shown} (a truncated file?)"
            )


def _read_complex_records(
    path: str | os.PathLike[str], what: str, period_column: str
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
    """PER BETA I Mod Pha Re Im records -> (omega, heading_rad, values (n_w, n_mu, 6) as written)."""
    source = str(path)
    rows = _read_rows(path, {7: "PER BETA I Mod Pha Re Im"}, what)
    omega_col = np.array([_omega(source, r, r.values[0], period_column) for r in rows])
    heading_col = normalise_heading(np.radians([r.values[1] for r in rows]))
    omegas, w_index = _group_key(omega_col, source, what)
    headings, h_index = _group_key(heading_col + 1.0, source, what)  # +1: a relative tolerance near 0
    headings = headings - 1.0
    values = np.zeros((omegas.size, headings.size, 6), dtype=complex)
    seen: dict[tuple[int, int, int], int] = {}
    present: dict[int, set[tuple[int, int]]] = {w: set() for w in range(omegas.size)}
    modes_per_cell: dict[tuple[int, int], set[int]] = {}
    largest = max(abs(complex(r.values[5], r.values[6])) for r in rows)
    for row, w, h in zip(rows, w_index, h_index, strict=True):
        i = _mode(source, row, 2, "I")
        key = (int(w), int(h), i)
        if key in seen:
            raise InputError(
                f"{source}: line {row.line}: mode {i} at PER = {row.values[0]:g}, BETA = {row.values[1]:g} "
                f"is given twice (also line {seen[key]})"
            )
        seen[key] = row.line
        mod, pha, re, im = row.values[3:7]
        value = complex(re, im)
        if abs(mod * np.exp(1j * math.radians(pha)) - value) > 2e-3 * max(abs(value), 1e-3 * largest):
            raise InputError(
                f"{source}: line {row.line}: Mod/Pha ({mod:g}, {pha:g} deg) disagree with Re/Im "
                f"({re:g}, {im:g}) (columns out of order?)"
            )
        values[w, h, i - 1] = value
        present[int(w)].add((int(h), i))
        modes_per_cell.setdefault((int(w), int(h)), set()).add(i)
    # every period: the same headings, every heading the same modes
    _check_headings(source, present, omegas, headings, period_column)
    modes = sorted(set().union(*modes_per_cell.values()))
    for (w, h), m in sorted(modes_per_cell.items()):
        if sorted(m) != modes:
            raise InputError(
                f"{source}: {_per_text(omegas[w], period_column)}, "
                f"BETA = {math.degrees(headings[h]):.6g} deg has modes {sorted(m)}, the others {modes} "
                "(a truncated file?)"
            )
    return omegas, headings, values


def _check_headings(
    source: str,
    present: dict[int, set[tuple[int, int]]],
    omegas: npt.NDArray[np.float64],
    headings: npt.NDArray[np.float64],
    period_column: str,
) -> None:
    for w in range(omegas.size):
        got = {h for h, _ in present[w]}
        missing = sorted(set(range(headings.size)) - got)
        if missing:
            shown = ", ".join(f"{math.degrees(headings[h]):.6g}" for h in missing)
            raise InputError(
                f"{source}: {_per_text(omegas[w], period_column)} lacks heading(s) {shown} deg that other "
                "periods have (a truncated file?)"
            )


def read_wamit_3(
    path: str | os.PathLike[str],
    *,
    ulen: float = 1.0,
    rho: float = 1025.0,
    g: float = 9.80665,
    period_column: str = "period",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
    """Wave excitation from a WAMIT ``.3`` (or ``.3fk``/``.3sc``) file.

    Returns
    -------
    omega_rad_s : np.ndarray, shape (n_w,)
    heading_rad : np.ndarray, shape (n_mu,)
        Ascending in [0, 2 pi) [rad].
    excitation : np.ndarray, shape (n_w, n_mu, 6), complex
        Per unit wave amplitude [N/m, N m/m], e^{-i w t} (conjugated), about the body origin, phase relative
        to the wave at WAMIT's global origin; absent modes are zero.
    """
    omegas, headings, values = _read_complex_records(path, "WAMIT .3", period_column)
    scale = np.array([rho * g * ulen ** (2 + _n_rot(i)) for i in range(1, 7)])
    return omegas, headings, np.conj(values) * scale


def read_wamit_4(
    path: str | os.PathLike[str], *, ulen: float = 1.0, period_column: str = "period"
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
    """Motion RAOs from a WAMIT ``.4`` file: (omega (n_w,), heading_rad (n_mu,), motion (n_w, n_mu, 6)).

    motion: surge, sway, heave [m/m], roll, pitch, yaw [rad/m] of the body origin, e^{-i w t} (conjugated),
    phase relative to the wave at WAMIT's global origin.
    """
    omegas, headings, values = _read_complex_records(path, "WAMIT .4", period_column)
    scale = np.array([ulen ** -_n_rot(i) for i in range(1, 7)])
    return omegas, headings, np.conj(values) * scale


def read_wamit_hst(
    path: str | os.PathLike[str], *, ulen: float = 1.0, rho: float = 1025.0, g: float = 9.80665
) -> npt.NDArray[np.float64]:
    """Hydrostatic stiffness (6, 6) from a WAMIT ``.hst`` file [N/m, N/rad, N m/rad]; absent entries are 0."""
    source = str(path)
    rows = _read_rows(path, {3: "I J C"}, "WAMIT .hst")
    c = np.zeros((6, 6))
    seen: dict[tuple[int, int], int] = {}
    for row in rows:
        i, j = _mode(source, row, 0, "I"), _mode(source, row, 1, "J")
        if (i, j) in seen:
            raise InputError(
                f"{source}: line {row.line}: (I, J) = ({i}, {j}) given twice (also line {seen[(i, j)]})"
            )
        seen[(i, j)] = row.line
        c[i - 1, j - 1] = row.values[2] * rho * g * ulen ** (2 + _n_rot(i, j))
    return c


def _match(
    source: str,
    a: npt.NDArray[np.float64],
    b: npt.NDArray[np.float64],
    what_a: str,
    what_b: str,
    period_column: str,
) -> None:
    if a.size == b.size and np.allclose(a, b, rtol=_REL_TOL, atol=0.0):
        return
    only_a = [w for w in a if not np.any(np.isclose(b, w, rtol=_REL_TOL, atol=0.0))]
    only_b = [w for w in b if not np.any(np.isclose(a, w, rtol=_REL_TOL, atol=0.0))]
    shown = "; ".join(
        f"only in {name}: " + ", ".join(_per_text(w, period_column) for w in ws[:5])
        for name, ws in ((what_a, only_a), (what_b, only_b))
        if ws
    )
    raise InputError(f"{source}: {what_a} and {what_b} have different periods ({shown})")


def read_wamit(
    stem: str | os.PathLike[str],
    *,
    mass_matrix: npt.NDArray[np.float64],
    origin_m: tuple[float, float, float] | npt.NDArray[np.float64] = (0.0, 0.0, 0.0),
    phase_origin_m: tuple[float, float] | npt.NDArray[np.float64] | None = None,
    hydrostatic_stiffness: npt.NDArray[np.float64] | None = None,
    ulen: float = 1.0,
    rho: float = 1025.0,
    g: float = 9.80665,
    water_depth_m: float = math.inf,
    period_column: str = "period",
) -> HydroDatabase:
    """A database at the CG from ``stem.1``, ``stem.3`` and (if present) ``stem.hst``.

    Parameters
    ----------
    stem : path
        The files' common name without the extension (``out/ship`` for ``out/ship.1`` ...).
    mass_matrix : (6, 6) array
        Dry mass matrix about the CG [kg, kg m^2] (WAMIT's files do not contain it).
    origin_m : (3,) floats
        WAMIT's body origin in the ship frame, relative to the CG [m] (often (0, 0, T - KG): on the
        waterline above the CG).
    phase_origin_m : (2,) floats, optional
        WAMIT's global origin X = Y = 0 in the ship frame [m]; default the body origin (XBODY = 0).
    hydrostatic_stiffness : (6, 6) array, optional
        About the body origin, if there is no ``.hst`` file.
    ulen, rho, g : float
        WAMIT's length scale ULEN [m], the density [kg/m^3] and gravity [m/s^2] of the run.
    water_depth_m : float
        Water depth of the run [m] (inf = deep), for the wave number of the phase shifts.
    period_column : {"period", "omega"}
        What the first column holds: the period [s] (WAMIT's default) or w [rad/s].
    """
    stem = Path(stem)
    base = str(stem)
    omega, a, b = read_wamit_1(f"{base}.1", ulen=ulen, rho=rho, period_column=period_column)
    omega3, heading, x = read_wamit_3(f"{base}.3", ulen=ulen, rho=rho, g=g, period_column=period_column)
    _match(base, omega, omega3, f"{stem.name}.1", f"{stem.name}.3", period_column)
    hst = Path(f"{base}.hst")
    if hst.is_file():
        c = read_wamit_hst(hst, ulen=ulen, rho=rho, g=g)
    elif hydrostatic_stiffness is not None:
        c = np.asarray(hydrostatic_stiffness, dtype=float)
    else:
        raise InputError(f"{base}.hst: file not found, and no hydrostatic stiffness was given")
    origin = np.asarray(origin_m, dtype=float)
    phase_origin = origin[:2] if phase_origin_m is None else np.asarray(phase_origin_m, dtype=float)
    # phases from the wave at the global origin to the wave at the body origin
    k = wavenumber(omega, water_depth_m, g)
    d = (origin[0] - phase_origin[0]) * np.cos(heading) + (origin[1] - phase_origin[1]) * np.sin(heading)
    x = x * np.exp(-1j * k[:, None] * d[None, :])[:, :, None]
    t_inv = np.linalg.inv(rigid_body_transform(origin))  # CG -> body origin
    mass_at_origin = t_inv.T @ np.asarray(mass_matrix, dtype=float) @ t_inv
    db = HydroDatabase(
        omega_rad_s=omega,
        heading_rad=heading,
        added_mass=a,
        radiation_damping=b,
        excitation=x,
        hydrostatic_stiffness=c,
        mass_matrix=mass_at_origin,
        reference_point_m=origin,
        water_depth_m=water_depth_m,
        rho=rho,
        g=g,
        provenance={
            "source": base,
            "reader": "hooksim_core.io.wamit.read_wamit",
            "file_format": "WAMIT .1/.3/.hst",
            "ulen_m": ulen,
            "period_column": period_column,
            "wamit_origin_m": origin.tolist(),
            "wamit_phase_origin_m": phase_origin.tolist(),
            "hydrostatics": str(hst) if hst.is_file() else "given",
        },
    )
    return shift_reference_point(db)


def motions_at_cg(
    omega_rad_s: npt.NDArray[np.float64],
    heading_rad: npt.NDArray[np.float64],
    motion: npt.NDArray[np.complex128],
    *,
    origin_m: npt.NDArray[np.float64] | tuple[float, float, float],
    phase_origin_m: npt.NDArray[np.float64] | tuple[float, float] | None = None,
    water_depth_m: float = math.inf,
    g: float = 9.80665,
) -> npt.NDArray[np.complex128]:
    """Motions of a ``.4`` file (about the body origin) as motions of the CG, phase at the CG (n_w, n_mu, 6).

    The CG moves by u_O + theta x (CG - O) (:func:`~hooksim_core.hydro.database.rigid_body_transform`).
    """
    origin = np.asarray(origin_m, dtype=float)
    phase_origin = origin[:2] if phase_origin_m is None else np.asarray(phase_origin_m, dtype=float)
    t = rigid_body_transform(-origin)
    at_cg = np.einsum("ij,wmj->wmi", t, motion)
    k = wavenumber(np.asarray(omega_rad_s, dtype=float), water_depth_m, g)
    d = -phase_origin[0] * np.cos(heading_rad) - phase_origin[1] * np.sin(heading_rad)
    return at_cg * np.exp(-1j * k[:, None] * d[None, :])[:, :, None]
