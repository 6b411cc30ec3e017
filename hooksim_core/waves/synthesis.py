"""Synthesis of the integrator's prescribed inputs from a sea state and a linear response.

Per realisation: the linear ship motions x = (surge, sway, heave, pitch, yaw) at the CG with their first
and second derivatives, the exciting roll moment n_e,sy, the equivalent wave's height and crest position, in
the integrator's layout ``(2 n_steps + 1, N_INPUTS, n_realisations)`` on the RK4 stage grid t = j dt/2
(``hooksim_core.model.dynamics.INPUT_CHANNELS``), and separately the wave elevation at the CG.  The heave
acceleration channel is the zeta'' of the righting term m_s (g + zeta'') h (Eq. 18) as well.

Every signal is linear in the wave: a component of complex amplitude A (elevation at the CG), frequency
omega and direction theta contributes Re{C A e^{-i omega t}} with C = H(omega, theta) for the motions and
the roll moment (:class:`~hooksim_core.waves.linear_response.LinearResponse`), -i omega H for the rates,
-omega^2 H for the accelerations, G_a,b(omega, theta) for the equivalent-wave coefficients a, b
(:func:`~hooksim_core.waves.equivalent_wave.coefficient_transfer`) and 1 for the elevation.  H and x_c follow
from a(t), b(t) pointwise.  :func:`signal_coefficients` builds these coefficients once for both paths:

- the batch FFT path (:class:`BatchSynthesis`, :func:`iter_input_chunks`): components on the uniform grid
  omega_n = n d omega of a :class:`~hooksim_core.waves.seaway.TimeGrid`, one inverse real FFT per signal and
  realisation over the whole duration (O(N log N)), realisations in blocks; the chunks the integrator
  consumes are sliced from a block's series;
- the streaming path (:class:`StreamingSynthesis`): direct summation over a few hundred components, state
  kept per realisation, evaluated at any times (the live ROS node).

On the same components the two agree to round-off (tests/test_seaway_synthesis.py).
"""

from __future__ import annotations

import cmath
import math
import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from functools import lru_cache
from typing import NamedTuple

import numpy as np
import numpy.typing as npt
from numba import njit

from hooksim_core.errors import InputError
from hooksim_core.model.description import GRAVITY_M_S2
from hooksim_core.model.dynamics import (
    DEFAULT_DT_S,
    I_DDHEAVE,
    I_DDPITCH,
    I_DDSURGE,
    I_DDSWAY,
    I_DDYAW,
    I_DHEAVE,
    I_DPITCH,
    I_DSURGE,
    I_DSWAY,
    I_DYAW,
    I_HEAVE,
    I_PITCH,
    I_ROLL_MOMENT,
    I_SURGE,
    I_SWAY,
    I_WAVE_CREST,
    I_WAVE_HEIGHT,
    I_YAW,
    N_INPUTS,
)
from hooksim_core.waves.equivalent_wave import centreline_stations, crest_point, fit_matrix, height_point
from hooksim_core.waves.linear_response import (
    DEFAULT_RANGE_THRESHOLD,
    LinearResponse,
    check_frequency_range,
    interpolate_point,
)
from hooksim_core.waves.seaway import (
    AMPLITUDE_MODES,
    DEFAULT_STREAMING_COMPONENTS,
    DEFAULT_TAIL,
    DEFAULT_UNIFORM_FRACTION,
    SeaState,
    TimeGrid,
    WaveComponents,
    batch_band,
    grid_components,
    streaming_components,
)

# The synthesised signals, in this order (the first 16 are integrator channels as they are).
SIGNALS = (
    "surge_m", "sway_m", "heave_m", "pitch_rad", "yaw_rad",
    "surge_vel_m_s", "sway_vel_m_s", "heave_vel_m_s", "pitch_vel_rad_s", "yaw_vel_rad_s",
    "surge_acc_m_s2", "sway_acc_m_s2", "heave_acc_m_s2", "pitch_acc_rad_s2", "yaw_acc_rad_s2",
    "roll_moment_exciting_nm",
    "equivalent_wave_a_m", "equivalent_wave_b_m",  # fit coefficients of cos(k_L x), sin(k_L x) [m]
    "elevation_m",  # wave elevation at the CG [m]
)  # fmt: skip
N_SIGNALS = len(SIGNALS)
S_A, S_B, S_ELEVATION = 16, 17, 18
N_DIRECT = 16
# The integrator channel of each of the first 16 signals.
DIRECT_CHANNELS = (
    I_SURGE, I_SWAY, I_HEAVE, I_PITCH, I_YAW, I_DSURGE, I_DSWAY, I_DHEAVE, I_DPITCH, I_DYAW,
    I_DDSURGE, I_DDSWAY, I_DDHEAVE, I_DDPITCH, I_DDYAW, I_ROLL_MOMENT,
)  # fmt: skip
INPUT_SIGNALS = tuple(range(S_ELEVATION))  # what the integrator needs: all but the elevation


def _channel_signals() -> tuple[int, ...]:
    order = [0] * N_INPUTS
    for signal, channel in enumerate(DIRECT_CHANNELS):
        order[channel] = signal
    order[I_WAVE_HEIGHT], order[I_WAVE_CREST] = S_A, S_B
    return tuple(order)


# The signal behind each integrator channel, in channel order: the series that integrate_rows reads (the
# equivalent-wave channels are synthesised as a and b and turned into H and x_c in place).
CHANNEL_SIGNALS = _channel_signals()
ALL_SIGNALS = tuple(range(N_SIGNALS))
DEFAULT_CHUNK_S = 30.0  # the integrator benchmark's chunk: the inputs of a chunk stay in cache
DEFAULT_BLOCK = 32  # realisations per FFT block: two of the kernel's 16-lane blocks, one per core
FFT_SAMPLE_S = 30e-9  # rough wall time of fft_signals per sample of a signal, two cores [s]


def _threads(threads: int | None) -> int:
    return max(1, int(threads) if threads is not None else (os.cpu_count() or 1))


# --------------------------------------------------------------------------------------------- coefficients


def _uniform_step(x: npt.NDArray[np.float64]) -> float:
    """The spacing of equally spaced stations, NaN otherwise."""
    step = np.diff(x)
    if len(step) and np.allclose(step, step[0], rtol=1e-12, atol=0.0):
        return float(step[0])
    return math.nan


@njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _component_coefficients(
    w: float, theta: float, amp: complex, grid_w: npt.NDArray[np.float64], grid_h: npt.NDArray[np.float64],
    table: npt.NDArray[np.complex128], p_a: npt.NDArray[np.float64], p_b: npt.NDArray[np.float64],
    x: npt.NDArray[np.float64], step: float, h: npt.NDArray[np.complex128],
    values: npt.NDArray[np.complex128],
) -> None:  # fmt: skip
    """values (N_SIGNALS,) = the coefficients of one component (frequency w, direction theta, complex
    amplitude amp); h (6, 1) is scratch for the response."""
    interpolate_point(grid_w, grid_h, table, w, theta, h, 0)
    for c in range(5):
        position = h[c, 0] * amp
        values[c] = position
        values[5 + c] = complex(0.0, -w) * position
        values[10 + c] = -(w * w) * position
    values[15] = h[5, 0] * amp
    # equivalent-wave coefficients: sum over stations of P e^{i k x_i cos theta}, by recurrence when the
    # stations are equally spaced (two exponentials per component instead of one per station)
    kx = w * w / GRAVITY_M_S2 * math.cos(theta)
    ga = 0.0j
    gb = 0.0j
    if step == step:
        e = cmath.exp(complex(0.0, kx * x[0]))
        r = cmath.exp(complex(0.0, kx * step))
        for i in range(x.shape[0]):
            ga += p_a[i] * e
            gb += p_b[i] * e
            e *= r
    else:
        for i in range(x.shape[0]):
            e = cmath.exp(complex(0.0, kx * x[i]))
            ga += p_a[i] * e
            gb += p_b[i] * e
    values[S_A] = ga * amp
    values[S_B] = gb * amp
    values[S_ELEVATION] = amp


@njit(cache=True, nogil=True, error_model="numpy")
def _coefficients_kernel(
    omega: npt.NDArray[np.float64], direction: npt.NDArray[np.float64], amplitude: npt.NDArray[np.complex128],
    grid_w: npt.NDArray[np.float64], grid_h: npt.NDArray[np.float64], table: npt.NDArray[np.complex128],
    p_a: npt.NDArray[np.float64], p_b: npt.NDArray[np.float64], x: npt.NDArray[np.float64], step: float,
    out: npt.NDArray[np.complex128],
) -> None:  # fmt: skip
    h = np.empty((table.shape[0], 1), dtype=np.complex128)
    values = np.empty(N_SIGNALS, dtype=np.complex128)
    for k in range(omega.shape[0]):
        _component_coefficients(
            omega[k], direction[k], amplitude[k], grid_w, grid_h, table, p_a, p_b, x, step, h, values
        )
        for c in range(N_SIGNALS):
            out[c, k] = values[c]


@njit(cache=True, nogil=True, error_model="numpy")
def _spectrum_kernel(
    omega: npt.NDArray[np.float64], direction: npt.NDArray[np.float64], amplitude: npt.NDArray[np.complex128],
    grid_w: npt.NDArray[np.float64], grid_h: npt.NDArray[np.float64], table: npt.NDArray[np.complex128],
    p_a: npt.NDArray[np.float64], p_b: npt.NDArray[np.float64], x: npt.NDArray[np.float64], step: float,
    bins: npt.NDArray[np.int64], signals: npt.NDArray[np.int64], scale: float,
    spectrum: npt.NDArray[np.complex128], live: npt.NDArray[np.bool_],
) -> None:  # fmt: skip
    """spectrum[i, bins[k]] += scale conj(C[signals[i], k]) for every component k (repeated bins add up);
    live[i]: signal i has a non-zero coefficient."""
    h = np.empty((table.shape[0], 1), dtype=np.complex128)
    values = np.empty(N_SIGNALS, dtype=np.complex128)
    for k in range(omega.shape[0]):
        _component_coefficients(
            omega[k], direction[k], amplitude[k], grid_w, grid_h, table, p_a, p_b, x, step, h, values
        )
        for i in range(signals.shape[0]):
            v = values[signals[i]]
            if v != 0.0:
                live[i] = True
                spectrum[i, bins[k]] += scale * v.conjugate()


def signal_coefficients(
    response: LinearResponse,
    components: WaveComponents,
    length_m: float,
    x_stations_m: npt.ArrayLike | None = None,
) -> npt.NDArray[np.complex128]:
    """Complex coefficients C (N_SIGNALS, K) with signal(t) = Re{sum_k C[s, k] e^{-i omega_k t}}.

    Parameters
    ----------
    response : LinearResponse
    components : WaveComponents
        K components (elevation at the CG = Re{sum A e^{-i omega t}}).
    length_m : float
        Ship length L [m] (the equivalent wave's length).
    x_stations_m : array_like, optional
        Equivalent-wave stations along the centreline [m from the CG]; default
        :func:`~hooksim_core.waves.equivalent_wave.centreline_stations` (21).
    """
    x, p_a, p_b, step = _stations(length_m, x_stations_m)
    out = np.empty((N_SIGNALS, len(components)), dtype=np.complex128)
    grid_w, grid_h, table = response.tables
    _coefficients_kernel(
        components.omega_rad_s, components.direction_rad, components.complex_amplitude,
        grid_w, grid_h, table, p_a, p_b, x, step, out,
    )  # fmt: skip
    return out


def _stations(
    length_m: float, x_stations_m: npt.ArrayLike | None
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], float]:
    """Equivalent-wave stations x [m] (default 21), rows a and b of their fit matrix, their spacing."""
    x = centreline_stations(length_m) if x_stations_m is None else np.asarray(x_stations_m, dtype=np.float64)
    if x.ndim != 1:
        raise InputError(f"x_stations_m must be 1-D [m], got shape {x.shape}")
    return (x, *_fit_rows(x.tobytes(), float(length_m)))


@lru_cache(maxsize=64)
def _fit_rows(
    x_bytes: bytes, length_m: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], float]:
    """Rows a and b of the fit matrix and the station spacing (NaN if uneven), computed once per stations."""
    x = np.frombuffer(x_bytes, dtype=np.float64)
    p = fit_matrix(x, length_m)
    return np.ascontiguousarray(p[1]), np.ascontiguousarray(p[2]), _uniform_step(x)


def _check_realisations(realisations: npt.ArrayLike) -> npt.NDArray[np.int64]:
    r = np.atleast_1d(np.asarray(realisations))
    if r.ndim != 1 or len(r) == 0 or r.dtype.kind not in "iu" or np.any(r < 0):
        raise InputError(f"realisations must be a non-empty list of integers >= 0, got {realisations!r}")
    return r.astype(np.int64)


@njit(cache=True, nogil=True, error_model="numpy")
def _assemble_kernel(
    signals: npt.NDArray[np.float64], j0: int, length: float, out: npt.NDArray[np.float64],
    elevation: npt.NDArray[np.float64], with_elevation: bool, r0: int, r1: int,
) -> None:  # fmt: skip
    """Lanes r0 .. r1 - 1 of ``out`` from ``signals[r, :, j0 :]``.  Lane by lane, signal by signal:
    the reads stream along one series at a time and the chunk being written stays in cache (reading all
    lanes at each time instead touches a page per series and sample)."""
    for r in range(r0, r1):
        for c in range(N_DIRECT):
            d = DIRECT_CHANNELS[c]
            for j in range(out.shape[0]):
                out[j, d, r] = signals[r, c, j0 + j]
        for j in range(out.shape[0]):
            a = signals[r, S_A, j0 + j]
            b = signals[r, S_B, j0 + j]
            out[j, I_WAVE_HEIGHT, r] = height_point(a, b)
            out[j, I_WAVE_CREST, r] = crest_point(a, b, length)
        if with_elevation:
            for j in range(out.shape[0]):
                elevation[j, r] = signals[r, S_ELEVATION, j0 + j]


def inputs_from_signals(
    signals: npt.NDArray[np.float64],
    length_m: float,
    start: int = 0,
    stop: int | None = None,
    elevation: bool = True,
    threads: int | None = None,
    pool: ThreadPoolExecutor | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64] | None]:
    """The integrator's layout from synthesised signals.

    Parameters
    ----------
    signals : np.ndarray, shape (n_realisations, 18 or 19, n)
        Signals in :data:`SIGNALS` order (the elevation, index 18, only when ``elevation``).
    length_m : float
        Ship length [m], for the crest position x_c = atan2(b, a) L / (2 pi) mod L
        (:func:`~hooksim_core.waves.equivalent_wave.height_and_crest`).
    start, stop : int
        The samples [start, stop) to convert (default all).
    elevation : bool
        Also return the elevation at the CG.
    threads : int, optional
        Threads for the copy (default all cores); the numbers do not depend on it.
    pool : ThreadPoolExecutor, optional
        Run on these threads (instead of ``threads`` new ones).

    Returns
    -------
    inputs : np.ndarray, shape (stop - start, N_INPUTS, n_realisations)
    elevation_m : np.ndarray, shape (stop - start, n_realisations), or None
    """
    stop = signals.shape[2] if stop is None else stop
    n_real = signals.shape[0]
    if signals.dtype != np.float64 or signals.shape[1] < (N_SIGNALS if elevation else S_ELEVATION):
        raise InputError(
            f"signals must be float64 of shape (n_realisations, {N_SIGNALS}, n), got {signals.shape}"
        )
    out = np.empty((stop - start, N_INPUTS, n_real))
    elev = np.empty((stop - start, n_real) if elevation else (0, 0))
    length = float(length_m)
    # lanes split between threads in whole cache lines (8 doubles); nothing is shared but the source
    parts = min(_threads(threads) if pool is None else pool._max_workers, max(1, n_real // 8))
    if parts == 1:
        _assemble_kernel(signals, start, length, out, elev, elevation, 0, n_real)
    else:
        edges = [8 * ((n_real * k // parts) // 8) for k in range(parts)] + [n_real]
        run = pool if pool is not None else ThreadPoolExecutor(parts)
        try:
            futures = [
                run.submit(_assemble_kernel, signals, start, length, out, elev, elevation, a, b)
                for a, b in zip(edges, edges[1:], strict=False)
            ]
            for f in futures:
                f.result()
        finally:
            if pool is None:
                run.shutdown()
    return out, (elev if elevation else None)


# --------------------------------------------------------------------------------------------- FFT path


def fft_signals(
    response: LinearResponse,
    components: Sequence[WaveComponents] | Callable[[int], WaveComponents],
    length_m: float,
    grid: TimeGrid,
    signals: Sequence[int] = ALL_SIGNALS,
    x_stations_m: npt.ArrayLike | None = None,
    threads: int | None = None,
    out: npt.NDArray[np.float64] | None = None,
    n_realisations: int | None = None,
    pool: ThreadPoolExecutor | None = None,
    after: Callable[[npt.NDArray[np.float64]], None] | None = None,
) -> npt.NDArray[np.float64]:
    """Signals of several realisations by inverse real FFT over the whole period of ``grid``.

    Parameters
    ----------
    response, length_m, x_stations_m
        As for :func:`signal_coefficients`.
    components : sequence of WaveComponents, or a function of the lane index returning them
        One per realisation (a function is called in the worker threads, with ``n_realisations``); every
        frequency must lie on the grid, omega = n d omega with 1 <= n < n_fft / 2.
    grid : TimeGrid
    signals : sequence of int
        Indices into :data:`SIGNALS` to synthesise.
    threads : int, optional
        Worker threads (default: all cores); one realisation is one task, so the numbers do not depend on it.
    out : np.ndarray, optional
        Destination, shape (n_realisations, len(signals), n_fft), float64, C-contiguous.
    pool : ThreadPoolExecutor, optional
        Run on these threads (instead of ``threads`` new ones).
    after : callable, optional
        Called in the worker with each realisation's rows ``out[r]`` as soon as they are done (to finish
        them in place while they are in cache).

    Returns
    -------
    np.ndarray, shape (n_realisations, len(signals), n_fft)
        Samples at t = j dt/2 for j = 0 .. n_fft - 1 (the first ``grid.n_samples`` are the run; the rest
        complete the period).  A signal whose coefficients are all zero (yaw of the provisional response) is
        filled with zeros without an FFT.
    """
    signals = list(signals)
    n_fft = grid.n_fft
    if callable(components):
        make = components
        if n_realisations is None:
            raise TypeError("fft_signals: n_realisations is needed when components is a function")
        n_real = int(n_realisations)
    else:
        make = components.__getitem__
        n_real = len(components)
    if out is None:
        out = np.empty((n_real, len(signals), n_fft))
    if out.shape != (n_real, len(signals), n_fft) or out.dtype != np.float64 or not out.flags.c_contiguous:
        raise InputError(f"out must be float64, C-contiguous, shape {(n_real, len(signals), n_fft)}")
    dw = grid.d_omega_rad_s
    chosen = np.array(signals, dtype=np.int64)
    x, p_a, p_b, step = _stations(length_m, x_stations_m)
    grid_w, grid_h, table = response.tables

    def one(r: int) -> None:
        c = make(r)
        n = np.rint(c.omega_rad_s / dw)
        if np.any(np.abs(n * dw - c.omega_rad_s) > 1e-9 * c.omega_rad_s) or np.any(
            (n < 1) | (n >= n_fft // 2)
        ):
            raise InputError(
                "FFT synthesis needs every component frequency on the grid omega = n d omega, "
                f"d omega = {dw:.6g} rad/s, 1 <= n < {n_fft // 2}"
            )
        n = n.astype(np.int64)
        # irfft(X)_j = (1/N) (X_0 + 2 Re sum_n X_n e^{+2 pi i n j/N}) = Re sum_n C_n e^{-i omega_n t_j}
        # with X_n = (N/2) conj(C_n); the spectrum beyond n.max() is zero-padded by irfft itself
        spectrum = np.zeros((len(signals), int(n.max()) + 1), dtype=np.complex128)
        live = np.zeros(len(signals), dtype=np.bool_)
        _spectrum_kernel(
            c.omega_rad_s, c.direction_rad, c.complex_amplitude, grid_w, grid_h, table, p_a, p_b, x, step,
            n, chosen, 0.5 * n_fft, spectrum, live,
        )  # fmt: skip
        # numpy's pocketfft straight into the destination: a third faster than scipy.fft's, which returns a
        # new array to be copied (the same numbers to the bit)
        if live.all():
            np.fft.irfft(spectrum, n=n_fft, axis=-1, out=out[r])
        else:
            for s in range(len(signals)):
                if live[s]:
                    np.fft.irfft(spectrum[s], n=n_fft, out=out[r, s])
                else:
                    out[r, s] = 0.0
        if after is not None:
            after(out[r])

    workers = min(_threads(threads) if pool is None else pool._max_workers, n_real)
    if workers == 1:
        for r in range(n_real):
            one(r)
    elif pool is not None:
        list(pool.map(one, range(n_real)))
    else:
        with ThreadPoolExecutor(workers) as own:
            list(own.map(one, range(n_real)))
    return out


def fft_work_bytes(grid: TimeGrid, n_realisations: int, n_signals: int, threads: int | None = None) -> int:
    """Memory of :func:`fft_signals` besides its output [bytes]: each worker's spectrum of the realisation it
    synthesises (n_signals, up to n_fft / 2 + 1, complex), at most one row (n_signals, n_fft) of float64."""
    return 8 * n_signals * grid.n_fft * min(_threads(threads), n_realisations)


def fft_seconds(grid: TimeGrid, n_realisations: int, n_signals: int) -> float:
    """Rough wall time of :func:`fft_signals` on two cores [s]."""
    return FFT_SAMPLE_S * n_realisations * n_signals * grid.n_fft


@njit(cache=True, nogil=True, error_model="numpy")
def _height_and_crest_rows(rows: npt.NDArray[np.float64], length: float) -> None:
    """In place, rows (N_INPUTS, n) in channel order: the equivalent wave's a, b -> H, x_c [m]."""
    for j in range(rows.shape[1]):
        a = rows[I_WAVE_HEIGHT, j]
        b = rows[I_WAVE_CREST, j]
        rows[I_WAVE_HEIGHT, j] = height_point(a, b)
        rows[I_WAVE_CREST, j] = crest_point(a, b, length)


def fft_channel_series(
    response: LinearResponse,
    components: Sequence[WaveComponents] | Callable[[int], WaveComponents],
    length_m: float,
    grid: TimeGrid,
    x_stations_m: npt.ArrayLike | None = None,
    threads: int | None = None,
    out: npt.NDArray[np.float64] | None = None,
    n_realisations: int | None = None,
    pool: ThreadPoolExecutor | None = None,
) -> npt.NDArray[np.float64]:
    """The integrator's inputs of several realisations as series in channel order, shape
    (n_realisations, N_INPUTS, n_fft): what :func:`~hooksim_core.model.dynamics.integrate_rows` reads.  The
    arguments are those of :func:`fft_signals`; the numbers are those of :func:`inputs_from_signals` to the
    bit."""
    length = float(length_m)
    return fft_signals(
        response, components, length_m, grid, CHANNEL_SIGNALS, x_stations_m, threads, out, n_realisations,
        pool, after=lambda rows: _height_and_crest_rows(rows, length),
    )  # fmt: skip


class InputChunk(NamedTuple):
    """One chunk of integrator inputs for one block of realisations (see :func:`iter_input_chunks`)."""

    t0_s: float  # time of the first sample [s]
    inputs: npt.NDArray[np.float64]  # (2 m + 1, N_INPUTS, n_block) at t0 + j dt/2, C-contiguous
    elevation_m: npt.NDArray[np.float64] | None  # (2 m + 1, n_block): wave elevation at the CG [m], or None
    realisations: npt.NDArray[np.int64]  # (n_block,) realisation indices of the block's lanes
    block: int  # 0, 1, ...: keep one integrator BatchState per block
    final: bool  # the block's last chunk


class BatchSynthesis:
    """The FFT path for one sea state, seed and time grid.

    Parameters
    ----------
    response : LinearResponse
    sea_state : SeaState
    length_m : float
        Ship length L [m] (equivalent wave).
    seed : int
        >= 0.
    grid : TimeGrid
        Duration and dt (:meth:`TimeGrid.for_duration`).
    amplitudes : str
        "deterministic" or "rayleigh" (:func:`~hooksim_core.waves.seaway.batch_components`).
    x_stations_m : array_like, optional
        Equivalent-wave stations [m from the CG] (default 21).
    tail : float
        Energy fraction left out of the band [-].
    range_threshold : float
        Warn (FrequencyRangeWarning) when more than this fraction of m0 lies outside the response's
        frequency range [-].
    """

    def __init__(
        self,
        response: LinearResponse,
        sea_state: SeaState,
        length_m: float,
        seed: int,
        grid: TimeGrid,
        amplitudes: str = "deterministic",
        x_stations_m: npt.ArrayLike | None = None,
        tail: float = DEFAULT_TAIL,
        range_threshold: float = DEFAULT_RANGE_THRESHOLD,
    ) -> None:
        if amplitudes not in AMPLITUDE_MODES:
            raise InputError(f"amplitudes = {amplitudes!r}: must be one of {', '.join(AMPLITUDE_MODES)}")
        self.response = response
        self.sea_state = sea_state
        self.length_m = float(length_m)
        self.seed = seed
        self.grid = grid
        self.amplitudes = amplitudes
        self.x_stations_m = (
            centreline_stations(self.length_m) if x_stations_m is None else np.asarray(x_stations_m, float)
        )
        self.tail = tail
        self.band = batch_band(sea_state, grid, tail)
        self._omega = np.arange(self.band[0], self.band[1] + 1, dtype=np.float64) * grid.d_omega_rad_s
        density = sea_state.density(self._omega)
        self._base_amplitude = np.sqrt(2.0 * density * grid.d_omega_rad_s)
        check_frequency_range(response, self._omega, density, range_threshold)
        self._buffer: npt.NDArray[np.float64] | None = None

    def components(self, realisation: int) -> WaveComponents:
        """Realisation ``realisation``'s components (= :func:`hooksim_core.waves.seaway.batch_components`)."""
        return grid_components(
            self.sea_state, self.seed, int(realisation), self.band[0], self._omega, self._base_amplitude,
            self.amplitudes,
        )  # fmt: skip

    def signals(
        self, realisations: npt.ArrayLike, signals: Sequence[int] = ALL_SIGNALS, threads: int | None = None
    ) -> npt.NDArray[np.float64]:
        """(n_realisations, len(signals), n_samples) over the whole run (a view into the FFT output)."""
        r = _check_realisations(realisations)
        series = fft_signals(
            self.response,
            lambda lane: self.components(r[lane]),
            self.length_m,
            self.grid,
            signals,
            self.x_stations_m,
            threads,
            n_realisations=len(r),
        )
        return series[:, :, : self.grid.n_samples]

    def channel_series(
        self,
        realisations: npt.ArrayLike,
        threads: int | None = None,
        out: npt.NDArray[np.float64] | None = None,
    ) -> npt.NDArray[np.float64]:
        """The integrator's input series of the realisations in channel order, shape
        (n_realisations, N_INPUTS, n_fft), for :func:`~hooksim_core.model.dynamics.integrate_rows`
        (:func:`fft_channel_series`; samples beyond ``grid.n_samples`` complete the period), into ``out``
        if given (reuse one buffer: fresh memory costs a page fault per 4 KiB)."""
        r = _check_realisations(realisations)
        return fft_channel_series(
            self.response, lambda lane: self.components(r[lane]), self.length_m, self.grid,
            self.x_stations_m, threads, out, n_realisations=len(r),
        )  # fmt: skip

    def elevation(self, realisations: npt.ArrayLike, threads: int | None = None) -> npt.NDArray[np.float64]:
        """Wave elevation at the CG [m], shape (n_realisations, n_samples) (one FFT per realisation)."""
        return self.signals(realisations, (S_ELEVATION,), threads)[:, 0, :]

    def inputs(
        self, realisations: npt.ArrayLike, threads: int | None = None
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """The whole run at once: inputs (n_samples, N_INPUTS, n_realisations) and the elevation at the CG
        (n_samples, n_realisations) [m].  For short runs; long ones use :meth:`iter_chunks`."""
        inputs, elevation_m = inputs_from_signals(
            self.signals(realisations, ALL_SIGNALS, threads), self.length_m
        )
        assert elevation_m is not None  # asked for (elevation=True)
        return inputs, elevation_m

    def iter_chunks(
        self,
        realisations: npt.ArrayLike,
        chunk_s: float = DEFAULT_CHUNK_S,
        block: int = DEFAULT_BLOCK,
        threads: int | None = None,
        elevation: bool = True,
    ) -> Iterator[InputChunk]:
        """Chunks of inputs as the integrator consumes them, one block of realisations after the other.

        A block of ``block`` realisations is synthesised for the whole run (memory: 8 bytes x 19 signals x
        n_fft per realisation, 15 MB for 10,000 s at dt = 0.2 s), then cut into chunks of ``chunk_s``
        [s]; the last sample of a chunk is the first of the next (the integrator's convention), the last
        chunk of a block may be shorter.  Integrate each block with its own ``BatchState``.
        """
        r = _check_realisations(realisations)
        block = int(block)
        if block < 1:
            raise InputError(f"block = {block!r}: must be >= 1 realisation")
        if not (math.isfinite(chunk_s) and chunk_s > 0.0):
            raise InputError(f"chunk length = {chunk_s!r} is out of range: must be > 0 [s]")
        steps = max(1, int(round(chunk_s / self.grid.dt_s)))
        wanted = ALL_SIGNALS if elevation else INPUT_SIGNALS
        # one buffer for every block, kept for the next call (fresh memory costs page faults every time)
        shape = (min(block, len(r)), len(wanted), self.grid.n_fft)
        buffer = self._buffer if self._buffer is not None and self._buffer.shape == shape else np.empty(shape)
        self._buffer = None  # while this iterator runs, another one gets its own
        workers = _threads(threads)
        pool = ThreadPoolExecutor(workers) if workers > 1 else None
        try:
            yield from self._chunks(r, block, steps, wanted, buffer, pool, elevation)
        finally:
            if pool is not None:
                pool.shutdown()
        self._buffer = buffer

    def _chunks(
        self,
        r: npt.NDArray[np.int64],
        block: int,
        steps: int,
        wanted: Sequence[int],
        buffer: npt.NDArray[np.float64],
        pool: ThreadPoolExecutor | None,
        elevation: bool,
    ) -> Iterator[InputChunk]:
        n_steps = self.grid.n_steps
        for b, start in enumerate(range(0, len(r), block)):
            lanes = r[start : start + block]

            def lane_components(lane: int, lanes: npt.NDArray[np.int64] = lanes) -> WaveComponents:
                return self.components(lanes[lane])

            series = fft_signals(
                self.response,
                lane_components,
                self.length_m,
                self.grid,
                wanted,
                self.x_stations_m,
                threads=1,
                out=buffer[: len(lanes)],
                n_realisations=len(lanes),
                pool=pool,
            )
            for s0 in range(0, n_steps, steps):
                s1 = min(s0 + steps, n_steps)
                inputs, elevation_m = inputs_from_signals(
                    series, self.length_m, 2 * s0, 2 * s1 + 1, elevation, threads=1, pool=pool
                )
                yield InputChunk(s0 * self.grid.dt_s, inputs, elevation_m, lanes, b, s1 == n_steps)


def iter_chunks_bytes(
    grid: TimeGrid,
    n_realisations: int,
    chunk_s: float = DEFAULT_CHUNK_S,
    block: int = DEFAULT_BLOCK,
    threads: int | None = None,
    elevation: bool = True,
) -> int:
    """Memory of :meth:`BatchSynthesis.iter_chunks` (same arguments) [bytes]: the block's series over the
    whole run, the workers' spectra and one chunk of inputs."""
    lanes = min(block, n_realisations)
    n_signals = N_SIGNALS if elevation else len(INPUT_SIGNALS)
    chunk_samples = 2 * min(max(1, int(round(chunk_s / grid.dt_s))), grid.n_steps) + 1
    chunk = chunk_samples * lanes * (N_INPUTS + int(elevation))
    return 8 * (lanes * n_signals * grid.n_fft + chunk) + fft_work_bytes(grid, lanes, n_signals, threads)


def iter_input_chunks(
    response: LinearResponse,
    sea_state: SeaState,
    length_m: float,
    seed: int,
    realisations: npt.ArrayLike,
    duration_s: float,
    dt_s: float = DEFAULT_DT_S,
    chunk_s: float = DEFAULT_CHUNK_S,
    block: int = DEFAULT_BLOCK,
    amplitudes: str = "deterministic",
    threads: int | None = None,
    elevation: bool = True,
) -> Iterator[InputChunk]:
    """Integrator inputs of ``realisations`` of (sea state, seed) for ``duration_s`` [s], chunk by chunk.

    See :meth:`BatchSynthesis.iter_chunks`; ``chunk.t0_s, chunk.inputs`` are what ``integrate`` takes::

        states = {}
        for chunk in iter_input_chunks(response, sea, vessel.length_pp_m, seed, range(100), 10_000.0):
            state = states.setdefault(chunk.block, BatchState.start(np.zeros((len(chunk.realisations), 6))))
            integrate(model, chunk.inputs, dt, state, record=False, accumulate=True)
    """
    grid = TimeGrid.for_duration(duration_s, dt_s)
    synthesis = BatchSynthesis(response, sea_state, length_m, seed, grid, amplitudes)
    return synthesis.iter_chunks(realisations, chunk_s, block, threads, elevation)


# --------------------------------------------------------------------------------------------- streaming path


class StreamingSynthesis:
    """The streaming path: direct summation over each realisation's components, at any times.

    State per realisation: its frequencies (K,) and the complex coefficients (N_SIGNALS, K) of every
    signal (:func:`signal_coefficients`); nothing else, so :meth:`evaluate` can be called at any times in
    any order (the live node calls it at the simulation clock).

    Parameters
    ----------
    response : LinearResponse
    components : sequence of WaveComponents
        One per realisation (any frequencies; they need not be on a grid).
    length_m : float
        Ship length [m].
    x_stations_m : array_like, optional
        Equivalent-wave stations [m from the CG].
    """

    def __init__(
        self,
        response: LinearResponse,
        components: Sequence[WaveComponents],
        length_m: float,
        x_stations_m: npt.ArrayLike | None = None,
    ) -> None:
        if len(components) == 0:
            raise InputError("StreamingSynthesis needs at least one realisation's components")
        self.length_m = float(length_m)
        k_max = max(len(c) for c in components)
        self.omega_rad_s = np.zeros((len(components), k_max))
        self.coefficients = np.zeros((len(components), N_SIGNALS, k_max), dtype=np.complex128)
        for r, c in enumerate(components):  # padding components have zero coefficients
            self.omega_rad_s[r, : len(c)] = c.omega_rad_s
            self.coefficients[r, :, : len(c)] = signal_coefficients(response, c, self.length_m, x_stations_m)

    @classmethod
    def from_sea_state(
        cls,
        response: LinearResponse,
        sea_state: SeaState,
        length_m: float,
        seed: int,
        realisations: npt.ArrayLike,
        n_components: int = DEFAULT_STREAMING_COMPONENTS,
        amplitudes: str = "deterministic",
        uniform_fraction: float = DEFAULT_UNIFORM_FRACTION,
        range_threshold: float = DEFAULT_RANGE_THRESHOLD,
    ) -> StreamingSynthesis:
        """Realisations of (sea state, seed) by :func:`~hooksim_core.waves.seaway.streaming_components`."""
        r = _check_realisations(realisations)
        components = [
            streaming_components(sea_state, seed, int(i), n_components, uniform_fraction, amplitudes)
            for i in r
        ]
        lo, hi = sea_state.band()
        w = np.linspace(lo, hi, 4001)
        check_frequency_range(response, w, sea_state.density(w), range_threshold)
        return cls(response, components, length_m)

    @property
    def n_realisations(self) -> int:
        return self.omega_rad_s.shape[0]

    def signals(self, t_s: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """Signals at times t [s], shape (n_t, N_SIGNALS, n_realisations) (:data:`SIGNALS` order)."""
        t = np.atleast_1d(np.asarray(t_s, dtype=np.float64))
        if t.ndim != 1 or not np.all(np.isfinite(t)):
            raise InputError("times must be a finite scalar or 1-D array [s]")
        out = np.empty((len(t), N_SIGNALS, self.n_realisations))
        for r in range(self.n_realisations):
            phase = np.outer(t, self.omega_rad_s[r])
            c = self.coefficients[r]
            # Re{C e^{-i phi}} = Re C cos(phi) + Im C sin(phi)
            out[:, :, r] = np.cos(phase) @ c.real.T + np.sin(phase) @ c.imag.T
        return out

    def evaluate(self, t_s: npt.ArrayLike) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Integrator inputs (n_t, N_INPUTS, n_realisations) and elevation at the CG (n_t, n_realisations)
        [m] at times t [s]."""
        signals = np.ascontiguousarray(self.signals(t_s).transpose(2, 1, 0))
        inputs, elevation_m = inputs_from_signals(signals, self.length_m)
        assert elevation_m is not None  # asked for (elevation=True)
        return inputs, elevation_m
