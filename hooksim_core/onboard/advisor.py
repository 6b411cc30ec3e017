"""Capability advice: GO / NO_GO / UNKNOWN for the current sea state, heading and lift, as pure functions.

The ROS advisor node (``hooksim_ros/nodes/advisor.py``) only converts messages to the arguments of
:func:`advise` and its :class:`Advice` back to a ``hooksim_msgs/CapabilityAdvice``.

Decision rules (safety first: anything that cannot be checked is not GO):

1. No capability table (none loaded, or one being computed for a new lift) -> UNKNOWN.
2. No estimate yet; an estimate whose quality is not ok (its source flags it, e.g. "misfit": the wave
   estimator's fit does not explain the ship's motions); a non-finite Hs, Tp, direction or stamp; Hs < 0;
   Tp <= 0; a standard deviation of Hs that is negative or not finite -> UNKNOWN.
3. An estimate older than ``stale_after_s`` (or stamped more than ``FUTURE_TOLERANCE_S`` in the future) ->
   UNKNOWN.
4. No ship heading -> UNKNOWN.  Otherwise the encounter angle mu comes from the estimate's direction and the
   ship yaw (:mod:`hooksim_core.waves.headings`).
5. Tp outside the table's periods (no extrapolation) -> UNKNOWN.
6. A table cell next to (Tp, mu) without a limit because the criterion fails even in the smallest sea
   searched (note "limit below ... m") -> NO_GO.  A cell whose note is "limit above X m" counts as X (the
   largest sea searched: conservative).  A cell with no limit and no such note -> UNKNOWN.
7. The governing criterion is the one with the smallest limiting Hs at (Tp, mu).  The Hs judged is the
   estimate's upper bound H = Hs + k sigma_Hs, with sigma_Hs the estimate's standard deviation of Hs (0 when
   it states none: a wave radar, a scenario) and k = ``hs_sigma_factor`` (default 1: for a normal error a
   one-sided 84 % bound, so that an estimate one sigma low still gives the right advice; the estimator's
   sigma is a few per cent of Hs, so k = 1 costs about that much of the operating window, where k = 2
   would cost twice that for 97.7 %).  With the DNV-ST-N001 alpha factor (0 < alpha <= 1, applied to the
   limit) and the hysteresis h [m]:
   previous status GO:        stays GO while H <= alpha * limit, else NO_GO;
   previous status not GO:    GO only when H < alpha * limit - h, else NO_GO.
   (Coming from UNKNOWN, e.g. at start-up or after a stale estimate, needs the same margin as coming from
   NO_GO.)  The utilisation is H / (alpha * limit).

The advice also gives the heading with the largest margin at the current Tp: the encounter angle (on a
``heading_step_deg`` grid plus the current angle) whose governing limit is largest, the nearest to the
current angle among equals, and the ship yaw that gives it.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from hooksim_core.analyses.capability_table import CapabilityTable
from hooksim_core.errors import InputError
from hooksim_core.waves.headings import TWO_PI, encounter_angle_rad, ship_yaw_for_encounter_angle
from hooksim_core.waves.sea_state import QUALITY_OK, EarthSeaState

# Status values; the same numbers as the constants of hooksim_msgs/msg/CapabilityAdvice.
UNKNOWN, GO, NO_GO = 0, 1, 2
STATUS_NAMES = {UNKNOWN: "UNKNOWN", GO: "GO", NO_GO: "NO_GO"}

# An estimate stamped further than this into the future is not trusted (clock problem) [s].
FUTURE_TOLERANCE_S = 5.0

_NOTE = re.compile(r"limit (below|above) ([0-9.eE+-]+) ?m")
NAN = math.nan


POSE_WAIT_S = 2.0  # how long an estimate waits for the poses of its heading window [s, wall]


@dataclass
class PendingEstimates:
    """Sea-state estimates waiting for the ship poses of their heading window, in arrival order.

    The advice on an estimate takes the mean heading over the poses stamped up to the estimate's stamp
    (:class:`~hooksim_core.waves.headings.MeanHeading`).  Live, those poses have come before the estimate
    (it is stamped when the waves were measured); a replayed log delivers the two topics in bursts in no
    fixed order.  So an estimate is answered once a pose stamped at or after it has come (the poses of one
    topic arrive in order), or after ``wait_s`` of waiting when the poses have stopped: then the advice is
    a function of the stamps alone, and a replay gives the recorded advice.
    """

    wait_s: float = POSE_WAIT_S
    queue: deque[tuple[EarthSeaState, float]] = field(default_factory=deque)  # (estimate, received [s])

    def add(self, estimate: EarthSeaState, received_s: float) -> None:
        """Queue ``estimate``, received at ``received_s`` (a monotonic clock) [s]."""
        self.queue.append((estimate, received_s))

    def ready(self, newest_pose_s: float, now_s: float) -> list[EarthSeaState]:
        """Take, in arrival order, the estimates that can be answered now: those stamped at or before
        ``newest_pose_s`` (the newest pose's stamp [s]) or received ``wait_s`` or more before ``now_s`` [s]
        (the same clock as ``received_s``), up to the first that must wait on."""
        out: list[EarthSeaState] = []
        while self.queue:
            estimate, received_s = self.queue[0]
            if not (estimate.stamp_s <= newest_pose_s or now_s - received_s >= self.wait_s):
                break
            out.append(self.queue.popleft()[0])
        return out

    def __len__(self) -> int:
        return len(self.queue)


@dataclass(frozen=True)
class AdvisorSettings:
    """Tuning of the decision.

    Attributes
    ----------
    stale_after_s : float
        An estimate older than this is not used [s], > 0.
    hysteresis_m : float
        Margin below alpha * limit needed to go (back) to GO [m], >= 0.
    alpha_factor : float
        DNV-ST-N001 alpha factor on the limiting Hs [-], 0 < alpha <= 1 (1 = no reduction).
    heading_step_deg : float
        Grid of encounter angles searched for the best heading [deg], 0 < step <= 45.
    hs_sigma_factor : float
        k of the upper bound Hs + k sigma_Hs that is compared with the limit [-], 0 <= k <= 5 (rule 7).
    """

    stale_after_s: float = 300.0
    hysteresis_m: float = 0.1
    alpha_factor: float = 1.0
    heading_step_deg: float = 1.0
    hs_sigma_factor: float = 1.0

    def __post_init__(self) -> None:
        checks = (
            ("stale_after_s", self.stale_after_s, lambda v: v > 0, "> 0 [s]"),
            ("hysteresis_m", self.hysteresis_m, lambda v: v >= 0, ">= 0 [m]"),
            ("alpha_factor", self.alpha_factor, lambda v: 0 < v <= 1, "in (0, 1] [-]"),
            ("heading_step_deg", self.heading_step_deg, lambda v: 0 < v <= 45, "in (0, 45] [deg]"),
            ("hs_sigma_factor", self.hs_sigma_factor, lambda v: 0 <= v <= 5, "in [0, 5] [-]"),
        )
        for name, value, ok, allowed in checks:
            if not (isinstance(value, int | float) and math.isfinite(value) and ok(value)):
                raise InputError(f"advisor setting {name} must be finite and {allowed}, got {value!r}")


@dataclass(frozen=True)
class Advice:
    """The advice for one moment; NaN where a number is not available (as in sensor_msgs/BatteryState).

    Attributes
    ----------
    status : int
        GO, NO_GO or UNKNOWN.
    hs_m, tp_s : float
        The estimate's Hs [m] and Tp [s] the advice is based on.
    criteria : tuple of str
        Criterion names of the table, in its order.
    limiting_hs_m : tuple of float
        Limiting Hs per criterion at (Tp, mu) from the table [m], without the alpha factor.
    utilisation : float
        (Hs + k sigma_Hs) / (alpha * limiting Hs) of the governing criterion [-]; > 1 means above the limit.
    governing_criterion : str
        Name of the criterion with the smallest limit ("" when none).
    encounter_angle_rad : float
        Current encounter angle mu in [0, 2 pi) [rad] (0 = waves from astern, pi/2 = beam from starboard).
    best_ship_yaw_rad : float
        Ship yaw (ENU, REP-103) in [-pi, pi) with the largest limiting Hs at the current Tp [rad].
    best_encounter_angle_rad : float
        The encounter angle at that yaw [rad].
    best_limiting_hs_m : float
        The governing limiting Hs there, without the alpha factor [m].
    reason : str
        Why, in words.
    """

    status: int
    reason: str
    hs_m: float = NAN
    tp_s: float = NAN
    criteria: tuple[str, ...] = ()
    limiting_hs_m: tuple[float, ...] = ()
    utilisation: float = NAN
    governing_criterion: str = ""
    encounter_angle_rad: float = NAN
    best_ship_yaw_rad: float = NAN
    best_encounter_angle_rad: float = NAN
    best_limiting_hs_m: float = NAN

    @property
    def status_name(self) -> str:
        return STATUS_NAMES[self.status]


@dataclass(frozen=True)
class PreparedTable:
    """A capability table with its notes turned into numbers, ready for :func:`advise`.

    Attributes
    ----------
    table : CapabilityTable
        The table as read; ``filled.limiting_hs_m`` has "limit above X m" cells set to X and "limit below"
        cells set to 0.
    filled : CapabilityTable
    below : CapabilityTable
        1.0 where a cell's note is "limit below ...", else 0.0 (interpolated like the limits: > 0 means
        such a cell takes part in the interpolation).
    below_notes : dict
        (criterion index, period index, angle index) -> the note.
    """

    table: CapabilityTable
    filled: CapabilityTable
    below: CapabilityTable
    below_notes: dict = field(default_factory=dict)

    @property
    def criteria(self) -> tuple[str, ...]:
        return tuple(name for name, _ in self.table.criteria)


def prepare_table(table: CapabilityTable) -> PreparedTable:
    """Turn the notes of ``table`` into numbers once (see :class:`PreparedTable`)."""
    limits = np.array(table.limiting_hs_m, dtype=float)
    below = np.zeros_like(limits)
    below_notes: dict = {}
    if table.notes:
        notes = np.array(table.notes, dtype=object)
        if notes.shape != limits.shape:
            raise InputError(f"capability table: notes have shape {notes.shape}, limits {limits.shape}")
        for index in zip(*np.nonzero(np.isnan(limits)), strict=True):
            match = _NOTE.search(str(notes[index]))
            if match is None:
                continue
            if match.group(1) == "below":
                limits[index] = 0.0
                below[index] = 1.0
                below_notes[tuple(int(i) for i in index)] = str(notes[index])
            else:
                limits[index] = float(match.group(2))

    def like(values: npt.NDArray[np.float64]) -> CapabilityTable:
        return CapabilityTable(
            criteria=table.criteria,
            peak_period_s=table.peak_period_s,
            encounter_angle_rad=table.encounter_angle_rad,
            limiting_hs_m=values,
            vessel=table.vessel,
            lift=table.lift,
        )

    return PreparedTable(table=table, filled=like(limits), below=like(below), below_notes=below_notes)


def _interpolate(
    prepared: PreparedTable, tp_s: float, angles_rad: npt.NDArray[np.float64]
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.bool_]] | None:
    """(limits, flagged), both (n_criteria, n): the filled table's limits at (tp_s, angles) and whether a
    "limit below" cell carries weight there.  None outside the table's periods."""
    periods = prepared.table.peak_period_s
    if not (math.isfinite(tp_s) and periods[0] <= tp_s <= periods[-1]):
        return None

    def at_period(values: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """(n_criteria, n_T, n_mu) -> (n_criteria, n_mu) at tp_s."""
        if len(periods) == 1:
            return values[:, 0, :]
        i = min(max(int(np.searchsorted(periods, tp_s, side="right")) - 1, 0), len(periods) - 2)
        f = (tp_s - periods[i]) / (periods[i + 1] - periods[i])
        if f == 0.0:
            return values[:, i, :]
        if f == 1.0:
            return values[:, i + 1, :]
        return (1.0 - f) * values[:, i, :] + f * values[:, i + 1, :]

    grid = prepared.table.encounter_angle_rad
    rows = at_period(prepared.filled.limiting_hs_m)
    below_rows = at_period(prepared.below.limiting_hs_m)
    mu = np.mod(np.asarray(angles_rad, dtype=float).reshape(-1), TWO_PI)
    limits = np.empty((rows.shape[0], mu.size))
    flagged = np.empty((rows.shape[0], mu.size), dtype=bool)
    for c in range(rows.shape[0]):
        if len(grid) == 1:
            limits[c] = rows[c, 0]
            flagged[c] = below_rows[c, 0] > 0
        else:
            limits[c] = np.interp(mu, grid, rows[c], period=TWO_PI)
            # The 0/1 flags interpolated the same way are > 0 wherever a flagged cell carries weight.
            flagged[c] = np.interp(mu, grid, below_rows[c], period=TWO_PI) > 0
    return limits, flagged


def limits_over_angles(
    prepared: PreparedTable, tp_s: float, angles_rad: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64] | None:
    """Limiting Hs [m] per criterion at period ``tp_s`` for many encounter angles, shape (n_criteria, n).

    Same interpolation as ``CapabilityTable.hs_limits`` (linear in Tp, linear and periodic in mu), on the
    filled table (see :class:`PreparedTable`), and 0 wherever a "limit below" cell carries weight.
    None outside the table's periods.
    """
    result = _interpolate(prepared, tp_s, angles_rad)
    if result is None:
        return None
    limits, flagged = result
    return np.where(flagged, 0.0, limits)


def _below_cells(prepared: PreparedTable, criterion: int, tp_s: float, mu: float) -> list[str]:
    """The "limit below" notes of the cells that carry weight at (tp_s, mu) for one criterion, as text."""
    periods, angles = prepared.table.peak_period_s, prepared.table.encounter_angle_rad
    out = []
    for (c, t, m), note in sorted(prepared.below_notes.items()):
        if c != criterion:
            continue
        single = np.zeros(prepared.table.limiting_hs_m.shape)
        single[c, t, m] = 1.0
        probe = PreparedTable(
            prepared.table, prepared.filled, dataclasses.replace(prepared.below, limiting_hs_m=single)
        )
        result = _interpolate(probe, tp_s, np.array([mu]))
        if result is not None and result[1][c, 0]:
            out.append(f"Tp {periods[t]:g} s, mu {math.degrees(angles[m]):g} deg: {note}")
    return out


def _best_heading(
    prepared: PreparedTable, tp_s: float, mu_now: float, step_deg: float
) -> tuple[float, float] | None:
    """(encounter angle, governing limiting Hs): the largest limit, the nearest to ``mu_now`` of equals.

    An angle where some criterion has no limit (NaN) is not a candidate."""
    n = max(int(round(360.0 / step_deg)), 1)
    candidates = np.concatenate([[mu_now], np.arange(n) * (TWO_PI / n)])
    limits = limits_over_angles(prepared, tp_s, candidates)
    if limits is None:
        return None
    governing = np.min(limits, axis=0)  # NaN if any criterion has none
    usable = np.isfinite(governing)
    if not np.any(usable):
        return None
    best = float(np.max(governing[usable]))
    distance = np.abs(np.mod(candidates - mu_now + math.pi, TWO_PI) - math.pi)
    distance[~(usable & (governing >= best - 1e-9))] = np.inf
    k = int(np.argmin(distance))
    return float(candidates[k]), float(governing[k])


def _hs_sigma(estimate: EarthSeaState) -> float:
    """The estimate's standard deviation of Hs [m]; 0 when it states none (NaN or no uncertainty)."""
    sigma = estimate.uncertainty.hs_m if estimate.uncertainty is not None else 0.0
    return 0.0 if isinstance(sigma, float) and math.isnan(sigma) else sigma


def _fmt_deg(angle_rad: float) -> str:
    return f"{math.degrees(angle_rad):.0f} deg"


def advise(
    prepared: PreparedTable | None,
    estimate: EarthSeaState | None,
    ship_yaw_rad: float | None,
    now_s: float,
    settings: AdvisorSettings = AdvisorSettings(),
    previous_status: int = UNKNOWN,
    table_problem: str = "no capability table",
) -> Advice:
    """The advice for the current moment (rules in the module docstring).

    Parameters
    ----------
    prepared : PreparedTable or None
        The capability table for the current lift (:func:`prepare_table`); None when there is none, and
        ``table_problem`` says why (e.g. "computing the capability table for the new lift: 40 %").
    estimate : EarthSeaState or None
        The latest sea-state estimate (stamped); None before the first.
    ship_yaw_rad : float or None
        Current ship yaw, ENU (REP-103) [rad]; None before the first pose.
    now_s : float
        The current time, on the clock of ``estimate.stamp_s`` [s].
    settings : AdvisorSettings
    previous_status : int
        The status of the previous advice (for the hysteresis).
    """
    if prepared is None:
        return Advice(UNKNOWN, f"not GO: {table_problem}")
    criteria = prepared.criteria
    if estimate is None:
        return Advice(UNKNOWN, "not GO: no sea-state estimate received yet", criteria=criteria)
    hs, tp = estimate.hs_m, estimate.tp_s
    base: dict[str, Any] = {"hs_m": hs, "tp_s": tp, "criteria": criteria}  # the Advice fields known so far
    if estimate.quality != QUALITY_OK:
        return Advice(
            UNKNOWN, f"not GO: the sea-state estimate is flagged '{estimate.quality}' by its source", **base
        )
    values = (hs, tp, estimate.direction_from_rad, estimate.stamp_s)
    if not all(isinstance(v, int | float) and math.isfinite(v) for v in values):
        return Advice(
            UNKNOWN,
            f"not GO: the sea-state estimate is not finite (Hs {hs} m, Tp {tp} s, direction "
            f"{estimate.direction_from_rad} rad, stamp {estimate.stamp_s} s)",
            **base,
        )
    if hs < 0.0:
        return Advice(UNKNOWN, f"not GO: the sea-state estimate has a negative Hs ({hs:g} m)", **base)
    if tp <= 0.0:
        return Advice(UNKNOWN, f"not GO: the sea-state estimate has Tp {tp:g} s (must be > 0)", **base)
    sigma = _hs_sigma(estimate)
    if not (math.isfinite(sigma) and sigma >= 0.0):
        return Advice(
            UNKNOWN,
            f"not GO: the sea-state estimate's Hs standard deviation is {sigma} m (must be >= 0)",
            **base,
        )
    age = now_s - estimate.stamp_s
    if age > settings.stale_after_s:
        return Advice(
            UNKNOWN,
            f"not GO: the sea-state estimate is stale ({age:.0f} s old, limit {settings.stale_after_s:g} s)",
            **base,
        )
    if age < -FUTURE_TOLERANCE_S:
        return Advice(
            UNKNOWN, f"not GO: the sea-state estimate is stamped {-age:.0f} s in the future (clock?)", **base
        )
    if ship_yaw_rad is None or not math.isfinite(ship_yaw_rad):
        return Advice(UNKNOWN, "not GO: no ship heading received yet (ship/pose)", **base)
    mu = encounter_angle_rad(estimate.direction_from_rad, ship_yaw_rad)
    base["encounter_angle_rad"] = mu
    periods = prepared.table.peak_period_s
    now = _interpolate(prepared, tp, np.array([mu]))
    if now is None:
        return Advice(
            UNKNOWN,
            f"not GO: Tp {tp:.2f} s is outside the capability table's periods "
            f"{periods[0]:g} to {periods[-1]:g} s",
            **base,
        )
    limits, flagged = now[0][:, 0], now[1][:, 0]
    best = _best_heading(prepared, tp, mu, settings.heading_step_deg)
    if best is not None:
        base["best_encounter_angle_rad"] = best[0]
        base["best_limiting_hs_m"] = best[1]
        base["best_ship_yaw_rad"] = ship_yaw_for_encounter_angle(estimate.direction_from_rad, best[0])
    where = f"Tp {tp:.1f} s, encounter angle {_fmt_deg(mu)}"
    # A criterion that fails even in the smallest sea searched, at this point: NO_GO.
    for c, name in enumerate(criteria):
        if flagged[c]:
            notes = _below_cells(prepared, c, tp, mu)
            base["limiting_hs_m"] = tuple(
                NAN if f else float(v) for v, f in zip(limits, flagged, strict=True)
            )
            return Advice(
                NO_GO,
                f"NO_GO: criterion '{name}' has no limit at {where} ({'; '.join(notes)})",
                governing_criterion=name,
                **base,
            )
    base["limiting_hs_m"] = tuple(float(v) for v in limits)
    if np.any(np.isnan(limits)):
        missing = [name for name, v in zip(criteria, limits, strict=True) if math.isnan(v)]
        return Advice(
            UNKNOWN, f"not GO: the capability table has no limit for {', '.join(missing)} at {where}", **base
        )
    g = int(np.argmin(limits))
    name, limit = criteria[g], float(limits[g])
    allowed = settings.alpha_factor * limit
    judged = hs + settings.hs_sigma_factor * sigma  # the upper bound (rule 7)
    utilisation = judged / allowed if allowed > 0 else float("inf")
    base.update(governing_criterion=name, utilisation=utilisation if math.isfinite(utilisation) else NAN)
    alpha_text = f"alpha {settings.alpha_factor:g} x " if settings.alpha_factor != 1.0 else ""
    limit_text = f"{alpha_text}limit {limit:.2f} m" + (f" = {allowed:.2f} m" if alpha_text else "")
    hs_text = f"Hs {hs:.2f} m"
    if sigma > 0.0 and settings.hs_sigma_factor > 0.0:
        hs_text = f"Hs {hs:.2f} + {settings.hs_sigma_factor:g} x {sigma:.2f} m = {judged:.2f} m"
    context = f"criterion '{name}', {where}"
    if previous_status == GO:
        go = judged <= allowed
    else:
        go = judged < allowed - settings.hysteresis_m
    if go:
        reason = f"GO: {hs_text} within {limit_text} ({context}; utilisation {utilisation:.0%})"
        return Advice(GO, reason, **base)
    if judged > allowed:
        reason = f"NO_GO: {hs_text} exceeds {limit_text} ({context}; utilisation {utilisation:.0%})"
    else:
        reason = (
            f"NO_GO: {hs_text} is below {limit_text} but not by the hysteresis margin "
            f"{settings.hysteresis_m:g} m ({context}; utilisation {utilisation:.0%})"
        )
    if best is not None and best[1] * settings.alpha_factor > judged:
        yaw = base["best_ship_yaw_rad"]
        reason += (
            f"; best heading: ship yaw {_fmt_deg(yaw)} ENU (encounter angle {_fmt_deg(best[0])}), "
            f"limit {best[1]:.2f} m"
        )
    return Advice(NO_GO, reason, **base)
