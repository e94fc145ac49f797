//! Head injury criterion (paper Eq. 31), exact over sample-point windows, with pruning.
//!
//! HIC = max over sample times t1 < t2 with t2 - t1 <= max_window of
//! (t2 - t1)·[(1/(t2 - t1)) ∫ a dt]^2.5 = I^2.5 / D^1.5 (I = ∫ a dt by the trapezoid rule on the
//! samples, D = t2 - t1). Brute force is O(n·w) (20,000 samples × 1500 per window = 3e7
//! evaluations), so candidates are discarded by upper bounds that are valid in exact arithmetic:
//!
//! * Since a >= 0, I grows with t2, so over t1 = t_i and every t2 up to the last reachable sample
//!   t_m, I <= I_m := P_m - P_i; and the trapezoid average never exceeds the largest sample in
//!   the range, A_i := max a[i..=m], so I <= A_i·D. Maximising I^2.5/D^1.5 under both constraints
//!   (increasing in D while I = A·D, decreasing once I = I_m) gives the start bound
//!   **B_i = I_m · A_i^1.5**. Starts with B_i <= best are skipped.
//! * Within a start, end points are taken in blocks [l, h]: I <= P_h - P_i and D >= t_l - t_i, so
//!   HIC <= min((P_h - P_i)^2.5 / (t_l - t_i)^1.5, (P_h - P_i)·A_i^1.5); blocks with
//!   bound <= best are skipped.
//!
//! Starts are processed in decreasing B_i after seeding `best` with the start of largest B_i (the
//! neighbourhood of the peak), so on a pulse only a few starts survive. Skipping needs
//! bound <= best, so in exact arithmetic the result equals brute force; in floating point it can
//! differ by a few ulps (the bounds and prefix differences round), tested to 1e-12 relative.

use serde::{Deserialize, Serialize};

/// The paper's HIC window limit (s): HIC15.
pub const HIC15_WINDOW: f64 = 0.015;

/// Relative slack on `max_window`: sample times built as k·dt do not subtract to exactly the
/// window (0.0001·150 - 0 is not 0.015 in binary), and a window that is 15 ms up to rounding
/// must count as a 15 ms window.
const WINDOW_REL_TOL: f64 = 1e-9;

/// End points per block of the inner bound; 16 keeps the per-start bound loop short at 1500
/// samples per window while a surviving block costs little to scan.
const BLOCK: usize = 16;

/// A HIC value and the window [t1, t2] (s) achieving it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hic {
    /// HIC (dimensionless, acceleration in g, time in s).
    pub value: f64,
    pub t1: f64,
    pub t2: f64,
}

/// HIC15: [`hic`] with the 15 ms window of the paper.
pub fn hic15(t: &[f64], a_g: &[f64]) -> Hic {
    hic(t, a_g, HIC15_WINDOW)
}

/// HIC over windows between sample points of duration <= `max_window` (s, relative slack 1e-9),
/// of the resultant head acceleration `a_g` in g (|a| is used, so a signed axial component is
/// fine). Times may be non-uniform; equal consecutive times are allowed (zero-length windows are
/// ignored).
///
/// Returns `value = 0` with `t1 = t2 = t[0]` if no window has positive integral (fewer than two
/// samples, all-zero acceleration, or every sample gap longer than the window), and
/// `t1 = t2 = NaN` for an empty series. Any non-finite time or acceleration gives all-NaN.
/// On exact ties between windows, which maximising window is reported is unspecified.
///
/// # Panics
/// If the lengths differ, `t` decreases somewhere, or `max_window` is not finite and positive.
pub fn hic(t: &[f64], a_g: &[f64], max_window: f64) -> Hic {
    assert_eq!(t.len(), a_g.len(), "hic: t and a_g differ in length");
    assert!(
        max_window.is_finite() && max_window > 0.0,
        "hic: max_window must be finite and > 0, got {max_window}"
    );
    let n = t.len();
    if n == 0 {
        return Hic { value: 0.0, t1: f64::NAN, t2: f64::NAN };
    }
    if t.iter().chain(a_g).any(|v| !v.is_finite()) {
        return Hic { value: f64::NAN, t1: f64::NAN, t2: f64::NAN };
    }
    assert!(t.windows(2).all(|w| w[1] >= w[0]), "hic: t must be non-decreasing");
    let none = Hic { value: 0.0, t1: t[0], t2: t[0] };
    if n < 2 {
        return none;
    }

    let a: Vec<f64> = a_g.iter().map(|v| v.abs()).collect();
    // Prefix integral; increments are >= 0 so P is non-decreasing and every P_j - P_i >= 0.
    let mut p = Vec::with_capacity(n);
    p.push(0.0);
    for k in 1..n {
        p.push(p[k - 1] + 0.5 * (a[k - 1] + a[k]) * (t[k] - t[k - 1]));
    }

    let w = max_window * (1.0 + WINDOW_REL_TOL);
    // last[i]: last reachable end index from start i; amax15[i]: (max a[i..=last[i]])^1.5.
    // Both window ends move forward monotonically, so a monotone deque gives the maxima in O(n).
    let mut last = vec![0usize; n];
    let mut amax15 = vec![0.0f64; n];
    let mut bound = vec![0.0f64; n];
    let mut deque = std::collections::VecDeque::<usize>::new();
    let mut j = 0usize; // next index not yet pushed
    for i in 0..n {
        while j < n && (j <= i || t[j] - t[i] <= w) {
            while deque.back().is_some_and(|&b| a[b] <= a[j]) {
                deque.pop_back();
            }
            deque.push_back(j);
            j += 1;
        }
        while deque.front().is_some_and(|&f| f < i) {
            deque.pop_front();
        }
        last[i] = j - 1;
        let am = a[*deque.front().expect("deque holds i")];
        amax15[i] = am * am.sqrt();
        bound[i] = (p[j - 1] - p[i]) * amax15[i];
    }

    let ctx = Ctx { t, p: &p, last: &last, amax15: &amax15 };
    let i0 = (0..n).fold(0, |b, i| if bound[i] > bound[b] { i } else { b });
    let mut best = Best { h: 0.0, i: 0, j: 0 };
    ctx.scan(i0, &mut best);
    let mut cand: Vec<usize> = (0..n).filter(|&i| i != i0 && bound[i] > best.h).collect();
    cand.sort_unstable_by(|&x, &y| bound[y].total_cmp(&bound[x]));
    for i in cand {
        if bound[i] <= best.h {
            break; // sorted: no later start can beat `best` either
        }
        ctx.scan(i, &mut best);
    }

    if best.h > 0.0 {
        Hic { value: best.h, t1: t[best.i], t2: t[best.j] }
    } else {
        none
    }
}

struct Best {
    h: f64,
    i: usize,
    j: usize,
}

struct Ctx<'a> {
    t: &'a [f64],
    p: &'a [f64],
    last: &'a [usize],
    amax15: &'a [f64],
}

/// x^2.5 / y^1.5 without powf (sqrt is exact-rounded and several times cheaper).
#[inline]
fn pow25_over_pow15(x: f64, y: f64) -> f64 {
    x * x * x.sqrt() / (y * y.sqrt())
}

impl Ctx<'_> {
    /// All windows starting at sample i, skipping blocks of end points that cannot beat `best`.
    fn scan(&self, i: usize, best: &mut Best) {
        let (t, p) = (self.t, self.p);
        let m = self.last[i];
        let a15 = self.amax15[i];
        let mut l = i + 1;
        while l <= m {
            let h_end = (l + BLOCK - 1).min(m);
            let ib = p[h_end] - p[i];
            let dl = t[l] - t[i];
            let mut ub = ib * a15;
            if dl > 0.0 {
                ub = ub.min(pow25_over_pow15(ib, dl));
            }
            if ub > best.h {
                for jj in l..=h_end {
                    let d = t[jj] - t[i];
                    if d > 0.0 {
                        let h = pow25_over_pow15(p[jj] - p[i], d);
                        if h > best.h {
                            *best = Best { h, i, j: jj };
                        }
                    }
                }
            }
            l = h_end + 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_samples_is_one_trapezoid_window() {
        // a = 10 g then 30 g over 10 ms: average 20 g, HIC = 0.01 · 20^2.5.
        let h = hic15(&[0.0, 0.01], &[10.0, -30.0]);
        let want = 0.01 * 20f64.powf(2.5);
        assert!((h.value - want).abs() <= 1e-12 * want, "{} vs {want}", h.value);
        assert_eq!((h.t1, h.t2), (0.0, 0.01));
    }

    #[test]
    fn degenerate_inputs() {
        let h = hic15(&[], &[]);
        assert_eq!(h.value, 0.0);
        assert!(h.t1.is_nan());
        assert_eq!(hic15(&[0.5], &[100.0]), Hic { value: 0.0, t1: 0.5, t2: 0.5 });
        // Gap longer than the window: no admissible window.
        assert_eq!(hic15(&[0.0, 0.02], &[100.0, 100.0]), Hic { value: 0.0, t1: 0.0, t2: 0.0 });
        assert_eq!(hic15(&[0.0, 0.001, 0.002], &[0.0; 3]).value, 0.0);
        assert!(hic15(&[0.0, 0.001], &[1.0, f64::NAN]).value.is_nan());
        // Repeated time stamp: zero-length window ignored, others still counted.
        let h = hic15(&[0.0, 0.0, 0.01], &[5.0, 20.0, 20.0]);
        let want = 0.01 * 20f64.powf(2.5);
        assert!((h.value - want).abs() <= 1e-12 * want);
    }

    #[test]
    #[should_panic(expected = "non-decreasing")]
    fn decreasing_time_panics() {
        hic15(&[0.0, 0.002, 0.001], &[1.0, 1.0, 1.0]);
    }

    #[test]
    fn window_is_exactly_reachable_on_a_k_dt_grid() {
        // 0.1 ms grid built as k·dt: the 150-sample window must count as 15 ms.
        let dt = 1e-4;
        let t: Vec<f64> = (0..400).map(|k| k as f64 * dt).collect();
        let a = vec![40.0; 400];
        let h = hic15(&t, &a);
        let want = 0.015 * 40f64.powf(2.5);
        assert!((h.value - want).abs() <= 1e-9 * want, "{} vs {want}", h.value);
        assert!((h.t2 - h.t1 - 0.015).abs() < 1e-12);
    }
}
