//! The loop through the instruments and the estimator against the ideal loop (the target:
//! within 2 % in every injury measure with the default DAQ, at 1 kHz and 10 kHz control).

use seat_config::Config;
use seat_studies::sensed::{sensing_study, sensing_variants};

#[test]
fn default_daq_is_within_two_percent_of_the_ideal_loop() {
    let cfg = Config::default();
    let variants = sensing_variants();
    let rows = sensing_study(&cfg, 6.71, &[1e-3, 1e-4], &variants[..1]).unwrap();
    for r in &rows {
        eprintln!("{} @ {} s: worst {:.4} {:?}", r.variant, r.control_period_s, r.worst_relative, r.measures);
        eprintln!("  errors {:?}", r.errors);
        for (name, _, rel) in &r.measures {
            assert!(rel.abs() < 0.02, "{name} moved {:.2} % at {} s", rel * 100.0, r.control_period_s);
        }
        assert!(r.beats_passive_mr);
        // The estimate itself: ż1 within 0.15 m/s and the stroke within 1 mm at every instant.
        assert!(r.errors.seat_velocity_max < 0.15 && r.errors.stroke_max < 1e-3, "{:?}", r.errors);
    }
}

#[test]
#[ignore = "the full degradation table: seat-testbed sensing prints it"]
fn degradation_table() {
    let cfg = Config::default();
    for r in sensing_study(&cfg, 6.71, &[1e-3, 1e-4], &sensing_variants()).unwrap() {
        eprintln!(
            "{:45} {:>7} worst {:>7.2}% beats {} errs {:?}",
            r.variant,
            r.control_period_s,
            r.worst_relative * 100.0,
            r.beats_passive_mr,
            r.errors
        );
    }
}

#[test]
fn a_recorded_drop_replays_through_the_estimator_and_the_law() {
    use seat_sim::{RunSpec, Suspension};
    use seat_studies::sensed::{record_drop, replay_drop};
    // A passive-MR drop as the default DAQ records it: the channels read what the instruments
    // would, and replaying them through the estimator and the paper's law (open loop) gives
    // commands in [0, F_max] that act. (Not the closed loop's commands: an open-loop replay of a
    // semi-active drop differs from the commands that flew by 243 N on average, p95 623 N, since
    // the law switches on the estimate. The replay's own determinism over DDS is asserted in
    // tests/pair/test_sensors.py: the bridge in lockstep gives replay_drop's commands to the bit.)
    let cfg = Config::default();
    let spec = RunSpec::crash(&cfg, Suspension::PassiveMr, 6.71, 0.03);
    let rec = record_drop(&cfg, spec, &cfg.sensors).unwrap();
    // 50 ms pre-trigger + 300 ms at 10 kHz, one frame per sample instant (the last at 0.3 s).
    assert_eq!(rec.frames.len(), 500 + 3001);
    assert!(rec.frames.iter().all(|f| f.floor_g.is_finite() && f.seat_g.is_finite() && f.stroke_mm.is_finite()));
    let pre = &rec.frames[..500];
    let mean = pre.iter().map(|f| f.floor_g).sum::<f64>() / 500.0;
    // +1 g before impact, read through the default +0.5 % scale and 0.5 m/s² bias: 1.056 g.
    let want = 1.005 + 0.5 / seat_config::G;
    assert!((mean - want).abs() < 0.005, "floor reads +1 g before impact: {mean}");
    let peak = rec.frames.iter().map(|f| f.floor_g).fold(f64::NEG_INFINITY, f64::max);
    // Half-sine peak pi v0 / (2 ts) = 351 m/s² = 35.8 g of deceleration: reads 1 + 35.8 g (+0.5 %).
    assert!((peak - 36.8).abs() < 0.5, "{peak}");
    let out = replay_drop(&cfg.model, &rec, &cfg.sensors).unwrap();
    assert_eq!(out.len(), 3001);
    let f_max = cfg.model.mr_damper.max_yield_force;
    assert!(out.iter().all(|(_, _, f)| (0.0..=f_max).contains(f)));
    assert!(out.iter().any(|(_, _, f)| *f > 0.5 * f_max), "the law acts on the replay");
}
