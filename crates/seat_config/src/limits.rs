//! The one table of every quantity's allowed range: the model (Table 1), the scenario, the
//! numerics and the nodes' run settings. The TOML loader, the CLI's flags, both nodes' ROS
//! parameters and the engine check a value against the same entry, so a range cannot disagree
//! between two front ends. Ranges that involve two quantities are in [`crate::check_window`] and
//! [`crate::Config::validate`].

use crate::ConfigError;

/// One end of a range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Unbounded,
    Inclusive(f64),
    Exclusive(f64),
}
use Bound::{Exclusive as Excl, Inclusive as Incl, Unbounded as Free};

/// A quantity's unit, range and meaning. Every value must also be finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// Dotted config key (`crash.sink_rate`), or the run parameter's name for run-only settings.
    pub key: &'static str,
    /// SI unit ("" for a pure number).
    pub unit: &'static str,
    pub min: Bound,
    pub max: Bound,
    /// What it is, in the paper's terms (a parameter descriptor's description).
    pub description: &'static str,
}

impl Limit {
    const fn new(key: &'static str, unit: &'static str, min: Bound, max: Bound, description: &'static str) -> Self {
        Limit { key, unit, min, max, description }
    }

    /// True when `v` is finite and within the range.
    pub fn contains(&self, v: f64) -> bool {
        let lo = match self.min {
            Free => true,
            Incl(m) => v >= m,
            Excl(m) => v > m,
        };
        let hi = match self.max {
            Free => true,
            Incl(m) => v <= m,
            Excl(m) => v < m,
        };
        v.is_finite() && lo && hi
    }

    /// The range as a message shows it: `(0, 100] m/s`, `> 0 kg`, `finite`.
    pub fn allowed(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        let r = match (self.min, self.max) {
            (Free, Free) => return "finite".into(),
            (Incl(a), Free) => format!(">= {a}{unit}"),
            (Excl(a), Free) => format!("> {a}{unit}"),
            (Free, Incl(b)) => format!("<= {b}{unit}"),
            (Free, Excl(b)) => format!("< {b}{unit}"),
            (lo, hi) => {
                let (l, a) = match lo {
                    Incl(a) => ('[', a),
                    Excl(a) => ('(', a),
                    Free => unreachable!(),
                };
                let (h, b) = match hi {
                    Incl(b) => (']', b),
                    Excl(b) => (')', b),
                    Free => unreachable!(),
                };
                format!("{l}{a}, {b}{h}{unit}")
            }
        };
        format!("finite, {r}")
    }

    /// `v` if allowed, else an error naming `name` (the key as the caller's user knows it: a
    /// config key, a ROS parameter, a CLI flag) and the range.
    pub fn check(&self, name: &str, v: f64) -> Result<f64, ConfigError> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(ConfigError::OutOfRange { key: name.to_string(), value: v, allowed: self.allowed() })
        }
    }

    /// The numeric bounds (None where unbounded), for parameter descriptors.
    pub fn bounds(&self) -> (Option<f64>, Option<f64>) {
        let b = |x: Bound| match x {
            Free => None,
            Incl(v) | Excl(v) => Some(v),
        };
        (b(self.min), b(self.max))
    }
}

const POS: Bound = Excl(0.0);
const NONNEG: Bound = Incl(0.0);

// ---- The physical model (Table 1 and the text); keys as in [`crate::ModelConfig`]. ----
pub const MODEL: &[Limit] = &[
    Limit::new("seat.mass", "kg", POS, Free, "M1, seat mass (Table 1)"),
    Limit::new("spring.k1", "N/m", NONNEG, Free, "K1, coil spring of the suspension (Table 1)"),
    Limit::new("hydraulic.c1", "N*s/m", NONNEG, Free, "C1 of the passive hydraulic damper (text)"),
    Limit::new("mr_damper.c1", "N*s/m", NONNEG, Free, "C1, viscous part of the MR damper (Table 1)"),
    Limit::new("mr_damper.lambda1", "1/s", Free, Free, "lambda1 of the hysteresis model (Eq. 12)"),
    Limit::new("mr_damper.lambda2", "s/m", POS, Free, "lambda2 of the hysteresis model (Eq. 12)"),
    Limit::new("mr_damper.passive_yield_force", "N", NONNEG, Free, "F0 of the passive MR seat (<= max_yield_force)"),
    Limit::new("mr_damper.max_yield_force", "N", POS, Free, "F_max, saturation of the yield force"),
    Limit::new("mr_damper.tau", "s", POS, Free, "tau, first-order lag of the yield force (Eq. 32)"),
    Limit::new("cushion.k2c", "N/m", POS, Free, "K2c, seat cushion stiffness (Table 1)"),
    Limit::new("cushion.c2c", "N*s/m", NONNEG, Free, "C2c, seat cushion damping (Table 1)"),
    Limit::new("pelvis.mass", "kg", POS, Free, "M2, pelvis mass (Table 1)"),
    Limit::new("pelvis.k2_coefficient", "N/m^3", NONNEG, Free, "coefficient of the pelvis spring K2 (Eq. 9)"),
    Limit::new("pelvis.zeta", "", NONNEG, Free, "zeta2, pelvis damping ratio (Table 1)"),
    Limit::new("upper_torso.mass", "kg", POS, Free, "M3, upper torso mass (Table 1)"),
    Limit::new("upper_torso.k3_soft", "N/m", POS, Free, "K3 below the threshold (Eq. 10)"),
    Limit::new("upper_torso.k3_stiff", "N/m, N/m^2, N/m^3", Free, Free, "[a, b, c] of K3 = a + b*q + c*q^2 above the threshold (Eq. 10)"),
    Limit::new("upper_torso.k3_threshold", "m", POS, Free, "q threshold of Eq. 10"),
    Limit::new("upper_torso.zeta", "", NONNEG, Free, "zeta3, upper torso damping ratio (Table 1)"),
    Limit::new("viscera.mass", "kg", POS, Free, "M4, viscera mass (Table 1)"),
    Limit::new("viscera.k4", "N/m", NONNEG, Free, "K4, viscera stiffness (Table 1)"),
    Limit::new("viscera.zeta", "", NONNEG, Free, "zeta4, viscera damping ratio (Table 1)"),
    Limit::new("head.mass", "kg", POS, Free, "M5, head mass (Table 1)"),
    Limit::new("head.k5", "N/m", NONNEG, Free, "K5, neck stiffness (Table 1)"),
    Limit::new("head.zeta", "", NONNEG, Free, "zeta5, head damping ratio (Table 1)"),
    Limit::new("end_stop.free_travel", "m", POS, Free, "z_st, free stroke before the end-stop (Eq. 13)"),
    Limit::new("end_stop.k_linear", "N/m", NONNEG, Free, "linear end-stop coefficient (Eq. 13)"),
    Limit::new("end_stop.k_cubic", "N/m^3", NONNEG, Free, "cubic end-stop coefficient (Eq. 13)"),
    Limit::new("controller.delta_gain", "", NONNEG, Free, "delta of the uncertainty bound (Eq. 30)"),
];

// ---- The scenario. ----
pub const SINK_RATE: Limit = Limit::new("crash.sink_rate", "m/s", POS, Incl(100.0), "v0, initial sink rate of the crash pulse (Eq. 8)");
// The upper bound keeps a typo (30 instead of 0.030) from silently simulating nothing useful.
pub const PULSE_DURATION: Limit = Limit::new("crash.duration", "s", POS, Incl(1.0), "t_s, half-sine crash pulse duration (Eq. 8)");
pub const RUN_DURATION: Limit = Limit::new("crash.run_duration", "s", POS, Incl(3600.0), "simulated length of a run");
pub const VIBRATION_AMPLITUDE: Limit =
    Limit::new("vibration.amplitude", "m", POS, Incl(0.5), "A of the floor displacement z0 = A sin(2 pi f t)");
pub const SETTLE_TIME: Limit =
    Limit::new("vibration.settle_time", "s", NONNEG, Incl(600.0), "start transient left out of a transmissibility");
pub const MEASURE_CYCLES: Limit =
    Limit::new("vibration.measure_cycles", "", Incl(1.0), Incl(1000.0), "whole cycles a transmissibility is measured over");
pub const SETTLE_TOLERANCE: Limit = Limit::new(
    "vibration.settle_tolerance",
    "",
    NONNEG,
    Incl(1.0),
    "largest difference between the measurement halves' transmissibilities of a settled point",
);
// 100 Hz: five times the paper's range, and still 100 RK4 steps per cycle at the default step.
pub const VIBRATION_FREQUENCY: Limit = Limit::new("vibration_frequency", "Hz", POS, Incl(100.0), "f of z0 = A sin(2 pi f t)");

// ---- The numerics. ----
pub const TIME_STEP: Limit = Limit::new("numerics.time_step", "s", POS, Incl(1e-3), "fixed RK4 step of the physics");
pub const CONTROL_PERIOD: Limit =
    Limit::new("numerics.control_period", "s", POS, Incl(0.1), "control period, F0 held in between (a whole multiple of the step)");
pub const VIBRATION_TIME_STEP: Limit = Limit::new("numerics.vibration_time_step", "s", POS, Incl(1e-3), "fixed RK4 step of vibration runs");
// 0.1 ms: a faster wall-clock loop would measure the machine, not the seat.
pub const REALTIME_PERIOD: Limit =
    Limit::new("realtime_period", "s", Incl(1e-4), Incl(0.1), "wall-clock control period of a real-time run (whole multiple of the step)");

// ---- The plant's run supervision (node only). ----
pub const COMMAND_TIMEOUT: Limit =
    Limit::new("command_timeout", "s", POS, Incl(60.0), "real time: fall back after this long without a valid command (wall clock)");
pub const LOCKSTEP_TIMEOUT: Limit = Limit::new(
    "lockstep_timeout",
    "s",
    POS,
    Incl(60.0),
    "lockstep: wait this long for the answer to a state before falling back (wall clock)",
);
pub const DISCOVERY_SETTLE: Limit =
    Limit::new("discovery_settle", "s", NONNEG, Incl(60.0), "wait after the controller matched before the first state");
/// The controller's input contract (mr_controller_node).
pub const STAMP_TOLERANCE: Limit = Limit::new(
    "stamp_tolerance",
    "s",
    NONNEG,
    Incl(1.0),
    "a state stamped before the newest by up to this much is jitter (answered); further back starts a new run",
);
pub const COMMAND_DELAY: Limit = Limit::new(
    "command_delay",
    "s",
    NONNEG,
    Incl(1.0),
    "lockstep: transport delay injected into the physics (a command takes effect this long after its state)",
);
pub const STARTUP_TIMEOUT: Limit =
    Limit::new("startup_timeout", "s", NONNEG, Incl(3600.0), "wait at most this long for a controller to match");
pub const FALLBACK_SHARE: Limit = Limit::new(
    "max_fallback_share",
    "",
    NONNEG,
    Incl(1.0),
    "a controlled run with more of its periods on the fail-safe than this fails (exit 1); a run never answered always fails",
);
pub const CLOCK_PERIOD: Limit = Limit::new(
    "clock_period",
    "s",
    NONNEG,
    Incl(1.0),
    "sim time between two /clock messages (0: every control period); a sim-time listener needs no more than its own rate",
);
pub const RECORD_PERIOD: Limit = Limit::new(
    "record_period",
    "s",
    NONNEG,
    Incl(1.0),
    "sim time between two CSV rows (0: every physics step); the MCAP keeps every message",
);
/// Checked against [0, mr_damper.max_yield_force] as well.
pub const YIELD_FORCE: Limit =
    Limit::new("yield_force", "N", NONNEG, Free, "a yield-force magnitude F0, at most mr_damper.max_yield_force");

// ---- The rig's instruments and the estimator ([`crate::Sensors`]); keys per channel table. ----
pub const SENSOR_RATE: Limit = Limit::new("sensors.<channel>.rate", "Hz", Incl(10.0), Incl(1e6), "samples per second of a DAQ channel");
pub const NOISE_DENSITY: Limit =
    Limit::new("sensors.<channel>.noise_density", "unit/sqrt(Hz)", NONNEG, Free, "white-noise density at the transducer (one-sided)");
pub const SENSOR_BIAS: Limit = Limit::new("sensors.<channel>.bias", "unit", Free, Free, "offset added to every reading");
pub const SCALE_ERROR: Limit =
    Limit::new("sensors.<channel>.scale_error", "", Incl(-0.5), Incl(0.5), "sensitivity error: reading = (1 + e) truth + bias + noise");
pub const SENSOR_RANGE: Limit =
    Limit::new("sensors.<channel>.range", "unit", POS, Free, "full scale +-range; beyond it the reading saturates");
pub const RESOLUTION_BITS: Limit =
    Limit::new("sensors.<channel>.resolution_bits", "bit", Incl(1.0), Incl(32.0), "converter resolution over [-range, range]");
pub const ANTIALIAS_CUTOFF: Limit =
    Limit::new("sensors.<channel>.antialias_cutoff", "Hz", POS, Free, "-3 dB frequency of the two-pole Butterworth anti-alias filter");
pub const SENSOR_LATENCY: Limit =
    Limit::new("sensors.<channel>.latency", "s", NONNEG, Incl(0.1), "acquisition to availability at the bridge");
pub const PRE_TRIGGER: Limit = Limit::new("sensors.pre_trigger", "s", NONNEG, Incl(10.0), "DAQ record before impact (biases, rest stroke)");
pub const GATE_NOISE: Limit = Limit::new("sensors.impact_velocity.noise", "m/s", NONNEG, Incl(10.0), "1-sigma error of the light gate");
pub const GATE_BIAS: Limit =
    Limit::new("sensors.impact_velocity.bias", "m/s", Incl(-10.0), Incl(10.0), "systematic error of the light gate");
pub const PRE_IMPACT_ACCELERATION: Limit = Limit::new(
    "sensors.estimator.pre_impact_acceleration",
    "m/s^2",
    Incl(0.0),
    Incl(20.0),
    "true downward acceleration before impact: 0 at a constant sink rate, 9.80665 in free fall",
);
pub const ACCELERATION_NOISE: Limit = Limit::new(
    "sensors.estimator.acceleration_noise",
    "m/s^2/sqrt(Hz)",
    POS,
    Free,
    "estimator: process noise of the seat acceleration input",
);
pub const STROKE_NOISE: Limit = Limit::new("sensors.estimator.stroke_noise", "m", POS, Free, "estimator: stroke measurement noise, rms");
/// The controller's fallback when no light-gate message came (`impact_velocity` parameter).
pub const IMPACT_VELOCITY: Limit = Limit::new(
    "impact_velocity",
    "m/s",
    NONNEG,
    Incl(100.0),
    "impact velocity v0 when no light-gate message arrives (downward positive; 0 = unset)",
);

/// Most physics steps one run may record (25 f64 each: 10 M steps = 2 GB). More is refused
/// before the run starts, naming the run length and the step, instead of aborting on allocation.
pub const MAX_RECORDED_STEPS: f64 = 1e7;

/// Every limit outside the model table: the scenario, the numerics, the nodes' run settings.
pub const OTHER: [&Limit; 22] = [
    &SINK_RATE,
    &PULSE_DURATION,
    &RUN_DURATION,
    &VIBRATION_AMPLITUDE,
    &SETTLE_TIME,
    &MEASURE_CYCLES,
    &SETTLE_TOLERANCE,
    &VIBRATION_FREQUENCY,
    &TIME_STEP,
    &CONTROL_PERIOD,
    &VIBRATION_TIME_STEP,
    &REALTIME_PERIOD,
    &COMMAND_TIMEOUT,
    &LOCKSTEP_TIMEOUT,
    &DISCOVERY_SETTLE,
    &STARTUP_TIMEOUT,
    &YIELD_FORCE,
    &COMMAND_DELAY,
    &STAMP_TOLERANCE,
    &FALLBACK_SHARE,
    &CLOCK_PERIOD,
    &RECORD_PERIOD,
];

/// The model entry for a dotted key.
pub fn model(key: &str) -> Option<&'static Limit> {
    MODEL.iter().find(|l| l.key == key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_range_holds_exactly_at_its_edges() {
        // Each found again by its key, once.
        for l in OTHER {
            assert_eq!(crate::limit(l.key), Some(l), "{}", l.key);
        }
        for l in crate::SENSOR_LIMITS {
            assert_eq!(crate::limit(l.key), Some(l), "{}", l.key);
        }
        let all: Vec<&Limit> = MODEL.iter().chain(OTHER).chain(crate::SENSOR_LIMITS).collect();
        assert_eq!(all.len(), MODEL.len() + 22 + 15);
        for l in all {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert!(!l.contains(bad), "{} takes {bad}", l.key);
            }
            match l.min {
                Incl(a) => assert!(l.contains(a) && !l.contains(a.next_down()), "{} at its minimum {a}", l.key),
                Excl(a) => assert!(!l.contains(a) && l.contains(a.next_up()), "{} at its minimum {a}", l.key),
                Free => assert!(l.contains(-1e300), "{}", l.key),
            }
            match l.max {
                Incl(b) => assert!(l.contains(b) && !l.contains(b.next_up()), "{} at its maximum {b}", l.key),
                Excl(b) => assert!(!l.contains(b) && l.contains(b.next_down()), "{} at its maximum {b}", l.key),
                Free => assert!(l.contains(1e300), "{}", l.key),
            }
        }
    }

    #[test]
    fn ranges_print_and_check() {
        assert_eq!(SINK_RATE.allowed(), "finite, (0, 100] m/s");
        assert_eq!(model("seat.mass").unwrap().allowed(), "finite, > 0 kg");
        assert_eq!(model("mr_damper.lambda1").unwrap().allowed(), "finite");
        assert_eq!(REALTIME_PERIOD.allowed(), "finite, [0.0001, 0.1] s");
        assert!(SINK_RATE.contains(100.0) && !SINK_RATE.contains(0.0) && !SINK_RATE.contains(f64::NAN));
        let e = SINK_RATE.check("sink_rate", -1.0).unwrap_err().to_string();
        assert!(e.contains("`sink_rate` = -1") && e.contains("(0, 100] m/s"), "{e}");
    }
}
