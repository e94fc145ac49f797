//! The scenario: what excites the seat and for how long. Not the paper's physics (that is
//! [`crate::ModelConfig`]) but the paper's load cases: the crash pulse of Eq. 8 and the
//! vibration study of Fig. 3.

use serde::{Deserialize, Serialize};

/// Both load cases; a run uses one of them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub crash: Crash,
    pub vibration: Vibration,
}

/// Whether weight acts on the masses (Eqs. 1-5 contain none); see MODEL-NOTES.md.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Gravity {
    /// No weight, as Eqs. 1-5 are written (reproduces the paper's shock results).
    None,
    /// Weight M_i·g on every mass, starting from static equilibrium, displacements measured from
    /// that equilibrium (as a rig's sensors are zeroed with the occupant seated).
    Static,
}

impl Gravity {
    pub fn name(self) -> &'static str {
        match self {
            Gravity::None => "none",
            Gravity::Static => "static",
        }
    }

    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "none" => Some(Gravity::None),
            "static" => Some(Gravity::Static),
            _ => None,
        }
    }
}

/// The crash pulse of Eq. 8 and the run it drives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Crash {
    /// v0, initial sink rate, m/s.
    pub sink_rate: f64,
    /// t_s, half-sine duration, s.
    pub duration: f64,
    /// Length of the simulated run, s.
    pub run_duration: f64,
    pub gravity: Gravity,
}
impl Default for Crash {
    fn default() -> Self {
        Self { sink_rate: 6.71, duration: 0.030, run_duration: 0.15, gravity: Gravity::None }
    }
}

/// The sinusoidal vibration study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Vibration {
    /// Displacement amplitude A of z0 = A sin(2πft), m (25.4 mm).
    pub amplitude: f64,
    pub gravity: Gravity,
    /// Time allowed for the start transient to die out before measuring, s (at least 2 cycles).
    pub settle_time: f64,
    /// Whole cycles over which the steady-state rms is measured.
    pub measure_cycles: u32,
}
impl Default for Vibration {
    fn default() -> Self {
        Self { amplitude: 0.0254, gravity: Gravity::Static, settle_time: 3.0, measure_cycles: 4 }
    }
}
