//! The lag of Eq. 32, the controller chain, validation and serde.

use mr_control::*;

fn meas(x1: f64, x2: f64, w1: f64, w2: f64) -> Measured {
    Measured { seat_position: x1, seat_velocity: x2, floor_position: w1, floor_velocity: w2 }
}

/// Crash state with LgV = -0.088, Ψ = 4.1e4: u_p = 9.3e5 N → desired = F_max.
const PUSHING: Measured = Measured { seat_position: 0.05, seat_velocity: 6.7, floor_position: 0.03, floor_velocity: 3.0 };
/// LgV > 0: u_p < 0 → desired = 0.
const RELEASING: Measured = Measured { seat_position: 0.01, seat_velocity: 0.5, floor_position: 0.02, floor_velocity: 1.0 };

#[test]
fn lag_step_response_is_exact() {
    let tau = 0.01;
    let mut lag = FirstOrderLag::new(tau);
    assert_eq!(lag.update(0.0, 1.0).unwrap(), 0.0); // first call: u_pf(t0) = 0
    let dt = 1e-4;
    for n in 1..=2000 {
        let t = n as f64 * dt;
        let y = lag.update(t, 1.0).unwrap();
        let want = 1.0 - (-t / tau).exp();
        assert!((y - want).abs() <= 1e-12, "n={n}: {y} vs {want}");
    }
}

#[test]
fn lag_is_exact_for_irregular_stamps_and_starting_offsets() {
    let (tau, u0, u) = (0.01, 200.0, 1500.0);
    let mut lag = FirstOrderLag::with_initial(tau, u0);
    let t0 = 12.5;
    lag.update(t0, u).unwrap();
    let mut t = t0;
    for k in 0..500 {
        t += 1e-5 * (1 + k % 7) as f64;
        let y = lag.update(t, u).unwrap();
        let want = u + (u0 - u) * (-(t - t0) / tau).exp();
        assert!((y - want).abs() <= 1e-12 * u, "{y} vs {want}");
    }
}

#[test]
fn lag_duplicate_stamp_is_harmless_and_backwards_is_rejected() {
    let mut lag = FirstOrderLag::new(0.01);
    lag.update(1.0, 1500.0).unwrap();
    let y = lag.update(1.005, 1500.0).unwrap();
    assert!(y > 0.0);
    assert_eq!(lag.update(1.005, 0.0).unwrap(), y); // dt = 0: unchanged whatever the input
    let before = lag.clone();
    assert_eq!(lag.update(1.004, 0.0), Err(ControlError::TimeWentBackwards { previous: 1.005, now: 1.004 }));
    assert_eq!(lag, before);
    assert!(matches!(lag.update(f64::NAN, 1.0), Err(ControlError::NonFinite { field: "time", .. })));
    assert!(matches!(lag.update(2.0, f64::INFINITY), Err(ControlError::NonFinite { field: "input", .. })));
    assert_eq!(lag, before);
    lag.reset();
    assert_eq!((lag.output(), lag.last_time()), (0.0, None));
    assert_eq!(lag.update(0.0, 7.0).unwrap(), 0.0); // reset forgets the stamp too
}

#[test]
fn lag_rejects_bad_tau() {
    for tau in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(FirstOrderLag::try_new(tau), Err(ControlError::InvalidParameter { name: "tau", .. })));
    }
}

#[test]
fn controller_chain_semantics() {
    let mut c = Controller::new(ControllerParams::default()).unwrap();
    let o = c.step(0.0, &PUSHING).unwrap();
    assert_eq!(o, YieldForceOutput { desired_force: 1500.0, yield_force: 0.0 });
    let o = c.step(0.001, &PUSHING).unwrap();
    let want = 1500.0 * (1.0 - (-0.1f64).exp());
    assert_eq!(o.desired_force, 1500.0);
    assert!((o.yield_force - want).abs() < 1e-9, "{}", o.yield_force);
    // Newest desired (0) is held over [t1, t2].
    let o2 = c.step(0.002, &RELEASING).unwrap();
    assert_eq!(o2.desired_force, 0.0);
    assert!((o2.yield_force - want * (-0.1f64).exp()).abs() < 1e-9);
    // Duplicate stamp: lag unchanged.
    assert_eq!(c.step(0.002, &PUSHING).unwrap().yield_force, o2.yield_force);
    c.reset();
    assert_eq!(c.step(0.0, &PUSHING).unwrap().yield_force, 0.0);
}

#[test]
fn bang_bang() {
    let f_max = 1500.0;
    let p = RclfParams::default();
    // LgV < 0, |LgV| not tiny, Ψ > 0 → F_max.
    for m in [PUSHING, meas(0.0, 1.0, 0.0, 0.0), meas(0.02, 0.3, 0.01, 0.1), meas(-0.01, 0.5, -0.02, 0.2)] {
        let l = lie_derivatives(&p, &m);
        assert!(l.lg_v < -1e-4 && l.psi > 0.0, "{l:?}");
        assert_eq!(clip_yield_force(rclf_force(&p, &m), f_max), f_max, "{m:?}");
    }
    // LgV > 0 → 0.
    for m in [RELEASING, meas(0.0, 1.0, 0.0, 2.0), meas(0.01, -0.2, 0.0, -0.5)] {
        let l = lie_derivatives(&p, &m);
        assert!(l.lg_v > 0.0, "{l:?}");
        assert_eq!(clip_yield_force(rclf_force(&p, &m), f_max), 0.0);
    }
    // LgV = 0 (x1 + x2 = 0, or zero relative motion) → 0.
    for m in [meas(0.1, -0.1, 0.0, 0.0), meas(0.05, 1.0, 0.05, 1.0)] {
        let l = lie_derivatives(&p, &m);
        assert_eq!(l.lg_v, 0.0, "{l:?}");
        assert_eq!((l.p, rclf_force(&p, &m)), (0.0, 0.0));
    }
}

#[test]
fn non_finite_measurements_are_rejected_by_name_and_change_nothing() {
    let fields = ["seat_position", "seat_velocity", "floor_position", "floor_velocity"];
    for (i, field) in fields.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut c = Controller::new(ControllerParams::default()).unwrap();
            c.step(0.0, &PUSHING).unwrap();
            let good = c.step(0.001, &PUSHING).unwrap();
            let mut v = [PUSHING.seat_position, PUSHING.seat_velocity, PUSHING.floor_position, PUSHING.floor_velocity];
            v[i] = bad;
            let m = meas(v[0], v[1], v[2], v[3]);
            let err = c.step(0.002, &m).unwrap_err();
            match err {
                ControlError::NonFinite { field: f, value } => {
                    assert_eq!(f, *field);
                    assert!(value.is_nan() == bad.is_nan());
                }
                e => panic!("{e:?}"),
            }
            assert!(err.to_string().contains(field), "{err}");
            // Nothing changed: last stamp and lag as before.
            assert_eq!(c.last_time(), Some(0.001));
            assert_eq!(c.lag_output(), good.yield_force);
        }
    }
    let mut c = Controller::new(ControllerParams::default()).unwrap();
    for t in [f64::NAN, f64::INFINITY] {
        assert!(matches!(c.step(t, &PUSHING), Err(ControlError::NonFinite { field: "time", .. })));
    }
    assert_eq!(c.last_time(), None);
}

#[test]
fn controller_rejects_backwards_time_for_every_law() {
    for law in [ControlLaw::default(), ControlLaw::Constant(1000.0), ControlLaw::Off] {
        let mut c = Controller::new(ControllerParams { law, ..Default::default() }).unwrap();
        c.step(1.0, &PUSHING).unwrap();
        let y = c.step(1.01, &PUSHING).unwrap();
        let e = c.step(1.005, &PUSHING).unwrap_err();
        assert_eq!(e, ControlError::TimeWentBackwards { previous: 1.01, now: 1.005 });
        assert!(e.to_string().contains("backwards"));
        assert_eq!(c.last_time(), Some(1.01));
        assert_eq!(c.step(1.01, &PUSHING).unwrap().yield_force, y.yield_force);
    }
}

#[test]
fn constant_and_off() {
    let mut c = Controller::new(ControllerParams { law: ControlLaw::Constant(1500.0), ..Default::default() }).unwrap();
    for (k, m) in [PUSHING, RELEASING, meas(0.0, 0.0, 0.0, 0.0)].iter().enumerate() {
        let o = c.step(k as f64 * 1e-4, m).unwrap();
        assert_eq!(o, YieldForceOutput { desired_force: 1500.0, yield_force: 1500.0 });
        // from the first step
    }
    let mut c = Controller::new(ControllerParams { law: ControlLaw::Constant(0.0), ..Default::default() }).unwrap();
    assert_eq!(c.step(0.0, &PUSHING).unwrap(), YieldForceOutput::default());
    let mut c = Controller::new(ControllerParams { law: ControlLaw::Off, ..Default::default() }).unwrap();
    for k in 0..3 {
        assert_eq!(c.step(k as f64, &PUSHING).unwrap(), YieldForceOutput::default());
    }
}

#[test]
fn parameter_validation_names_the_field() {
    let base = ControllerParams::default();
    let rclf = |f: fn(&mut RclfParams)| {
        let mut p = RclfParams::default();
        f(&mut p);
        ControllerParams { law: ControlLaw::Rclf(p), ..base }
    };
    let cases: Vec<(ControllerParams, &str)> = vec![
        (ControllerParams { tau: 0.0, ..base }, "tau"),
        (ControllerParams { tau: f64::NAN, ..base }, "tau"),
        (ControllerParams { tau: f64::INFINITY, ..base }, "tau"),
        (ControllerParams { f_max: -1.0, ..base }, "f_max"),
        (ControllerParams { f_max: 0.0, ..base }, "f_max"),
        (ControllerParams { f_max: f64::INFINITY, ..base }, "f_max"),
        (rclf(|p| p.total_mass = 0.0), "total_mass"),
        (rclf(|p| p.total_mass = f64::NAN), "total_mass"),
        (rclf(|p| p.k1 = -1.0), "k1"),
        (rclf(|p| p.c1 = -1.0), "c1"),
        (rclf(|p| p.lambda1 = f64::INFINITY), "lambda1"),
        (rclf(|p| p.lambda2 = 0.0), "lambda2"),
        (rclf(|p| p.lambda2 = f64::NAN), "lambda2"),
        (rclf(|p| p.delta_gain = -0.5), "delta_gain"),
        (ControllerParams { law: ControlLaw::Constant(1500.1), ..base }, "constant.force"),
        (ControllerParams { law: ControlLaw::Constant(-1.0), ..base }, "constant.force"),
        (ControllerParams { law: ControlLaw::Constant(f64::NAN), ..base }, "constant.force"),
    ];
    for (params, name) in cases {
        let err = Controller::new(params).unwrap_err();
        match err {
            ControlError::InvalidParameter { name: n, allowed, .. } => {
                assert_eq!(n, name);
                let msg = err.to_string();
                assert!(msg.contains(name) && msg.contains(allowed), "{msg}");
            }
            e => panic!("{e:?}"),
        }
    }
    // Boundary values that are allowed.
    let ok = [
        rclf(|p| {
            p.k1 = 0.0;
            p.c1 = 0.0;
            p.delta_gain = 0.0;
            p.lambda1 = -3.0;
        }),
        ControllerParams { law: ControlLaw::Constant(1500.0), ..base },
        ControllerParams { law: ControlLaw::Constant(0.0), ..base },
    ];
    for p in ok {
        assert_eq!(Controller::new(p).unwrap().params(), &p);
    }
}

#[test]
fn serde_tagged_lowercase() {
    let p: ControllerParams = toml::from_str(
        r#"
        f_max = 1200.0
        tau = 0.02
        [law]
        type = "rclf"
        delta_gain = 2.0
        "#,
    )
    .unwrap();
    assert_eq!(p.f_max, 1200.0);
    assert_eq!(p.law, ControlLaw::Rclf(RclfParams { delta_gain: 2.0, ..Default::default() }));
    let c: ControlLaw = serde_json::from_str(r#"{"type":"constant","force":1500.0}"#).unwrap();
    assert_eq!(c, ControlLaw::Constant(1500.0));
    let o: ControlLaw = serde_json::from_str(r#"{"type":"off"}"#).unwrap();
    assert_eq!(o, ControlLaw::Off);
    for law in [ControlLaw::default(), ControlLaw::Constant(750.0), ControlLaw::Off] {
        let s = serde_json::to_string(&law).unwrap();
        assert_eq!(serde_json::from_str::<ControlLaw>(&s).unwrap(), law, "{s}");
        let full = ControllerParams { law, ..Default::default() };
        let t = toml::to_string(&full).unwrap();
        assert_eq!(toml::from_str::<ControllerParams>(&t).unwrap(), full, "{t}");
    }
    assert!(serde_json::to_string(&ControlLaw::Off).unwrap().contains(r#""type":"off""#));
    // Typos are errors, not silently ignored.
    assert!(serde_json::from_str::<ControlLaw>(r#"{"type":"rclf","k_1":1.0}"#).is_err());
    assert!(serde_json::from_str::<ControlLaw>(r#"{"type":"constant","forse":1.0}"#).is_err());
    assert!(serde_json::from_str::<ControlLaw>(r#"{"type":"Rclf"}"#).is_err());
    assert!(toml::from_str::<ControllerParams>("taux = 1.0").is_err());
}
