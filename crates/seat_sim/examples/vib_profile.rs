//! Times single vibration runs (a quick look at the per-step cost).
use seat_config::ModelConfig;
use seat_sim::{studies, Suspension};
fn main() {
    let cfg = ModelConfig::default();
    for s in Suspension::ALL {
        for f in [0.5, 5.0] {
            let t0 = std::time::Instant::now();
            let n = 5;
            for _ in 0..n {
                std::hint::black_box(studies::vibration_point(&cfg, s, f).unwrap());
            }
            let el = t0.elapsed().as_secs_f64() / n as f64;
            let (settle, total) = (cfg.vibration.settle_time, 0.0);
            let _ = (settle, total);
            let sim_s = {
                let p = 1.0 / f;
                let sc = (cfg.vibration.settle_time / p).ceil().max(2.0);
                sc * p + 4.0 * p
            };
            println!("{} {f} Hz: {:.2} ms for {sim_s} s sim = {:.0} ns/step", s.name(), el * 1e3, el / (sim_s / 1e-4) * 1e9);
        }
    }
}
