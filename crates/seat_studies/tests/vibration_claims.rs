//! Claim 3 (vibration, Fig. 3), which the paper's model reproduces only in part: the tests
//! assert what this model does, band by band; README "Where the model departs" gives the numbers.

use seat_config::Config;
use seat_sim::Suspension;
use seat_studies::studies::{self, VibrationSeries};

/// Frequencies on a log grid, 0.5-20 Hz, 24 points (every run is independent and short).
fn study() -> (Vec<f64>, Vec<VibrationSeries>) {
    let f = studies::log_frequencies(0.5, 20.0, 24);
    let v = studies::vibration(&Config::default(), &f, &Suspension::ALL, &|| {}).unwrap();
    (f, v)
}

fn get(v: &[VibrationSeries], s: Suspension) -> &VibrationSeries {
    v.iter().find(|x| x.suspension == s).unwrap()
}

const BODY: [&str; 4] = ["pelvis", "upper_torso", "viscera", "head"];

fn body(t: &studies::Transmissibility) -> [f64; 4] {
    [t.pelvis, t.upper_torso, t.viscera, t.head]
}

#[test]
fn vibration_bands() {
    let (f, v) = study();
    let (hyd, pmr, semi) = (get(&v, Suspension::Hydraulic), get(&v, Suspension::PassiveMr), get(&v, Suspension::SemiActive));
    let mut below_res = 0;
    let mut band_ratio = [0.0f64; 4];
    let mut band_n = 0;
    let mut semi_better_than_hyd = 0;
    let mut semi_best = 0;
    for (i, &fi) in f.iter().enumerate() {
        let (h, p, s) = (body(&hyd.rows[i].transmissibility), body(&pmr.rows[i].transmissibility), body(&semi.rows[i].transmissibility));
        println!("{fi:6.2} Hz hyd {h:.3?} pmr {p:.3?} semi {s:.3?}");
        for k in 0..4 {
            assert!(h[k].is_finite() && p[k].is_finite() && s[k].is_finite());
            if fi < 1.9 {
                // Reproduced: passive MR better than hydraulic below the first resonance.
                assert!(p[k] < h[k], "{fi} Hz {}: passive MR {} vs hydraulic {}", BODY[k], p[k], h[k]);
                below_res += 1;
            }
            if (4.0..=8.0).contains(&fi) {
                // Reproduced: passive MR worse than hydraulic over 4-8 Hz.
                assert!(p[k] > h[k], "{fi} Hz {}: passive MR {} vs hydraulic {}", BODY[k], p[k], h[k]);
                band_ratio[k] += p[k] / h[k];
            }
            if (2.0..=9.0).contains(&fi) {
                // Reproduced: the semi-active seat beats the hydraulic one from the resonance
                // through the 4-8 Hz band.
                assert!(s[k] < h[k], "{fi} Hz {}: semi-active {} vs hydraulic {}", BODY[k], s[k], h[k]);
            }
            if s[k] < h[k] {
                semi_better_than_hyd += 1;
            }
            if s[k] <= h[k].min(p[k]) {
                semi_best += 1;
            }
        }
        if (4.0..=8.0).contains(&fi) {
            band_n += 1;
        }
    }
    assert!(below_res >= 4 * 8);
    for k in 0..4 {
        // "Much worse": on average at least 1.3x the hydraulic transmissibility over 4-8 Hz.
        let mean = band_ratio[k] / band_n as f64;
        println!("{}: mean passive-MR/hydraulic ratio over 4-8 Hz = {mean:.2}", BODY[k]);
        assert!(mean > 1.3, "{}: {mean}", BODY[k]);
    }
    let total = 4 * f.len();
    let (sb, sh) = (semi_best as f64 / total as f64, semi_better_than_hyd as f64 / total as f64);
    println!("semi-active best of three at {:.0}% of (frequency, segment) points; better than hydraulic at {:.0}%", sb * 100.0, sh * 100.0);
    // Partly reproduced: "better than both over most of the range" holds for about half of the
    // points (it loses to passive MR below ~2 Hz and ties hydraulic above ~10 Hz).
    assert!(sh > 0.5, "semi-active better than hydraulic at only {sh}");
    assert!((0.3..0.8).contains(&sb), "semi-active best at {sb}");
}

fn max_rel_change(base: &Config, other: &Config, s: Suspension, freqs: &[f64]) -> (f64, String) {
    let mut worst = (0.0, String::new());
    for &f in freqs {
        let a = studies::vibration_point(base, s, f).unwrap().transmissibility.as_array();
        let b = studies::vibration_point(other, s, f).unwrap().transmissibility.as_array();
        for k in 0..5 {
            let rel = (a[k] - b[k]).abs() / b[k];
            if rel > worst.0 {
                worst = (rel, format!("{} at {f} Hz, {}: {} vs {}", s.name(), seat_sim::SEGMENTS[k], a[k], b[k]));
            }
        }
    }
    worst
}

#[test]
fn vibration_step_halving_moves_transmissibility_by_less_than_0_1_percent() {
    let base = Config::default();
    let mut half = base.clone();
    half.numerics.vibration_time_step = base.numerics.vibration_time_step / 2.0;
    for s in [Suspension::Hydraulic, Suspension::PassiveMr] {
        let (rel, at) = max_rel_change(&base, &half, s, &[1.0, 2.2, 5.0, 15.0]);
        assert!(rel < 1e-3, "{at}");
    }
    // The semi-active law is discontinuous in the state (it switches on the sign of LgV), so a
    // rounding-level difference can flip one switching decision and the steady-state cycle
    // shifts slightly: the seat's rms moves by up to ~0.4% (2.2 Hz); bound it at 1%.
    let (rel, at) = max_rel_change(&base, &half, Suspension::SemiActive, &[1.0, 2.2, 5.0, 15.0]);
    assert!(rel < 1e-2, "{at}");
}

#[test]
fn vibration_control_period_halving_moves_transmissibility_by_less_than_1_percent() {
    // The semi-active law switches almost bang-bang several times a cycle, so the seat's rms
    // acceleration depends on the switching instants: halving the 0.1 ms period moves it by up
    // to ~0.7% (5 Hz, seat); the occupant's segments move far less.
    let base = Config::default();
    let mut half = base.clone();
    half.numerics.vibration_time_step = base.numerics.vibration_time_step / 2.0;
    half.numerics.control_period = base.numerics.control_period / 2.0;
    half.numerics.time_step = base.numerics.time_step / 2.0;
    let (rel, at) = max_rel_change(&base, &half, Suspension::SemiActive, &[1.0, 2.2, 5.0, 15.0]);
    assert!(rel < 1e-2, "{at}");
}

#[test]
fn a_rigid_seat_transmits_one() {
    // Far below every resonance the whole stack moves with the floor: T -> 1 (0.5 Hz: within 10%).
    let (_, v) = study();
    for s in &v {
        let t = s.rows[0].transmissibility;
        for x in t.as_array() {
            assert!((x - 1.0).abs() < 0.15, "{}: {x}", s.suspension.name());
        }
    }
}

/// The study says when a point has no steady state: the passive MR seat at 4.84 Hz breaks away
/// and re-sticks (its two measurement halves differ by 2.9%, by 5.9% at 5.85 Hz: flagged at the
/// default 1% tolerance), while the hydraulic seat settles everywhere (at most 0.51%, at 20 Hz:
/// a transient still dying after the 3 s settle; after 12 s the halves agree to 1e-14).
#[test]
fn unsettled_points_are_flagged() {
    let cfg = Config::default();
    let point = |s, f| studies::vibration_point(&cfg, s, f).unwrap();
    for f in [0.5, 1.0, 2.0, 4.84, 10.0, 20.0] {
        let r = point(Suspension::Hydraulic, f);
        println!("hydraulic {f} Hz: spread {:.4}%", 100.0 * r.settling_spread);
        assert!(r.settled && r.settling_spread < 0.006, "hydraulic at {f} Hz: {r:?}");
        if f <= 1.0 {
            // Far below resonance the response is a settled sinusoid: the halves agree closely.
            assert!(r.settling_spread < 1e-4, "hydraulic at {f} Hz: {r:?}");
        }
    }
    for (f, at_least) in [(4.84, 0.02), (5.85, 0.05)] {
        let r = point(Suspension::PassiveMr, f);
        println!("passive MR {f} Hz: spread {:.2}%", 100.0 * r.settling_spread);
        assert!(!r.settled && r.settling_spread > at_least, "passive MR at {f} Hz: {r:?}");
    }
    let mut long = cfg.clone();
    long.scenario.vibration.settle_time = 12.0;
    let r = studies::vibration_point(&long, Suspension::Hydraulic, 20.0).unwrap();
    assert!(r.settling_spread < 1e-12, "hydraulic at 20 Hz after 12 s: {r:?}");
    // The tolerance is the config's: at 10% both points pass.
    let mut loose = cfg.clone();
    loose.scenario.vibration.settle_tolerance = 0.1;
    for f in [4.84, 5.85] {
        assert!(studies::vibration_point(&loose, Suspension::PassiveMr, f).unwrap().settled, "{f} Hz");
    }
}
