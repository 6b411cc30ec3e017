"""The 3D scene: ``visualization_msgs/MarkerArray`` s for Foxglove's 3D panel and RViz.

- ``scene/hull`` (latched, once at start-up): the hull from its offsets, a triangle list in ``base_link``;
- ``scene/markers`` (latched, republished whenever one of its inputs changes): the crane (foundation ->
  tip, ``base_link``), the rope and the load (``load``: a cube of the load's mass at ``load_density_kg_m3``,
  GO green, NO_GO red, UNKNOWN grey, with the advice as text), the mean water plane and an arrow along which
  the estimated waves travel, with Hs and Tp (``world``).

Every marker sits in a frame of the tf tree and is frame-locked, so the viewer moves it with ``/tf``: the
node publishes only on a change of ``lift/config``, ``advice`` or ``sea_state/estimate``, never per sample.
Two latched topics because a TRANSIENT_LOCAL topic of depth 1 keeps one message: the hull (about 3000
triangles, 200 kB) would otherwise be sent again with every change of the advice.  Parameters: docs/ros.md.
"""

from __future__ import annotations

import math
import sys

from hooksim_msgs.msg import CapabilityAdvice, SeaState
from hooksim_msgs.msg import LiftConfig as LiftConfigMsg
from rclpy.node import Node
from visualization_msgs.msg import Marker, MarkerArray

from hooksim_core.case_study import load_descriptions
from hooksim_core.hydro.hydrostatics import floating_condition
from hooksim_core.model.description import LiftConfig
from hooksim_core.onboard.advisor import STATUS_NAMES
from hooksim_core.onboard.scene import hull_triangles, load_side_m, wave_arrow_m
from hooksim_ros.common import (
    FRAME_PARAMETERS,
    LATCHED_QOS,
    SENSOR_SUB_QOS,
    ParameterSpec,
    declare_all,
    run_node,
    vessel_parameters,
)
from hooksim_ros.conversions import advice_colour, lift_config, marker

HULL_COLOUR = (0.45, 0.5, 0.58, 1.0)
CRANE_COLOUR = (0.95, 0.75, 0.1, 1.0)
ROPE_COLOUR = (0.15, 0.15, 0.15, 1.0)
WATER_COLOUR = (0.2, 0.45, 0.8, 0.35)
ARROW_COLOUR = (0.1, 0.3, 0.9, 1.0)
TEXT_COLOUR = (1.0, 1.0, 1.0, 1.0)

PARAMETERS = (
    *(spec for spec in vessel_parameters() if spec.name in ("vessel_file", "lift_file")),
    ParameterSpec(
        "load_density_kg_m3", 1000.0, "density of the load's cube [kg/m^3]", 10.0, 20000.0, read_only=True
    ),
    *(spec for spec in FRAME_PARAMETERS if spec.name in ("world_frame", "ship_frame", "load_frame")),
)


class Scene(Node):
    """Hull, crane, rope, load, water plane and waves as markers in the frames of the tf tree."""

    def __init__(self) -> None:
        super().__init__("scene")
        p = declare_all(self, PARAMETERS)
        self.world_frame, self.ship_frame, self.load_frame = (
            p["world_frame"],
            p["ship_frame"],
            p["load_frame"],
        )
        self.load_density_kg_m3 = p["load_density_kg_m3"]
        data, lift = load_descriptions(p["vessel_file"] or None, p["lift_file"] or None)
        vessel = data.vessel
        self.foundation_m = lift.crane_foundation_ship_m.tolist()
        self.config = LiftConfig.of(lift)  # until lift/config says otherwise
        self.ship_length_m = vessel.length_pp_m
        self.water_z_m = vessel.draught_m - vessel.kg_m  # world's origin: the CG at rest
        self.advice: CapabilityAdvice | None = None
        self.sea: SeaState | None = None

        self.pub_hull = self.create_publisher(MarkerArray, "scene/hull", LATCHED_QOS)
        self.pub_markers = self.create_publisher(MarkerArray, "scene/markers", LATCHED_QOS)
        hull = data.hull()
        if hull is None:
            self.get_logger().warning(f"{vessel.name}: the vessel file names no hull: no scene/hull")
        else:
            floating = floating_condition(hull, vessel)
            triangles = hull_triangles(hull, floating.lcg_m, vessel.kg_m)
            stamp = self.get_clock().now().to_msg()
            shell = marker(
                stamp, self.ship_frame, "hull", Marker.TRIANGLE_LIST, HULL_COLOUR, points_m=triangles
            )
            self.pub_hull.publish(MarkerArray(markers=[shell]))
            self.get_logger().info(f"scene/hull: {hull.name}, {len(triangles)} triangles")
        self.create_subscription(LiftConfigMsg, "lift/config", self._on_lift_config, LATCHED_QOS)
        self.create_subscription(CapabilityAdvice, "advice", self._on_advice, LATCHED_QOS)
        self.create_subscription(SeaState, "sea_state/estimate", self._on_sea_state, SENSOR_SUB_QOS)
        self.shown: tuple[object, ...] | None = None  # what the last scene/markers showed
        self._publish()

    def _on_lift_config(self, msg: LiftConfigMsg) -> None:
        config = lift_config(msg)
        if not config.valid:
            self.get_logger().error(f"ignoring an invalid lift/config: {config.describe()}")
            return
        self.config = config
        self._publish()

    def _on_advice(self, msg: CapabilityAdvice) -> None:
        self.advice = msg
        self._publish()

    def _on_sea_state(self, msg: SeaState) -> None:
        self.sea = msg
        self._publish()

    def _publish(self) -> None:
        """scene/markers, when what it shows differs from the last one sent."""
        advice, sea = self.advice, self.sea
        shows = (
            self.config,
            None if advice is None else (advice.status, round(advice.measured_hs_m, 2)),
            None
            if sea is None
            else (sea.significant_wave_height_m, sea.peak_period_s, sea.mean_direction_from_rad),
        )
        if shows == self.shown:
            return
        self.shown = shows
        stamp = self.get_clock().now().to_msg()
        config = self.config
        side = load_side_m(config.load_mass_kg, self.load_density_kg_m3)
        status = None if advice is None else advice.status
        markers = [
            marker(
                stamp,
                self.ship_frame,
                "crane",
                Marker.LINE_STRIP,
                CRANE_COLOUR,
                scale_m=(1.0, 0.0, 0.0),
                points_m=[self.foundation_m, list(config.crane_tip_ship_m)],
            ),
            # The load frame's z axis points up the rope to the tip (docs/conventions.md).
            marker(
                stamp,
                self.load_frame,
                "rope",
                Marker.LINE_STRIP,
                ROPE_COLOUR,
                scale_m=(0.15, 0.0, 0.0),
                points_m=[[0.0, 0.0, 0.0], [0.0, 0.0, config.rope_length_m]],
            ),
            marker(stamp, self.load_frame, "load", Marker.CUBE, advice_colour(status), scale_m=(side,) * 3),
            marker(
                stamp,
                self.load_frame,
                "advice",
                Marker.TEXT_VIEW_FACING,
                TEXT_COLOUR,
                scale_m=(0.0, 0.0, 3.0),
                position_m=(0.0, 0.0, -side - 3.0),
                text="no advice yet"
                if advice is None
                else f"{STATUS_NAMES.get(advice.status, '?')}  Hs {advice.measured_hs_m:.1f} m",
            ),
            marker(
                stamp,
                self.world_frame,
                "water",
                Marker.CUBE,
                WATER_COLOUR,
                scale_m=(3.0 * self.ship_length_m, 3.0 * self.ship_length_m, 0.05),
                position_m=(0.0, 0.0, self.water_z_m),
            ),
        ]
        if sea is not None and math.isfinite(sea.mean_direction_from_rad):
            tail, head = wave_arrow_m(
                sea.mean_direction_from_rad,
                0.9 * self.ship_length_m,
                0.4 * self.ship_length_m,
                self.water_z_m,
            )
            markers += [
                marker(
                    stamp,
                    self.world_frame,
                    "waves",
                    Marker.ARROW,
                    ARROW_COLOUR,
                    (2.0, 5.0, 8.0),
                    [tail, head],
                ),
                marker(
                    stamp,
                    self.world_frame,
                    "waves_text",
                    Marker.TEXT_VIEW_FACING,
                    TEXT_COLOUR,
                    scale_m=(0.0, 0.0, 4.0),
                    position_m=(tail[0], tail[1], tail[2] + 6.0),
                    text=f"Hs {sea.significant_wave_height_m:.1f} m  Tp {sea.peak_period_s:.1f} s",
                ),
            ]
        self.pub_markers.publish(MarkerArray(markers=markers))


def main(args: list[str] | None = None) -> int:
    return run_node(Scene, args)


if __name__ == "__main__":
    sys.exit(main())
