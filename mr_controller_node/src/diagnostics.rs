//! The controller's /diagnostics status.

use crate::{responder, sensors};

/// The controller's /diagnostics status: what it answered and rejected, and whether a plant (or a
/// rig's tick writer) is there.
pub fn controller_diagnostics(
    name: &str,
    c: &responder::Counters,
    plants: usize,
    sensors: Option<&sensors::SensorCounters>,
) -> seat_msgs::diagnostic_msgs::DiagnosticArray {
    use seat_msgs::diagnostic_msgs::DiagnosticStatus as S;
    let mut values = vec![
        ("state_publishers", plants.to_string()),
        ("states_received", c.states_received.to_string()),
        ("commands_sent", c.commands_sent.to_string()),
        ("repeats", c.repeats.to_string()),
        ("rejected_non_finite", c.rejected_non_finite.to_string()),
        ("rejected_backwards", c.rejected_backwards.to_string()),
        ("rejected_foreign_writer", c.rejected_foreign_writer.to_string()),
        ("runs_started", c.runs_started.to_string()),
        ("jitter_tolerated", c.jitter_tolerated.to_string()),
    ];
    if let Some(s) = sensors {
        values.extend([
            ("sensor_samples", s.samples.to_string()),
            ("no_impact_velocity", s.no_impact_velocity.to_string()),
            ("samples_out_of_order", s.samples_out_of_order.to_string()),
        ]);
    }
    let (level, message) = if plants == 0 { (S::OK, "waiting: no seat/state publisher matched") } else { (S::OK, "answering") };
    seat_node::diagnostics::array(vec![seat_node::diagnostics::status(name, level, message, &values)])
}
