# The controller's answer to one SeatState: the MR damper yield force to apply.
# Forces are in newtons; a yield force is a magnitude (>= 0): the damper force opposes the
# relative seat-floor velocity whatever the sign (semi-active, it cannot push).

# stamp: the controller's time when the command was computed, frame_id: "seat_base".
std_msgs/Header header
# seq of the SeatState this command answers; the plant uses it to detect late or missing commands.
uint64 state_seq
# u_p: the control law's desired force clipped to [0, F_max] [N].
float64 desired_force
# u_pf: u_p after the first-order lag (tau = 10 ms) [N]; what the damper applies as F0 (Eq. 12).
float64 yield_force
