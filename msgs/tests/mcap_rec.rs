//! McapRecorder, read back with the mcap crate's own reader (the Python read-back test in
//! tests/msgs/test_mcap.py checks it against an independent decoder).

use seat_msgs::*;

fn tmpfile(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("seat_msgs_{}_{name}.mcap", std::process::id()))
}

#[test]
fn records_ros2_profile_with_cdr_payloads() {
    let path = tmpfile("rec");
    let s = SeatState { seq: 7, seat_velocity: -0.0, floor_position: f64::NAN, ..Default::default() };
    let c = YieldForceCommand { state_seq: 7, yield_force: 1500.0, ..Default::default() };
    let mut rec = McapRecorder::create(&path).unwrap();
    rec.record(topics::SEAT_STATE, &s, 10).unwrap();
    rec.record(topics::YIELD_FORCE_COMMAND, &c, 20).unwrap();
    rec.record(topics::SEAT_STATE, &SeatState { seq: 8, ..s.clone() }, 30).unwrap();
    rec.finish().unwrap();

    let bytes = std::fs::read(&path).unwrap();
    let msgs: Vec<_> = mcap::MessageStream::new(&bytes).unwrap().map(|m| m.unwrap()).collect();
    assert_eq!(msgs.len(), 3);
    let m0 = &msgs[0];
    assert_eq!(m0.channel.topic, "/seat/state");
    assert_eq!(m0.channel.message_encoding, "cdr");
    let schema = m0.channel.schema.as_ref().unwrap();
    assert_eq!(schema.name, "seat_msgs/msg/SeatState");
    assert_eq!(schema.encoding, "ros2msg");
    assert_eq!(schema.data.as_ref(), SeatState::desc().ros2msg_schema().as_bytes());
    assert_eq!(m0.log_time, 10);
    assert_eq!(m0.sequence, 1);
    assert_eq!(m0.data.as_ref(), cdr::encode(&s).unwrap().as_slice());
    let back: SeatState = cdr::decode(&m0.data).unwrap();
    assert!(back.floor_position.is_nan() && back.seat_velocity.is_sign_negative());
    assert_eq!(msgs[1].channel.topic, "/seat/yield_force_command");
    assert_eq!(cdr::decode::<YieldForceCommand>(&msgs[1].data).unwrap(), c);
    assert_eq!((msgs[2].sequence, msgs[2].log_time), (2, 30));
    std::fs::remove_file(&path).ok();
}

#[test]
fn a_topic_keeps_its_type() {
    let path = tmpfile("type");
    let mut rec = McapRecorder::create(&path).unwrap();
    rec.record("seat/state", &SeatState::default(), 1).unwrap();
    let err = rec.record("/seat/state", &Clock::default(), 2).unwrap_err();
    assert!(matches!(err, mcap_rec::RecordError::TypeChanged { .. }), "{err}");
    rec.finish().unwrap();
    std::fs::remove_file(&path).ok();
}

/// One dependency as rosbag2 appends it: a newline, 80 `=`, `MSG: ` and the name as the field
/// writes it, then its text.
fn appended(name: &str, text: &str) -> String {
    format!("\n{}\nMSG: {name}\n{text}", "=".repeat(80))
}

/// rosbag2's schema for InjuryAssessment, spelled out from the files themselves: the root's file
/// verbatim; its dependencies in sorted order (`seat_msgs/...` < `std_msgs/...`), each headed by
/// a newline, 80 `=` and `MSG: ` with the name as its field writes it; Header's own dependency
/// expanded right after Header's text (depth first).
#[test]
fn schema_is_concatenated_as_rosbag2_does() {
    let header_and_time = appended("std_msgs/Header", include_str!("../ros/std_msgs/msg/Header.msg"))
        + &appended("builtin_interfaces/Time", include_str!("../ros/builtin_interfaces/msg/Time.msg"));
    let expected = [
        include_str!("../msg/InjuryAssessment.msg").to_string(),
        appended("seat_msgs/InjuryMeasure", include_str!("../msg/InjuryMeasure.msg")),
        appended("seat_msgs/SegmentPeak", include_str!("../msg/SegmentPeak.msg")),
        header_and_time.clone(),
    ]
    .concat();
    assert_eq!(InjuryAssessment::desc().ros2msg_schema(), expected);
    assert_eq!(SeatState::desc().ros2msg_schema(), include_str!("../msg/SeatState.msg").to_string() + &header_and_time);
}

/// DiagnosticArray names `DiagnosticStatus` unqualified and nests KeyValue two levels down:
/// the heading gets the package prefix, and KeyValue comes inside DiagnosticStatus's expansion,
/// before the alphabetically later `std_msgs/Header`.
#[test]
fn unqualified_and_deep_dependencies_are_headed_as_rosbag2_heads_them() {
    let s = diagnostic_msgs::DiagnosticArray::desc().ros2msg_schema();
    let headings: Vec<&str> = s.lines().filter_map(|l| l.strip_prefix("MSG: ")).collect();
    assert_eq!(headings, ["diagnostic_msgs/DiagnosticStatus", "diagnostic_msgs/KeyValue", "std_msgs/Header", "builtin_interfaces/Time"]);
    let imu = sensor_msgs::Imu::desc().ros2msg_schema();
    let headings: Vec<&str> = imu.lines().filter_map(|l| l.strip_prefix("MSG: ")).collect();
    assert_eq!(headings, ["geometry_msgs/Quaternion", "geometry_msgs/Vector3", "std_msgs/Header", "builtin_interfaces/Time"]);
}

/// Every type this crate records expands (no name in a .msg that its descriptor lacks), each
/// nested type exactly once, and every heading is a type the descriptor nests.
#[test]
fn every_type_expands_with_each_nested_type_once() {
    let mut types = all_types();
    types.extend(sensor_types());
    types.push(diagnostic_msgs::DiagnosticArray::desc());
    for d in types {
        let s = d.ros2msg_schema();
        let mut headings: Vec<String> = s.lines().filter_map(|l| l.strip_prefix("MSG: ")).map(String::from).collect();
        headings.sort();
        let mut nested: Vec<String> = d.dependencies().iter().map(|n| n.msg_name()).collect();
        nested.sort();
        assert_eq!(headings, nested, "{}", d.full_name());
        assert!(s.starts_with(d.definition), "{}", d.full_name());
    }
}

/// rosbag2's regex on the lines it must and must not take: comments, constants, arrays, bounded
/// arrays, defaults, indentation.
#[test]
fn field_types_are_read_as_rosbag2_reads_them() {
    let text = "# Header header\nstd_msgs/Header header\n  Point[<=3] pts\nbyte OK=0\nfloat64 x 0\ngeometry_msgs/Vector3[9] v # c\n";
    let deps: Vec<String> = seat_msgs::desc::text_dependencies(text, "geometry_msgs").into_iter().collect();
    assert_eq!(deps, ["geometry_msgs/Point", "geometry_msgs/Vector3", "std_msgs/Header"]);
}
