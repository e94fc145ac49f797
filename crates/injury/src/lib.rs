//! Injury measures of Choi & Wereley (2005), "Biodynamic response mitigation to shock loads
//! using magnetorheological helicopter crew seat suspensions", as a pure library (no DDS, no I/O).
//!
//! The paper judges a seat suspension by (i) the peak force on each body segment of the lumped
//! occupant model, segment mass × peak deceleration, for the pelvis, the upper torso (split by the
//! sign of z5 - z3 into cervical compression and tension) and the viscera; (ii) the head injury
//! criterion HIC15 (Eq. 31) of the head's resultant acceleration in g; and (iii) for sinusoidal
//! vibration, the transmissibility, rms segment acceleration over rms floor acceleration. The
//! moderate / severe thresholds of its "Injury Assessment Criteria" section are the
//! [`Thresholds::default`] values. Units are SI (forces in N, times in s, accelerations in m/s²),
//! except that HIC takes accelerations in g ([`G`]). z is positive downward, so deceleration = -z̈;
//! the peak measures use |deceleration| and do not depend on that sign.
//!
//! ```
//! use injury::*;
//! // A 30 ms half-sine of 50 g on the head, sampled every 10 µs.
//! let t: Vec<f64> = (0..=3000).map(|k| k as f64 * 1e-5).collect();
//! let a_g: Vec<f64> = t.iter().map(|&t| 50.0 * (std::f64::consts::PI * t / 0.03).sin()).collect();
//! let h = hic15(&t, &a_g);
//! assert!((h.value - 203.94).abs() < 0.01); // centred 15 ms window, average 0.9003·50 g
//!
//! let forces = SegmentForces {
//!     pelvis: peak_force(27.2, &[0.0, 150.0, -90.0]), // kg × m/s² = 4080 N
//!     upper_torso_compression: 3210.0,
//!     upper_torso_tension: 900.0,
//!     viscera: 870.0,
//! };
//! let rows = injury_table(&forces, h.value, &Thresholds::default());
//! assert_eq!(rows[0].level, InjuryLevel::Moderate); // 4.08 kN >= 3.8 kN
//! println!("{}", format_injury_tables(&[("semi-active MR", rows)]));
//! ```

mod crossing;
mod hic;
mod peaks;
mod table;
mod thresholds;
mod transmissibility;

pub use crossing::first_crossing;
pub use hic::{hic, hic15, Hic, HicStream, HIC15_WINDOW};
pub use peaks::{peak_abs, peak_force, upper_torso_split, Peak, PeakTracker, SegmentForces, TorsoSplit};
pub use table::{format_injury_table, format_injury_tables, injury_table, InjuryRow};
pub use thresholds::{InjuryLevel, Threshold, ThresholdError, Thresholds};
pub use transmissibility::{rms, rms_over, transmissibility, try_transmissibility, TransmissibilityError};

/// Standard gravity (m/s²), the paper's "g" for HIC and for reporting decelerations: the one
/// definition, in the configuration.
pub use seat_config::G;

/// Converts an acceleration in m/s² to g.
#[inline]
pub fn to_g(a: f64) -> f64 {
    a / G
}
