//! Property: any value of every field type (any f64 bit pattern, any u64, any UTF-8 string)
//! survives encode -> decode bit for bit, and the encoding's length is what plain CDR predicts.

use proptest::prelude::*;
use seat_msgs::*;

fn any_f64() -> impl Strategy<Value = f64> {
    any::<u64>().prop_map(f64::from_bits)
}

fn any_header() -> impl Strategy<Value = Header> {
    (any::<i32>(), any::<u32>(), ".{0,40}").prop_map(|(sec, nanosec, frame_id)| Header { stamp: Time { sec, nanosec }, frame_id })
}

fn bits(s: &SeatState) -> Vec<u64> {
    [s.floor_position, s.floor_velocity, s.floor_acceleration, s.seat_position, s.seat_velocity, s.seat_acceleration]
        .iter()
        .map(|x| x.to_bits())
        .collect()
}

proptest! {
  #[test]
  fn seat_state_roundtrips(h in any_header(), seq in any::<u64>(), f in proptest::array::uniform6(any_f64())) {
    let s = SeatState { header: h, seq, floor_position: f[0], floor_velocity: f[1],
      floor_acceleration: f[2], seat_position: f[3], seat_velocity: f[4], seat_acceleration: f[5] };
    let bytes = cdr::encode(&s).unwrap();
    // 4 header + 8 stamp + 4 len + string + NUL, padded to 8 (from body start), + 8 seq + 48.
    let str_end = 8 + 4 + s.header.frame_id.len() + 1;
    prop_assert_eq!(bytes.len(), 4 + str_end.div_ceil(8) * 8 + 8 + 48);
    let back: SeatState = cdr::decode(&bytes).unwrap();
    prop_assert_eq!(bits(&back), bits(&s));
    prop_assert_eq!(back.seq, seq);
    prop_assert_eq!(&back.header, &s.header);
  }

  #[test]
  fn command_roundtrips(h in any_header(), seq in any::<u64>(), u in any_f64(), uf in any_f64()) {
    let c = YieldForceCommand { header: h, state_seq: seq, desired_force: u, yield_force: uf };
    let back: YieldForceCommand = cdr::decode(&cdr::encode(&c).unwrap()).unwrap();
    prop_assert_eq!(back.desired_force.to_bits(), u.to_bits());
    prop_assert_eq!(back.yield_force.to_bits(), uf.to_bits());
    prop_assert_eq!(back.state_seq, seq);
  }

  #[test]
  fn time_from_nanos_roundtrips(n in -(1i64 << 61)..(1i64 << 61)) {
    let t = Time::from_nanos(n);
    prop_assert!(t.nanosec < 1_000_000_000);
    // Within the i32 range of seconds the conversion is exact.
    if (i32::MIN as i64 * 1_000_000_000..i32::MAX as i64 * 1_000_000_000).contains(&n) {
      prop_assert_eq!(t.to_nanos(), n);
    }
  }
}

#[test]
fn time_of_negative_nanos_is_normalised_like_rclcpp() {
    // -1.7 s is {sec: -2, nanosec: 3e8} (builtin_interfaces/Time's own comment).
    assert_eq!(Time::from_nanos(-1_700_000_000), Time { sec: -2, nanosec: 300_000_000 });
    assert_eq!(Time::from_secs_f64(0.0612), Time { sec: 0, nanosec: 61_200_000 });
}

#[test]
fn injury_measure_levels() {
    assert_eq!(InjuryMeasure::judged(3799.9, 3800.0, 10000.0).level, InjuryMeasure::LEVEL_BELOW_MODERATE);
    assert_eq!(InjuryMeasure::judged(3800.0, 3800.0, 10000.0).level, InjuryMeasure::LEVEL_MODERATE);
    assert_eq!(InjuryMeasure::judged(10000.0, 3800.0, 10000.0).level, InjuryMeasure::LEVEL_SEVERE);
    // NaN is not below a threshold in any sense, but it crosses none either.
    assert_eq!(InjuryMeasure::judged(f64::NAN, 3800.0, 10000.0).level, InjuryMeasure::LEVEL_BELOW_MODERATE);
}
