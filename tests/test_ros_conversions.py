"""hooksim_ros.conversions without DDS: a sea state with its uncertainty and quality through
hooksim_msgs/SeaState and back (0 in the message = not given); a ship pose's heave, roll, pitch and yaw."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hooksim_core.onboard.live import quaternion_zyx
from hooksim_core.waves.sea_state import EarthSeaState, Uncertainty


def test_a_sea_state_with_its_uncertainty_and_quality_round_trips() -> None:
    from hooksim_ros.conversions import earth_sea_state, sea_state_msg

    nan = math.nan
    sea = EarthSeaState(
        1.4, 9.5, -2.0, 6.5, 2.0, uncertainty=Uncertainty(0.12, 0.3, 0.05, nan, 0.7), quality="misfit"
    )
    msg = sea_state_msg(sea, 1234.5, "world", "motions")
    assert (msg.significant_wave_height_sigma_m, msg.peak_period_sigma_s, msg.mean_direction_sigma_rad) == (
        0.12,
        0.3,
        0.05,
    )
    assert msg.spreading_exponent_sigma == 0.0  # not estimated: 0 in the message, never NaN
    assert msg.jonswap_gamma_sigma == 0.7 and msg.quality == "misfit" and msg.source == "motions"
    back = earth_sea_state(msg)
    assert back.uncertainty is not None
    assert (back.uncertainty.hs_m, back.uncertainty.tp_s, back.uncertainty.gamma) == (0.12, 0.3, 0.7)
    assert math.isnan(back.uncertainty.spreading_exponent)
    assert (back.hs_m, back.tp_s, back.stamp_s, back.quality) == (1.4, 9.5, 1234.5, "misfit")


def test_a_sea_state_without_uncertainty_reads_as_not_given_and_fine() -> None:
    from hooksim_msgs.msg import SeaState

    from hooksim_ros.conversions import earth_sea_state, sea_state_msg

    msg = sea_state_msg(EarthSeaState(2.0, 9.0, 0.5), 10.0, "world", "wave_radar")
    assert msg.significant_wave_height_sigma_m == 0.0 and msg.quality == "ok"
    assert earth_sea_state(msg).uncertainty is None
    default = SeaState(significant_wave_height_m=1.0, peak_period_s=8.0)  # a radar's message: quality ""
    assert earth_sea_state(default).quality == "ok" and earth_sea_state(default).uncertainty is None


@pytest.mark.parametrize(
    "angles_deg", [(0.0, 0.0, 0.0), (3.0, -2.0, 120.0), (-8.0, 5.0, -170.0), (1.0, 80.0, 45.0)]
)
def test_roll_pitch_yaw_of_a_pose_invert_the_simulators_quaternion(angles_deg: tuple[float, ...]) -> None:
    from geometry_msgs.msg import PoseStamped

    from hooksim_ros.conversions import pose_motion

    roll, pitch, yaw = np.radians(angles_deg)
    msg = PoseStamped()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 100, 500_000_000
    msg.pose.position.z = -0.75
    q = msg.pose.orientation
    q.x, q.y, q.z, q.w = quaternion_zyx(roll, pitch, yaw)
    assert pose_motion(msg) == pytest.approx((100.5, -0.75, roll, pitch, yaw), abs=1e-12)
