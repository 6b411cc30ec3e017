"""The capability advisor: GO / NO_GO / UNKNOWN for the current sea state, heading and lift.

Subscribes to ``sea_state/estimate`` (hooksim_msgs/SeaState), ``ship/pose`` (the ship's heading: the mean
yaw over the ``heading_window_s`` of pose stamps ending at the estimate's stamp,
:class:`hooksim_core.waves.headings.MeanHeading`) and
``lift/config`` (hooksim_msgs/LiftConfig, latched); publishes ``advice`` (hooksim_msgs/CapabilityAdvice,
latched: RELIABLE, TRANSIENT_LOCAL, depth 1) on every estimate and every ``publish_period_s`` (wall clock),
and ``/diagnostics``.  The decision is ``hooksim_core.onboard.advisor.advise``: an estimate flagged by its
source (``quality`` not ok) gives UNKNOWN; one with a standard deviation of Hs is judged by its upper bound
Hs + ``hs_sigma_factor`` x sigma.

Capability tables: ``table_file`` (default: the case study's table shipped in ``hooksim_core/data``, computed
with ``hooksim capability``, see ``hooksim_core/data/README.md``) is used for the lift configuration written
in it (any lift, if it names none).
When ``lift/config`` names a configuration without a table, or ``table_file`` is empty, a table is computed
in the background by ``table_function`` ("module:function", called as ``function(model, response)``, the
coupled model of the lift and the vessel's linear response as the vessel parameters choose them, with
``progress=callback(fraction)`` if it takes it, returning a CapabilityTable), in a child process
(``hooksim_ros.nodes.table_worker``: compiled kernels would hold the GIL); meanwhile, and when that function
does not exist, the advice is UNKNOWN and its reason says why.
"""

from __future__ import annotations

import importlib
import json
import math
import os
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from hooksim_msgs.msg import CapabilityAdvice, SeaState
from hooksim_msgs.msg import LiftConfig as LiftConfigMsg
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter

from hooksim_core import case_study
from hooksim_core.errors import HooksimError, InputError
from hooksim_core.io.capability_table import read_capability_table
from hooksim_core.model.description import LiftConfig
from hooksim_core.onboard.advisor import (
    GO,
    POSE_WAIT_S,
    STATUS_NAMES,
    UNKNOWN,
    Advice,
    AdvisorSettings,
    PendingEstimates,
    PreparedTable,
    advise,
    prepare_table,
)
from hooksim_core.waves.headings import MeanHeading
from hooksim_core.waves.sea_state import EarthSeaState
from hooksim_ros.common import (
    ERROR,
    LATCHED_QOS,
    OK,
    POSE_SUB_QOS,
    SENSOR_SUB_QOS,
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
    vessel_parameters,
)
from hooksim_ros.conversions import advice_msg, earth_sea_state, lift_config, pose_yaw

DEFAULT_TABLE_FUNCTION = "hooksim_core.analyses.studies:capability_table"


@dataclass
class TableJob:
    """A capability table for one lift configuration: loaded, being computed, or failed."""

    config: LiftConfig | None  # None: the table names no lift (used for any)
    source: str
    prepared: PreparedTable | None = None
    progress: float = 0.0
    problem: str = ""
    started_s: float = 0.0
    wall_s: float = math.nan


def resolve_function(spec: str) -> Callable[..., object]:
    """``"package.module:function"`` -> the function; raises HooksimError saying what is missing."""
    module_name, sep, attr = spec.partition(":")
    if not sep or not module_name or not attr:
        raise InputError(f"table_function {spec!r} must be 'module:function'")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise InputError(f"{spec} is not available ({exc})") from None
    function = getattr(module, attr, None)
    if not callable(function):
        raise InputError(f"{spec} is not available (module {module_name} has no function {attr!r})")
    return function


def parameter_table() -> tuple[ParameterSpec, ...]:
    """The advisor's parameters (docs/ros.md)."""
    spec = ParameterSpec
    return (
        spec(
            "table_file",
            str(case_study.capability_table_path()),
            "capability table (hooksim-capability/1); '' = compute one for the current lift at start-up "
            "(default: the case study's)",
            read_only=True,
        ),
        spec(
            "table_function",
            DEFAULT_TABLE_FUNCTION,
            "'module:function' that computes a table for a lift without one: f(model, response[, progress])",
            read_only=True,
        ),
        *vessel_parameters(),  # for computed tables
        spec("stale_after_s", 300.0, "estimates older than this are not used [s]", 1.0, 86400.0),
        spec("hysteresis_m", 0.1, "margin below alpha x limit to go back to GO [m]", 0.0, 5.0),
        spec("alpha_factor", 1.0, "DNV-ST-N001 alpha factor on the limiting Hs [-]", 0.01, 1.0),
        spec(
            "hs_sigma_factor",
            1.0,
            "Hs judged = Hs + this x the estimate's standard deviation of Hs (1: a one-sided 84 % bound) [-]",
            0.0,
            5.0,
        ),
        spec(
            "heading_window_s",
            60.0,
            "the ship heading is the mean yaw over this span of ship/pose stamps up to the estimate's stamp "
            "(0 = the pose at that time) [s]",
            0.0,
            3600.0,
            read_only=True,
        ),
        spec("heading_step_deg", 1.0, "grid of the best-heading search [deg]", 0.1, 45.0),
        spec("publish_period_s", 1.0, "advice heartbeat (wall clock) [s]", 0.05, 60.0, read_only=True),
        spec("frame_id", WORLD_FRAME, "ENU frame of the headings", read_only=True),
    )


class CapabilityAdvisor(Node):
    """Capability advice from a table, the latest sea-state estimate, the heading and the lift."""

    def __init__(self) -> None:
        super().__init__("capability_advisor")
        p = declare_all(self, parameter_table())
        table_file = p["table_file"]
        self.table_function = p["table_function"]
        self.vessel_choices = {spec.name: p[spec.name] for spec in vessel_parameters()}
        # Bad files or choices stop the node now, not a table computation later.
        self.base_lift = case_study.load_from_parameters(self.vessel_choices)[1]
        window, period = p["heading_window_s"], p["publish_period_s"]
        self.frame_id = p["frame_id"]
        self.settings = self._settings({})
        self.add_on_set_parameters_callback(self._on_set_parameters)

        self.lock = threading.Lock()  # guards self.jobs (background threads update them)
        self.jobs: list[TableJob] = []
        self.workers: list[subprocess.Popen] = []  # table computations (hooksim_ros.nodes.table_worker)
        self.current_config: LiftConfig | None = None  # from lift/config; None before the first
        self.estimate: EarthSeaState | None = None
        self.pending = PendingEstimates()  # estimates waiting for the poses of their heading window
        # poses are kept for as long as an estimate can be used
        self.heading = MeanHeading(window_s=window, keep_s=window + self.settings.stale_after_s)
        self.status = UNKNOWN
        self.last_advice: Advice | None = None
        self.published = 0
        self.last_compute_s = math.nan
        self.placeholder = False
        if table_file:
            table = read_capability_table(table_file)
            self.placeholder = bool(table.provenance.get("placeholder", False))
            self.jobs.append(
                TableJob(table.lift_config, table_file, prepared=prepare_table(table), progress=1.0)
            )
            if self.placeholder:
                self.get_logger().warn(f"capability table {table_file} is a hand-made PLACEHOLDER")
        else:
            self._start_job(self._base_config())

        self.publisher = self.create_publisher(CapabilityAdvice, "advice", LATCHED_QOS)
        self.diagnostics = self.create_publisher(DiagnosticArray, "/diagnostics", STREAM_QOS)
        self.create_subscription(SeaState, "sea_state/estimate", self._on_estimate, SENSOR_SUB_QOS)
        self.create_subscription(PoseStamped, "ship/pose", self._on_pose, POSE_SUB_QOS)
        self.create_subscription(LiftConfigMsg, "lift/config", self._on_lift_config, LATCHED_QOS)
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(period, self._publish_advice, clock=wall)
        self.create_timer(1.0, self._publish_diagnostics, clock=wall)
        self.create_timer(POSE_WAIT_S / 20.0, self._advise_ready_estimates, clock=wall)
        self._publish_advice()

    # ------------------------------------------------------------------------------------ parameters

    def _settings(self, changes: dict[str, Any]) -> AdvisorSettings:
        names = ("stale_after_s", "hysteresis_m", "alpha_factor", "heading_step_deg", "hs_sigma_factor")
        values = {n: float(changes[n] if n in changes else self.get_parameter(n).value) for n in names}
        return AdvisorSettings(**values)

    def _on_set_parameters(self, parameters: list[Parameter]) -> SetParametersResult:
        changes = {p.name: p.value for p in parameters}
        try:
            settings = self._settings(changes)
        except InputError as exc:
            return rejected(str(exc))
        self.settings = settings
        self.heading.keep_s = self.heading.window_s + settings.stale_after_s
        return accepted()

    # --------------------------------------------------------------------------------------- inputs

    def _on_estimate(self, msg: SeaState) -> None:
        self.pending.add(earth_sea_state(msg), time.monotonic())
        self._advise_ready_estimates()

    def _on_pose(self, msg: PoseStamped) -> None:
        self.heading.add(*pose_yaw(msg))
        if self.pending:
            self._advise_ready_estimates()

    def _advise_ready_estimates(self) -> None:
        for estimate in self.pending.ready(self.heading.newest_s, time.monotonic()):
            self.estimate = estimate
            self._publish_advice()

    def _on_lift_config(self, msg: LiftConfigMsg) -> None:
        config = lift_config(msg)
        if not config.valid:
            self.get_logger().error(f"ignoring an invalid lift/config: {config.describe()}")
            return
        changed = self.current_config is None or not config.same_as(self.current_config)
        self.current_config = config
        if changed:
            self.get_logger().info(f"lift configuration: {config.describe()}")
            if self._job_for(config) is None:
                self._start_job(config)
            self._publish_advice()

    # ---------------------------------------------------------------------------------------- tables

    def _job_for(self, config: LiftConfig | None) -> TableJob | None:
        """The table job for ``config`` (None: before any lift/config, the first job)."""
        with self.lock:
            if config is None:
                return self.jobs[0] if self.jobs else None
            for job in self.jobs:
                if job.config is None or job.config.same_as(config):
                    return job
        return None

    def _base_config(self) -> LiftConfig:
        return LiftConfig.of(self.base_lift)

    def _start_job(self, config: LiftConfig) -> None:
        job = TableJob(config, f"computed by {self.table_function}", started_s=time.monotonic())
        with self.lock:
            self.jobs.append(job)
        try:
            resolve_function(self.table_function)  # fail at once when it does not exist
        except HooksimError as exc:
            job.problem = (
                f"no capability table for this lift ({config.describe()}) and none can be "
                f"computed: {exc}; give one with table_file"
            )
            self.get_logger().error(job.problem)
            return
        self.get_logger().info(f"computing a capability table for {config.describe()} in the background")
        threading.Thread(
            target=self._compute, args=(job, config), name="capability-table", daemon=True
        ).start()

    def _compute(self, job: TableJob, config: LiftConfig) -> None:
        """Background thread: run ``hooksim_ros.nodes.table_worker`` for ``config`` as a child process and
        follow its progress; never raises."""
        out = os.path.join(tempfile.mkdtemp(prefix="hooksim-advisor-"), "table.json")
        command = [
            sys.executable,
            "-m",
            "hooksim_ros.nodes.table_worker",
            self.table_function,
            json.dumps(self.vessel_choices),
            json.dumps(config.to_dict()),
            out,
        ]
        last_error = ""
        try:
            process = subprocess.Popen(
                command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, text=True
            )
            with self.lock:
                self.workers.append(process)
            assert process.stdout is not None
            for line in process.stdout:
                word, _, rest = line.strip().partition(" ")
                if word == "progress":
                    job.progress = float(rest)
                elif word == "error":
                    last_error = rest
            code = process.wait()
            if code != 0:
                raise InputError(last_error or f"the table worker exited with code {code}")
            prepared = prepare_table(read_capability_table(out))
            with self.lock:
                job.prepared, job.progress = prepared, 1.0
                job.wall_s = time.monotonic() - job.started_s
        except Exception as exc:  # report any failure of the computation in the advice, keep running
            job.problem = f"computing the capability table failed: {exc}"
        if job.problem:
            self.get_logger().error(job.problem)
        else:
            self.get_logger().info(f"capability table computed in {job.wall_s:.1f} s")

    def close(self) -> None:
        """Stop table computations still running (run_node calls this before destroying the node)."""
        with self.lock:
            workers = list(self.workers)
        for process in workers:
            if process.poll() is None:
                process.terminate()
                try:
                    process.wait(timeout=5.0)
                except subprocess.TimeoutExpired:
                    process.kill()

    # ---------------------------------------------------------------------------------------- advice

    def _table(self) -> tuple[PreparedTable | None, str]:
        job = self._job_for(self.current_config)
        if job is None:
            return None, "no capability table"
        if job.prepared is not None:
            return job.prepared, ""
        if job.problem:
            return None, job.problem
        lift = job.config.describe() if job.config is not None else "any lift"  # computed jobs have one
        return (
            None,
            f"computing the capability table for this lift ({lift}) in the background: {job.progress:.0%}",
        )

    def _publish_advice(self) -> None:
        start = time.perf_counter()
        prepared, problem = self._table()
        clock = self.get_clock()
        if getattr(clock, "ros_time_is_active", False) and clock.now().nanoseconds == 0:
            # use_sim_time before the first /clock: every stamp would look like the future
            estimate = self.estimate
            advice = Advice(
                UNKNOWN,
                "not GO: waiting for /clock (use_sim_time is true)",
                hs_m=estimate.hs_m if estimate is not None else math.nan,
                tp_s=estimate.tp_s if estimate is not None else math.nan,
            )
        else:
            advice = advise(
                prepared,
                self.estimate,
                self.heading.yaw_rad(self.estimate.stamp_s) if self.estimate is not None else None,
                now_s(self),
                self.settings,
                self.status,
                table_problem=problem,
            )
        if advice.status != self.status:
            text = f"{STATUS_NAMES[self.status]} -> {advice.status_name}: {advice.reason}"
            # rclpy: one call site, one severity.
            if advice.status == GO:
                self.get_logger().info(text)
            else:
                self.get_logger().warn(text)
        self.status = advice.status
        self.last_advice = advice
        self.publisher.publish(advice_msg(advice, self.get_clock().now().to_msg(), self.frame_id))
        self.published += 1
        self.last_compute_s = time.perf_counter() - start

    def _publish_diagnostics(self) -> None:
        prepared, problem = self._table()
        job = self._job_for(self.current_config)
        values = {
            "status": STATUS_NAMES[self.status],
            "advice_published": self.published,
            "advice_compute_ms": self.last_compute_s * 1e3,
            "table": job.source if job else "",
            "table_progress": job.progress if job else 0.0,
            "alpha_factor": self.settings.alpha_factor,
            "hysteresis_m": self.settings.hysteresis_m,
            "hs_sigma_factor": self.settings.hs_sigma_factor,
            "lift_config": self.current_config.describe() if self.current_config else "(none yet)",
        }
        if self.last_advice is not None:
            values["reason"] = self.last_advice.reason
        if prepared is None:
            level = WARN if job is not None and not job.problem else ERROR
            message = problem
        elif self.placeholder and prepared is self.jobs[0].prepared:
            level, message = WARN, "using a hand-made PLACEHOLDER capability table: not for real lifts"
        else:
            level, message = OK, f"advice {STATUS_NAMES[self.status]}"
        self.diagnostics.publish(diagnostic_array(self, [diagnostic_status(self, level, message, values)]))


def main(args: list[str] | None = None) -> int:
    return run_node(CapabilityAdvisor, args)


if __name__ == "__main__":
    sys.exit(main())
