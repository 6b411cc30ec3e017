"""The sea-state source: publishes ``sea_state/estimate`` like a wave radar would.

From a scenario (``source:=scenario``; the built-in two-hour build-up or a CSV file, see
``hooksim_core.onboard.sea_state_source``) or from the simulator's ``sea_state/true``
(``source:=simulator``), with configurable noise, bias, latency and dropouts
(``hooksim_core.onboard.sea_state_source.RadarModel``).

One estimate every ``period_s`` of node time (simulation time with ``use_sim_time:=true``), the first as
soon as the clock runs.  The estimate's stamp is the time of the measurement; with latency it is published
``latency_s`` later.  Parameters and topics: docs/ros.md.
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from hooksim_msgs.msg import SeaState
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter

from hooksim_core.errors import InputError
from hooksim_core.onboard.sea_state_source import DelayLine, RadarModel, load_scenario
from hooksim_core.waves.sea_state import EarthSeaState
from hooksim_ros.common import (
    ERROR,
    LATCHED_QOS,
    OK,
    STREAM_QOS,
    WARN,
    WORLD_FRAME,
    ParameterSpec,
    accepted,
    declare_all,
    diagnostic_array,
    diagnostic_status,
    now_s,
    rejected,
    run_node,
)
from hooksim_ros.conversions import earth_sea_state, sea_state_msg

POLL_PERIOD_S = 0.02  # wall clock: checks whether an estimate is due (cheap; works at any time_scale)
MAX_CATCH_UP = 10  # periods measured after the clock jumped over several; older ones are skipped
RADAR_PARAMETERS = {
    # parameter name -> (RadarModel field, factor to the field's unit)
    "hs_noise_fraction": ("hs_noise_fraction", 1.0),
    "tp_noise_s": ("tp_noise_s", 1.0),
    "direction_noise_deg": ("direction_noise_rad", math.pi / 180.0),
    "hs_bias_m": ("hs_bias_m", 1.0),
    "tp_bias_s": ("tp_bias_s", 1.0),
    "direction_bias_deg": ("direction_bias_rad", math.pi / 180.0),
    "dropout_probability": ("dropout_probability", 1.0),
}

PARAMETERS = (
    ParameterSpec(
        "source",
        "scenario",
        "'scenario' (the scenario parameter) or 'simulator' (sea_state/true)",
        read_only=True,
        constraints="'scenario' or 'simulator'",
    ),
    ParameterSpec(
        "scenario", "demo", "'demo' (built in: two hours, weather building up) or a CSV file", read_only=True
    ),
    ParameterSpec("scenario_start_s", 0.0, "scenario time at start-up [s]", 0.0, 1e7, read_only=True),
    ParameterSpec("period_s", 60.0, "time between estimates [s] (node time)", 0.1, 3600.0),
    ParameterSpec("latency_s", 0.0, "delay from measurement to publication [s]", 0.0, 3600.0),
    ParameterSpec("hs_noise_fraction", 0.0, "standard deviation of the Hs error / Hs [-]", 0.0, 1.0),
    ParameterSpec("tp_noise_s", 0.0, "standard deviation of the Tp error [s]", 0.0, 5.0),
    ParameterSpec("direction_noise_deg", 0.0, "standard deviation of the direction error [deg]", 0.0, 90.0),
    ParameterSpec("hs_bias_m", 0.0, "Hs bias [m]", -5.0, 5.0),
    ParameterSpec("tp_bias_s", 0.0, "Tp bias [s]", -5.0, 5.0),
    ParameterSpec("direction_bias_deg", 0.0, "direction bias [deg]", -180.0, 180.0),
    ParameterSpec("dropout_probability", 0.0, "probability that an estimate is lost [-]", 0.0, 1.0),
    ParameterSpec("seed", 0, "seed of the measurement errors", 0, 2**31 - 1, read_only=True),
    ParameterSpec("frame_id", WORLD_FRAME, "ENU frame of the direction", read_only=True),
)


class SeaStateSource(Node):
    """Wave-radar-like sea-state estimates from a scenario or from the true sea state."""

    def __init__(self) -> None:
        super().__init__("sea_state_source")
        p = declare_all(self, PARAMETERS)
        self.source = p["source"]
        if self.source not in ("scenario", "simulator"):
            raise InputError(f"parameter source must be 'scenario' or 'simulator', got {self.source!r}")
        scenario_name = p["scenario"]
        self.scenario_start_s = p["scenario_start_s"]
        self.period_s = p["period_s"]
        latency = p["latency_s"]
        seed = p["seed"]
        self.frame_id = p["frame_id"]

        self.scenario = load_scenario(scenario_name) if self.source == "scenario" else None
        self.radar = self._radar_model({})
        self.delay: DelayLine[EarthSeaState] = DelayLine(latency)
        self.rng = np.random.default_rng(seed)
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self.publisher = self.create_publisher(SeaState, "sea_state/estimate", STREAM_QOS)
        self.diagnostics = self.create_publisher(DiagnosticArray, "/diagnostics", STREAM_QOS)
        self.true_value: EarthSeaState | None = None
        if self.source == "simulator":
            self.create_subscription(SeaState, "sea_state/true", self._on_true, LATCHED_QOS)
        self.started_at_s: float | None = None  # node time of the scenario start
        self.next_due_s: float | None = None
        self.published = self.dropouts = 0
        self.last: EarthSeaState | None = None
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(POLL_PERIOD_S, self._poll, clock=wall)
        self.create_timer(1.0, self._publish_diagnostics, clock=wall)
        where = f"scenario {self.scenario.name!r}" if self.scenario else "sea_state/true"
        self.get_logger().info(f"sea-state estimates from {where} every {self.period_s:g} s")

    # ------------------------------------------------------------------------------------ parameters

    def _radar_model(self, changes: dict[str, Any]) -> RadarModel:
        fields = {}
        for name, (field, factor) in RADAR_PARAMETERS.items():
            value = changes[name] if name in changes else self.get_parameter(name).value
            fields[field] = float(value) * factor
        return RadarModel(**fields)

    def _on_set_parameters(self, parameters: list[Parameter]) -> SetParametersResult:
        changes = {p.name: p.value for p in parameters}
        try:
            radar = self._radar_model(changes)
            delay: DelayLine[EarthSeaState] | None = None
            if "latency_s" in changes:
                delay = DelayLine(changes["latency_s"])
        except InputError as exc:
            return rejected(str(exc))
        self.radar = radar
        if delay is not None:
            for item in self.delay.pop_due(math.inf):  # keep what is in flight
                delay.push(*item)
            self.delay = delay
        if "period_s" in changes:
            self.period_s = float(changes["period_s"])
        return accepted()

    # --------------------------------------------------------------------------------------- inputs

    def _on_true(self, msg: SeaState) -> None:
        self.true_value = earth_sea_state(msg)

    # ------------------------------------------------------------------------------------ estimates

    def _poll(self) -> None:
        now = now_s(self)
        if now <= 0.0:  # use_sim_time and no /clock yet
            return
        if self.started_at_s is None or self.next_due_s is None:  # both None until the first poll
            self.started_at_s = self.next_due_s = now
        if now >= self.next_due_s:
            # Every period the clock has passed is measured at its own time, also when the clock jumped over
            # several (a coarse /clock, a busy machine); after a jump of more than MAX_CATCH_UP periods the
            # older ones are skipped and the next is due one period after now.
            periods = math.floor((now - self.next_due_s) / self.period_s) + 1
            if periods > MAX_CATCH_UP:
                self.next_due_s += (periods - MAX_CATCH_UP) * self.period_s
            while now >= self.next_due_s:
                due = self.next_due_s
                self.next_due_s += self.period_s
                self._measure(due, due - self.started_at_s + self.scenario_start_s)
        for stamp, value in self.delay.pop_due(now):
            self.publisher.publish(sea_state_msg(value, stamp, self.frame_id, self._source_name()))
            self.published += 1

    def _source_name(self) -> str:
        return f"wave_radar({'scenario ' + self.scenario.name if self.scenario else 'sea_state/true'})"

    def _measure(self, now: float, scenario_time_s: float) -> None:
        if self.scenario is not None:
            true = self.scenario.at(scenario_time_s)
        elif self.true_value is not None:
            true = self.true_value
        else:  # nothing on sea_state/true yet: the diagnostics say so
            return
        value = self.radar.measure(true, self.rng)
        if value is None:
            self.dropouts += 1
            return
        self.last = value
        self.delay.push(now, value)

    def _publish_diagnostics(self) -> None:
        values = {
            "source": self.source,
            "published": self.published,
            "dropouts": self.dropouts,
            "in_flight": len(self.delay),
            "period_s": self.period_s,
            "latency_s": self.delay.latency_s,
        }
        if self.last is not None:
            values.update(last_hs_m=self.last.hs_m, last_tp_s=self.last.tp_s)
        if self.scenario is not None and self.started_at_s is not None:
            values["scenario_time_s"] = now_s(self) - self.started_at_s + self.scenario_start_s
        if self.started_at_s is None:
            level, message = WARN, "waiting for the clock (use_sim_time and no /clock yet?)"
        elif self.source == "simulator" and self.true_value is None:
            level, message = ERROR, "no sea_state/true received yet: no estimates"
        else:
            level, message = OK, f"{self.published} estimates published"
        self.diagnostics.publish(diagnostic_array(self, [diagnostic_status(self, level, message, values)]))


def main(args: list[str] | None = None) -> int:
    return run_node(SeaStateSource, args)


if __name__ == "__main__":
    sys.exit(main())
