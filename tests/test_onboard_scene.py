"""The 3D scene's geometry (hooksim_core.onboard.scene), without ROS: the hull triangles close the hull's
volume (against the sections' own shoelace areas integrated along the ship, computed here), sit where the
hull is in base_link and face outwards; the load cube's size; the wave arrow points the way the waves go."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.onboard.scene import hull_triangles, load_side_m, wave_arrow_m

LCG_M, KG_M = 73.9, 8.48
VOLUME_RTOL = 0.02  # ruled surface between stations against the trapezoidal rule on the section areas


def enclosed_volume(triangles: np.ndarray) -> float:
    """Divergence theorem: the sum of the signed tetrahedra (origin, triangle) [m^3]."""
    return float(np.linalg.det(triangles).sum() / 6.0)


def test_hull_triangles_enclose_the_hull() -> None:
    hull = case_study.hull()
    triangles = hull_triangles(hull, LCG_M, KG_M)
    y, z = hull.polygons_yz_m[:, :, 0], hull.polygons_yz_m[:, :, 1]
    section_areas = 0.5 * np.sum(y[:, :-1] * z[:, 1:] - y[:, 1:] * z[:, :-1], axis=1)
    expected = float(np.sum(0.5 * (section_areas[1:] + section_areas[:-1]) * np.diff(hull.x_m)))
    assert enclosed_volume(triangles) == pytest.approx(expected, rel=VOLUME_RTOL)
    # Closed: the volume does not depend on the origin of the sum.
    shifted = triangles + np.array([100.0, -20.0, 7.0])
    assert enclosed_volume(shifted) == pytest.approx(enclosed_volume(triangles), rel=1e-9)
    # Where the hull is, in base_link.
    low, high = triangles.reshape(-1, 3).min(axis=0), triangles.reshape(-1, 3).max(axis=0)
    assert low[0] == pytest.approx(hull.x_m[0] - LCG_M) and high[0] == pytest.approx(hull.x_m[-1] - LCG_M)
    assert -low[1] == pytest.approx(np.abs(y).max()) and high[1] == pytest.approx(np.abs(y).max())
    assert low[2] == pytest.approx(z.min() - KG_M) and high[2] == pytest.approx(hull.depth_m - KG_M)


def test_hull_triangles_face_outwards_at_the_keel_and_the_ends() -> None:
    triangles = hull_triangles(case_study.hull(), LCG_M, KG_M)
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    centres = triangles.mean(axis=1)
    keel = centres[:, 2] < centres[:, 2].min() + 0.01
    assert keel.any() and (normals[keel, 2] < 0).all()
    aft = np.isclose(triangles[:, :, 0], triangles[:, :, 0].min()).all(axis=1)
    assert aft.any() and normals[aft, 0].sum() < 0


def test_load_side_from_mass_and_density() -> None:
    assert load_side_m(8000.0, 1000.0) == pytest.approx(2.0)
    assert load_side_m(0.0, 1000.0, minimum_m=0.5) == 0.5


@pytest.mark.parametrize("direction_deg", [0.0, 90.0, -75.0, 180.0])
def test_wave_arrow_points_where_the_waves_go(direction_deg: float) -> None:
    tail, head = np.array(wave_arrow_m(math.radians(direction_deg), 100.0, 40.0, 0.5))
    from_direction = np.array([math.cos(math.radians(direction_deg)), math.sin(math.radians(direction_deg))])
    assert tail[:2] @ from_direction == pytest.approx(100.0)  # on the side they come from
    assert (head - tail)[:2] == pytest.approx(-40.0 * from_direction)  # travelling away from it
    assert tail[2] == head[2] == 0.5
