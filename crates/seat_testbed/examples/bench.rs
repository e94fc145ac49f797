//! Wall time of the three studies as `seat-testbed` runs them (engine calls plus measures), the
//! median of N repetitions, as JSON for bench/run.sh. Not a test: timings depend on the machine.
//!
//! `cargo run --release -p seat_testbed --example bench -- [N]`

use std::time::Instant;

use injury::Thresholds;
use seat_config::Config;
use seat_sim::Suspension;
use seat_studies::studies;

fn median_ms(n: usize, mut f: impl FnMut()) -> (f64, Vec<f64>) {
    f(); // warm-up: rayon's pool and the page cache, which a CLI run pays once too
    let mut v: Vec<f64> = (0..n)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v)
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(11).max(1);
    let cfg = Config::default();
    let th = Thresholds::default();
    let all = Suspension::ALL;
    let ts = cfg.scenario.crash.duration;
    let (shock, _) = median_ms(n, || {
        studies::shock(&cfg, 6.71, ts, &all).expect("shock");
    });
    let rates = studies::sink_rates(6.1, 12.2, 0.1);
    let (sweep, _) = median_ms(n, || {
        studies::sweep(&cfg, &rates, ts, &all, &th, &|| {}).expect("sweep");
    });
    let freqs = studies::log_frequencies(0.5, 20.0, 40);
    // Vibration takes seconds: fewer repetitions keep the whole bench under a minute.
    let (vibration, _) = median_ms(n.min(3), || {
        studies::vibration(&cfg, &freqs, &all, &|| {}).expect("vibration");
    });
    println!(
        "{}",
        serde_json::json!({
            "repetitions": n,
            "vibration_repetitions": n.min(3),
            "threads": rayon::current_num_threads(),
            "shock_ms": shock, "shock_runs": all.len(),
            "sweep_ms": sweep, "sweep_runs": rates.len() * all.len(),
            "vibration_ms": vibration, "vibration_runs": freqs.len() * all.len(),
        })
    );
}
