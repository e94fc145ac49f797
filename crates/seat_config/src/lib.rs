//! The one source of truth for every parameter of the seat/occupant/MR-damper model of
//! Choi & Wereley (2005). `ModelConfig::default()` is the paper's Table 1 plus the values its text
//! gives (end-stop, free travel, λ1, λ2, F_max, τ, the hydraulic damper, the crash pulse and the
//! vibration amplitude). A user's TOML file overrides any subset (`ModelConfig::from_toml_str`);
//! unknown keys and out-of-range values are refused with an error naming the key and its range.
//!
//! Coordinates follow the paper: every displacement is positive downward (the direction of the
//! initial sink velocity); SI units throughout.

mod flat;
mod model;
mod validate;

pub use model::*;
pub use validate::ConfigError;

/// Standard gravity, m/s² (the g of every deceleration reported in g).
pub const G: f64 = 9.80665;
