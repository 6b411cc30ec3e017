"""The equivalent wave (Söding's development of Grim's effective wave, Hatecke et al. 2014 p. 5).

The irregular surface along the ship's centreline is replaced by one harmonic wave whose length is the
ship's length L (wave number k_L = 2 pi / L): a least-squares fit

    zeta(x) ~ c + a cos(k_L x) + b sin(k_L x)      at stations x_i along the centreline (x from the CG)

gives the equivalent wave's height H = 2 sqrt(a^2 + b^2) (crest to trough, >= 0) and crest position
x_c = atan2(b, a) / k_L modulo L, in [0, L) from the CG (x forward).  The righting-lever table of the
integrator is indexed by (heel, H, x_c).

The fit is linear in the elevations, (c, a, b) = P zeta with P (3, n_stations) the pseudo-inverse of the
design matrix.  So the synthesis need not synthesise the elevation at every station: for a wave component
of frequency omega and direction theta the coefficients a and b respond to the elevation at the CG with the
transfer functions G_a,b(omega, theta) = sum_i P[1|2, i] exp(i k x_i cos theta) (k = omega^2 / g), and H and
x_c are taken from the synthesised a(t), b(t) (:func:`coefficient_transfer`, :func:`height_and_crest`).

Stations: by default 21 at the centres of 21 equal segments of [-L/2, L/2] (:func:`centreline_stations`),
which makes the fit an orthogonal projection (P = [1, 2 cos(k_L x_i), 2 sin(k_L x_i)] / n); the CG is taken
at mid-length (the vessel description gives no longitudinal CG).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import njit

from hooksim_core.errors import InputError
from hooksim_core.model.description import GRAVITY_M_S2

DEFAULT_STATIONS = 21


def centreline_stations(length_m: float, n_stations: int = DEFAULT_STATIONS) -> npt.NDArray[np.float64]:
    """x [m] from the CG of ``n_stations`` stations at the centres of equal segments of [-L/2, L/2]."""
    length = float(length_m)
    if not (math.isfinite(length) and length > 0.0):
        raise InputError(f"ship length = {length_m!r} is out of range: must be finite and > 0 [m]")
    n = int(n_stations)
    if n < 3:
        raise InputError(f"n_stations = {n_stations!r}: the fit of 3 coefficients needs >= 3 stations")
    return (np.arange(n, dtype=np.float64) + 0.5) * (length / n) - 0.5 * length


def fit_matrix(x_stations_m: npt.ArrayLike, length_m: float) -> npt.NDArray[np.float64]:
    """P (3, n_stations) with (c, a, b) = P zeta: the least-squares fit of c + a cos(k_L x) + b sin(k_L x).

    Raises InputError when the stations cannot determine a and b (fewer than 3 distinct phases of k_L x).
    """
    x = np.asarray(x_stations_m, dtype=np.float64)
    length = float(length_m)
    if x.ndim != 1 or len(x) < 3 or not np.all(np.isfinite(x)):
        raise InputError(f"x_stations_m must be 1-D with >= 3 finite values [m], got shape {x.shape}")
    if not (math.isfinite(length) and length > 0.0):
        raise InputError(f"ship length = {length_m!r} is out of range: must be finite and > 0 [m]")
    k = 2.0 * math.pi / length
    design = np.stack([np.ones_like(x), np.cos(k * x), np.sin(k * x)], axis=1)
    if np.linalg.matrix_rank(design) < 3:
        raise InputError("the stations do not determine the equivalent wave (design matrix of rank < 3)")
    return np.linalg.pinv(design)


# Cephes atan (S. L. Moshier): atan(x) = x + x z P(z) / Q(z), z = x^2, for |x| <= 0.66.
_P = (-8.750608600031904122785e-1, -1.615753718733365076637e1, -7.500855792314704667340e1,
      -1.228866684490136173410e2, -6.485021904942025371773e1)  # fmt: skip
_Q = (2.485846490142306297962e1, 1.650270098316988542046e2, 4.328810604912902668951e2,
      4.853903996359136964868e2, 1.945506571482613964425e2)  # fmt: skip
_MOREBITS = 6.123233995736765886130e-17  # pi/4 - its float64 value, as Cephes adds it


@njit(cache=True, inline="always", error_model="numpy")
def atan2(y: float, x: float) -> float:
    """atan2(y, x) [rad] in [-pi, pi], within 2 ulp of the C library's, branch-free so that loops over it
    vectorise (ten times faster than libm for the 10^7 crest positions of a batch).  No fastmath: the same
    bits wherever it is inlined."""
    ax = abs(x)
    ay = abs(y)
    hi = max(ax, ay)
    t = min(ax, ay) / hi if hi > 0.0 else 0.0
    big = t > 0.66
    u = (t - 1.0) / (t + 1.0) if big else t
    z = u * u
    p = (((_P[0] * z + _P[1]) * z + _P[2]) * z + _P[3]) * z + _P[4]
    q = ((((z + _Q[0]) * z + _Q[1]) * z + _Q[2]) * z + _Q[3]) * z + _Q[4]
    r = u + u * (z * p / q)
    r = 0.25 * math.pi + (r + 0.5 * _MOREBITS) if big else r
    r = 0.5 * math.pi - r if ay > ax else r
    r = math.pi - r if x < 0.0 else r
    return -r if y < 0.0 else r


@njit(cache=True, inline="always", error_model="numpy")
def crest_point(a: float, b: float, length: float) -> float:
    """x_c in [0, L) [m] of one pair of fit coefficients a, b [m] for a ship of length L [m]."""
    crest = atan2(b, a) * (length / (2.0 * math.pi))  # in [-L/2, L/2]
    crest = crest + length if crest < 0.0 else crest
    return crest - length if crest >= length else crest  # a tiny negative value rounds up to L


@njit(cache=True, inline="always", error_model="numpy")
def height_point(a: float, b: float) -> float:
    """H = 2 sqrt(a^2 + b^2) [m] of one pair of fit coefficients a, b [m]."""
    return 2.0 * math.sqrt(a * a + b * b)


@njit(cache=True, error_model="numpy")
def _height_and_crest_many(
    a: npt.NDArray[np.float64],
    b: npt.NDArray[np.float64],
    length: float,
    height: npt.NDArray[np.float64],
    crest: npt.NDArray[np.float64],
) -> None:
    for i in range(a.shape[0]):  # two loops without tuples: both vectorise
        height[i] = height_point(a[i], b[i])
    for i in range(a.shape[0]):
        crest[i] = crest_point(a[i], b[i], length)


def height_and_crest(
    a: npt.ArrayLike, b: npt.ArrayLike, length_m: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """H = 2 sqrt(a^2 + b^2) [m] and x_c = atan2(b, a) / k_L mod L in [0, L) [m] from the fit coefficients
    (any shape, broadcast together)."""
    a, b = np.broadcast_arrays(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64))
    height = np.empty(a.size)
    crest = np.empty(a.size)
    _height_and_crest_many(np.ravel(a), np.ravel(b), float(length_m), height, crest)
    return height.reshape(a.shape), crest.reshape(a.shape)


def fit_equivalent_wave(
    elevation_m: npt.ArrayLike, x_stations_m: npt.ArrayLike, length_m: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Fit the equivalent wave to elevations along the centreline.

    Parameters
    ----------
    elevation_m : array_like, shape (..., n_stations)
        zeta at the stations [m]; any leading axes (time, realisation, ...).
    x_stations_m : array_like, shape (n_stations,)
        Station positions along the centreline, x forward from the CG [m].
    length_m : float
        Ship length L = the equivalent wave's length [m].

    Returns
    -------
    height_m : np.ndarray, shape (...)
        Crest-to-trough height H >= 0 [m].
    crest_m : np.ndarray, shape (...)
        Crest position x_c in [0, L) from the CG [m].
    """
    zeta = np.asarray(elevation_m, dtype=np.float64)
    p = fit_matrix(x_stations_m, length_m)
    if zeta.shape[-1:] != (p.shape[1],):
        raise InputError(
            f"elevation_m must have the stations on its last axis ({p.shape[1]}), got shape {zeta.shape}"
        )
    coefficients = zeta @ p.T  # (..., 3): c, a, b
    return height_and_crest(coefficients[..., 1], coefficients[..., 2], length_m)


def coefficient_transfer(
    omega: npt.ArrayLike, direction_rad: npt.ArrayLike, x_stations_m: npt.ArrayLike, length_m: float
) -> npt.NDArray[np.complex128]:
    """Transfer functions of the fit coefficients (a, b) relative to the elevation at the CG.

    G(omega, theta) = P[1:3] exp(i k x cos theta), k = omega^2 / g: a wave component A e^{-i omega t} at the
    CG makes a(t) = Re{G_a A e^{-i omega t}}, b(t) likewise.

    Parameters
    ----------
    omega : array_like
        [rad/s].
    direction_rad : array_like
        Travel direction theta (encounter-angle convention) [rad]; broadcast with omega.
    x_stations_m, length_m
        As for :func:`fit_equivalent_wave`.

    Returns
    -------
    np.ndarray of complex, shape (2,) + broadcast shape
        G_a, G_b [m/m].
    """
    w, d = np.broadcast_arrays(
        np.asarray(omega, dtype=np.float64), np.asarray(direction_rad, dtype=np.float64)
    )
    p = fit_matrix(x_stations_m, length_m)
    x = np.asarray(x_stations_m, dtype=np.float64)
    kx = (w**2 / GRAVITY_M_S2) * np.cos(d)
    out = np.zeros((2,) + w.shape, dtype=np.complex128)
    for i, xi in enumerate(x):  # one station at a time: no (n_stations, ...) temporary
        e = np.exp(1j * kx * xi)
        out[0] += p[1, i] * e
        out[1] += p[2, i] * e
    return out
