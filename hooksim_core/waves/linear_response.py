"""Frequency-domain transfer functions of the linear ship motions and the exciting roll moment.

A :class:`LinearResponse` is what the hydrodynamic database (from a BEM solver) hands to the
synthesis: complex transfer functions H(omega, mu) per channel of :data:`RESPONSE_CHANNELS`, at the ship's CG,
relative to the wave elevation at the CG, in Capytaine's e^{-i omega t} convention (docs/conventions.md):
for a regular wave of complex amplitude A at the CG the response is Re{H A e^{-i omega t}}; rates are
-i omega H, accelerations -omega^2 H.  mu is the encounter angle of the wave's travel direction (0 = from
astern, pi/2 = from starboard, pi = head seas); zero forward speed.

``hooksim_core.hydro.database.linear_response`` makes one from a hydrodynamic database (BEM).  For a
vessel without one, :func:`closed_form_response` is a rough closed-form estimate for a box-like hull (Jensen,
Mansour & Olsen 2004 for heave and pitch, long-wave limits for surge and sway, a waterplane estimate of the
roll exciting moment).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from numba import njit

from hooksim_core.errors import InputError
from hooksim_core.model.description import GRAVITY_M_S2, SEAWATER_DENSITY_KG_M3, Vessel

RESPONSE_CHANNELS = ("surge_m", "sway_m", "heave_m", "pitch_rad", "yaw_rad", "roll_moment_exciting_nm")
TRANSFER_UNITS = ("m/m", "m/m", "m/m", "rad/m", "rad/m", "N m/m")
N_RESPONSE = len(RESPONSE_CHANNELS)
# Under mu -> 2 pi - mu (the mirror image of the sea in the centre plane of a port/starboard-symmetric hull)
# sway, yaw and the roll moment change sign; surge, heave and pitch do not.
MIRROR_SIGN = np.array([1.0, -1.0, 1.0, 1.0, -1.0, -1.0])
MAX_HEADING_GAP_RAD = math.radians(45.0)
DEFAULT_RANGE_THRESHOLD = 0.01  # energy fraction outside the database above which synthesis warns

CLOSED_FORM_OMEGA_RAD_S = np.round(np.arange(0.01, 8.0 + 1e-9, 0.01), 10)
CLOSED_FORM_HEADING_RAD = np.radians(np.arange(0.0, 180.0 + 1e-9, 5.0))


class FrequencyRangeWarning(UserWarning):
    """A sea state puts energy outside the frequency range of a LinearResponse (treated as zero response)."""


@dataclass(frozen=True, eq=False)
class LinearResponse:
    """Tabulated complex transfer functions, interpolated by :meth:`evaluate`.

    Attributes
    ----------
    omega_rad_s : np.ndarray, shape (n_w,)
        Wave frequencies [rad/s], strictly ascending, >= 0, n_w >= 2.
    heading_rad : np.ndarray, shape (n_mu,)
        Encounter angles [rad], strictly ascending: either [0, pi] exactly at both ends for a
        port/starboard-symmetric hull (the other half follows by mirroring, :data:`MIRROR_SIGN`), or covering
        [0, 2 pi) with no gap (including the one across 0) wider than 45 deg.
    transfer : np.ndarray of complex, shape (6, n_w, n_mu)
        H per channel of :data:`RESPONSE_CHANNELS` [units :data:`TRANSFER_UNITS`], at the CG, relative to
        the elevation at the CG.
    source : str
        Where the numbers come from (shown in reports).

    Interpolation: bilinear in (omega, mu) of the real and imaginary parts, periodic in mu, zero outside
    [omega_rad_s[0], omega_rad_s[-1]].  Real/imaginary rather than amplitude/phase because transfer
    functions referred to the CG pass through zero with a sign change (the length-averaging factors of the
    closed forms, cancellation frequencies of BEM results): there the phase jumps by pi, and a linear
    interpolation of an unwrapped phase would invent a quarter-period phase error, while real and imaginary
    parts stay smooth.  Where the phase turns quickly between grid points the amplitude dips slightly
    between them; a grid fine enough for the phase (referred to the CG it turns slowly) avoids that.
    """

    omega_rad_s: npt.NDArray[np.float64] = field(repr=False)
    heading_rad: npt.NDArray[np.float64] = field(repr=False)
    transfer: npt.NDArray[np.complex128] = field(repr=False)
    source: str = ""
    _heading_ext: npt.NDArray[np.float64] = field(init=False, repr=False, compare=False)
    _transfer_ext: npt.NDArray[np.complex128] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        w = np.array(self.omega_rad_s, dtype=np.float64)
        h = np.array(self.heading_rad, dtype=np.float64)
        t = np.array(self.transfer, dtype=np.complex128)
        if w.ndim != 1 or len(w) < 2 or not np.all(np.isfinite(w)) or w[0] < 0.0 or np.any(np.diff(w) <= 0.0):
            raise InputError(
                "LinearResponse: omega_rad_s must be 1-D, >= 2 values, finite, >= 0 [rad/s], ascending"
            )
        if h.ndim != 1 or len(h) < 2 or not np.all(np.isfinite(h)) or np.any(np.diff(h) <= 0.0):
            raise InputError(
                "LinearResponse: heading_rad must be 1-D, >= 2 values, finite, strictly ascending [rad]"
            )
        if t.shape != (N_RESPONSE, len(w), len(h)):
            raise InputError(
                f"LinearResponse: transfer must have shape (6, n_omega, n_heading) = "
                f"(6, {len(w)}, {len(h)}), "
                f"got {t.shape}"
            )
        if not np.all(np.isfinite(t)):
            raise InputError("LinearResponse: transfer must be finite")
        tol = 1e-9
        if abs(h[0]) <= tol and abs(h[-1] - math.pi) <= tol:  # symmetric hull: mirror to (pi, 2 pi]
            h[0], h[-1] = 0.0, math.pi
            for end, mu in ((0, "0"), (-1, "pi")):
                for c in np.flatnonzero(MIRROR_SIGN < 0.0):
                    scale = np.max(np.abs(t[c])) or 1.0
                    if np.max(np.abs(t[c, :, end])) > 1e-3 * scale:
                        raise InputError(
                            f"LinearResponse: {RESPONSE_CHANNELS[c]} must vanish at mu = {mu} for a "
                            f"port/starboard-symmetric table (headings [0, pi]); its largest value there is "
                            f"{np.max(np.abs(t[c, :, end])):.3g} {TRANSFER_UNITS[c]}"
                        )
            h_ext = np.concatenate([h, 2.0 * math.pi - h[-2::-1]])
            t_ext = np.concatenate([t, MIRROR_SIGN[:, None, None] * t[:, :, -2::-1]], axis=2)
        else:
            if h[0] < 0.0 or h[-1] >= 2.0 * math.pi:
                raise InputError(
                    f"LinearResponse: headings must lie in [0, 2 pi) rad (or span exactly [0, pi] for a "
                    "symmetric "
                    f"hull), got {h[0]:.6g} .. {h[-1]:.6g} rad"
                )
            gaps = np.diff(np.concatenate([h, [h[0] + 2.0 * math.pi]]))
            if gaps.max() > MAX_HEADING_GAP_RAD + tol:
                raise InputError(
                    f"LinearResponse: headings leave a gap of {math.degrees(gaps.max()):.1f} deg (at most "
                    f"{math.degrees(MAX_HEADING_GAP_RAD):.0f} deg); cover [0, 360) deg, or exactly [0, 180] "
                    "deg "
                    "for a port/starboard-symmetric hull"
                )
            h_ext = np.concatenate([h, [h[0] + 2.0 * math.pi]])
            t_ext = np.concatenate([t, t[:, :, :1]], axis=2)
        for a in (w, h, t, h_ext, t_ext):
            a.flags.writeable = False
        object.__setattr__(self, "omega_rad_s", w)
        object.__setattr__(self, "heading_rad", h)
        object.__setattr__(self, "transfer", t)
        object.__setattr__(self, "_heading_ext", h_ext)
        object.__setattr__(self, "_transfer_ext", np.ascontiguousarray(t_ext))

    @property
    def symmetric(self) -> bool:
        """True when the table spans [0, pi] and the other half is its mirror image."""
        return bool(self.heading_rad[-1] == math.pi and self.heading_rad[0] == 0.0)

    @property
    def omega_range_rad_s(self) -> tuple[float, float]:
        return float(self.omega_rad_s[0]), float(self.omega_rad_s[-1])

    def evaluate(self, omega: npt.ArrayLike, mu: npt.ArrayLike) -> npt.NDArray[np.complex128]:
        """H(omega, mu) for every channel, interpolated (class docstring).

        Parameters
        ----------
        omega : array_like
            Wave frequencies [rad/s].
        mu : array_like
            Encounter angles [rad], any real value (taken modulo 2 pi); broadcast with omega.

        Returns
        -------
        np.ndarray of complex, shape (6,) + broadcast shape
            Zero where omega is outside the table's range.
        """
        w, m = np.broadcast_arrays(np.asarray(omega, dtype=np.float64), np.asarray(mu, dtype=np.float64))
        out = np.empty((N_RESPONSE, w.size), dtype=np.complex128)
        _interpolate_many(
            self.omega_rad_s, self._heading_ext, self._transfer_ext, np.ravel(w), np.ravel(m), out
        )
        return out.reshape((N_RESPONSE,) + w.shape)

    @property
    def tables(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
        """(omega (n_w,), headings extended to one full period (n_ext,), transfer (6, n_w, n_ext)): the
        arrays :func:`interpolate_point` takes (for compiled callers)."""
        return self.omega_rad_s, self._heading_ext, self._transfer_ext

    def energy_fraction_outside(self, omega: npt.ArrayLike, density: npt.ArrayLike) -> float:
        """Fraction [-] of a spectrum's m0 at frequencies outside [omega_rad_s[0], omega_rad_s[-1]].

        Parameters
        ----------
        omega : array_like, shape (n,)
            Ascending frequencies [rad/s] that resolve the spectrum.
        density : array_like, shape (n,)
            S(omega) [m^2 s/rad].
        """
        w = np.asarray(omega, dtype=np.float64)
        s = np.asarray(density, dtype=np.float64)
        total = float(np.trapezoid(s, w))
        if total <= 0.0:
            return 0.0
        lo, hi = self.omega_range_rad_s
        inside = np.linspace(max(lo, w[0]), min(hi, w[-1]), 4001)
        kept = float(np.trapezoid(np.interp(inside, w, s), inside)) if inside[-1] > inside[0] else 0.0
        return max(0.0, 1.0 - kept / total)


@njit(cache=True, nogil=True, error_model="numpy")
def interpolate_point(
    grid_w: npt.NDArray[np.float64],
    grid_h: npt.NDArray[np.float64],
    table: npt.NDArray[np.complex128],
    w: float,
    mu: float,
    out: npt.NDArray[np.complex128],
    col: int,
) -> None:
    """out[:, col] = H(w, mu): bilinear in (omega, mu) of real and imaginary parts, mu periodic, zero outside
    the frequency range.  ``grid_h`` spans one full period (last = first + 2 pi) and ``table`` holds its
    columns (:attr:`LinearResponse.tables`).  The one implementation behind :meth:`LinearResponse.evaluate`
    and the synthesis kernels."""
    n_w = grid_w.shape[0]
    n_h = grid_h.shape[0]
    if not (w >= grid_w[0] and w <= grid_w[n_w - 1]):
        for c in range(table.shape[0]):
            out[c, col] = 0.0
        return
    i = min(max(np.searchsorted(grid_w, w, side="right") - 1, 0), n_w - 2)
    f = (w - grid_w[i]) / (grid_w[i + 1] - grid_w[i])
    m = grid_h[0] + (mu - grid_h[0]) % (2.0 * math.pi)
    j = min(max(np.searchsorted(grid_h, m, side="right") - 1, 0), n_h - 2)
    g = (m - grid_h[j]) / (grid_h[j + 1] - grid_h[j])
    for c in range(table.shape[0]):
        out[c, col] = (
            (1.0 - f) * (1.0 - g) * table[c, i, j]
            + f * (1.0 - g) * table[c, i + 1, j]
            + (1.0 - f) * g * table[c, i, j + 1]
            + f * g * table[c, i + 1, j + 1]
        )


@njit(cache=True, nogil=True, error_model="numpy")
def _interpolate_many(
    grid_w: npt.NDArray[np.float64],
    grid_h: npt.NDArray[np.float64],
    table: npt.NDArray[np.complex128],
    w: npt.NDArray[np.float64],
    mu: npt.NDArray[np.float64],
    out: npt.NDArray[np.complex128],
) -> None:
    for k in range(w.shape[0]):
        interpolate_point(grid_w, grid_h, table, w[k], mu[k], out, k)


def check_frequency_range(
    response: LinearResponse,
    omega: npt.ArrayLike,
    density: npt.ArrayLike,
    threshold: float = DEFAULT_RANGE_THRESHOLD,
    what: str = "the sea state",
) -> float:
    """The energy fraction of a spectrum outside the response's frequency range; warns above ``threshold``.

    Returns the fraction [-]; the warning (:class:`FrequencyRangeWarning`) names it and both ranges.
    """
    fraction = response.energy_fraction_outside(omega, density)
    if fraction > threshold:
        lo, hi = response.omega_range_rad_s
        warnings.warn(
            f"{fraction:.2%} of the wave energy of {what} lies outside the frequency range "
            f"{lo:.3g} .. {hi:.3g} rad/s of the response database ({response.source or 'LinearResponse'}); "
            "the ship motions and the roll moment take no part of it (zero response there)",
            FrequencyRangeWarning,
            stacklevel=2,
        )
    return fraction


# --------------------------------------------------------------------------------------------- closed form


def _sinc(u: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """sin(u) / u (1 at 0)."""
    return np.sinc(np.asarray(u) / math.pi)


def _waterplane_factor(u: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """3 (sin u - u cos u) / u^3 = 3 j1(u) / u (1 at 0): the y- (or x-) weighted average of e^{i 2 u y/B}."""
    u = np.asarray(u, dtype=np.float64)
    small = np.abs(u) < 1e-2
    us = np.where(small, 1.0, u)
    exact = 3.0 * (np.sin(us) - us * np.cos(us)) / us**3
    series = 1.0 - u**2 / 10.0 + u**4 / 280.0
    return np.where(small, series, exact)


def closed_form_transfer(
    omega: npt.ArrayLike, mu: npt.ArrayLike, vessel: Vessel
) -> npt.NDArray[np.complex128]:
    """Closed-form transfer functions of a homogeneous box-like hull (a rough estimate).

    With k = omega^2 / g, L, B, T the vessel's main dimensions, C_b = m_s / (rho L B T), the box breadth
    B_e = C_b B, kappa = exp(-k T) (Smith factor), A = 2 sin(k B_e / 2) exp(-k T), q = A^2 / (k B_e):

    - heave, pitch: Jensen, Mansour & Olsen (2004), Ocean Engineering 31, at zero speed, with the phases of
      their strip-theory derivation (added mass = displaced mass, damping from the 2-D wave amplitude ratio):
      dyn = kappa ((1 - k T) - i q) / ((1 - 2 k T) - i q),
      heave = dyn sinc(k_x L / 2), pitch = -i dyn k_x W(k_x L / 2), k_x = k cos(mu),
      sinc(u) = sin(u)/u, W(u) = 3 (sin u - u cos u) / u^3.  Limits: heave -> 1, pitch -> -i k cos(mu)
      (pitch is positive bow down, so the ship follows the wave slope).
    - surge, sway: the ship follows the water-particle motion at mid-draught, averaged over its length:
      surge = i cos(mu) e^{-k T/2} sinc(k_x L/2), sway = i sin(mu) e^{-k T/2} sinc(k_x L/2).  (A particle's
      horizontal displacement is +i e^{kz} (cos mu, sin mu) times the elevation in the e^{-i omega t}
      convention: forward under the crest.)
    - yaw: 0.
    - roll exciting moment: C44 times the waterplane-weighted transverse wave slope at mid-draught,
      n_e = i C44 k sin(mu) e^{-k T/2} sinc(k_x L/2) W(k sin(mu) B/2), C44 = m_s g GM: the least-squares
      plane through the elevation over the waterplane (weights y^2) tilts by i k sin(mu) sinc W, and at low
      frequency n_e -> i C44 k sin(mu) (the quasi-static heel follows the wave slope, positive = starboard
      down when the surface rises to port).  No diffraction, no radiation, no sway/yaw coupling moment.

    Parameters
    ----------
    omega : array_like
        [rad/s], >= 0.
    mu : array_like
        Encounter angle [rad]; broadcast with omega.
    vessel : Vessel
        Main dimensions, mass and GM.

    Returns
    -------
    np.ndarray of complex, shape (6,) + broadcast shape
        In :data:`RESPONSE_CHANNELS` order and :data:`TRANSFER_UNITS`.
    """
    w, m = np.broadcast_arrays(np.asarray(omega, dtype=np.float64), np.asarray(mu, dtype=np.float64))
    length, breadth, draught = vessel.length_pp_m, vessel.breadth_m, vessel.draught_m
    cb = vessel.mass_kg / (SEAWATER_DENSITY_KG_M3 * length * breadth * draught)
    b_e = cb * breadth
    k = w**2 / GRAVITY_M_S2
    kx = k * np.cos(m)
    x = 0.5 * k * b_e
    q = 2.0 * np.sin(x) * _sinc(x) * np.exp(-2.0 * k * draught)  # A^2 / (k B_e) without dividing by k
    dyn = np.exp(-k * draught) * ((1.0 - k * draught) - 1j * q) / ((1.0 - 2.0 * k * draught) - 1j * q)
    along = _sinc(0.5 * kx * length)
    particle = 1j * np.exp(-0.5 * k * draught) * along
    c44 = vessel.roll_stiffness_nm_per_rad
    out = np.zeros((N_RESPONSE,) + w.shape, dtype=np.complex128)
    out[0] = particle * np.cos(m)
    out[1] = particle * np.sin(m)
    out[2] = dyn * along
    out[3] = -1j * dyn * kx * _waterplane_factor(0.5 * kx * length)
    out[5] = (
        1j
        * c44
        * k
        * np.sin(m)
        * np.exp(-0.5 * k * draught)
        * along
        * _waterplane_factor(0.5 * k * np.sin(m) * breadth)
    )
    return out


def closed_form_response(
    vessel: Vessel, omega_rad_s: npt.ArrayLike | None = None, heading_rad: npt.ArrayLike | None = None
) -> LinearResponse:
    """:func:`closed_form_transfer` of ``vessel`` tabulated (a rough estimate, for a vessel without a
    hydrodynamic database).

    Default grid: omega 0.01 .. 8 rad/s every 0.01 rad/s, mu 0 .. 180 deg every 5 deg (symmetric hull).
    """
    w = CLOSED_FORM_OMEGA_RAD_S if omega_rad_s is None else np.asarray(omega_rad_s, dtype=np.float64)
    h = CLOSED_FORM_HEADING_RAD if heading_rad is None else np.asarray(heading_rad, dtype=np.float64)
    transfer = closed_form_transfer(w[:, None], h[None, :], vessel)
    if abs(h[-1] - math.pi) < 1e-9 and abs(h[0]) < 1e-9:  # exact zeros where symmetry demands them
        for c in np.flatnonzero(MIRROR_SIGN < 0.0):
            transfer[c][:, [0, -1]] = 0.0
    return LinearResponse(
        w,
        h,
        transfer,
        source=f"closed-form box-hull estimate for {vessel.name} (no hydrodynamic database)",
    )
