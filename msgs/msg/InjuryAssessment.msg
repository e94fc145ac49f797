# Injury assessment of one finished crash run (published once, latched, when the run ends).
# Sign convention as in SeatState: z positive downward; a deceleration is -acceleration.

# stamp: simulation time at the end of the run, frame_id: "seat_base".
std_msgs/Header header
# Suspension of the run: "hydraulic", "passive-mr" or "semi-active" (the names the CLI and the
# plant's `suspension` parameter use).
string suspension
# v0: sink rate at impact [m/s], positive downward.
float64 sink_rate
# t_s: duration of the half-sine crash pulse (Eq. 8) [s].
float64 shock_duration

# Peak deceleration [g] and its time [s] since impact, of the seat (M1) ...
SegmentPeak seat
# ... of the pelvis (M2) ...
SegmentPeak pelvis
# ... of the upper torso (M3) ...
SegmentPeak upper_torso
# ... of the viscera (M4) ...
SegmentPeak viscera
# ... and of the head (M5).
SegmentPeak head

# Pelvis force M2 x peak |deceleration| [N]; thresholds 3.8 kN / 10 kN in the paper.
InjuryMeasure pelvis_force
# Upper torso force [N] at samples where the cervical spine is compressed (z5 - z3 >= 0); 4.0 / 7.4 kN.
InjuryMeasure upper_torso_compression
# Upper torso force [N] at samples where the cervical spine is in tension (z5 - z3 < 0); 1.6 / 3.3 kN.
InjuryMeasure upper_torso_tension
# Viscera force M4 x peak |deceleration| [N]; 1.0 / 2.5 kN.
InjuryMeasure viscera_force
# HIC15 (Eq. 31) of the head resultant acceleration in g [1]; 700 / 1000.
InjuryMeasure hic15
# Start t1 of the HIC15 window [s] since impact.
float64 hic15_t1
# End t2 of the HIC15 window [s] since impact (hic15_t2 - hic15_t1 <= 0.015 s).
float64 hic15_t2

# Largest suspension stroke z1 - z0 over the run [m], positive = seat moved toward the floor.
float64 max_stroke
# True if |z1 - z0| exceeded the end-stop clearance z_st during the run (bottoming out).
bool end_stop_hit
# Time of the first end-stop contact [s] since impact; NaN when end_stop_hit is false.
float64 end_stop_time

# Counters the plant keeps over the run (see YieldForceCommand), dimensionless counts:
# Commands received from the controller.
uint64 commands_received
# Commands rejected as invalid (non-finite or out-of-range force, unknown state_seq).
uint64 commands_rejected
# Commands that arrived after the plant step they answered had been taken.
uint64 commands_late
# Plant steps for which no command arrived in time.
uint64 commands_missing
# Times the plant switched to its fallback (passive) damper force for lack of commands.
uint64 fallback_activations
# True if the plant was still in fallback when the run ended.
bool fallback_active_at_end
