//! Vibration transmissibility: rms segment acceleration / rms floor acceleration (paper,
//! "Sinusoidal Vibration"). The caller passes the steady-state portion (or uses [`rms_over`]).

/// Why a transmissibility cannot be computed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TransmissibilityError {
    #[error("empty acceleration series")]
    Empty,
    #[error("segment and floor series differ in length ({segment} vs {floor} samples)")]
    LengthMismatch { segment: usize, floor: usize },
    #[error("non-finite acceleration sample")]
    NonFinite,
    #[error("floor rms acceleration is zero: transmissibility undefined")]
    ZeroFloor,
}

/// Root mean square of equally weighted samples: sqrt(Σx²/n). NaN for an empty slice.
/// Assumes uniform sampling; use [`rms_over`] for non-uniform samples.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Time-weighted rms over the samples with t >= `t_from`: sqrt(∫x² dt / (t_end - t_start)),
/// ∫ by the trapezoid rule on x² (so non-uniform samples are weighted by their spacing).
/// NaN if fewer than two samples qualify or they span zero (or non-finite) time.
///
/// # Panics
/// If `t` and `x` differ in length.
pub fn rms_over(t: &[f64], x: &[f64], t_from: f64) -> f64 {
    assert_eq!(t.len(), x.len(), "rms_over: t and x differ in length");
    let k0 = t.iter().position(|&ti| ti >= t_from).unwrap_or(t.len());
    let (t, x) = (&t[k0..], &x[k0..]);
    if t.len() < 2 {
        return f64::NAN;
    }
    let span = t[t.len() - 1] - t[0];
    if !span.is_finite() || span <= 0.0 {
        return f64::NAN;
    }
    let integral: f64 = t.windows(2).zip(x.windows(2)).map(|(tw, xw)| 0.5 * (xw[0] * xw[0] + xw[1] * xw[1]) * (tw[1] - tw[0])).sum();
    (integral / span).sqrt()
}

/// rms(segment) / rms(floor), with the failure named. Both series must be the same samples
/// (same length) of the steady-state portion.
pub fn try_transmissibility(segment_acc: &[f64], floor_acc: &[f64]) -> Result<f64, TransmissibilityError> {
    if segment_acc.len() != floor_acc.len() {
        return Err(TransmissibilityError::LengthMismatch { segment: segment_acc.len(), floor: floor_acc.len() });
    }
    if segment_acc.is_empty() {
        return Err(TransmissibilityError::Empty);
    }
    if segment_acc.iter().chain(floor_acc).any(|v| !v.is_finite()) {
        return Err(TransmissibilityError::NonFinite);
    }
    let f = rms(floor_acc);
    if f == 0.0 {
        return Err(TransmissibilityError::ZeroFloor);
    }
    Ok(rms(segment_acc) / f)
}

/// rms(segment) / rms(floor) (uniform samples); NaN in every case where
/// [`try_transmissibility`] returns an error (empty, length mismatch, non-finite, zero floor).
pub fn transmissibility(segment_acc: &[f64], floor_acc: &[f64]) -> f64 {
    try_transmissibility(segment_acc, floor_acc).unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn rms_of_sine_over_whole_periods() {
        // 100 samples per period, 5 periods: rms = A/√2 exactly up to rounding.
        let x: Vec<f64> = (0..500).map(|k| 3.0 * (2.0 * PI * k as f64 / 100.0).sin()).collect();
        assert!((rms(&x) - 3.0 / 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(rms(&[3.0, -4.0]), (12.5f64).sqrt());
        assert!(rms(&[]).is_nan());
    }

    #[test]
    fn rms_over_weights_by_time_and_skips_transient() {
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 1e-3).collect();
        // Transient of 100 before t = 0.5, then a sine of amplitude 2 over 5 whole periods.
        let x: Vec<f64> = t.iter().map(|&ti| if ti < 0.5 { 100.0 } else { 2.0 * (2.0 * PI * 10.0 * ti).sin() }).collect();
        let r = rms_over(&t, &x, 0.5);
        // Trapezoid on a sampled sine over whole periods is exact to rounding.
        assert!((r - 2.0 / 2f64.sqrt()).abs() < 1e-9, "{r}");
        // Non-uniform: x = 1 on [0, 1] (one long gap), then a jump (repeated time stamp) to
        // x = 3 on [1, 1.1] (dense): ∫x² = 1·1 + 9·0.1, span 1.1. The unweighted sample rms
        // (sqrt(29/5) ≈ 2.41) would be far off.
        let t = [0.0, 1.0, 1.0, 1.05, 1.1];
        let x = [1.0, 1.0, 3.0, 3.0, 3.0];
        let want = ((1.0 + 9.0 * 0.1) / 1.1f64).sqrt();
        assert!((rms_over(&t, &x, 0.0) - want).abs() < 1e-12);
        assert!(rms_over(&t, &x, 2.0).is_nan());
    }

    #[test]
    fn transmissibility_ratio_and_errors() {
        let floor: Vec<f64> = (0..200).map(|k| (2.0 * PI * k as f64 / 50.0).sin()).collect();
        let seg: Vec<f64> = floor.iter().map(|v| -2.5 * v).collect();
        assert!((transmissibility(&seg, &floor) - 2.5).abs() < 1e-12);
        assert_eq!(try_transmissibility(&seg, &[0.0; 200]), Err(TransmissibilityError::ZeroFloor));
        assert_eq!(try_transmissibility(&seg, &floor[..10]), Err(TransmissibilityError::LengthMismatch { segment: 200, floor: 10 }));
        assert_eq!(try_transmissibility(&[], &[]), Err(TransmissibilityError::Empty));
        assert_eq!(try_transmissibility(&[f64::NAN], &[1.0]), Err(TransmissibilityError::NonFinite));
        assert!(transmissibility(&seg, &[0.0; 200]).is_nan());
    }
}
