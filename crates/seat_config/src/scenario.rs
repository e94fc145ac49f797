//! The scenario: what excites the seat and for how long. Not the paper's physics (that is
//! [`crate::ModelConfig`]) but the paper's load cases: the crash pulse of Eq. 8 and the
//! vibration study of Fig. 3.

use serde::{Deserialize, Serialize};

use crate::Choice;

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

impl Choice for Gravity {
    const ALL: &'static [Self] = &[Gravity::None, Gravity::Static];
    fn name(self) -> &'static str {
        match self {
            Gravity::None => "none",
            Gravity::Static => "static",
        }
    }
}
crate::choice_from_str!(Gravity);

impl Gravity {
    pub fn name(self) -> &'static str {
        Choice::name(self)
    }

    pub fn from_name(s: &str) -> Option<Self> {
        Self::parse(s).ok()
    }
}

/// The shape of the floor's deceleration pulse; either takes the floor from the sink rate v0 to
/// rest in `duration` (Δv = v0), so the floor travels v0·duration/2 in both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PulseShape {
    /// Eq. 8: a half-sine, peak π·v0/(2 t_s) at t_s/2 (the paper's).
    #[default]
    HalfSine,
    /// A symmetric triangle, peak 2·v0/t_s at t_s/2: the certification pulses' idealised form
    /// (14 CFR 27.562 / 29.562, MIL-S-58095A: see [`PulsePreset`]).
    Triangle,
}

impl Choice for PulseShape {
    const ALL: &'static [Self] = &[PulseShape::HalfSine, PulseShape::Triangle];
    fn name(self) -> &'static str {
        match self {
            PulseShape::HalfSine => "half_sine",
            PulseShape::Triangle => "triangle",
        }
    }
}
crate::choice_from_str!(PulseShape);

impl PulseShape {
    pub fn name(self) -> &'static str {
        Choice::name(self)
    }

    pub fn from_name(s: &str) -> Option<Self> {
        Self::parse(s).ok()
    }

    /// Peak floor deceleration of a pulse of sink rate v0 and duration t, m/s².
    pub fn peak_deceleration(self, v0: f64, t: f64) -> f64 {
        match self {
            PulseShape::HalfSine => std::f64::consts::PI * v0 / (2.0 * t),
            PulseShape::Triangle => 2.0 * v0 / t,
        }
    }
}

/// The named crash pulses: the paper's and the vertical seat tests a crew seat is certified
/// against, each as (shape, Δv = v0, duration). The triangles are the standards' minimum
/// pulses idealised as isosceles triangles (peak at half the duration).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PulsePreset {
    /// Choi & Wereley (2005) Eq. 8: half-sine, 6.71 m/s (22 ft/s), 30 ms (35.8 g peak).
    Paper,
    /// 14 CFR 27.562(b)(1) / 29.562(b)(1), rotorcraft emergency landing, test 1: Δv not less than
    /// 30 ft/s (9.144 m/s), peak floor deceleration at least 30 g reached within 0.031 s. As a
    /// triangle peaking at 31 ms: duration 62 ms, peak 2·9.144/0.062 = 295 m/s² = 30.1 g. The
    /// rule applies it along an impact vector 30° from the seat's vertical (fuselage pitched
    /// 60°); applied here wholly along the spine, which bounds the vertical component from above
    /// (cos 30° = 0.866 of it would act along a pitched seat's spine).
    Cfr27_562,
    /// MIL-S-58095A (AV), the US Army crashworthy crew seat's vertical dynamic test, as quoted
    /// by the Aircraft Crash Survival Design Guide (USARTL-TR-89-22, vol. IV) and Desjardins
    /// (2006, J. AHS 51(2)): triangular, 48 g peak, Δv 50 ft/s (15.24 m/s): duration
    /// 2·15.24/(48 g) = 64.7 ms.
    MilS58095a,
}

impl Choice for PulsePreset {
    const ALL: &'static [Self] = &PulsePreset::ALL;
    fn name(self) -> &'static str {
        match self {
            PulsePreset::Paper => "paper",
            PulsePreset::Cfr27_562 => "14cfr27.562",
            PulsePreset::MilS58095a => "mil-s-58095a",
        }
    }
}
crate::choice_from_str!(PulsePreset);

impl PulsePreset {
    pub const ALL: [PulsePreset; 3] = [PulsePreset::Paper, PulsePreset::Cfr27_562, PulsePreset::MilS58095a];

    pub fn name(self) -> &'static str {
        Choice::name(self)
    }

    pub fn from_name(s: &str) -> Option<Self> {
        Self::parse(s).ok()
    }

    /// (shape, v0 m/s, duration s).
    pub fn pulse(self) -> (PulseShape, f64, f64) {
        const FT: f64 = 0.3048;
        match self {
            PulsePreset::Paper => (PulseShape::HalfSine, 6.71, 0.030),
            PulsePreset::Cfr27_562 => (PulseShape::Triangle, 30.0 * FT, 0.062),
            PulsePreset::MilS58095a => (PulseShape::Triangle, 50.0 * FT, 2.0 * 50.0 * FT / (48.0 * crate::G)),
        }
    }

    /// This preset's pulse in a crash scenario (the run window and gravity are kept).
    pub fn apply(self, crash: &mut Crash) {
        let (shape, v0, t) = self.pulse();
        (crash.pulse_shape, crash.sink_rate, crash.duration) = (shape, v0, t);
    }
}

/// The crash pulse of Eq. 8 and the run it drives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Crash {
    /// v0, initial sink rate, m/s.
    pub sink_rate: f64,
    /// t_s, the pulse's duration, s.
    pub duration: f64,
    /// half_sine (Eq. 8, the default) or triangle.
    pub pulse_shape: PulseShape,
    /// Length of the simulated run, s. The default 0.3 s holds the whole event: the pulse, the
    /// bottoming, the occupant's rebound (cervical tension peaks near 0.18 s) and its lift-off.
    /// Without weight (Eqs. 1-5) the rebounded occupant leaves the cushion at ~5 m/s and never
    /// returns, so "until at rest" would never end; every reported peak is the same at 0.3 and
    /// 0.5 s (seat_studies' whole-event test). The paper's figures stop at 0.15 s.
    pub run_duration: f64,
    pub gravity: Gravity,
}
impl Default for Crash {
    fn default() -> Self {
        Self { sink_rate: 6.71, duration: 0.030, pulse_shape: PulseShape::HalfSine, run_duration: 0.3, gravity: Gravity::None }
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
    /// A point has settled when the transmissibilities of the measurement's two halves differ
    /// by at most this fraction (every segment); above it the point is flagged `settled: false`.
    pub settle_tolerance: f64,
}
impl Default for Vibration {
    fn default() -> Self {
        Self { amplitude: 0.0254, gravity: Gravity::Static, settle_time: 3.0, measure_cycles: 4, settle_tolerance: 0.01 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_meet_their_standards() {
        let g = crate::G;
        // 14 CFR 27.562(b)(1): Δv >= 30 ft/s, peak >= 30 g at <= 31 ms.
        let (shape, v0, t) = PulsePreset::Cfr27_562.pulse();
        assert!(v0 >= 30.0 * 0.3048 - 1e-12 && shape.peak_deceleration(v0, t) / g >= 30.0 && t / 2.0 <= 0.031 + 1e-12);
        assert!((shape.peak_deceleration(v0, t) / g - 30.07).abs() < 0.01);
        // MIL-S-58095A vertical: 48 g, 50 ft/s.
        let (shape, v0, t) = PulsePreset::MilS58095a.pulse();
        assert!((shape.peak_deceleration(v0, t) / g - 48.0).abs() < 1e-9 && (v0 - 15.24).abs() < 1e-12);
        assert!((t - 0.06475).abs() < 1e-5, "{t}");
        // The paper's: 35.1 g.
        let (shape, v0, t) = PulsePreset::Paper.pulse();
        assert_eq!((shape, v0, t), (PulseShape::HalfSine, Crash::default().sink_rate, Crash::default().duration));
        assert!((shape.peak_deceleration(v0, t) / g - 35.83).abs() < 0.01);
        for p in PulsePreset::ALL {
            assert_eq!(PulsePreset::from_name(p.name()), Some(p));
        }
    }
}
