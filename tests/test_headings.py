"""Encounter angle <-> ROS heading conversions (docs/conventions.md, REP-103)."""

import math

import pytest

from hooksim_core.waves.headings import (
    MeanHeading,
    compass_to_enu_rad,
    encounter_angle_rad,
    enu_to_compass_deg,
    ship_yaw_for_encounter_angle,
    wrap_2pi,
    wrap_pi,
)

D = math.radians


@pytest.mark.parametrize(
    ("yaw_deg", "from_deg", "mu_deg", "what"),
    [
        (0.0, 180.0, 0.0, "heading East, waves from the West: from astern"),
        (0.0, 0.0, 180.0, "heading East, waves from the East: head seas"),
        (0.0, -90.0, 90.0, "heading East, waves from the South = starboard side: beam from starboard"),
        (0.0, 90.0, 270.0, "heading East, waves from the North = port side: beam from port"),
        (90.0, -90.0, 0.0, "heading North, waves from the South: from astern"),
        (90.0, 0.0, 90.0, "heading North, waves from the East = starboard: beam from starboard"),
        (-90.0, 0.0, 270.0, "heading South, waves from the East = port: beam from port"),
        (180.0, 180.0, 180.0, "heading West, waves from the West: head seas"),
        (45.0, -135.0, 0.0, "heading North-East, waves from the South-West: from astern"),
    ],
)
def test_encounter_angle_cases(yaw_deg: float, from_deg: float, mu_deg: float, what: str) -> None:
    mu = encounter_angle_rad(D(from_deg), D(yaw_deg))
    assert 0.0 <= mu < 2 * math.pi
    assert math.isclose(wrap_pi(mu - D(mu_deg)), 0.0, abs_tol=1e-12), what


@pytest.mark.parametrize("from_deg", [-180.0, -97.0, 0.0, 33.3, 179.9, 540.0])
@pytest.mark.parametrize("mu_deg", [0.0, 15.0, 90.0, 180.0, 271.0, 359.5])
def test_yaw_for_encounter_angle_is_the_inverse(from_deg: float, mu_deg: float) -> None:
    yaw = ship_yaw_for_encounter_angle(D(from_deg), D(mu_deg))
    assert -math.pi <= yaw < math.pi
    assert math.isclose(wrap_pi(encounter_angle_rad(D(from_deg), yaw) - D(mu_deg)), 0.0, abs_tol=1e-12)


def test_wrapping_ranges() -> None:
    for a in (-1e-17, -2 * math.pi, 2 * math.pi, 7.0, -7.0, 0.0, math.pi, -math.pi):
        assert 0.0 <= wrap_2pi(a) < 2 * math.pi
        assert -math.pi <= wrap_pi(a) < math.pi
    assert wrap_pi(math.pi) == -math.pi
    assert wrap_2pi(-math.pi / 2) == pytest.approx(1.5 * math.pi)


@pytest.mark.parametrize(("compass", "enu"), [(0.0, 90.0), (90.0, 0.0), (180.0, -90.0), (270.0, -180.0)])
def test_compass_and_enu(compass: float, enu: float) -> None:
    assert math.isclose(wrap_pi(compass_to_enu_rad(compass) - D(enu)), 0.0, abs_tol=1e-12)
    assert enu_to_compass_deg(D(enu)) == pytest.approx(compass % 360.0)


def test_mean_heading_averages_the_wave_frequency_yaw_across_the_wrap() -> None:
    """A ship heading West (yaw -pi = pi) yawing +-5 deg in waves: the mean is West, not 0 (the naive mean
    of angles either side of +-pi)."""
    heading = MeanHeading(window_s=60.0, keep_s=100.0)
    for k in range(480):  # 2 Hz, 240 s, a 9 s yaw oscillation
        t = 0.5 * k
        heading.add(t, wrap_pi(math.pi + D(5.0) * math.sin(2 * math.pi * t / 9.0)))
    assert abs(wrap_pi(heading.yaw_rad() - math.pi)) < D(0.3)
    assert abs(wrap_pi(heading.yaw_rad(200.0) - math.pi)) < D(0.3)
    assert all(stamp >= 239.5 - 100.0 for stamp, _ in heading.samples)  # only keep_s is kept


def test_mean_heading_at_a_time_follows_a_turn_and_ignores_arrival_order() -> None:
    samples = [(float(t), 0.0 if t < 20 else D(90.0)) for t in range(40)]
    forward, shuffled = MeanHeading(window_s=10.0), MeanHeading(window_s=10.0)
    for stamp, yaw in samples:
        forward.add(stamp, yaw)
    for stamp, yaw in samples[::-1][:5] + samples[:-5]:  # the last five first
        shuffled.add(stamp, yaw)
    assert forward.yaw_rad() == pytest.approx(D(90.0))  # the window ending at the newest stamp
    assert forward.yaw_rad(15.0) == pytest.approx(0.0, abs=1e-15)  # before the turn
    assert forward.yaw_rad(25.0) == pytest.approx(math.atan2(6.0, 5.0))  # 5 samples at 0, 6 at 90 deg
    for at in (None, 15.0, 25.0, 33.3):
        assert shuffled.yaw_rad(at) == forward.yaw_rad(at)  # bit for bit
    assert forward.yaw_rad(1000.0) == pytest.approx(D(90.0))  # no samples there: the nearest


def test_mean_heading_edge_cases() -> None:
    heading = MeanHeading(window_s=0.0, keep_s=10.0)
    assert heading.yaw_rad() is None
    heading.add(1.0, 0.3)
    heading.add(2.0, -0.2)
    heading.add(float("nan"), 1.0)  # ignored
    assert heading.yaw_rad() == pytest.approx(-0.2)  # window 0: the pose at that time
    assert heading.yaw_rad(1.2) == pytest.approx(0.3)
    heading.add(-50.0, D(45.0))  # a replayed log starting again: the history starts afresh
    assert list(heading.samples) == [(-50.0, D(45.0))]
    turning = MeanHeading(window_s=10.0)
    for k in range(8):
        turning.add(float(k), k * math.pi / 4)  # a full turn within the window: no heading
    assert turning.yaw_rad() is None
