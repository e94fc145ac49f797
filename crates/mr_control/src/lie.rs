//! Lie derivatives of the RCLF V(x) = ½x1² + ½(x1+x2)² (Eqs. 29-30) and the
//! robustness term Ψ (Eq. 24).
//!
//! All quadratic/linear forms are evaluated on the state scaled by an exact power of
//! two (x̂ = x·2^-k with max|x̂| in [1, 2)). Power-of-two scaling commutes with IEEE
//! rounding, so in the normal range the results are bit-identical to the plain
//! formulas, while for extreme inputs (|x| ~ 1e300 or 1e-300) no intermediate
//! overflows to `inf - inf = NaN` or underflows to `0/0`. Ψ and p are homogeneous
//! (Ψ of degree 2, LgV of degree 1, p of degree 0 in x for fixed tanh), so p and
//! u_p are obtained from the scaled values and only rescaled at the very end.

use serde::{Deserialize, Serialize};

use crate::law::sontag_gain;

/// Parameters of the RCLF law (the reduced seat model of Eqs. 14-17 plus Eq. 30).
///
/// Defaults are the paper's: K1 = 22.6 kN/m, C1 = 750 N·s/m, M = M1+…+M5 = 76.6 kg,
/// λ1 = 7.5, λ2 = 65 (Eq. 12), Δk = 3(|x1|+|x2|) (Eq. 30). Missing fields in a
/// configuration file take these defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RclfParams {
    /// Coil-spring stiffness K1, N/m (>= 0).
    pub k1: f64,
    /// Viscous damping of the MR damper C1, N·s/m (>= 0).
    pub c1: f64,
    /// Total mass M = M1+…+M5 of the reduced (rigid-occupant) model, kg (> 0).
    pub total_mass: f64,
    /// Hysteresis parameter λ1 of Eq. 12, 1/s (finite).
    pub lambda1: f64,
    /// Hysteresis parameter λ2 of Eq. 12, s/m (> 0).
    pub lambda2: f64,
    /// Gain δ of the disturbance bounds Δ1 = Δ2 = δ(|x1|+|x2|) (Eq. 30: δ = 3; >= 0).
    pub delta_gain: f64,
}

impl Default for RclfParams {
    /// The paper's values (Table 1 and Eq. 30), read from the model configuration's defaults.
    fn default() -> Self {
        Self::from_model(&seat_config::ModelConfig::default())
    }
}

impl RclfParams {
    /// Eq. 30's parameters from a model configuration: K1 of the coil spring, C1 of the MR
    /// damper, M = M1 + ... + M5, λ1, λ2, and δ of Δ1 = Δ2 = δ(|x1| + |x2|).
    pub fn from_model(cfg: &seat_config::ModelConfig) -> Self {
        Self {
            k1: cfg.spring.k1,
            c1: cfg.mr_damper.c1,
            total_mass: cfg.total_mass(),
            lambda1: cfg.mr_damper.lambda1,
            lambda2: cfg.mr_damper.lambda2,
            delta_gain: cfg.controller.delta_gain,
        }
    }
}

/// The measured state x = [z1, ż1] and disturbance w = [z0, ż0] (Eq. 14), SI units,
/// positive downward (the direction of the sink velocity), absolute (not relative) values.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Measured {
    /// x1 = z1, seat displacement, m.
    pub seat_position: f64,
    /// x2 = ż1, seat velocity, m/s.
    pub seat_velocity: f64,
    /// w1 = z0, floor displacement, m.
    pub floor_position: f64,
    /// w2 = ż0, floor velocity, m/s.
    pub floor_velocity: f64,
}

impl Measured {
    /// Checks that all four fields are finite; the error names the first bad field.
    pub fn validate(&self) -> Result<(), crate::ControlError> {
        for (field, value) in [
            ("seat_position", self.seat_position),
            ("seat_velocity", self.seat_velocity),
            ("floor_position", self.floor_position),
            ("floor_velocity", self.floor_velocity),
        ] {
            if !value.is_finite() {
                return Err(crate::ControlError::NonFinite { field, value });
            }
        }
        Ok(())
    }
}

/// Lie derivatives (Eq. 30), Ψ (Eq. 24) and the Sontag gain p (Eq. 23) at one state.
///
/// For finite inputs and valid parameters no field is NaN and `p` is finite (saturated
/// at `f64::MAX` when the exact value exceeds the f64 range). `lf_v`, `psi` (quadratic
/// in x) and `lg_v`, `ld1_v`, `ld2_v` (linear in x) may overflow to ±inf only if the
/// exact value does (|x| beyond ~1e154 resp. ~1e306).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LieDerivatives {
    /// LfV = 2x1x2 + x2² + (x1+x2)(-(K1/M)x1 - (C1/M)x2).
    pub lf_v: f64,
    /// LgV = -(x1+x2)·tanh{[(x2-w2) + λ1(x1-w1)]λ2}/M.
    pub lg_v: f64,
    /// Ld1V = (x1+x2)K1/M.
    pub ld1_v: f64,
    /// Ld2V = (x1+x2)C1/M.
    pub ld2_v: f64,
    /// Ψ = LfV + |Ld1V|Δ1 + |Ld2V|Δ2 (Eq. 24).
    pub psi: f64,
    /// p of Eq. 23 (>= 0; 0 when LgV = 0).
    pub p: f64,
}

/// Lie derivatives, Ψ and p at the measured state (Eqs. 23, 24, 30).
///
/// `params` are assumed valid (see [`RclfParams::validate`]); `m` should be finite.
pub fn lie_derivatives(params: &RclfParams, m: &Measured) -> LieDerivatives {
    evaluate(params, m).0
}

impl RclfParams {
    /// Checks the ranges documented on the fields; the error names the field.
    pub fn validate(&self) -> Result<(), crate::ControlError> {
        use crate::ControlError::InvalidParameter;
        let checks: [(&'static str, f64, bool, &'static str); 6] = [
            ("k1", self.k1, self.k1.is_finite() && self.k1 >= 0.0, "finite, >= 0 N/m"),
            ("c1", self.c1, self.c1.is_finite() && self.c1 >= 0.0, "finite, >= 0 N*s/m"),
            ("total_mass", self.total_mass, self.total_mass.is_finite() && self.total_mass > 0.0, "finite, > 0 kg"),
            ("lambda1", self.lambda1, self.lambda1.is_finite(), "finite (1/s)"),
            ("lambda2", self.lambda2, self.lambda2.is_finite() && self.lambda2 > 0.0, "finite, > 0 s/m"),
            ("delta_gain", self.delta_gain, self.delta_gain.is_finite() && self.delta_gain >= 0.0, "finite, >= 0"),
        ];
        for (name, value, ok, allowed) in checks {
            if !ok {
                return Err(InvalidParameter { name, value, allowed });
            }
        }
        Ok(())
    }
}

/// Shared evaluation: the Lie derivatives plus u_p (Eq. 22), both robust.
pub(crate) fn evaluate(params: &RclfParams, m: &Measured) -> (LieDerivatives, f64) {
    let (x1, x2) = (m.seat_position, m.seat_velocity);
    let sigma = x1.abs().max(x2.abs());
    if sigma == 0.0 || !sigma.is_finite() {
        if sigma == 0.0 {
            // x = 0: V, all Lie derivatives, Ψ and LgV vanish; p = 0 by Eq. 23.
            return (LieDerivatives::default(), 0.0);
        }
        // Non-finite input: propagate plainly (callers validate first).
        return plain(params, m);
    }
    let k = exponent(sigma);
    let (y1, y2) = (ldexp(x1, -k), ldexp(x2, -k));
    let km = params.k1 / params.total_mass;
    let cm = params.c1 / params.total_mass;
    let s = y1 + y2;
    let lf = 2.0 * y1 * y2 + y2 * y2 + s * (-km * y1 - cm * y2);
    let ld1 = s * km;
    let ld2 = s * cm;
    let delta = params.delta_gain * (y1.abs() + y2.abs());
    let psi = lf + ld1.abs() * delta + ld2.abs() * delta;
    let th = tanh_switch(params, m);
    let lg = -s * th / params.total_mass;
    let gain = sontag_gain(psi, lg);
    let u_p = saturate(ldexp(gain.u_p, k));
    let out = LieDerivatives {
        lf_v: ldexp(lf, 2 * k),
        lg_v: ldexp(lg, k),
        ld1_v: ldexp(ld1, k),
        ld2_v: ldexp(ld2, k),
        psi: ldexp(psi, 2 * k),
        p: gain.p,
    };
    (out, u_p)
}

/// tanh{[(x2-w2) + λ1(x1-w1)]λ2}, with the bracket evaluated on inputs scaled by a
/// power of two so that huge inputs give ±1 instead of NaN.
fn tanh_switch(params: &RclfParams, m: &Measured) -> f64 {
    let big = m.seat_position.abs().max(m.seat_velocity.abs()).max(m.floor_position.abs()).max(m.floor_velocity.abs());
    if big == 0.0 {
        return 0.0;
    }
    let k = exponent(big);
    let (x1, x2) = (ldexp(m.seat_position, -k), ldexp(m.seat_velocity, -k));
    let (w1, w2) = (ldexp(m.floor_position, -k), ldexp(m.floor_velocity, -k));
    let bracket = (x2 - w2) + params.lambda1 * (x1 - w1);
    ldexp(bracket * params.lambda2, k).tanh()
}

/// The unscaled formulas, for non-finite inputs only.
fn plain(params: &RclfParams, m: &Measured) -> (LieDerivatives, f64) {
    let (x1, x2, w1, w2) = (m.seat_position, m.seat_velocity, m.floor_position, m.floor_velocity);
    let mm = params.total_mass;
    let s = x1 + x2;
    let lf = 2.0 * x1 * x2 + x2 * x2 + s * (-(params.k1 / mm) * x1 - (params.c1 / mm) * x2);
    let lg = -s * (((x2 - w2) + params.lambda1 * (x1 - w1)) * params.lambda2).tanh() / mm;
    let ld1 = s * params.k1 / mm;
    let ld2 = s * params.c1 / mm;
    let delta = params.delta_gain * (x1.abs() + x2.abs());
    let psi = lf + ld1.abs() * delta + ld2.abs() * delta;
    let g = sontag_gain(psi, lg);
    (LieDerivatives { lf_v: lf, lg_v: lg, ld1_v: ld1, ld2_v: ld2, psi, p: g.p }, g.u_p)
}

/// Clamps ±inf to ±f64::MAX (NaN passes through).
pub(crate) fn saturate(v: f64) -> f64 {
    if v == f64::INFINITY {
        f64::MAX
    } else if v == f64::NEG_INFINITY {
        -f64::MAX
    } else {
        v
    }
}

/// floor(log2|v|) for finite non-zero v (subnormals included).
fn exponent(v: f64) -> i32 {
    let bits = v.abs().to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32;
    if e == 0 {
        let mant = bits & ((1u64 << 52) - 1);
        (63 - mant.leading_zeros() as i32) - 1074
    } else {
        e - 1023
    }
}

/// v·2^n, exact unless the result over- or underflows.
fn ldexp(mut v: f64, mut n: i32) -> f64 {
    // 2^e for e in [-1022, 1023] is a normal f64 built from its bits.
    let pow2 = |e: i32| f64::from_bits(((e + 1023) as u64) << 52);
    while n > 1000 {
        v *= pow2(1000);
        n -= 1000;
    }
    while n < -1000 {
        v *= pow2(-1000);
        n += 1000;
    }
    v * pow2(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponent_and_ldexp_are_exact() {
        for v in [1.0, 1.5, 3.0, 1e300, 1e-300, 5e-324, f64::MAX, f64::MIN_POSITIVE, 0.1] {
            let k = exponent(v);
            let y = ldexp(v, -k);
            assert!((1.0..2.0).contains(&y), "v={v} k={k} y={y}");
            assert_eq!(ldexp(y, k), v);
        }
    }
}
