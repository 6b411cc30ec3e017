# A directional wave sea state: a JONSWAP spectrum with cos-2s directional spreading.
#
# Units are SI; angles are in radians. Frames follow REP-103 (x East, y North, z Up: ENU).
# Every float field must be finite (no NaN, no +/-inf); the meaning of 0 where a field allows it is given
# at the field.

# stamp: the time at which this sea state holds (the end of the measurement window for a wave radar, the
#        simulation time for a simulator).
# frame_id: the earth-fixed ENU frame in which mean_direction_from_rad is measured (e.g. "map").
std_msgs/Header header

# Significant wave height Hs = Hm0 = 4 * sqrt(m0) of the wave elevation spectrum [m]. >= 0.
float64 significant_wave_height_m

# Peak period Tp: the period at the maximum of the wave spectrum [s]. > 0.
float64 peak_period_s

# Mean direction the waves come FROM [rad], in the earth-fixed ENU frame of header.frame_id (REP-103):
# measured counter-clockwise from East (+x) towards North (+y), seen from above.
#   waves from the East = 0, from the North = pi/2, from the West = pi, from the South = -pi/2.
# Publishers wrap it to [-pi, pi); receivers accept any finite value and wrap it themselves.
# The nautical "from" direction (clockwise from North) is: nautical_from_rad = pi/2 - mean_direction_from_rad.
float64 mean_direction_from_rad

# Directional spreading exponent s [-] of the cos-2s spreading function, >= 0:
#   D(theta) = G(s) * cos^(2s)((theta - mean_direction_from_rad) / 2),
# with theta the direction a wave component comes from, theta - mean_direction_from_rad wrapped to
# (-pi, pi], and G(s) normalising D to an integral of 1.
#   0            = unknown: the receiver applies its own default spreading (0 does NOT mean isotropic).
#   about 10     = wind sea;  about 25 .. 75 = swell (Goda's values for s_max).
#   large        = long-crested (unidirectional) sea: use a large finite value such as 1000.
# +inf (and NaN) are not allowed: JSON-based bridges and tools cannot carry them. Use a large value.
float64 spreading_exponent

# JONSWAP peak enhancement factor gamma [-], >= 1: 1 = Pierson-Moskowitz, 3.3 = the mean JONSWAP value.
float64 jonswap_gamma

# Where this sea state comes from, e.g. "wave_radar", "simulator", "scenario".
string source

# One standard deviation of each estimated value, from an estimator that states its uncertainty (the wave
# estimator from the ship's motions, source "motions"): Hs [m], Tp [s], mean direction [rad], spreading
# exponent [-], gamma [-]. >= 0. 0 = not given (a wave radar or a scenario that states none, the simulator's
# true sea state): the value is taken as it is. Never NaN, like every float field here.
float64 significant_wave_height_sigma_m
float64 peak_period_sigma_s
float64 mean_direction_sigma_rad
float64 spreading_exponent_sigma
float64 jonswap_gamma_sigma

# Quality of the estimate: "" or "ok" = fine. Otherwise the estimator's quality code: "misfit" = the values
# are given but the fitted sea does not explain what was measured (not fit for a decision: the advisor says
# UNKNOWN). The other codes ("too_short", "too_calm", "gaps", ...) name why an estimator refused; it
# publishes no SeaState then (only /diagnostics), but a receiver treats any code other than "" and "ok" as
# not usable.
string quality
