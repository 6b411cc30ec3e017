"""Wave spectra, spectral moments and wave-period definitions (one-sided, in circular frequency).

Every density here is a one-sided wave-elevation spectrum S(omega) [m^2 s/rad] over omega >= 0 [rad/s], so
that the elevation variance is m0 = integral of S d omega and the significant wave height is
Hs = Hm0 = 4 sqrt(m0).  Spectral moments m_n = integral of omega^n S d omega [m^2 (rad/s)^n].

Periods (all [s]):

- Tp, the peak period: 2 pi / omega_p at the maximum of S.
- T1 = 2 pi m0 / m1, the mean period (T_m01).
- Tz = 2 pi sqrt(m0 / m2), the mean zero-up-crossing period (T_m02).
- T_s, the seed paper's "significant wave period", is not defined there.  We map it to T1
  (:data:`SIGNIFICANT_PERIOD_KIND`, :func:`tp_from_significant_period`): the E4-ROLLS line of work the paper
  builds on describes sea states by H_1/3 and T1, as the ITTC (1978) two-parameter spectrum does; T1 is the
  moment-based counterpart of the visually observed "period of the significant waves"; and unlike
  T_1/3 (the mean period of the highest third of the zero-crossing waves) it follows from the spectrum
  without a wave-by-wave analysis.  For JONSWAP with gamma = 3.3, T1 = 0.834 Tp, so T_s = 9.5 s means
  Tp = 11.4 s.  This is a reading, not a fact of the paper; changing it means changing one function.

Sources: DNV-RP-C205 (2010), sec. 3.5.5 (Pierson-Moskowitz and JONSWAP, the gamma rule of 3.5.5.5) and
ITTC (1978) for the two-parameter spectrum in terms of T1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import numpy.typing as npt
from scipy import integrate, optimize

from hooksim_core.errors import InputError

JONSWAP_SIGMA_BELOW_PEAK = 0.07  # sigma_a for omega <= omega_p, DNV-RP-C205 3.5.5.1
JONSWAP_SIGMA_ABOVE_PEAK = 0.09  # sigma_b for omega > omega_p
GAMMA_RANGE = (1.0, 10.0)  # accepted peak enhancement factors [-] (DNV: about 1 to 7 in practice)
PERIOD_KINDS = ("tp", "t1", "tz")
SIGNIFICANT_PERIOD_KIND = "t1"  # the paper's T_s is read as T1 = 2 pi m0 / m1 (module docstring)


def _check_positive(name: str, value: float, unit: str) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise InputError(f"{name} must be finite and > 0 [{unit}], got {value!r}")
    return value


def _omega_array(omega: npt.ArrayLike) -> npt.NDArray[np.float64]:
    w = np.asarray(omega, dtype=np.float64)
    if not np.all(np.isfinite(w)) or np.any(w < 0.0):
        raise InputError("omega must be finite and >= 0 [rad/s]")
    return w


# --------------------------------------------------------------------------------------------- JONSWAP / PM


def jonswap_gamma_dnv(hs: float, tp: float) -> float:
    """Peak enhancement factor from Tp / sqrt(Hs), DNV-RP-C205 (2010) sec. 3.5.5.5.

    gamma = 5 for Tp/sqrt(Hs) <= 3.6, exp(5.75 - 1.15 Tp/sqrt(Hs)) between 3.6 and 5, 1 above 5
    (Tp in s, Hs in m).

    Parameters
    ----------
    hs : float
        Significant wave height [m].
    tp : float
        Peak period [s].

    Returns
    -------
    float
        gamma [-], in [1, 5].
    """
    ratio = _check_positive("tp", tp, "s") / math.sqrt(_check_positive("hs", hs, "m"))
    if ratio <= 3.6:
        return 5.0
    if ratio < 5.0:
        return math.exp(5.75 - 1.15 * ratio)
    return 1.0


def _check_gamma(gamma: float) -> float:
    gamma = float(gamma)
    lo, hi = GAMMA_RANGE
    if not (math.isfinite(gamma) and lo <= gamma <= hi):
        raise InputError(f"JONSWAP gamma must be in [{lo:g}, {hi:g}] [-], got {gamma!r}")
    return gamma


def jonswap_shape(nu: npt.NDArray[np.float64], gamma: float) -> npt.NDArray[np.float64]:
    """Un-normalised dimensionless JONSWAP shape s(nu), nu = omega / omega_p (PM for gamma = 1)."""
    s = np.zeros_like(nu)
    pos = nu > 0.0
    v = nu[pos]
    s[pos] = (5.0 / 16.0) * v**-5 * np.exp(-1.25 * v**-4)
    if gamma != 1.0:
        sigma = np.where(v <= 1.0, JONSWAP_SIGMA_BELOW_PEAK, JONSWAP_SIGMA_ABOVE_PEAK)
        s[pos] *= gamma ** np.exp(-0.5 * ((v - 1.0) / sigma) ** 2)
    return s


def _dimensionless_moment_raw(n: int, gamma: float) -> float:
    def f(v: float) -> float:
        return v**n * float(jonswap_shape(np.array([v]), gamma)[0])

    # split at the peak (kink of sigma) and around it; the tail decays like nu^(n-5)
    parts = [(0.05, 0.8), (0.8, 1.0), (1.0, 1.3), (1.3, 4.0), (4.0, np.inf)]
    return sum(integrate.quad(f, a, b, limit=200, epsabs=0.0, epsrel=1e-12)[0] for a, b in parts)


@lru_cache(maxsize=256)
def jonswap_normalisation(gamma: float) -> float:
    """Factor A_gamma that makes 4 sqrt(m0) = Hs exactly for the JONSWAP shape of DNV-RP-C205 3.5.5.1.

    DNV gives the approximation A_gamma = 1 - 0.287 ln(gamma); we integrate numerically instead, so that the
    spectrum's Hs is the Hs asked for (the approximation is 0.24 % high in m0 at gamma = 3.3, 1.8 % low
    at gamma = 7).

    Parameters
    ----------
    gamma : float
        Peak enhancement factor [-].

    Returns
    -------
    float
        A_gamma [-] (1 for gamma = 1).
    """
    gamma = _check_gamma(gamma)
    if gamma == 1.0:
        return 1.0
    return (1.0 / 16.0) / _dimensionless_moment_raw(0, gamma)


@lru_cache(maxsize=1024)
def _dimensionless_moment(n: int, gamma: float) -> float:
    """mu_n = m_n / (Hs^2 omega_p^n) of the normalised JONSWAP spectrum (mu_0 = 1/16)."""
    if gamma == 1.0:  # Pierson-Moskowitz in closed form: (1/16) 1.25^(n/4) Gamma(1 - n/4)
        return (1.0 / 16.0) * 1.25 ** (n / 4.0) * math.gamma(1.0 - n / 4.0)
    return jonswap_normalisation(gamma) * _dimensionless_moment_raw(n, gamma)


def _resolve_gamma(gamma: float | None, hs: float | None, tp: float) -> float:
    if gamma is not None:
        return _check_gamma(gamma)
    if hs is None:
        raise InputError("JONSWAP gamma not given: Hs [m] is needed to derive it (DNV-RP-C205 3.5.5.5)")
    return jonswap_gamma_dnv(hs, tp)


def jonswap_spectrum(
    omega: npt.ArrayLike, hs: float, tp: float, gamma: float | None = None
) -> npt.NDArray[np.float64]:
    """JONSWAP spectrum, DNV-RP-C205 (2010) sec. 3.5.5.1, normalised so that 4 sqrt(m0) = Hs.

    S(omega) = A_gamma (5/16) Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega/omega_p)^-4)
    gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)), sigma = 0.07 (omega <= omega_p) or 0.09.

    Parameters
    ----------
    omega : array_like
        Wave frequencies [rad/s], >= 0 (S(0) = 0).
    hs : float
        Significant wave height Hm0 [m].
    tp : float
        Peak period [s].
    gamma : float, optional
        Peak enhancement factor [-] in [1, 10]; None derives it from Tp / sqrt(Hs) (DNV-RP-C205 3.5.5.5).

    Returns
    -------
    np.ndarray, shape of omega
        One-sided spectral density [m^2 s/rad].
    """
    w = _omega_array(omega)
    hs = _check_positive("hs", hs, "m")
    tp = _check_positive("tp", tp, "s")
    g = _resolve_gamma(gamma, hs, tp)
    wp = 2.0 * math.pi / tp
    return hs**2 / wp * jonswap_normalisation(g) * jonswap_shape(w / wp, g)


def pierson_moskowitz_spectrum(omega: npt.ArrayLike, hs: float, tp: float) -> npt.NDArray[np.float64]:
    """Pierson-Moskowitz spectrum, DNV-RP-C205 (2010) sec. 3.5.5.1 (JONSWAP with gamma = 1).

    S(omega) = (5/16) Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega/omega_p)^-4); the same as the ITTC (1978)
    two-parameter spectrum 173 Hs^2 T1^-4 omega^-5 exp(-691 T1^-4 omega^-4) with T1 = 0.772 Tp
    (:func:`ittc_spectrum`).

    Parameters
    ----------
    omega : array_like
        Wave frequencies [rad/s], >= 0.
    hs : float
        Significant wave height [m].
    tp : float
        Peak period [s].

    Returns
    -------
    np.ndarray
        [m^2 s/rad].
    """
    return jonswap_spectrum(omega, hs, tp, gamma=1.0)


def ittc_spectrum(omega: npt.ArrayLike, hs: float, t1: float) -> npt.NDArray[np.float64]:
    """ITTC (1978) two-parameter spectrum in terms of the mean period T1 = 2 pi m0 / m1.

    S(omega) = 173 Hs^2 / (T1^4 omega^5) exp(-691 / (T1^4 omega^4)): the Pierson-Moskowitz shape; here
    evaluated exactly as :func:`pierson_moskowitz_spectrum` with Tp = T1 / (T1/Tp of PM).

    Parameters
    ----------
    omega : array_like
        Wave frequencies [rad/s].
    hs : float
        Significant wave height [m].
    t1 : float
        Mean period T1 [s].

    Returns
    -------
    np.ndarray
        [m^2 s/rad].
    """
    t1 = _check_positive("t1", t1, "s")
    return pierson_moskowitz_spectrum(omega, hs, t1 / period_ratio("t1", 1.0))


# ------------------------------------------------------------------------------------------- moments, periods


def spectral_moment(omega: npt.ArrayLike, density: npt.ArrayLike, order: int) -> float:
    """m_n = integral of omega^n S(omega) d omega of a tabulated spectrum (trapezoidal rule).

    Parameters
    ----------
    omega : array_like, shape (n,)
        Ascending frequencies [rad/s].
    density : array_like, shape (n,)
        S(omega) [m^2 s/rad].
    order : int
        n (0, 1, 2, ...; negative orders need omega > 0).

    Returns
    -------
    float
        m_n [m^2 (rad/s)^n].
    """
    w = np.asarray(omega, dtype=np.float64)
    s = np.asarray(density, dtype=np.float64)
    return float(np.trapezoid(w**order * s, w))


def jonswap_moment(order: int, hs: float, tp: float, gamma: float | None = None) -> float:
    """m_n of the continuous JONSWAP spectrum (numerical quadrature; closed form for gamma = 1).

    Parameters
    ----------
    order : int
        0, 1 or 2 (m4 and higher diverge for an omega^-5 tail).
    hs, tp : float
        [m], [s].
    gamma : float, optional
        [-]; None: DNV-RP-C205 3.5.5.5.

    Returns
    -------
    float
        m_n [m^2 (rad/s)^n].
    """
    if order not in (-1, 0, 1, 2, 3):
        raise InputError(f"spectral moment order must be -1 .. 3 for an omega^-5 tail, got {order!r}")
    hs = _check_positive("hs", hs, "m")
    tp = _check_positive("tp", tp, "s")
    g = _resolve_gamma(gamma, hs, tp)
    return hs**2 * (2.0 * math.pi / tp) ** order * _dimensionless_moment(order, g)


def period_ratio(kind: str, gamma: float) -> float:
    """T_kind / Tp of the JONSWAP spectrum (numerical moments): 'tp' -> 1, 't1', 'tz'.

    For gamma = 3.3: T1/Tp = 0.834, Tz/Tp = 0.777; for gamma = 1 (PM): 0.772 and 0.710 (DNV-RP-C205
    3.5.5 gives polynomial fits to these, within 0.2 % of ours for gamma 1 .. 7).

    Parameters
    ----------
    kind : str
        One of :data:`PERIOD_KINDS`.
    gamma : float
        [-].

    Returns
    -------
    float
        [-].
    """
    g = _check_gamma(gamma)
    if kind == "tp":
        return 1.0
    if kind == "t1":
        return _dimensionless_moment(0, g) / _dimensionless_moment(1, g)
    if kind == "tz":
        return math.sqrt(_dimensionless_moment(0, g) / _dimensionless_moment(2, g))
    raise InputError(f"period kind must be one of {', '.join(PERIOD_KINDS)}, got {kind!r}")


def period_from_tp(tp: float, kind: str, gamma: float | None = None, hs: float | None = None) -> float:
    """T1, Tz (or Tp itself) [s] of a JONSWAP spectrum with peak period ``tp`` [s].

    ``gamma`` None derives it from Tp / sqrt(Hs) (DNV-RP-C205 3.5.5.5), which needs ``hs`` [m].
    """
    tp = _check_positive("tp", tp, "s")
    return tp * period_ratio(kind, _resolve_gamma(gamma, hs, tp))


def tp_from_period(period: float, kind: str, gamma: float | None = None, hs: float | None = None) -> float:
    """Peak period Tp [s] of the JONSWAP spectrum whose T_kind is ``period`` [s] ('tp', 't1', 'tz').

    With ``gamma`` given this is a division; with gamma None (derived from Tp / sqrt(Hs), which needs
    ``hs`` [m]) gamma depends on the unknown Tp and the equation is solved for Tp (Brent's method).
    """
    period = _check_positive(kind, period, "s")
    if gamma is not None:
        return period / period_ratio(kind, _check_gamma(gamma))
    if hs is None:
        raise InputError("JONSWAP gamma not given: Hs [m] is needed to derive it (DNV-RP-C205 3.5.5.5)")
    if kind == "tp":
        return period
    ratio_lo = period_ratio(kind, 1.0)  # the ratios grow with gamma; gamma is within [1, 5]
    return optimize.brentq(
        lambda tp: period_from_tp(tp, kind, None, hs) - period, period, period / ratio_lo * 1.01, xtol=1e-12
    )


def tp_from_significant_period(ts: float, gamma: float | None = None, hs: float | None = None) -> float:
    """Peak period Tp [s] for the paper's significant wave period T_s [s], read as T1 (module docstring)."""
    return tp_from_period(ts, SIGNIFICANT_PERIOD_KIND, gamma, hs)


def significant_period_from_tp(tp: float, gamma: float | None = None, hs: float | None = None) -> float:
    """The paper's T_s [s] (= T1, module docstring) of a JONSWAP spectrum with peak period ``tp`` [s]."""
    return period_from_tp(tp, SIGNIFICANT_PERIOD_KIND, gamma, hs)


# --------------------------------------------------------------------------------------------- tables


@dataclass(frozen=True, eq=False)
class SpectrumTable:
    """A user-supplied wave spectrum, linear between its points and zero outside them.

    Attributes
    ----------
    omega_rad_s : np.ndarray, shape (n,)
        Strictly ascending frequencies [rad/s], >= 0, n >= 3.
    density_m2_s_rad : np.ndarray, shape (n,)
        One-sided S(omega) [m^2 s/rad], finite and >= 0, not all zero.
    name : str
        Where it comes from (for messages).
    """

    omega_rad_s: npt.NDArray[np.float64] = field(repr=False)
    density_m2_s_rad: npt.NDArray[np.float64] = field(repr=False)
    name: str = "spectrum table"

    def __post_init__(self) -> None:
        w = np.array(self.omega_rad_s, dtype=np.float64)
        s = np.array(self.density_m2_s_rad, dtype=np.float64)
        what = self.name
        if w.ndim != 1 or s.shape != w.shape:
            raise InputError(
                f"{what}: omega_rad_s and density_m2_s_rad must be 1-D of the same length, "
                f"got shapes {w.shape} and {s.shape}"
            )
        if len(w) < 3:
            raise InputError(f"{what}: needs at least 3 points, got {len(w)}")
        bad = np.flatnonzero(~np.isfinite(w) | (w < 0.0))
        if len(bad):
            raise InputError(
                f"{what}: omega_rad_s[{bad[0]}] = {float(w[bad[0]])!r} must be finite and >= 0 [rad/s]"
            )
        step = np.flatnonzero(np.diff(w) <= 0.0)
        if len(step):
            i = step[0] + 1
            raise InputError(
                f"{what}: omega_rad_s must ascend strictly: omega_rad_s[{i}] = {float(w[i])!r} follows "
                f"{float(w[i - 1])!r}"
            )
        bad = np.flatnonzero(~np.isfinite(s) | (s < 0.0))
        if len(bad):
            raise InputError(
                f"{what}: density_m2_s_rad[{bad[0]}] = {float(s[bad[0]])!r} must be finite and >= 0 "
                "[m^2 s/rad]"
            )
        if not np.any(s > 0.0):
            raise InputError(f"{what}: density_m2_s_rad is zero everywhere (no waves)")
        w.flags.writeable = False
        s.flags.writeable = False
        object.__setattr__(self, "omega_rad_s", w)
        object.__setattr__(self, "density_m2_s_rad", s)

    def density(self, omega: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """S(omega) [m^2 s/rad], linear between the points, 0 outside."""
        return np.interp(_omega_array(omega), self.omega_rad_s, self.density_m2_s_rad, left=0.0, right=0.0)

    def moment(self, order: int) -> float:
        """m_n [m^2 (rad/s)^n] by the trapezoidal rule over the table's points."""
        return spectral_moment(self.omega_rad_s, self.density_m2_s_rad, order)

    @property
    def hs_m(self) -> float:
        """4 sqrt(m0) [m]."""
        return 4.0 * math.sqrt(self.moment(0))

    @property
    def tp_s(self) -> float:
        """2 pi / omega at the largest tabulated density [s]."""
        w = self.omega_rad_s[int(np.argmax(self.density_m2_s_rad))]
        if w <= 0.0:
            raise InputError(f"{self.name}: the spectrum peaks at omega = 0; no peak period")
        return 2.0 * math.pi / w
