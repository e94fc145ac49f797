//! The anti-alias stage: a two-pole Butterworth low-pass, discretised by the bilinear transform
//! with the cutoff pre-warped (so its −3 dB point is exactly `cutoff` at the physics rate).

/// Direct form II transposed biquad.
#[derive(Debug, Clone)]
pub struct Butterworth2 {
    b: [f64; 3],
    a: [f64; 2],
    s: [f64; 2],
}

impl Butterworth2 {
    /// Low-pass at `cutoff` Hz for samples `dt` s apart (`cutoff` < 1/(2 dt)).
    pub fn new(cutoff: f64, dt: f64) -> Self {
        let k = (std::f64::consts::PI * cutoff * dt).tan();
        let q = std::f64::consts::FRAC_1_SQRT_2;
        let norm = 1.0 / (1.0 + k / q + k * k);
        let b0 = k * k * norm;
        Butterworth2 { b: [b0, 2.0 * b0, b0], a: [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm], s: [0.0; 2] }
    }

    /// Starts in the steady state of a constant input `x` (no start-up transient: the DAQ has been
    /// running long before the record).
    pub fn settle(&mut self, x: f64) {
        // Steady state y = x (unit DC gain): s1 = b2 x - a2 y, s0 = b1 x - a1 y + s1.
        let s1 = self.b[2] * x - self.a[1] * x;
        self.s = [self.b[1] * x - self.a[0] * x + s1, s1];
    }

    pub fn filter(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s[0];
        self.s[0] = self.b[1] * x - self.a[0] * y + self.s[1];
        self.s[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gain of the filter at `f` Hz, measured on a long sine after the transient.
    fn gain(f: f64, fc: f64, dt: f64) -> f64 {
        let mut b = Butterworth2::new(fc, dt);
        let n = (20.0 / (f * dt)) as usize;
        let mut peak: f64 = 0.0;
        for i in 0..n {
            let y = b.filter((2.0 * std::f64::consts::PI * f * i as f64 * dt).sin());
            if i > n / 2 {
                peak = peak.max(y.abs());
            }
        }
        peak
    }

    #[test]
    fn butterworth_response() {
        // |H| = 1/sqrt(1 + (f/fc)^4) for the analog prototype; pre-warped, exact at fc.
        let dt = 1e-5;
        assert!((gain(2_000.0, 2_000.0, dt) - std::f64::consts::FRAC_1_SQRT_2).abs() < 2e-3);
        assert!((gain(100.0, 2_000.0, dt) - 1.0).abs() < 1e-3);
        let g = gain(8_000.0, 2_000.0, dt);
        assert!((g - 1.0 / (1.0f64 + 256.0).sqrt()).abs() < 0.01, "{g}");
    }

    #[test]
    fn settled_filter_holds_its_input() {
        let mut b = Butterworth2::new(2_000.0, 1e-4);
        b.settle(9.80665);
        for _ in 0..100 {
            assert!((b.filter(9.80665) - 9.80665).abs() < 1e-12);
        }
    }
}
