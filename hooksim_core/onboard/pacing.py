"""Simulated time against the wall clock: when the live simulator steps, sleeps, stamps and drops a backlog.

The ROS simulator node (``hooksim_ros/nodes/simulator.py``) runs a loop that, on every wake-up at wall time
``w`` (a monotonic clock [s]):

1. steps and publishes every output period whose simulated time t is due (:meth:`Pacer.step_due`):
   t <= t_anchor + (w - w_anchor) * time_scale, t within ``duration_s``, and the burst not yet longer than
   ``max_lag_s`` of wall time;
2. after a burst publishes ``/clock`` at :meth:`Pacer.clock_s` (the stamp of the last sample published);
3. ends when t has passed ``duration_s`` (:meth:`Pacer.finished`);
4. sleeps :meth:`Pacer.sleep_s`: until the next period is due, at least ``min_sleep_s`` when faster than
   real time (the loop wakes at most 1 / min_sleep_s times a second, and so does /clock).  When it has
   fallen more than ``max_lag_s`` (wall) behind it counts an overrun and drops the backlog: the anchors move
   to now, simulated time slips and runs on from there.

Pure arithmetic on the times given (no clock is read here), so a test drives it with plain numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from hooksim_core.errors import InputError

MIN_SLEEP_S = 0.01  # faster than real time: the loop wakes at most 100 times a second
MAX_LAG_S = 0.5  # behind the wall clock by more than this: an overrun, the backlog is dropped
LOOKAHEAD_S = 1.0  # at most this much simulated time of chunks is synthesised together


@dataclass
class Pacer:
    """The schedule of a simulation run at ``time_scale`` against a wall clock.

    Parameters
    ----------
    time_scale : float
        Simulated seconds per wall second, > 0 (1 = real time).
    output_rate_hz : float
        Samples per simulated second, > 0 (one chunk each).
    duration_s : float
        Simulated time after which the run ends [s]; 0 = endless.
    max_lag_s, min_sleep_s : float
        See the module docstring [s, wall].

    The times come with :meth:`start` (once the simulation is built): the epoch (the stamp of simulated
    time 0) and the wall time at which simulated time 0 is due.
    """

    time_scale: float
    output_rate_hz: float
    duration_s: float = 0.0
    max_lag_s: float = MAX_LAG_S
    min_sleep_s: float = MIN_SLEEP_S
    overruns: int = field(init=False, default=0)
    epoch_s: float = field(init=False, default=math.nan)
    wall_anchor_s: float = field(init=False, default=math.nan)
    sim_anchor_s: float = field(init=False, default=0.0)

    def __post_init__(self) -> None:
        for name in ("time_scale", "output_rate_hz"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"{name} must be finite and > 0, got {value!r}")

    @property
    def output_period_s(self) -> float:
        """Simulated time between samples [s]."""
        return 1.0 / self.output_rate_hz

    @property
    def lookahead(self) -> int:
        """Chunks whose inputs to synthesise together: 1 in real time, up to ``LOOKAHEAD_S`` of simulated
        time at 100x and faster (saves the synthesis' per-call cost)."""
        return max(1, round(min(LOOKAHEAD_S, 0.01 * self.time_scale) * self.output_rate_hz))

    @property
    def end_s(self) -> float:
        """The last simulated time stepped [s] (inf when endless)."""
        return self.duration_s if self.duration_s > 0 else math.inf

    def start(self, epoch_s: float, wall_s: float) -> None:
        """Simulated time 0 is stamped ``epoch_s`` [s since 1970] and due at wall time ``wall_s`` [s]."""
        self.epoch_s, self.wall_anchor_s = epoch_s, wall_s

    def resume(self, wall_s: float) -> None:
        """Simulated time, held until now (e.g. for /clock subscribers), runs on from wall time ``wall_s``."""
        self.wall_anchor_s = wall_s

    def target_s(self, wall_s: float) -> float:
        """The simulated time due at wall time ``wall_s`` [s]."""
        return self.sim_anchor_s + (wall_s - self.wall_anchor_s) * self.time_scale

    def step_due(self, sim_time_s: float, burst_wall_s: float, wall_s: float) -> bool:
        """Whether to step the period starting at ``sim_time_s`` now, in a burst that began at wall time
        ``burst_wall_s`` (its due times are those of the burst's start) and is at ``wall_s`` now."""
        return (
            wall_s - burst_wall_s <= self.max_lag_s
            and sim_time_s <= self.target_s(burst_wall_s)
            and sim_time_s <= self.end_s
        )

    def stamp_s(self, sim_time_s: float) -> float:
        """The stamp of simulated time ``sim_time_s`` [s since 1970]."""
        return self.epoch_s + sim_time_s

    def clock_s(self, sim_time_s: float) -> float:
        """``/clock`` after a burst that advanced the simulation to ``sim_time_s``: the stamp of the last
        sample published (one output period earlier) [s since 1970]."""
        return self.epoch_s + sim_time_s - self.output_period_s

    def finished(self, sim_time_s: float) -> bool:
        return sim_time_s > self.end_s

    def sleep_s(self, sim_time_s: float, wall_s: float) -> float:
        """How long to sleep at wall time ``wall_s`` with the simulation at ``sim_time_s`` [s, wall]; an
        overrun (more than ``max_lag_s`` behind) is counted, its backlog dropped, and 0 returned."""
        lag_s = (self.target_s(wall_s) - sim_time_s) / self.time_scale
        if lag_s > self.max_lag_s:
            self.overruns += 1
            self.wall_anchor_s, self.sim_anchor_s = wall_s, sim_time_s
            return 0.0
        due = self.wall_anchor_s + (sim_time_s - self.sim_anchor_s) / self.time_scale
        return max(due - wall_s, self.min_sleep_s if self.time_scale > 1.0 else 0.0)
