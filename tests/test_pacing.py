"""The live simulator's wall-clock schedule (hooksim_core.onboard.pacing), driven with a fake clock: plain
numbers for the wall time, no ROS, no sleeping."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import pytest

from hooksim_core.errors import InputError
from hooksim_core.onboard.pacing import Pacer

EPOCH_S = 1_700_000_000.0


@dataclass
class FakeLoop:
    """The simulator node's loop (``Simulator._advance``) with a fake wall clock: each step costs
    ``step_cost_s`` of wall time, simulated time is k output periods after k steps (as in ``LiveSimulation``);
    records the simulated time of every step, /clock and every sleep."""

    pacer: Pacer
    step_cost_s: float = 0.0
    wall_s: float = 0.0
    sim_s: float = 0.0
    steps: list[float] = field(default_factory=list)
    clocks: list[float] = field(default_factory=list)
    sleeps: list[float] = field(default_factory=list)

    def advance(self) -> float | None:
        burst_wall_s = self.wall_s
        stepped = False
        while self.pacer.step_due(self.sim_s, burst_wall_s, self.wall_s):
            self.steps.append(self.sim_s)
            self.sim_s = len(self.steps) * self.pacer.output_period_s
            self.wall_s += self.step_cost_s
            stepped = True
        if stepped:
            self.clocks.append(self.pacer.clock_s(self.sim_s))
        if self.pacer.finished(self.sim_s):
            return None
        wait_s = self.pacer.sleep_s(self.sim_s, self.wall_s)
        self.sleeps.append(wait_s)
        return wait_s

    def run(self, until_wall_s: float) -> None:
        while self.wall_s < until_wall_s:
            wait_s = self.advance()
            if wait_s is None:
                return
            self.wall_s += wait_s


def started(pacer: Pacer, wall_s: float = 0.0) -> Pacer:
    pacer.start(EPOCH_S, wall_s)
    return pacer


def test_real_time_steps_each_period_when_due_and_sleeps_until_the_next() -> None:
    loop = FakeLoop(started(Pacer(time_scale=1.0, output_rate_hz=20.0)))
    loop.run(until_wall_s=0.99)
    # One sample per wake-up, every 0.05 s of wall time: t = 0, 0.05, ... 0.95 s.
    assert loop.steps == pytest.approx([0.05 * k for k in range(20)])
    assert all(s == pytest.approx(0.05) for s in loop.sleeps)
    # /clock after each burst: the stamp of the last sample published.
    assert loop.clocks == pytest.approx([EPOCH_S + t for t in loop.steps])
    assert loop.pacer.overruns == 0
    assert loop.pacer.stamp_s(2.5) == EPOCH_S + 2.5


def test_faster_than_real_time_steps_in_bursts_and_wakes_at_most_100_times_a_second() -> None:
    loop = FakeLoop(started(Pacer(time_scale=100.0, output_rate_hz=10.0)))
    loop.run(until_wall_s=1.0)
    assert all(s >= 0.01 for s in loop.sleeps)  # min_sleep_s: not more than 100 wake-ups per wall second
    assert len(loop.sleeps) <= 101
    assert loop.sim_s == pytest.approx(100.0, abs=1.0)  # 100 simulated s per wall second
    assert loop.steps == pytest.approx([0.1 * k for k in range(len(loop.steps))])  # none skipped


def test_slower_than_real_time_and_lookahead() -> None:
    loop = FakeLoop(started(Pacer(time_scale=0.5, output_rate_hz=10.0)))
    loop.run(until_wall_s=1.99)
    assert loop.steps == pytest.approx([0.1 * k for k in range(10)])  # one sample every 0.2 s wall
    assert Pacer(1.0, 20.0).lookahead == 1
    assert Pacer(100.0, 20.0).lookahead == 20  # 1 s of simulated time at 20 Hz
    assert Pacer(10_000.0, 20.0).lookahead == 20
    assert Pacer(10.0, 20.0).lookahead == 2


def test_an_overrun_drops_the_backlog_and_simulated_time_slips() -> None:
    """Steps that take longer than their period: each burst is cut after max_lag_s of wall time, the
    backlog is dropped (an overrun) and the loop runs on without sleeping."""
    loop = FakeLoop(started(Pacer(time_scale=1.0, output_rate_hz=20.0)), step_cost_s=0.1)
    loop.run(until_wall_s=3.0)
    assert loop.pacer.overruns >= 2
    assert 0.0 in loop.sleeps
    assert loop.steps == pytest.approx([0.05 * k for k in range(len(loop.steps))])  # never a gap
    # Simulated time slipped: half the wall time (each 0.05 s period costs 0.1 s).
    assert loop.sim_s == pytest.approx(0.5 * loop.wall_s, abs=0.1)
    # After an overrun the schedule restarts from now: the next period is due one period later.
    pacer = started(Pacer(time_scale=1.0, output_rate_hz=20.0))
    assert pacer.sleep_s(sim_time_s=1.0, wall_s=2.0) == 0.0 and pacer.overruns == 1
    assert pacer.target_s(2.0) == 1.0
    assert pacer.sleep_s(sim_time_s=1.05, wall_s=2.0) == pytest.approx(0.05)


def test_duration_ends_the_run_after_its_last_sample() -> None:
    loop = FakeLoop(started(Pacer(time_scale=50.0, output_rate_hz=10.0, duration_s=2.5)))
    loop.run(until_wall_s=10.0)
    assert loop.steps[-1] == 2.5 and len(loop.steps) == 26
    assert loop.pacer.finished(loop.sim_s) and not Pacer(1.0, 10.0).finished(1e12)


def test_held_time_resumes_from_zero() -> None:
    """Simulated time held (for /clock subscribers) until wall time 5 s: nothing is due before, the first
    sample right then."""
    pacer = started(Pacer(time_scale=1.0, output_rate_hz=20.0))
    pacer.resume(5.0)
    assert pacer.step_due(0.0, 5.0, 5.0) and not pacer.step_due(0.05, 5.0, 5.0)
    assert pacer.sleep_s(0.05, 5.0) == pytest.approx(0.05) and pacer.overruns == 0


@pytest.mark.parametrize("bad", [{"time_scale": 0.0}, {"output_rate_hz": math.nan}])
def test_rates_are_checked(bad) -> None:
    with pytest.raises(InputError, match=next(iter(bad))):
        Pacer(**({"time_scale": 1.0, "output_rate_hz": 20.0} | bad))
