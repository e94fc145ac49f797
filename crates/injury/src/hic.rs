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

/// Ends per block of the stream ([`HicStream`]): windows are searched once a block of this many
/// ends has arrived, against aligned blocks of as many starts.
const STREAM_BLOCK: usize = 32;

/// Relative error allowed for a floating-point orientation test before it counts as undecided
/// (a point then stays a hull candidate, an edge order then tries both ways). Every operand is a
/// difference of two stored values, exact to half an ulp of itself, so a product-sum of them is
/// within a few ulps of its true value: 1e-12 is orders of magnitude on the safe side.
const ORIENT_TOL: f64 = 1e-12;

/// End blocks the stream holds before searching them (then the most promising first): memory of
/// one window plus this many blocks, the same bounded work per block.
const DEFER_BLOCKS: usize = 8;

/// Relative slack on the bounds before they prune (they are computed in floating point).
const BOUND_SLACK: f64 = 1e-12;

/// [`hic`] computed as the samples come, in memory bounded by one window plus
/// [`DEFER_BLOCKS`] + 5 blocks of [`STREAM_BLOCK`] samples, and in bounded work per sample.
///
/// **Method.** h(i, j) = (P_j - P_i)^2.5 / (t_j - t_i)^1.5 is the perspective of the convex
/// I ↦ I^2.5, so it is jointly convex in the window's (D, I) = (t_j - t_i, P_j - P_i), and it
/// grows with I. Over a *tile* of windows, starts S × ends E all admissible (0 < D <= w), the
/// points (D, I) fill the Minkowski difference E - S of the points (t, P), a convex function
/// takes its maximum over the hull of a point set at a vertex, and one that grows with I at a
/// vertex of its upper boundary; the upper boundary of E - S is the slope-ordered merge of the
/// upper hull of E and the reversed lower hull of S. So a tile of |S|·|E| windows needs only
/// the |hull S| + |hull E| - 1 windows of that merge (`merge`), exactly. Ends are taken in
/// blocks of [`STREAM_BLOCK`]; each block is tiled against aligned blocks of starts; a tile
/// partly outside the window (the diagonal, the 15 ms edge) is halved until its parts are
/// wholly in or out. A tile whose bound (the module's min(Ī^2.5/D̲^1.5, Ī·Â^1.5)) cannot beat
/// the best so far is skipped. End blocks are held until [`DEFER_BLOCKS`] have come, then
/// searched the most promising (by Ī·Â^1.5) first, as [`hic`] orders its start blocks: on a
/// rising pulse the later blocks hold the larger windows, and their best prunes the others.
///
/// **Work.** With W samples per window and block B, an end block costs at most about
/// 2W + 5·B·log2 B window evaluations before any pruning (full tiles 2B each, the two partial
/// tiles O(B log B)): for HIC15 at 0.1 ms (W = 150, B = 32) at most ~35 per sample whatever the
/// signal, against W = 150 for a plain scan; the bounds prune most of it (counted by
/// [`HicStream::evaluations`], bounded per sample in the tests).
///
/// **Exactness.** Every window evaluated is computed as [`hic`] and a brute-force scan compute
/// it (same prefix integral, same expression), and the candidate set contains a maximiser in
/// exact arithmetic on the stored values: orientation tests that floating point cannot decide
/// ([`ORIENT_TOL`]) keep the point or try both orders, and bounds prune only with slack. The
/// value therefore equals the brute-force maximum within a few ulps (it is tested to 1e-12
/// relative, and is bit-identical on every series in the tests and in the studies' runs).
#[derive(Debug, Clone)]
pub struct HicStream {
    w: f64,
    /// Samples from absolute index `base`: time, prefix integral, |a|.
    t: Vec<f64>,
    p: Vec<f64>,
    a: Vec<f64>,
    base: usize,
    /// Ends before this absolute index have been searched.
    done: usize,
    last: Option<(f64, f64)>,
    acc: f64,
    first_t: Option<f64>,
    best: StreamBest,
    non_finite: bool,
    scratch: Scratch,
}

#[derive(Debug, Clone, Copy)]
struct StreamBest {
    h: f64,
    t1: f64,
    t2: f64,
    evaluations: u64,
}

/// Hull buffers reused from tile to tile (no allocation per sample once warm).
#[derive(Debug, Clone, Default)]
struct Scratch {
    lower: Vec<usize>,
    upper: Vec<usize>,
}

/// A borrowed view of the stream's samples with the search's state: the search itself.
struct Search<'a> {
    w: f64,
    t: &'a [f64],
    p: &'a [f64],
    a: &'a [f64],
    base: usize,
    best: &'a mut StreamBest,
    scratch: &'a mut Scratch,
}

/// (q - o) × (r - o) and the magnitude its rounding error is relative to.
#[inline]
fn orient(t: &[f64], p: &[f64], o: usize, q: usize, r: usize) -> (f64, f64) {
    let (x1, y1) = (t[q] - t[o], p[q] - p[o]);
    let (x2, y2) = (t[r] - t[o], p[r] - p[o]);
    let (l, rr) = (x1 * y2, y1 * x2);
    (l - rr, l.abs() + rr.abs())
}

impl Search<'_> {
    #[inline]
    fn eval(&mut self, i: usize, j: usize) {
        let d = self.t[j] - self.t[i];
        if d > 0.0 {
            self.best.evaluations += 1;
            let h = pow25_over_pow15(self.p[j] - self.p[i], d);
            if h > self.best.h {
                (self.best.h, self.best.t1, self.best.t2) = (h, self.t[i], self.t[j]);
            }
        }
    }

    /// Every window with start in [s0, s1) and end in [e0, e1) (local indices), i < j,
    /// 0 < t_j - t_i <= w.
    fn solve(&mut self, s0: usize, s1: usize, e0: usize, e1: usize) {
        if s0 >= s1 || e0 >= e1 || e1 - 1 <= s0 {
            return; // no end after a start
        }
        let (t, p) = (self.t, self.p);
        let ordered = e0 >= s1; // every end after every start
        if ordered && t[e0] - t[s1 - 1] > self.w {
            return; // every window too long
        }
        let ib = p[e1 - 1] - p[s0];
        if ib <= 0.0 {
            return; // no acceleration anywhere in the tile's span: every window is 0
        }
        let dl = if ordered { t[e0] - t[s1 - 1] } else { 0.0 };
        let mut ub = if dl > 0.0 { pow25_over_pow15(ib, dl) } else { f64::INFINITY };
        let span = e1 - s0;
        if ub * (1.0 + BOUND_SLACK) > self.best.h && span <= 4 * (s1 - s0).max(e1 - e0) {
            let am = self.a[s0..e1].iter().fold(0.0f64, |m, &v| m.max(v));
            ub = ub.min(ib * am * am.sqrt());
        }
        if ub * (1.0 + BOUND_SLACK) <= self.best.h {
            return;
        }
        if ordered && t[e1 - 1] - t[s0] <= self.w {
            self.merge(s0, s1, e0, e1);
            return;
        }
        if s1 - s0 >= e1 - e0 {
            let m = s0 + (s1 - s0) / 2;
            // The later starts first: their windows are the shorter, wholly admissible ones.
            self.solve(m, s1, e0, e1);
            self.solve(s0, m, e0, e1);
        } else {
            let m = e0 + (e1 - e0) / 2;
            self.solve(s0, s1, e0, m);
            self.solve(s0, s1, m, e1);
        }
    }

    /// The maximum over a tile of admissible windows (every start before every end, every
    /// window <= w): the windows of the merge of the starts' lower hull and the ends' upper hull.
    fn merge(&mut self, s0: usize, s1: usize, e0: usize, e1: usize) {
        let (t, p) = (self.t, self.p);
        let mut lower = std::mem::take(&mut self.scratch.lower);
        let mut upper = std::mem::take(&mut self.scratch.upper);
        // Monotone chains over points sorted by t; a point leaves only when it is certainly not
        // a vertex (a repeated time repeats P too: the later copy is dropped).
        lower.clear();
        for i in s0..s1 {
            if lower.last().is_some_and(|&k| t[k] == t[i]) {
                continue;
            }
            while lower.len() >= 2 {
                let (c, m) = orient(t, p, lower[lower.len() - 2], lower[lower.len() - 1], i);
                if c < -ORIENT_TOL * m {
                    lower.pop();
                } else {
                    break;
                }
            }
            lower.push(i);
        }
        upper.clear();
        for j in e0..e1 {
            if upper.last().is_some_and(|&k| t[k] == t[j]) {
                continue;
            }
            while upper.len() >= 2 {
                let (c, m) = orient(t, p, upper[upper.len() - 2], upper[upper.len() - 1], j);
                if c > ORIENT_TOL * m {
                    upper.pop();
                } else {
                    break;
                }
            }
            upper.push(j);
        }
        // Walk the upper hull of E forward and the lower hull of S backward, taking the edge
        // of larger slope first (both chains' slopes decrease along the walk).
        let (mut a, mut b) = (0usize, lower.len() - 1);
        self.eval(lower[b], upper[a]);
        while a + 1 < upper.len() || b > 0 {
            let step = if a + 1 == upper.len() {
                -1
            } else if b == 0 {
                1
            } else {
                let (dx1, dy1) = (t[upper[a + 1]] - t[upper[a]], p[upper[a + 1]] - p[upper[a]]);
                let (dx2, dy2) = (t[lower[b]] - t[lower[b - 1]], p[lower[b]] - p[lower[b - 1]]);
                let (l, r) = (dy1 * dx2, dy2 * dx1);
                if l - r > ORIENT_TOL * (l.abs() + r.abs()) {
                    1
                } else if r - l > ORIENT_TOL * (l.abs() + r.abs()) {
                    -1
                } else {
                    0
                }
            };
            match step {
                1 => a += 1,
                -1 => b -= 1,
                _ => {
                    // Undecided order: both corners, then the far one.
                    self.eval(lower[b], upper[a + 1]);
                    self.eval(lower[b - 1], upper[a]);
                    a += 1;
                    b -= 1;
                }
            }
            self.eval(lower[b], upper[a]);
        }
        self.scratch.lower = lower;
        self.scratch.upper = upper;
    }

    /// Every window whose end is in [e0, e1) (absolute indices, at most [`DEFER_BLOCKS`] blocks
    /// from a block start), block by block, the most promising block first: on a rising pulse
    /// the later blocks hold the larger windows, and a best found there prunes the earlier ones.
    fn pending(&mut self, e0: usize, e1: usize) {
        let mut blocks = [(0.0f64, 0usize, 0usize); DEFER_BLOCKS];
        let mut k = 0;
        let mut b = e0;
        while b < e1 {
            let be = (b + STREAM_BLOCK).min(e1);
            // I <= P(last end) - P(first start reaching the first end), average <= the largest
            // |a| in reach: a bound of every window ending in the block.
            let (le0, le1) = (b - self.base, be - self.base);
            let lo = first_reaching(self.t, le0, self.w);
            let ib = self.p[le1 - 1] - self.p[lo];
            let am = self.a[lo..le1].iter().fold(0.0f64, |m, &v| m.max(v));
            blocks[k] = (ib * am * am.sqrt(), b, be);
            k += 1;
            b = be;
        }
        let blocks = &mut blocks[..k];
        blocks.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        for &(ub, b, be) in blocks.iter() {
            if ub * (1.0 + BOUND_SLACK) > self.best.h {
                self.ends(b, be);
            }
        }
    }

    /// Every window whose end is in [e0, e1) (absolute indices; all starts still held).
    fn ends(&mut self, e0: usize, e1: usize) {
        let (le0, le1) = (e0 - self.base, e1 - self.base);
        // Starts that can reach the first end, in aligned blocks (the oldest first: on a pulse
        // the long windows hold the maximum, and a good best early prunes the rest).
        let lo = first_reaching(self.t, le0, self.w);
        let mut s = ((lo + self.base) / STREAM_BLOCK * STREAM_BLOCK).max(self.base) - self.base;
        while s < le1 {
            let s_end = (s + self.base) / STREAM_BLOCK * STREAM_BLOCK + STREAM_BLOCK - self.base;
            self.solve(s, s_end.min(le1), le0, le1);
            s = s_end;
        }
    }
}

/// The first local index whose sample is within `w` of sample `e` (times non-decreasing).
fn first_reaching(t: &[f64], e: usize, w: f64) -> usize {
    t[..=e].partition_point(|&ti| t[e] - ti > w)
}

impl HicStream {
    /// Windows of at most `max_window` s (finite, > 0).
    pub fn new(max_window: f64) -> Self {
        assert!(max_window.is_finite() && max_window > 0.0, "HicStream: max_window must be finite and > 0, got {max_window}");
        HicStream {
            w: max_window * (1.0 + WINDOW_REL_TOL),
            t: Vec::new(),
            p: Vec::new(),
            a: Vec::new(),
            base: 0,
            done: 0,
            last: None,
            acc: 0.0,
            first_t: None,
            best: StreamBest { h: 0.0, t1: 0.0, t2: 0.0, evaluations: 0 },
            non_finite: false,
            scratch: Scratch::default(),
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
        self.t.push(t);
        self.p.push(self.acc);
        self.a.push(a);
        let n = self.base + self.t.len();
        if n - self.done == DEFER_BLOCKS * STREAM_BLOCK {
            let (w, base, done) = (self.w, self.base, self.done);
            let mut s = Search { w, t: &self.t, p: &self.p, a: &self.a, base, best: &mut self.best, scratch: &mut self.scratch };
            s.pending(done, n);
            self.done = n;
            self.forget();
        }
    }

    /// Drops the samples no later end can reach (kept from an aligned block start).
    fn forget(&mut self) {
        let lo = first_reaching(&self.t, self.t.len() - 1, self.w) + self.base;
        let keep = lo / STREAM_BLOCK * STREAM_BLOCK;
        if keep >= self.base + 4 * STREAM_BLOCK {
            let k = keep - self.base;
            self.t.drain(..k);
            self.p.drain(..k);
            self.a.drain(..k);
            self.base = keep;
        }
    }

    /// (best, evaluations) including the ends not yet searched (a partial last block).
    fn settled(&self) -> StreamBest {
        let mut best = self.best;
        let n = self.base + self.t.len();
        if n > self.done {
            let mut scratch = Scratch::default();
            let mut s = Search { w: self.w, t: &self.t, p: &self.p, a: &self.a, base: self.base, best: &mut best, scratch: &mut scratch };
            s.pending(self.done, n);
        }
        best
    }

    /// Windows evaluated so far (each one I^2.5/D^1.5), the pending partial block included: the
    /// search's work, for tests and benchmarks.
    pub fn evaluations(&self) -> u64 {
        if self.non_finite {
            return self.best.evaluations;
        }
        self.settled().evaluations
    }

    /// The HIC of the samples so far, as [`hic`] reports it.
    pub fn result(&self) -> Hic {
        if self.non_finite {
            return Hic { value: f64::NAN, t1: f64::NAN, t2: f64::NAN };
        }
        let best = self.settled();
        match self.first_t {
            None => Hic { value: 0.0, t1: f64::NAN, t2: f64::NAN },
            Some(t0) if best.h <= 0.0 => Hic { value: 0.0, t1: t0, t2: t0 },
            Some(_) => Hic { value: best.h, t1: best.t1, t2: best.t2 },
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

    /// max over all admissible windows, every one evaluated (O(n·w)), as `hic` defines them.
    fn brute(t: &[f64], a: &[f64], w: f64) -> f64 {
        let w = w * (1.0 + WINDOW_REL_TOL);
        let p = prefix_integral(t, a);
        let mut best = 0.0f64;
        for j in 0..t.len() {
            for i in (0..j).rev() {
                let d = t[j] - t[i];
                if d > w {
                    break;
                }
                if d > 0.0 {
                    best = best.max(pow25_over_pow15(p[j] - p[i], d));
                }
            }
        }
        best
    }

    /// A deterministic generator (xorshift) for the noise cases.
    fn noise(n: usize, seed: u64) -> impl Iterator<Item = f64> {
        let mut x = seed;
        (0..n).map(move |_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        })
    }

    /// The adversarial series: crash pulses (half-sine, triangle, the head's ringing pulse),
    /// noise (uniform, spiky, on a pulse), constant, ramps up and down, a step, a comb, zeros.
    fn cases(n: usize, dt: f64) -> Vec<(&'static str, Vec<f64>)> {
        let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let pi = std::f64::consts::PI;
        vec![
            ("half-sine", t.iter().map(|&x| if x < 0.03 { 40.0 * (pi * x / 0.03).sin() } else { 0.0 }).collect()),
            ("triangle", t.iter().map(|&x| 48.0 * (1.0 - (x - 0.032).abs() / 0.032).max(0.0)).collect()),
            (
                "ringing head",
                t.iter()
                    .map(|&x| 60.0 * (-((x - 0.06) / 0.01).powi(2)).exp() * (1.0 + 0.5 * (900.0 * x).sin()) - 8.0 * (300.0 * x).cos())
                    .collect(),
            ),
            (
                "two bumps",
                t.iter().map(|&x| 20.0 * (-((x - 0.1) / 0.004).powi(2)).exp() + 5.0 * (-((x - 0.16) / 0.02).powi(2)).exp()).collect(),
            ),
            ("uniform noise", noise(n, 7).map(|u| 100.0 * u).collect()),
            ("signed noise", noise(n, 11).map(|u| 200.0 * u - 100.0).collect()),
            ("spiky noise", noise(n, 13).map(|u| if u > 0.99 { 500.0 * u } else { u }).collect()),
            ("pulse and noise", t.iter().zip(noise(n, 17)).map(|(&x, u)| 50.0 * (pi * x / 0.1).sin().max(0.0) + 20.0 * u).collect()),
            ("constant", vec![40.0; n]),
            ("ramp up", t.iter().map(|&x| 1000.0 * x).collect()),
            ("ramp down", t.iter().map(|&x| 1000.0 * (t[n - 1] - x)).collect()),
            ("step", t.iter().map(|&x| if x < 0.05 { 1.0 } else { 80.0 }).collect()),
            ("comb", (0..n).map(|k| if k % 37 == 0 { 300.0 } else { 0.0 }).collect()),
            ("quadratic", t.iter().map(|&x| 1e4 * (x - 0.05).powi(2)).collect()),
            ("zeros", vec![0.0; n]),
        ]
    }

    #[test]
    fn equals_brute_force_and_the_batch_on_adversarial_series() {
        for (n, dt, w) in [(3000, 1e-4, HIC15_WINDOW), (700, 1e-4, 0.036), (997, 3e-5, HIC15_WINDOW), (400, 1e-3, 0.015)] {
            let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
            for (name, a) in cases(n, dt) {
                let want = brute(&t, &a, w);
                let (b, s) = (hic(&t, &a, w), streamed(&t, &a, w));
                let tol = 1e-12 * want;
                assert!((s.value - want).abs() <= tol, "{name} n={n} dt={dt}: stream {} vs brute {want}", s.value);
                assert!((b.value - want).abs() <= tol, "{name}: batch {} vs brute {want}", b.value);
                // Observed bit-identical; the promise is the 1e-12 above.
                assert_eq!(s.value.to_bits(), want.to_bits(), "{name} n={n} dt={dt}: {} vs {want}", s.value);
                if want > 0.0 {
                    let p = prefix_integral(&t, &a);
                    let (i, j) = (t.partition_point(|&x| x < s.t1), t.partition_point(|&x| x < s.t2));
                    assert!(s.t2 - s.t1 <= w * (1.0 + 2e-9) && s.t2 > s.t1, "{name}: window {s:?}");
                    assert_eq!(pow25_over_pow15(p[j] - p[i], t[j] - t[i]), s.value, "{name}: the window reported gives the value");
                }
            }
        }
    }

    #[test]
    fn non_uniform_times_and_repeats() {
        // Jittered steps with repeated instants (zero-length windows ignored).
        let mut t = vec![0.0f64];
        for (k, u) in noise(2500, 5).enumerate() {
            let last = *t.last().unwrap();
            t.push(if k % 97 == 0 { last } else { last + 2e-5 + 2e-4 * u });
        }
        for (name, a) in cases(t.len(), 1e-4) {
            let want = brute(&t, &a, HIC15_WINDOW);
            let s = streamed(&t, &a, HIC15_WINDOW);
            assert!((s.value - want).abs() <= 1e-12 * want, "{name}: {} vs {want}", s.value);
        }
    }

    #[test]
    fn bounded_work_per_sample() {
        // HIC15 at the engine's 0.1 ms over the 0.3 s crash window (W = 150 samples per window: a
        // plain scan evaluates ~150 windows per sample). The worst case of the method is ~35 per
        // sample whatever the series; the bounds prune most of it.
        let (n, dt) = (3001, 1e-4);
        let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let mut worst = (0.0, "");
        for (name, a) in cases(n, dt) {
            // The stream searches every DEFER_BLOCKS blocks of ends at once: the work of each
            // such group, per sample of it, is bounded too.
            let group = DEFER_BLOCKS * STREAM_BLOCK;
            let mut s = HicStream::hic15();
            let mut peak_group = 0u64;
            let mut before = 0u64;
            for (k, (&ti, &ai)) in t.iter().zip(&a).enumerate() {
                s.push(ti, ai);
                if (k + 1) % group == 0 {
                    let e = s.best.evaluations;
                    peak_group = peak_group.max(e - before);
                    before = e;
                }
            }
            let per_sample = s.evaluations() as f64 / n as f64;
            eprintln!(
                "{name:>16}: {per_sample:6.2} evaluations per sample, worst group {:6.2} per sample",
                peak_group as f64 / group as f64
            );
            assert!(per_sample <= 12.0, "{name}: {per_sample} window evaluations per sample");
            assert!(peak_group as f64 <= 40.0 * group as f64, "{name}: {group} ends took {peak_group} evaluations");
            if per_sample > worst.0 {
                worst = (per_sample, name);
            }
        }
        eprintln!("worst: {worst:?}");
        // A longer run does not cost more per sample: the work is per sample, not per run.
        let long: Vec<f64> = (0..30_000).map(|k| k as f64 * dt).collect();
        let mut s = HicStream::hic15();
        for ((&ti, u), k) in long.iter().zip(noise(30_000, 3)).zip(0..) {
            s.push(ti, 30.0 * u + if k % 5000 < 300 { 40.0 } else { 0.0 });
        }
        assert!(s.evaluations() <= 12 * 30_000, "{}", s.evaluations());
        // Memory: one window plus a few blocks, not the run.
        assert!(s.t.len() <= 150 + (DEFER_BLOCKS + 5) * STREAM_BLOCK, "{} samples held", s.t.len());
    }
}
