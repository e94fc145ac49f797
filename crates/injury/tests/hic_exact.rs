//! HIC: the pruned search against an independent brute force, and against closed forms.

use injury::{hic, hic15, Hic};
use proptest::prelude::*;
use std::f64::consts::PI;

/// Must equal the library's window slack (sample grids k·dt do not subtract to exactly 15 ms).
const WINDOW_REL_TOL: f64 = 1e-9;

/// Reference: every window between samples, integral accumulated directly from its own start
/// (no prefix sums, no bounds), HIC in the paper's form (t2 - t1)·avg^2.5 with powf.
fn brute(t: &[f64], a: &[f64], max_window: f64) -> f64 {
    let w = max_window * (1.0 + WINDOW_REL_TOL);
    let mut best = 0.0f64;
    for i in 0..t.len() {
        let mut integral = 0.0;
        for j in i + 1..t.len() {
            if t[j] - t[i] > w {
                break;
            }
            integral += 0.5 * (a[j - 1].abs() + a[j].abs()) * (t[j] - t[j - 1]);
            let d = t[j] - t[i];
            if d > 0.0 {
                best = best.max(d * (integral / d).powf(2.5));
            }
        }
    }
    best
}

/// HIC of the reported window, recomputed directly; checks the window is admissible.
fn window_value(t: &[f64], a: &[f64], h: &Hic, max_window: f64) -> f64 {
    let i = t.iter().position(|&x| x == h.t1).expect("t1 is a sample time");
    let j = t.iter().rposition(|&x| x == h.t2).expect("t2 is a sample time");
    let d = h.t2 - h.t1;
    assert!(d > 0.0 && d <= max_window * (1.0 + WINDOW_REL_TOL), "window {d}");
    let integral: f64 = (i + 1..=j).map(|k| 0.5 * (a[k - 1].abs() + a[k].abs()) * (t[k] - t[k - 1])).sum();
    d * (integral / d).powf(2.5)
}

fn assert_matches_brute(t: &[f64], a: &[f64], w: f64) -> Result<(), TestCaseError> {
    let h = hic(t, a, w);
    let r = brute(t, a, w);
    let tol = 1e-12 * r.max(f64::MIN_POSITIVE);
    prop_assert!((h.value - r).abs() <= tol, "hic {} vs brute {} (w = {w})", h.value, r);
    if r > 0.0 {
        let v = window_value(t, a, &h, w);
        prop_assert!((v - h.value).abs() <= 1e-12 * r, "window value {v} vs {}", h.value);
    }
    Ok(())
}

fn times(dts: &[f64]) -> Vec<f64> {
    let mut t = Vec::with_capacity(dts.len());
    let mut acc = 0.0;
    for &d in dts {
        t.push(acc);
        acc += d;
    }
    t
}

/// Head-like record: 1 g baseline, half-sine pulse, damped 30 Hz ringing after it.
fn head_record(n: usize, duration: f64) -> (Vec<f64>, Vec<f64>) {
    let dt = duration / n as f64;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let a = t
        .iter()
        .map(|&t| {
            let pulse = if (0.05..0.09).contains(&t) { 20.0 * (PI * (t - 0.05) / 0.04).sin() } else { 0.0 };
            let ring = if t > 0.06 { 3.0 * (-(t - 0.06) / 0.03).exp() * (2.0 * PI * 30.0 * (t - 0.06)).sin() } else { 0.0 };
            1.0 + pulse + ring
        })
        .collect();
    (t, a)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// White noise of either sign on a non-uniform grid (with some repeated time stamps):
    /// little pruning, many near-ties.
    #[test]
    fn noise_matches_brute_force(
        dts in prop::collection::vec(prop_oneof![1 => Just(0.0), 9 => 1e-5..5e-4f64], 2..400),
        amp in prop::collection::vec(-200.0..200.0f64, 400),
        w in 1e-4..0.02f64,
    ) {
        let t = times(&dts);
        assert_matches_brute(&t, &amp[..t.len()], w)?;
    }

    /// Sums of half-sine bumps plus small noise on a uniform grid: the pulse case the pruning
    /// is built for, windows spanning many blocks.
    #[test]
    fn pulses_match_brute_force(
        n in 50usize..1500,
        dt in 2e-5..2e-4f64,
        bumps in prop::collection::vec((0.0..1.0f64, 0.02..0.5f64, 1.0..100.0f64), 1..4),
        noise in prop::collection::vec(-1.0..1.0f64, 1500),
        w in prop_oneof![Just(0.015), 1e-3..0.03f64],
    ) {
        let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let span = n as f64 * dt;
        let a: Vec<f64> = t.iter().zip(&noise).map(|(&ti, &e)| {
            let mut v = e;
            for &(c, width, peak) in &bumps {
                let (t0, len) = (c * span, width * span);
                if ti >= t0 && ti <= t0 + len {
                    v += peak * (PI * (ti - t0) / len).sin();
                }
            }
            v
        }).collect();
        assert_matches_brute(&t, &a, w)?;
    }

    /// Few distinct levels: plateaus and exact ties between windows.
    #[test]
    fn plateaus_match_brute_force(
        levels in prop::collection::vec(prop::sample::select(vec![0.0, 10.0, 20.0, 40.0]), 2..300),
        dt in 5e-5..5e-4f64,
        w in 1e-3..0.02f64,
    ) {
        let t: Vec<f64> = (0..levels.len()).map(|k| k as f64 * dt).collect();
        assert_matches_brute(&t, &levels, w)?;
    }
}

#[test]
fn constant_acceleration_longer_than_window() {
    // A g for D >= 15 ms (zero outside): HIC15 = 0.015·A^2.5, on a 0.1 ms grid.
    for &(a_g, d) in &[(60.0f64, 0.015f64), (60.0, 0.020), (12.5, 0.100)] {
        let dt = 1e-4f64;
        let n = ((d + 0.02) / dt).round() as usize + 1;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let a: Vec<f64> = t.iter().map(|&t| if t >= 0.01 - 1e-12 && t <= 0.01 + d + 1e-12 { a_g } else { 0.0 }).collect();
        let h = hic15(&t, &a);
        let want: f64 = 0.015 * a_g.powf(2.5);
        assert!((h.value - want).abs() <= 1e-12 * want, "A={a_g} D={d}: {} vs {want}", h.value);
        assert!(h.t1 >= 0.01 - 1e-12 && h.t2 <= 0.01 + d + 1e-12, "{h:?}");
    }
}

#[test]
fn half_sine_longer_than_window_closed_form() {
    // a = A sin(πt/T), T = 30 ms: the unconstrained optimum (20 ms, see below) exceeds 15 ms,
    // so the best window is the centred 15 ms one:
    // HIC15 = W^-1.5 · (2AT/π · sin(πW/2T))^2.5.
    let (amp, tp, w, dt) = (50.0f64, 0.030f64, 0.015f64, 1e-5f64);
    let n = (tp / dt).round() as usize + 1;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let a: Vec<f64> = t.iter().map(|&t| amp * (PI * t / tp).sin()).collect();
    let h = hic15(&t, &a);
    let want = w.powf(-1.5) * (2.0 * amp * tp / PI * (PI * w / (2.0 * tp)).sin()).powf(2.5);
    // Trapezoid error on a 10 µs grid: ~h²π²/(12T²) ≈ 1e-7 in ∫, ×2.5 in HIC.
    assert!((h.value - want).abs() <= 1e-6 * want, "{} vs {want}", h.value);
    assert!((h.t1 - 0.0075).abs() < 1e-9 && (h.t2 - 0.0225).abs() < 1e-9, "{h:?}");
    // The number itself: window average = A·(2T/πW)·sin(πW/2T) = A·(4/π)·sin(π/4) = 0.90032·A,
    // so HIC15 = 0.015·(45.016)^2.5 = 203.94.
    assert!((h.value - 203.94).abs() < 0.01, "{}", h.value);
}

#[test]
fn half_sine_shorter_than_optimum_closed_form() {
    // T = 12 ms: the unconstrained optimum window d* = 2Tx/π with tan x = 5x/3 (stationarity
    // a(t1) = a(t2) = 0.6·average) is ≈ 8 ms < 15 ms, so HIC15 = d*^-1.5 (2AT/π sin x)^2.5.
    let (amp, tp, dt) = (80.0f64, 0.012f64, 1e-5f64);
    let (mut lo, mut hi) = (0.5f64, 1.5f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid.tan() - 5.0 * mid / 3.0 < 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let x = 0.5 * (lo + hi);
    let dstar = 2.0 * tp * x / PI;
    assert!((dstar - 0.008037).abs() < 1e-5, "d* = {dstar}");
    let want = dstar.powf(-1.5) * (2.0 * amp * tp / PI * x.sin()).powf(2.5);
    let n = (tp / dt).round() as usize + 1;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let a: Vec<f64> = t.iter().map(|&t| amp * (PI * t / tp).sin()).collect();
    let h = hic15(&t, &a);
    // Sample-point windows and the (concave-integrand) trapezoid rule can only lose: a 10 µs grid
    // costs O((dt/d*)²) near the flat optimum.
    assert!(h.value <= want * (1.0 + 1e-12), "{} vs {want}", h.value);
    assert!(h.value >= want * (1.0 - 1e-5), "{} vs {want}", h.value);
    assert!(((h.t2 - h.t1) - dstar).abs() < 2e-5, "{h:?} vs d* = {dstar}");
}

#[test]
fn head_records_match_brute_force_at_full_size() {
    for &n in &[4000usize, 20000] {
        let (t, a) = head_record(n, 0.2);
        let h = hic15(&t, &a);
        let r = brute(&t, &a, 0.015);
        assert!((h.value - r).abs() <= 1e-12 * r, "n = {n}: {} vs {r}", h.value);
        // Sanity: a <= 1 + 20 + 3 g everywhere, and the 15 ms around the half-sine's crest
        // averages 0.90·20 + 1 = 19 g before the ringing adds to it.
        assert!(h.value > 0.015 * 19f64.powf(2.5) && h.value < 0.015 * 24f64.powf(2.5), "{h:?}");
    }
}

/// `cargo test -p injury --release -- --ignored --nocapture hic_timing`
#[test]
#[ignore]
fn hic_timing() {
    use std::time::Instant;
    let mut lines = Vec::new();
    let cases: Vec<(&str, Vec<f64>, Vec<f64>)> = {
        let mut v = Vec::new();
        for &n in &[4000usize, 20000] {
            let (t, a) = head_record(n, 0.2);
            v.push(("head pulse", t, a));
        }
        for &n in &[4000usize, 20000] {
            let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.2 / n as f64).collect();
            v.push(("constant 30 g (worst: no start prunable)", t.clone(), vec![30.0; n]));
            // Deterministic pseudo-noise (xorshift), a weak-pruning case.
            let mut s = 0x9E3779B97F4A7C15u64;
            let a: Vec<f64> = (0..n)
                .map(|_| {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    (s >> 11) as f64 / (1u64 << 53) as f64 * 50.0
                })
                .collect();
            v.push(("uniform noise 0-50 g", t, a));
        }
        v
    };
    for (name, t, a) in &cases {
        let reps = 200;
        let mut times = Vec::with_capacity(reps);
        let mut val = 0.0;
        for _ in 0..reps {
            let s = Instant::now();
            val = std::hint::black_box(hic15(std::hint::black_box(t), std::hint::black_box(a))).value;
            times.push(s.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        let s = Instant::now();
        let r = brute(t, a, 0.015);
        let tb = s.elapsed().as_secs_f64();
        lines.push(format!(
            "{name:42} n={:5}: hic15 median {:8.1} µs, min {:8.1} µs; brute {:8.1} µs; HIC {val:.4} (brute {r:.4})",
            t.len(),
            times[reps / 2] * 1e6,
            times[0] * 1e6,
            tb * 1e6
        ));
    }
    for l in lines {
        println!("{l}");
    }
}
