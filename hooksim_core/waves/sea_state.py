"""The sea state in earth terms: what ``hooksim_msgs/SeaState``, a scenario file and a wave radar carry.

:class:`EarthSeaState` holds the wave direction as a ROS heading (ENU, REP-103, the direction the waves
come FROM); :meth:`EarthSeaState.ship_frame` turns it into the ship-frame
:class:`~hooksim_core.waves.seaway.SeaState` of the numerics (an encounter angle,
:mod:`hooksim_core.waves.headings`) for a given ship yaw.

Spreading convention of the message: a cos-2s exponent, 0 or >= ``LONG_CRESTED_SPREADING_EXPONENT`` meaning
long-crested (the numerics' ``spreading_exponent=None``).

An estimate may carry its :class:`Uncertainty` (one standard deviation per value) and a quality code
(``QUALITY_OK``, or the estimator's code, e.g. ``"misfit"``: ``hooksim_core.onboard.wave_estimation``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hooksim_core.errors import InputError
from hooksim_core.waves.headings import encounter_angle_rad
from hooksim_core.waves.seaway import SeaState

# Defaults of the onboard sea state (scenario files, the simulator node, the radar model): a typical wind
# sea.  The analyses use their own (``hooksim_core.analyses.studies.ANALYSIS_SPREADING_EXPONENT``).
ONBOARD_SPREADING_EXPONENT = 10.0
ONBOARD_GAMMA = 3.3
LONG_CRESTED_SPREADING_EXPONENT = 1000.0  # this or larger (or 0): long-crested
QUALITY_OK = "ok"  # the quality of a sea state fit for a decision (the message's "" means the same)


@dataclass(frozen=True)
class Uncertainty:
    """One standard deviation of each estimated value (NaN where not estimated).

    Attributes
    ----------
    hs_m, tp_s, direction_rad, spreading_exponent, gamma : float
        [m], [s], [rad], [-], [-].
    """

    hs_m: float
    tp_s: float
    direction_rad: float
    spreading_exponent: float
    gamma: float


@dataclass(frozen=True)
class EarthSeaState:
    """One directional sea state in earth terms, optionally stamped (an estimate holds at a time).

    No checks here: an estimate as received may be invalid (the advisor says UNKNOWN for it);
    :meth:`ship_frame` checks what the numerics need.

    Attributes
    ----------
    hs_m : float
        Significant wave height [m], >= 0 (0 = calm water).
    tp_s : float
        Peak period [s].
    direction_from_rad : float
        Mean direction the waves come FROM, ENU (REP-103) [rad].
    spreading_exponent : float
        cos-2s spreading exponent s [-], >= 0; 0 or >= ``LONG_CRESTED_SPREADING_EXPONENT``: long-crested.
    gamma : float
        JONSWAP peak enhancement [-], in [1, 10].
    stamp_s : float
        Time at which the sea state holds [s] (an estimate's stamp); NaN when not stamped.
    uncertainty : Uncertainty or None
        The estimate's standard deviations; None when not given (a radar or scenario that states none).
    quality : str
        ``QUALITY_OK``, or the estimator's quality code (e.g. "misfit": not fit for a decision).
    """

    hs_m: float
    tp_s: float
    direction_from_rad: float
    spreading_exponent: float = ONBOARD_SPREADING_EXPONENT
    gamma: float = ONBOARD_GAMMA
    stamp_s: float = math.nan
    uncertainty: Uncertainty | None = None
    quality: str = QUALITY_OK

    def ship_frame(self, ship_yaw_rad: float) -> SeaState | None:
        """The ship-frame sea state for a ship with mean yaw ``ship_yaw_rad`` (ENU) [rad], or None in calm
        water.  InputError when it is not valid (not finite, Hs < 0, or the seaway's checks: too steep ...).
        """
        values = (self.hs_m, self.tp_s, self.direction_from_rad, ship_yaw_rad)
        if not all(math.isfinite(v) for v in values):
            raise InputError(f"sea state and heading must be finite, got {self} and yaw {ship_yaw_rad!r}")
        if self.hs_m < 0.0:
            raise InputError(f"significant wave height must be >= 0 m, got {self.hs_m!r}")
        if self.hs_m == 0.0:
            return None
        s = self.spreading_exponent
        spreading = None if (s == 0.0 or s >= LONG_CRESTED_SPREADING_EXPONENT) else float(s)
        mu = encounter_angle_rad(self.direction_from_rad, ship_yaw_rad)
        return SeaState(self.hs_m, self.tp_s, mu, spreading, self.gamma)
