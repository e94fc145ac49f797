//! Equations of motion 1-5 with the nonlinear elements of Eqs. 7, 9-13.

use nalgebra::SVector;
use seat_config::{DisplacementOrigin, Gravity, K3Reading, ModelConfig, G};
use serde::{Deserialize, Serialize};

use crate::excitation::FloorMotion;

/// `[z1, z2, z3, z4, z5, ż1, ż2, ż3, ż4, ż5]`, absolute positions (m) from the unloaded start
/// geometry, downward positive.
pub type State = SVector<f64, 10>;

/// The three seat suspensions the paper compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Suspension {
    /// Passive hydraulic damper: K1, C1 = 1100 N·s/m, no yield force.
    Hydraulic,
    /// MR damper with a constant field: C1 = 750 N·s/m, F0 = 1.5 kN.
    PassiveMr,
    /// MR damper whose F0 is the controller's filtered command u_pf.
    SemiActive,
}

impl seat_config::Choice for Suspension {
    const ALL: &'static [Self] = &Suspension::ALL;
    /// The name used on the command line, in JSON and on the wire.
    fn name(self) -> &'static str {
        match self {
            Suspension::Hydraulic => "hydraulic",
            Suspension::PassiveMr => "passive-mr",
            Suspension::SemiActive => "semi-active",
        }
    }
}
seat_config::choice_from_str!(Suspension);

impl Suspension {
    pub const ALL: [Suspension; 3] = [Suspension::Hydraulic, Suspension::PassiveMr, Suspension::SemiActive];

    /// The name used on the command line, in JSON and on the wire.
    pub fn name(self) -> &'static str {
        seat_config::Choice::name(self)
    }

    pub fn from_name(s: &str) -> Option<Self> {
        s.parse().ok()
    }

    /// Whether F0 comes from a controller (only then does the plant wait for commands).
    pub fn is_controlled(self) -> bool {
        self == Suspension::SemiActive
    }
}

/// Every internal force at one instant, N (signs as they enter Eqs. 1-5).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Forces {
    /// K1(z1-z0) + C1(ż1-ż0): coil spring and viscous damping on the seat.
    pub suspension: f64,
    /// F_y of Eq. 12.
    pub yield_force: f64,
    /// F_st of Eq. 13 (0 inside the free travel).
    pub end_stop: f64,
    /// K2t(z2-z1) + C2t(ż2-ż1): cushion + pelvis in series, pushing seat and pelvis apart.
    pub cushion: f64,
    /// K3(z3-z2) + C3(ż3-ż2): the spine between pelvis and upper torso.
    pub spine: f64,
    /// K4(z3-z4) + C4(ż3-ż4): upper torso to viscera.
    pub viscera: f64,
    /// K5(z5-z3) + C5(ż5-ż3): the neck, positive in compression.
    pub neck: f64,
}

/// The model with every constant precomputed, for one suspension.
#[derive(Debug, Clone)]
pub struct Plant {
    pub suspension: Suspension,
    mass: [f64; 5],
    /// 1/M_i: Eqs. 1-5 are evaluated four times per step, and a multiply is much cheaper than
    /// a divide.
    inv_mass: [f64; 5],
    k1: f64,
    c1: f64,
    lambda1: f64,
    lambda2: f64,
    k2c: f64,
    c2c: f64,
    k2_coef: f64,
    /// C2 / (z2 - z1) = 2ζ2·sqrt(M2·k2_coef): Eq. 11 with Eq. 9's K2 needs no square root.
    c2_per_q: f64,
    k3_soft: f64,
    k3_stiff: [f64; 3],
    k3_threshold: f64,
    k3_reading: K3Reading,
    zeta3: f64,
    /// C3 on the soft branch of Eq. 10 (the branch every crash run stays on), precomputed.
    c3_soft: f64,
    k4: f64,
    c4: f64,
    k5: f64,
    c5: f64,
    z_st: f64,
    k_st1: f64,
    k_st3: f64,
    gravity: Gravity,
    /// Stroke z1 - z0 at rest; the controller's states are measured from it (as a rig's
    /// sensors are zeroed with the occupant seated).
    rest_stroke: f64,
    /// The stroke Eq. 12's displacement term is measured from: the rest stroke (reading
    /// `rest`: a damper at rest carries no yield force) or 0 (`free_length`).
    yield_origin: f64,
    /// The reading, and the F0 the suspension holds at rest (the passive MR seat's constant
    /// F0; 0 for the others: Eq. 32 starts the semi-active lag at 0), which under
    /// `free_length` carries part of the weight in the static equilibrium.
    origin: DisplacementOrigin,
    rest_yield_force: f64,
}

impl Plant {
    pub fn new(cfg: &ModelConfig, suspension: Suspension, gravity: Gravity) -> Self {
        let c1 = match suspension {
            Suspension::Hydraulic => cfg.hydraulic.c1,
            Suspension::PassiveMr | Suspension::SemiActive => cfg.mr_damper.c1,
        };
        let mass = [cfg.seat.mass, cfg.pelvis.mass, cfg.upper_torso.mass, cfg.viscera.mass, cfg.head.mass];
        let mut plant = Plant {
            suspension,
            mass,
            inv_mass: mass.map(|m| 1.0 / m),
            k1: cfg.spring.k1,
            c1,
            lambda1: cfg.mr_damper.lambda1,
            lambda2: cfg.mr_damper.lambda2,
            k2c: cfg.cushion.k2c,
            c2c: cfg.cushion.c2c,
            k2_coef: cfg.pelvis.k2_coefficient,
            c2_per_q: 2.0 * cfg.pelvis.zeta * (mass[1] * cfg.pelvis.k2_coefficient).sqrt(),
            k3_soft: cfg.upper_torso.k3_soft,
            k3_stiff: cfg.upper_torso.k3_stiff,
            k3_threshold: cfg.upper_torso.k3_threshold,
            k3_reading: cfg.upper_torso.k3_reading,
            zeta3: cfg.upper_torso.zeta,
            c3_soft: 2.0 * cfg.upper_torso.zeta * (mass[2] * cfg.upper_torso.k3_soft).sqrt(),
            k4: cfg.viscera.k4,
            // Eq. 11 with the constant K4, K5.
            c4: 2.0 * cfg.viscera.zeta * (mass[3] * cfg.viscera.k4).sqrt(),
            k5: cfg.head.k5,
            c5: 2.0 * cfg.head.zeta * (mass[4] * cfg.head.k5).sqrt(),
            z_st: cfg.end_stop.free_travel,
            k_st1: cfg.end_stop.k_linear,
            k_st3: cfg.end_stop.k_cubic,
            gravity,
            rest_stroke: 0.0,
            yield_origin: 0.0,
            origin: cfg.mr_damper.displacement_origin,
            rest_yield_force: if suspension == Suspension::PassiveMr { cfg.mr_damper.passive_yield_force } else { 0.0 },
        };
        if gravity == Gravity::Static {
            plant.rest_stroke = plant.static_equilibrium()[0];
            if plant.origin == DisplacementOrigin::Rest {
                plant.yield_origin = plant.rest_stroke;
            }
        }
        plant
    }

    pub fn masses(&self) -> [f64; 5] {
        self.mass
    }

    pub fn gravity(&self) -> Gravity {
        self.gravity
    }

    /// z1 - z0 at rest (0 without gravity).
    pub fn rest_stroke(&self) -> f64 {
        self.rest_stroke
    }

    /// Pelvis-cushion pair in series (Eqs. 7, 9, 11): force pushing the seat down and the pelvis
    /// up, given q = z2 - z1 and its rate.
    #[inline]
    fn cushion_force(&self, q: f64, qdot: f64) -> f64 {
        if q < 0.0 {
            // Unilateral: the pelvis has lifted off; K2 = 0, so C2 = 0 and both series terms vanish.
            return 0.0;
        }
        let k2 = self.k2_coef * q * q;
        if k2 == 0.0 {
            return 0.0;
        }
        let c2 = self.c2_per_q * q;
        let k2t = k2 * self.k2c / (k2 + self.k2c);
        let c2t = if c2 + self.c2c > 0.0 { c2 * self.c2c / (c2 + self.c2c) } else { 0.0 };
        k2t * q + c2t * qdot
    }

    /// Spine spring-damper of Eq. 10 (in the configured reading): returns K3(z3-z2) + C3(ż3-ż2).
    #[inline]
    fn spine_force(&self, d: f64, ddot: f64) -> f64 {
        // d = z3 - z2: negative when the spine is stretched (upper torso above its rest height).
        let [a, b, c] = self.k3_stiff;
        let stiff = |q: f64| (a + q * (b + q * c)).max(0.0);
        let (k3, spring) = match self.k3_reading {
            K3Reading::StretchSecant => {
                let q = -d;
                let k = if q >= self.k3_threshold { stiff(q) } else { self.k3_soft };
                (k, k * d)
            }
            K3Reading::CompressionSecant => {
                let q = d;
                let k = if q >= self.k3_threshold { stiff(q) } else { self.k3_soft };
                (k, k * d)
            }
            K3Reading::StretchTangent => {
                let q = -d;
                let th = self.k3_threshold;
                if q >= th {
                    let prim = |s: f64| s * (a + s * (b / 2.0 + s * c / 3.0));
                    let stretch = self.k3_soft * th + prim(q) - prim(th);
                    (stiff(q), -stretch)
                } else {
                    (self.k3_soft, self.k3_soft * d)
                }
            }
        };
        let c3 = if k3 == self.k3_soft { self.c3_soft } else { 2.0 * self.zeta3 * (self.mass[2] * k3).sqrt() };
        spring + c3 * ddot
    }

    /// F_y of Eq. 12 for a yield-force magnitude F0.
    #[inline]
    pub fn yield_force(&self, f0: f64, stroke: f64, stroke_rate: f64) -> f64 {
        if f0 == 0.0 {
            return 0.0;
        }
        let x = (stroke_rate + self.lambda1 * (stroke - self.yield_origin)) * self.lambda2;
        // The model's most expensive operation: an exp-based tanh within 1e-14 relative of
        // f64::tanh, exactly ±1 when saturated (|x| > 20), as almost always during a crash.
        f0 * crate::fast_tanh::tanh(x)
    }

    /// F_st of Eq. 13, odd in the stroke: acts at both ends beyond the free travel.
    #[inline]
    pub fn end_stop_force(&self, stroke: f64) -> f64 {
        if stroke.abs() <= self.z_st {
            return 0.0;
        }
        let e = stroke - self.z_st * stroke.signum();
        self.k_st1 * e + self.k_st3 * e * e * e
    }

    /// All internal forces at state y with floor motion `floor` and yield-force magnitude `f0`.
    #[inline]
    pub fn forces(&self, floor: &FloorMotion, y: &State, f0: f64) -> Forces {
        let (z, v) = (y.fixed_rows::<5>(0), y.fixed_rows::<5>(5));
        let stroke = z[0] - floor.position;
        let stroke_rate = v[0] - floor.velocity;
        Forces {
            suspension: self.k1 * stroke + self.c1 * stroke_rate,
            yield_force: self.yield_force(f0, stroke, stroke_rate),
            end_stop: self.end_stop_force(stroke),
            cushion: self.cushion_force(z[1] - z[0], v[1] - v[0]),
            spine: self.spine_force(z[2] - z[1], v[2] - v[1]),
            viscera: self.k4 * (z[2] - z[3]) + self.c4 * (v[2] - v[3]),
            neck: self.k5 * (z[4] - z[2]) + self.c5 * (v[4] - v[2]),
        }
    }

    /// z̈1..z̈5 (Eqs. 1-5), from the forces.
    #[inline]
    pub fn accelerations_from(&self, f: &Forces) -> [f64; 5] {
        let g = if self.gravity == Gravity::Static { G } else { 0.0 };
        let w = &self.inv_mass;
        [
            (-f.suspension + f.cushion - f.yield_force - f.end_stop) * w[0] + g,
            (-f.cushion + f.spine) * w[1] + g,
            (-f.spine - f.viscera + f.neck) * w[2] + g,
            f.viscera * w[3] + g,
            -f.neck * w[4] + g,
        ]
    }

    /// dy/dt from positions/velocities in y and the accelerations a.
    #[inline]
    pub fn derivative_from(y: &State, a: &[f64; 5]) -> State {
        State::from([y[5], y[6], y[7], y[8], y[9], a[0], a[1], a[2], a[3], a[4]])
    }

    /// dy/dt.
    #[inline]
    pub fn derivative(&self, floor: &FloorMotion, y: &State, f0: f64) -> State {
        let a = self.accelerations_from(&self.forces(floor, y, f0));
        Self::derivative_from(y, &a)
    }

    /// The static equilibrium under weight with the floor at z0 = 0: absolute positions z1..z5.
    /// Zero without gravity. Solved from the top (head) down, each spring carrying the weight of
    /// everything above it; the yield force carries none under the reading `rest`, its F0 at
    /// rest at the stroke under `free_length`.
    pub fn static_equilibrium(&self) -> [f64; 5] {
        if self.gravity == Gravity::None {
            return [0.0; 5];
        }
        let w: Vec<f64> = self.mass.iter().map(|m| m * G).collect();
        // Neck: K5(z5 - z3) = W5; viscera: K4(z3 - z4) = -W4.
        let neck = w[4] / self.k5;
        let visc = -w[3] / self.k4;
        // Spine: -(K3(z3-z2)) balances W3 + W4 + W5 on the torso: spine_force(d) = W345.
        let spine = bisect(|d| self.spine_force(d, 0.0) - (w[2] + w[3] + w[4]), -0.5, 0.5);
        // Cushion carries the whole occupant: cushion_force(q) = W2345.
        let q = bisect(|q| self.cushion_force(q, 0.0) - (w[1] + w[2] + w[3] + w[4]), 0.0, 1.0);
        // Spring (and end-stop, should the rest stroke exceed the free travel) carry everything,
        // with the yield force measured from the free length if so read.
        let total: f64 = w.iter().sum();
        let held = |s: f64| match self.origin {
            DisplacementOrigin::Rest => 0.0,
            DisplacementOrigin::FreeLength => self.yield_force(self.rest_yield_force, s, 0.0),
        };
        let s = bisect(|s| self.k1 * s + held(s) + self.end_stop_force(s) - total, 0.0, 1.0);
        let z1 = s;
        let z2 = z1 + q;
        let z3 = z2 + spine;
        [z1, z2, z3, z3 - visc, z3 + neck]
    }

    /// Initial state: Eq. 6 (all at rest in position, all moving with the floor) plus, with
    /// gravity, the static equilibrium positions.
    pub fn initial_state(&self, floor_velocity: f64) -> State {
        let z = self.static_equilibrium();
        State::from([z[0], z[1], z[2], z[3], z[4], floor_velocity, floor_velocity, floor_velocity, floor_velocity, floor_velocity])
    }
}

/// Root of a monotone increasing function on [lo, hi] by bisection to machine precision.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::excitation::Excitation;
    use crate::integrator::rk4_step;

    fn cfg() -> ModelConfig {
        ModelConfig::default()
    }

    #[test]
    fn static_equilibrium_balances_every_mass() {
        let p = Plant::new(&cfg(), Suspension::PassiveMr, Gravity::Static);
        let y = p.initial_state(0.0);
        let a = p.accelerations_from(&p.forces(&FloorMotion::default(), &y, 1500.0));
        for (i, ai) in a.iter().enumerate() {
            assert!(ai.abs() < 1e-9, "mass {} accelerates at {ai}", i + 1);
        }
        // Coil spring carries M g: 76.6 kg * g / 22.6 kN/m = 33.24 mm of stroke.
        assert!((p.rest_stroke() - 76.6 * G / 22600.0).abs() < 1e-12);
    }

    #[test]
    fn free_length_reading_lets_the_yield_force_hold_the_weight_at_rest() {
        let mut c = cfg();
        c.mr_damper.displacement_origin = DisplacementOrigin::FreeLength;
        let p = Plant::new(&c, Suspension::PassiveMr, Gravity::Static);
        let y = p.initial_state(0.0);
        let a = p.accelerations_from(&p.forces(&FloorMotion::default(), &y, 1500.0));
        for (i, ai) in a.iter().enumerate() {
            assert!(ai.abs() < 1e-9, "mass {} accelerates at {ai}", i + 1);
        }
        // K1 s + F0 tanh(λ1 λ2 s) = M g: 22.6 kN/m s + 1.5 kN tanh(487.5 s) = 751.2 N, solved
        // by hand (Newton, 1e-12): s = 1.0847 mm, where the spring alone needs 33.24 mm.
        let (w, f0, k) = (76.6 * G, 1500.0, 7.5 * 65.0);
        let mut s: f64 = 0.001;
        for _ in 0..50 {
            let (f, df) = (22600.0 * s + f0 * (k * s).tanh() - w, 22600.0 + f0 * k / (k * s).cosh().powi(2));
            s -= f / df;
        }
        assert!((p.rest_stroke() - s).abs() < 1e-12 && (s - 1.0847e-3).abs() < 1e-7, "{} vs {s}", p.rest_stroke());
        // The yield force at rest holds all but the spring's share.
        assert!((p.yield_force(1500.0, p.rest_stroke(), 0.0) - (w - 22600.0 * s)).abs() < 1e-6);
        // The hydraulic seat has no yield force: the same equilibrium under both readings.
        let h = |o| {
            let mut c = cfg();
            c.mr_damper.displacement_origin = o;
            Plant::new(&c, Suspension::Hydraulic, Gravity::Static).initial_state(0.0)
        };
        assert_eq!(h(DisplacementOrigin::Rest), h(DisplacementOrigin::FreeLength));
    }

    #[test]
    fn pelvis_lifts_off_without_tension() {
        let p = Plant::new(&cfg(), Suspension::Hydraulic, Gravity::None);
        assert_eq!(p.cushion_force(-0.01, -5.0), 0.0);
        assert_eq!(p.cushion_force(0.0, 3.0), 0.0);
        // q = 1 cm: K2 = 16215 N/m, series with 37.7 kN/m -> 11338.5 N/m -> 113.4 N.
        let k2 = 1.6215e8 * 1e-4;
        let expect = k2 * 37700.0 / (k2 + 37700.0) * 0.01;
        assert!((p.cushion_force(0.01, 0.0) - expect).abs() < 1e-9);
    }

    #[test]
    fn end_stop_is_odd_and_zero_inside_free_travel() {
        let p = Plant::new(&cfg(), Suspension::Hydraulic, Gravity::None);
        assert_eq!(p.end_stop_force(0.0889), 0.0);
        assert_eq!(p.end_stop_force(-0.05), 0.0);
        let f = p.end_stop_force(0.0989);
        assert!((f - (1.2e6 * 0.01 + 5.1e9 * 1e-6)).abs() < 1e-6);
        assert_eq!(p.end_stop_force(-0.0989), -f);
    }

    #[test]
    fn yield_force_resists_stroke_rate() {
        let p = Plant::new(&cfg(), Suspension::PassiveMr, Gravity::None);
        assert!((p.yield_force(1500.0, 0.0, 1.0) - 1500.0).abs() < 1e-6);
        assert!((p.yield_force(1500.0, 0.0, -1.0) + 1500.0).abs() < 1e-6);
        // Hysteresis: at zero velocity the displacement term sets the sign.
        assert!(p.yield_force(1500.0, 0.001, 0.0) > 0.0);
        // The saturated fast path is bit-identical to tanh.
        for v in [0.2, 0.3, 0.31, 0.5, 3.0, -0.31, -7.0] {
            let exact = 1500.0 * ((v + 7.5 * 0.0) * 65.0f64).tanh();
            assert_eq!(p.yield_force(1500.0, 0.0, v).to_bits(), exact.to_bits(), "at {v} m/s");
        }
    }

    #[test]
    fn free_vibration_decays() {
        // Displace the seated occupant from equilibrium and let go: mechanical energy about the
        // equilibrium must fall (every damper dissipates; the MR force only opposes the motion).
        for s in Suspension::ALL {
            let p = Plant::new(&cfg(), s, Gravity::Static);
            let mut y = p.initial_state(0.0);
            y[0] += 0.02;
            y[1] += 0.02;
            let floor = Excitation::Sinusoid { amplitude: 0.0, frequency: 1.0 };
            let energy = |y: &State| {
                let m = p.masses();
                (0..5).map(|i| 0.5 * m[i] * y[5 + i] * y[5 + i]).sum::<f64>()
            };
            let dt = 5e-5;
            let mut t = 0.0;
            let mut peak_late = 0.0f64;
            for k in 0..(4.0 / dt) as usize {
                y = rk4_step(&p, &floor, t, &y, dt, 1500.0 * (s != Suspension::Hydraulic) as u8 as f64);
                t += dt;
                if k as f64 * dt > 3.0 {
                    peak_late = peak_late.max(energy(&y));
                }
            }
            // Started with ~0 kinetic energy and 2 cm of extra stroke; after 3 s every velocity is
            // tiny: kinetic energy below 1e-6 J.
            assert!(peak_late < 1e-6, "{s:?}: kinetic energy {peak_late} J after 3 s");
        }
    }

    #[test]
    fn rigid_drop_conserves_momentum_before_contact() {
        // A floor that keeps moving at v0 (no pulse yet): nothing is strained, every body keeps v0.
        let p = Plant::new(&cfg(), Suspension::PassiveMr, Gravity::None);
        let floor = Excitation::HalfSine { sink_rate: 6.71, duration: 1e9 };
        let mut y = p.initial_state(6.71);
        let m = p.masses();
        let momentum = |y: &State| (0..5).map(|i| m[i] * y[5 + i]).sum::<f64>();
        let p0 = momentum(&y);
        let mut t = 0.0;
        for _ in 0..100 {
            y = rk4_step(&p, &floor, t, &y, 1e-5, 1500.0);
            t += 1e-5;
        }
        // Over 1 ms the floor has slowed by 6.71*(1-cos(π·1e-3/1e9))/2 ≈ 0: no force has acted.
        assert!((momentum(&y) - p0).abs() < 1e-9 * p0);
    }

    #[test]
    fn k3_readings_agree_below_threshold() {
        let mut c = cfg();
        let base = Plant::new(&c, Suspension::Hydraulic, Gravity::None);
        for r in [K3Reading::CompressionSecant, K3Reading::StretchTangent] {
            c.upper_torso.k3_reading = r;
            let p = Plant::new(&c, Suspension::Hydraulic, Gravity::None);
            for d in [-0.03, -0.01, 0.0, 0.01, 0.03] {
                assert!((p.spine_force(d, 0.1) - base.spine_force(d, 0.1)).abs() < 1e-9, "{r:?} at {d}");
            }
        }
        // Above the threshold the stretch reading jumps to the stiff branch (secant): at q = 5 cm
        // K3 = 3.78e6 + 1.09e7*0.05 - 2.69e7*0.0025 = 4.25775e6 N/m.
        let f = base.spine_force(-0.05, 0.0);
        assert!((f + 4.25775e6 * 0.05).abs() < 1e-6, "{f}");
    }
}
