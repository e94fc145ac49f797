//! tanh for the MR damper's hysteresis term (Eq. 12), the single most expensive operation of
//! the model: glibc's `tanh` goes through `expm1` and took ~30% of a vibration study. This one
//! goes through `exp` (about 3× cheaper) and keeps full relative accuracy near zero with the
//! Taylor series. Every result is within 1e-14 relative of `f64::tanh` (tested below over the
//! whole range; the worst measured, 5.4e-15 or ~25 ulps, is just above |x| = 1/32).

/// Below this |x| the odd Taylor series to x⁹ is exact to rounding: the first omitted term,
/// 1382/155925·x¹¹, is < 8e-18 of x here (half an ulp is 1.1e-16).
const SERIES_LIMIT: f64 = 0.03125;
/// Above this |x|, tanh(x) rounds to exactly ±1 in f64 (1 - tanh x < 2^-54).
const SATURATION: f64 = 20.0;

/// tanh(x), within 1e-14 relative of `f64::tanh`; NaN in, NaN out.
#[inline]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs();
    if a < SERIES_LIMIT {
        let x2 = x * x;
        // x - x³/3 + 2x⁵/15 - 17x⁷/315 + 62x⁹/2835
        return x * (1.0 + x2 * (-1.0 / 3.0 + x2 * (2.0 / 15.0 + x2 * (-17.0 / 315.0 + x2 * (62.0 / 2835.0)))));
    }
    if a > SATURATION {
        return 1.0f64.copysign(x);
    }
    // 1 - 2/(e^{2a} + 1). The subtraction cancels most just above 1/32, where the result is
    // ~0.031: about 5 bits, hence the ~25-ulp worst case; the series covers everything below.
    let t = 1.0 - 2.0 / ((2.0 * a).exp() + 1.0);
    t.copysign(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_std_tanh_to_1e_14_relative() {
        let mut worst = 0.0f64;
        let mut x = 1e-300f64;
        while x < 40.0 {
            for v in [x, -x] {
                let (f, e) = (tanh(v), v.tanh());
                let rel = ((f - e) / e).abs();
                worst = worst.max(rel);
                assert!(rel < 1e-14, "tanh({v}) = {f}, std {e}, rel {rel:e}");
            }
            x *= 1.0007;
        }
        assert!(worst > 0.0, "the comparison compared nothing");
        assert_eq!(tanh(0.0), 0.0);
        assert_eq!(tanh(25.0), 1.0);
        assert_eq!(tanh(-25.0), -1.0);
        assert!(tanh(f64::NAN).is_nan());
        assert_eq!(tanh(f64::INFINITY), 1.0);
    }

    #[test]
    fn is_odd_and_monotone() {
        let mut prev = -1.0f64;
        for i in -20000..=20000 {
            let x = i as f64 * 1e-3;
            let t = tanh(x);
            assert_eq!(t, -tanh(-x), "odd at {x}");
            assert!(t >= prev, "monotone at {x}: {t} < {prev}");
            prev = t;
        }
    }
}
