//! Prints the 6.71 m/s crash measures of each suspension and the wall time (a quick look).
use seat_config::ModelConfig;
use seat_sim::studies;
fn main() {
    let cfg = ModelConfig::default();
    let v0: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(6.71);
    let t0 = std::time::Instant::now();
    let runs = studies::shock(&cfg, v0, 0.03, &seat_sim::Suspension::ALL).unwrap();
    let el = t0.elapsed();
    for r in &runs {
        println!("{}: {}", r.suspension.name(), serde_json::to_string(&r.measures).unwrap());
    }
    println!("elapsed {:?}", el);
}
