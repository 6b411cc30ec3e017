"""Wave encounter angle <-> ROS headings (docs/conventions.md), as pure functions.

Conventions
-----------
- Encounter angle mu [rad] in [0, 2 pi): the direction the waves travel TO, measured in the ship frame from
  the ship's +x axis (forward) towards +y (port).  mu = 0: waves from astern (following seas, travelling
  towards +x); mu = pi/2: beam waves from starboard (travelling towards port); mu = pi: head seas.
- Ship yaw psi [rad]: REP-103, the heading of the ship's +x axis in the earth-fixed ENU frame,
  counter-clockwise from East.
- Wave direction FROM theta_from [rad]: ENU, counter-clockwise from East, the direction the waves come from
  (``hooksim_msgs/SeaState.mean_direction_from_rad``).

The waves travel towards theta_from + pi in ENU, so relative to the ship's x axis they travel towards
theta_from + pi - psi:

    mu = wrap_2pi(theta_from + pi - psi)           psi = wrap_pi(theta_from + pi - mu)
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

TWO_PI = 2.0 * math.pi


def wrap_2pi(angle_rad: float) -> float:
    """``angle_rad`` wrapped into [0, 2 pi) [rad]."""
    wrapped = math.fmod(angle_rad, TWO_PI)
    if wrapped < 0.0:
        wrapped += TWO_PI
    return 0.0 if wrapped >= TWO_PI else wrapped  # -1e-17 + 2 pi rounds to 2 pi


def wrap_pi(angle_rad: float) -> float:
    """``angle_rad`` wrapped into [-pi, pi) [rad]."""
    return wrap_2pi(angle_rad + math.pi) - math.pi


def encounter_angle_rad(direction_from_rad: float, ship_yaw_rad: float) -> float:
    """Encounter angle mu in [0, 2 pi) [rad] of waves coming FROM ``direction_from_rad`` (ENU) on a ship with
    yaw ``ship_yaw_rad`` (REP-103, ENU)."""
    return wrap_2pi(direction_from_rad + math.pi - ship_yaw_rad)


def ship_yaw_for_encounter_angle(direction_from_rad: float, encounter_angle: float) -> float:
    """The ship yaw in [-pi, pi) [rad] (REP-103, ENU) at which waves coming FROM ``direction_from_rad``
    (ENU) meet the ship at the encounter angle ``encounter_angle`` [rad] (inverse of
    :func:`encounter_angle_rad`)."""
    return wrap_pi(direction_from_rad + math.pi - encounter_angle)


def compass_to_enu_rad(compass_deg: float) -> float:
    """A nautical direction (clockwise from North) [deg] as an ENU angle (counter-clockwise from East)
    in [-pi, pi) [rad]."""
    return wrap_pi(math.radians(90.0 - compass_deg))


def enu_to_compass_deg(enu_rad: float) -> float:
    """An ENU angle [rad] as a nautical direction (clockwise from North) in [0, 360) [deg]."""
    return math.degrees(wrap_2pi(math.pi / 2.0 - enu_rad))


@dataclass
class MeanHeading:
    """The ship's mean yaw over ``window_s`` of stamped yaw samples (circular mean), at any time within the
    last ``keep_s``.

    Capability tables hold limits per mean heading: the wave-frequency yaw motion (a few degrees in beam
    seas) is part of the simulated response, not a change of heading.  The advisor asks for the heading
    over the window ending at a sea-state estimate's stamp: the heading while the waves were measured, and a
    function of the stamps alone, so that replaying a log gives the same advice whatever the order in which
    the messages arrive.

    A stamp more than ``keep_s`` older than the newest (a clock reset, a replayed log starting again)
    starts the history afresh.
    """

    window_s: float = 60.0
    keep_s: float = 3600.0
    samples: deque[tuple[float, float]] = field(default_factory=deque)  # (stamp [s], yaw [rad])
    newest_s: float = -math.inf

    def add(self, stamp_s: float, yaw_rad: float) -> None:
        """Add one yaw sample [rad] (REP-103, ENU) stamped ``stamp_s`` [s]; non-finite values are ignored."""
        if not (math.isfinite(stamp_s) and math.isfinite(yaw_rad)):
            return
        if stamp_s < self.newest_s - self.keep_s:
            self.samples.clear()
            self.newest_s = -math.inf
        self.samples.append((stamp_s, yaw_rad))
        self.newest_s = max(self.newest_s, stamp_s)
        while self.samples and self.samples[0][0] < self.newest_s - self.keep_s:
            self.samples.popleft()

    def yaw_rad(self, at_s: float | None = None) -> float | None:
        """Circular mean in [-pi, pi) [rad] of the samples stamped in [at_s - window_s, at_s] (``at_s``
        default: the newest stamp).  Without samples there, the sample nearest to ``at_s`` (so
        ``window_s`` = 0 is the pose at that time); with none at all, None.  The sums are exactly rounded
        (math.fsum): the result does not depend on the order the samples came in."""
        if not self.samples:
            return None
        at = self.newest_s if at_s is None or not math.isfinite(at_s) else at_s
        inside = [yaw for stamp, yaw in self.samples if at - self.window_s <= stamp <= at]
        if not inside:
            return wrap_pi(min(self.samples, key=lambda sample: (abs(sample[0] - at), sample[0]))[1])
        s = math.fsum(math.sin(yaw) for yaw in inside)
        c = math.fsum(math.cos(yaw) for yaw in inside)
        if math.hypot(s, c) < 1e-6 * len(inside):  # spread evenly round the circle: a full turn
            return None
        return wrap_pi(math.atan2(s, c))
