//! Property tests: finite in → finite, bounded out, over magnitudes 1e-300 … 1e300.

use mr_control::*;
use proptest::prelude::*;

/// Any finite f64 of "wide" magnitude: 0, ±m·10^e with e in [-300, 300], the
/// extremes, subnormals, and physically sized values.
fn wide() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(-5e-324),
        (-10.0f64..10.0),
        (1.0f64..10.0, -300i32..=300, any::<bool>())
            .prop_map(|(m, e, neg)| {
                let v = m * 10f64.powi(e);
                if neg {
                    -v
                } else {
                    v
                }
            })
            .prop_filter("finite", |v| v.is_finite()),
        any::<f64>().prop_filter("finite", |v| v.is_finite()),
    ]
}

fn measured() -> impl Strategy<Value = Measured> {
    (wide(), wide(), wide(), wide()).prop_map(|(a, b, c, d)| Measured {
        seat_position: a,
        seat_velocity: b,
        floor_position: c,
        floor_velocity: d,
    })
}

/// Physically sized states (crash/vibration range).
fn physical() -> impl Strategy<Value = Measured> {
    (-0.3f64..0.3, -15.0f64..15.0, -0.3f64..0.3, -15.0f64..15.0).prop_map(|(a, b, c, d)| Measured {
        seat_position: a,
        seat_velocity: b,
        floor_position: c,
        floor_velocity: d,
    })
}

fn params() -> impl Strategy<Value = RclfParams> {
    prop_oneof![
        3 => Just(RclfParams::default()),
        1 => (0.0f64..1e6, 0.0f64..1e4, 1.0f64..500.0, -50.0f64..50.0, 1e-3f64..1e3, 0.0f64..10.0).prop_map(
            |(k1, c1, total_mass, lambda1, lambda2, delta_gain)| RclfParams { k1, c1, total_mass, lambda1, lambda2, delta_gain }
        ),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn finite_inputs_give_finite_bounded_outputs(p in params(), m in measured(), f_max in 1.0f64..1e4) {
        let l = lie_derivatives(&p, &m);
        for (name, v) in [("lf_v", l.lf_v), ("lg_v", l.lg_v), ("ld1_v", l.ld1_v), ("ld2_v", l.ld2_v), ("psi", l.psi)] {
            prop_assert!(!v.is_nan(), "{name} is NaN: {l:?}");
        }
        prop_assert!(l.p.is_finite() && l.p >= 0.0, "{l:?}");
        let u = rclf_force(&p, &m);
        prop_assert!(u.is_finite(), "u_p = {u}");
        // Sign of Eq. 22: u_p = -p·LgV with p >= 0 (the reported LgV may underflow
        // to ±0 while u_p, computed on the scaled state, is not; its sign bit survives).
        prop_assert!(u == 0.0 || (u > 0.0) == l.lg_v.is_sign_negative(), "u={u} {l:?}");
        let d = clip_yield_force(u, f_max);
        prop_assert!((0.0..=f_max).contains(&d));
        let mut c = Controller::new(ControllerParams { law: ControlLaw::Rclf(p), f_max, tau: 0.01 }).unwrap();
        let o = c.step(0.0, &m).unwrap();
        prop_assert_eq!(o.desired_force, d);
        let o = c.step(0.005, &m).unwrap();
        prop_assert!(o.yield_force.is_finite() && (0.0..=f_max).contains(&o.yield_force));
    }

    #[test]
    fn yield_force_stays_in_range_for_non_decreasing_stamps(
        steps in prop::collection::vec((prop_oneof![Just(0.0), 1e-12f64..1e-6, 1e-6f64..0.1, 0.1f64..1e6], measured()), 1..60),
        t0 in -1e6f64..1e6,
        tau in 1e-6f64..10.0,
        f_max in 1.0f64..1e4,
    ) {
        let mut c = Controller::new(ControllerParams { law: ControlLaw::default(), f_max, tau }).unwrap();
        let mut t = t0;
        for (dt, m) in steps {
            t += dt;
            let o = c.step(t, &m).unwrap();
            prop_assert!((0.0..=f_max).contains(&o.desired_force), "{o:?}");
            prop_assert!((0.0..=f_max).contains(&o.yield_force), "{o:?}");
        }
    }

    #[test]
    fn lag_output_stays_between_state_and_input(
        u0 in -1e4f64..1e4, inputs in prop::collection::vec((0.0f64..1.0, -1e4f64..1e4), 1..50), tau in 1e-4f64..1.0,
    ) {
        let mut lag = FirstOrderLag::with_initial(tau, u0);
        let mut t = 0.0;
        lag.update(t, 0.0).unwrap();
        for (dt, u) in inputs {
            let before = lag.output();
            t += dt;
            let y = lag.update(t, u).unwrap();
            prop_assert!(y >= before.min(u) && y <= before.max(u));
        }
    }

    /// Bang-bang: with Ψ >= 0, m = (Ψ + √(Ψ²+a⁴))/a >= max(2Ψ/a, a), so whenever that
    /// bound reaches F_max and LgV < 0 the command saturates; LgV >= 0 always gives 0.
    #[test]
    fn bang_bang_where_the_formula_says_so(m in physical()) {
        let p = RclfParams::default();
        let f_max = 1500.0;
        let l = lie_derivatives(&p, &m);
        let d = clip_yield_force(rclf_force(&p, &m), f_max);
        if l.lg_v >= 0.0 {
            prop_assert_eq!(d, 0.0);
        } else {
            let a = -l.lg_v;
            if l.psi >= 0.0 && (2.0 * l.psi / a).max(a) >= f_max * (1.0 + 1e-12) {
                prop_assert_eq!(d, f_max, "{:?}", l);
            }
        }
    }

    /// Homogeneity (p of degree 0, u_p of degree 1 in x for fixed tanh), the property the
    /// power-of-two scaling relies on. Scaling x and w by 2^k changes tanh's argument,
    /// so tanh is saturated (λ2 = 1e300) to keep it fixed.
    #[test]
    fn u_p_is_homogeneous_of_degree_one(m in physical(), k in -900i32..900) {
        let p = RclfParams { lambda2: 1e300, ..Default::default() };
        let s = 2f64.powi(k / 3) * 2f64.powi(k / 3) * 2f64.powi(k - 2 * (k / 3));
        let ms = Measured {
            seat_position: m.seat_position * s,
            seat_velocity: m.seat_velocity * s,
            floor_position: m.floor_position * s,
            floor_velocity: m.floor_velocity * s,
        };
        let (u, us) = (rclf_force(&p, &m), rclf_force(&p, &ms));
        let (l, ls) = (lie_derivatives(&p, &m), lie_derivatives(&p, &ms));
        // Only where nothing under- or overflows in the scaled inputs.
        let exact = [ms.seat_position, ms.seat_velocity].iter().zip([m.seat_position, m.seat_velocity])
            .all(|(a, b)| *a / s == b) && (us.abs() < f64::MAX) && (u * s).is_finite() && ((u * s).abs() > 1e-290 || u == 0.0);
        if exact && l.lg_v != 0.0 {
            prop_assert_eq!(ls.p, l.p);
            prop_assert!((us - u * s).abs() <= 1e-15 * (u * s).abs(), "{us:e} vs {:e}", u * s);
        }
    }
}
