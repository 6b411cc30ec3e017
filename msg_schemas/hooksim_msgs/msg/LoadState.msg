# The state of the load hanging from the crane (a point mass on a rope from the crane tip).
#
# Units are SI; angles in radians. Frames follow REP-103:
#   world     : the earth-fixed ENU frame (x East, y North, z Up), origin at the ship's centre of gravity (CG)
#               in calm-water equilibrium (the ship keeps station); header.frame_id (the simulator: "world").
#   base_link : the ship frame, origin at the ship's CG, x forward, y to port, z up (REP-103 body frame).
# Every float field is finite. Vectors are [x, y, z] in the named frame (std types are not used so that
# the package depends on std_msgs only; load/position carries the same point as a geometry_msgs/PointStamped).

# stamp: the (simulation) time of this state.
# frame_id: the earth-fixed ENU frame of position_world_m and velocity_world_m_s ("world").
std_msgs/Header header

# Position of the load's centre of mass in the world frame [m].
float64[3] position_world_m

# Velocity of the load in the world frame (absolute velocity, the "absolute" criterion) [m/s].
float64[3] velocity_world_m_s

# Position of the load's centre of mass relative to the ship's CG, in base_link axes [m].
float64[3] position_ship_m

# Velocity of the load relative to the ship (the time derivative of position_ship_m), in base_link axes
# (the "relative" criterion: lifting off the deck) [m/s].
float64[3] velocity_relative_ship_m_s

# Load swing angles of the rope relative to the ship [rad] (docs/conventions.md: the rope direction is
# R_ST (0, 0, -1) with R_ST = Ry(beta) Rx(alpha), in base_link axes):
#   alpha: athwartships swing, rotation about the ship's x axis; alpha > 0 swings the load to port (+y);
#   beta : fore-aft swing, rotation about the rotated y axis; beta > 0 swings the load aft (-x).
# alpha = beta = 0: the rope hangs along the ship's -z axis.
float64 alpha_rad
float64 beta_rad

# Rope tension [N], >= 0 (m g for a load hanging at rest in calm water).
float64 rope_tension_n
