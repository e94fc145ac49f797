# Absolute accelerations of the seat and of the occupant's lumped masses at one plant sample.
# Accelerations in m/s^2, positive DOWNWARD (the paper's z, see SeatState); a deceleration in g
# is -acceleration / 9.80665.

# stamp: simulation time of the sample, same as the SeatState with the same seq; frame_id: "seat_base".
std_msgs/Header header
# seq of the plant sample these accelerations belong to (equals SeatState.seq).
uint64 seq

# d2z1/dt2: seat (mass M1) acceleration [m/s^2], positive downward.
float64 seat_acceleration
# d2z2/dt2: pelvis (M2) acceleration [m/s^2], positive downward.
float64 pelvis_acceleration
# d2z3/dt2: upper torso (M3) acceleration [m/s^2], positive downward.
float64 upper_torso_acceleration
# d2z4/dt2: viscera (M4) acceleration [m/s^2], positive downward.
float64 viscera_acceleration
# d2z5/dt2: head (M5) acceleration [m/s^2], positive downward.
float64 head_acceleration
