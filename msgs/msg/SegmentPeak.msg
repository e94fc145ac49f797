# Peak deceleration of one body segment (or of the seat) over a crash run.

# Largest deceleration (-d2z/dt2, z positive downward: positive while the downward motion is
# braked) over the run [g, g = 9.80665 m/s^2].
float64 peak_deceleration
# Time of that peak [s] since the impact (t = 0 at the start of the crash pulse).
float64 time
