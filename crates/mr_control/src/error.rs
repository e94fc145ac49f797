//! Errors of the control law.

use thiserror::Error;

/// Everything that can go wrong when evaluating or configuring the controller.
///
/// Every variant names the offending field, so a log line is enough to find the bad
/// input; nothing in this crate panics on bad measurements.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum ControlError {
    /// A measurement or time stamp was NaN or infinite.
    #[error("{field} must be finite, got {value}")]
    NonFinite {
        /// Name of the field (`seat_position`, `seat_velocity`, `floor_position`,
        /// `floor_velocity`, `time`, `input`).
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A time stamp earlier than the previously accepted one.
    #[error("time went backwards: previous accepted stamp {previous} s, now {now} s (stamps must be non-decreasing)")]
    TimeWentBackwards {
        /// Previously accepted stamp, s.
        previous: f64,
        /// Rejected stamp, s.
        now: f64,
    },
    /// A parameter outside its allowed range.
    #[error("invalid parameter {name} = {value}: allowed {allowed}")]
    InvalidParameter {
        /// Parameter name as in the configuration (`tau`, `f_max`, `k1`, ...).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Human-readable allowed range.
        allowed: &'static str,
    },
}
