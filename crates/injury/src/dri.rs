//! Dynamic Response Index: the spinal-compression measure of vertical (+Gz) shock.
//!
//! The spine is the single-DOF model of Stech & Payne (1969), adopted by MIL-S-9479 for ejection
//! seats, MIL-S-58095 for crashworthy crew seats, AGARD/NATO (STANAG 4569) and NASA:
//!
//! δ̈ + 2ζω δ̇ + ω² δ = a(t),  δ(t0) = δ̇(t0) = 0,  DRI = ω² δ_max / g,
//!
//! with ω = 52.9 rad/s, ζ = 0.224 ([`DRI_OMEGA`], [`DRI_ZETA`]), δ the compression of the
//! spine (m, positive in compression) and a(t) the vertical acceleration of the seat pan (the
//! pelvis support) in the direction that compresses the spine. DRI 18 is about a 5% risk of
//! spinal injury ([`DRI_5_PERCENT_RISK`], the limit FAA AC 21-22 recommends); NATO STANAG 4569
//! uses 17.7 for a 10% risk of serious injury. Sources: the Wikipedia article "Dynamic response
//! index" (the equation, ω, ζ, DRI = ω²·X_max/G, STANAG 4569's 17.7) and Grokipedia's article of
//! the same name (MIL-S-9479A, MIL-S-58095, AC 21-22; DRI 18 ≈ 5% probability of spinal fracture).
//!
//! **Sign convention.** Pass `a` > 0 when the seat accelerates *upward* into the occupant: the
//! deceleration of a seat moving down, i.e. -z̈ in this project's positive-down coordinates (the
//! paper's "deceleration"). `a` is the kinematic acceleration, 0 at rest; an accelerometer's
//! reading (specific force, +1 g at rest) must have the 1 g removed first. The model starts at
//! rest at the first sample, so δ_max >= 0 and a seat that only falls gives DRI = 0.
//!
//! **Integration.** Between samples the input is taken as linear (first-order hold) and the
//! linear ODE is solved exactly over each interval: the particular solution of a ramp input,
//! (a0 + s·τ)/ω² - 2ζs/ω³, plus the homogeneous part propagated by the closed-form transition
//! matrix e^{Aτ}. The result is exact for piecewise-linear inputs at any sampling and needs no
//! step-size limit; δ_max is taken over continuous time (the maximum between samples is located
//! by bracketing δ̇ = 0 and bisecting the exact solution), not only at the sample points.

use serde::{Deserialize, Serialize};

/// Natural frequency of the DRI spinal model (rad/s).
pub const DRI_OMEGA: f64 = 52.9;
/// Damping ratio of the DRI spinal model.
pub const DRI_ZETA: f64 = 0.224;
/// DRI at which the probability of spinal injury is about 5% (the limit of FAA AC 21-22).
pub const DRI_5_PERCENT_RISK: f64 = 18.0;

/// Sub-steps per damped period used to bracket maxima inside a long sample interval: δ̇ is a
/// constant plus a damped sinusoid, so one sign change per sub-step at most (up to a tangency
/// whose missed extremum differs from the bracket ends by second-order amounts).
const SUBSTEPS_PER_PERIOD: f64 = 16.0;
/// Bisection steps on δ̇ = 0 (interval shrinks by 2^-60: below one ulp of any time).
const BISECTIONS: usize = 60;

/// A DRI value, the time of the spine's maximum compression, and that compression.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Dri {
    /// ω²·δ_max/g (dimensionless).
    pub value: f64,
    /// Time (s) of the maximum compression; the first sample time if the spine never compresses.
    pub time_of_peak: f64,
    /// δ_max (m).
    pub max_compression: f64,
}

/// Why a DRI cannot be computed; the message names the input and its allowed range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DriError {
    #[error("dri: no samples (need at least one (t, a) pair)")]
    Empty,
    #[error("dri: t and a differ in length ({t} vs {a} samples)")]
    LengthMismatch { t: usize, a: usize },
    #[error("dri: {field}[{index}] = {value}: must be finite")]
    NonFinite { field: &'static str, index: usize, value: f64 },
    #[error("dri: t[{index}] = {value} s is before t[{}] = {previous} s: t must be non-decreasing", .index - 1)]
    TimeDecreasing { index: usize, value: f64, previous: f64 },
}

/// DRI of the seat-pan acceleration `a` (m/s², positive compressing the spine, see the module
/// docs) sampled at times `t` (s, non-decreasing, any spacing; a repeated time is a jump).
pub fn dri(t: &[f64], a: &[f64]) -> Result<Dri, DriError> {
    if t.len() != a.len() {
        return Err(DriError::LengthMismatch { t: t.len(), a: a.len() });
    }
    if t.is_empty() {
        return Err(DriError::Empty);
    }
    let mut s = DriStream::new();
    for (&ti, &ai) in t.iter().zip(a) {
        s.push(ti, ai)?;
    }
    Ok(s.result())
}

/// The spine state: compression δ (m) and its rate (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
struct State {
    d: f64,
    v: f64,
}

/// Closed-form e^{Aτ} of the underdamped spine, A = [[0, 1], [-ω², -2ζω]].
#[derive(Debug, Clone, Copy)]
struct Transition {
    m11: f64,
    m12: f64,
    m21: f64,
    m22: f64,
}

impl Transition {
    fn new(tau: f64) -> Self {
        let sigma = DRI_ZETA * DRI_OMEGA;
        let wd = DRI_OMEGA * (1.0 - DRI_ZETA * DRI_ZETA).sqrt();
        let (sn, c) = (wd * tau).sin_cos();
        let e = (-sigma * tau).exp();
        Transition {
            m11: e * (c + sigma / wd * sn),
            m12: e * sn / wd,
            m21: -e * DRI_OMEGA * DRI_OMEGA / wd * sn,
            m22: e * (c - sigma / wd * sn),
        }
    }

    fn apply(&self, x: State) -> State {
        State { d: self.m11 * x.d + self.m12 * x.v, v: self.m21 * x.d + self.m22 * x.v }
    }
}

/// One sample interval: start state `x0`, input a0 + slope·τ for τ in [0, h].
#[derive(Debug, Clone, Copy)]
struct Interval {
    x0: State,
    a0: f64,
    slope: f64,
}

impl Interval {
    /// Particular solution of the ramp input at τ.
    fn particular(&self, tau: f64) -> State {
        let w2 = DRI_OMEGA * DRI_OMEGA;
        State { d: (self.a0 + self.slope * tau) / w2 - 2.0 * DRI_ZETA * self.slope / (w2 * DRI_OMEGA), v: self.slope / w2 }
    }

    /// Exact state at τ, given e^{Aτ}.
    fn at(&self, tau: f64, m: &Transition) -> State {
        let p0 = self.particular(0.0);
        let e = m.apply(State { d: self.x0.d - p0.d, v: self.x0.v - p0.v });
        let p = self.particular(tau);
        State { d: p.d + e.d, v: p.v + e.v }
    }

    /// Maximum of δ on (lo, hi) given δ̇(lo) > 0 >= δ̇(hi), by bisection on δ̇.
    fn peak_between(&self, mut lo: f64, mut hi: f64) -> (f64, f64) {
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if self.at(mid, &Transition::new(mid)).v > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (xl, xh) = (self.at(lo, &Transition::new(lo)), self.at(hi, &Transition::new(hi)));
        if xl.d >= xh.d {
            (lo, xl.d)
        } else {
            (hi, xh.d)
        }
    }
}

/// Transition matrices of one step size, kept while the sampling stays uniform.
#[derive(Debug, Clone)]
struct StepCache {
    h: f64,
    /// e^{A·h·k/m} for k = 1..=m (the last is the full step). Rebuilt whenever h changes in any
    /// bit (k·dt grids do), which costs one exp and one sin_cos per sub-step, never accuracy.
    sub: Vec<Transition>,
}

impl StepCache {
    fn new(h: f64) -> Self {
        let period = 2.0 * std::f64::consts::PI / (DRI_OMEGA * (1.0 - DRI_ZETA * DRI_ZETA).sqrt());
        let m = ((h * SUBSTEPS_PER_PERIOD / period).ceil() as usize).max(1);
        StepCache { h, sub: (1..=m).map(|k| Transition::new(h * k as f64 / m as f64)).collect() }
    }
}

/// [`dri`] computed as the samples come (a simulation feeds it step by step), in O(1) memory;
/// same integration and result as the batch function.
#[derive(Debug, Clone, Default)]
pub struct DriStream {
    /// (t, a) of the previous sample and the state there.
    last: Option<(f64, f64, State)>,
    /// (time, δ) of the largest compression so far.
    best: Option<(f64, f64)>,
    /// The transition matrices of the last [`STEP_CACHES`] step sizes met (a k·dt grid has
    /// 14 distinct steps over 0.3 s at 0.1 ms, in their last bits); replaced round-robin.
    cache: Vec<StepCache>,
    next_slot: usize,
    samples: usize,
}

/// Step sizes whose transition matrices a [`DriStream`] keeps.
const STEP_CACHES: usize = 16;

impl DriStream {
    /// A spine at rest, no sample yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The next sample: time `t` (s, >= the previous one) and seat-pan acceleration `a` (m/s²,
    /// positive compressing the spine). A refused sample leaves the stream unchanged.
    pub fn push(&mut self, t: f64, a: f64) -> Result<(), DriError> {
        let index = self.samples;
        if !t.is_finite() {
            return Err(DriError::NonFinite { field: "t", index, value: t });
        }
        if !a.is_finite() {
            return Err(DriError::NonFinite { field: "a", index, value: a });
        }
        let Some((tp, ap, x0)) = self.last else {
            self.last = Some((t, a, State { d: 0.0, v: 0.0 }));
            self.best = Some((t, 0.0));
            self.samples = 1;
            return Ok(());
        };
        if t < tp {
            return Err(DriError::TimeDecreasing { index, value: t, previous: tp });
        }
        let h = t - tp;
        let x1 = if h > 0.0 { self.advance(tp, h, Interval { x0, a0: ap, slope: (a - ap) / h }) } else { x0 };
        self.last = Some((t, a, x1));
        self.samples += 1;
        Ok(())
    }

    /// Integrates one interval of length `h` from `t0`, updating the peak; returns the end state.
    fn advance(&mut self, t0: f64, h: f64, iv: Interval) -> State {
        // The same matrices for the same step in every bit: the cache changes no result.
        let slot = match self.cache.iter().position(|c| c.h.to_bits() == h.to_bits()) {
            Some(k) => k,
            None if self.cache.len() < STEP_CACHES => {
                self.cache.push(StepCache::new(h));
                self.cache.len() - 1
            }
            None => {
                let k = self.next_slot;
                self.next_slot = (k + 1) % STEP_CACHES;
                self.cache[k] = StepCache::new(h);
                k
            }
        };
        let cache = &self.cache[slot];
        let m = cache.sub.len();
        let (mut tau_prev, mut x_prev) = (0.0, iv.x0);
        let mut best = self.best.expect("a first sample precedes any interval");
        for (k, tr) in cache.sub.iter().enumerate() {
            let tau = if k + 1 == m { h } else { h * (k + 1) as f64 / m as f64 };
            let x = iv.at(tau, tr);
            let (tp, dp) = if x_prev.v > 0.0 && x.v <= 0.0 { iv.peak_between(tau_prev, tau) } else { (tau, x.d) };
            if dp > best.1 {
                best = (t0 + tp, dp);
            }
            (tau_prev, x_prev) = (tau, x);
        }
        self.best = Some(best);
        x_prev
    }

    /// DRI so far (0 before the spine first compresses; NaN before any sample).
    pub fn value(&self) -> f64 {
        self.best.map_or(f64::NAN, |(_, d)| DRI_OMEGA * DRI_OMEGA * d / seat_config::G)
    }

    /// The [`Dri`] of the samples so far (all NaN before any sample).
    pub fn result(&self) -> Dri {
        match self.best {
            Some((time, d)) => Dri { value: self.value(), time_of_peak: time, max_compression: d },
            None => Dri { value: f64::NAN, time_of_peak: f64::NAN, max_compression: f64::NAN },
        }
    }

    /// Spinal compression δ (m) at the last sample (0 before any).
    pub fn compression(&self) -> f64 {
        self.last.map_or(0.0, |(_, _, x)| x.d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transition_matches_a_fine_explicit_integration() {
        // RK4 at 1 µs on the free spine from (δ, δ̇) = (1 mm, 0.2 m/s) for 40 ms.
        let f = |x: State| State { d: x.v, v: -DRI_OMEGA * DRI_OMEGA * x.d - 2.0 * DRI_ZETA * DRI_OMEGA * x.v };
        let add = |x: State, k: State, s: f64| State { d: x.d + s * k.d, v: x.v + s * k.v };
        let (mut x, h) = (State { d: 1e-3, v: 0.2 }, 1e-6);
        for _ in 0..40_000 {
            let k1 = f(x);
            let k2 = f(add(x, k1, h / 2.0));
            let k3 = f(add(x, k2, h / 2.0));
            let k4 = f(add(x, k3, h));
            x = State {
                d: x.d + h / 6.0 * (k1.d + 2.0 * k2.d + 2.0 * k3.d + k4.d),
                v: x.v + h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v),
            };
        }
        let y = Transition::new(0.04).apply(State { d: 1e-3, v: 0.2 });
        assert!((x.d - y.d).abs() < 1e-12 && (x.v - y.v).abs() < 1e-9, "{x:?} vs {y:?}");
    }

    #[test]
    fn errors_name_the_sample() {
        assert_eq!(dri(&[], &[]), Err(DriError::Empty));
        assert_eq!(dri(&[0.0], &[]), Err(DriError::LengthMismatch { t: 1, a: 0 }));
        let e = dri(&[0.0, 1e-3, 5e-4], &[0.0; 3]).unwrap_err();
        assert_eq!(e, DriError::TimeDecreasing { index: 2, value: 5e-4, previous: 1e-3 });
        assert_eq!(e.to_string(), "dri: t[2] = 0.0005 s is before t[1] = 0.001 s: t must be non-decreasing");
        let e = dri(&[0.0, 1e-3], &[0.0, f64::NAN]).unwrap_err();
        assert!(matches!(e, DriError::NonFinite { field: "a", index: 1, .. }), "{e}");
        assert!(e.to_string().contains("a[1]"), "{e}");
        // One sample: at rest, nothing compressed yet.
        assert_eq!(dri(&[0.5], &[100.0]), Ok(Dri { value: 0.0, time_of_peak: 0.5, max_compression: 0.0 }));
        assert!(DriStream::new().value().is_nan());
    }

    #[test]
    fn falling_seat_never_compresses() {
        let t: Vec<f64> = (0..200).map(|k| k as f64 * 1e-3).collect();
        let d = dri(&t, &vec![-9.0; 200]).unwrap();
        assert_eq!((d.value, d.time_of_peak), (0.0, 0.0));
    }
}
