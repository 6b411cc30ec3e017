"""Limiting significant wave height: criteria on the load velocity and the search for the limit.

A capability diagram is a set of cells (criterion, period, encounter angle); in each the limiting Hs is the
wave height at which the criterion is just met.  The load-velocity RMS grows nearly in proportion to Hs
(the linear inputs scale exactly with Hs; roll damping and the GZ curve bend it a little), so the search
works in log Hs and log RMS: a first step assuming proportionality, then secant steps, kept inside a
bracket once one exists.  With common random numbers (the same seaway rescaled for every Hs) the RMS is
a smooth function of Hs and this converges in three or four evaluations.

The search is a pure state machine (:func:`next_wave_height`) so that the analyses can advance many cells
in lockstep, one batched simulation per step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError
from hooksim_core.model.dynamics import S_COUNT, S_SUM_V_ABS, S_SUM_V_REL, S_SUMSQ_V_ABS, S_SUMSQ_V_REL

CRITERIA = {
    "relative": "RMS of the load velocity relative to the ship [m/s]",
    "absolute": "RMS of the load velocity in the earth frame [m/s]",
}
HS_MIN_M = 0.1
HS_MAX_M = 10.0


@dataclass(frozen=True)
class Criterion:
    """An upper limit on one load-velocity RMS.

    Attributes
    ----------
    name : str
        "relative" (load relative to the ship: lifting off the deck) or "absolute" (earth frame: placing).
    limit_m_s : float
        The RMS may not exceed this [m/s] (the paper: 0.2 m/s for both).
    """

    name: str
    limit_m_s: float

    @classmethod
    def parse(cls, text: str) -> Criterion:
        """From the command-line form ``name:limit``, e.g. ``relative:0.2``."""
        name, sep, value = text.partition(":")
        if not sep or name not in CRITERIA:
            known = ", ".join(f"{k}:LIMIT ({v})" for k, v in CRITERIA.items())
            raise InputError(f"unknown criterion {text!r}: use one of {known}")
        try:
            limit = float(value)
        except ValueError:
            raise InputError(f"criterion {text!r}: the limit {value!r} is not a number [m/s]") from None
        if not (math.isfinite(limit) and limit > 0.0):
            raise InputError(f"criterion {text!r}: the limit must be a finite number > 0 [m/s]")
        return cls(name, limit)


def velocity_rms(stats: npt.NDArray[np.float64], frame: str) -> npt.NDArray[np.float64]:
    """RMS (standard deviation of the vector) of the load velocity from the integrator's statistics.

    sqrt(var(v_x) + var(v_y) + var(v_z)); ``stats`` has shape (..., N_STATS) (``dynamics.STAT_CHANNELS``),
    ``frame`` is "relative" or "absolute".  Returns shape (...) [m/s].
    """
    channels = {"relative": (S_SUM_V_REL, S_SUMSQ_V_REL), "absolute": (S_SUM_V_ABS, S_SUMSQ_V_ABS)}
    sums, squares = channels[frame]
    count = stats[..., S_COUNT : S_COUNT + 1]
    mean = stats[..., sums : sums + 3] / count
    mean_square = stats[..., squares : squares + 3] / count
    return np.sqrt(np.maximum(mean_square - mean * mean, 0.0).sum(axis=-1))


def pooled_rms(rms_per_seed: npt.NDArray[np.float64]) -> float:
    """RMS over several equally long realisations: the root of the mean variance [m/s]."""
    return float(np.sqrt(np.mean(np.square(rms_per_seed))))


@dataclass(frozen=True)
class SearchOutcome:
    """What the search says after an evaluation.

    Attributes
    ----------
    next_hs_m : float or None
        The wave height to evaluate next [m]; None when the search has ended.
    limiting_hs_m : float or None
        The limiting Hs [m] once converged (None while searching or when it cannot be bracketed).
    message : str
        "" while searching; "converged", f"limit below {HS_MIN_M} m" or f"limit above {HS_MAX_M} m".
    """

    next_hs_m: float | None
    limiting_hs_m: float | None
    message: str


def next_wave_height(
    hs_m: list[float],
    value: list[float],
    limit: float,
    tol_m: float = 0.01,
    hs_min_m: float = HS_MIN_M,
    hs_max_m: float = HS_MAX_M,
) -> SearchOutcome:
    """One step of the limiting-Hs search for one cell, from its evaluations so far.

    Parameters
    ----------
    hs_m, value : list of float
        Wave heights evaluated so far [m] and the criterion value at each (e.g. the pooled RMS [m/s]).
    limit : float
        The criterion's limit (same unit as ``value``).
    tol_m : float
        The limiting Hs is wanted to this accuracy [m].
    hs_min_m, hs_max_m : float
        Search range [m]; outside it the cell reports "limit below/above ...".
    """
    if not hs_m:
        return SearchOutcome(min(max(1.0, hs_min_m), hs_max_m), None, "")
    hs = np.asarray(hs_m, dtype=float)
    v = np.asarray(value, dtype=float)
    if np.any(np.isnan(v)) or np.any(v < 0):
        raise InputError(f"criterion values must be >= 0 (inf: the run diverged), got {value}")
    meets = v <= limit
    lo = float(hs[meets].max()) if meets.any() else None  # largest Hs that meets the criterion
    hi = float(hs[~meets].min()) if (~meets).any() else None  # smallest Hs that fails it
    if lo is not None and hi is not None and hi - lo <= tol_m:
        v_lo, v_hi = v[hs == lo][0], v[hs == hi][0]
        return SearchOutcome(None, _log_crossing(lo, v_lo, hi, v_hi, limit, lo, hi), "converged")
    if hi is not None and hi <= hs_min_m:
        return SearchOutcome(None, None, f"limit below {hs_min_m:g} m")
    if lo is not None and lo >= hs_max_m:
        return SearchOutcome(None, None, f"limit above {hs_max_m:g} m")
    # Secant in log-log through the two evaluations closest to the limit (proportional on the first step);
    # a diverged run (inf) only says "too high".
    finite = np.flatnonzero(np.isfinite(v))
    order = finite[np.argsort(np.abs(np.log(np.maximum(v[finite], 1e-300)) - math.log(limit)))]
    if len(order) == 0:
        guess = 0.5 * hs.min()
    elif len(order) == 1:
        h1, v1 = hs[order[0]], v[order[0]]
        guess = h1 * limit / v1 if v1 > 0 else h1 * 4.0
    else:
        guess = _log_crossing(hs[order[0]], v[order[0]], hs[order[1]], v[order[1]], limit, 0.0, math.inf)
    # The secant may be trusted when it stays in the bracket and the last run was one it could use.
    consistent = np.isfinite(v[-1]) and (lo is None or guess >= lo) and (hi is None or guess < hi)
    if consistent and abs(guess - hs[-1]) < 0.5 * tol_m and hs_min_m < guess < hs_max_m:
        return SearchOutcome(None, float(guess), "converged")  # the secant step is below the tolerance
    # Keep the step on the right side of what is known: bisect in log Hs when the secant leaves the
    # bracket; next to a bracket end, probe half a tolerance inside it so that the bracket closes.
    if hi is not None and guess > hi:
        guess = math.sqrt(lo * hi) if lo is not None else 0.5 * hi
    elif lo is not None and guess < lo:
        guess = math.sqrt(lo * hi) if hi is not None else 2.0 * lo
    elif hi is not None and guess > hi - 0.5 * tol_m:
        guess = hi - 0.5 * tol_m
    elif lo is not None and guess < lo + 0.5 * tol_m:
        guess = lo + 0.5 * tol_m
    guess = min(max(guess, hs_min_m), hs_max_m)
    if guess in (hs_min_m, hs_max_m) and np.any(np.abs(hs - guess) < 1e-12):  # a range end, evaluated
        message = f"limit below {hs_min_m:g} m" if guess <= hs_min_m else f"limit above {hs_max_m:g} m"
        return SearchOutcome(None, None, message)
    return SearchOutcome(float(guess), None, "")


def _log_crossing(h1: float, v1: float, h2: float, v2: float, limit: float, low: float, high: float) -> float:
    """Hs at which the log-log line through (h1, v1), (h2, v2) reaches the limit, clipped to [low, high]."""
    if v1 <= 0 or v2 <= 0 or v1 == v2 or h1 == h2:
        return min(max(h1, low), high)
    slope = (math.log(v2) - math.log(v1)) / (math.log(h2) - math.log(h1))
    if slope <= 0:
        return min(max(0.5 * (h1 + h2), low), high)
    return min(max(h1 * math.exp((math.log(limit) - math.log(v1)) / slope), low), high)
