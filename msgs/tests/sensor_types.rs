//! The standard sensor types the rig topics use: their plain-CDR layout, built by hand from the
//! XCDR1 rules (fixed arrays without a length, sequences with a u32 count, 8-byte alignment of
//! f64 from the start of the body), and their .msg text as ROS 2 defines it.

use seat_msgs::geometry_msgs::{Quaternion, Vector3};
use seat_msgs::sensor_msgs::{Imu, JointState};
use seat_msgs::{cdr, Header, RosMsg, Time};

fn header(frame: &str) -> (Header, Vec<u8>) {
    let h = Header { stamp: Time { sec: 1, nanosec: 2 }, frame_id: frame.into() };
    let mut b = Vec::new();
    b.extend(1i32.to_le_bytes());
    b.extend(2u32.to_le_bytes());
    b.extend((frame.len() as u32 + 1).to_le_bytes());
    b.extend(frame.as_bytes());
    b.push(0);
    (h, b)
}

fn pad8(b: &mut Vec<u8>) {
    while !b.len().is_multiple_of(8) {
        b.push(0);
    }
}

#[test]
fn imu_is_plain_cdr() {
    let (h, mut want) = header("seat_pan");
    let mut cov = [0.0; 9];
    cov[0] = -1.0;
    let msg = Imu {
        header: h,
        orientation: Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 },
        orientation_covariance: cov,
        angular_velocity: Vector3::default(),
        angular_velocity_covariance: cov,
        linear_acceleration: Vector3 { x: 0.0, y: 0.0, z: 9.80665 },
        linear_acceleration_covariance: [0.25, 0.0, 0.0, 0.0, 0.25, 0.0, 0.0, 0.0, 0.25],
    };
    pad8(&mut want);
    for v in [0.0, 0.0, 0.0, 1.0]
        .into_iter()
        .chain(cov)
        .chain([0.0; 3])
        .chain(cov)
        .chain([0.0, 0.0, 9.80665])
        .chain(msg.linear_acceleration_covariance)
    {
        want.extend(f64::to_le_bytes(v));
    }
    assert_eq!(cdr::to_body(&msg).unwrap(), want);
    assert_eq!(cdr::decode::<Imu>(&cdr::encode(&msg).unwrap()).unwrap(), msg);
}

#[test]
fn joint_state_is_plain_cdr() {
    let (h, mut want) = header("seat_base");
    let msg = JointState { header: h, name: vec!["seat_stroke".into()], position: vec![0.095], velocity: vec![], effort: vec![] };
    while !want.len().is_multiple_of(4) {
        want.push(0); // the count of `name` aligned to 4
    }
    want.extend(1u32.to_le_bytes());
    want.extend(12u32.to_le_bytes());
    want.extend(b"seat_stroke\0");
    want.extend(1u32.to_le_bytes());
    pad8(&mut want);
    want.extend(0.095f64.to_le_bytes());
    want.extend(0u32.to_le_bytes()); // velocity: empty
    want.extend(0u32.to_le_bytes()); // effort: empty
    assert_eq!(cdr::to_body(&msg).unwrap(), want);
}

#[test]
fn definitions_carry_the_ros_field_lines() {
    let imu = Imu::desc();
    let fields: Vec<String> = imu.fields.iter().map(|f| format!("{} {}", f.ty.msg_name(), f.name)).collect();
    assert_eq!(
        fields,
        [
            "std_msgs/Header header",
            "geometry_msgs/Quaternion orientation",
            "float64[9] orientation_covariance",
            "geometry_msgs/Vector3 angular_velocity",
            "float64[9] angular_velocity_covariance",
            "geometry_msgs/Vector3 linear_acceleration",
            "float64[9] linear_acceleration_covariance",
        ]
    );
    for line in fields.iter().skip(1) {
        let short = line.replace("std_msgs/", "").trim().to_string();
        assert!(imu.definition.contains(&short), "{short}");
    }
    assert!(JointState::desc().definition.contains("string[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n"));
    // The MCAP schema names every nested type once.
    let schema = imu.ros2msg_schema();
    for dep in ["MSG: std_msgs/Header\n", "MSG: geometry_msgs/Quaternion\n", "MSG: geometry_msgs/Vector3\n"] {
        assert_eq!(schema.matches(dep).count(), 1, "{dep}");
    }
    // REP 2011 ids: float64[9] = 11 + 48 with capacity 9; string[] = 17 + 144.
    let json = imu.type_description_json();
    assert!(json.contains("\"name\": \"orientation_covariance\", \"type\": {\"type_id\": 59, \"capacity\": 9"), "{json}");
    assert!(JointState::desc().type_description_json().contains("\"name\": \"name\", \"type\": {\"type_id\": 161, \"capacity\": 0"));
}
