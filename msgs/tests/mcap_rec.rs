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

#[test]
fn schema_lists_each_dependency_once_after_the_top_level_text() {
    let s = InjuryAssessment::desc().ros2msg_schema();
    assert!(s.starts_with(InjuryAssessment::desc().definition.trim_end()));
    for dep in ["std_msgs/msg/Header", "builtin_interfaces/msg/Time", "seat_msgs/msg/SegmentPeak", "seat_msgs/msg/InjuryMeasure"] {
        assert_eq!(s.matches(&format!("\nMSG: {dep}\n")).count(), 1, "{dep}");
    }
    assert_eq!(s.matches(&format!("{}\nMSG: ", "=".repeat(80))).count(), 4);
}
