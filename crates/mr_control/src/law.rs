//! Sontag's formula (Eqs. 22-23) in a cancellation- and overflow-free form, and the
//! semi-active clip.
//!
//! # The stable form
//!
//! With a = |LgV| > 0 and q = LgV² = a², Eq. 23 reads p = (Ψ + √(Ψ² + q²))/q and
//! u_p = -p·LgV = -sgn(LgV)·m with m = (Ψ + √(Ψ² + a⁴))/a. Dividing by a inside the
//! root, with r = Ψ/a and h = hypot(r, a) = √(Ψ² + a⁴)/a:
//!
//! * Ψ >= 0:  m = r + h,            p = (r + h)/a
//!   (a sum of non-negative terms: no cancellation).
//! * Ψ < 0:   m = a·(a/(h - r)),    p = a/(h - r)
//!   (rationalised: (Ψ + √(Ψ²+a⁴)) = a⁴/(√(Ψ²+a⁴) - Ψ), and h - r = h + |r| is again
//!   a sum of non-negative terms).
//!
//! Neither Ψ² nor a⁴ is ever formed, so neither can overflow or underflow on its own;
//! `hypot` is overflow-free. The only remaining overflow is genuine (the exact p or
//! u_p exceeds f64::MAX, e.g. Ψ = 1e300, LgV = 1e-300); those are saturated to
//! ±f64::MAX so the result stays finite and keeps its sign. In the plain form, the
//! Ψ < 0, a² ≪ |Ψ| case cancels catastrophically (Ψ + |Ψ| = 0, so p = 0 instead of
//! a²/(2|Ψ|)) and Ψ² or q² overflow/underflow give inf/inf or 0/0.

use crate::lie::saturate;

/// Result of Sontag's formula (Eq. 23) for given Ψ and LgV.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SontagGain {
    /// p >= 0 of Eq. 23 (0 when LgV = 0; saturated at f64::MAX).
    pub p: f64,
    /// u_p = -p·LgV of Eq. 22 (saturated at ±f64::MAX).
    pub u_p: f64,
}

/// Sontag's formula, Eqs. 22-23, evaluated stably (see the module docs).
///
/// Finite inputs give finite outputs; NaN propagates; Ψ = ±inf gives the limits
/// (p saturated / p = 0).
pub fn sontag_gain(psi: f64, lg_v: f64) -> SontagGain {
    if lg_v == 0.0 {
        return SontagGain { p: 0.0, u_p: 0.0 };
    }
    let a = lg_v.abs();
    let r = psi / a;
    let h = r.hypot(a);
    let (p, m) = if psi >= 0.0 {
        let m = r + h;
        (m / a, m)
    } else {
        let p = a / (h - r);
        (p, a * p)
    };
    let m = saturate(m);
    let u_p = if lg_v > 0.0 { -m } else { m };
    SontagGain { p: saturate(p), u_p }
}

/// u_p of Eq. 22 at the measured state, unclipped (it may be negative or huge;
/// finite for finite inputs, saturated at ±f64::MAX).
pub fn rclf_force(params: &crate::RclfParams, m: &crate::Measured) -> f64 {
    crate::lie::evaluate(params, m).1
}

/// Clips a force command to [0, f_max] (after Eq. 30: the MR damper is semi-active,
/// it can only dissipate, so the yield-force magnitude F0 >= 0, and the coil current
/// limits it to F_max). NaN maps to 0 (de-energised coil). Requires f_max >= 0.
pub fn clip_yield_force(u: f64, f_max: f64) -> f64 {
    if u.is_nan() || u <= 0.0 {
        0.0
    } else if u > f_max {
        f_max
    } else {
        u
    }
}
