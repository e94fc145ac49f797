//! The reference laws (skyhook, groundhook, soft landing): hand-computed values, the on/off
//! conditions, the controller chain, validation, serde and selection by name.
//!
//! Defaults: Table 1 (K1 = 22.6 kN/m, C1 = 750 N·s/m, M = 13.5+29+21.8+6.8+5.5 = 76.6 kg),
//! free travel 0.0889 m, margin 0.9 (S_use = 0.08001 m). Expected values are worked out in the
//! comments; the long decimals were checked with exact rational arithmetic on the f64 inputs
//! (Python `fractions`).

use mr_control::*;
use seat_config::ModelConfig;

fn meas(x1: f64, x2: f64, w1: f64, w2: f64) -> Measured {
    Measured { seat_position: x1, seat_velocity: x2, floor_position: w1, floor_velocity: w2 }
}

#[track_caller]
fn rel(got: f64, want: f64, tol: f64) {
    assert!(((got - want) / want).abs() <= tol, "got {got:e}, want {want:e} (rel tol {tol:e})");
}

/// Negates every coordinate: the same motion described with upward positive.
fn flipped(m: &Measured) -> Measured {
    meas(-m.seat_position, -m.seat_velocity, -m.floor_position, -m.floor_velocity)
}

// ---------------------------------------------------------------- skyhook

#[test]
fn skyhook_hand_values_and_switching() {
    let p = SkyhookParams { c_sky: 2500.0 };
    // ż1 = 5, ż0 = 2: ż1·(ż1-ż0) = 15 > 0 → on, F0 = 2500·5.
    assert_eq!(skyhook_force(&p, &meas(0.01, 5.0, 0.0, 2.0)), 12500.0);
    // ż1 = -0.3, ż0 = 0.2: (-0.3)·(-0.5) = 0.15 > 0 → on, F0 = 2500·0.3 = 750 (rounding of 0.3).
    rel(skyhook_force(&p, &meas(0.0, -0.3, 0.0, 0.2)), 750.0, 1e-15);
    // ż1 = 5, ż0 = 6: 5·(-1) < 0 → off (the damper would push the seat down harder).
    assert_eq!(skyhook_force(&p, &meas(0.0, 5.0, 0.0, 6.0)), 0.0);
    // ż1 = -1, ż0 = -3: (-1)·(2) < 0 → off.
    assert_eq!(skyhook_force(&p, &meas(0.0, -1.0, 0.0, -3.0)), 0.0);
    // Boundaries: no seat velocity, or no relative velocity → off.
    assert_eq!(skyhook_force(&p, &meas(0.0, 0.0, 0.0, 1.0)), 0.0);
    assert_eq!(skyhook_force(&p, &meas(0.0, 2.0, 0.0, 2.0)), 0.0);
    // The sign test survives products that would underflow (1e-200·1e-200 = 0 in f64) or overflow.
    assert!(skyhook_on(&meas(0.0, 1e-200, 0.0, -1e-200)));
    assert!(skyhook_on(&meas(0.0, 1e200, 0.0, -1e200)));
    assert_eq!(skyhook_force(&SkyhookParams { c_sky: 1e10 }, &meas(0.0, f64::MAX, 0.0, -1.0)), f64::MAX);
    // Upward positive gives the same command.
    for m in [meas(0.01, 5.0, 0.0, 2.0), meas(0.0, -0.3, 0.0, 0.2), meas(0.0, 5.0, 0.0, 6.0)] {
        assert_eq!(skyhook_force(&p, &flipped(&m)), skyhook_force(&p, &m));
    }
}

#[test]
fn skyhook_default_is_the_critical_damping_and_saturates_at_the_sink_rate() {
    // 2·√(22600·76.6) = 2·√1731160 = 2631.4710714731...
    let p = SkyhookParams::default();
    rel(p.c_sky, 2631.471071473141, 1e-12);
    assert_eq!(SkyhookParams::from_model(&ModelConfig::default()), p);
    // F_max = 1.5 kN is reached at |ż1| = 1500/2631.47 = 0.5700 m/s, so a seat sinking at the
    // paper's 6.71 m/s (floor stopped) is commanded F_max, and at 0.5 m/s it is not yet.
    let mut c = Controller::new(ControllerParams { law: ControlLaw::Skyhook(p), ..Default::default() }).unwrap();
    assert_eq!(c.step(0.0, &meas(0.0, 6.71, 0.0, 0.0)).unwrap().desired_force, 1500.0);
    rel(c.step(0.0, &meas(0.0, 0.5, 0.0, 0.0)).unwrap().desired_force, 1315.7355357365705, 1e-12);
}

// ---------------------------------------------------------------- groundhook

#[test]
fn groundhook_hand_values_and_switching() {
    let p = GroundhookParams::default();
    assert_eq!(p.on_force, None);
    let f_max = 1500.0;
    // ż0 = 3 (floor moving down), ż1 = 2: v = -1, -ż0·v = 3 > 0 → on.
    assert_eq!(groundhook_force(&p, f_max, &meas(0.0, 2.0, 0.0, 3.0)), f_max);
    // ż0 = -1 (floor moving up), ż1 = 0.5: v = 1.5, -ż0·v = 1.5 > 0 → on.
    assert_eq!(groundhook_force(&p, f_max, &meas(0.0, 0.5, 0.0, -1.0)), f_max);
    // Crash: floor still sinking (ż0 = 3) and overtaken by the seat (ż1 = 6.71): -3·3.71 < 0 → off.
    assert_eq!(groundhook_force(&p, f_max, &meas(0.02, 6.71, 0.0, 3.0)), 0.0);
    // ż0 = -1, ż1 = -2: v = -1, -(-1)(-1) < 0 → off.
    assert_eq!(groundhook_force(&p, f_max, &meas(0.0, -2.0, 0.0, -1.0)), 0.0);
    // Floor at rest, or no relative motion → off.
    assert_eq!(groundhook_force(&p, f_max, &meas(0.0, 6.71, 0.0, 0.0)), 0.0);
    assert_eq!(groundhook_force(&p, f_max, &meas(0.0, 2.0, 0.0, 2.0)), 0.0);
    // An explicit on_force.
    let q = GroundhookParams { on_force: Some(800.0) };
    assert_eq!(groundhook_force(&q, f_max, &meas(0.0, 2.0, 0.0, 3.0)), 800.0);
    assert_eq!(groundhook_force(&q, f_max, &meas(0.0, 6.71, 0.0, 3.0)), 0.0);
    // Sign test robust to under/overflow of the product.
    assert!(groundhook_on(&meas(0.0, -1e-200, 0.0, 1e-200)));
    assert!(!groundhook_on(&meas(0.0, 1e300, 0.0, 1e-300)));
    // "On" means the damper's force on the floor opposes the floor's velocity. Eq. 12 on the
    // floor (reaction of the force on the seat), at zero stroke: C1·v + F0·tanh(λ2·v).
    for m in [meas(0.0, 2.0, 0.0, 3.0), meas(0.0, 0.5, 0.0, -1.0), meas(0.0, 6.71, 0.0, 3.0), meas(0.0, -2.0, 0.0, -1.0)] {
        let v = m.seat_velocity - m.floor_velocity;
        let on_floor = 750.0 * v + 1500.0 * (65.0 * v).tanh();
        assert_eq!(groundhook_on(&m), on_floor * m.floor_velocity < 0.0, "{m:?}");
        assert_eq!(groundhook_on(&flipped(&m)), groundhook_on(&m), "{m:?}");
    }
}

// ---------------------------------------------------------------- soft landing

#[test]
fn soft_landing_hand_values() {
    let p = SoftLandingParams::default();
    assert_eq!((p.total_mass, p.k1, p.c1, p.free_travel, p.margin), (76.6, 22600.0, 750.0, 0.0889, 0.9));
    rel(p.usable_stroke(), 0.08001, 1e-15);
    // s = 0.05 - 0.03 = 0.02, v = 6 - 1 = 5, r = 0.08001 - 0.02 = 0.06001:
    // 76.6·25/(2·0.06001) - 22600·0.02 - 750·5 = 15955.674054324... - 452 - 3750 = 11753.674054324...
    rel(soft_landing_force(&p, &meas(0.05, 6.0, 0.03, 1.0)), 11753.674054324278, 1e-9);
    // Extended stroke helps: s = -0.01, v = 2, r = 0.09001:
    // 76.6·4/0.18002 + 226 - 1500 = 1702.0331074325... - 1274 = 428.0331074325...
    rel(soft_landing_force(&p, &meas(-0.01, 3.0, 0.0, 1.0)), 428.0331074325072, 1e-9);
    // Almost at the end: s = 0.08, v = 0.5, r = 1e-5: 76.6·0.25/2e-5 - 1808 - 375 = 955317 (r is
    // a difference of nearly equal numbers: S_use's rounding leaves ~1e-12 relative).
    rel(soft_landing_force(&p, &meas(0.08, 0.5, 0.0, 0.0)), 955316.9999993849, 1e-9);
    // The spring alone stops it in time: s = 0.07, v = 0.1, r = 0.01001:
    // 76.6·0.01/0.02002 - 1582 - 75 = 38.2617... - 1657 = -1618.738... (negative, clipped to 0).
    rel(soft_landing_force(&p, &meas(0.07, 0.1, 0.0, 0.0)), -1618.7382617382618, 1e-9);
    // The paper's impact (s = 0, v = 6.71): 76.6·45.0241/0.16002 - 5032.5 = 16520.09 N ≫ F_max.
    rel(soft_landing_force(&p, &meas(0.0, 6.71, 0.0, 0.0)), 16520.0938007749, 1e-9);
    // margin and the model's parameters enter: margin 0.5 → S_use = 0.04445, s = 0.02, v = 5:
    // 76.6·25/0.0489 - 452 - 3750 = 39161.554192229... - 4202 = 34959.554192229...
    let half = SoftLandingParams { margin: 0.5, ..p };
    rel(soft_landing_force(&half, &meas(0.05, 6.0, 0.03, 1.0)), 34959.55419222904, 1e-9);
}

#[test]
fn soft_landing_branches() {
    let p = SoftLandingParams::default();
    // v <= 0 (extending or at rest relative to the floor) → 0, wherever the stroke is.
    for m in [meas(0.05, 1.0, 0.0, 1.0), meas(0.05, 0.5, 0.0, 1.0), meas(0.2, -3.0, 0.0, 0.0), meas(0.0, 0.0, 0.0, 0.0)] {
        assert_eq!(soft_landing_force(&p, &m), 0.0, "{m:?}");
    }
    // v > 0 and no usable stroke left (r <= 0): as much as possible; F_max after the clip.
    for m in [meas(p.usable_stroke(), 0.1, 0.0, 0.0), meas(0.085, 1.0, 0.0, 0.0), meas(5.0, 1e-9, 0.0, 0.0)] {
        assert_eq!(soft_landing_force(&p, &m), f64::MAX, "{m:?}");
        let mut c = Controller::new(ControllerParams { law: ControlLaw::SoftLanding(p), ..Default::default() }).unwrap();
        assert_eq!(c.step(0.0, &m).unwrap().desired_force, 1500.0);
    }
    // Continuous into that branch: just before the end the force is already huge.
    assert!(soft_landing_force(&p, &meas(p.usable_stroke() - 1e-12, 0.1, 0.0, 0.0)) > 1e9);
    // With more stroke left (same v) less force is needed.
    let forces: Vec<f64> = [0.0, 0.02, 0.04, 0.06, 0.079].iter().map(|&s| soft_landing_force(&p, &meas(s, 3.0, 0.0, 0.0))).collect();
    assert!(forces.windows(2).all(|w| w[0] < w[1]), "{forces:?}");
}

/// Applied continuously (no clip, no lag) on the reduced model with the floor at rest,
/// M·s̈ = -K1·s - C1·v - F0, the law decelerates at the constant v0²/(2·S_use) and stops the
/// stroke at S_use: the formula's signs and terms are those of the model.
#[test]
fn soft_landing_stops_the_stroke_at_the_usable_end() {
    let p = SoftLandingParams::default();
    let (m, k1, c1) = (p.total_mass, p.k1, p.c1);
    let accel = |s: f64, v: f64| -> f64 {
        let f0 = soft_landing_force(&p, &meas(s, v, 0.0, 0.0));
        (-k1 * s - c1 * v - f0) / m
    };
    let v0 = 3.0;
    let want = -v0 * v0 / (2.0 * p.usable_stroke());
    let (mut s, mut v, dt) = (0.0, v0, 1e-6);
    let mut peak = 0.0f64;
    while v > 0.0 {
        let a = accel(s, v);
        // Constant deceleration over the first 99.9 % of the usable stroke (at the very end r is
        // a difference of nearly equal numbers and the step's error dominates).
        if s < 0.999 * p.usable_stroke() {
            rel(a, want, 1e-9);
        }
        // RK4 on (s, v).
        let (k1s, k1v) = (v, a);
        let (k2s, k2v) = (v + 0.5 * dt * k1v, accel(s + 0.5 * dt * k1s, v + 0.5 * dt * k1v));
        let (k3s, k3v) = (v + 0.5 * dt * k2v, accel(s + 0.5 * dt * k2s, v + 0.5 * dt * k2v));
        let (k4s, k4v) = (v + dt * k3v, accel(s + dt * k3s, v + dt * k3v));
        s += dt / 6.0 * (k1s + 2.0 * k2s + 2.0 * k3s + k4s);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        peak = peak.max(s);
    }
    // Stops at S_use: the stroke at v = 0 is within 1e-9 m (1 ppm of the usable stroke).
    assert!((peak - p.usable_stroke()).abs() < 1e-9, "peak stroke {peak} vs S_use {}", p.usable_stroke());
}

#[test]
fn soft_landing_extremes_stay_finite() {
    let p = SoftLandingParams::default();
    // s = -inf and v = +inf saturate to ∓MAX; r = MAX, so v/(2r) = 0 and M·v = inf: inf·0. Resolved
    // by logarithms: K1·|s| = 22600·MAX dominates C1·v = 750·MAX (and decel = 38.3·MAX) → +MAX.
    assert_eq!(soft_landing_force(&p, &meas(-f64::MAX, f64::MAX, f64::MAX, -f64::MAX)), f64::MAX);
    // decel = 76.6·1e400/0.16 overflows on its own (no inf - inf) → +MAX.
    assert_eq!(soft_landing_force(&p, &meas(0.0, 1e200, 0.0, 0.0)), f64::MAX);
    // Huge but representable: 76.6·1e300/2 + 22600·1e300 - 750·1e300 = 2.18883e304, no saturation.
    rel(soft_landing_force(&p, &meas(-1e300, 1e300, 0.0, 0.0)), 2.18883e304, 1e-12);
    // inf - inf with either sign winning (M = 1 kg, C1 = 1e160 N·s/m, v = 1e200 m/s):
    let q = SoftLandingParams { c1: 1e160, total_mass: 1.0, ..p };
    // r = 5e49: decel = 1e400/1e50 = 1e350 < viscous = 1e360 → -MAX.
    assert_eq!(soft_landing_force(&q, &meas(-5e49, 1e200, 0.0, 0.0)), -f64::MAX);
    // r = 0.08001: decel = 1e400/0.16 = 6e400 > viscous = 1e360 → +MAX.
    assert_eq!(soft_landing_force(&q, &meas(0.0, 1e200, 0.0, 0.0)), f64::MAX);
}

// ---------------------------------------------------------------- the controller chain

#[test]
fn new_laws_run_through_clip_and_lag() {
    let tau = 0.01;
    let cases = [
        (ControlLaw::Skyhook(SkyhookParams { c_sky: 100.0 }), meas(0.0, 5.0, 0.0, 2.0), 500.0),
        (ControlLaw::Skyhook(SkyhookParams::default()), meas(0.0, 5.0, 0.0, 2.0), 1500.0),
        (ControlLaw::Groundhook(GroundhookParams::default()), meas(0.0, 2.0, 0.0, 3.0), 1500.0),
        (ControlLaw::Groundhook(GroundhookParams { on_force: Some(600.0) }), meas(0.0, 2.0, 0.0, 3.0), 600.0),
        (ControlLaw::SoftLanding(SoftLandingParams::default()), meas(0.05, 6.0, 0.03, 1.0), 1500.0),
        (ControlLaw::SoftLanding(SoftLandingParams::default()), meas(0.07, 0.1, 0.0, 0.0), 0.0),
    ];
    for (law, m, desired) in cases {
        let mut c = Controller::new(ControllerParams { law, f_max: 1500.0, tau }).unwrap();
        // First step: u_pf(t0) = 0 (Eq. 32's initial condition), as for the RCLF law.
        assert_eq!(c.step(0.0, &m).unwrap(), YieldForceOutput { desired_force: desired, yield_force: 0.0 }, "{law:?}");
        let o = c.step(0.001, &m).unwrap();
        assert_eq!(o.desired_force, desired);
        let want = desired * (1.0 - (-0.1f64).exp());
        assert!((o.yield_force - want).abs() <= 1e-12 * desired.max(1.0), "{law:?}: {} vs {want}", o.yield_force);
        assert_eq!(c.lag_output(), o.yield_force);
    }
}

#[test]
fn new_laws_refuse_non_finite_measurements_and_backwards_time() {
    let good = meas(0.05, 6.0, 0.03, 1.0);
    for law in ["skyhook", "groundhook", "soft_landing"].map(|n| ControlLaw::from_name(n, &ModelConfig::default()).unwrap()) {
        let mut c = Controller::new(ControllerParams { law, ..Default::default() }).unwrap();
        c.step(0.0, &good).unwrap();
        let y = c.step(0.001, &good).unwrap();
        for (i, field) in ["seat_position", "seat_velocity", "floor_position", "floor_velocity"].iter().enumerate() {
            let mut v = [good.seat_position, good.seat_velocity, good.floor_position, good.floor_velocity];
            v[i] = f64::NAN;
            let e = c.step(0.002, &meas(v[0], v[1], v[2], v[3])).unwrap_err();
            assert!(matches!(e, ControlError::NonFinite { field: f, .. } if f == *field), "{law:?}: {e:?}");
        }
        assert_eq!(c.step(0.0005, &good).unwrap_err(), ControlError::TimeWentBackwards { previous: 0.001, now: 0.0005 });
        assert_eq!((c.last_time(), c.lag_output()), (Some(0.001), y.yield_force));
    }
}

// ---------------------------------------------------------------- validation

#[test]
fn validation_names_the_field_and_range() {
    let base = ControllerParams::default();
    let sl = |f: fn(&mut SoftLandingParams)| {
        let mut p = SoftLandingParams::default();
        f(&mut p);
        ControllerParams { law: ControlLaw::SoftLanding(p), ..base }
    };
    let sky = |c_sky| ControllerParams { law: ControlLaw::Skyhook(SkyhookParams { c_sky }), ..base };
    let gh = |f| ControllerParams { law: ControlLaw::Groundhook(GroundhookParams { on_force: Some(f) }), ..base };
    let cases: Vec<(ControllerParams, &str, &str)> = vec![
        (sky(-1.0), "skyhook.c_sky", "finite, >= 0 N*s/m"),
        (sky(f64::NAN), "skyhook.c_sky", "finite, >= 0 N*s/m"),
        (sky(f64::INFINITY), "skyhook.c_sky", "finite, >= 0 N*s/m"),
        (gh(-1.0), "groundhook.on_force", "finite, in [0, f_max] N"),
        (gh(1500.1), "groundhook.on_force", "finite, in [0, f_max] N"),
        (gh(f64::NAN), "groundhook.on_force", "finite, in [0, f_max] N"),
        (gh(f64::INFINITY), "groundhook.on_force", "finite, in [0, f_max] N"),
        (sl(|p| p.total_mass = 0.0), "soft_landing.total_mass", "finite, > 0 kg"),
        (sl(|p| p.total_mass = f64::INFINITY), "soft_landing.total_mass", "finite, > 0 kg"),
        (sl(|p| p.k1 = -1.0), "soft_landing.k1", "finite, >= 0 N/m"),
        (sl(|p| p.c1 = f64::NAN), "soft_landing.c1", "finite, >= 0 N*s/m"),
        (sl(|p| p.free_travel = 0.0), "soft_landing.free_travel", "finite, > 0 m"),
        (sl(|p| p.free_travel = f64::INFINITY), "soft_landing.free_travel", "finite, > 0 m"),
        (sl(|p| p.margin = 0.0), "soft_landing.margin", "finite, in (0, 1]"),
        (sl(|p| p.margin = 1.0 + f64::EPSILON), "soft_landing.margin", "finite, in (0, 1]"),
        (sl(|p| p.margin = f64::NAN), "soft_landing.margin", "finite, in (0, 1]"),
        (sl(|p| p.margin = f64::INFINITY), "soft_landing.margin", "finite, in (0, 1]"),
    ];
    for (params, name, allowed) in cases {
        let err = Controller::new(params).unwrap_err();
        assert!(matches!(err, ControlError::InvalidParameter { name: n, allowed: a, .. } if n == name && a == allowed), "{err:?}");
        let msg = err.to_string();
        assert!(msg.contains(name) && msg.contains(allowed), "{msg}");
    }
    // The edges that are allowed; on_force is checked against this controller's f_max.
    let ok = [
        sky(0.0),
        gh(0.0),
        gh(1500.0),
        ControllerParams { f_max: 2000.0, ..gh(2000.0) },
        sl(|p| {
            p.margin = 1.0;
            p.k1 = 0.0;
            p.c1 = 0.0;
        }),
        sl(|p| p.margin = 1e-9),
    ];
    for p in ok {
        assert_eq!(Controller::new(p).unwrap().params(), &p);
    }
    assert!(Controller::new(ControllerParams { f_max: 1000.0, ..gh(1500.0) }).is_err());
}

// ---------------------------------------------------------------- serde and names

#[test]
fn serde_from_toml_and_round_trip() {
    let law = |text: &str| toml::from_str::<ControllerParams>(text).map(|p| p.law);
    assert_eq!(law("[law]\ntype = \"skyhook\"\nc_sky = 2000.0").unwrap(), ControlLaw::Skyhook(SkyhookParams { c_sky: 2000.0 }));
    assert_eq!(law("[law]\ntype = \"skyhook\"").unwrap(), ControlLaw::Skyhook(SkyhookParams::default()));
    assert_eq!(law("[law]\ntype = \"groundhook\"").unwrap(), ControlLaw::Groundhook(GroundhookParams { on_force: None }));
    assert_eq!(
        law("[law]\ntype = \"groundhook\"\non_force = 900.0").unwrap(),
        ControlLaw::Groundhook(GroundhookParams { on_force: Some(900.0) })
    );
    assert_eq!(
        law("[law]\ntype = \"soft_landing\"\nmargin = 0.8\nfree_travel = 0.1").unwrap(),
        ControlLaw::SoftLanding(SoftLandingParams { margin: 0.8, free_travel: 0.1, ..Default::default() })
    );
    assert_eq!(law("[law]\ntype = \"soft_landing\"").unwrap(), ControlLaw::SoftLanding(SoftLandingParams::default()));
    let inline: ControllerParams = toml::from_str("f_max = 1200.0\nlaw = { type = \"skyhook\", c_sky = 300.0 }").unwrap();
    assert_eq!(inline, ControllerParams { law: ControlLaw::Skyhook(SkyhookParams { c_sky: 300.0 }), f_max: 1200.0, tau: 0.01 });
    // Unknown fields and misspelt names are errors.
    for bad in [
        "[law]\ntype = \"skyhook\"\nc = 1.0",
        "[law]\ntype = \"groundhook\"\nforce = 1.0",
        "[law]\ntype = \"soft_landing\"\nmargn = 0.5",
        "[law]\ntype = \"softlanding\"",
        "[law]\ntype = \"SoftLanding\"",
        "[law]\ntype = \"sky_hook\"",
    ] {
        assert!(toml::from_str::<ControllerParams>(bad).is_err(), "{bad}");
    }
    // Every variant survives TOML and JSON; the tag is the law's name.
    let cfg = ModelConfig::default();
    let mut laws: Vec<ControlLaw> = ControlLaw::NAMES.iter().map(|n| ControlLaw::from_name(n, &cfg).unwrap()).collect();
    laws.push(ControlLaw::Groundhook(GroundhookParams { on_force: Some(1234.5) }));
    laws.push(ControlLaw::SoftLanding(SoftLandingParams { margin: 0.75, k1: 1.0, c1: 2.0, total_mass: 3.0, free_travel: 0.2 }));
    for law in laws {
        let full = ControllerParams { law, ..Default::default() };
        let t = toml::to_string(&full).unwrap();
        assert!(t.contains(&format!("type = \"{}\"", law.name())), "{t}");
        assert_eq!(toml::from_str::<ControllerParams>(&t).unwrap(), full, "{t}");
        let j = serde_json::to_string(&law).unwrap();
        assert_eq!(serde_json::from_str::<ControlLaw>(&j).unwrap(), law, "{j}");
    }
}

#[test]
fn laws_by_name() {
    let cfg = ModelConfig::default();
    assert_eq!(ControlLaw::NAMES, ["rclf", "constant", "off", "skyhook", "groundhook", "soft_landing"]);
    assert_eq!(ControlLaw::NAMES.to_vec(), <mr_control::LawKind as seat_config::Choice>::names());
    for name in ControlLaw::NAMES {
        let law = ControlLaw::from_name(name, &cfg).unwrap();
        assert_eq!(law.name(), name);
        Controller::new(ControllerParams::from_model(&cfg, law)).unwrap();
    }
    assert_eq!(ControlLaw::from_name("rclf", &cfg), Some(ControlLaw::Rclf(RclfParams::from_model(&cfg))));
    assert_eq!(ControlLaw::from_name("constant", &cfg), Some(ControlLaw::Constant(1500.0)));
    assert_eq!(ControlLaw::from_name("off", &cfg), Some(ControlLaw::Off));
    for bad in ["", "pid", "Skyhook", "soft-landing", "softlanding"] {
        assert_eq!(ControlLaw::from_name(bad, &cfg), None, "{bad}");
    }
    // The defaults follow the model.
    let mut other = cfg.clone();
    other.spring.k1 = 10000.0;
    other.seat.mass = 23.5; // M = 86.6 kg
    other.end_stop.free_travel = 0.1;
    other.mr_damper.passive_yield_force = 700.0;
    match ControlLaw::from_name("skyhook", &other) {
        Some(ControlLaw::Skyhook(p)) => rel(p.c_sky, 2.0 * (10000.0f64 * 86.6).sqrt(), 1e-12),
        l => panic!("{l:?}"),
    }
    match ControlLaw::from_name("soft_landing", &other) {
        Some(ControlLaw::SoftLanding(p)) => {
            assert_eq!((p.k1, p.c1, p.free_travel, p.margin), (10000.0, 750.0, 0.1, 0.9));
            rel(p.total_mass, 86.6, 1e-15);
        }
        l => panic!("{l:?}"),
    }
    assert_eq!(ControlLaw::from_name("constant", &other), Some(ControlLaw::Constant(700.0)));
}
