//! Whether a completed run failed on its counters.

use seat_loop::RunReport;

use crate::settings::RunSettings;

/// Why a completed controlled run still failed: its controller never answered (every period on
/// the fail-safe), or more than `max_fallback_share` of its periods ran on it.
pub fn problems(rep: &RunReport, s: &RunSettings) -> Vec<String> {
    let c = &rep.counters;
    // A run stopped by SIGINT/SIGTERM is not judged (the node then exits 0, as ROS nodes do).
    if !s.suspension.is_controlled() || c.states_published == 0 || rep.interrupted {
        return Vec::new();
    }
    let accepted = c.commands_received.saturating_sub(c.commands_rejected + c.commands_duplicate);
    if accepted == 0 {
        return vec![format!(
            "the controller never answered: all {} periods ran on the fail-safe (is mr_controller_node running, on this \
             ROS_DOMAIN_ID and namespace, with matching QoS?)",
            c.states_published
        )];
    }
    let share = c.fallback_periods as f64 / c.states_published as f64;
    if share > s.max_fallback_share {
        return vec![format!(
            "{} of {} periods ({:.1} %) ran on the fail-safe: more than max_fallback_share = {}",
            c.fallback_periods,
            c.states_published,
            share * 100.0,
            s.max_fallback_share
        )];
    }
    Vec::new()
}
