//! # seat_sensors: the rig's instruments, simulated
//!
//! A drop tower does not measure the seat's state; it measures a carriage (floor) accelerometer,
//! a seat-pan accelerometer, a stroke sensor and a light gate, through a data-acquisition system.
//! [`Daq`] turns the plant's truth at every physics step into what those channels deliver: each
//! [`seat_config::Channel`] applies scale error, bias and white noise at the transducer, a two-pole
//! Butterworth anti-alias filter (run at the physics rate, the analog front end), saturation at
//! ±range, sampling at its own rate, quantisation to its bits, and a latency before the sample is
//! available. Pure and seeded: the same truth and seed give the same samples, bit for bit.
//!
//! Accelerometers report what a real one does: the specific force along the sensor's axis, REP 103
//! (z up): f = g - z̈ with the paper's z̈ positive downward, so +9.81 m/s² at rest or at a constant
//! sink rate, 0 in free fall. The stroke is z1 - z0 (compression positive), m.

mod channel;
mod daq;
mod filter;

pub use channel::AnalogChannel;
pub use daq::{ChannelId, Daq, SensorSample, Truth};
pub use filter::Butterworth2;

/// Why a DAQ cannot be built for a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensorError {
    #[error("sensors: `{key}` = {rate} Hz: 1/rate must be a whole number (>= 1) of physics steps of {step} s")]
    RateNotOnGrid { key: String, rate: f64, step: f64 },
    #[error(transparent)]
    Config(#[from] seat_config::ConfigError),
}

/// Specific force an accelerometer with its axis up reads for a downward acceleration `a_down`
/// (m/s²): REP 103, +g at rest.
pub fn specific_force_up(a_down: f64) -> f64 {
    seat_config::G - a_down
}
