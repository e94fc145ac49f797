//! Where a swept measure first reaches a threshold (e.g. "pelvis passes 3.8 kN near 7.8 m/s").

/// The first x at which y reaches `level` going upward, linearly interpolated between the two
/// samples that bracket it. `Some(xs[0])` if `ys[0] >= level`; `None` if y never reaches it
/// (or the series is empty). A pair with a non-finite y cannot be interpolated: a crossing right
/// after a non-finite sample is reported at the first sample with y >= level.
///
/// # Panics
/// If `xs` and `ys` differ in length.
pub fn first_crossing(xs: &[f64], ys: &[f64], level: f64) -> Option<f64> {
    assert_eq!(xs.len(), ys.len(), "first_crossing: xs and ys differ in length");
    let k = ys.iter().position(|&y| y >= level)?;
    if k == 0 {
        return Some(xs[0]);
    }
    let (x0, x1, y0, y1) = (xs[k - 1], xs[k], ys[k - 1], ys[k]);
    if !y0.is_finite() || !y1.is_finite() {
        return Some(x1);
    }
    // y0 < level <= y1, so y1 - y0 > 0 and the fraction is in (0, 1].
    Some(x0 + (level - y0) / (y1 - y0) * (x1 - x0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_first_upward_crossing() {
        let v = [6.1, 6.7, 7.3, 7.9, 8.5];
        let f = [2000.0, 3000.0, 3500.0, 4100.0, 3000.0];
        // 3500 -> 4100 between 7.3 and 7.9: 7.3 + 300/600·0.6 = 7.6
        let x = first_crossing(&v, &f, 3800.0).unwrap();
        assert!((x - 7.6).abs() < 1e-12, "{x}");
        // Exactly on a sample.
        assert_eq!(first_crossing(&v, &f, 3000.0), Some(6.7));
        assert_eq!(first_crossing(&v, &f, 1000.0), Some(6.1));
        assert_eq!(first_crossing(&v, &f, 5000.0), None);
        assert_eq!(first_crossing(&[], &[], 1.0), None);
        // Dips below again after crossing: still the first crossing.
        let f2 = [0.0, 2.0, 0.0, 4.0];
        assert_eq!(first_crossing(&[0.0, 1.0, 2.0, 3.0], &f2, 1.0), Some(0.5));
        // NaN before the crossing.
        assert_eq!(first_crossing(&[0.0, 1.0, 2.0], &[0.0, f64::NAN, 5.0], 1.0), Some(2.0));
    }
}
