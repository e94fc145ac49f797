# One sample of the seat plant: the floor (excitation) and the seat (suspension output).
#
# Sign convention for every seat_msgs message (Choi & Wereley 2005): each displacement z_i is
# positive DOWNWARD, in the direction of the initial sink velocity v0; velocities and
# accelerations are its time derivatives, so a braking floor has a NEGATIVE acceleration
# (deceleration = -acceleration). This is NOT REP 103 (z up): convert at any boundary with
# standard geometry types. Positions are measured from the start position: the position at
# impact for a crash run, the static equilibrium (occupant seated) for a vibration run.
# Units are SI.

# stamp: simulation time of the sample (the /clock time), frame_id: "seat_base" (the floor mount).
std_msgs/Header header
# Sample counter of the plant, 0 for the first sample of a run, +1 per published sample.
uint64 seq

# z0: floor displacement [m], positive downward.
float64 floor_position
# dz0/dt: floor velocity [m/s], positive downward (v0 at impact).
float64 floor_velocity
# d2z0/dt2: floor acceleration [m/s^2], positive downward (negative while the crash pulse brakes it).
float64 floor_acceleration

# z1: seat (seat pan) displacement [m], positive downward. Stroke = seat_position - floor_position.
float64 seat_position
# dz1/dt: seat velocity [m/s], positive downward.
float64 seat_velocity
# d2z1/dt2: seat acceleration [m/s^2], positive downward.
float64 seat_acceleration
