//! The one source of truth for every parameter of the seat/occupant/MR-damper study of
//! Choi & Wereley (2005), split by meaning:
//! - [`ModelConfig`]: the physical model, the paper's Table 1 plus the values its text gives
//!   (end-stop, free travel, λ1, λ2, F_max, τ, δ, the hydraulic damper); the only part exposed as
//!   `model.*` ROS parameters;
//! - [`Scenario`]: the load cases (the crash pulse, the vibration study) and the run window;
//! - [`Numerics`]: the integration step and the control period;
//! - [`Sensors`]: the rig's instruments (a drop tower's DAQ) and the state estimator's assumptions.
//!
//! [`Config`] holds all three as a user's TOML file does (any subset overridden; unknown keys
//! and out-of-range values refused naming the key). [`limits`] is the one table of ranges that
//! the file loader, the CLI and both nodes check against.
//!
//! Coordinates follow the paper: every displacement is positive downward (the direction of the
//! initial sink velocity); SI units throughout.

mod choice;
mod config;
mod flat;
pub mod limits;
mod model;
mod numerics;
mod occupant;
mod scenario;
mod sensors;
pub mod textfile;
mod validate;

pub use choice::{Choice, UnknownChoice};
pub use config::Config;
pub use limits::{Bound, Limit};
pub use model::*;
pub use numerics::Numerics;
pub use occupant::{Occupant, OccupantScale, HYBRID_III_50M_MASS, MASS_RANGE};
pub use scenario::{Crash, Gravity, PulsePreset, PulseShape, Scenario, Vibration};
pub use sensors::{Channel, EstimatorConfig, LightGate, Sensors, LIMITS as SENSOR_LIMITS};
pub use validate::{check_pulse, check_window, check_yield_force, limit, ConfigError, Named};

/// Standard gravity, m/s² (the g of every deceleration reported in g).
pub const G: f64 = 9.80665;
