//! `input:=sensors`: the rig's instrument topics read into the estimator, and the estimate
//! published at each tick.

use seat_msgs::msg::SeatState;
use seat_msgs::topics::typed;

use crate::sensors;

/// The sensor topics' readers and the estimate's publisher (`input:=sensors`).
pub struct SensorReaders {
    floor: ros2_client::Subscription<seat_msgs::sensor_msgs::Imu>,
    seat: ros2_client::Subscription<seat_msgs::sensor_msgs::Imu>,
    stroke: ros2_client::Subscription<seat_msgs::sensor_msgs::JointState>,
    gate: ros2_client::Subscription<seat_msgs::geometry_msgs::TwistStamped>,
    pub estimated: ros2_client::Publisher<SeatState>,
}

impl SensorReaders {
    pub fn create(node: &mut ros2_client::Node, id: &ros_node_kit::NodeIdentity) -> Result<Self, Box<dyn std::error::Error>> {
        let (floor, _) = seat_node::create_topic(node, id, &typed::FLOOR_IMU)?;
        let (seat, _) = seat_node::create_topic(node, id, &typed::SEAT_IMU)?;
        let (stroke, _) = seat_node::create_topic(node, id, &typed::STROKE)?;
        let (gate, _) = seat_node::create_topic(node, id, &typed::IMPACT_VELOCITY)?;
        let (est, _) = seat_node::create_topic(node, id, &typed::ESTIMATED_STATE)?;
        Ok(SensorReaders {
            floor: node.create_subscription(&floor, None)?,
            seat: node.create_subscription(&seat, None)?,
            stroke: node.create_subscription(&stroke, None)?,
            gate: node.create_subscription(&gate, None)?,
            estimated: node.create_publisher(&est, None)?,
        })
    }

    /// The endpoints' GUIDs with their resolved topic names.
    pub fn endpoints(&self, id: &ros_node_kit::NodeIdentity) -> Vec<(seat_node::qos_watch::GUID, String)> {
        use seat_msgs::topics as t;
        let name = |n: &str| id.resolve_topic(n).unwrap_or_else(|_| n.to_string());
        vec![
            (self.floor.guid(), name(t::FLOOR_IMU)),
            (self.seat.guid(), name(t::SEAT_IMU)),
            (self.stroke.guid(), name(t::STROKE)),
            (self.gate.guid(), name(t::IMPACT_VELOCITY)),
            (self.estimated.guid(), name(t::ESTIMATED_STATE)),
        ]
    }

    /// Everything that arrived since the last tick, into the estimator in acquisition order (the
    /// writer published them before the tick, so by the tick they are here).
    pub fn drain(&self, input: &mut sensors::SensorInput) {
        use seat_node::sensor_wire as w;
        while let Ok(Some((g, _))) = self.gate.take() {
            input.on_impact_velocity(w::impact_velocity(&g));
        }
        let mut samples = Vec::new();
        while let Ok(Some((m, _))) = self.floor.take() {
            samples.push(w::floor_reading(&m));
        }
        while let Ok(Some((m, _))) = self.seat.take() {
            samples.push(w::seat_reading(&m));
        }
        while let Ok(Some((m, _))) = self.stroke.take() {
            match w::stroke_reading(&m) {
                Some(r) => samples.push(r),
                None => input.on_unusable_stroke(),
            }
        }
        sensors::in_acquisition_order(&mut samples);
        for (t, r) in samples {
            input.on_sample(t, r);
        }
    }
}

/// The estimate at a tick, as a SeatState (the tick's header and seq; accelerations as estimated).
pub fn estimated_state(tick: &SeatState, e: &seat_estimator::Estimate) -> SeatState {
    SeatState {
        header: tick.header.clone(),
        seq: tick.seq,
        floor_position: e.floor_position,
        floor_velocity: e.floor_velocity,
        floor_acceleration: e.floor_acceleration,
        seat_position: e.seat_position,
        seat_velocity: e.seat_velocity,
        seat_acceleration: e.seat_acceleration,
    }
}
