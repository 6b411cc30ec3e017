"""The simulator: the ship with its hanging load in irregular waves, live, as ROS 2 topics.

One realisation of ``hooksim_core.onboard.live.LiveSimulation`` (streaming synthesis + the compiled
integrator, one output period per chunk) advanced against the wall clock at ``time_scale`` (1 = real time; any
other value also publishes ``/clock`` for nodes with ``use_sim_time:=true``).  Runs endlessly (``duration_s``
0) or until ``duration_s`` of simulated time, then exits.

Publishes (REP-103 axes, REP-105 frame names; QoS and rates in the README's topic table):

- ``ship/pose`` geometry_msgs/PoseStamped, frame ``world`` (ENU): the CG and the attitude;
- ``ship/twist`` geometry_msgs/TwistStamped, frame ``base_link``: CG velocity and angular velocity;
- ``ship/imu`` sensor_msgs/Imu, frame ``base_link``: a motion reference unit at the CG;
- ``load/state`` hooksim_msgs/LoadState; ``load/position`` geometry_msgs/PointStamped (frame ``world``);
- ``crane/moment`` geometry_msgs/WrenchStamped, frame ``crane_foundation`` (parallel to base_link, origin
  at the foundation point): force = rope force on the crane tip, torque = foundation moment (x, y bending,
  z torsion);
- ``sea_state/true`` hooksim_msgs/SeaState and ``lift/config`` hooksim_msgs/LiftConfig, latched, on change;
- ``/tf`` tf2_msgs/TFMessage: world -> base_link (the pose) and crane_tip -> load, with every sample;
  ``/tf_static``: base_link -> crane_foundation and -> crane_tip, latched, at start and on a lift change;
- ``/clock`` (time_scale != 1) and ``/diagnostics`` (1 Hz wall: real-time factor, overruns, divergences).

Sea state, heading and lift may change at run time (``ros2 param set`` or any parameter client): values are
checked (ranges, steepness, crane tip above the keel) and a bad one is refused with the reason; a sea-state
or heading change blends in over ``blend_time_s``.  A numerical divergence is reported (log, diagnostics)
and the simulation re-initialises at the static equilibrium and runs on.
"""

from __future__ import annotations

import math
import sys
import threading
import time
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, PoseStamped, TwistStamped, WrenchStamped
from hooksim_msgs.msg import LiftConfig as LiftConfigMsg
from hooksim_msgs.msg import LoadState, SeaState
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from rclpy.task import Future
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import Imu
from tf2_msgs.msg import TFMessage

from hooksim_core.case_study import load_from_parameters
from hooksim_core.errors import HooksimError, InputError
from hooksim_core.io.toml import check_lift_fits_vessel
from hooksim_core.model.description import Lift, LiftConfig
from hooksim_core.onboard.live import LiveSimulation, Sample, load_world, ship_kinematics
from hooksim_core.onboard.pacing import Pacer
from hooksim_core.onboard.sea_state_source import Scenario, load_scenario
from hooksim_core.waves.headings import wrap_pi
from hooksim_core.waves.sea_state import (
    LONG_CRESTED_SPREADING_EXPONENT,
    ONBOARD_GAMMA,
    ONBOARD_SPREADING_EXPONENT,
    EarthSeaState,
)
from hooksim_ros.common import (
    ERROR,
    FRAME_PARAMETERS,
    LATCHED_QOS,
    OK,
    STREAM_QOS,
    WARN,
    ParameterSpec,
    accepted,
    declare_all,
    diagnostic_array,
    diagnostic_status,
    finite,
    rejected,
    run_node,
    s_to_stamp,
    vessel_parameters,
)
from hooksim_ros.conversions import (
    dynamic_transforms,
    fill_dynamic_transforms,
    fill_imu,
    fill_load_state,
    fill_point,
    fill_pose,
    fill_twist,
    fill_wrench,
    lift_config_msg,
    sea_state_msg,
    static_transforms,
)

SEA_PARAMETERS = ("hs_m", "tp_s", "wave_direction_from_deg", "spreading_exponent", "jonswap_gamma")
LIFT_PARAMETERS = ("crane_tip_ship_m", "rope_length_m", "load_mass_kg")
WAIT_POLL_S = 0.1  # while holding simulated time for /clock subscribers: how often to look [s, wall]
DIVERGENCE_LOG_PERIOD_S = 1.0  # divergences are logged at most this often [s, wall]

# Declared first: the lift's parameters default to the lift file's values.
FILE_PARAMETERS = vessel_parameters()


def parameter_table(lift: Lift) -> tuple[ParameterSpec, ...]:
    """The simulator's parameters after ``FILE_PARAMETERS`` (docs/ros.md), the lift's from ``lift``."""
    spec = ParameterSpec
    return (
        spec(
            "crane_tip_ship_m",
            [float(v) for v in lift.crane_tip_ship_m],
            "crane tip [x, y, z] in base_link from the CG [m]",
            constraints="3 finite values; z above the keel",
        ),
        spec("rope_length_m", float(lift.rope_length_m), "rope length tip to load [m]", 1.0, 200.0),
        spec("load_mass_kg", float(lift.load_mass_kg), "load mass [kg]", 0.0, 5.0e6),
        spec("hs_m", 2.0, "significant wave height [m] (0 = calm)", 0.0, 20.0),
        spec("tp_s", 9.0, "peak period [s]", 1.0, 30.0),
        spec("wave_direction_from_deg", -75.0, "mean direction waves come FROM, ENU [deg]", -360.0, 360.0),
        spec(
            "spreading_exponent",
            ONBOARD_SPREADING_EXPONENT,
            "cos-2s spreading s [-] (0 or 1000 = long-crested)",
            0.0,
            LONG_CRESTED_SPREADING_EXPONENT,
        ),
        spec("jonswap_gamma", ONBOARD_GAMMA, "JONSWAP peak enhancement [-]", 1.0, 10.0),
        spec(
            "sea_state_scenario",
            "",
            "'' = the sea-state parameters; 'demo' or a scenario CSV = follow that scenario",
            read_only=True,
        ),
        spec(
            "scenario_update_s",
            300.0,
            "re-sample the followed scenario every [s]",
            10.0,
            86400.0,
            read_only=True,
        ),
        spec("ship_yaw_deg", 0.0, "mean heading, ENU yaw (0 = East, 90 = North) [deg]", -360.0, 360.0),
        spec("blend_time_s", 60.0, "fade time of a sea-state or heading change [s]", 0.0, 3600.0),
        spec("seed", 0, "seaway seed", 0, 2**31 - 1, read_only=True),
        spec("output_rate_hz", 20.0, "output rate [Hz of simulated time]", 1.0, 100.0, read_only=True),
        spec("time_scale", 1.0, "simulated s per wall s (1 = real time)", 0.01, 10000.0, read_only=True),
        spec("duration_s", 0.0, "simulated time, then exit [s] (0 = endless)", 0.0, 1e9, read_only=True),
        spec(
            "clock_start_s",
            0.0,
            "stamp of simulated time 0 [s since 1970] (0 = the wall clock at start-up)",
            0.0,
            1e10,
            read_only=True,
        ),
        spec(
            "wait_for_clock_subscribers",
            0,
            "hold simulated time at 0 until this many /clock subscribers (use_sim_time nodes) are there",
            0,
            100,
            read_only=True,
        ),
        spec("n_components", 300, "wave components per realisation", 10, 5000, read_only=True),
        spec(
            "swing_limit_deg",
            75.0,
            "load swing beyond which the integration counts as diverged (model validity) [deg]",
            0.001,
            89.0,
            read_only=True,
        ),
        *FRAME_PARAMETERS,
    )


class Simulator(Node):
    """Live ship-and-load simulation publishing REP-103 ship, load and crane topics."""

    def __init__(self) -> None:
        super().__init__("simulator")
        data, self.base_lift = load_from_parameters(declare_all(self, FILE_PARAMETERS))
        self.vessel = data.vessel
        p = declare_all(self, parameter_table(self.base_lift))
        self.scenario_update_s = p["scenario_update_s"]
        self.wait_for_clock_subscribers = p["wait_for_clock_subscribers"]
        self.world_frame, self.ship_frame = p["world_frame"], p["ship_frame"]
        self.crane_frame, self.tip_frame, self.load_frame = p["crane_frame"], p["tip_frame"], p["load_frame"]
        self.pacer = Pacer(p["time_scale"], p["output_rate_hz"], p["duration_s"])

        self.scenario = load_scenario(p["sea_state_scenario"]) if p["sea_state_scenario"] else None
        self.live = LiveSimulation(
            vessel=self.vessel,
            lift=self._lift({}),
            sea=self._sea({}),
            ship_yaw_rad=math.radians(p["ship_yaw_deg"]),
            response=data.linear_response(),
            seed=p["seed"],
            output_period_s=self.pacer.output_period_s,
            blend_time_s=p["blend_time_s"],
            n_components=p["n_components"],
            swing_limit_rad=math.radians(p["swing_limit_deg"]),
            lookahead=self.pacer.lookahead,
            model_kwargs=data.lever_kwargs(),
        )
        self.next_scenario_s = math.inf
        if self.scenario is not None:
            self.live.blend_time_s, blend = 0.0, self.live.blend_time_s
            self._follow_scenario(self.scenario)
            self.live.blend_time_s = blend
        self.lock = threading.Lock()  # the loop thread and the parameter callbacks share self.live
        self.add_on_set_parameters_callback(self._on_set_parameters)

        # Streams without rclpy's default QoS-event handlers: each one is a waitable that the executor
        # adds to its wait set at every wake-up (about a third of the CPU at 20 Hz real time); a
        # subscriber asking for an incompatible QoS is told so on its own side.
        quiet = PublisherEventCallbacks(use_default_callbacks=False)

        def stream(kind: type, topic: str) -> Publisher:
            return self.create_publisher(kind, topic, STREAM_QOS, event_callbacks=quiet)

        self.pub_pose = stream(PoseStamped, "ship/pose")
        self.pub_twist = stream(TwistStamped, "ship/twist")
        self.pub_imu = stream(Imu, "ship/imu")
        self.pub_load = stream(LoadState, "load/state")
        self.pub_point = stream(PointStamped, "load/position")
        self.pub_wrench = stream(WrenchStamped, "crane/moment")
        self.pub_sea = self.create_publisher(SeaState, "sea_state/true", LATCHED_QOS)
        self.pub_lift = self.create_publisher(LiftConfigMsg, "lift/config", LATCHED_QOS)
        self.pub_tf = stream(TFMessage, "/tf")
        self.pub_tf_static = self.create_publisher(TFMessage, "/tf_static", LATCHED_QOS)
        self.pub_diag = stream(DiagnosticArray, "/diagnostics")
        self.pub_clock = stream(ClockMsg, "/clock") if self.pacer.time_scale != 1.0 else None
        self._messages()

        # Stamps (and /clock) = epoch + simulated time.
        self.pacer.start(p["clock_start_s"] if p["clock_start_s"] > 0 else time.time(), time.monotonic())
        self.waiting = self.wait_for_clock_subscribers > 0
        self.last_divergence = ""
        self.divergence_logged_s = -math.inf  # time.monotonic() of the last divergence logged
        self.published = 0
        self.finished = Future()  # completed when the loop ends (duration_s reached, or a failure)
        self.loop_error: Exception | None = None
        self._diag_prev = (time.monotonic(), 0.0, time.process_time())
        self.rtf = self.cpu_fraction = math.nan
        self._publish_sea_state()
        self._publish_lift_config()
        self._publish_static_transforms()
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0, self._publish_diagnostics, clock=wall)
        self.stop_event = threading.Event()
        self.done_guard = self.create_guard_condition(self._on_done)
        self.loop = threading.Thread(target=self._run, name="simulation", daemon=True)
        self.loop.start()
        pacer = self.pacer
        self.get_logger().info(data.describe())
        self.get_logger().info(
            f"{self.vessel.name}: {pacer.output_rate_hz:g} Hz outputs at time_scale {pacer.time_scale:g}"
            + (f", following scenario {self.scenario.name!r}" if self.scenario else "")
            + (f", for {pacer.duration_s:g} s" if pacer.duration_s else ", endless")
        )

    # ------------------------------------------------------------------------------------ parameters

    def _value(self, name: str, changes: dict[str, Any]) -> Any:
        return changes[name] if name in changes else self.get_parameter(name).value

    def _sea(self, changes: dict[str, Any]) -> EarthSeaState:
        return EarthSeaState(
            hs_m=float(self._value("hs_m", changes)),
            tp_s=float(self._value("tp_s", changes)),
            direction_from_rad=wrap_pi(math.radians(self._value("wave_direction_from_deg", changes))),
            spreading_exponent=float(self._value("spreading_exponent", changes)),
            gamma=float(self._value("jonswap_gamma", changes)),
        )

    def _lift(self, changes: dict[str, Any]) -> Lift:
        tip = list(self._value("crane_tip_ship_m", changes))
        if len(tip) != 3 or not all(finite(v) for v in tip):
            raise InputError(f"crane_tip_ship_m must be 3 finite numbers [m], got {tip}")
        config = LiftConfig(
            (float(tip[0]), float(tip[1]), float(tip[2])),
            float(self._value("rope_length_m", changes)),
            float(self._value("load_mass_kg", changes)),
        )
        lift = config.applied_to(self.base_lift)
        if not lift.rope_length_m > 0:
            raise InputError(f"rope_length_m must be > 0 m, got {lift.rope_length_m}")
        check_lift_fits_vessel(lift, self.vessel, "parameters", None)
        return lift

    def _on_set_parameters(self, parameters: list[Parameter]) -> SetParametersResult:
        with self.lock:
            return self._set_parameters(parameters)

    def _set_parameters(self, parameters: list[Parameter]) -> SetParametersResult:
        changes = {p.name: p.value for p in parameters}
        try:
            lift = self._lift(changes) if any(n in changes for n in LIFT_PARAMETERS) else None
            sea_change = any(n in changes for n in SEA_PARAMETERS)
            if sea_change and self.scenario is not None:
                raise InputError(
                    f"the sea state follows the scenario {self.scenario.name!r} (sea_state_scenario)"
                )
            yaw = math.radians(changes["ship_yaw_deg"]) if "ship_yaw_deg" in changes else None
            if "blend_time_s" in changes:
                self.live.blend_time_s = float(changes["blend_time_s"])
            if sea_change or yaw is not None:
                self.live.set_sea(self._sea(changes) if sea_change else self.live.sea, yaw)  # validates
        except (HooksimError, ValueError) as exc:
            return rejected(str(exc))
        if lift is not None:
            self.live.set_lift(lift)
            self._publish_lift_config()
            self._publish_static_transforms()
            self.get_logger().info(
                f"lift: tip {lift.crane_tip_ship_m.tolist()} m, rope {lift.rope_length_m:g} m, "
                f"load {lift.load_mass_kg:g} kg"
            )
        if sea_change:
            self._publish_sea_state()
            self.get_logger().info(
                f"sea state {self.live.sea}: blending in over {self.live.blend_time_s:g} s"
            )
        return accepted()

    def _follow_scenario(self, scenario: Scenario) -> None:
        try:
            self.live.set_sea(scenario.at(self.live.time_s))
        except HooksimError as exc:
            self.get_logger().error(f"scenario at t = {self.live.time_s:.0f} s: {exc}; keeping the sea state")
        self.next_scenario_s = self.live.time_s + self.scenario_update_s

    # --------------------------------------------------------------------------------------- messages

    def _messages(self) -> None:
        """Message objects, filled and published again for every sample (publishing serialises at once)."""
        self.m_pose, self.m_twist, self.m_imu = PoseStamped(), TwistStamped(), Imu()
        self.m_load, self.m_point, self.m_wrench = LoadState(), PointStamped(), WrenchStamped()
        self.m_pose.header.frame_id = self.m_point.header.frame_id = self.world_frame
        self.m_load.header.frame_id = self.world_frame
        self.m_twist.header.frame_id = self.m_imu.header.frame_id = self.ship_frame
        self.m_wrench.header.frame_id = self.crane_frame
        # A simulated MRU: no covariance known (all zeros, sensor_msgs/Imu).
        self.m_tf = dynamic_transforms(self.world_frame, self.ship_frame, self.tip_frame, self.load_frame)
        self.m_clock = ClockMsg()

    def _publish_sample(self, sample: Sample) -> None:
        """Fill and publish the streams of one sample; a stream nobody subscribes to is skipped (streams
        are volatile: nobody would ever get those messages)."""
        stamp = s_to_stamp(self.pacer.stamp_s(sample.time_s))
        outputs = sample.outputs.tolist()
        want_pose = self.pub_pose.get_subscription_count() > 0
        want_twist = self.pub_twist.get_subscription_count() > 0
        want_imu = self.pub_imu.get_subscription_count() > 0
        want_tf = self.pub_tf.get_subscription_count() > 0
        if want_pose or want_twist or want_imu or want_tf:
            kinematics = ship_kinematics(sample)
            if want_pose:
                fill_pose(self.m_pose, stamp, kinematics)
                self.pub_pose.publish(self.m_pose)
            if want_twist:
                fill_twist(self.m_twist, stamp, kinematics)
                self.pub_twist.publish(self.m_twist)
            if want_imu:
                fill_imu(self.m_imu, stamp, kinematics)
                self.pub_imu.publish(self.m_imu)

        want_load = self.pub_load.get_subscription_count() > 0
        want_point = self.pub_point.get_subscription_count() > 0
        if want_load or want_point or want_tf:
            position, velocity = load_world(sample)
            if want_load:
                fill_load_state(self.m_load, stamp, outputs, position, velocity)
                self.pub_load.publish(self.m_load)
            if want_point:
                fill_point(self.m_point, stamp, position)
                self.pub_point.publish(self.m_point)
            if want_tf:
                fill_dynamic_transforms(self.m_tf, stamp, kinematics, outputs, position, self.tip_ship_m)
                self.pub_tf.publish(self.m_tf)

        if self.pub_wrench.get_subscription_count() > 0:
            fill_wrench(self.m_wrench, stamp, outputs)
            self.pub_wrench.publish(self.m_wrench)
        self.published += 1

    def _publish_sea_state(self) -> None:
        stamp_s = self.pacer.stamp_s(self.live.time_s)
        self.pub_sea.publish(sea_state_msg(self.live.sea, stamp_s, self.world_frame, "simulator"))

    def _publish_lift_config(self) -> None:
        config = LiftConfig.of(self.live.lift)
        self.pub_lift.publish(lift_config_msg(config, self.pacer.stamp_s(self.live.time_s), self.ship_frame))

    def _publish_static_transforms(self) -> None:
        lift = self.live.lift
        self.tip_ship_m = tuple(lift.crane_tip_ship_m.tolist())  # for /tf (floats: it runs every sample)
        stamp = s_to_stamp(self.pacer.stamp_s(self.live.time_s))
        frames = (self.ship_frame, self.crane_frame, self.tip_frame)
        self.pub_tf_static.publish(static_transforms(stamp, lift, *frames))

    # -------------------------------------------------------------------------------------- stepping

    def _run(self) -> None:
        """The simulation loop (its own thread): step and publish each output period when it is due on the
        wall clock (scaled by time_scale), sleep in between.  Running outside the executor keeps rclpy's
        per-wake-up cost (about 1 ms) out of every sample; parameter callbacks take ``self.lock``."""
        try:
            while not self.stop_event.is_set():
                with self.lock:
                    wait_s = self._advance()
                if wait_s is None:
                    self.done_guard.trigger()  # the executor completes ``finished``
                    return
                self.stop_event.wait(wait_s)
        except Exception as exc:
            if self.stop_event.is_set() or not self.context.ok():
                return  # shutting down (Ctrl-C, SIGTERM): publishing may fail now, that is fine
            # A bug: say so, and end the node instead of hanging.
            self.get_logger().fatal(f"simulation loop failed: {type(exc).__name__}: {exc}")
            self.loop_error = exc
            self.done_guard.trigger()

    def _advance(self) -> float | None:
        """Publish every sample that is due (the schedule of ``self.pacer``); returns how long to sleep [s],
        or None at the end."""
        now = time.monotonic()
        if self.waiting:
            if (
                self.pub_clock is None
                or self.pub_clock.get_subscription_count() >= self.wait_for_clock_subscribers
            ):
                self.waiting = False
                self.pacer.resume(now)
                self.get_logger().info("starting the simulated clock")
            else:
                self.m_clock.clock = s_to_stamp(self.pacer.stamp_s(0.0))
                self.pub_clock.publish(self.m_clock)
                return WAIT_POLL_S
        stepped = False
        while self.pacer.step_due(self.live.time_s, now, time.monotonic()):
            if self.scenario is not None and self.live.time_s >= self.next_scenario_s:
                self._follow_scenario(self.scenario)
                self._publish_sea_state()
            sample = self.live.step()
            self._publish_sample(sample)
            stepped = True
            if sample.diverged:
                self.last_divergence = f"t = {sample.time_s:.1f} s: {sample.diverged}"
                # At most once a second; checked here, since rclpy's throttle_duration_sec costs about 1 ms
                # a call (it looks up the caller), which at 100x capped the real-time factor near 50.
                wall_s = time.monotonic()
                if wall_s - self.divergence_logged_s >= DIVERGENCE_LOG_PERIOD_S:
                    self.divergence_logged_s = wall_s
                    self.get_logger().error(
                        f"divergence {self.live.divergences} ({self.last_divergence}); re-initialised at the "
                        "static equilibrium"
                    )
        if stepped and self.pub_clock is not None:
            self.m_clock.clock = s_to_stamp(self.pacer.clock_s(self.live.time_s))
            self.pub_clock.publish(self.m_clock)
        if self.pacer.finished(self.live.time_s):
            self.get_logger().info(f"simulated {self.pacer.duration_s:g} s: done")
            return None
        return self.pacer.sleep_s(self.live.time_s, time.monotonic())

    def _on_done(self) -> None:
        """Executor thread: the loop ended (end of duration_s, or a failure)."""
        if self.finished is not None and not self.finished.done():
            self._publish_diagnostics()
            self.finished.set_result(1 if self.loop_error else 0)

    def close(self) -> None:
        """Stop the simulation loop (run_node calls this before destroying the node)."""
        self.stop_event.set()
        if self.loop.is_alive():
            self.loop.join(timeout=5.0)

    def _publish_diagnostics(self) -> None:
        now, cpu = time.monotonic(), time.process_time()
        wall0, sim0, cpu0 = self._diag_prev
        if now - wall0 > 0.2:
            self.rtf = (self.live.time_s - sim0) / (now - wall0)
            self.cpu_fraction = (cpu - cpu0) / (now - wall0)
            self._diag_prev = (now, self.live.time_s, cpu)
        sea = self.live.sea
        values = {
            "sim_time_s": self.live.time_s,
            "time_scale": self.pacer.time_scale,
            "real_time_factor": self.rtf,
            "cpu_fraction_of_a_core": self.cpu_fraction,
            "overruns": self.pacer.overruns,
            "divergences": self.live.divergences,
            "last_divergence": self.last_divergence or "none",
            "samples_published": self.published,
            "blending": "yes" if self.live.blending else "no",
            "hs_m": sea.hs_m,
            "tp_s": sea.tp_s,
            "wave_direction_from_deg": math.degrees(sea.direction_from_rad),
            "ship_yaw_deg": math.degrees(self.live.ship_yaw_rad),
            "rope_length_m": self.live.lift.rope_length_m,
        }
        if self.waiting:
            level, message = WARN, f"waiting for {self.wait_for_clock_subscribers} /clock subscriber(s)"
        elif self.live.divergences:
            level, message = ERROR, f"{self.live.divergences} divergence(s), last at {self.last_divergence}"
        elif self.pacer.overruns:
            rtf = f"real-time factor {self.rtf:.3g} of {self.pacer.time_scale:g}"
            level, message = WARN, f"{self.pacer.overruns} overrun(s): {rtf}"
        else:
            level, message = OK, f"running at {self.rtf:.3g}x real time"
        self.pub_diag.publish(diagnostic_array(self, [diagnostic_status(self, level, message, values)]))


def main(args: list[str] | None = None) -> int:
    return run_node(Simulator, args)


if __name__ == "__main__":
    sys.exit(main())
