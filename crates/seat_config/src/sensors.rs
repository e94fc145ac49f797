//! The rig's instruments as a drop-tower data-acquisition system has them: two
//! accelerometers (carriage/floor and seat pan), a stroke sensor and a light gate for the impact
//! velocity, plus what the controller's state estimator assumes about them. Not the paper's
//! physics: a measurement chain in front of its controller. `seat_sensors` simulates it,
//! `seat_estimator` inverts it.
//!
//! Defaults are a typical crash-test DAQ (the README's "Rig sensing" section says why each value):
//! piezoresistive ±500 g crash accelerometers (Endevco 7264-class), a string potentiometer,
//! 16-bit converters behind a two-pole anti-alias filter at a fifth of the sample rate, 10 kHz per
//! channel (SAE J211's rate for CFC 1000 channels), 0.2 ms from acquisition to the bridge.

use serde::{Deserialize, Serialize};

use crate::limits::{self, Limit};
use crate::ConfigError;

/// One analog channel: a transducer, its conditioning and its converter. A file's partial
/// `[sensors.<channel>]` table is merged onto that channel's own default (see `Config`), so
/// there is no one default for every channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Channel {
    /// Samples per second, Hz; 1/rate must be a whole number of physics steps.
    pub rate: f64,
    /// White-noise density at the transducer, unit/√Hz (one-sided).
    pub noise_density: f64,
    /// Offset added to every reading, unit (the zero drift left after the DAQ's own zeroing).
    pub bias: f64,
    /// Sensitivity error: reading = (1 + scale_error) * truth + bias + noise.
    pub scale_error: f64,
    /// Full scale ±range, unit; a reading beyond it saturates (clips) as a real converter does.
    pub range: f64,
    /// Converter resolution over the span [-range, range], bits.
    pub resolution_bits: u32,
    /// −3 dB frequency of the two-pole Butterworth anti-alias filter, Hz (< rate / 2).
    pub antialias_cutoff: f64,
    /// Acquisition to availability at the controller's bridge, s (buffering, not DDS).
    pub latency: f64,
}

impl Channel {
    /// A ±500 g crash accelerometer on a 16-bit, 10 kHz channel (REP 103 specific force, m/s²).
    pub fn crash_accelerometer(scale_error: f64) -> Self {
        Channel {
            rate: 10_000.0,
            // 0.5 mg/√Hz: 0.024 g rms over the filter's band, a 500 g sensor's floor.
            noise_density: 0.005,
            // 50 mg of zero drift after zeroing (estimated away before impact).
            bias: 0.5,
            scale_error,
            range: 500.0 * crate::G,
            resolution_bits: 16,
            antialias_cutoff: 2_000.0,
            latency: 2e-4,
        }
    }

    /// A string potentiometer over ±0.5 m on a 16-bit, 10 kHz channel (m).
    pub fn string_potentiometer() -> Self {
        Channel {
            rate: 10_000.0,
            // 2 µm/√Hz: 0.1 mm rms over the filter's band.
            noise_density: 2e-6,
            // 1 mm zero offset (the rest reading is taken before impact).
            bias: 1e-3,
            // 0.2 %: a string potentiometer's linearity.
            scale_error: 0.002,
            range: 0.5,
            resolution_bits: 16,
            antialias_cutoff: 2_000.0,
            latency: 2e-4,
        }
    }

    /// Every range, then the filter below Nyquist; `name` is the channel's config table.
    pub fn validate(&self, name: &str) -> Result<(), ConfigError> {
        let key = |f: &str| format!("sensors.{name}.{f}");
        limits::SENSOR_RATE.check(&key("rate"), self.rate)?;
        limits::NOISE_DENSITY.check(&key("noise_density"), self.noise_density)?;
        limits::SENSOR_BIAS.check(&key("bias"), self.bias)?;
        limits::SCALE_ERROR.check(&key("scale_error"), self.scale_error)?;
        limits::SENSOR_RANGE.check(&key("range"), self.range)?;
        limits::RESOLUTION_BITS.check(&key("resolution_bits"), self.resolution_bits as f64)?;
        limits::ANTIALIAS_CUTOFF.check(&key("antialias_cutoff"), self.antialias_cutoff)?;
        limits::SENSOR_LATENCY.check(&key("latency"), self.latency)?;
        if self.antialias_cutoff >= self.rate / 2.0 {
            return Err(ConfigError::Conflict {
                keys: [key("antialias_cutoff"), key("rate")],
                why: format!(
                    "the anti-alias filter at {} Hz must be below half the sample rate ({} Hz)",
                    self.antialias_cutoff,
                    self.rate / 2.0
                ),
            });
        }
        Ok(())
    }

    /// Sample period 1/rate, s.
    pub fn period(&self) -> f64 {
        1.0 / self.rate
    }

    /// The standard deviation of the noise over the anti-alias filter's band (a two-pole
    /// Butterworth's noise bandwidth is π/(2√2)·f_c ≈ 1.11 f_c), unit rms.
    pub fn noise_rms(&self) -> f64 {
        self.noise_density * (std::f64::consts::PI / (2.0 * std::f64::consts::SQRT_2) * self.antialias_cutoff).sqrt()
    }
}

/// The light gate timing the carriage just before impact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LightGate {
    /// 1-σ error of the measured impact velocity, m/s (two beams 50 mm apart timed to 10 µs).
    pub noise: f64,
    /// Systematic error, m/s.
    pub bias: f64,
}

impl Default for LightGate {
    fn default() -> Self {
        LightGate { noise: 0.02, bias: 0.0 }
    }
}

/// What the state estimator assumes (mr_controller_node's `input:=sensors`, seat_studies).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimatorConfig {
    /// True downward acceleration of floor and seat before impact, m/s²: 0 for the paper's
    /// constant sink rate (the accelerometers then read +1 g), g for a carriage in free fall on a
    /// drop tower (they read 0). The accelerometer biases are the pre-impact mean minus this.
    pub pre_impact_acceleration: f64,
    /// Process-noise density of the seat's acceleration input, (m/s²)/√Hz: the trust in the seat
    /// accelerometer against the stroke sensor (larger = the stroke corrects faster).
    pub acceleration_noise: f64,
    /// Measurement noise the stroke correction assumes, m rms.
    pub stroke_noise: f64,
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        EstimatorConfig { pre_impact_acceleration: 0.0, acceleration_noise: 2.0, stroke_noise: 2e-4 }
    }
}

/// The DAQ: its channels, how long it records before the trigger (t = 0 at impact), its seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sensors {
    /// Pre-trigger record, s: samples before impact, for the biases and the rest stroke.
    pub pre_trigger: f64,
    /// Seed of every channel's noise (a run is reproducible bit for bit).
    pub seed: u64,
    /// On the floor (carriage), z up: specific force, m/s².
    pub floor_accelerometer: Channel,
    /// On the seat pan, z up: specific force, m/s².
    pub seat_accelerometer: Channel,
    /// Seat-pan stroke z1 - z0 (compression positive), m.
    pub stroke: Channel,
    pub impact_velocity: LightGate,
    pub estimator: EstimatorConfig,
}

impl Default for Sensors {
    fn default() -> Self {
        Sensors {
            pre_trigger: 0.05,
            seed: 1,
            // Calibration within ±0.5 %, the two of opposite sign (the worst pairing for the
            // seat's velocity relative to the floor).
            floor_accelerometer: Channel::crash_accelerometer(0.005),
            seat_accelerometer: Channel::crash_accelerometer(-0.005),
            stroke: Channel::string_potentiometer(),
            impact_velocity: LightGate::default(),
            estimator: EstimatorConfig::default(),
        }
    }
}

impl Sensors {
    pub fn validate(&self) -> Result<(), ConfigError> {
        limits::PRE_TRIGGER.check("sensors.pre_trigger", self.pre_trigger)?;
        self.floor_accelerometer.validate("floor_accelerometer")?;
        self.seat_accelerometer.validate("seat_accelerometer")?;
        self.stroke.validate("stroke")?;
        limits::GATE_NOISE.check("sensors.impact_velocity.noise", self.impact_velocity.noise)?;
        limits::GATE_BIAS.check("sensors.impact_velocity.bias", self.impact_velocity.bias)?;
        let e = &self.estimator;
        limits::PRE_IMPACT_ACCELERATION.check("sensors.estimator.pre_impact_acceleration", e.pre_impact_acceleration)?;
        limits::ACCELERATION_NOISE.check("sensors.estimator.acceleration_noise", e.acceleration_noise)?;
        limits::STROKE_NOISE.check("sensors.estimator.stroke_noise", e.stroke_noise)?;
        Ok(())
    }
}

/// The entries of the sensor table (for descriptors and the every-range test).
pub const LIMITS: [&Limit; 15] = [
    &limits::SENSOR_RATE,
    &limits::NOISE_DENSITY,
    &limits::SENSOR_BIAS,
    &limits::SCALE_ERROR,
    &limits::SENSOR_RANGE,
    &limits::RESOLUTION_BITS,
    &limits::ANTIALIAS_CUTOFF,
    &limits::SENSOR_LATENCY,
    &limits::PRE_TRIGGER,
    &limits::GATE_NOISE,
    &limits::GATE_BIAS,
    &limits::PRE_IMPACT_ACCELERATION,
    &limits::ACCELERATION_NOISE,
    &limits::STROKE_NOISE,
    &limits::IMPACT_VELOCITY,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_name_their_key() {
        Sensors::default().validate().unwrap();
        let mut s = Sensors::default();
        s.seat_accelerometer.antialias_cutoff = 6_000.0;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("sensors.seat_accelerometer.antialias_cutoff") && e.contains("sensors.seat_accelerometer.rate"), "{e}");
        let mut s = Sensors::default();
        s.stroke.noise_density = f64::NAN;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("sensors.stroke.noise_density") && e.contains(">= 0"), "{e}");
    }

    #[test]
    fn noise_over_the_band_is_what_the_readme_says() {
        // 0.005 m/s²/√Hz over 1.11 * 2 kHz: 0.236 m/s² = 0.024 g rms.
        let rms = Channel::crash_accelerometer(0.0).noise_rms();
        assert!((rms - 0.2360).abs() < 1e-3, "{rms}");
    }
}
