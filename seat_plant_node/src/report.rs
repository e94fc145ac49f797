//! The end of a run as the InjuryAssessment message (the JSON report is `seat_loop::RunReport`).

use injury::InjuryLevel;
use seat_loop::RunReport;
use seat_msgs::msg::{InjuryAssessment, InjuryMeasure, SegmentPeak};

fn level(l: InjuryLevel) -> u8 {
    match l {
        InjuryLevel::None => InjuryMeasure::LEVEL_BELOW_MODERATE,
        InjuryLevel::Moderate => InjuryMeasure::LEVEL_MODERATE,
        InjuryLevel::Severe => InjuryMeasure::LEVEL_SEVERE,
    }
}

/// The latched `seat/injury_assessment` of a run, stamped at its end.
pub fn assessment(r: &RunReport) -> InjuryAssessment {
    let m = &r.measures;
    let peak = |p: seat_sim::DecelPeak| SegmentPeak { peak_deceleration: p.decel_g, time: p.time_s };
    let measure = |name: &str| {
        let row = r.injury.iter().find(|x| x.measure == name).expect("row");
        InjuryMeasure { value: row.value, moderate: row.moderate, severe: row.severe, level: level(row.level) }
    };
    let c = &r.counters;
    InjuryAssessment {
        header: seat_node::header(r.sim_time_s),
        suspension: r.suspension.clone(),
        sink_rate: r.sink_rate.unwrap_or(f64::NAN),
        shock_duration: r.shock_duration.unwrap_or(f64::NAN),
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
        fallback_active_at_end: r.fallback_active_at_end,
    }
}
