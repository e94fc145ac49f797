//! The default crash window holds the whole event: the rebound's
//! cervical tension is measured, and nothing reported changes when the window grows.

use seat_config::Config;
use seat_sim::Suspension;
use seat_studies::studies;

#[test]
fn the_default_window_measures_the_rebound_and_longer_windows_change_nothing() {
    let cfg = Config::default();
    assert_eq!(cfg.scenario.crash.run_duration, 0.3);
    let runs = studies::shock(&cfg, 6.71, 0.030, &Suspension::ALL).unwrap();
    // An independent integration of the same equations: bench/scipy_model.py (solve_ivp,
    // LSODA, no code shared with the engine) gives 0.7969 / 0.7755 / 0.7849 kN of cervical
    // tension (hydraulic, passive MR, semi-active) once the window reaches 0.2 s; suite
    // 15-model asserts the engine within 0.16% of it (tests/model/test_independent_model.py).
    // Here to two digits, tolerance 0.01 kN.
    for (r, want) in runs.iter().zip([0.80, 0.78, 0.78]) {
        let t = r.measures.forces_kn.upper_torso_tension;
        assert!((t - want).abs() < 0.01, "{}: tension {t} kN", r.suspension.name());
    }
    // The paper's 0.15 s window saw none of it.
    let mut short = cfg.clone();
    short.scenario.crash.run_duration = 0.15;
    for r in studies::shock(&short, 6.71, 0.030, &Suspension::ALL).unwrap() {
        assert_eq!(r.measures.forces_kn.upper_torso_tension, 0.0, "{}", r.suspension.name());
    }
    // 0.5 s: every measure is the same (the occupant has left the cushion by 0.3 s; without
    // weight it never comes back, so there is nothing more to wait for).
    let mut long = cfg.clone();
    long.scenario.crash.run_duration = 0.5;
    for (a, b) in runs.iter().zip(studies::shock(&long, 6.71, 0.030, &Suspension::ALL).unwrap()) {
        assert_eq!(a.measures, b.measures, "{}", a.suspension.name());
    }
}
