//! The plant's topics: what it publishes, the command subscription, and their resolved names.

use std::sync::Arc;

use ros2_client::{Node, Publisher, Subscription};
use seat_msgs::geometry_msgs::TwistStamped;
use seat_msgs::msg::{BodyAccelerations, InjuryAssessment, SeatState, YieldForceCommand};
use seat_msgs::rosgraph_msgs::Clock;
use seat_msgs::sensor_msgs::{Imu, JointState};
use seat_msgs::topics::typed;
use seat_node::qos_watch::GUID;

/// Resolved topic names, for the recording and the logs.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Names {
    pub clock: String,
    pub state: String,
    pub body: String,
    pub injury: String,
    pub commands: String,
    pub floor_imu: String,
    pub seat_imu: String,
    pub stroke: String,
    pub impact_velocity: String,
}

/// The rig's instruments' topics (published when a run has `publish_sensors`).
pub struct SensorPublishers {
    pub floor: Publisher<Imu>,
    pub seat: Publisher<Imu>,
    pub stroke: Publisher<JointState>,
    pub gate: Publisher<TwistStamped>,
}

/// Every publisher of the loop's thread (the assessment's stays on the node's thread).
pub struct Publishers {
    pub clock: Publisher<Clock>,
    /// Shared with the node's thread, which watches the matched peers during a run.
    pub state: Arc<Publisher<SeatState>>,
    pub body: Publisher<BodyAccelerations>,
    pub sensors: SensorPublishers,
}

/// All of the plant's endpoints, created once for every run.
pub struct Topics {
    pub publishers: Publishers,
    pub injury: Publisher<InjuryAssessment>,
    pub commands: Subscription<YieldForceCommand>,
    pub names: Names,
}

impl Topics {
    pub fn create(node: &mut Node, id: &ros_node_kit::NodeIdentity) -> Result<Topics, seat_node::NodeError> {
        let dds = |e| seat_node::NodeError::Kit(format!("{e:?}"));
        let (clock_t, clock) = seat_node::create_topic(node, id, &typed::CLOCK)?;
        let (state_t, state) = seat_node::create_topic(node, id, &typed::SEAT_STATE)?;
        let (body_t, body) = seat_node::create_topic(node, id, &typed::BODY_ACCELERATIONS)?;
        let (inj_t, injury) = seat_node::create_topic(node, id, &typed::INJURY_ASSESSMENT)?;
        let (cmd_t, commands) = seat_node::create_topic(node, id, &typed::YIELD_FORCE_COMMAND)?;
        let (floor_t, floor_imu) = seat_node::create_topic(node, id, &typed::FLOOR_IMU)?;
        let (seat_t, seat_imu) = seat_node::create_topic(node, id, &typed::SEAT_IMU)?;
        let (stroke_t, stroke) = seat_node::create_topic(node, id, &typed::STROKE)?;
        let (gate_t, impact_velocity) = seat_node::create_topic(node, id, &typed::IMPACT_VELOCITY)?;
        let publishers = Publishers {
            clock: node.create_publisher(&clock_t, None).map_err(dds)?,
            state: Arc::new(node.create_publisher(&state_t, None).map_err(dds)?),
            body: node.create_publisher(&body_t, None).map_err(dds)?,
            sensors: SensorPublishers {
                floor: node.create_publisher(&floor_t, None).map_err(dds)?,
                seat: node.create_publisher(&seat_t, None).map_err(dds)?,
                stroke: node.create_publisher(&stroke_t, None).map_err(dds)?,
                gate: node.create_publisher(&gate_t, None).map_err(dds)?,
            },
        };
        Ok(Topics {
            publishers,
            injury: node.create_publisher(&inj_t, None).map_err(dds)?,
            commands: node.create_subscription(&cmd_t, Some(seat_msgs::qos::YIELD_FORCE_COMMAND_READER)).map_err(dds)?,
            names: Names { clock, state, body, injury, commands, floor_imu, seat_imu, stroke, impact_velocity },
        })
    }

    /// Every endpoint with its resolved topic name (for the QoS watch's messages).
    pub fn endpoints(&self) -> Vec<(GUID, String)> {
        let (n, p, s) = (&self.names, &self.publishers, &self.publishers.sensors);
        vec![
            (p.state.guid(), n.state.clone()),
            (self.commands.guid(), n.commands.clone()),
            (p.body.guid(), n.body.clone()),
            (p.clock.guid(), n.clock.clone()),
            (self.injury.guid(), n.injury.clone()),
            (s.floor.guid(), n.floor_imu.clone()),
            (s.seat.guid(), n.seat_imu.clone()),
            (s.stroke.guid(), n.stroke.clone()),
            (s.gate.guid(), n.impact_velocity.clone()),
        ]
    }
}
