//! Head injury criterion (paper Eq. 31), exact over sample-point windows, with pruning.
//!
//! HIC = max over sample times t1 < t2 with t2 - t1 <= max_window of
//! (t2 - t1)·[(1/(t2 - t1)) ∫ a dt]^2.5 = I^2.5 / D^1.5 (I = ∫ a dt by the trapezoid rule on the
//! samples, from prefix sums P; D = t2 - t1). Brute force is O(n·w) (20,000 samples × 1500 per
//! window = 3e7 evaluations), so groups of windows are discarded by upper bounds that hold in
//! exact arithmetic. For any set of windows whose starts are >= s_lo and <= s_hi and whose ends
//! are in [e_lo, e_hi]:
//!
//! * I <= P(e_hi) - P(s_lo) =: Ī (a >= 0, so I grows as the window widens);
//! * D >= t(e_lo) - t(s_hi) =: D̲;
//! * the trapezoid average never exceeds the largest sample in the span, Â, so I <= Â·D.
//!
//! I^2.5/D^1.5 under I <= min(Ī, Â·D), D >= D̲ is at most **min(Ī^2.5/D̲^1.5, Ī·Â^1.5)** (it grows
//! with D while I = Â·D, falls once I = Ī; the turn is at D = Ī/Â). This bound is applied to
//! blocks of BLOCK consecutive starts (all their reachable ends: a start-block bound used to
//! order and stop the search), to tiles of BLOCK starts × BLOCK ends, then to single starts ×
//! BLOCK ends before the windows themselves are evaluated. Â of a start block is the max of
//! |a| over everything reachable from it, from block maxima and a monotone deque (O(n)).
//!
//! `best` is seeded with all windows from the first start of the most promising block (on a
//! pulse, the block whose reach covers the crest), then start blocks are visited in decreasing
//! bound and the search stops at the first one that cannot beat `best`. Pruning needs
//! bound <= best, so in exact arithmetic the result equals brute force; in floating point it
//! can differ by a few ulps (bounds and prefix differences round), tested to 1e-12 relative.

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The paper's HIC window limit (s): HIC15.
pub const HIC15_WINDOW: f64 = 0.015;

/// Relative slack on `max_window`: sample times built as k·dt do not subtract to exactly the
/// window (0.0001·150 - 0 is not 0.015 in binary), and a window that is 15 ms up to rounding
/// must count as a 15 ms window.
const WINDOW_REL_TOL: f64 = 1e-9;

/// Starts per start block and ends per tile. 16 makes the tile bounds per start block
/// (w/16 ≈ 94 at 1500 samples per window) cheap while a surviving tile costs 16 row bounds.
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
    assert!(max_window.is_finite() && max_window > 0.0, "hic: max_window must be finite and > 0, got {max_window}");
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

    let p = prefix_integral(t, a_g);
    let last = last_reachable(t, max_window * (1.0 + WINDOW_REL_TOL));
    let (a15, bbound) = start_block_bounds(a_g, &p, &last);
    let nb = bbound.len();

    let ctx = Ctx { t, p: &p, last: &last };
    let b0 = (0..nb).fold(0, |m, b| if bbound[b] > bbound[m] { b } else { m });
    let mut best = Best { h: 0.0, i: 0, j: 0 };
    ctx.scan_start(b0 * BLOCK, a15[b0], &mut best);
    let mut order: Vec<usize> = (0..nb).filter(|&b| bbound[b] > best.h).collect();
    order.sort_unstable_by(|&x, &y| bbound[y].total_cmp(&bbound[x]));
    for b in order {
        if bbound[b] <= best.h {
            break; // sorted: no later block can beat `best` either
        }
        let il = b * BLOCK;
        ctx.scan_tiles(il, (il + BLOCK - 1).min(n - 1), a15[b], &mut best);
    }

    if best.h > 0.0 {
        Hic { value: best.h, t1: t[best.i], t2: t[best.j] }
    } else {
        none
    }
}

/// Prefix integral of |a| by the trapezoid rule; increments are >= 0 so P is non-decreasing and
/// every P_j - P_i >= 0.
fn prefix_integral(t: &[f64], a_g: &[f64]) -> Vec<f64> {
    let n = t.len();
    let mut p = Vec::with_capacity(n);
    p.push(0.0);
    let mut acc = 0.0;
    for k in 1..n {
        acc += 0.5 * (a_g[k - 1].abs() + a_g[k].abs()) * (t[k] - t[k - 1]);
        p.push(acc);
    }
    p
}

/// last[i]: the last end reachable from start i (t_last - t_i <= w, `w` the window with its
/// slack); non-decreasing in i.
fn last_reachable(t: &[f64], w: f64) -> Vec<usize> {
    let n = t.len();
    let mut last = Vec::with_capacity(n);
    let mut j = 0usize;
    for i in 0..n {
        j = j.max(i);
        while j + 1 < n && t[j + 1] - t[i] <= w {
            j += 1;
        }
        last.push(j);
    }
    last
}

/// Per start block b: Â_b^1.5 over a[b·BLOCK ..= last[block end]] (block maxima of |a|, then a
/// sliding max over blocks; both ends move forward) and the block's bound Ī·Â^1.5.
fn start_block_bounds(a_g: &[f64], p: &[f64], last: &[usize]) -> (Vec<f64>, Vec<f64>) {
    let n = a_g.len();
    let nb = n.div_ceil(BLOCK);
    let bmax: Vec<f64> = a_g.chunks(BLOCK).map(|c| c.iter().fold(0.0f64, |m, v| m.max(v.abs()))).collect();
    let mut a15 = Vec::with_capacity(nb);
    let mut bbound = Vec::with_capacity(nb);
    let mut deque = VecDeque::<usize>::new();
    let mut next = 0usize; // next block not yet pushed
    for b in 0..nb {
        let il = b * BLOCK;
        let ih = (il + BLOCK - 1).min(n - 1);
        let reach = last[ih] / BLOCK;
        while next <= reach {
            while deque.back().is_some_and(|&k| bmax[k] <= bmax[next]) {
                deque.pop_back();
            }
            deque.push_back(next);
            next += 1;
        }
        while deque.front().is_some_and(|&k| k < b) {
            deque.pop_front();
        }
        let am = bmax[*deque.front().expect("block b is in the deque")];
        let am15 = am * am.sqrt();
        a15.push(am15);
        bbound.push((p[last[ih]] - p[il]) * am15);
    }
    (a15, bbound)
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
}

/// x^2.5 / y^1.5 without powf (sqrt is correctly rounded and several times cheaper).
#[inline]
fn pow25_over_pow15(x: f64, y: f64) -> f64 {
    x * x * x.sqrt() / (y * y.sqrt())
}

/// The module-level bound: I <= `ib`, D >= `dl`, average <= Â with Â^1.5 = `a15`.
#[inline]
fn bound(ib: f64, dl: f64, a15: f64) -> f64 {
    let ub = ib * a15;
    if dl > 0.0 {
        ub.min(pow25_over_pow15(ib, dl))
    } else {
        ub
    }
}

impl Ctx<'_> {
    /// Windows from start i with ends in [jl, jh] (all reachable), bounded first.
    #[inline]
    fn row(&self, i: usize, jl: usize, jh: usize, a15: f64, best: &mut Best) {
        let (t, p) = (self.t, self.p);
        if bound(p[jh] - p[i], t[jl] - t[i], a15) <= best.h {
            return;
        }
        for j in jl..=jh {
            let d = t[j] - t[i];
            if d > 0.0 {
                let h = pow25_over_pow15(p[j] - p[i], d);
                if h > best.h {
                    *best = Best { h, i, j };
                }
            }
        }
    }

    /// All windows from start i, by blocks of BLOCK ends (seeding).
    fn scan_start(&self, i: usize, a15: f64, best: &mut Best) {
        let m = self.last[i];
        let mut l = i + 1;
        while l <= m {
            let h = (l + BLOCK - 1).min(m);
            self.row(i, l, h, a15, best);
            l = h + 1;
        }
    }

    /// All windows with start in [il, ih], by tiles of (up to) BLOCK ends aligned to the
    /// global grid; a tile's bound uses I <= P(jh) - P(il) and D >= t(jl) - t(ih).
    fn scan_tiles(&self, il: usize, ih: usize, a15: f64, best: &mut Best) {
        let (t, p) = (self.t, self.p);
        let m = self.last[ih];
        let mut jl = il + 1;
        while jl <= m {
            let jh = ((jl / BLOCK) * BLOCK + BLOCK - 1).min(m);
            if bound(p[jh] - p[il], t[jl] - t[ih], a15) > best.h {
                for i in il..=ih {
                    let lo = jl.max(i + 1);
                    let hi = jh.min(self.last[i]);
                    if lo <= hi {
                        self.row(i, lo, hi, a15, best);
                    }
                }
            }
            jl = jh + 1;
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

/// [`hic`] computed as the samples come, in memory bounded by one window: for each new sample
/// the windows ending at it are bounded first (I <= Ī over the window, average <= the largest
/// |a| in it, so HIC <= Ī·Â^1.5) and evaluated only when that bound beats the best so far. The
/// prefix integral and every window's value are computed exactly as [`hic`] computes them, so
/// the result is the same (to the few ulps [`hic`]'s own pruning allows). For a run streamed to
/// disk: no head-acceleration history is kept.
#[derive(Debug, Clone)]
pub struct HicStream {
    w: f64,
    /// (t, P) of the samples within a window of the newest, oldest first.
    window: VecDeque<(f64, f64)>,
    /// (t, |a|) with decreasing |a|: the front is the window's largest.
    maxima: VecDeque<(f64, f64)>,
    last: Option<(f64, f64)>,
    acc: f64,
    first_t: Option<f64>,
    best: (f64, f64, f64),
    non_finite: bool,
}

impl HicStream {
    /// Windows of at most `max_window` s (finite, > 0).
    pub fn new(max_window: f64) -> Self {
        assert!(max_window.is_finite() && max_window > 0.0, "HicStream: max_window must be finite and > 0, got {max_window}");
        HicStream {
            w: max_window * (1.0 + WINDOW_REL_TOL),
            window: VecDeque::new(),
            maxima: VecDeque::new(),
            last: None,
            acc: 0.0,
            first_t: None,
            best: (0.0, 0.0, 0.0),
            non_finite: false,
        }
    }

    /// HIC15's 15 ms window.
    pub fn hic15() -> Self {
        Self::new(HIC15_WINDOW)
    }

    /// The next sample: time `t` (s, non-decreasing) and head acceleration `a_g` (g).
    pub fn push(&mut self, t: f64, a_g: f64) {
        if !(t.is_finite() && a_g.is_finite()) {
            self.non_finite = true;
        }
        if self.non_finite {
            return;
        }
        self.first_t.get_or_insert(t);
        let a = a_g.abs();
        if let Some((tp, ap)) = self.last {
            assert!(t >= tp, "HicStream: t must be non-decreasing");
            self.acc += 0.5 * (ap + a) * (t - tp);
        }
        self.last = Some((t, a));
        let p = self.acc;
        while self.window.front().is_some_and(|&(ti, _)| t - ti > self.w) {
            self.window.pop_front();
        }
        while self.maxima.front().is_some_and(|&(ti, _)| t - ti > self.w) {
            self.maxima.pop_front();
        }
        while self.maxima.back().is_some_and(|&(_, m)| m <= a) {
            self.maxima.pop_back();
        }
        self.maxima.push_back((t, a));
        if let Some(&(_, p0)) = self.window.front() {
            let am = self.maxima.front().map_or(0.0, |&(_, m)| m);
            if (p - p0) * (am * am.sqrt()) > self.best.0 {
                for &(ti, pi) in &self.window {
                    let d = t - ti;
                    if d > 0.0 {
                        let h = pow25_over_pow15(p - pi, d);
                        if h > self.best.0 {
                            self.best = (h, ti, t);
                        }
                    }
                }
            }
        }
        self.window.push_back((t, p));
    }

    /// The HIC of the samples so far, as [`hic`] reports it.
    pub fn result(&self) -> Hic {
        if self.non_finite {
            return Hic { value: f64::NAN, t1: f64::NAN, t2: f64::NAN };
        }
        match self.first_t {
            None => Hic { value: 0.0, t1: f64::NAN, t2: f64::NAN },
            Some(t0) if self.best.0 <= 0.0 => Hic { value: 0.0, t1: t0, t2: t0 },
            Some(_) => Hic { value: self.best.0, t1: self.best.1, t2: self.best.2 },
        }
    }
}

#[cfg(test)]
mod stream_tests {
    use super::*;

    fn streamed(t: &[f64], a: &[f64], w: f64) -> Hic {
        let mut s = HicStream::new(w);
        for (&ti, &ai) in t.iter().zip(a) {
            s.push(ti, ai);
        }
        s.result()
    }

    #[test]
    fn equals_the_batch_on_pulses_and_noise() {
        let dt = 1e-4;
        let t: Vec<f64> = (0..3000).map(|k| k as f64 * dt).collect();
        let cases: Vec<Vec<f64>> = vec![
            t.iter().map(|&x| if x < 0.03 { 40.0 * (std::f64::consts::PI * x / 0.03).sin() } else { 0.0 }).collect(),
            t.iter().map(|&x| 20.0 * (-((x - 0.1) / 0.004).powi(2)).exp() + 5.0 * (-((x - 0.16) / 0.02).powi(2)).exp()).collect(),
            t.iter().enumerate().map(|(k, _)| ((k * 7919 % 1000) as f64 / 100.0) - 3.0).collect(),
            vec![0.0; 3000],
        ];
        for a in &cases {
            let (b, s) = (hic15(&t, a), streamed(&t, a, HIC15_WINDOW));
            assert!((b.value - s.value).abs() <= 1e-12 * b.value.abs(), "{b:?} vs {s:?}");
            if b.value > 0.0 {
                assert_eq!((b.t1, b.t2), (s.t1, s.t2));
            } else {
                assert_eq!((s.value, s.t1, s.t2), (0.0, 0.0, 0.0));
            }
        }
        assert!(streamed(&[], &[], HIC15_WINDOW).t1.is_nan());
        assert!(streamed(&[0.0, 1e-4], &[1.0, f64::NAN], HIC15_WINDOW).value.is_nan());
    }
}
