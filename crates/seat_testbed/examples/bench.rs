//! Wall time of the offline engine's studies as `seat-testbed` runs them (engine calls plus
//! measures), the median of N repetitions, as JSON for bench/run.sh. Not a test: timings depend
//! on the machine. `figures` (plots and files included) is timed by bench/run.sh as a process.
//!
//! `cargo run --release -p seat_testbed --example bench -- [N]`

use std::time::Instant;

use injury::Thresholds;
use seat_config::Config;
use seat_sim::Suspension;
use seat_studies::compare::{self, Grid, Objective};
use seat_studies::studies;

/// (median, every run) in ms of `n` runs of `f` after one warm-up.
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
    // The studies that take seconds get fewer repetitions: the whole bench stays near a minute.
    let few = n.min(3);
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
    let (vibration, _) = median_ms(few, || {
        studies::vibration(&cfg, &freqs, &all, &|| {}).expect("vibration");
    });
    // `compare`: the grid (630 runs); `compare --bound`'s extra work: the nine bounds.
    let grid = Grid::default();
    let (compare_grid, _) = median_ms(few, || {
        compare::compare(&cfg, &grid, &|_, _| {}).expect("compare");
    });
    let (bounds, _) = median_ms(few, || {
        compare::bounds(&cfg, &grid, Objective::LumbarLoad, 50, 0.15).expect("bounds");
    });
    let cases = grid.laws.len() * grid.occupants.len() * grid.pulses.len() * grid.sink_rate_fractions.len();
    println!(
        "{}",
        serde_json::json!({
            "repetitions": n,
            "few_repetitions": few,
            "threads": rayon::current_num_threads(),
            "shock_ms": shock, "shock_runs": all.len(),
            "sweep_ms": sweep, "sweep_runs": rates.len() * all.len(),
            "vibration_ms": vibration, "vibration_runs": freqs.len() * all.len(),
            "compare_ms": compare_grid, "compare_runs": cases,
            "bounds_ms": bounds, "bounds_runs": grid.occupants.len() * grid.pulses.len(),
        })
    );
}
