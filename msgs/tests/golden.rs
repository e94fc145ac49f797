//! Golden bytes: the Rust encoding of every case equals, byte for byte, what Eclipse Cyclone
//! DDS's Python encoder produced for the same values (tests/msgs/fixtures/*.bin, written by
//! tests/msgs/gen_fixtures.py and committed). Decoding the fixture gives back the same bits.

#[path = "../src/bin/seat_msgs_interop/cases.rs"]
#[allow(dead_code)]
mod cases;

use seat_msgs::cdr;
use std::path::PathBuf;

fn fixture(type_name: &str, case: &str) -> Vec<u8> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/msgs/fixtures").join(format!("{type_name}.{case}.bin"));
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

macro_rules! check_type {
    ($t:ident, $cases:ident) => {{
        let cs = cases::$cases();
        assert_eq!(cs.len(), 2, "{}", stringify!($t));
        for (case, msg) in cs {
            let want = fixture(stringify!($t), case);
            let got = cdr::encode(&msg).unwrap();
            assert!(
                got == want,
                "{}.{case}: Rust bytes differ from Cyclone's\n rust:    {}\n cyclone: {}",
                stringify!($t),
                hex(&got),
                hex(&want)
            );
            // And back: decoding Cyclone's bytes re-encodes to the same bytes (bit-exact floats).
            let back: seat_msgs::$t = cdr::decode(&want).unwrap();
            assert_eq!(cdr::encode(&back).unwrap(), want, "{}.{case} decode", stringify!($t));
        }
    }};
}

#[test]
fn rust_bytes_equal_cyclone_dds_bytes() {
    use seat_msgs::*;
    for_each_type!(check_type);
}

#[test]
fn awkward_values_survive_bit_for_bit() {
    // Not only equal bytes: the decoded floats carry the exact bit patterns (NaN payload, sign).
    let want = fixture("BodyAccelerations", "awkward");
    let m: seat_msgs::BodyAccelerations = cdr::decode(&want).unwrap();
    assert_eq!(m.seat_acceleration.to_bits(), cases::NAN_PAYLOAD);
    assert_eq!(m.pelvis_acceleration.to_bits(), cases::NEG_NAN);
    assert_eq!(m.viscera_acceleration.to_bits(), (-0.0f64).to_bits());
    assert_eq!(m.header.frame_id, cases::long_utf8());
    let s: seat_msgs::SeatState = cdr::decode(&fixture("SeatState", "awkward")).unwrap();
    assert_eq!(s.seq, u64::MAX);
    assert_eq!(s.floor_acceleration, f64::NEG_INFINITY);
}

#[test]
fn layout_is_plain_cdr_le() {
    // Known layout of Header.typical: encapsulation CDR_LE, int32 sec, uint32 nanosec, string as
    // uint32 length including the NUL, bytes, NUL.
    let want = fixture("Header", "typical");
    let mut expect = vec![0x00, 0x01, 0x00, 0x00];
    expect.extend(0i32.to_le_bytes());
    expect.extend(61_200_000u32.to_le_bytes());
    expect.extend(10u32.to_le_bytes());
    expect.extend(b"seat_base\0");
    assert_eq!(want, expect);
    // A uint64 after a string starts at a multiple of 8 from the body start: padding bytes.
    let yc = fixture("YieldForceCommand", "awkward");
    // body: sec(4) nanosec(4) len(4) "x\0"(2) pad(2) -> state_seq at body offset 16
    assert_eq!(&yc[4 + 12..4 + 16], &[b'x', 0, 0, 0]);
    assert_eq!(&yc[4 + 16..4 + 24], &(u64::MAX - 1).to_le_bytes());
}

#[test]
fn decode_rejects_a_wrong_type() {
    // A SeatState payload is not a YieldForceCommand: bytes left over must be an error.
    let s = fixture("SeatState", "typical");
    assert!(cdr::decode::<seat_msgs::YieldForceCommand>(&s).is_err());
    // Wrong encapsulation (big-endian CDR_BE = 00 00) is refused.
    let mut be = s.clone();
    be[1] = 0x00;
    assert!(cdr::decode::<seat_msgs::SeatState>(&be).is_err());
}
