//! The plant's /diagnostics status: idle / running (the loop's counters as of its latest period)
//! / on the fail-safe, the command writers, and the last run's failure if it failed.

use seat_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus as S};
use seat_node::admission::WriterSeen;

use crate::link::RunProgress;

/// What the status is made from.
pub struct Status<'a> {
    pub running: bool,
    pub progress: Option<RunProgress>,
    /// The run's command writers so far.
    pub writers: &'a [WriterSeen],
    pub last_error: &'a str,
}

pub fn plant_diagnostics(name: &str, st: &Status) -> DiagnosticArray {
    let mut values = vec![("state", if st.running { "running" } else { "idle" }.to_string())];
    let (level, message) = match (st.running, st.progress) {
        (true, Some(p)) => running(p, st.writers, &mut values),
        (true, None) => (S::OK, "starting a run".to_string()),
        (false, _) if !st.last_error.is_empty() => (S::WARN, format!("idle; the last run failed: {}", st.last_error)),
        (false, _) => (S::OK, "idle".to_string()),
    };
    values.push(("last_error", st.last_error.to_string()));
    seat_node::diagnostics::array(vec![seat_node::diagnostics::status(name, level, &message, &values)])
}

/// A run's counters and writers into `values`; its level and message.
fn running(p: RunProgress, writers: &[WriterSeen], values: &mut Vec<(&str, String)>) -> (u8, String) {
    let c = p.counters;
    values.extend([
        ("sim_time_s", format!("{:.6}", p.sim_time)),
        ("states_published", c.states_published.to_string()),
        ("commands_received", c.commands_received.to_string()),
        ("commands_rejected", c.commands_rejected.to_string()),
        ("commands_late", c.commands_late.to_string()),
        ("commands_foreign", c.commands_foreign.to_string()),
        ("commands_missing", c.commands_missing.to_string()),
        ("fallback_active", p.in_fallback.to_string()),
        ("fallback_activations", c.fallback_activations.to_string()),
        ("fallback_periods", c.fallback_periods.to_string()),
    ]);
    if let Some(w) = writers.iter().find(|w| w.bound) {
        values.push(("command_writer", w.label()));
    }
    let others: Vec<String> = writers.iter().filter(|w| !w.bound).map(|w| format!("{}: {} rejected", w.label(), w.rejected)).collect();
    if !others.is_empty() {
        values.push(("foreign_command_writers", others.join("; ")));
    }
    if p.in_fallback {
        (S::WARN, "running on the fail-safe: no valid yield-force command".to_string())
    } else if !others.is_empty() {
        (S::WARN, format!("running; commands of {} other writer(s) rejected", others.len()))
    } else {
        (S::OK, "running".to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagnostics_name_the_obeyed_and_the_foreign_command_writers() {
        let progress =
            RunProgress { counters: Default::default(), in_fallback: false, sim_time: 0.1, stroke: 0.0, peak_seat_deceleration: 0.0 };
        let w = |guid: &str, bound, rejected, node: Option<&str>| WriterSeen {
            guid: guid.into(),
            accepted: if bound { 10 } else { 0 },
            rejected,
            bound,
            node: node.map(str::to_owned),
        };
        let values = |a: &DiagnosticArray| -> Vec<(String, String)> {
            a.status[0].values.iter().map(|kv| (kv.key.clone(), kv.value.clone())).collect()
        };
        let one = vec![w("c", true, 0, Some("/mr_controller_node"))];
        let two = vec![w("c", true, 0, None), w("r", false, 42, None)];
        let status = |writers: &[WriterSeen]| {
            plant_diagnostics("loop", &Status { running: true, progress: Some(progress), writers, last_error: "" })
        };
        let alone = status(&one);
        assert_eq!(alone.status[0].level, S::OK);
        assert!(values(&alone).contains(&("command_writer".into(), "c (node /mr_controller_node)".into())));
        assert!(!values(&alone).iter().any(|(k, _)| k == "foreign_command_writers"));
        let rogue = status(&two);
        assert_eq!(rogue.status[0].level, S::WARN);
        assert!(rogue.status[0].message.contains("1 other writer"), "{}", rogue.status[0].message);
        assert!(values(&rogue).contains(&("foreign_command_writers".into(), "r: 42 rejected".into())));
    }
}
