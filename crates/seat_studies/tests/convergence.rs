//! Numerical accuracy of the fixed-step engine: halving the RK4 step, or shrinking the control
//! period toward the continuous law, must not move any reported peak by more than 0.1%.

use seat_config::Config;
use seat_sim::{RunMeasures, RunSpec, Suspension};
use seat_studies::offline_run;

fn reported(m: &RunMeasures) -> Vec<(&'static str, f64)> {
    let p = m.peaks;
    vec![
        ("seat decel", p.seat.decel_g),
        ("pelvis decel", p.pelvis.decel_g),
        ("upper torso decel", p.upper_torso.decel_g),
        ("viscera decel", p.viscera.decel_g),
        ("head decel", p.head.decel_g),
        ("pelvis force", m.forces_kn.pelvis),
        ("compression force", m.forces_kn.upper_torso_compression),
        ("viscera force", m.forces_kn.viscera),
        ("hic15", m.hic15),
        ("max stroke", m.max_stroke_m),
    ]
}

fn run(cfg: &Config, s: Suspension, v0: f64) -> RunMeasures {
    offline_run(cfg, RunSpec::crash(cfg, s, v0, 0.030)).unwrap().measures
}

fn assert_close(a: &RunMeasures, b: &RunMeasures, tol: f64, what: &str) {
    for ((name, x), (_, y)) in reported(a).into_iter().zip(reported(b)) {
        let rel = (x - y).abs() / y.abs();
        assert!(rel <= tol, "{what}: {name} moved {:.4}% ({x} vs {y})", rel * 100.0);
    }
}

#[test]
fn halving_the_step_moves_no_peak_by_more_than_0_04_percent() {
    // The README's figure, asserted as such: 0.04% (measured worst 0.036%, the semi-active seat's
    // peak at 12.2 m/s; the passive MR seat 0.025%, the hydraulic 0.021%; every other figure
    // under 0.01%). The README used to say 0.02%, which this bound, then 1e-3, did not check.
    let base = Config::default();
    for v0 in [6.71, 12.2] {
        for s in Suspension::ALL {
            let mut half = base.clone();
            half.numerics.time_step = base.numerics.time_step / 2.0;
            assert_close(&run(&base, s, v0), &run(&half, s, v0), 4e-4, &format!("{} at {v0} m/s", s.name()));
        }
    }
}

#[test]
fn default_control_period_matches_the_continuous_law() {
    // "Continuous": the law and lag sampled every 10 µs (ten times finer than the default).
    let base = Config::default();
    let mut fine = base.clone();
    fine.numerics.time_step = 1e-5;
    fine.numerics.control_period = 1e-5;
    for v0 in [6.71, 9.0, 12.2] {
        let s = Suspension::SemiActive;
        assert_close(&run(&base, s, v0), &run(&fine, s, v0), 1e-3, &format!("semi-active at {v0} m/s"));
    }
}

#[test]
fn a_1_ms_control_period_is_measurably_coarser() {
    // The real-time node's 1 kHz default: the seat peak moves by ~0.8%, so the offline default
    // (0.1 ms) is what reproduces the continuous law; this test keeps that contrast visible.
    let base = Config::default();
    let mut coarse = base.clone();
    coarse.numerics.control_period = 1e-3;
    let (a, b) = (run(&base, Suspension::SemiActive, 6.71), run(&coarse, Suspension::SemiActive, 6.71));
    let rel = (a.peaks.seat.decel_g - b.peaks.seat.decel_g).abs() / a.peaks.seat.decel_g;
    assert!((0.002..0.02).contains(&rel), "1 ms period moves the seat peak by {rel}");
}

#[test]
fn a_run_is_reproducible_bit_for_bit() {
    let cfg = Config::default();
    let a = offline_run(&cfg, RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03)).unwrap();
    let b = offline_run(&cfg, RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03)).unwrap();
    assert_eq!(a.history.len(), b.history.len());
    for i in 0..5 {
        assert!(a.history.acceleration[i].iter().zip(&b.history.acceleration[i]).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}
