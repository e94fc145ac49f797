//! The seat's two-state Kalman filter: state (z1, ż1), input z̈1 (the seat accelerometer), measured
//! z1 (floor estimate + stroke).

/// Position and velocity `h` s on from (z, v), the acceleration going linearly from `a_from` to
/// `a_to` (exact for such an acceleration): the floor's integration and the seat filter's
/// prediction.
pub(crate) fn kinematics(z: f64, v: f64, a_from: f64, a_to: f64, h: f64) -> (f64, f64) {
    (z + h * v + h * h * (2.0 * a_from + a_to) / 6.0, v + 0.5 * (a_from + a_to) * h)
}

/// (z1, ż1) with covariance P.
#[derive(Debug, Clone)]
pub struct SeatFilter {
    time: f64,
    x: [f64; 2],
    p: [[f64; 2]; 2],
}

impl SeatFilter {
    /// At impact: z1 = 0, ż1 = v0 (the seat moves with the floor before impact), P from the
    /// stroke noise and the light gate's order of error.
    pub fn new(v0: f64, stroke_noise: f64) -> Self {
        SeatFilter { time: 0.0, x: [0.0, v0], p: [[stroke_noise * stroke_noise, 0.0], [0.0, 0.02 * 0.02]] }
    }

    pub fn position(&self) -> f64 {
        self.x[0]
    }

    pub fn velocity(&self) -> f64 {
        self.x[1]
    }

    /// To time `t` with the acceleration going linearly from `a_from` to `a_to`; `q` is the
    /// input's noise density ((m/s²)/√Hz): continuous white acceleration noise adds
    /// q² [h³/3, h²/2; h²/2, h] to P.
    pub fn predict(&mut self, t: f64, a_from: f64, a_to: f64, q: f64) {
        let h = t - self.time;
        if h <= 0.0 {
            return;
        }
        let (z, v) = kinematics(self.x[0], self.x[1], a_from, a_to, h);
        self.x = [z, v];
        let p = self.p;
        // F P F' with F = [1 h; 0 1].
        let p00 = p[0][0] + h * (p[0][1] + p[1][0]) + h * h * p[1][1];
        let p01 = p[0][1] + h * p[1][1];
        let q2 = q * q;
        self.p = [[p00 + q2 * h * h * h / 3.0, p01 + q2 * h * h / 2.0], [p01 + q2 * h * h / 2.0, p[1][1] + q2 * h]];
        self.time = t;
    }

    /// Corrects with a measurement `z` of z1 of standard deviation `r`.
    pub fn correct(&mut self, z: f64, r: f64) {
        let s = self.p[0][0] + r * r;
        let k = [self.p[0][0] / s, self.p[1][0] / s];
        let innovation = z - self.x[0];
        self.x = [self.x[0] + k[0] * innovation, self.x[1] + k[1] * innovation];
        let p = self.p;
        self.p = [[(1.0 - k[0]) * p[0][0], (1.0 - k[0]) * p[0][1]], [p[1][0] - k[1] * p[0][0], p[1][1] - k[1] * p[0][1]]];
    }
}
