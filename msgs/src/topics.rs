//! Topic names of the node pair, relative (resolved against the node namespace, default "/"),
//! as `ros2_client::Name::parse` takes them. On the wire, DDS topic = "rt" + absolute name, e.g.
//! `seat/state` in namespace `/` is DDS topic `rt/seat/state`.

/// SeatState, plant -> controller, one per plant step.
pub const SEAT_STATE: &str = "seat/state";
/// BodyAccelerations, plant -> monitors/recorders, one per plant step.
pub const BODY_ACCELERATIONS: &str = "seat/body_accelerations";
/// YieldForceCommand, controller -> plant, one per SeatState.
pub const YIELD_FORCE_COMMAND: &str = "seat/yield_force_command";
/// InjuryAssessment, plant -> anyone, once per finished crash run (latched).
pub const INJURY_ASSESSMENT: &str = "seat/injury_assessment";
/// sensor_msgs/Imu, the floor (carriage) accelerometer: specific force along z up (REP 103),
/// frame `floor_accelerometer`; plant (`publish_sensors`) or a rig bridge -> controller.
pub const FLOOR_IMU: &str = "seat/sensors/floor_imu";
/// sensor_msgs/Imu, the seat-pan accelerometer, frame `seat_accelerometer`.
pub const SEAT_IMU: &str = "seat/sensors/seat_imu";
/// sensor_msgs/JointState, the stroke z1 - z0 as prismatic joint `seat_stroke` (axis down:
/// compression positive), m.
pub const STROKE: &str = "seat/sensors/stroke";
/// geometry_msgs/TwistStamped, the light gate: the carriage velocity at impact, REP 103
/// (twist.linear.z < 0 moving down), latched, once per drop.
pub const IMPACT_VELOCITY: &str = "seat/sensors/impact_velocity";
/// SeatState, controller -> anyone: its estimate of the law's inputs when it reads the sensors.
pub const ESTIMATED_STATE: &str = "seat/estimated_state";
/// diagnostic_msgs/DiagnosticArray, absolute: ROS 2 health always goes to `/diagnostics`.
pub const DIAGNOSTICS: &str = "/diagnostics";
/// rosgraph_msgs/Clock, absolute: ROS 2 sim time is always `/clock`.
pub const CLOCK: &str = "/clock";

/// One topic of the pair: its name, its QoS (both ends use the same, so they always match) and
/// its message type, taken from the type's own description. Both nodes create their endpoints
/// from these, never from a string type name.
pub struct Topic<M> {
    /// Relative name (or absolute for `/clock`), as the constants above.
    pub name: &'static str,
    pub qos: ros2_client::QosProfile,
    message: std::marker::PhantomData<fn() -> M>,
}

impl<M: crate::RosMsg> Topic<M> {
    const fn new(name: &'static str, qos: ros2_client::QosProfile) -> Self {
        Topic { name, qos, message: std::marker::PhantomData }
    }

    /// The ROS type (`seat_msgs/msg/SeatState`) for `Node::create_topic`.
    pub fn type_name(&self) -> ros2_client::MessageTypeName {
        M::type_name()
    }

    pub fn desc(&self) -> &'static crate::MsgDesc {
        M::desc()
    }
}

/// The table of the pair's topics.
pub mod typed {
    use super::Topic;
    use crate::diagnostic_msgs::DiagnosticArray;
    use crate::geometry_msgs::TwistStamped;
    use crate::msg::{BodyAccelerations, InjuryAssessment, SeatState, YieldForceCommand};
    use crate::qos;
    use crate::rosgraph_msgs::Clock;
    use crate::sensor_msgs::{Imu, JointState};

    pub const SEAT_STATE: Topic<SeatState> = Topic::new(super::SEAT_STATE, qos::SEAT_STATE);
    pub const BODY_ACCELERATIONS: Topic<BodyAccelerations> = Topic::new(super::BODY_ACCELERATIONS, qos::BODY_ACCELERATIONS);
    pub const YIELD_FORCE_COMMAND: Topic<YieldForceCommand> = Topic::new(super::YIELD_FORCE_COMMAND, qos::YIELD_FORCE_COMMAND);
    pub const INJURY_ASSESSMENT: Topic<InjuryAssessment> = Topic::new(super::INJURY_ASSESSMENT, qos::INJURY_ASSESSMENT);
    pub const CLOCK: Topic<Clock> = Topic::new(super::CLOCK, qos::CLOCK);
    pub const FLOOR_IMU: Topic<Imu> = Topic::new(super::FLOOR_IMU, qos::SENSOR_CHANNEL);
    pub const SEAT_IMU: Topic<Imu> = Topic::new(super::SEAT_IMU, qos::SENSOR_CHANNEL);
    pub const STROKE: Topic<JointState> = Topic::new(super::STROKE, qos::SENSOR_CHANNEL);
    pub const IMPACT_VELOCITY: Topic<TwistStamped> = Topic::new(super::IMPACT_VELOCITY, qos::IMPACT_VELOCITY);
    pub const ESTIMATED_STATE: Topic<SeatState> = Topic::new(super::ESTIMATED_STATE, qos::ESTIMATED_STATE);
    pub const DIAGNOSTICS: Topic<DiagnosticArray> = Topic::new(super::DIAGNOSTICS, qos::DIAGNOSTICS);
}

/// The absolute ROS name of `name` for a node in namespace `ns` ("/" or "/lab1"). Create topics
/// with this, not with the relative name: ros2-client 0.12.1 maps a relative name in the root
/// namespace to `rt//seat/state` (double slash), which no ROS 2 peer matches.
pub fn resolve(ns: &str, name: &str) -> ros2_client::Name {
    let full = if name.starts_with('/') {
        name.to_string()
    } else if ns == "/" || ns.is_empty() {
        format!("/{name}")
    } else {
        format!("{}/{name}", ns.trim_end_matches('/'))
    };
    ros2_client::Name::parse(&full).expect("valid topic name")
}

/// The DDS topic name that [`resolve`]`(ns, name)` gets on the wire (ros2-client's own mapping).
pub fn dds_topic_name(ns: &str, name: &str) -> String {
    let ns = ns.trim_end_matches('/');
    let node = ros2_client::NodeName::new(if ns.is_empty() { "/" } else { ns }, "any_node").expect("valid namespace");
    resolve(ns, name).to_dds_name("rt", &node, "")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wire_names_follow_ros2_mapping() {
        assert_eq!(dds_topic_name("/", SEAT_STATE), "rt/seat/state");
        assert_eq!(dds_topic_name("/", BODY_ACCELERATIONS), "rt/seat/body_accelerations");
        assert_eq!(dds_topic_name("/", YIELD_FORCE_COMMAND), "rt/seat/yield_force_command");
        assert_eq!(dds_topic_name("/", INJURY_ASSESSMENT), "rt/seat/injury_assessment");
        assert_eq!(dds_topic_name("/lab1", YIELD_FORCE_COMMAND), "rt/lab1/seat/yield_force_command");
        assert_eq!(dds_topic_name("/lab1/rig2/", SEAT_STATE), "rt/lab1/rig2/seat/state");
        // /clock is absolute: a namespace does not move it.
        assert_eq!(dds_topic_name("/lab1", CLOCK), "rt/clock");
    }

    #[test]
    fn the_table_names_each_topic_with_its_type_and_qos() {
        assert_eq!(typed::SEAT_STATE.type_name().dds_msg_type(), "seat_msgs::msg::dds_::SeatState_");
        assert_eq!(typed::YIELD_FORCE_COMMAND.desc().full_name(), "seat_msgs/msg/YieldForceCommand");
        assert_eq!(typed::CLOCK.desc().full_name(), "rosgraph_msgs/msg/Clock");
        assert_eq!(typed::INJURY_ASSESSMENT.qos, crate::qos::INJURY_ASSESSMENT);
        assert_eq!(typed::BODY_ACCELERATIONS.name, BODY_ACCELERATIONS);
    }

    #[test]
    fn ros2_client_maps_relative_names_in_root_namespace_with_a_double_slash() {
        // Why `resolve` exists. If this starts failing, ros2-client got fixed, and `resolve` is
        // merely redundant.
        let root = ros2_client::NodeName::new("/", "n").unwrap();
        let rel = ros2_client::Name::parse(SEAT_STATE).unwrap();
        assert_eq!(rel.to_dds_name("rt", &root, ""), "rt//seat/state");
    }
}
