//! Peak values and the paper's segment forces (segment mass × peak |deceleration|).

use serde::{Deserialize, Serialize};

/// A peak of |x| and the time at which it occurs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// max |x| (same unit as x).
    pub value: f64,
    /// Time of the first sample reaching it (s).
    pub time: f64,
}

/// Peak segment forces of one run (N), the paper's injury measures for the trunk.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SegmentForces {
    pub pelvis: f64,
    /// Upper torso force at samples where z5 - z3 >= 0 (cervical vertebrae in compression).
    pub upper_torso_compression: f64,
    /// Upper torso force at samples where z5 - z3 < 0 (cervical vertebrae in tension).
    pub upper_torso_tension: f64,
    pub viscera: f64,
}

/// max |x| and its time; the first occurrence wins ties.
///
/// A NaN sample makes the result NaN (value and time of the first NaN): a diverged simulation
/// must not yield a plausible-looking peak. An empty series gives `value = NaN, time = NaN`.
///
/// # Panics
/// If `t` and `x` differ in length.
pub fn peak_abs(t: &[f64], x: &[f64]) -> Peak {
    assert_eq!(t.len(), x.len(), "peak_abs: t and x differ in length");
    let mut p = PeakTracker::default();
    for (&ti, &xi) in t.iter().zip(x) {
        p.push(ti, xi);
    }
    p.peak()
}

/// [`peak_abs`] one sample at a time (a run measured as it goes), with the same result.
#[derive(Debug, Clone, Copy, Default)]
pub struct PeakTracker {
    best: Option<Peak>,
}

impl PeakTracker {
    pub fn push(&mut self, t: f64, x: f64) {
        let v = x.abs();
        match self.best {
            // The first NaN stays the result.
            Some(b) if b.value.is_nan() => {}
            _ if v.is_nan() => self.best = Some(Peak { value: f64::NAN, time: t }),
            // Strict `>` keeps the first occurrence on ties.
            Some(b) if !(v > b.value) => {}
            _ => self.best = Some(Peak { value: v, time: t }),
        }
    }

    /// The peak so far (`NaN, NaN` before any sample).
    pub fn peak(&self) -> Peak {
        self.best.unwrap_or(Peak { value: f64::NAN, time: f64::NAN })
    }

    /// max |x| so far: 0 before any sample (no load), NaN once a NaN came ([`peak_force`]'s).
    pub fn max_abs(&self) -> f64 {
        self.best.map_or(0.0, |b| b.value)
    }
}

/// max |x| over the samples, NaN if any sample is NaN, 0 for an empty iterator (no load).
fn max_abs_nan<I: IntoIterator<Item = f64>>(xs: I) -> f64 {
    let mut m = 0.0_f64;
    for x in xs {
        let v = x.abs();
        if v.is_nan() {
            return f64::NAN;
        }
        if v > m {
            m = v;
        }
    }
    m
}

/// Peak segment force: `mass` (kg) × max |decel| (m/s², either sign convention), in N.
/// NaN if any sample is NaN; 0 for an empty series.
pub fn peak_force(mass: f64, decel: &[f64]) -> f64 {
    mass * max_abs_nan(decel.iter().copied())
}

/// Splits the upper torso force into (compression, tension), in N.
///
/// compression = `mass` × max |decel| over the samples with z5 - z3 >= 0, tension = the same over
/// samples with z5 - z3 < 0 (head below its rest offset from the torso pulls the neck), each 0 if
/// no sample falls on its side. A NaN in either input at some sample makes both results NaN,
/// since the side that sample belongs to is unknown.
///
/// # Panics
/// If `decel` and `head_minus_torso` differ in length.
pub fn upper_torso_split(mass: f64, decel: &[f64], head_minus_torso: &[f64]) -> (f64, f64) {
    assert_eq!(decel.len(), head_minus_torso.len(), "upper_torso_split: decel and head_minus_torso differ in length");
    let mut s = TorsoSplit::default();
    for (&a, &d) in decel.iter().zip(head_minus_torso) {
        s.push(a, d);
    }
    s.forces(mass)
}

/// [`upper_torso_split`] one sample at a time, with the same result.
#[derive(Debug, Clone, Copy, Default)]
pub struct TorsoSplit {
    compression: f64,
    tension: f64,
    nan: bool,
}

impl TorsoSplit {
    /// One sample: the upper torso's deceleration and z5 - z3.
    pub fn push(&mut self, decel: f64, head_minus_torso: f64) {
        let v = decel.abs();
        if v.is_nan() || head_minus_torso.is_nan() {
            self.nan = true;
        } else if head_minus_torso >= 0.0 {
            self.compression = self.compression.max(v);
        } else {
            self.tension = self.tension.max(v);
        }
    }

    /// (compression, tension) forces in N for `mass`.
    pub fn forces(&self, mass: f64) -> (f64, f64) {
        if self.nan {
            (f64::NAN, f64::NAN)
        } else {
            (mass * self.compression, mass * self.tension)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_abs_takes_magnitude_and_first_tie() {
        let t = [0.0, 0.1, 0.2, 0.3, 0.4];
        let x = [1.0, -3.0, 2.0, 3.0, -1.0];
        assert_eq!(peak_abs(&t, &x), Peak { value: 3.0, time: 0.1 });
    }

    #[test]
    fn peak_abs_nan_and_empty() {
        let p = peak_abs(&[0.0, 1.0, 2.0], &[1.0, f64::NAN, 5.0]);
        assert!(p.value.is_nan());
        assert_eq!(p.time, 1.0);
        assert!(peak_abs(&[], &[]).value.is_nan());
        // A leading zero is a legitimate peak of an all-zero series.
        assert_eq!(peak_abs(&[0.0, 1.0], &[0.0, 0.0]), Peak { value: 0.0, time: 0.0 });
    }

    #[test]
    fn peak_force_is_mass_times_peak() {
        assert_eq!(peak_force(27.2, &[10.0, -140.0, 100.0]), 27.2 * 140.0);
        assert_eq!(peak_force(27.2, &[]), 0.0);
        assert!(peak_force(27.2, &[1.0, f64::NAN]).is_nan());
    }

    #[test]
    fn upper_torso_split_by_sign_of_relative_displacement() {
        let decel = [50.0, -200.0, 120.0, -80.0, 30.0];
        let rel = [0.001, 0.0, -0.002, -0.001, 0.003];
        // compression side: |50|, |-200| (rel = 0 counts as compression), |30| -> 200
        // tension side: |120|, |-80| -> 120
        assert_eq!(upper_torso_split(2.0, &decel, &rel), (400.0, 240.0));
        assert_eq!(upper_torso_split(2.0, &[5.0, 6.0], &[0.1, 0.2]), (12.0, 0.0));
        let (c, t) = upper_torso_split(2.0, &[5.0, 6.0], &[0.1, f64::NAN]);
        assert!(c.is_nan() && t.is_nan());
    }

    #[test]
    #[should_panic(expected = "differ in length")]
    fn upper_torso_split_rejects_length_mismatch() {
        upper_torso_split(1.0, &[1.0, 2.0], &[0.0]);
    }
}
