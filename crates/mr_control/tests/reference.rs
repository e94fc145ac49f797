//! Hand-computed reference values (Eqs. 22-24, 30) and the stable Sontag formula
//! against a high-precision evaluation of the plain Eq. 23.
//!
//! Every expected number below was computed independently with
//! `python3 tools/reference.py` (mpmath, 60 significant digits, exact binary values of
//! the f64 inputs, plain formulas of the paper), then rounded to the nearest f64.

use mr_control::*;

fn rel_close(got: f64, want: f64, tol: f64) -> bool {
    if want == 0.0 {
        got == 0.0
    } else {
        ((got - want) / want).abs() <= tol
    }
}

#[track_caller]
fn check(name: &str, got: f64, want: f64, tol: f64) {
    assert!(rel_close(got, want, tol), "{name}: got {got:e}, want {want:e} (rel tol {tol:e})");
}

fn meas(x1: f64, x2: f64, w1: f64, w2: f64) -> Measured {
    Measured { seat_position: x1, seat_velocity: x2, floor_position: w1, floor_velocity: w2 }
}

struct Expected {
    m: Measured,
    lf_v: f64,
    lg_v: f64,
    ld1_v: f64,
    ld2_v: f64,
    psi: f64,
    p: f64,
    u_p: f64,
}

/// Paper's parameters (K1 = 22.6 kN/m, C1 = 750 N·s/m, M = 76.6 kg, λ1 = 7.5,
/// λ2 = 65, δ = 3).
fn states() -> Vec<Expected> {
    vec![
        // A: crash, seat faster than the floor: x1, x2, w1, w2 = 0.05, 6.7, 0.03, 3.0
        Expected {
            m: meas(0.05, 6.7, 0.03, 3.0),
            lf_v: -496.8192428198434,
            lg_v: -0.08812010443864231,
            ld1_v: 1991.514360313316,
            ld2_v: 66.09007832898173,
            psi: 41169.67063968669,
            p: 10603698.772394057,
            u_p: 934399.0432592676,
        },
        // B: seat slower than the floor (LgV > 0): 0.01, 0.5, 0.02, 1.0
        Expected {
            m: meas(0.01, 0.5, 0.02, 1.0),
            lf_v: -3.741436031331593,
            lg_v: 0.0066579634464751965,
            ld1_v: 150.46997389033945,
            ld2_v: 4.993472584856398,
            psi: 234.11763707571802,
            p: 10562854.921953188,
            u_p: -70327.10196078494,
        },
        // C: x1 + x2 ~ 1e-5, Ψ < 0, LgV ~ -2e-9, unsaturated tanh: 0.02, -0.01999, 0.0199, -0.0195.
        // The plain f64 formula gives p = 0 here (Ψ + |Ψ| cancels); the exact p is 2.7e-14.
        Expected {
            m: meas(0.02, -0.01999, 0.0199, -0.0195),
            lf_v: -0.0004570504874673606,
            lg_v: -2.20605629862346e-09,
            ld1_v: 0.002950391644908496,
            ld2_v: 9.791122715404302e-05,
            psi: -9.134559190601778e-05,
            p: 2.6638857393925472e-14,
            u_p: 5.876681914200142e-23,
        },
    ]
}

#[test]
fn lie_derivatives_match_hand_computed_values() {
    let params = RclfParams::default();
    for (i, e) in states().iter().enumerate() {
        let l = lie_derivatives(&params, &e.m);
        // 1e-12 relative: the f64 evaluation has a few roundings and a mild
        // cancellation in Ψ for state C (terms ~4e-4 summing to -9e-5).
        let tol = 1e-12;
        check(&format!("state {i} lf_v"), l.lf_v, e.lf_v, tol);
        check(&format!("state {i} lg_v"), l.lg_v, e.lg_v, tol);
        check(&format!("state {i} ld1_v"), l.ld1_v, e.ld1_v, tol);
        check(&format!("state {i} ld2_v"), l.ld2_v, e.ld2_v, tol);
        check(&format!("state {i} psi"), l.psi, e.psi, tol);
        check(&format!("state {i} p"), l.p, e.p, tol);
        check(&format!("state {i} u_p"), rclf_force(&params, &e.m), e.u_p, tol);
    }
}

#[test]
fn clipped_reference_states_are_bang_bang_or_smooth() {
    let params = RclfParams::default();
    let s = states();
    // A: u_p = 9.3e5 N >> F_max → saturates.
    assert_eq!(clip_yield_force(rclf_force(&params, &s[0].m), 1500.0), 1500.0);
    // B: u_p < 0 → the damper cannot push → 0.
    assert_eq!(clip_yield_force(rclf_force(&params, &s[1].m), 1500.0), 0.0);
    // C: the smooth part of Sontag's formula, tiny but positive.
    let c = clip_yield_force(rclf_force(&params, &s[2].m), 1500.0);
    assert!(c > 0.0 && c < 1e-20, "{c:e}");
}

/// (Ψ, LgV, p, u_p) from the high-precision plain formula.
const SONTAG: &[(f64, f64, f64, f64)] = &[
    (1.0, 1.0, 2.414213562373095, -2.414213562373095),
    (-1.0, 1.0, 0.41421356237309503, -0.41421356237309503),
    (0.0, -2.0, 1.0, 2.0),
    // Ψ ≫ LgV²: p ~ 2Ψ/LgV².
    (1e10, 1e-6, 2e+22, -2e+16),
    // Ψ < 0, LgV² ≪ |Ψ|: plain f64 cancels to 0; exact p = LgV²/(2|Ψ|).
    (-1e10, 1e-6, 4.9999999999999997e-23, -4.9999999999999993e-29),
    (-1e10, -1e-6, 4.9999999999999997e-23, 4.9999999999999993e-29),
    (4.1e4, -0.088, 10588842.975206707, 931818.1818181901),
    (-50.0, 0.3, 0.0008999992710011809, -0.00026999978130035426),
    // Ψ², LgV⁴ overflow in f64 (plain formula: p = inf).
    (1e200, 1e100, 2.414213562373095, -2.414213562373095e+100),
    (-1e200, 1e100, 0.4142135623730951, -4.1421356237309506e+99),
    // Ψ², LgV⁴ underflow in f64 (plain formula: p = 1 instead of 1+√2).
    (1e-200, -1e-100, 2.414213562373095, 2.414213562373095e-100),
    (-1e-200, 1e-100, 0.4142135623730951, -4.1421356237309506e-101),
    (1e-300, 1e150, 1.0, -1e150),
];

#[test]
fn stable_sontag_matches_high_precision_plain_formula() {
    for &(psi, lg, p, u) in SONTAG {
        let g = sontag_gain(psi, lg);
        // 2e-15 relative = a few ulps (one division, one hypot, one sum).
        check(&format!("p({psi:e}, {lg:e})"), g.p, p, 2e-15);
        check(&format!("u_p({psi:e}, {lg:e})"), g.u_p, u, 2e-15);
    }
}

#[test]
fn sontag_out_of_range_results_saturate_or_flush() {
    // Exact p = 6e340 > f64::MAX → saturated; u_p = -6e170 is representable.
    let g = sontag_gain(3.0, 1e-170);
    assert_eq!(g.p, f64::MAX);
    check("u_p", g.u_p, -6e170, 2e-15);
    // Exact p ~ 1.7e-341, u_p ~ 1.7e-511: below the subnormal range → 0.
    let g = sontag_gain(-3.0, -1e-170);
    assert_eq!((g.p, g.u_p), (0.0, 0.0));
    // Exact u_p = -2e600 → saturated to -f64::MAX (sign kept).
    let g = sontag_gain(1e300, 1e-300);
    assert_eq!((g.p, g.u_p), (f64::MAX, -f64::MAX));
    // LgV = 0 → p = 0 by Eq. 23.
    assert_eq!(sontag_gain(5.0, 0.0), SontagGain { p: 0.0, u_p: 0.0 });
    assert_eq!(sontag_gain(-5.0, -0.0), SontagGain { p: 0.0, u_p: 0.0 });
}

#[test]
fn plain_formula_would_fail_where_the_stable_one_does_not() {
    let plain = |psi: f64, lg: f64| {
        let q = lg * lg;
        (psi + (psi * psi + q * q).sqrt()) / q
    };
    assert_eq!(plain(-1e10, 1e-6), 0.0); // exact 5e-23: total cancellation
    assert_eq!(plain(1e200, 1e100), f64::INFINITY); // Ψ², LgV⁴ overflow; exact 2.414
    assert_eq!(plain(1e-200, 1e-100), 1.0); // Ψ², LgV⁴ underflow to 0; exact 2.414
    assert!(plain(0.0, 1e-200).is_nan()); // 0/0 (LgV² underflows); exact p = 1
    assert_eq!(sontag_gain(0.0, 1e-200).p, 1.0);
    assert!(sontag_gain(-1e10, 1e-6).p > 0.0);
}

#[test]
fn zero_state_gives_zero() {
    let l = lie_derivatives(&RclfParams::default(), &meas(0.0, 0.0, 0.3, -2.0));
    assert_eq!(l, LieDerivatives::default());
    assert_eq!(rclf_force(&RclfParams::default(), &meas(0.0, 0.0, 0.3, -2.0)), 0.0);
}

/// In the normal range the power-of-two scaling must not change a single bit
/// compared with the straightforward evaluation.
#[test]
fn scaling_is_bit_identical_to_plain_evaluation_in_normal_range() {
    let pr = RclfParams::default();
    for e in states() {
        let (x1, x2, w1, w2) = (e.m.seat_position, e.m.seat_velocity, e.m.floor_position, e.m.floor_velocity);
        let mm = pr.total_mass;
        let (km, cm) = (pr.k1 / mm, pr.c1 / mm);
        let s = x1 + x2;
        let lf = 2.0 * x1 * x2 + x2 * x2 + s * (-km * x1 - cm * x2);
        let lg = -s * (((x2 - w2) + pr.lambda1 * (x1 - w1)) * pr.lambda2).tanh() / mm;
        let delta = pr.delta_gain * (x1.abs() + x2.abs());
        let psi = lf + (s * km).abs() * delta + (s * cm).abs() * delta;
        let l = lie_derivatives(&pr, &e.m);
        assert_eq!((l.lf_v, l.lg_v, l.ld1_v, l.ld2_v, l.psi), (lf, lg, s * km, s * cm, psi));
    }
}
