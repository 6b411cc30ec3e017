"""The hydrodynamic database: frequency-domain coefficients of one vessel in one loading condition.

One :class:`HydroDatabase` holds what a linear potential-flow (BEM) solver gives for a rigid ship at zero
forward speed: added mass A(w), radiation damping B(w) and the wave excitation X(w, mu) (Froude-Krylov plus
diffraction) for the six rigid-body degrees of freedom, with the hydrostatic stiffness, the rigid-body mass
matrix, the reference point and the environment.  Pure functions on it give the linear motion RAOs at the
CG and the exciting roll moment n_e,sy of the roll equation (:func:`frequency_response`,
:func:`linear_response`).  File formats are elsewhere: our own format below, WAMIT in
:mod:`hooksim_core.io.wamit`, Capytaine (NetCDF and computing with it) in :mod:`hooksim_core.io.capytaine`.

Conventions (stored once, converted at the edge by the readers)
----------------------------------------------------------------
- Degrees of freedom, in this order: surge, sway, heave (translations of the reference point along the ship
  axes x forward, y to port, z up [m]), roll, pitch, yaw (rotations about those axes, right-handed [rad]).
  ``added_mass[w, i, j]`` is the force (moment) on DOF i due to the acceleration of DOF j.
- Time: complex amplitudes in Capytaine's convention ``x(t) = Re{X e^{-i w t}}`` (``TIME_CONVENTION``).
  WAMIT writes ``Re{X e^{+i w t}}``: its values are the complex conjugates.
- Radiation force ``F = -A x'' - B x'``, so the equation of motion of the free ship reads
  ``[-w^2 (M + A) - i w B + C] xi = X``.
- Headings: the encounter angle mu of docs/conventions.md, 0 = following waves (travelling towards +x),
  pi/2 = beam waves from starboard (towards +y), pi = head seas; this is Capytaine's ``wave_direction`` and
  WAMIT's BETA.  Stored in [0, 2 pi), ascending.
- Incident wave: elevation ``A exp(i k (x cos mu + y sin mu))`` with x, y measured from the reference point,
  so excitation phases are relative to the incident-wave elevation at the reference point's horizontal
  position (for the databases we write: the CG).
- Units: SI; excitation per unit wave amplitude [N/m, N m/m].

Our own file format ``hooksim-hydro/1`` (:mod:`hooksim_core.io.hydro_npz`) stores the fields
``STORED_FIELDS``; the readers of other tools' files are in :mod:`hooksim_core.io` too.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, cast

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError
from hooksim_core.model.description import Vessel
from hooksim_core.waves.linear_response import LinearResponse

FORMAT = "hooksim-hydro/1"
TIME_CONVENTION = "exp(-i omega t)"

DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
SURGE, SWAY, HEAVE, ROLL, PITCH, YAW = range(6)
# Under the reflection y -> -y (mu -> 2 pi - mu) sway, roll and yaw change sign, surge, heave, pitch do not.
MIRROR_SIGN = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
_SYMMETRIC_DOFS = (SURGE, HEAVE, PITCH)
_ANTISYMMETRIC_DOFS = (SWAY, ROLL, YAW)

# Reference roll amplitude for the equivalent linear roll damping of d_Q [rad] (see frequency_response).
ROLL_AMPLITUDE_DEFAULT_RAD = math.radians(5.0)
# Interpolation in frequency of the database's A, B and X (a knob of the response, docs/hydro.md).
Interpolation = Literal["cubic", "linear"]
INTERPOLATIONS: tuple[Interpolation, ...] = ("cubic", "linear")
# Largest gap between neighbouring headings around the circle that we interpolate across [rad].
MAX_HEADING_GAP_RAD = math.radians(60.0)
# Relative size of the couplings between symmetric and antisymmetric DOFs below which a hull counts as
# port/starboard symmetric (for mirroring headings 0-180 deg onto 180-360 deg).
SYMMETRY_TOL = 1.0e-3

# The fields a hooksim-hydro/1 file stores (hooksim_core.io.hydro_npz), in the dataclass's order.
STORED_FIELDS = (
    "omega_rad_s",
    "heading_rad",
    "added_mass",
    "radiation_damping",
    "excitation",
    "hydrostatic_stiffness",
    "mass_matrix",
    "reference_point_m",
    "water_depth_m",
    "rho",
    "g",
    "time_convention",
)


def _readonly(a: npt.NDArray[Any]) -> npt.NDArray[Any]:
    a = np.array(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class HydroDatabase:
    """Frequency-domain hydrodynamic coefficients of one vessel in one loading condition (zero speed).

    Attributes
    ----------
    omega_rad_s : np.ndarray, shape (n_w,)
        Wave frequencies, strictly ascending, > 0 [rad/s].
    heading_rad : np.ndarray, shape (n_mu,)
        Encounter angles mu in [0, 2 pi), strictly ascending [rad] (0 = following, pi/2 = beam from
        starboard, pi = head seas).
    added_mass : np.ndarray, shape (n_w, 6, 6)
        A[w, i, j]: force on DOF i per acceleration of DOF j about the reference point
        [kg, kg m, kg m^2].
    radiation_damping : np.ndarray, shape (n_w, 6, 6)
        B[w, i, j] likewise per velocity [kg/s, kg m/s, kg m^2/s].
    excitation : np.ndarray, shape (n_w, n_mu, 6), complex
        Froude-Krylov plus diffraction force per unit wave amplitude, Re{X A e^{-i w t}}, phase relative to
        the incident-wave elevation at the reference point [N/m, N m/m].
    hydrostatic_stiffness : np.ndarray, shape (6, 6)
        C[i, j] (hydrostatic and gravity restoring, the ship in equilibrium) [N/m, N/rad, N m/rad].
    mass_matrix : np.ndarray, shape (6, 6)
        Rigid-body mass matrix about the reference point, dry (without added mass) [kg, kg m, kg m^2].
    reference_point_m : np.ndarray, shape (3,)
        The point the coefficients refer to, in the ship frame (relative to the CG) [m].
    water_depth_m : float
        Water depth [m]; ``math.inf`` for deep water.
    rho : float
        Water density [kg/m^3].
    g : float
        Acceleration of gravity [m/s^2].
    time_convention : str
        Always ``TIME_CONVENTION`` (``exp(-i omega t)``); readers convert other conventions.
    provenance : dict
        Who computed it and how (tool, version, date, command, mesh, ...); JSON-serialisable.
    """

    omega_rad_s: npt.NDArray[np.float64] = field(repr=False)
    heading_rad: npt.NDArray[np.float64] = field(repr=False)
    added_mass: npt.NDArray[np.float64] = field(repr=False)
    radiation_damping: npt.NDArray[np.float64] = field(repr=False)
    excitation: npt.NDArray[np.complex128] = field(repr=False)
    hydrostatic_stiffness: npt.NDArray[np.float64] = field(repr=False)
    mass_matrix: npt.NDArray[np.float64] = field(repr=False)
    reference_point_m: npt.NDArray[np.float64] = field(repr=False)
    water_depth_m: float = math.inf
    rho: float = 1025.0
    g: float = 9.80665
    time_convention: str = TIME_CONVENTION
    provenance: dict[str, Any] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        src = str(self.provenance.get("source", "hydrodynamic database"))

        def arr(name: str, shape: tuple[int, ...], dtype: type) -> npt.NDArray[Any]:
            value = np.asarray(getattr(self, name))
            if value.shape != shape:
                raise InputError(f"{src}: {name} has shape {value.shape}, expected {shape}")
            if dtype is float and np.iscomplexobj(value):
                raise InputError(f"{src}: {name} must be real")
            value = value.astype(dtype)
            if not np.all(np.isfinite(value)):
                raise InputError(f"{src}: {name} contains NaN or infinite values")
            object.__setattr__(self, name, _readonly(value))
            return value

        omega = np.asarray(self.omega_rad_s, dtype=float)
        heading = np.asarray(self.heading_rad, dtype=float)
        if omega.ndim != 1 or omega.size < 1 or heading.ndim != 1 or heading.size < 1:
            raise InputError(f"{src}: needs at least one frequency and one heading")
        n_w, n_mu = omega.size, heading.size
        omega = arr("omega_rad_s", (n_w,), float)
        heading = arr("heading_rad", (n_mu,), float)
        if np.any(omega <= 0.0) or np.any(np.diff(omega) <= 0.0):
            raise InputError(f"{src}: frequencies must be > 0 and strictly ascending [rad/s]")
        if np.any(heading < 0.0) or np.any(heading >= 2.0 * math.pi) or np.any(np.diff(heading) <= 0.0):
            raise InputError(f"{src}: headings must lie in [0, 2 pi) and be strictly ascending [rad]")
        arr("added_mass", (n_w, 6, 6), float)
        arr("radiation_damping", (n_w, 6, 6), float)
        arr("excitation", (n_w, n_mu, 6), complex)
        arr("hydrostatic_stiffness", (6, 6), float)
        arr("mass_matrix", (6, 6), float)
        arr("reference_point_m", (3,), float)
        for name in ("water_depth_m", "rho", "g"):
            value = float(getattr(self, name))
            if not (value > 0.0) or (name != "water_depth_m" and not math.isfinite(value)):
                raise InputError(
                    f"{src}: {name} = {value} must be > 0" + (" (inf = deep)" if name[0] == "w" else "")
                )
            object.__setattr__(self, name, value)
        if self.time_convention != TIME_CONVENTION:
            raise InputError(
                f"{src}: time convention {self.time_convention!r}: the database stores {TIME_CONVENTION!r}; "
                "convert on input (e^{+i w t} values are the complex conjugates)"
            )
        try:
            json.dumps(self.provenance, allow_nan=False)
        except (TypeError, ValueError) as exc:
            raise InputError(f"{src}: provenance must be JSON-serialisable: {exc}") from None

    @property
    def n_omega(self) -> int:
        return int(self.omega_rad_s.size)

    @property
    def n_heading(self) -> int:
        return int(self.heading_rad.size)

    @property
    def source(self) -> str:
        return str(self.provenance.get("source", "hydrodynamic database"))

    def replace(self, **changes: Any) -> HydroDatabase:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)


# --------------------------------------------------------------------------------------------------------
# Waves, frames, reference points
# --------------------------------------------------------------------------------------------------------


def wavenumber(
    omega_rad_s: npt.NDArray[np.float64] | float, water_depth_m: float = math.inf, g: float = 9.80665
) -> npt.NDArray[np.float64]:
    """Wave number k from the dispersion relation w^2 = g k tanh(k h) [rad/m] (deep water: w^2 / g)."""
    omega = np.asarray(omega_rad_s, dtype=float)
    k = omega**2 / g
    if math.isinf(water_depth_m):
        return k
    h = float(water_depth_m)
    # Newton on f(k) = k tanh(kh) - w^2/g from the deep-water value (f is increasing and concave).
    k = np.maximum(k, omega / math.sqrt(g * h))
    for _ in range(50):
        t = np.tanh(k * h)
        f = k * t - omega**2 / g
        step = f / (t + k * h * (1.0 - t**2))
        k = k - step
        if np.all(np.abs(step) <= 1e-14 * k):
            break
    return k


def normalise_heading(heading_rad: npt.NDArray[np.float64] | float) -> npt.NDArray[np.float64]:
    """Headings wrapped into [0, 2 pi) [rad] (values within 1e-9 rad of 2 pi become 0)."""
    mu = np.mod(np.asarray(heading_rad, dtype=float), 2.0 * math.pi)
    return np.where(mu > 2.0 * math.pi - 1e-9, 0.0, mu)


def _skew(r: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """[r]x, the matrix of the cross product r x (.)."""
    x, y, z = r
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rigid_body_transform(offset_m: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """T with q_N = T q_O for the rigid-body motions of two points, N = O + offset [6 x 6].

    Small motions (u, theta) of point O move N by u + theta x offset; the rotations are the same.  Forces
    transform with T^-T (F unchanged, M_N = M_O - offset x F), matrices as T^-T K T^-1.
    """
    t = np.eye(6)
    t[:3, 3:] = -_skew(np.asarray(offset_m, dtype=float))
    return t


def shift_reference_point(db: HydroDatabase, point_m: npt.NDArray[np.float64] | None = None) -> HydroDatabase:
    """The same database referred to another point (ship frame, default the CG) [m].

    A, B, C and M transform as T^-T K T^-1 and the excitation as T^-T X (moments about the new point) with
    :func:`rigid_body_transform`; the excitation phase is then re-referred to the incident wave at the new
    point, X e^{-i k (dx cos mu + dy sin mu)}.  The hydrostatic transformation is exact for a ship in
    equilibrium (weight = buoyancy on one vertical), as every hydrostatic matrix a solver writes assumes.
    """
    new = np.zeros(3) if point_m is None else np.asarray(point_m, dtype=float)
    offset = new - db.reference_point_m
    if not np.any(offset):
        return db
    t_inv = np.linalg.inv(rigid_body_transform(offset))
    force = t_inv.T  # F_N = T^-T F_O

    def matrices(k: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        return force @ k @ t_inv

    k = wavenumber(db.omega_rad_s, db.water_depth_m, db.g)
    shift = offset[0] * np.cos(db.heading_rad) + offset[1] * np.sin(db.heading_rad)
    phase = np.exp(-1j * k[:, None] * shift[None, :])
    excitation = np.einsum("ij,wmj->wmi", force, db.excitation) * phase[:, :, None]
    provenance = dict(db.provenance)
    provenance.setdefault("reference_point_shifts_m", [])
    provenance["reference_point_shifts_m"] = [*provenance["reference_point_shifts_m"], offset.tolist()]
    return db.replace(
        added_mass=matrices(db.added_mass),
        radiation_damping=matrices(db.radiation_damping),
        excitation=excitation,
        hydrostatic_stiffness=matrices(db.hydrostatic_stiffness),
        mass_matrix=matrices(db.mass_matrix),
        reference_point_m=new,
        provenance=provenance,
    )


def rigid_body_mass_matrix(
    mass_kg: float,
    radii_of_gyration_m: tuple[float, float, float] | npt.NDArray[np.float64],
    product_inertia_xy_kgm2: float = 0.0,
    product_inertia_xz_kgm2: float = 0.0,
) -> npt.NDArray[np.float64]:
    """Dry mass matrix about the CG [kg, kg m^2]: diag(m, m, m) and the inertia tensor.

    The tensor is [[I_xx, -I_xy, -I_xz], [-I_xy, I_yy, 0], [-I_xz, 0, I_zz]] with I = m r^2 on the diagonal
    and the products I_xy = int x y dm, I_xz = int x z dm (as in tools/derive_eom.py).
    """
    r = np.asarray(radii_of_gyration_m, dtype=float)
    m = np.zeros((6, 6))
    m[:3, :3] = mass_kg * np.eye(3)
    m[3:, 3:] = np.diag(mass_kg * r**2)
    m[3, 4] = m[4, 3] = -product_inertia_xy_kgm2
    m[3, 5] = m[5, 3] = -product_inertia_xz_kgm2
    return m


# --------------------------------------------------------------------------------------------------------
# Our file format
# --------------------------------------------------------------------------------------------------------


# --------------------------------------------------------------------------------------------------------
# Interpolation in frequency and heading
# --------------------------------------------------------------------------------------------------------


def is_port_starboard_symmetric(db: HydroDatabase, tol: float = SYMMETRY_TOL) -> bool:
    """Whether the couplings of (surge, heave, pitch) with (sway, roll, yaw) vanish in A, B, C and M.

    Each coupling K_ij is compared with sqrt(K_ii K_jj) (the largest over frequency for A and B), or, where
    one of the two is zero (the free DOFs of C), with the other one if both are rotations or both
    translations (else it is not checked).
    """
    for k in (db.added_mass, db.radiation_damping, db.hydrostatic_stiffness[None], db.mass_matrix[None]):
        diag = np.abs(np.diagonal(k, axis1=1, axis2=2)).max(axis=0)
        for i in _SYMMETRIC_DOFS:
            for j in _ANTISYMMETRIC_DOFS:
                if diag[i] * diag[j] > 0.0:
                    scale = math.sqrt(diag[i] * diag[j])
                elif (i < 3) == (j < 3):
                    scale = max(diag[i], diag[j])
                else:
                    continue
                coupling = max(np.abs(k[:, i, j]).max(), np.abs(k[:, j, i]).max())
                if coupling > tol * scale and coupling > 0.0:
                    return False
    return True


def full_circle(db: HydroDatabase) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
    """Headings and excitation around the whole circle, mirrored where only 0-180 deg is given.

    Returns
    -------
    heading_rad : np.ndarray, shape (n,)
        Ascending in [0, 2 pi) [rad].
    excitation : np.ndarray, shape (n_w, n, 6)
        As ``db.excitation``.

    If every heading lies in [0, pi], the hull must be port/starboard symmetric
    (:func:`is_port_starboard_symmetric`); the headings in (0, pi) are then mirrored to 2 pi - mu with the
    signs of sway, roll and yaw reversed (``MIRROR_SIGN``).  Raises InputError if the result still leaves
    a gap of more than 60 deg around the circle.
    """
    heading, excitation = db.heading_rad, db.excitation
    if heading.max() <= math.pi + 1e-9 and heading.size > 1:
        if not is_port_starboard_symmetric(db):
            raise InputError(
                f"{db.source}: headings only from 0 to 180 deg, and the hull is not port/starboard symmetric "
                "(sway/roll/yaw couple with surge/heave/pitch): give headings around the whole circle"
            )
        inner = (heading > 1e-9) & (heading < math.pi - 1e-9)
        mirrored = 2.0 * math.pi - heading[inner]
        heading = np.concatenate([heading, mirrored])
        excitation = np.concatenate([excitation, excitation[:, inner] * MIRROR_SIGN], axis=1)
        order = np.argsort(heading)
        heading, excitation = heading[order], excitation[:, order]
    gaps = np.diff(np.concatenate([heading, heading[:1] + 2.0 * math.pi]))
    if heading.size > 1 and gaps.max() > MAX_HEADING_GAP_RAD + 1e-9:
        i = int(np.argmax(gaps))
        raise InputError(
            f"{db.source}: no headings between {math.degrees(heading[i]):.1f} and "
            f"{math.degrees(heading[(i + 1) % heading.size]) % 360.0:.1f} deg: a gap of "
            f"{math.degrees(gaps[i]):.1f} deg is more than the {math.degrees(MAX_HEADING_GAP_RAD):.0f} deg "
            "we interpolate across (give 0-180 deg for a symmetric hull, else 0-360 deg)"
        )
    return heading, excitation


def _check_omega(db: HydroDatabase, omega: npt.NDArray[np.float64]) -> None:
    lo, hi = db.omega_rad_s[0], db.omega_rad_s[-1]
    tol = 1e-9 * hi
    if np.any(omega < lo - tol) or np.any(omega > hi + tol) or not np.all(np.isfinite(omega)):
        raise InputError(
            f"{db.source}: frequencies from {float(np.min(omega)):.4g} to {float(np.max(omega)):.4g} rad/s "
            f"are outside the database's range {lo:.4g} to {hi:.4g} rad/s (no extrapolation)"
        )


def _frequency_spline(
    db: HydroDatabase, values: npt.NDArray[Any], interpolation: Interpolation = "cubic"
) -> Callable[[npt.ArrayLike], npt.NDArray[Any]]:
    """Interpolant in frequency along axis 0: a not-a-knot cubic spline (linear below 4 frequencies), or
    linear with ``interpolation="linear"``."""
    from scipy.interpolate import CubicSpline, interp1d

    if interpolation not in INTERPOLATIONS:
        raise InputError(f"interpolation {interpolation!r}: must be one of {', '.join(INTERPOLATIONS)}")
    if db.n_omega >= 4 and interpolation == "cubic":
        return CubicSpline(db.omega_rad_s, values, axis=0)
    if db.n_omega >= 2:
        return interp1d(db.omega_rad_s, values, axis=0)
    return lambda omega: np.repeat(values, np.size(omega), axis=0)


def interpolate_radiation(
    db: HydroDatabase, omega_rad_s: npt.NDArray[np.float64], interpolation: Interpolation = "cubic"
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """A(w) and B(w) at the given frequencies (cubic spline in w, or linear; no extrapolation), each
    (n, 6, 6)."""
    omega = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    _check_omega(db, omega)
    omega = np.clip(omega, db.omega_rad_s[0], db.omega_rad_s[-1])
    return (
        _frequency_spline(db, db.added_mass, interpolation)(omega),
        _frequency_spline(db, db.radiation_damping, interpolation)(omega),
    )


def interpolate_excitation(
    db: HydroDatabase,
    omega_rad_s: npt.NDArray[np.float64],
    heading_rad: npt.NDArray[np.float64],
    interpolation: Interpolation = "cubic",
) -> npt.NDArray[np.complex128]:
    """X(w, mu) at the given frequencies and headings, shape (n_w, n_mu, 6) [N/m, N m/m].

    Cubic spline in frequency, or linear (no extrapolation), and a periodic cubic spline in heading over
    the full circle (:func:`full_circle`), so 359 deg and 1 deg interpolate across 0 deg without a seam.
    """
    from scipy.interpolate import CubicSpline

    omega = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    _check_omega(db, omega)
    omega = np.clip(omega, db.omega_rad_s[0], db.omega_rad_s[-1])
    mu = normalise_heading(np.atleast_1d(np.asarray(heading_rad, dtype=float)))
    heading, excitation = full_circle(db)
    x_w = _frequency_spline(db, excitation, interpolation)(omega)  # (n_w, n_h, 6)
    if heading.size == 1:
        if not np.allclose(mu, heading[0], atol=1e-9):
            raise InputError(f"{db.source}: only one heading ({math.degrees(heading[0]):.1f} deg) is given")
        return np.repeat(x_w, mu.size, axis=1)
    knots = np.concatenate([heading, heading[:1] + 2.0 * math.pi])
    values = np.concatenate([x_w, x_w[:, :1]], axis=1)
    spline = CubicSpline(knots, values, axis=1, bc_type="periodic")
    mu = np.where(mu < heading[0], mu + 2.0 * math.pi, mu)
    return spline(mu)


# --------------------------------------------------------------------------------------------------------
# Linear responses
# --------------------------------------------------------------------------------------------------------


def equivalent_roll_damping(
    vessel: Vessel,
    omega_rad_s: npt.NDArray[np.float64],
    roll_amplitude_rad: float = ROLL_AMPLITUDE_DEFAULT_RAD,
) -> npt.NDArray[np.float64]:
    """Linear equivalent of the viscous roll damping d_L phi' + d_Q phi' |phi'| (Eq. 19) [N m s].

    Harmonic (energy-equivalent) linearisation at roll amplitude phi_a and frequency w:
    B_eq = d_L + 8 / (3 pi) w phi_a d_Q.
    """
    omega = np.asarray(omega_rad_s, dtype=float)
    return vessel.roll_damping_linear_nms + 8.0 / (3.0 * math.pi) * omega * roll_amplitude_rad * (
        vessel.roll_damping_quadratic_nms2
    )


@dataclass(frozen=True)
class FrequencyResponse:
    """Linear response of the free ship at the CG to regular waves of unit amplitude.

    Attributes
    ----------
    omega_rad_s : np.ndarray, shape (n_w,)
        Frequencies [rad/s].
    heading_rad : np.ndarray, shape (n_mu,)
        Encounter angles [rad].
    motion : np.ndarray, shape (n_w, n_mu, 6), complex
        RAOs of surge, sway, heave [m/m] and roll, pitch, yaw [rad/m] at the CG, Re{xi A e^{-i w t}},
        phase relative to the incident-wave elevation at the CG.
    roll_exciting_moment : np.ndarray, shape (n_w, n_mu), complex
        n_e,sy: X_4 plus the radiation moments on roll of the other DOFs' motions [N m/m].
    roll_amplitude_rad : float
        The roll amplitude at which d_Q was linearised [rad].
    """

    omega_rad_s: npt.NDArray[np.float64]
    heading_rad: npt.NDArray[np.float64]
    motion: npt.NDArray[np.complex128]
    roll_exciting_moment: npt.NDArray[np.complex128]
    roll_amplitude_rad: float


def refined_omega(db: HydroDatabase, factor: int = 4) -> npt.NDArray[np.float64]:
    """The database's frequencies with ``factor - 1`` evenly spaced frequencies inserted in each interval."""
    w = db.omega_rad_s
    if w.size == 1 or factor <= 1:
        return w.copy()
    t = np.arange(factor) / factor
    inner = (w[:-1, None] + np.diff(w)[:, None] * t[None, :]).ravel()
    return np.concatenate([inner, w[-1:]])


def frequency_response(
    db: HydroDatabase,
    vessel: Vessel,
    omega_rad_s: npt.NDArray[np.float64] | None = None,
    heading_rad: npt.NDArray[np.float64] | None = None,
    *,
    roll_amplitude_rad: float = ROLL_AMPLITUDE_DEFAULT_RAD,
    interpolation: Interpolation = "cubic",
) -> FrequencyResponse:
    """Motion RAOs at the CG from the 6-DOF equations and the exciting roll moment n_e,sy.

    Per frequency and heading, with A, B, X interpolated (:func:`interpolate_radiation`,
    :func:`interpolate_excitation`) and everything referred to the CG (:func:`shift_reference_point`):

        [-w^2 (M + A) - i w (B + B_visc) + C] xi = X,

    where B_visc adds the viscous roll damping of the vessel, linearised at ``roll_amplitude_rad``
    (:func:`equivalent_roll_damping`), to B_44.  The roll equation of the time-domain model keeps I_xx,
    d_L, d_Q and the lever h on its left-hand side; what acts on it from the waves and from the linearly
    prescribed motions is (Capytaine's convention, radiation force +(w^2 A + i w B) xi):

        n_e,sy = X_4 - sum_{j != roll} (-w^2 A_4j - i w B_4j) xi_j,

    for a symmetric hull the sway and yaw terms (A_41, A_43, A_45 vanish).  Mass and hydrostatic couplings
    are not part of n_e,sy (zero at the CG of a symmetric ship, and the time-domain model has its own
    inertia terms).  Defaults: the database's frequencies refined four times, its headings around the circle;
    ``interpolation`` in frequency of A, B and X: "cubic" (spline) or "linear".
    """
    db = shift_reference_point(db)
    omega = refined_omega(db) if omega_rad_s is None else np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    heading = full_circle(db)[0] if heading_rad is None else normalise_heading(np.atleast_1d(heading_rad))
    a, b = interpolate_radiation(db, omega, interpolation)
    x = interpolate_excitation(db, omega, heading, interpolation)
    b_total = b.copy()
    b_total[:, ROLL, ROLL] += equivalent_roll_damping(vessel, omega, roll_amplitude_rad)
    w = omega[:, None, None]
    impedance = -(w**2) * (db.mass_matrix[None] + a) - 1j * w * b_total + db.hydrostatic_stiffness[None]
    # (n_w, n_mu, 6), complex128 (numpy's stub says complex of any precision)
    motion = cast(npt.NDArray[np.complex128], np.linalg.solve(impedance[:, None], x[..., None])[..., 0])
    coupling = -(omega[:, None] ** 2) * a[:, ROLL, :] - 1j * omega[:, None] * b[:, ROLL, :]
    coupling[:, ROLL] = 0.0
    n_e = x[:, :, ROLL] - np.einsum("wj,wmj->wm", coupling, motion)
    return FrequencyResponse(
        omega_rad_s=omega,
        heading_rad=heading,
        motion=motion,
        roll_exciting_moment=n_e,
        roll_amplitude_rad=float(roll_amplitude_rad),
    )


# Channels of linear_response.LinearResponse: (surge, sway, heave, pitch, yaw, n_e,sy).
LINEAR_CHANNEL_DOFS = (SURGE, SWAY, HEAVE, PITCH, YAW)


def linear_transfer(response: FrequencyResponse) -> npt.NDArray[np.complex128]:
    """The (6, n_w, n_mu) transfer array of ``LinearResponse`` from a :class:`FrequencyResponse`.

    Rows: surge, sway, heave [m/m], pitch, yaw [rad/m] at the CG, then n_e,sy [N m/m].
    """
    motion = np.moveaxis(response.motion, 2, 0)  # (6, n_w, n_mu)
    return np.concatenate([motion[list(LINEAR_CHANNEL_DOFS)], response.roll_exciting_moment[None]], axis=0)


def linear_response(
    db: HydroDatabase,
    vessel: Vessel,
    omega_rad_s: npt.NDArray[np.float64] | None = None,
    heading_rad: npt.NDArray[np.float64] | None = None,
    *,
    roll_amplitude_rad: float = ROLL_AMPLITUDE_DEFAULT_RAD,
    interpolation: Interpolation = "cubic",
) -> LinearResponse:
    """The seaway's :class:`~hooksim_core.waves.linear_response.LinearResponse` from this database.

    Channels (surge, sway, heave, pitch, yaw, n_e,sy) at the CG, see :func:`frequency_response` and
    :func:`linear_transfer`; defaults: the database's frequencies refined four times (the roll resonance
    in sway and yaw is sharp), the headings around the full circle; ``roll_amplitude_rad`` and
    ``interpolation`` as there.
    """
    response = frequency_response(
        db,
        vessel,
        omega_rad_s,
        heading_rad,
        roll_amplitude_rad=roll_amplitude_rad,
        interpolation=interpolation,
    )
    tool = " ".join(str(db.provenance[k]) for k in ("tool", "tool_version") if k in db.provenance)
    return LinearResponse(
        omega_rad_s=response.omega_rad_s,
        heading_rad=response.heading_rad,
        transfer=linear_transfer(response),
        source=f"hydro database {db.source}" + (f" ({tool})" if tool else ""),
    )


def roll_natural_frequency(db: HydroDatabase) -> float:
    """The w where w^2 (M_44 + A_44(w)) = C_44, about the CG [rad/s]; NaN if not in the database's range."""
    from scipy.optimize import brentq

    db = shift_reference_point(db)
    c44, m44 = db.hydrostatic_stiffness[ROLL, ROLL], db.mass_matrix[ROLL, ROLL]
    if not c44 > 0.0:
        return math.nan
    spline = _frequency_spline(db, db.added_mass[:, ROLL, ROLL])

    def f(w: float) -> float:
        return float(c44 - w**2 * (m44 + spline(w)))

    w = db.omega_rad_s
    values = np.array([f(x) for x in w])
    change = np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
    if change.size == 0:
        return math.nan
    i = int(change[0])
    return float(brentq(f, w[i], w[i + 1], xtol=1e-12))


def summary(
    db: HydroDatabase, vessel: Vessel, *, roll_amplitude_rad: float = ROLL_AMPLITUDE_DEFAULT_RAD
) -> dict:
    """Grids and key numbers of a database (for ``hooksim hydro info``); JSON-ready, SI units unless named.

    ``heave_rao_low_freq`` is |xi_3| at the lowest frequency in head seas [m/m];
    ``pitch_rao_low_freq_per_wave_slope`` is |xi_5| / k there [-]; ``roll_natural_rad_s`` solves
    w^2 (I_44 + A_44(w)) = C_44; ``roll_peak_beam_deg_per_m`` is the largest |xi_4| in beam seas from
    starboard on the four times refined grid [deg/m] at ``roll_peak_beam_rad_s``.
    """
    at_cg = shift_reference_point(db)
    heading, _ = full_circle(at_cg)
    w0 = at_cg.omega_rad_s[:1]
    k0 = float(wavenumber(w0, at_cg.water_depth_m, at_cg.g)[0])
    low = frequency_response(
        at_cg, vessel, w0, np.array([math.pi, math.pi / 2]), roll_amplitude_rad=roll_amplitude_rad
    )
    beam = frequency_response(
        at_cg, vessel, None, np.array([math.pi / 2]), roll_amplitude_rad=roll_amplitude_rad
    )
    roll = np.abs(beam.motion[:, 0, ROLL])
    i_peak = int(np.argmax(roll))
    w_n = roll_natural_frequency(at_cg)
    added_roll = (
        float(_frequency_spline(at_cg, at_cg.added_mass[:, ROLL, ROLL])(w_n))
        if math.isfinite(w_n)
        else math.nan
    )

    def num(x: float) -> float | None:
        return float(x) if math.isfinite(x) else None

    return {
        "format": FORMAT,
        "source": db.source,
        "n_omega": db.n_omega,
        "omega_rad_s": [float(x) for x in db.omega_rad_s],
        "n_heading": db.n_heading,
        "heading_deg": [round(math.degrees(x), 9) for x in db.heading_rad],
        "headings_mirrored": bool(heading.size > db.n_heading),
        "reference_point_m": [float(x) for x in db.reference_point_m],
        "water_depth_m": num(db.water_depth_m),
        "rho": db.rho,
        "g": db.g,
        "time_convention": db.time_convention,
        "heave_rao_low_freq": float(abs(low.motion[0, 0, HEAVE])),
        "pitch_rao_low_freq_per_wave_slope": float(abs(low.motion[0, 0, PITCH]) / k0),
        "roll_rao_low_freq_beam_per_wave_slope": float(abs(low.motion[0, 1, ROLL]) / k0),
        "low_freq_rad_s": float(w0[0]),
        "roll_natural_rad_s": num(w_n),
        "roll_peak_beam_deg_per_m": float(math.degrees(roll[i_peak])),
        "roll_peak_beam_rad_s": float(beam.omega_rad_s[i_peak]),
        "roll_inertia_with_added_kgm2": num(at_cg.mass_matrix[ROLL, ROLL] + added_roll),
        "roll_inertia_vessel_kgm2": vessel.roll_inertia_kgm2,
        "roll_stiffness_nm_per_rad": float(at_cg.hydrostatic_stiffness[ROLL, ROLL]),
        "roll_amplitude_for_damping_deg": math.degrees(roll_amplitude_rad),
        "provenance": {k: v for k, v in db.provenance.items() if k != "source"},
    }
