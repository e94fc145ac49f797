//! The end of a run: the injury assessment message, the JSON report (the same measures
//! `seat-testbed shock --format json` gives per suspension), and the CSV time histories.

use injury::{injury_table, InjuryLevel, InjuryRow, Thresholds};
use seat_msgs::msg::{InjuryAssessment, InjuryMeasure, SegmentPeak};
use seat_sim::{RunMeasures, RunResult};
use serde::Serialize;

use crate::gate::Counters;
use crate::settings::RunSettings;

/// The report printed on stdout (one JSON line, `"event": "report"`) and written to
/// `<output_dir>/<suspension>_report.json`.
#[derive(Debug, Serialize)]
pub struct Report<'a> {
    pub event: &'static str,
    pub suspension: &'static str,
    pub mode: &'static str,
    pub scenario: &'a str,
    pub sink_rate: f64,
    pub shock_duration: f64,
    pub control_period: f64,
    pub physics_step: f64,
    #[serde(flatten)]
    pub measures: RunMeasures,
    pub injury: Vec<InjuryRow>,
    pub counters: Counters,
    pub fallback_active_at_end: bool,
}

fn level(l: InjuryLevel) -> u8 {
    match l {
        InjuryLevel::None => InjuryMeasure::LEVEL_BELOW_MODERATE,
        InjuryLevel::Moderate => InjuryMeasure::LEVEL_MODERATE,
        InjuryLevel::Severe => InjuryMeasure::LEVEL_SEVERE,
    }
}

pub fn rows(m: &RunMeasures) -> Vec<InjuryRow> {
    injury_table(&m.forces_kn.to_newtons(), m.hic15, &Thresholds::default())
}

pub fn assessment(s: &RunSettings, r: &RunResult, c: &Counters, fallback_at_end: bool, end_time: f64) -> InjuryAssessment {
    let m = &r.measures;
    let peak = |p: seat_sim::DecelPeak| SegmentPeak { peak_deceleration: p.decel_g, time: p.time_s };
    let rows = rows(m);
    let measure = |name: &str| {
        let row = rows.iter().find(|x| x.measure == name).expect("row");
        InjuryMeasure { value: row.value, moderate: row.moderate, severe: row.severe, level: level(row.level) }
    };
    let (sink_rate, ts) = match s.spec.excitation {
        seat_physics::Excitation::HalfSine { sink_rate, duration } => (sink_rate, duration),
        _ => (f64::NAN, f64::NAN),
    };
    InjuryAssessment {
        header: seat_node::header(end_time),
        suspension: s.suspension.name().into(),
        sink_rate,
        shock_duration: ts,
        seat: peak(m.peaks.seat),
        pelvis: peak(m.peaks.pelvis),
        upper_torso: peak(m.peaks.upper_torso),
        viscera: peak(m.peaks.viscera),
        head: peak(m.peaks.head),
        pelvis_force: measure("pelvis"),
        upper_torso_compression: measure("upper_torso_compression"),
        upper_torso_tension: measure("upper_torso_tension"),
        viscera_force: measure("viscera"),
        hic15: measure("hic15"),
        hic15_t1: m.hic15_window_s[0],
        hic15_t2: m.hic15_window_s[1],
        max_stroke: m.max_stroke_m,
        end_stop_hit: m.end_stop.hit,
        end_stop_time: m.end_stop.time_s.unwrap_or(f64::NAN),
        commands_received: c.commands_received,
        commands_rejected: c.commands_rejected,
        commands_late: c.commands_late,
        commands_missing: c.commands_missing,
        fallback_activations: c.fallback_activations,
        fallback_active_at_end: fallback_at_end,
    }
}
