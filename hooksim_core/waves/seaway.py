"""Sea states, directional spreading and seeded discretisations of a short-crested irregular sea.

Conventions (docs/conventions.md): a wave component travels in the direction theta, measured like the
encounter angle mu: 0 = towards +x (waves from astern), pi/2 = towards +y (beam waves from starboard),
pi = head seas.  Zero forward speed, so the encounter frequency is the wave frequency.  Deep water:
k = omega^2 / g.  The elevation of a set of components at a point (x, y) of the ship frame (from the CG) is

    zeta(x, y, t) = sum_i a_i cos(k_i (x cos theta_i + y sin theta_i) - omega_i t + eps_i)
                  = Re{ sum_i A_i exp(i (k_i (x cos theta_i + y sin theta_i) - omega_i t)) },
    A_i = a_i e^{i eps_i}

(Capytaine's e^{-i omega t} convention).

Discretisation (one realisation = one seeded draw; docs/seaway.md):

- Batch (FFT) path, :func:`batch_components`: a uniform frequency grid omega_n = n d omega with
  d omega = 2 pi / T_rep, where T_rep = n_fft dt/2 >= duration + dt/2 is the FFT length in time
  (:class:`TimeGrid`), so the signal does not repeat within the simulated duration.  The band holds all but
  ``tail`` (1e-3) of the continuous m0.  One direction per component, drawn from the spreading
  distribution (no phase locking, unlike the double-summation method); phases uniform in [0, 2 pi).
  Amplitudes deterministic a_n = sqrt(2 S(omega_n) d omega): the realised variance over the period T_rep is
  then exactly the discretised m0, so Hs does not scatter between seeds (beyond the few per mille that a
  duration shorter than T_rep leaves).  ``amplitudes="rayleigh"`` draws a_n Rayleigh-distributed with
  E[a_n^2] = 2 S d omega (a Gaussian sea): Hs then scatters between realisations as in a measured record of
  that length (about 2 % standard deviation for 3 h of a typical JONSWAP sea).
- Streaming path, :func:`streaming_components`: a few hundred components, one per frequency bin; the bins
  hold equal shares of a mixture of the spectrum's energy (1 - beta) and of the band's width (beta = 0.25,
  so the tails and the roll-resonance region keep some components), each component at a random frequency
  inside its bin with the bin's exact energy.  Random frequencies never repeat.

Reproducibility: every random number of realisation r of seed s comes from numpy's Philox generator keyed by
``SeedSequence(entropy=s, spawn_key=(r, stream))`` (one stream per purpose), so realisation r is
bit-identical whether it is generated alone, in a batch, in another order or in parallel.  The batch draws
the phase and direction of grid frequency n as the n-th number of its stream, so they do not depend on the
band limits either.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError
from hooksim_core.model.description import GRAVITY_M_S2
from hooksim_core.waves.spectra import (
    SpectrumTable,
    _check_gamma,
    jonswap_gamma_dnv,
    jonswap_normalisation,
    jonswap_shape,
    jonswap_spectrum,
    tp_from_significant_period,
)

SPECTRA = ("jonswap", "pierson_moskowitz")
SPREADING_FUNCTIONS = ("cos2s", "cosn")
AMPLITUDE_MODES = ("deterministic", "rayleigh")
MIN_PEAK_PERIOD_S = 1.0
MAX_STEEPNESS = 1.0 / 7.0  # Hs / lambda_p at which waves break (Stokes' limit of a regular wave)
DEFAULT_TAIL = 1e-3  # fraction of m0 left outside the synthesised band (half below, half above)
DEFAULT_STREAMING_COMPONENTS = 300
DEFAULT_UNIFORM_FRACTION = 0.25
DEFAULT_WELCH_SEGMENT_S = 300.0  # realised spectra: resolution 0.021 rad/s, Tp stable to ~1 % in 3 h

# Random streams (the second element of the SeedSequence spawn key).
_STREAM_PHASE, _STREAM_DIRECTION, _STREAM_AMPLITUDE = 0, 1, 2
_STREAM_BIN_FREQUENCY, _STREAM_BIN_PHASE, _STREAM_BIN_DIRECTION, _STREAM_BIN_AMPLITUDE = 3, 4, 5, 6


class SeawayWarning(UserWarning):
    """A discretisation leaves a noticeable part of the sea state's energy out."""


def wave_number(omega: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Deep-water wave number k = omega^2 / g [rad/m] of frequencies omega [rad/s]."""
    return np.asarray(omega, dtype=np.float64) ** 2 / GRAVITY_M_S2


def _finite(name: str, value: float, unit: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number [{unit}], got {value!r}") from None
    if not math.isfinite(v):
        raise InputError(f"{name} = {v!r} {unit} is not finite: must be a finite number [{unit}]")
    return v


# --------------------------------------------------------------------------------------------- sea state


@dataclass(frozen=True)
class SeaState:
    """A stationary short-crested sea in the ship frame: a frequency spectrum and a directional spreading
    function (the earth-frame form, with a ROS wave direction, is ``waves.sea_state.EarthSeaState``).

    Attributes
    ----------
    hs_m : float
        Significant wave height Hm0 = 4 sqrt(m0) [m], > 0.
    tp_s : float
        Peak period [s], >= 1 s; Hs / lambda_p <= 1/7 with lambda_p = g Tp^2 / (2 pi) (breaking).
    encounter_angle_rad : float
        Encounter angle mu of the mean wave direction [rad] (0 = from astern, pi/2 = from starboard).
    spreading_exponent : float or None
        Spreading exponent: s of cos^2s((theta - mean)/2) (``spreading_function="cos2s"``, the form of the
        ``hooksim_msgs/SeaState`` message) or n of cos^n(theta - mean) (``"cosn"``); >= 0 (0 = cos2s:
        isotropic, cosn: uniform over the half plane).  None or math.inf: long-crested.
    gamma : float, optional
        JONSWAP peak enhancement [-] in [1, 10]; None: from Tp / sqrt(Hs), DNV-RP-C205 3.5.5.5.
    spectrum : str or SpectrumTable
        "jonswap", "pierson_moskowitz" or a table (then use :meth:`from_table`: hs_m, tp_s are the table's).
    spreading_function : str
        "cos2s" (default) or "cosn".
    """

    hs_m: float
    tp_s: float
    encounter_angle_rad: float
    spreading_exponent: float | None
    gamma: float | None = None
    spectrum: str | SpectrumTable = "jonswap"
    spreading_function: str = "cos2s"

    def __post_init__(self) -> None:
        hs = _finite("significant wave height Hs", self.hs_m, "m")
        tp = _finite("peak period Tp", self.tp_s, "s")
        if hs <= 0.0:
            raise InputError(f"significant wave height Hs = {hs!r} m is out of range: must be > 0 [m]")
        if tp <= 0.0:
            raise InputError(f"peak period Tp = {tp!r} s is out of range: must be > 0 [s]")
        if tp < MIN_PEAK_PERIOD_S:
            raise InputError(
                f"peak period Tp = {tp!r} s is out of range: must be >= {MIN_PEAK_PERIOD_S:g} [s] "
                "(shorter periods are not ship-motion waves)"
            )
        wavelength = GRAVITY_M_S2 * tp**2 / (2.0 * math.pi)
        if hs / wavelength > MAX_STEEPNESS:
            raise InputError(
                f"sea state too steep: Hs = {hs:g} m with Tp = {tp:g} s gives Hs / lambda_p = "
                f"{hs / wavelength:.3f} (lambda_p = g Tp^2 / (2 pi) = {wavelength:.3g} m); must be <= 1/7 "
                f"(breaking): Hs <= {MAX_STEEPNESS * wavelength:.3g} m at this Tp, or "
                f"Tp >= {math.sqrt(2.0 * math.pi * hs / (MAX_STEEPNESS * GRAVITY_M_S2)):.3g} s at this Hs"
            )
        mean = _finite("mean wave direction (encounter angle)", self.encounter_angle_rad, "rad")
        if self.spreading_function not in SPREADING_FUNCTIONS:
            raise InputError(
                f"spreading_function = {self.spreading_function!r}: must be one of "
                f"{', '.join(SPREADING_FUNCTIONS)}"
            )
        spreading = self.spreading_exponent
        if spreading is not None:
            try:
                spreading = float(spreading)
            except (TypeError, ValueError):
                raise InputError(f"spreading exponent s must be a number, got {spreading!r}") from None
            if math.isnan(spreading) or spreading < 0.0:
                raise InputError(
                    f"spreading exponent s = {spreading!r} is out of range: must be >= 0 [-] "
                    "(None or inf for long-crested seas)"
                )
            if math.isinf(spreading):
                spreading = None
        spectrum = self.spectrum
        gamma = self.gamma
        if isinstance(spectrum, SpectrumTable):
            if gamma is not None:
                raise InputError("gamma applies to the JONSWAP spectrum only, not to a spectrum table")
            for name, given, actual, unit in (
                ("hs_m", hs, spectrum.hs_m, "m"),
                ("tp_s", tp, spectrum.tp_s, "s"),
            ):
                if abs(given - actual) > 1e-9 * actual:
                    raise InputError(
                        f"{name} = {given:g} {unit} does not match the spectrum table's {actual:.6g} {unit}; "
                        "build the sea state with SeaState.from_table"
                    )
        elif spectrum == "pierson_moskowitz":
            if gamma is not None and float(gamma) != 1.0:
                raise InputError(f"gamma = {gamma!r}: the Pierson-Moskowitz spectrum has gamma = 1")
            gamma = None
        elif spectrum == "jonswap":
            if gamma is not None:
                gamma = _check_gamma(_finite("JONSWAP gamma", gamma, "-"))
        else:
            raise InputError(
                f"spectrum = {spectrum!r}: must be one of {', '.join(SPECTRA)} or a SpectrumTable"
            )
        for name, value in (("hs_m", hs), ("tp_s", tp), ("encounter_angle_rad", mean)):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "spreading_exponent", spreading)
        object.__setattr__(self, "gamma", gamma)

    @classmethod
    def from_table(
        cls,
        table: SpectrumTable,
        encounter_angle_rad: float,
        spreading_exponent: float | None,
        spreading_function: str = "cos2s",
    ) -> SeaState:
        """A sea state with a user-supplied spectrum; Hs and Tp are the table's (4 sqrt(m0), its peak)."""
        return cls(
            table.hs_m, table.tp_s, encounter_angle_rad, spreading_exponent, None, table, spreading_function
        )

    @classmethod
    def from_significant_period(
        cls,
        hs_m: float,
        ts_s: float,
        encounter_angle_rad: float,
        spreading_exponent: float | None,
        gamma: float | None = None,
    ) -> SeaState:
        """A JONSWAP sea state given the paper's significant wave period T_s [s] (read as T1, see
        :mod:`hooksim_core.waves.spectra`) instead of Tp."""
        hs = _finite("significant wave height Hs", hs_m, "m")
        if hs <= 0.0:
            raise InputError(f"significant wave height Hs = {hs!r} m is out of range: must be > 0 [m]")
        tp = tp_from_significant_period(ts_s, gamma, hs)
        return cls(hs, tp, encounter_angle_rad, spreading_exponent, gamma)

    @property
    def long_crested(self) -> bool:
        return self.spreading_exponent is None

    @property
    def gamma_used(self) -> float | None:
        """The peak enhancement actually used [-] (1 for Pierson-Moskowitz, None for a table)."""
        if isinstance(self.spectrum, SpectrumTable):
            return None
        if self.spectrum == "pierson_moskowitz":
            return 1.0
        return self.gamma if self.gamma is not None else jonswap_gamma_dnv(self.hs_m, self.tp_s)

    @property
    def peak_frequency_rad_s(self) -> float:
        return 2.0 * math.pi / self.tp_s

    @property
    def m0_m2(self) -> float:
        """Variance of the elevation of the continuous spectrum [m^2] (Hs^2 / 16)."""
        if isinstance(self.spectrum, SpectrumTable):
            return self.spectrum.moment(0)
        return self.hs_m**2 / 16.0

    def density(self, omega: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """S(omega) [m^2 s/rad] of the frequency spectrum (integrated over direction)."""
        if isinstance(self.spectrum, SpectrumTable):
            return self.spectrum.density(omega)
        return jonswap_spectrum(omega, self.hs_m, self.tp_s, self.gamma_used)

    def band(self, tail: float = DEFAULT_TAIL) -> tuple[float, float]:
        """Frequencies (omega_lo, omega_hi) [rad/s] holding all but ``tail`` of m0 (half below, half above);
        a table's band is its support (the points next to the first and last positive density)."""
        if isinstance(self.spectrum, SpectrumTable):
            w, s = self.spectrum.omega_rad_s, self.spectrum.density_m2_s_rad
            positive = np.flatnonzero(s > 0.0)
            return float(w[max(positive[0] - 1, 0)]), float(w[min(positive[-1] + 1, len(w) - 1)])
        nu_lo, nu_hi = _dimensionless_band(self.gamma_used, float(tail))
        return nu_lo * self.peak_frequency_rad_s, nu_hi * self.peak_frequency_rad_s


@lru_cache(maxsize=256)
def _dimensionless_cdf(gamma: float) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """nu = omega / omega_p and F(nu) = m0(< nu) / m0 of the normalised JONSWAP spectrum."""
    nu = np.geomspace(0.3, 200.0, 40001)
    s = jonswap_normalisation(gamma) * jonswap_shape(nu, gamma)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(nu))])
    return nu, cum * 16.0  # exact total 1/16; the part above nu = 200 is 1e-9


@lru_cache(maxsize=256)
def _dimensionless_band(gamma: float, tail: float) -> tuple[float, float]:
    if not 0.0 < tail < 0.5:
        raise InputError(f"tail = {tail!r}: the energy fraction left out must be in (0, 0.5) [-]")
    nu, cdf = _dimensionless_cdf(gamma)
    return float(np.interp(0.5 * tail, cdf, nu)), float(np.interp(1.0 - 0.5 * tail, cdf, nu))


# --------------------------------------------------------------------------------------------- spreading


def _check_spreading(s: float, kind: str) -> float:
    s = float(s)
    if math.isnan(s) or s < 0.0 or math.isinf(s):
        raise InputError(f"spreading exponent = {s!r} is out of range: must be finite and >= 0 [-]")
    if kind not in SPREADING_FUNCTIONS:
        raise InputError(f"spreading function {kind!r}: must be one of {', '.join(SPREADING_FUNCTIONS)}")
    return s


def spreading_density(delta_rad: npt.ArrayLike, s: float, kind: str = "cos2s") -> npt.NDArray[np.float64]:
    """Normalised directional spreading D(delta) [1/rad] around the mean direction (integral 1).

    - "cos2s" (Longuet-Higgins et al. 1963; the ``hooksim_msgs/SeaState`` form):
      D = G(s) cos^2s(delta/2), delta wrapped to (-pi, pi], G(s) = Gamma(s+1) / (2 sqrt(pi) Gamma(s+1/2)).
    - "cosn" (DNV-RP-C205 3.5.8.4): D = C(n) cos^n(delta) for |delta| <= pi/2, else 0,
      C(n) = Gamma(n/2+1) / (sqrt(pi) Gamma(n/2+1/2)).

    Parameters
    ----------
    delta_rad : array_like
        Direction relative to the mean [rad].
    s : float
        Exponent s (cos2s) or n (cosn) [-], >= 0.
    kind : str
        "cos2s" or "cosn".
    """
    s = _check_spreading(s, kind)
    d = np.angle(np.exp(1j * np.asarray(delta_rad, dtype=np.float64)))  # wrapped to (-pi, pi]
    if kind == "cos2s":
        log_norm = math.lgamma(s + 1.0) - math.lgamma(s + 0.5) - math.log(2.0 * math.sqrt(math.pi))
        c = np.cos(0.5 * d)
        support = np.ones(d.shape, dtype=bool)
        exponent = 2.0 * s
    else:
        log_norm = math.lgamma(0.5 * s + 1.0) - math.lgamma(0.5 * s + 0.5) - 0.5 * math.log(math.pi)
        support = np.abs(d) <= 0.5 * math.pi
        c = np.where(support, np.cos(d), 0.0)
        exponent = s
    out = np.zeros_like(d)
    if exponent == 0.0:  # cos^0 = 1 on the whole support, including its edge
        out[support] = math.exp(log_norm)
        return out
    pos = c > 0.0
    out[pos] = np.exp(log_norm + exponent * np.log(c[pos]))
    return out


@lru_cache(maxsize=128)
def _spreading_cdf(s: float, kind: str) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Grid of delta [rad] and the CDF of D on it (piecewise linear, from 0 to exactly 1)."""
    support = math.pi if kind == "cos2s" else 0.5 * math.pi
    if s > 0.0:  # D ~ exp(-delta^2 / (2 sigma^2)) near the mean for large exponents
        sigma = math.sqrt(2.0 / s) if kind == "cos2s" else math.sqrt(1.0 / s)
        support = min(support, 14.0 * sigma)
    delta = np.linspace(-support, support, 4001)
    d = spreading_density(delta, s, kind)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (d[1:] + d[:-1]) * np.diff(delta))])
    return delta, cum / cum[-1]


def sample_directions(
    u: npt.ArrayLike, mean_rad: float, s: float | None, kind: str = "cos2s"
) -> npt.NDArray[np.float64]:
    """Directions theta [rad] distributed as D(theta - mean), from uniform numbers u in [0, 1).

    Inverse transform of the CDF tabulated on 4001 directions (the density is discretised in direction,
    piecewise constant between them).  ``s`` None (long-crested): every direction is the mean.
    """
    u = np.asarray(u, dtype=np.float64)
    if s is None:
        return np.full(u.shape, float(mean_rad))
    delta, cdf = _spreading_cdf(_check_spreading(s, kind), kind)
    return float(mean_rad) + np.interp(u, cdf, delta)


def directional_weights(
    n_directions: int, s: float | None, kind: str = "cos2s"
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The spreading discretised on ``n_directions`` equal cells of its support (for frequency-domain sums).

    Returns
    -------
    delta_rad : np.ndarray, shape (n_directions,)
        Cell centres relative to the mean [rad] (one cell at 0 for a long-crested sea).
    weights : np.ndarray, shape (n_directions,)
        The probability of each cell [-] (exact integrals of D over the cells), summing to 1.
    """
    if s is None:
        return np.zeros(1), np.ones(1)
    n = int(n_directions)
    if n < 1:
        raise InputError(f"n_directions = {n_directions!r}: must be >= 1")
    delta, cdf = _spreading_cdf(_check_spreading(s, kind), kind)
    edges = np.linspace(delta[0], delta[-1], n + 1)
    return 0.5 * (edges[1:] + edges[:-1]), np.diff(np.interp(edges, delta, cdf))


# --------------------------------------------------------------------------------------------- components


@dataclass(frozen=True, eq=False)
class WaveComponents:
    """One realisation's regular wave components (all arrays of shape (K,)).

    Attributes
    ----------
    omega_rad_s : np.ndarray
        Frequencies [rad/s], > 0.
    direction_rad : np.ndarray
        Travel directions theta [rad] in the encounter-angle convention (0 = towards +x).
    amplitude_m : np.ndarray
        Amplitudes a [m] (half the height).
    phase_rad : np.ndarray
        Phases eps [rad]: zeta at the CG = sum a cos(eps - omega t).
    """

    omega_rad_s: npt.NDArray[np.float64] = field(repr=False)
    direction_rad: npt.NDArray[np.float64] = field(repr=False)
    amplitude_m: npt.NDArray[np.float64] = field(repr=False)
    phase_rad: npt.NDArray[np.float64] = field(repr=False)

    def __post_init__(self) -> None:
        arrays = [np.atleast_1d(np.asarray(getattr(self, n), dtype=np.float64)) for n in _COMPONENT_FIELDS]
        shape = arrays[0].shape
        if len(shape) != 1 or any(a.shape != shape for a in arrays):
            raise InputError(
                f"wave components must be 1-D arrays of one length, got {[a.shape for a in arrays]}"
            )
        if not all(np.all(np.isfinite(a)) for a in arrays):
            raise InputError("wave components must be finite")
        if np.any(arrays[0] <= 0.0):
            raise InputError("wave component frequencies must be > 0 [rad/s]")
        for name, a in zip(_COMPONENT_FIELDS, arrays, strict=True):
            object.__setattr__(self, name, a)

    def __len__(self) -> int:
        return len(self.omega_rad_s)

    @property
    def complex_amplitude(self) -> npt.NDArray[np.complex128]:
        """A = a e^{i eps} [m], the complex amplitude of the elevation at the CG."""
        return self.amplitude_m * np.exp(1j * self.phase_rad)

    @property
    def m0_m2(self) -> float:
        """Variance of the elevation, sum a^2 / 2 [m^2]."""
        return float(0.5 * np.sum(self.amplitude_m**2))

    def elevation(
        self, x_m: npt.ArrayLike, y_m: npt.ArrayLike, t_s: npt.ArrayLike
    ) -> npt.NDArray[np.float64]:
        """zeta(x, y, t) [m] by direct summation, at points (x, y) of the ship frame [m] and times t [s]
        (broadcast together)."""
        x, y, t = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (x_m, y_m, t_s)))
        k = wave_number(self.omega_rad_s)
        arg = (
            k * (x[..., None] * np.cos(self.direction_rad) + y[..., None] * np.sin(self.direction_rad))
            - self.omega_rad_s * t[..., None]
            + self.phase_rad
        )
        return np.sum(self.amplitude_m * np.cos(arg), axis=-1)


_COMPONENT_FIELDS = ("omega_rad_s", "direction_rad", "amplitude_m", "phase_rad")


def _rng(seed: int, realisation: int, stream: int) -> np.random.Generator:
    for name, value in (("seed", seed), ("realisation", realisation)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
            raise InputError(f"{name} = {value!r}: must be an integer >= 0")
    sequence = np.random.SeedSequence(entropy=int(seed), spawn_key=(int(realisation), stream))
    return np.random.Generator(np.random.Philox(sequence))


def _check_amplitudes(amplitudes: str) -> None:
    if amplitudes not in AMPLITUDE_MODES:
        raise InputError(f"amplitudes = {amplitudes!r}: must be one of {', '.join(AMPLITUDE_MODES)}")


@dataclass(frozen=True)
class TimeGrid:
    """The sample grid of a batch synthesis and the FFT that produces it.

    Samples at t = j dt/2, j = 0 .. 2 n_steps (the integrator's RK4 stage grid).  The FFT has n_fft >=
    2 n_steps + 1 points of dt/2 (the smallest 5-smooth multiple of 256: fast in pocketfft), i.e. period
    T_rep = n_fft dt/2 and frequency step d omega = 2 pi / T_rep.

    Attributes
    ----------
    dt_s : float
        Integrator time step [s]; samples are dt/2 apart.
    n_steps : int
        Number of steps; the grid covers [0, n_steps dt].
    """

    dt_s: float
    n_steps: int

    def __post_init__(self) -> None:
        dt = _finite("time step dt_s", self.dt_s, "s")
        if dt <= 0.0:
            raise InputError(f"time step dt_s = {dt!r} is out of range: must be > 0 [s]")
        if int(self.n_steps) < 1:
            raise InputError(f"n_steps = {self.n_steps!r}: must be >= 1")
        object.__setattr__(self, "dt_s", dt)
        object.__setattr__(self, "n_steps", int(self.n_steps))

    @classmethod
    def for_duration(cls, duration_s: float, dt_s: float) -> TimeGrid:
        """The grid of ceil(duration / dt) steps of dt [s]."""
        duration = _finite("duration", duration_s, "s")
        dt = _finite("time step dt_s", dt_s, "s")
        if duration <= 0.0 or dt <= 0.0:
            raise InputError(f"duration = {duration!r} s and dt = {dt!r} s must both be > 0 [s]")
        return cls(dt, max(1, math.ceil(duration / dt - 1e-9)))

    @property
    def sample_dt_s(self) -> float:
        return 0.5 * self.dt_s

    @property
    def n_samples(self) -> int:
        return 2 * self.n_steps + 1

    @property
    def duration_s(self) -> float:
        return self.n_steps * self.dt_s

    @property
    def n_fft(self) -> int:
        return _fft_length(self.n_samples)

    @property
    def period_s(self) -> float:
        """T_rep = n_fft dt/2 [s]: the synthesised series repeats after this (> duration)."""
        return self.n_fft * self.sample_dt_s

    @property
    def d_omega_rad_s(self) -> float:
        return 2.0 * math.pi / self.period_s

    @property
    def nyquist_rad_s(self) -> float:
        return math.pi / self.sample_dt_s

    def times_s(self) -> npt.NDArray[np.float64]:
        """t_j = j dt/2 [s], shape (n_samples,)."""
        return np.arange(self.n_samples, dtype=np.float64) * self.sample_dt_s


@lru_cache(maxsize=256)
def _fft_length(n: int) -> int:
    """The smallest 5-smooth multiple of 256 >= n.  pocketfft runs radix-4 passes on the factor 2^8: from
    30,000 points on this is 5 to 15 % faster than the smallest 5-smooth length (measured with numpy 2.4),
    and never more than a few % slower.  The choice fixes d omega, so it must not depend on the machine.
    Found among the products 3^b 5^c 2^a (a few hundred, any n: the memory estimates ask for 1e13 points)."""
    k = -(-n // 256)  # the least 5-smooth k >= this, times 256
    best = 1 << max(0, (k - 1).bit_length())
    p5 = 1
    while p5 < best:
        m = p5
        while m < best:
            candidate = m << max(0, (-(-k // m) - 1).bit_length())  # m 2^a >= k, a as small as can be
            best = min(best, candidate)
            m *= 3
        p5 *= 5
    return 256 * best


def batch_band(sea_state: SeaState, grid: TimeGrid, tail: float = DEFAULT_TAIL) -> tuple[int, int]:
    """Grid indices (n_lo, n_hi) of the batch components, omega_n = n d omega (inclusive range).

    Warns (:class:`SeawayWarning`) when the sampling's Nyquist frequency cuts off more than 0.5 % of m0.
    """
    lo, hi = sea_state.band(tail)
    dw = grid.d_omega_rad_s
    n_lo = max(1, math.ceil(lo / dw))
    n_top = grid.n_fft // 2 - 1
    n_hi = min(math.floor(hi / dw), n_top)
    if n_hi < n_lo:
        raise InputError(
            f"the sea state's band {lo:.3g} .. {hi:.3g} rad/s holds no frequency of the grid "
            f"(d omega = {dw:.3g} rad/s, Nyquist {grid.nyquist_rad_s:.3g} rad/s): use a longer duration or a "
            "smaller dt"
        )
    if math.floor(hi / dw) > n_top:
        w = np.linspace(n_top * dw, hi, 2001)
        lost = float(np.trapezoid(sea_state.density(w), w)) / sea_state.m0_m2
        if lost > 0.005:
            warnings.warn(
                f"the sample interval dt/2 = {grid.sample_dt_s:g} s resolves waves up to "
                f"{grid.nyquist_rad_s:.3g} rad/s only: {lost:.1%} of the sea state's m0 is left out "
                "(use a smaller dt)",
                SeawayWarning,
                stacklevel=2,
            )
    return n_lo, n_hi


def batch_components(
    sea_state: SeaState,
    seed: int,
    realisation: int,
    grid: TimeGrid,
    amplitudes: str = "deterministic",
    tail: float = DEFAULT_TAIL,
) -> WaveComponents:
    """Realisation ``realisation`` of ``seed`` on the uniform frequency grid of ``grid`` (module docstring).

    Parameters
    ----------
    sea_state : SeaState
    seed, realisation : int
        >= 0; the realisation is a function of (sea state, seed, realisation, grid, amplitudes, tail) only.
    grid : TimeGrid
        Gives d omega = 2 pi / T_rep.
    amplitudes : str
        "deterministic" (sqrt(2 S d omega)) or "rayleigh".
    tail : float
        Fraction of m0 outside the band [-].

    Returns
    -------
    WaveComponents
        omega_n = n d omega for n = n_lo .. n_hi (:func:`batch_band`).
    """
    _check_amplitudes(amplitudes)
    n_lo, n_hi = batch_band(sea_state, grid, tail)
    omega = np.arange(n_lo, n_hi + 1, dtype=np.float64) * grid.d_omega_rad_s
    base = np.sqrt(2.0 * sea_state.density(omega) * grid.d_omega_rad_s)
    return grid_components(sea_state, seed, realisation, n_lo, omega, base, amplitudes)


def grid_components(
    sea_state: SeaState,
    seed: int,
    realisation: int,
    n_lo: int,
    omega_rad_s: npt.NDArray[np.float64],
    base_amplitude_m: npt.NDArray[np.float64],
    amplitudes: str = "deterministic",
) -> WaveComponents:
    """The random part of :func:`batch_components` for grid frequencies omega_n, n = n_lo, n_lo + 1, ...
    with the deterministic amplitudes sqrt(2 S d omega) given (computed once for many realisations)."""
    n_hi = n_lo + len(omega_rad_s) - 1
    phase = 2.0 * math.pi * _rng(seed, realisation, _STREAM_PHASE).random(n_hi + 1)[n_lo:]
    u_dir = _rng(seed, realisation, _STREAM_DIRECTION).random(n_hi + 1)[n_lo:]
    direction = sample_directions(
        u_dir, sea_state.encounter_angle_rad, sea_state.spreading_exponent, sea_state.spreading_function
    )
    amplitude = base_amplitude_m
    if amplitudes == "rayleigh":
        u_amp = _rng(seed, realisation, _STREAM_AMPLITUDE).random(n_hi + 1)[n_lo:]
        amplitude = amplitude * np.sqrt(-np.log1p(-u_amp))
    return WaveComponents(omega_rad_s, direction, amplitude, phase)


def streaming_components(
    sea_state: SeaState,
    seed: int,
    realisation: int,
    n_components: int = DEFAULT_STREAMING_COMPONENTS,
    uniform_fraction: float = DEFAULT_UNIFORM_FRACTION,
    amplitudes: str = "deterministic",
    tail: float = DEFAULT_TAIL,
) -> WaveComponents:
    """A realisation for the streaming path: ``n_components`` components at random frequencies.

    The band (:meth:`SeaState.band`) is cut into ``n_components`` bins, each holding an equal share of the
    mixture (1 - beta) S(omega) / m0 + beta / (band width), beta = ``uniform_fraction``; each bin gets one
    component at a uniformly random frequency inside it, with the bin's exact energy (amplitude
    sqrt(2 integral of S over the bin)), a direction drawn from the spreading and a random phase.  The
    realised m0 is the band's m0 exactly (deterministic amplitudes).
    """
    _check_amplitudes(amplitudes)
    k = int(n_components)
    if k < 1:
        raise InputError(f"n_components = {n_components!r}: must be >= 1")
    beta = float(uniform_fraction)
    if not 0.0 < beta <= 1.0:
        raise InputError(f"uniform_fraction = {uniform_fraction!r}: must be in (0, 1] [-]")
    lo, hi = sea_state.band(tail)
    lo = max(lo, 1e-6 * hi)
    w = np.linspace(lo, hi, 20001)
    s = sea_state.density(w)
    energy = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(w))])
    mixture = (1.0 - beta) * energy / energy[-1] + beta * (w - lo) / (hi - lo)
    edges = np.interp(np.linspace(0.0, 1.0, k + 1), mixture, w)
    edges[0], edges[-1] = lo, hi
    bin_energy = np.diff(np.interp(edges, w, energy))
    u = _rng(seed, realisation, _STREAM_BIN_FREQUENCY).random(k)
    omega = edges[:-1] + u * np.diff(edges)
    phase = 2.0 * math.pi * _rng(seed, realisation, _STREAM_BIN_PHASE).random(k)
    direction = sample_directions(
        _rng(seed, realisation, _STREAM_BIN_DIRECTION).random(k),
        sea_state.encounter_angle_rad,
        sea_state.spreading_exponent,
        sea_state.spreading_function,
    )
    amplitude = np.sqrt(2.0 * bin_energy)
    if amplitudes == "rayleigh":
        amplitude = amplitude * np.sqrt(-np.log1p(-_rng(seed, realisation, _STREAM_BIN_AMPLITUDE).random(k)))
    return WaveComponents(omega, direction, amplitude, phase)


# --------------------------------------------------------------------------------------------- analysis


def realised_hs(elevation_m: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Hs = 4 sqrt(m0) [m] of elevation records (last axis time), m0 = the variance about the mean."""
    return 4.0 * np.sqrt(np.var(np.asarray(elevation_m, dtype=np.float64), axis=-1))


def realised_spectrum(
    elevation_m: npt.ArrayLike, sample_dt_s: float, segment_s: float = DEFAULT_WELCH_SEGMENT_S
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """One-sided spectrum of elevation records by Welch's method (Hann window, half-overlapping segments).

    Parameters
    ----------
    elevation_m : array_like, shape (..., n)
        Records sampled every ``sample_dt_s`` [s], time last.
    sample_dt_s : float
        [s].
    segment_s : float
        Segment length [s]; the frequency resolution is 2 pi / segment_s [rad/s].

    Returns
    -------
    omega_rad_s : np.ndarray, shape (n_freq,)
    density_m2_s_rad : np.ndarray, shape (..., n_freq)
        S(omega) [m^2 s/rad] (the PSD per Hz divided by 2 pi).
    """
    x = np.asarray(elevation_m, dtype=np.float64)
    nper = min(int(round(segment_s / sample_dt_s)), x.shape[-1])
    from scipy import signal  # here: importing scipy.signal costs every command ~2 s at start-up

    f, p = signal.welch(x, fs=1.0 / sample_dt_s, window="hann", nperseg=nper, axis=-1)
    return 2.0 * math.pi * f, p / (2.0 * math.pi)


def peak_period(omega_rad_s: npt.ArrayLike, density: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Tp = 2 pi / omega_peak [s] of sampled spectra (last axis frequency), the peak refined by a parabola
    through the largest value and its two neighbours (uniform frequency spacing)."""
    w = np.asarray(omega_rad_s, dtype=np.float64)
    s = np.asarray(density, dtype=np.float64)
    i = np.clip(np.argmax(s, axis=-1), 1, len(w) - 2)
    left = np.take_along_axis(s, (i - 1)[..., None], -1)[..., 0]
    mid = np.take_along_axis(s, i[..., None], -1)[..., 0]
    right = np.take_along_axis(s, (i + 1)[..., None], -1)[..., 0]
    curvature = left - 2.0 * mid + right
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = np.where(curvature < 0.0, 0.5 * (left - right) / curvature, 0.0)
    w_peak = w[i] + np.clip(shift, -0.5, 0.5) * (w[1] - w[0])
    return 2.0 * math.pi / w_peak
