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
//! Beyond the paper, three measures used to judge crew seats:
//!
//! * **DRI** ([`dri`], [`DriStream`]): the Dynamic Response Index of MIL-S-9479 / MIL-S-58095,
//!   AGARD and NASA, the peak compression of a single-DOF spine (ω = 52.9 rad/s, ζ = 0.224)
//!   driven by the seat-pan acceleration, as ω²·δ_max/g; DRI 18 is about a 5% risk of spinal
//!   injury. The input is positive when the seat pushes up into the occupant (-z̈ here), and the
//!   ODE is integrated exactly for inputs linear between samples, so coarse logs are fine.
//! * **CFC filtering** ([`cfc_filter`], [`Cfc`]): SAE J211-1's channel frequency class filter,
//!   the Appendix C 2-pole Butterworth run forward and backward (no phase shift), ends padded
//!   with 10 ms of point-reflected samples, refusing sample rates below 10·F_H; [`RECOMMENDED`]
//!   names the class for each channel of the testbed (head 1000; torso, pelvis and seat 180;
//!   floor 60; lumbar load 600).
//! * **ISO 2631-1 Wk** ([`wk_weight`], [`wk_weighted_rms`], [`seat_value`], [`wk_filter`]): the
//!   vertical whole-body weighting of Annex A (band limits 0.4 and 100 Hz, a-v transition
//!   12.5 Hz, upward step 2.37 / 3.35 Hz), the weighted rms of an acceleration PSD through an
//!   optional seat transmissibility, the SEAT value (seat over floor weighted rms, ISO 10326-1),
//!   and a bilinear-transform filter for recorded accelerations.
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

mod cfc;
mod crossing;
mod dri;
mod hic;
mod iso2631;
mod peaks;
mod table;
mod thresholds;
mod transmissibility;

pub use cfc::{cfc_filter, recommended_cfc, Cfc, CfcError, CFC_PAD_TIME, J211_DESIGN_FACTOR, J211_MIN_RATE_FACTOR, RECOMMENDED};
pub use crossing::first_crossing;
pub use dri::{dri, Dri, DriError, DriStream, DRI_5_PERCENT_RISK, DRI_OMEGA, DRI_ZETA};
pub use hic::{hic, hic15, Hic, HicStream, HIC15_WINDOW};
pub use iso2631::{
    seat_value, wk_filter, wk_weight, wk_weighted_rms, SeatValue, WkError, WkFilter, WK_F1, WK_F2, WK_F3, WK_F4, WK_F5, WK_F6, WK_Q4,
    WK_Q5, WK_Q6,
};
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
