"""What every hooksim node shares: QoS profiles, frame names, time stamps, parameter tables with ranges,
diagnostics, and ``run_node`` (the ``main()`` of demo_nodes_py).  Message <-> core conversions are in
:mod:`hooksim_ros.conversions`.

QoS (README, "ROS 2 topics"):

- ``LATCHED_QOS``: state that a late subscriber must still get (advice, true sea state, lift config,
  ``/tf_static``): RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 (tf2_ros's StaticTransformBroadcaster's).
- ``STREAM_QOS``: periodic streams (poses, load state, estimates, diagnostics, ``/tf``): RELIABLE, VOLATILE,
  KEEP_LAST 100 (tf2_ros's TransformBroadcaster's).  A RELIABLE publisher serves both reliable and
  best-effort subscribers; the deep history lets a reliable reader (a recorder) catch up on the bursts a
  fast-forwarded simulator sends on a busy machine (with 10, 2.5 % of the demo's stream samples were
  overwritten before the recorder had them).
- ``SENSOR_SUB_QOS``: how our nodes subscribe to streams: BEST_EFFORT, KEEP_LAST 100, which matches any
  publisher (REP-2003: subscribers of sensor data use best effort); deep enough for a simulator's bursts.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import rclpy
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.exceptions import InvalidParameterValueException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from hooksim_core.errors import HooksimError

LATCHED_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)
STREAM_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=100,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
SENSOR_SUB_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=100,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
)
# The advisor's ship/pose: every pose of a heading window must reach the callback, also when a replay at 800x
# sends 800 poses a second while the callback is busy (2000 poses: 2.5 s of them; 100 s at 20 Hz live).
POSE_SUB_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=2000,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
)

WORLD_FRAME = "world"  # earth-fixed ENU (REP-103), origin at the ship's CG in calm-water equilibrium
SHIP_FRAME = "base_link"  # ship frame at the CG: x forward, y to port, z up
CRANE_FRAME = "crane_foundation"  # parallel to base_link, origin at the crane foundation point
TIP_FRAME = "crane_tip"  # parallel to base_link, origin at the crane tip
LOAD_FRAME = "load"  # parallel to base_link, origin at the load's centre of mass

# ------------------------------------------------------------------------------------------------ time


def stamp_to_s(stamp: Time) -> float:
    """A builtin_interfaces/Time as seconds [s]."""
    return stamp.sec + stamp.nanosec * 1e-9


def s_to_stamp(t_s: float) -> Time:
    """Seconds [s] as a builtin_interfaces/Time (nanoseconds rounded, carried into seconds)."""
    ns = int(round(t_s * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def now_s(node: Node) -> float:
    """The node's clock (simulation time when use_sim_time is true) [s]."""
    return node.get_clock().now().nanoseconds * 1e-9


# ---------------------------------------------------------------------------------------- parameters


def declare(
    node: Node,
    name: str,
    default: Any,
    description: str,
    *,
    low: float | None = None,
    high: float | None = None,
    read_only: bool = False,
    constraints: str = "",
) -> Any:
    """Declare a parameter with its description and range; return its value (after overrides).

    A value outside [low, high] is rejected by rclpy with "Parameter <name> out of range ..." both at
    start-up (-p, --params-file: the node does not start) and when set at run time (the node keeps its
    old value and runs on).
    """
    descriptor = ParameterDescriptor(description=description, read_only=read_only)
    if low is not None and high is not None:
        if isinstance(default, bool) or not isinstance(default, int | float):
            raise TypeError(f"parameter {name}: a range needs a numeric default")
        if isinstance(default, int) and isinstance(low, int) and isinstance(high, int):
            descriptor.integer_range = [IntegerRange(from_value=low, to_value=high, step=0)]
        else:
            descriptor.floating_point_range = [
                FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)
            ]
        constraints = constraints or f"in [{low:g}, {high:g}]"
    descriptor.additional_constraints = constraints
    return node.declare_parameter(name, default, descriptor).value


@dataclass(frozen=True)
class ParameterSpec:
    """One row of a node's parameter table: what :func:`declare` takes.

    Attributes
    ----------
    name : str
    default : Any
        The value when none is given (its type is the parameter's type).
    description : str
        What it is, with its unit in brackets.
    low, high : float or None
        The allowed range (both or neither), checked by rclpy at start-up and at run time.
    read_only : bool
        True: set at start-up only; False: may be changed while the node runs.
    constraints : str
        The allowed values in words, when not a range.
    """

    name: str
    default: Any
    description: str
    low: float | None = None
    high: float | None = None
    read_only: bool = False
    constraints: str = ""


# The tf frames a node names, as parameters (REP-105 names by default; docs/ros.md "tf frames").
FRAME_PARAMETERS = (
    ParameterSpec("world_frame", WORLD_FRAME, "earth-fixed ENU frame", read_only=True),
    ParameterSpec("ship_frame", SHIP_FRAME, "ship frame at the CG", read_only=True),
    ParameterSpec("crane_frame", CRANE_FRAME, "frame at the crane foundation", read_only=True),
    ParameterSpec("tip_frame", TIP_FRAME, "frame at the crane tip", read_only=True),
    ParameterSpec("load_frame", LOAD_FRAME, "frame at the load", read_only=True),
)


def vessel_parameters() -> tuple[ParameterSpec, ...]:
    """The parameters that choose the vessel, the lift and how the ship's response and model are made,
    the same in the simulator and the advisor (its computed tables) as the CLI's options of the same names
    (``hooksim_core.vessel_data``; read by ``hooksim_core.case_study.load_from_parameters``)."""
    from hooksim_core.hydro.database import INTERPOLATIONS, ROLL_AMPLITUDE_DEFAULT_RAD
    from hooksim_core.vessel_data import (
        DEFAULT_FREQUENCY_REFINEMENT,
        LEVERS,
        MAX_FREQUENCY_REFINEMENT,
        MAX_ROLL_LINEARISATION_RAD,
        RESPONSE_KINDS,
    )

    def choices(values: Sequence[str]) -> str:
        return " or ".join(f"'{v}'" for v in values)

    spec = ParameterSpec
    return (
        spec("vessel_file", "", "vessel (hooksim-vessel/1 TOML); '' = case study", read_only=True),
        spec("lift_file", "", "lift (hooksim-lift/1 TOML); '' = case study", read_only=True),
        spec(
            "hydro_file",
            "",
            "hydrodynamic database (hooksim-hydro/1); '' = the vessel file's [hydrodynamics] database_file",
            read_only=True,
        ),
        spec(
            "response",
            RESPONSE_KINDS[0],
            "ship's linear response: from the hydrodynamic database, or the closed-form estimate (warned)",
            read_only=True,
            constraints=choices(RESPONSE_KINDS),
        ),
        spec(
            "lever",
            LEVERS[0],
            "righting lever: in the equivalent wave (from the vessel's hull) or the calm-water GZ curve",
            read_only=True,
            constraints=choices(LEVERS),
        ),
        spec(
            "roll_linearisation_deg",
            math.degrees(ROLL_AMPLITUDE_DEFAULT_RAD),
            "roll amplitude at which d_Q is linearised for the database's RAOs [deg]",
            0.01,
            math.degrees(MAX_ROLL_LINEARISATION_RAD),
            read_only=True,
        ),
        spec(
            "response_refinement",
            DEFAULT_FREQUENCY_REFINEMENT,
            "each interval of the database's frequencies split into this many [-]",
            1,
            MAX_FREQUENCY_REFINEMENT,
            read_only=True,
        ),
        spec(
            "response_interpolation",
            INTERPOLATIONS[0],
            "interpolation of the database in frequency",
            read_only=True,
            constraints=choices(INTERPOLATIONS),
        ),
    )


def declare_all(node: Node, table: Sequence[ParameterSpec]) -> dict[str, Any]:
    """Declare every parameter of ``table``, in its order; returns name -> value (after overrides)."""
    return {
        spec.name: declare(
            node,
            spec.name,
            spec.default,
            spec.description,
            low=spec.low,
            high=spec.high,
            read_only=spec.read_only,
            constraints=spec.constraints,
        )
        for spec in table
    }


def rejected(reason: str) -> SetParametersResult:
    return SetParametersResult(successful=False, reason=reason)


def accepted() -> SetParametersResult:
    return SetParametersResult(successful=True)


def finite(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


# --------------------------------------------------------------------------------------- diagnostics


def diagnostic_status(
    node: Node, level: bytes, message: str, values: dict[str, Any], hardware_id: str = "hooksim"
) -> DiagnosticStatus:
    """One DiagnosticStatus named ``<node name>: <node name>`` as the diagnostic aggregator expects."""
    return DiagnosticStatus(
        level=level,
        name=f"{node.get_name()}: {node.get_name()}",
        message=message,
        hardware_id=hardware_id,
        values=[KeyValue(key=k, value=v if isinstance(v, str) else f"{v:.6g}") for k, v in values.items()],
    )


def diagnostic_array(node: Node, statuses: Sequence[DiagnosticStatus]) -> DiagnosticArray:
    msg = DiagnosticArray(status=list(statuses))
    msg.header.stamp = node.get_clock().now().to_msg()
    return msg


OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR


# ----------------------------------------------------------------------------------------------- main


def run_node(make_node: Callable[[], Node], args: Sequence[str] | None = None) -> int:
    """``rclpy.init``, create the node, spin until Ctrl-C / SIGTERM / shutdown (or the node's ``finished``
    future completes, e.g. the simulator's duration; a node with a ``spin()`` method runs that instead of
    ``rclpy.spin``), then tear down cleanly.  Returns the exit code:
    0, or 2 when the node could not start (a bad parameter: the message says which)."""
    rclpy.init(args=list(args) if args is not None else sys.argv)
    node = None
    code = 0
    try:
        try:
            node = make_node()
        except (HooksimError, InvalidParameterValueException) as exc:
            print(f"hooksim: error: {exc}", file=sys.stderr)
            return 2
        finished, spin = getattr(node, "finished", None), getattr(node, "spin", None)
        if finished is not None:
            rclpy.spin_until_future_complete(node, finished)
            code = int(finished.result() or 0) if finished.done() else 0
        elif spin is not None:
            spin()  # a loop of its own (hooksim_ros.draining)
        else:
            rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # Ctrl-C / SIGTERM shut the context down while the executor held a ready subscription: its
        # take then fails inside rclpy.  A shutdown is what was asked for; anything else is a real fault.
        if rclpy.ok():
            raise
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            for timer in list(node.timers):
                timer.cancel()
                node.destroy_timer(timer)
            node.destroy_node()
        rclpy.try_shutdown()
    return code
