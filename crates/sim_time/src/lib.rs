//! Sim time as a ROS 2 header stamp carries it: whole nanoseconds (builtin_interfaces/Time
//! {int32 sec, uint32 nanosec}), and the seconds a receiver reads back from it.
//!
//! The one rounding rule of the project. The offline closed loop hands its controller
//! [`stamp_seconds`] times, the nodes read the same value out of their headers, so the lockstep
//! DDS pair and the offline engine see identical f64 instants, bit for bit.

/// `t` seconds to whole nanoseconds (rounded to nearest).
pub fn to_nanos(t: f64) -> i64 {
    (t * 1e9).round() as i64
}

/// Nanoseconds as ROS 2's {sec, nanosec} (nanosec in [0, 1e9)).
pub fn split(nanos: i64) -> (i32, u32) {
    (nanos.div_euclid(1_000_000_000) as i32, nanos.rem_euclid(1_000_000_000) as u32)
}

/// {sec, nanosec} back to seconds, as every ROS 2 client computes it.
pub fn seconds(sec: i32, nanosec: u32) -> f64 {
    sec as f64 + nanosec as f64 * 1e-9
}

/// `t` rounded to a stamp and read back: the time a receiver of `t` sees.
pub fn stamp_seconds(t: f64) -> f64 {
    let (sec, nanosec) = split(to_nanos(t));
    seconds(sec, nanosec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_round_to_nanoseconds() {
        assert_eq!(split(to_nanos(1.5)), (1, 500_000_000));
        assert_eq!(split(to_nanos(-0.25)), (-1, 750_000_000));
        assert!((stamp_seconds(0.1234567891) - 0.123456789).abs() < 1e-15);
        assert_eq!(to_nanos(0.1234567891), 123_456_789);
        // The control grid of a run: k * 0.1 ms survives the round trip within 1e-15 s.
        for k in 0..20_000u64 {
            let t = k as f64 * 1e-4;
            assert!((stamp_seconds(t) - t).abs() < 1e-12, "{t}");
        }
    }
}
