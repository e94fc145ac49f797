//! The first-order lag of the MR damper's yield force (Eq. 32):
//! u̇_pf = (u_p - u_pf)/τ, u_pf(0) = 0, F0 = u_pf.

use crate::ControlError;

/// Eq. 32 as a small state machine driven by the caller's time stamps.
///
/// Discretisation: exact for an input held constant between stamps (zero-order
/// hold, which is how the plant applies each command), i.e.
/// `state = u + (state - u)·exp(-dt/τ)`. This is unconditionally stable and
/// independent of the sample rate, so the ROS node (irregular stamps) and the offline
/// simulator (fixed step) see the same filter. Time is always the stamp of the
/// measured state, never the wall clock, so the law does not know whether its input is
/// simulated.
#[derive(Debug, Clone, PartialEq)]
pub struct FirstOrderLag {
    tau: f64,
    state: f64,
    last_time: Option<f64>,
    initial: f64,
}

impl FirstOrderLag {
    /// A lag with time constant `tau` (s) starting at u_pf = 0 (Eq. 32's u_pf(0) = 0).
    ///
    /// # Panics
    /// If `tau` is not finite and > 0 (use [`FirstOrderLag::try_new`] for a `Result`).
    pub fn new(tau: f64) -> Self {
        Self::with_initial(tau, 0.0)
    }

    /// A lag starting at `u0`. Panics like [`FirstOrderLag::new`], and if `u0` is not finite.
    pub fn with_initial(tau: f64, u0: f64) -> Self {
        match Self::try_with_initial(tau, u0) {
            Ok(lag) => lag,
            Err(e) => panic!("FirstOrderLag: {e}"),
        }
    }

    /// Fallible [`FirstOrderLag::new`].
    pub fn try_new(tau: f64) -> Result<Self, ControlError> {
        Self::try_with_initial(tau, 0.0)
    }

    /// Fallible [`FirstOrderLag::with_initial`].
    pub fn try_with_initial(tau: f64, u0: f64) -> Result<Self, ControlError> {
        if !(tau.is_finite() && tau > 0.0) {
            return Err(ControlError::InvalidParameter { name: "tau", value: tau, allowed: "finite, > 0 s" });
        }
        if !u0.is_finite() {
            return Err(ControlError::NonFinite { field: "initial", value: u0 });
        }
        Ok(Self { tau, state: u0, last_time: None, initial: u0 })
    }

    /// Current filtered output u_pf.
    pub fn output(&self) -> f64 {
        self.state
    }

    /// Time constant τ, s.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// Stamp of the last accepted update, if any.
    pub fn last_time(&self) -> Option<f64> {
        self.last_time
    }

    /// Advances the lag to `time` with `input` held over [last_time, time] and
    /// returns the new output.
    ///
    /// * First call: only records the stamp; the output stays at its initial value
    ///   (u_pf(t0) = 0 by default: the filter has had no time to respond).
    /// * dt = time - last_time = 0: unchanged (a duplicate sample is harmless).
    /// * dt > 0: `state = input + (state - input)·exp(-dt/τ)` (exact ZOH solution),
    ///   clamped to the interval spanned by the old state and the input (the exact
    ///   solution lies there; the clamp only removes rounding).
    /// * dt < 0: `Err(TimeWentBackwards)`, nothing changes. Non-finite time or input:
    ///   `Err(NonFinite)`, nothing changes.
    pub fn update(&mut self, time: f64, input: f64) -> Result<f64, ControlError> {
        if !time.is_finite() {
            return Err(ControlError::NonFinite { field: "time", value: time });
        }
        if !input.is_finite() {
            return Err(ControlError::NonFinite { field: "input", value: input });
        }
        let Some(last) = self.last_time else {
            self.last_time = Some(time);
            return Ok(self.state);
        };
        let dt = time - last;
        if dt < 0.0 {
            return Err(ControlError::TimeWentBackwards { previous: last, now: time });
        }
        if dt > 0.0 {
            let decay = (-dt / self.tau).exp();
            let next = input + (self.state - input) * decay;
            let (lo, hi) = if self.state <= input { (self.state, input) } else { (input, self.state) };
            self.state = next.clamp(lo, hi);
        }
        self.last_time = Some(time);
        Ok(self.state)
    }

    /// Back to the initial output, forgetting the last stamp.
    pub fn reset(&mut self) {
        self.state = self.initial;
        self.last_time = None;
    }
}
