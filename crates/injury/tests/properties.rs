//! Invariants of the peak, split, crossing and rms helpers on random inputs.

use injury::*;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The compression/tension split partitions the samples: the larger side is the overall
    /// peak force, and each side is attained at a sample on that side.
    #[test]
    fn split_partitions_the_peak(
        pairs in prop::collection::vec((-500.0..500.0f64, -0.01..0.01f64), 1..200),
        mass in 1.0..40.0f64,
    ) {
        let (decel, rel): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
        let (c, te) = upper_torso_split(mass, &decel, &rel);
        prop_assert_eq!(c.max(te), peak_force(mass, &decel));
        let on_side = |pos: bool, f: f64| f == 0.0
            || decel.iter().zip(&rel).any(|(&a, &d)| (d >= 0.0) == pos && mass * a.abs() == f);
        prop_assert!(on_side(true, c) && on_side(false, te));
    }

    /// peak_abs returns a sample's |x| that no sample exceeds, at the first such sample.
    #[test]
    fn peak_abs_is_first_max(x in prop::collection::vec(-10i32..10, 1..100)) {
        let x: Vec<f64> = x.into_iter().map(f64::from).collect();
        let t: Vec<f64> = (0..x.len()).map(|k| k as f64 * 0.5).collect();
        let p = peak_abs(&t, &x);
        let k = x.iter().position(|v| v.abs() == p.value).unwrap();
        prop_assert_eq!(p.time, t[k]);
        prop_assert!(x.iter().all(|v| v.abs() <= p.value));
    }

    /// The crossing lies inside the first bracketing interval and the linear interpolant
    /// through it equals the level there.
    #[test]
    fn crossing_is_inside_first_bracket(
        ys in prop::collection::vec(0.0..10_000.0f64, 2..50),
        level in 0.0..10_000.0f64,
    ) {
        let xs: Vec<f64> = (0..ys.len()).map(|k| 6.1 + 0.1 * k as f64).collect();
        match (first_crossing(&xs, &ys, level), ys.iter().position(|&y| y >= level)) {
            (None, None) => {}
            (Some(x), Some(0)) => prop_assert_eq!(x, xs[0]),
            (Some(x), Some(k)) => {
                prop_assert!(x > xs[k - 1] && x <= xs[k] + 1e-12);
                let y = ys[k - 1] + (ys[k] - ys[k - 1]) * (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
                prop_assert!((y - level).abs() <= 1e-9 * level.max(1.0));
            }
            (got, k) => prop_assert!(false, "crossing {:?} vs first index {:?}", got, k),
        }
    }

    /// On a uniform grid the time-weighted rms differs from the sample rms only by the halved
    /// end weights: exactly sqrt((Σx² - (x0² + xn²)/2) / (n - 1)).
    #[test]
    fn rms_over_uniform_is_trapezoid_of_sample_rms(x in prop::collection::vec(-5.0..5.0f64, 2..300)) {
        let t: Vec<f64> = (0..x.len()).map(|k| k as f64 * 0.01).collect();
        let n = x.len();
        let s2: f64 = x.iter().map(|v| v * v).sum();
        let want = ((s2 - 0.5 * (x[0] * x[0] + x[n - 1] * x[n - 1])) / (n - 1) as f64).sqrt();
        let got = rms_over(&t, &x, 0.0);
        prop_assert!((got - want).abs() <= 1e-9 * want.max(1e-9), "{} vs {}", got, want);
        // Scaling the segment scales the transmissibility.
        let seg: Vec<f64> = x.iter().map(|v| 3.0 * v).collect();
        if rms(&x) > 0.0 {
            prop_assert!((transmissibility(&seg, &x) - 3.0).abs() < 1e-12);
        }
    }
}
