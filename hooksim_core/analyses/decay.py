"""Calm-water free-decay tests: released from a heel (and a load swing), ship otherwise at rest."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError
from hooksim_core.model.dynamics import (
    BLOCK,
    LANE_STEP_S,
    N_INPUTS,
    N_OUTPUTS,
    O_PHI,
    BatchState,
    CoupledModel,
    integrate,
)
from hooksim_core.model.linear import static_equilibrium
from hooksim_core.progress import RunCost


@dataclass(frozen=True)
class DecayResult:
    """Time series and summary of one free-decay run.

    Attributes
    ----------
    time_s : np.ndarray, shape (n,)
    outputs : np.ndarray, shape (n, N_OUTPUTS)
        ``dynamics.OUTPUT_CHANNELS`` at each time.
    roll_period_s : float
        Mean period between zero up-crossings of phi - phi_static [s] (NaN if fewer than two).
    log_decrement : float
        Mean ln(A_k / A_k+1) of successive positive roll peaks about phi_static [-] (NaN if fewer than two).
    equilibrium_rad : np.ndarray, shape (3,)
    """

    time_s: npt.NDArray[np.float64]
    outputs: npt.NDArray[np.float64]
    roll_period_s: float
    log_decrement: float
    equilibrium_rad: npt.NDArray[np.float64]


def oscillation_period_and_decrement(
    time_s: npt.NDArray[np.float64], signal: npt.NDArray[np.float64]
) -> tuple[float, float]:
    """Mean zero up-crossing period [s] and mean logarithmic decrement of the positive peaks [-].

    ``signal`` is a decaying oscillation about zero, sampled at ``time_s`` (both shape (n,)).
    """
    up = np.flatnonzero((signal[:-1] < 0.0) & (signal[1:] >= 0.0))
    crossings = time_s[up] - signal[up] * (time_s[up + 1] - time_s[up]) / (signal[up + 1] - signal[up])
    period = float(np.mean(np.diff(crossings))) if len(crossings) >= 2 else math.nan
    inner = signal[1:-1]
    peaks = np.flatnonzero((inner > signal[:-2]) & (inner >= signal[2:]) & (inner > 0.0)) + 1
    amplitudes = signal[peaks]
    amplitudes = amplitudes[amplitudes > 1e-9 * max(abs(signal).max(), 1e-300)]
    decrement = float(np.mean(np.log(amplitudes[:-1] / amplitudes[1:]))) if len(amplitudes) >= 2 else math.nan
    return period, decrement


def free_decay_cost(duration_s: float, dt_s: float = 0.05) -> RunCost:
    """What :func:`free_decay` needs: its (zero) inputs (2 n + 1, N_INPUTS) and outputs (n, N_OUTPUTS) of
    n = duration / dt steps, float64, and a rough time (one lane costs a block of BLOCK)."""
    n = _n_steps(duration_s, dt_s)
    return RunCost(8 * ((2 * n + 1) * N_INPUTS + n * N_OUTPUTS), LANE_STEP_S * BLOCK * n)


def _n_steps(duration_s: float, dt_s: float) -> int:
    return int(round(duration_s / dt_s))


def free_decay(
    model: CoupledModel,
    phi0_rad: float,
    alpha0_rad: float = 0.0,
    duration_s: float = 300.0,
    dt_s: float = 0.05,
) -> DecayResult:
    """Release the ship from phi_static + phi0 (load at alpha_static + alpha0) in calm water.

    Parameters
    ----------
    phi0_rad, alpha0_rad : float
        Initial offsets from the static equilibrium [rad].
    duration_s, dt_s : float
        Length of the run and the time step [s].
    """
    if not (math.isfinite(phi0_rad) and math.isfinite(alpha0_rad)):
        raise InputError("initial heel and swing must be finite")
    if not duration_s > 0 or not dt_s > 0:
        raise InputError(f"duration and time step must be > 0 s, got {duration_s} s and {dt_s} s")
    n_steps = _n_steps(duration_s, dt_s)
    if n_steps < 4:
        raise InputError(f"duration {duration_s} s is shorter than 4 time steps of {dt_s} s")
    y_st = static_equilibrium(model)
    y0 = np.zeros(6)
    y0[:3] = y_st
    y0[0] += phi0_rad
    if model.has_load:
        y0[1] += alpha0_rad
    state = BatchState.start(y0)
    recorded = integrate(model, np.zeros((2 * n_steps + 1, N_INPUTS, 1)), dt_s, state)
    assert recorded is not None  # record=True
    outputs = recorded[0]
    state.raise_if_diverged()
    time_s = np.arange(n_steps, dtype=np.float64) * dt_s
    period, decrement = oscillation_period_and_decrement(time_s, outputs[:, O_PHI] - y_st[0])
    return DecayResult(time_s, outputs, period, decrement, y_st)
