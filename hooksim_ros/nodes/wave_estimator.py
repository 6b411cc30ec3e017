"""The wave estimator: the sea state from the ship's own motions (the ship as a wave buoy) on
``sea_state/estimate``, instead of a wave radar (``hooksim_core.onboard.wave_estimation``).

Subscribes ``ship/pose`` (geometry_msgs/PoseStamped of the CG in the world frame: heave = position.z;
roll, pitch and yaw of the Z-Y-X decomposition of the orientation, REP-103) and ``lift/config``
(hooksim_msgs/LiftConfig, latched: the roll model is the coupled ship-and-load response of the current
lift; until the first one, the lift of ``lift_file``).  The pose and not ``ship/imu``: the estimator
compares the spectra of heave, roll and pitch at the CG with the transfer functions of exactly those
motions, which is what an MRU outputs as its attitude and heave (the IMU's rates and accelerations would
have to be integrated, with their drift, into the same thing).

Keeps the last ``window_s`` of pose samples (node time) and every ``period_s`` of node time (simulation
time with ``use_sim_time``; the first one period after the clock starts) runs ``estimate_sea_state`` on
them in a worker thread (one estimate costs about 0.3 s of CPU; the callbacks go on meanwhile, and an
estimate that falls due while the previous one still runs is skipped and counted).  Publishes:

- ``sea_state/estimate`` (hooksim_msgs/SeaState, stream QoS, ``frame_id``): ``source = "motions"``, the
  standard deviations and the quality, for an OK estimate and for a MISFIT one (numbers given, flagged:
  the advisor says UNKNOWN on it); stamped with the window's last sample;
- ``/diagnostics``: every second and after each estimate, the last estimate's quality and reason.  Levels:
  OK for an OK estimate; WARN for MISFIT and for what is expected now and then (``too_short``: the window
  is filling, at start-up or after a gap; ``too_calm``: calm water), also while no clock or pose has come;
  ERROR for a refusal that means the motion data are bad (``gaps``, ``stamps``, ``missing``,
  ``saturated``; also a period without a new pose) or the ship turned (``yaw_turn``).  A refusal publishes
  no sea state.

Parameters: docs/ros.md.
"""

from __future__ import annotations

import math
import sys
import threading
from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from hooksim_msgs.msg import LiftConfig as LiftConfigMsg
from hooksim_msgs.msg import SeaState
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter

from hooksim_core import case_study
from hooksim_core.model.dynamics import CoupledModel
from hooksim_core.onboard import wave_estimation as we
from hooksim_core.onboard.motion_records import MotionRecord
from hooksim_ros.common import (
    ERROR,
    LATCHED_QOS,
    OK,
    POSE_SUB_QOS,
    STREAM_QOS,
    WARN,
    WORLD_FRAME,
    ParameterSpec,
    accepted,
    declare_all,
    diagnostic_array,
    diagnostic_status,
    now_s,
    run_node,
    vessel_parameters,
)
from hooksim_ros.conversions import lift_config, pose_motion, sea_state_msg
from hooksim_ros.draining import DrainedGroup, drained_subscription, spin_draining, take_waiting

SOURCE = "motions"
FAILED = "failed"  # the quality of an estimate the estimator raised on (a fault: ERROR, never published)
POLL_PERIOD_S = 0.05  # wall clock: checks whether an estimate is due or done
# Diagnostic level of each quality (module docstring).
LEVELS = {
    we.OK: OK,
    we.MISFIT: WARN,
    we.TOO_SHORT: WARN,
    we.TOO_CALM: WARN,
    we.GAPS: ERROR,
    we.STAMPS: ERROR,
    we.MISSING: ERROR,
    we.SATURATED: ERROR,
    we.YAW_TURN: ERROR,
}


POSE_BATCH_WAIT_S = 0.02  # pause after a trickle of poses [s]: the next wake-up takes many


def parameter_table() -> tuple[ParameterSpec, ...]:
    """The wave estimator's parameters (docs/ros.md)."""
    spec = ParameterSpec
    return (
        *vessel_parameters(),
        spec(
            "window_s",
            1200.0,
            "span of ship/pose samples each estimate uses [s] (node time; the estimator needs at least "
            f"{we.EstimatorSettings().min_duration_s:g} s)",
            60.0,
            86400.0,
        ),
        spec("period_s", 60.0, "time between estimates [s] (node time)", 1.0, 86400.0),
        spec("frame_id", WORLD_FRAME, "ENU frame of the direction", read_only=True),
    )


class WaveEstimator(Node):
    """Sea-state estimates from the ship's heave, roll and pitch."""

    def __init__(self) -> None:
        super().__init__("wave_estimator")
        p = declare_all(self, parameter_table())
        self.window_s, self.period_s, self.frame_id = p["window_s"], p["period_s"], p["frame_id"]
        choices = {spec.name: p[spec.name] for spec in vessel_parameters()}
        self.vessel_data, self.base_lift = case_study.load_from_parameters(choices)
        self.response = self.vessel_data.linear_response()
        self.model: CoupledModel = self.vessel_data.model(self.base_lift)
        self.lift_text = f"{self.base_lift.name} (lift_file; no lift/config yet)"
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self.samples: deque[tuple[float, float, float, float, float]] = deque()  # pose_motion() tuples
        self.lock = threading.Lock()  # guards self.model (lift/config) against the worker's read
        self.worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="wave-estimate")
        self.running: Future[we.WaveEstimate] | None = None
        self.next_due_s: float | None = None
        self.estimated_up_to_s = -math.inf  # the newest pose stamp an estimate has used [s]
        self.last: we.WaveEstimate | None = None
        self.published = self.refused = self.skipped = 0

        self.publisher = self.create_publisher(SeaState, "sea_state/estimate", STREAM_QOS)
        self.diagnostics = self.create_publisher(DiagnosticArray, "/diagnostics", STREAM_QOS)
        # The poses are drained through a wait set of the node's own (hooksim_ros.draining): at 400x real
        # time they come by the hundred per wall second, more than rclpy's executor takes one at a time.
        self.drained = DrainedGroup()
        self.pose_subscription = drained_subscription(
            self, self.drained, PoseStamped, "ship/pose", POSE_SUB_QOS, raw=False
        )
        self.create_subscription(LiftConfigMsg, "lift/config", self._on_lift_config, LATCHED_QOS)
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(POLL_PERIOD_S, self._poll, clock=wall)
        self.create_timer(1.0, self._publish_diagnostics, clock=wall)
        self.get_logger().info(
            f"wave estimates from ship/pose: a {self.window_s:g} s window every {self.period_s:g} s"
        )

    def _on_set_parameters(self, parameters: list[Parameter]) -> SetParametersResult:
        for parameter in parameters:  # the ranges are checked by rclpy
            if parameter.name == "window_s":
                self.window_s = float(parameter.value)
            elif parameter.name == "period_s":
                self.period_s = float(parameter.value)
        return accepted()

    # --------------------------------------------------------------------------------------- inputs

    def spin(self) -> None:
        """Run until shutdown (what ``run_node`` runs): the poses drained, everything else every 0.1 s."""
        spin_draining(
            self, self.drained, self._drain, batch_wait_s=POSE_BATCH_WAIT_S, gather=POSE_SUB_QOS.depth // 4
        )

    def _drain(self) -> int:
        """Take every ship/pose waiting; returns how many."""
        taken = take_waiting(self.pose_subscription, raw=False)
        for msg, _ in taken:
            self._on_pose(msg)
        return len(taken)

    def _on_pose(self, msg: PoseStamped) -> None:
        sample = pose_motion(msg)
        t = sample[0]
        if self.samples and t < self.samples[-1][0] - self.window_s:
            self.samples.clear()  # the clock went back by more than a window: a new run
            self.estimated_up_to_s = -math.inf
        self.samples.append(sample)
        while self.samples and self.samples[0][0] <= t - self.window_s:
            self.samples.popleft()

    def _on_lift_config(self, msg: LiftConfigMsg) -> None:
        config = lift_config(msg)
        if not config.valid:
            self.get_logger().error(f"ignoring an invalid lift/config: {config.describe()}")
            return
        model = self.vessel_data.model(config.applied_to(self.base_lift))
        with self.lock:
            self.model = model
        self.lift_text = config.describe()
        self.get_logger().info(f"lift configuration: {self.lift_text}")

    # ------------------------------------------------------------------------------------ estimates

    def _poll(self) -> None:
        if self.running is not None and self.running.done():
            self._finish(self.running.result())
            self.running = None
        now = now_s(self)
        if now <= 0.0:  # use_sim_time and no /clock yet
            return
        if self.next_due_s is None:
            self.next_due_s = now + self.period_s
        if now < self.next_due_s:
            return
        # One estimate however many periods the clock passed (they would all see the same window).
        self.next_due_s += (math.floor((now - self.next_due_s) / self.period_s) + 1) * self.period_s
        if self.running is not None:
            self.skipped += 1
            return
        newest = self.samples[-1][0] if self.samples else -math.inf
        if newest <= self.estimated_up_to_s:  # a whole period without a pose: the MRU feed is down
            reason = "no ship/pose since the last estimate" if self.samples else "no ship/pose received"
            self._finish(we.WaveEstimate(we.MISSING, reason))
            return
        self.estimated_up_to_s = newest
        columns = np.array(self.samples, dtype=np.float64).T
        self.running = self.worker.submit(self._estimate, MotionRecord(*columns))

    def _estimate(self, record: MotionRecord) -> we.WaveEstimate:
        """Worker thread: never raises (the estimator does not for bad data; anything else is a fault to
        report, not to die of)."""
        with self.lock:
            model = self.model
        try:
            return we.estimate_sea_state(record, model, self.response)
        except Exception as exc:  # report it on /diagnostics, keep running
            return we.WaveEstimate(FAILED, f"the estimator failed: {exc}")

    def _finish(self, estimate: we.WaveEstimate) -> None:
        self.last = estimate
        if estimate.sea_state is None:
            self.refused += 1
            self.get_logger().warn(f"no sea-state estimate ({estimate.quality}): {estimate.reason}")
        else:
            sea = estimate.sea_state  # its standard deviations and quality with it
            self.publisher.publish(sea_state_msg(sea, sea.stamp_s, self.frame_id, SOURCE))
            self.published += 1
            log = self.get_logger().info if estimate.quality == we.OK else self.get_logger().warn
            log(f"sea state ({estimate.quality}): {estimate.reason}")
        self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        values: dict[str, Any] = {
            "published": self.published,
            "refused": self.refused,
            "skipped": self.skipped,
            "samples": len(self.samples),
            "window_s": self.window_s,
            "period_s": self.period_s,
            "lift": self.lift_text,
        }
        if self.samples:
            values["newest_sample_s"] = self.samples[-1][0]
            values["window_span_s"] = self.samples[-1][0] - self.samples[0][0]
        last = self.last
        if last is not None:
            values.update(quality=last.quality, reason=last.reason)
            if last.sea_state is not None:
                values.update(last_hs_m=last.sea_state.hs_m, last_tp_s=last.sea_state.tp_s)
            if math.isfinite(last.misfit):
                values["misfit"] = last.misfit
            level, message = LEVELS.get(last.quality, ERROR), f"{last.quality}: {last.reason}"
        elif self.next_due_s is None:
            level, message = WARN, "waiting for the clock (use_sim_time and no /clock yet?)"
        elif not self.samples:
            level, message = WARN, "no ship/pose received yet"
        else:
            level, message = OK, "collecting ship/pose samples for the first estimate"
        self.diagnostics.publish(diagnostic_array(self, [diagnostic_status(self, level, message, values)]))

    def close(self) -> None:
        """Let a running estimate end (run_node calls this before destroying the node)."""
        self.worker.shutdown(wait=True, cancel_futures=True)


def main(args: list[str] | None = None) -> int:
    return run_node(WaveEstimator, args)


if __name__ == "__main__":
    sys.exit(main())
