//! Runs the engine's studies and gathers what every output (table, JSON, CSV, plot) shows, so the
//! formats cannot disagree: each is a view of one report.

use injury::{InjuryRow, Thresholds};
use seat_config::{Config, Gravity};
use seat_sim::{RunError, RunMeasures, RunResult, Suspension};
use seat_studies::studies::{self, Crossings, SweepRow, VibrationRow};
use serde::ser::{Serialize, SerializeMap, Serializer};

use crate::progress;

/// An ordered map keyed by suspension name (serde_json's map would sort the keys; the paper's
/// order hydraulic, passive MR, semi-active is kept instead).
#[derive(Debug, Clone)]
pub struct BySuspension<T>(pub Vec<(Suspension, T)>);

impl<T: Serialize> Serialize for BySuspension<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k.name(), v)?;
        }
        m.end()
    }
}

impl<T> BySuspension<T> {
    pub fn iter(&self) -> impl Iterator<Item = &(Suspension, T)> {
        self.0.iter()
    }
    pub fn get(&self, s: Suspension) -> Option<&T> {
        self.0.iter().find(|(k, _)| *k == s).map(|(_, v)| v)
    }
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct ShockEntry {
    #[serde(flatten)]
    pub measures: RunMeasures,
    /// The injury table rows (forces in N, HIC dimensionless) with thresholds and level.
    pub injury: Vec<InjuryRow>,
}

#[derive(Debug, serde::Serialize)]
pub struct ShockReport {
    pub study: &'static str,
    /// v0, m/s.
    pub sink_rate: f64,
    /// t_s, s.
    pub shock_duration: f64,
    pub gravity: Gravity,
    pub suspensions: BySuspension<ShockEntry>,
    /// The runs themselves (time histories for CSV and Fig. 4), not serialised.
    #[serde(skip)]
    pub runs: Vec<RunResult>,
}

/// What the semi-active seat's controller reads, as mr_controller_node's `input` parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerInput {
    /// The plant's state itself.
    State,
    /// The estimate from the rig's instruments (`[sensors]` of the config).
    Sensors,
}

/// One crash per suspension (Fig. 4).
#[derive(Debug, Clone)]
pub struct ShockSpec {
    /// v0, m/s.
    pub sink_rate: f64,
    /// t_s, s.
    pub shock_duration: f64,
    pub suspensions: Vec<Suspension>,
    pub input: ControllerInput,
}

pub fn shock(cfg: &Config, spec: &ShockSpec, th: &Thresholds) -> Result<ShockReport, RunError> {
    let (v0, ts, which) = (spec.sink_rate, spec.shock_duration, &spec.suspensions[..]);
    let runs = match spec.input {
        ControllerInput::State => studies::shock(cfg, v0, ts, which)?,
        ControllerInput::Sensors => studies::shock_through_sensors(cfg, v0, ts, which)?,
    };
    let entries = runs
        .iter()
        .map(|r| {
            let m = r.measures;
            (r.suspension, ShockEntry { measures: m, injury: m.injury(th) })
        })
        .collect();
    Ok(ShockReport {
        study: "shock",
        sink_rate: v0,
        shock_duration: ts,
        gravity: cfg.scenario.crash.gravity,
        suspensions: BySuspension(entries),
        runs,
    })
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepEntry {
    pub rows: Vec<SweepRow>,
    /// Sink rate, m/s, at which each measure first reaches its moderate / severe threshold
    /// (linear interpolation between rates; null = not within the swept range).
    pub crossings: Crossings,
    /// Largest HIC15 over the sweep (the paper: "around or below 100").
    pub max_hic15: f64,
}

/// The paper's reported crossings (text of the sink-rate section), m/s; None = never crossed.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct PaperCrossing {
    pub measure: &'static str,
    pub level: &'static str,
    pub mr: Option<f64>,
    pub hydraulic: Option<f64>,
}

pub const PAPER_CROSSINGS: [PaperCrossing; 10] = [
    PaperCrossing { measure: "pelvis", level: "moderate", mr: Some(7.8), hydraulic: Some(7.3) },
    PaperCrossing { measure: "pelvis", level: "severe", mr: None, hydraulic: None },
    PaperCrossing { measure: "upper_torso_compression", level: "moderate", mr: Some(7.6), hydraulic: Some(7.3) },
    PaperCrossing { measure: "upper_torso_compression", level: "severe", mr: None, hydraulic: None },
    PaperCrossing { measure: "upper_torso_tension", level: "moderate", mr: None, hydraulic: None },
    PaperCrossing { measure: "upper_torso_tension", level: "severe", mr: None, hydraulic: None },
    PaperCrossing { measure: "viscera", level: "moderate", mr: Some(6.7), hydraulic: Some(6.3) },
    PaperCrossing { measure: "viscera", level: "severe", mr: None, hydraulic: None },
    PaperCrossing { measure: "hic15", level: "moderate", mr: None, hydraulic: None },
    PaperCrossing { measure: "hic15", level: "severe", mr: None, hydraulic: None },
];

/// One crossing of a sweep entry by measure and level names (as in [`PAPER_CROSSINGS`]).
pub fn crossing_of(c: &Crossings, measure: &str, level: &str) -> Option<f64> {
    let x = match measure {
        "pelvis" => c.pelvis,
        "upper_torso_compression" => c.upper_torso_compression,
        "upper_torso_tension" => c.upper_torso_tension,
        "viscera" => c.viscera,
        _ => c.hic15,
    };
    if level == "moderate" {
        x.moderate
    } else {
        x.severe
    }
}

#[derive(Debug, serde::Serialize)]
pub struct SweepReport {
    pub study: &'static str,
    pub from: f64,
    pub to: f64,
    pub step: f64,
    pub shock_duration: f64,
    /// Thresholds in N (forces) and dimensionless (HIC15).
    pub thresholds: Thresholds,
    pub paper_crossings: Vec<PaperCrossing>,
    pub suspensions: BySuspension<SweepEntry>,
}

/// The sink-rate sweep (Fig. 5): every rate from `from` to `to` by `step`, m/s.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    pub from: f64,
    pub to: f64,
    pub step: f64,
    /// t_s, s.
    pub shock_duration: f64,
    pub suspensions: Vec<Suspension>,
}

pub fn sweep(cfg: &Config, spec: &SweepSpec, th: &Thresholds) -> Result<SweepReport, RunError> {
    let SweepSpec { from, to, step, shock_duration: ts, ref suspensions } = *spec;
    let rates = studies::sink_rates(from, to, step);
    let bar = progress::bar((rates.len() * suspensions.len()) as u64, "sink-rate sweep");
    let series = studies::sweep(cfg, &rates, ts, suspensions, th, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let entries = series
        .into_iter()
        .map(|s| {
            let max_hic15 = s.rows.iter().map(|r| r.hic15).fold(f64::NEG_INFINITY, f64::max);
            (s.suspension, SweepEntry { rows: s.rows, crossings: s.crossings, max_hic15 })
        })
        .collect();
    Ok(SweepReport {
        study: "sweep",
        from,
        to,
        step,
        shock_duration: ts,
        thresholds: *th,
        paper_crossings: PAPER_CROSSINGS.to_vec(),
        suspensions: BySuspension(entries),
    })
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct VibrationEntry {
    pub rows: Vec<VibrationRow>,
}

#[derive(Debug, serde::Serialize)]
pub struct VibrationReport {
    pub study: &'static str,
    /// Floor displacement amplitude A of z0 = A sin(2πft), m.
    pub amplitude_m: f64,
    pub gravity: Gravity,
    /// A point whose measurement halves differ by more than this is flagged `settled: false`.
    pub settle_tolerance: f64,
    pub frequencies_hz: Vec<f64>,
    pub suspensions: BySuspension<VibrationEntry>,
}

/// The vibration study (Fig. 3): `points` log-spaced frequencies from `from` to `to`, Hz.
#[derive(Debug, Clone)]
pub struct VibrationSpec {
    pub from: f64,
    pub to: f64,
    pub points: usize,
    pub suspensions: Vec<Suspension>,
}

pub fn vibration(cfg: &Config, spec: &VibrationSpec) -> Result<VibrationReport, RunError> {
    let freqs = studies::log_frequencies(spec.from, spec.to, spec.points);
    let bar = progress::bar((freqs.len() * spec.suspensions.len()) as u64, "vibration");
    let series = studies::vibration(cfg, &freqs, &spec.suspensions, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let entries = series.into_iter().map(|s| (s.suspension, VibrationEntry { rows: s.rows })).collect();
    Ok(VibrationReport {
        study: "vibration",
        amplitude_m: cfg.scenario.vibration.amplitude,
        gravity: cfg.scenario.vibration.gravity,
        settle_tolerance: cfg.scenario.vibration.settle_tolerance,
        frequencies_hz: freqs,
        suspensions: BySuspension(entries),
    })
}
