//! The QoS profile of each topic, for both ends (the nodes create writers and readers with the
//! same profile so that they always match).
//!
//! | topic | reliability | durability | history | why |
//! |---|---|---|---|---|
//! | `seat/state`, `seat/body_accelerations` | best effort | volatile | keep last 5 | REP 2003 sensor data (`rmw_qos_profile_sensor_data`): a 1 kHz stream where only the newest sample matters; a retransmitted state would arrive after the step it describes, and the plant tolerates a lost sample (the command for it is counted missing). |
//! | `seat/yield_force_command` | reliable | volatile | keep last 1 | An actuator command (ROS keeps commands reliable, e.g. `cmd_vel`): a lost UDP datagram is repaired if it can be, keep-last 1 means a writer never blocks on old commands and a reader only ever holds the newest; lateness is detected by `state_seq`, not by QoS. A reliable writer also matches best-effort readers, so every tool can listen. |
//! | (the plant's reader of it) | best effort | volatile | keep last 16 | It matches the controller's reliable writer without waiting on its repairs: a command repaired by retransmission comes periods late, and the reliable reader held every newer one back until then (head-of-line blocking: 73 % of real-time periods unanswered at 20 % loss, now 36 %, what the loss itself costs). Lockstep repairs a loss by re-sending the state. |
//! | `seat/injury_assessment` | reliable | transient local | keep last 1 | One result per run, like REP 2003's map: latched, so a subscriber that joins after the run still gets it. |
//! | `seat/sensors/floor_imu`, `seat/sensors/seat_imu`, `seat/sensors/stroke` | best effort | volatile | keep last 1000 | REP 2003 sensor data, deeper: a DAQ channel at 10 kHz delivers 10 samples per 1 ms control period and the estimator wants all of them, and the 50 ms pre-trigger record (500 samples a channel) arrives in one burst at the trigger; 1000 holds 0.1 s of a 10 kHz channel. A best-effort reader matches a rig bridge's reliable or best-effort writer alike. |
//! | `seat/sensors/impact_velocity` | reliable | transient local | keep last 1 | Once per drop (the light gate): latched, so a controller started after the gate fired still gets it. |
//! | `seat/estimated_state` | best effort | volatile | keep last 5 | As `seat/state`, which it mirrors (the controller's estimate, for plotting against the truth). |
//! | `/diagnostics` | reliable | volatile | keep last 10 | What diagnostic_updater publishes with: rqt_robot_monitor and the aggregator read it reliably; 1 Hz. |
//! | `/clock` | best effort | volatile | keep last 1 | rclcpp's `ClockQoS`, what ROS 2 sim-time subscribers and `ros2 bag play --clock` use. |
//! | `<plant>/run` action: goal, cancel, result services; feedback | reliable | volatile | keep last 10 | rcl_action's defaults (`rmw_qos_profile_services_default`, and the feedback's `rmw_qos_profile_default`), what `ros2 action` and rclpy's ActionClient use. |
//! | `<plant>/run` action: status | reliable | transient local | keep last 1 | `rcl_action_qos_profile_status_default`: a client that joins late still sees the goal's state. |
//!
//! Deadline, lifespan and liveliness are left at their defaults (infinite, automatic): the
//! plant's own counters judge timing, and a deadline would only add events nobody handles.

use std::time::Duration;

use ros2_client::qos::{Durability, History, Liveliness, Reliability, WhenFull};
use ros2_client::QosProfile;

const BASE: QosProfile = QosProfile {
    reliability: Reliability::BestEffort,
    durability: Durability::Volatile,
    history: History::KeepLast { depth: 1 },
    deadline: None,
    lifespan: None,
    liveliness: Liveliness::Automatic,
    liveliness_lease: None,
};

/// REP 2003 sensor data: best effort, volatile, keep last 5.
pub const SENSOR_DATA: QosProfile = BASE.history(History::KeepLast { depth: 5 });

/// `seat/state`.
pub const SEAT_STATE: QosProfile = SENSOR_DATA;
/// `seat/body_accelerations`.
pub const BODY_ACCELERATIONS: QosProfile = SENSOR_DATA;

/// `seat/yield_force_command`: reliable, volatile, keep last 1. `publish` waits at most 1 ms for
/// send-buffer space (at 1 kHz a longer wait would stall the loop it serves).
pub const YIELD_FORCE_COMMAND: QosProfile = BASE.reliability_reliable(WhenFull::Wait(Duration::from_millis(1)));

/// The plant's reader of `seat/yield_force_command`: best effort, keep last 16. It matches the
/// controller's reliable writer (so a rig's reliable damper driver still gets repaired delivery),
/// but takes what arrives without the writer's repair: a command repaired by retransmission comes
/// periods late, and while it is awaited the reliable reader holds back every newer one
/// (head-of-line blocking; measured at 20 % loss in real time: 73 % of periods without their
/// answer, against 1 - 0.8² = 36 % for the loss itself). Lockstep repairs a loss its own way (it
/// re-sends the state; the controller repeats its answer). 16: a burst after a stall.
pub const YIELD_FORCE_COMMAND_READER: QosProfile = BASE.history(History::KeepLast { depth: 16 });

/// `seat/injury_assessment`: reliable, transient local ("latched"), keep last 1.
pub const INJURY_ASSESSMENT: QosProfile =
    BASE.reliability_reliable(WhenFull::Wait(Duration::from_millis(100))).durability(Durability::TransientLocal);

/// The run action's services and feedback: reliable, volatile, keep last 10.
pub const ACTION_SERVICES: QosProfile =
    BASE.reliability_reliable(WhenFull::Wait(Duration::from_millis(100))).history(History::KeepLast { depth: 10 });
/// The run action's status: reliable, transient local, keep last 1.
pub const ACTION_STATUS: QosProfile =
    BASE.reliability_reliable(WhenFull::Wait(Duration::from_millis(100))).durability(Durability::TransientLocal);

/// The DAQ channels: sensor data, keep last 1000.
pub const SENSOR_CHANNEL: QosProfile = BASE.history(History::KeepLast { depth: 1000 });
/// `seat/sensors/impact_velocity`: latched like the injury assessment.
pub const IMPACT_VELOCITY: QosProfile = INJURY_ASSESSMENT;
/// `seat/estimated_state`: as `seat/state`.
pub const ESTIMATED_STATE: QosProfile = SENSOR_DATA;

/// `/diagnostics`: reliable, volatile, keep last 10 (what diagnostic_updater and the aggregator use).
pub const DIAGNOSTICS: QosProfile =
    BASE.reliability_reliable(WhenFull::Wait(Duration::from_millis(10))).history(History::KeepLast { depth: 10 });

/// `/clock`: rclcpp's ClockQoS (best effort, volatile, keep last 1).
pub const CLOCK: QosProfile = BASE;

/// The profile for a topic name of [`crate::topics`]; `None` for other names.
pub fn for_topic(name: &str) -> Option<QosProfile> {
    use crate::topics as t;
    match name {
        t::SEAT_STATE => Some(SEAT_STATE),
        t::BODY_ACCELERATIONS => Some(BODY_ACCELERATIONS),
        t::YIELD_FORCE_COMMAND => Some(YIELD_FORCE_COMMAND),
        t::INJURY_ASSESSMENT => Some(INJURY_ASSESSMENT),
        t::CLOCK => Some(CLOCK),
        t::FLOOR_IMU | t::SEAT_IMU | t::STROKE => Some(SENSOR_CHANNEL),
        t::IMPACT_VELOCITY => Some(IMPACT_VELOCITY),
        t::ESTIMATED_STATE => Some(ESTIMATED_STATE),
        t::DIAGNOSTICS => Some(DIAGNOSTICS),
        _ => None,
    }
}

/// The same profile as RustDDS `QosPolicies`, for code that creates DDS entities directly.
pub fn policies(p: &QosProfile) -> rustdds::QosPolicies {
    rustdds::QosPolicies::from(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rustdds::policy;

    #[test]
    fn profiles_convert_to_the_dds_policies_documented_above() {
        let s = policies(&SEAT_STATE);
        assert_eq!(s.reliability(), Some(policy::Reliability::BestEffort));
        assert_eq!(s.history(), Some(policy::History::KeepLast { depth: 5 }));
        assert_eq!(s.durability(), Some(policy::Durability::Volatile));

        let c = policies(&YIELD_FORCE_COMMAND);
        assert!(matches!(c.reliability(), Some(policy::Reliability::Reliable { .. })));
        assert_eq!(c.history(), Some(policy::History::KeepLast { depth: 1 }));

        let i = policies(&INJURY_ASSESSMENT);
        assert_eq!(i.durability(), Some(policy::Durability::TransientLocal));
        assert!(matches!(i.reliability(), Some(policy::Reliability::Reliable { .. })));

        let k = policies(&CLOCK);
        assert_eq!(k.reliability(), Some(policy::Reliability::BestEffort));
        assert_eq!(k.history(), Some(policy::History::KeepLast { depth: 1 }));
    }

    #[test]
    fn every_topic_has_a_profile() {
        use crate::topics as t;
        for n in [t::SEAT_STATE, t::BODY_ACCELERATIONS, t::YIELD_FORCE_COMMAND, t::INJURY_ASSESSMENT, t::CLOCK] {
            assert!(for_topic(n).is_some(), "{n}");
        }
        assert!(for_topic("seat/unknown").is_none());
    }
}
