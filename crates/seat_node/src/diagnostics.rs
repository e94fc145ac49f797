//! `/diagnostics`: each node's health as a `diagnostic_msgs/DiagnosticArray` once a second, the way
//! ROS 2 drivers report to rqt_robot_monitor and the diagnostic aggregator: one status per node
//! (`<node>: <component>`), level OK / WARN / ERROR, a one-line message, and the counters as
//! key-value pairs.

use seat_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};

/// The node's hardware id in every status (one testbed).
pub const HARDWARE_ID: &str = "seat_testbed";

/// One status: `name` (`seat_plant_node: loop`), its level, message and values.
pub fn status(name: &str, level: u8, message: &str, values: &[(&str, String)]) -> DiagnosticStatus {
    DiagnosticStatus {
        level,
        name: name.to_string(),
        message: message.to_string(),
        hardware_id: HARDWARE_ID.to_string(),
        values: values.iter().map(|(k, v)| KeyValue { key: k.to_string(), value: v.clone() }).collect(),
    }
}

/// The array, stamped with the wall clock (diagnostics are about the machine, not sim time).
pub fn array(status: Vec<DiagnosticStatus>) -> DiagnosticArray {
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
    let stamp = seat_msgs::Time::from_nanos(now.as_nanos().min(i64::MAX as u128) as i64);
    DiagnosticArray { header: seat_msgs::Header { stamp, frame_id: String::new() }, status }
}
