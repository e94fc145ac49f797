//! The rig's instruments on standard ROS topics, both ways: a DAQ sample (`seat_sensors`) as the
//! message a rig bridge would publish, and a received message as the estimator's reading
//! (`seat_estimator`). Signs and frames, in one place:
//!
//! | topic | type | value | frame / name |
//! |---|---|---|---|
//! | `seat/sensors/floor_imu` | sensor_msgs/Imu | `linear_acceleration.z` = specific force, z up (REP 103): +9.81 m/s² at rest | `floor_accelerometer` |
//! | `seat/sensors/seat_imu` | sensor_msgs/Imu | the same, on the seat pan | `seat_accelerometer` |
//! | `seat/sensors/stroke` | sensor_msgs/JointState | `position[0]` = z1 - z0, m, compression positive (the joint's axis points down) | joint `seat_stroke`, frame `seat_base` |
//! | `seat/sensors/impact_velocity` | geometry_msgs/TwistStamped | `twist.linear.z` = carriage velocity at impact, m/s, REP 103 (negative moving down) | `floor_accelerometer` |
//!
//! Stamps are the DAQ's acquisition time, t = 0 at impact (negative in the pre-trigger record).
//! Single-axis accelerometers: x and y are not measured (variance [`UNMEASURED`]), orientation and
//! angular velocity unknown (element 0 of their covariance = -1, the message's convention).

use seat_estimator::Reading;
use seat_msgs::geometry_msgs::{Quaternion, Twist, TwistStamped, Vector3};
use seat_msgs::sensor_msgs::{Imu, JointState};
use seat_sensors::{ChannelId, SensorSample};

pub const FLOOR_FRAME: &str = "floor_accelerometer";
pub const SEAT_FRAME: &str = "seat_accelerometer";
pub const STROKE_JOINT: &str = "seat_stroke";
pub const STROKE_FRAME: &str = "seat_base";
/// Variance given to an axis a single-axis accelerometer does not measure, (m/s²)².
pub const UNMEASURED: f64 = 1e9;

/// One DAQ sample as its message.
pub enum SensorMessage {
    Floor(Imu),
    Seat(Imu),
    Stroke(JointState),
}

/// A sample as the message a rig bridge publishes; `noise_rms` is the channel's 1-σ noise
/// (the covariance of the measured axis).
pub fn to_message(s: &SensorSample, noise_rms: f64) -> SensorMessage {
    let header = |frame: &str| seat_msgs::Header { stamp: seat_msgs::Time::from_secs_f64(s.time), frame_id: frame.into() };
    let unknown = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let imu = |frame| Imu {
        header: header(frame),
        orientation: Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 },
        orientation_covariance: unknown,
        angular_velocity: Vector3::default(),
        angular_velocity_covariance: unknown,
        linear_acceleration: Vector3 { x: 0.0, y: 0.0, z: s.value },
        linear_acceleration_covariance: [UNMEASURED, 0.0, 0.0, 0.0, UNMEASURED, 0.0, 0.0, 0.0, noise_rms * noise_rms],
    };
    match s.channel {
        ChannelId::FloorAccelerometer => SensorMessage::Floor(imu(FLOOR_FRAME)),
        ChannelId::SeatAccelerometer => SensorMessage::Seat(imu(SEAT_FRAME)),
        ChannelId::Stroke => SensorMessage::Stroke(JointState {
            header: header(STROKE_FRAME),
            name: vec![STROKE_JOINT.into()],
            position: vec![s.value],
            velocity: vec![],
            effort: vec![],
        }),
    }
}

/// The light gate's message: `v0` m/s downward at impact (t = 0).
pub fn impact_velocity_message(v0: f64) -> TwistStamped {
    TwistStamped {
        header: seat_msgs::Header { stamp: seat_msgs::Time::from_secs_f64(0.0), frame_id: FLOOR_FRAME.into() },
        twist: Twist { linear: Vector3 { x: 0.0, y: 0.0, z: -v0 }, angular: Vector3::default() },
    }
}

/// The impact velocity (downward positive) in a light-gate message.
pub fn impact_velocity(m: &TwistStamped) -> f64 {
    -m.twist.linear.z
}

/// (acquisition time, reading) of an accelerometer message.
pub fn floor_reading(m: &Imu) -> (f64, Reading) {
    (m.header.stamp.as_secs_f64(), Reading::FloorAcceleration(m.linear_acceleration.z))
}

pub fn seat_reading(m: &Imu) -> (f64, Reading) {
    (m.header.stamp.as_secs_f64(), Reading::SeatAcceleration(m.linear_acceleration.z))
}

/// (acquisition time, reading) of a stroke message: the joint named `seat_stroke`, or the only
/// joint when there is one (a bridge may name its axis otherwise); None when neither.
pub fn stroke_reading(m: &JointState) -> Option<(f64, Reading)> {
    let i = m.name.iter().position(|n| n == STROKE_JOINT).or((m.position.len() == 1).then_some(0))?;
    Some((m.header.stamp.as_secs_f64(), Reading::Stroke(*m.position.get(i)?)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_round_trip_through_their_messages() {
        let s = SensorSample { channel: ChannelId::SeatAccelerometer, time: -0.0123, available: 0.0, value: 9.80665 };
        let SensorMessage::Seat(m) = to_message(&s, 0.24) else { panic!() };
        assert_eq!(m.header.frame_id, SEAT_FRAME);
        assert_eq!(m.orientation_covariance[0], -1.0);
        assert!((m.linear_acceleration_covariance[8] - 0.0576).abs() < 1e-12);
        let (t, r) = seat_reading(&m);
        assert!((t + 0.0123).abs() < 1e-9 && r == Reading::SeatAcceleration(9.80665), "{t} {r:?}");
        let s = SensorSample { channel: ChannelId::Stroke, time: 0.001, available: 0.0, value: 0.05 };
        let SensorMessage::Stroke(j) = to_message(&s, 1e-4) else { panic!() };
        assert_eq!(stroke_reading(&j), Some((0.001, Reading::Stroke(0.05))));
        let other = JointState { name: vec!["a".into(), "b".into()], position: vec![1.0, 2.0], ..Default::default() };
        assert_eq!(stroke_reading(&other), None);
        assert_eq!(impact_velocity(&impact_velocity_message(6.71)), 6.71);
        assert!(impact_velocity_message(6.71).twist.linear.z < 0.0, "REP 103: moving down is -z");
    }
}
