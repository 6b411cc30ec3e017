"""Geometry of the 3D scene (``hooksim node scene``): the hull as triangles, the load's size, the wave arrow.

Pure numpy, no ROS: ``hooksim_ros.conversions`` turns these into ``visualization_msgs/Marker`` s.  Frames
(docs/conventions.md): ``base_link`` at the CG, x forward, y to port, z up; ``world`` ENU with its origin at
the CG in calm-water equilibrium, so the mean water plane is z = draught - KG in both at rest.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from hooksim_core.hydro.hull import Hull

DEGENERATE_AREA_M2 = 1.0e-9  # triangles smaller than this (the padding of short sections) are left out


def hull_triangles(hull: Hull, lcg_m: float, kg_m: float) -> npt.NDArray[np.float64]:
    """The closed hull surface (shell between the stations, closed at the deck, both end sections capped)
    as triangles in ``base_link``: the hull point (x, y, z) from the baseline goes to (x - lcg, y, z - kg).

    Returns shape (n_triangles, 3, 3) [m]: triangle, vertex, (x, y, z); counter-clockwise seen from
    outside (normals point out of the hull), so the enclosed volume is sum(det) / 6 > 0.
    """
    x = hull.x_m - lcg_m
    yz = hull.polygons_yz_m  # (n_st, n_v, 2), closed (last = first), counter-clockwise seen from aft
    n_st, n_v, _ = yz.shape
    points = np.empty((n_st, n_v, 3))
    points[:, :, 0] = x[:, None]
    points[:, :, 1] = yz[:, :, 0]
    points[:, :, 2] = yz[:, :, 1] - kg_m
    a, b = points[:-1, :-1], points[:-1, 1:]  # edge j -> j+1 of station i
    c, d = points[1:, 1:], points[1:, :-1]  # the same edge at station i + 1
    # The polygon runs counter-clockwise in (y, z), so the outward normal of edge a -> b is (b - a) x (+x).
    shell = np.concatenate([np.stack([a, c, d], axis=-2), np.stack([a, b, c], axis=-2)]).reshape(-1, 3, 3)
    caps = []
    for station, outward_x in ((points[0], -1.0), (points[-1], 1.0)):
        ring = station[:-1]
        fan = np.stack([np.broadcast_to(ring[0], ring[1:-1].shape), ring[1:-1], ring[2:]], axis=-2)
        caps.append(fan if outward_x > 0 else fan[:, ::-1])  # counter-clockwise in (y, z) = normal +x
    triangles = np.concatenate([shell, *caps])
    area = 0.5 * np.linalg.norm(
        np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]), axis=-1
    )
    return np.ascontiguousarray(triangles[area > DEGENERATE_AREA_M2])


def load_side_m(load_mass_kg: float, density_kg_m3: float, minimum_m: float = 0.5) -> float:
    """Side of a cube of the load's mass at ``density_kg_m3`` [m], at least ``minimum_m`` (no load: a marker
    still shows the hook)."""
    return max(minimum_m, (max(load_mass_kg, 0.0) / density_kg_m3) ** (1.0 / 3.0))


def wave_arrow_m(
    direction_from_rad: float, distance_m: float, length_m: float, z_m: float
) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(tail, head) of an arrow in ``world`` [m] along which the waves travel: it starts ``distance_m`` from
    the origin on the side the waves come FROM (ENU angle ``direction_from_rad``) and points ``length_m``
    towards the ship, at height ``z_m``."""
    ux, uy = math.cos(direction_from_rad), math.sin(direction_from_rad)
    tail = (distance_m * ux, distance_m * uy, z_m)
    head = ((distance_m - length_m) * ux, (distance_m - length_m) * uy, z_m)
    return tail, head
