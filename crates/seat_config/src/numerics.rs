//! How the model is integrated and sampled: numerical choices, not the paper's physics.

use serde::{Deserialize, Serialize};

/// Steps and periods, s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Fixed RK4 step of crash runs, s (must divide the control period and t_s).
    pub time_step: f64,
    /// Control period of the offline closed loop and the lockstep pair (zero-order hold
    /// between samples), s; a whole multiple of `time_step`.
    pub control_period: f64,
    /// Physics step of vibration runs, s.
    pub vibration_time_step: f64,
}
impl Default for Numerics {
    fn default() -> Self {
        Self {
            // 0.1 ms: halving it moves no reported 6.71 m/s peak by more than 0.02% (seat_sim's
            // convergence test), and it divides t_s = 30 ms and the control period.
            time_step: 1e-4,
            // 0.1 ms: the closed loop then matches the continuous law to < 0.1% in every reported
            // peak (the convergence test; 1 ms moves the seat peak by 0.8%). The node pair's
            // real-time mode runs at its own rate (1 kHz by default).
            control_period: 1e-4,
            // 0.1 ms, as the control period: 0.2 ms would do for the passive seats (< 0.1%
            // change) but moves the semi-active seat's transmissibility by 1.2% (5 Hz), because
            // the near-bang-bang law then switches on a coarser grid.
            vibration_time_step: 1e-4,
        }
    }
}
