# Capability advice for a crane lift: may the lift go ahead in the current sea state, heading and lift?
#
# Units are SI; angles in radians. Frames follow REP-103 (ENU earth frame; ship yaw counter-clockwise from
# East). A number that is not available is NaN (as in sensor_msgs/BatteryState); status is authoritative:
# a consumer must not derive GO from the other fields.
# Published latched (RELIABLE, TRANSIENT_LOCAL, depth 1) on every sea-state estimate and at 1 Hz.

uint8 UNKNOWN = 0  # not GO: an input is missing, stale, invalid or outside the capability table
uint8 GO = 1       # the measured Hs is within (alpha x) the limiting Hs of every criterion
uint8 NO_GO = 2    # the measured Hs exceeds a limit (with hysteresis), or a criterion has no limit here

# stamp: the time of the advice (the advisor's clock: simulation time when use_sim_time is true).
# frame_id: the earth-fixed ENU frame of best_ship_yaw_rad ("world").
std_msgs/Header header

# UNKNOWN, GO or NO_GO (the constants above). Default 0 = UNKNOWN.
uint8 status

# Significant wave height of the sea-state estimate the advice is based on [m]; NaN when there is none.
float64 measured_hs_m

# Peak period of that estimate [s]; NaN when there is none.
float64 measured_tp_s

# Names of the capability criteria (e.g. "relative", "absolute": RMS of the load velocity relative to the
# ship / in the earth frame), in the order of limiting_hs_m.
string[] criteria

# Limiting Hs per criterion at the measured peak period and the current encounter angle, from the
# capability table, WITHOUT the alpha factor [m]. NaN where not available. Same length as criteria.
float64[] limiting_hs_m

# Utilisation of the governing criterion: measured_hs_m / (alpha_factor x its limiting Hs) [-];
# > 1 means above the limit. NaN when not available.
float64 utilisation

# Name of the governing criterion (the one with the smallest limiting Hs here); "" when none.
string governing_criterion

# Relative wave heading: the wave encounter angle mu in [0, 2 pi) [rad], from the estimate's direction
# and the ship's mean yaw (over the advisor's heading_window_s). 0 = waves from astern (following seas), pi/2 = beam waves from starboard,
# pi = head seas, 3 pi/2 = beam waves from port. NaN when not available.
float64 encounter_angle_rad

# The ship yaw (ENU, REP-103: counter-clockwise from East, in [-pi, pi)) that gives the largest
# governing limiting Hs at the measured peak period [rad]; NaN when not available.
float64 best_ship_yaw_rad

# The encounter angle at that yaw, in [0, 2 pi) [rad]; NaN when not available.
float64 best_encounter_angle_rad

# The governing limiting Hs at that heading, WITHOUT the alpha factor [m]; NaN when not available.
float64 best_limiting_hs_m

# Why, in words (e.g. "NO_GO: Hs 2.40 m exceeds limit 2.00 m (criterion 'relative', ...)").
string reason
