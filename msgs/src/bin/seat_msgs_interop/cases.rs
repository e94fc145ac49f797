//! The sample values every golden-byte and interop test exchanges, one "typical" and one
//! "awkward" (NaN with payloads, -NaN, ±inf, -0.0, subnormals, extremes, u64::MAX, 5 KB UTF-8
//! strings, odd string lengths) per type. Written a second time, independently, in Python
//! (tests/testlib/seat_types.py); msgs/tests/golden.rs proves both give the same bytes.

use seat_msgs::*;

pub const NAN_PAYLOAD: u64 = 0x7FF8_DEAD_BEEF_0001;
pub const NEG_NAN: u64 = 0xFFF8_0000_0000_0000;

pub fn long_utf8() -> String {
    format!("seat_base/{}", "Größe-座席-🚁;".repeat(256))
}

fn hdr(sec: i32, nanosec: u32, frame_id: &str) -> Header {
    Header { stamp: Time { sec, nanosec }, frame_id: frame_id.into() }
}

fn typical_hdr() -> Header {
    hdr(0, 61_200_000, "seat_base")
}

fn peak(peak_deceleration: f64, time: f64) -> SegmentPeak {
    SegmentPeak { peak_deceleration, time }
}

fn measure(value: f64, moderate: f64, severe: f64, level: u8) -> InjuryMeasure {
    InjuryMeasure { value, moderate, severe, level }
}

pub fn time() -> Vec<(&'static str, Time)> {
    vec![("typical", Time { sec: 12, nanosec: 345_678_901 }), ("awkward", Time { sec: i32::MIN, nanosec: u32::MAX })]
}

pub fn header() -> Vec<(&'static str, Header)> {
    vec![("typical", typical_hdr()), ("awkward", hdr(i32::MAX, 999_999_999, &long_utf8()))]
}

pub fn clock() -> Vec<(&'static str, Clock)> {
    vec![("typical", Clock { clock: Time { sec: 1, nanosec: 500_000_000 } }), ("awkward", Clock { clock: Time { sec: -1, nanosec: 0 } })]
}

pub fn seat_state() -> Vec<(&'static str, SeatState)> {
    vec![
        (
            "typical",
            SeatState {
                header: typical_hdr(),
                seq: 612,
                floor_position: 0.10053,
                floor_velocity: 0.0,
                floor_acceleration: 0.0,
                seat_position: 0.24318,
                seat_velocity: -1.25,
                seat_acceleration: -312.75,
            },
        ),
        (
            "awkward",
            SeatState {
                header: hdr(0, 0, ""),
                seq: u64::MAX,
                floor_position: f64::NAN,
                floor_velocity: f64::INFINITY,
                floor_acceleration: f64::NEG_INFINITY,
                seat_position: -0.0,
                seat_velocity: 5e-324,
                seat_acceleration: f64::MAX,
            },
        ),
    ]
}

pub fn body_accelerations() -> Vec<(&'static str, BodyAccelerations)> {
    vec![
        (
            "typical",
            BodyAccelerations {
                header: typical_hdr(),
                seq: 612,
                seat_acceleration: -312.75,
                pelvis_acceleration: -280.5,
                upper_torso_acceleration: -190.25,
                viscera_acceleration: -150.125,
                head_acceleration: -120.0625,
            },
        ),
        (
            "awkward",
            BodyAccelerations {
                header: hdr(-7, 1, &long_utf8()),
                seq: 0,
                seat_acceleration: f64::from_bits(NAN_PAYLOAD),
                pelvis_acceleration: f64::from_bits(NEG_NAN),
                upper_torso_acceleration: f64::MIN,
                viscera_acceleration: -0.0,
                head_acceleration: 1e-310,
            },
        ),
    ]
}

pub fn yield_force_command() -> Vec<(&'static str, YieldForceCommand)> {
    vec![
        ("typical", YieldForceCommand { header: typical_hdr(), state_seq: 612, desired_force: 1500.0, yield_force: 1397.3154 }),
        ("awkward", YieldForceCommand { header: hdr(0, 1, "x"), state_seq: u64::MAX - 1, desired_force: -0.0, yield_force: f64::NAN }),
    ]
}

pub fn segment_peak() -> Vec<(&'static str, SegmentPeak)> {
    vec![("typical", peak(28.51, 0.0612)), ("awkward", peak(f64::INFINITY, f64::NAN))]
}

pub fn injury_measure() -> Vec<(&'static str, InjuryMeasure)> {
    vec![("typical", measure(3123.5, 3800.0, 10000.0, 0)), ("awkward", measure(f64::NAN, f64::NEG_INFINITY, f64::INFINITY, 255))]
}

pub fn injury_assessment() -> Vec<(&'static str, InjuryAssessment)> {
    let z = |level| measure(0.0, 0.0, 0.0, level);
    vec![
        (
            "typical",
            InjuryAssessment {
                header: hdr(0, 200_000_000, "seat_base"),
                suspension: "semi_active_mr".into(),
                sink_rate: 6.71,
                shock_duration: 0.03,
                seat: peak(31.2, 0.0601),
                pelvis: peak(22.4, 0.0623),
                upper_torso: peak(18.1, 0.0655),
                viscera: peak(16.0, 0.0671),
                head: peak(14.2, 0.0702),
                pelvis_force: measure(3380.0, 3800.0, 10000.0, 0),
                upper_torso_compression: measure(4100.0, 4000.0, 7400.0, 1),
                upper_torso_tension: measure(900.0, 1600.0, 3300.0, 0),
                viscera_force: measure(2600.0, 1000.0, 2500.0, 2),
                hic15: measure(87.5, 700.0, 1000.0, 0),
                hic15_t1: 0.0581,
                hic15_t2: 0.0731,
                max_stroke: 0.0503,
                end_stop_hit: true,
                end_stop_time: 0.0577,
                commands_received: 200,
                commands_rejected: 1,
                commands_late: 2,
                commands_missing: 3,
                fallback_activations: 1,
                fallback_active_at_end: false,
            },
        ),
        (
            "awkward",
            InjuryAssessment {
                header: hdr(i32::MIN, u32::MAX, &long_utf8()),
                suspension: format!("passive_mr/{}", long_utf8()),
                sink_rate: -0.0,
                shock_duration: f64::INFINITY,
                seat: peak(f64::NAN, f64::from_bits(NEG_NAN)),
                pelvis: peak(f64::NEG_INFINITY, 5e-324),
                upper_torso: peak(f64::from_bits(NAN_PAYLOAD), -0.0),
                viscera: peak(0.0, 0.0),
                head: peak(f64::MAX, -1e-310),
                pelvis_force: z(0),
                upper_torso_compression: z(1),
                upper_torso_tension: z(2),
                viscera_force: z(255),
                hic15: measure(f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 7),
                hic15_t1: f64::NAN,
                hic15_t2: f64::NEG_INFINITY,
                max_stroke: -0.0,
                end_stop_hit: false,
                end_stop_time: f64::NAN,
                commands_received: u64::MAX,
                commands_rejected: 0,
                commands_late: u64::MAX - 1,
                commands_missing: 1,
                fallback_activations: 1 << 63,
                fallback_active_at_end: true,
            },
        ),
    ]
}

/// Calls `$m!(TypeName, cases_fn)` for every type, in the fixtures' order.
#[macro_export]
macro_rules! for_each_type {
    ($m:ident) => {
        $m!(Time, time);
        $m!(Header, header);
        $m!(Clock, clock);
        $m!(SeatState, seat_state);
        $m!(BodyAccelerations, body_accelerations);
        $m!(YieldForceCommand, yield_force_command);
        $m!(SegmentPeak, segment_peak);
        $m!(InjuryMeasure, injury_measure);
        $m!(InjuryAssessment, injury_assessment);
    };
}
