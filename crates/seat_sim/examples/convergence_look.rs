//! Prints how the 6.71 m/s peaks move when the step or the control period is halved.
use seat_config::ModelConfig;
use seat_sim::{offline_run, RunMeasures, RunSpec, Suspension};
fn vals(m: &RunMeasures) -> Vec<f64> {
    let mut v: Vec<f64> = m.peaks.as_array().iter().map(|p| p.decel_g).collect();
    v.extend([m.forces_kn.pelvis, m.forces_kn.upper_torso_compression, m.forces_kn.viscera, m.hic15, m.max_stroke_m]);
    v
}
fn main() {
    let base = ModelConfig::default();
    for s in Suspension::ALL {
        for (dt, cp) in [
            (1e-4, 1e-4),
            (5e-5, 1e-4),
            (2.5e-5, 1e-4),
            (1.25e-5, 1e-4),
            (5e-5, 5e-5),
            (2.5e-5, 2.5e-5),
            (1e-5, 1e-5),
            (5e-5, 5e-4),
            (5e-5, 1e-3),
        ] {
            let mut cfg = base.clone();
            cfg.numerics.time_step = dt;
            cfg.controller.control_period = cp;
            let r = offline_run(&cfg, RunSpec::crash(&cfg, s, 6.71, 0.03)).unwrap();
            let v = vals(&r.measures);
            println!(
                "{:12} dt {:8.2e} cp {:8.2e}: {}",
                s.name(),
                dt,
                cp,
                v.iter().map(|x| format!("{x:9.5}")).collect::<Vec<_>>().join(" ")
            );
        }
    }
}
