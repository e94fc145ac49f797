//! Prints the sink-rate sweep's crossings and wall time (a quick look).
use seat_config::ModelConfig;
use seat_sim::studies;
fn main() {
    let cfg = ModelConfig::default();
    let rates = studies::sink_rates(6.1, 12.2, 0.1);
    let t0 = std::time::Instant::now();
    let s = studies::sweep(&cfg, &rates, 0.03, &seat_sim::Suspension::ALL, &injury::Thresholds::default(), &|| {}).unwrap();
    let el = t0.elapsed();
    for x in &s {
        println!("{}: {}", x.suspension.name(), serde_json::to_string(&x.crossings).unwrap());
        let last = x.rows.last().unwrap();
        println!("   at {}: {}", last.sink_rate, serde_json::to_string(last).unwrap());
    }
    println!("{} rates, elapsed {:?}", rates.len(), el);
    let freqs = studies::log_frequencies(0.5, 20.0, 40);
    let t0 = std::time::Instant::now();
    let v = studies::vibration(&cfg, &freqs, &seat_sim::Suspension::ALL, &|| {}).unwrap();
    let el = t0.elapsed();
    for (i, f) in freqs.iter().enumerate() {
        print!("{f:6.2} Hz");
        for x in &v {
            let t = x.rows[i].transmissibility;
            print!(
                " | {:5.2} {:5.2} {:5.2} {:5.2} {:5.2} s{:.3}",
                t.seat, t.pelvis, t.upper_torso, t.viscera, t.head, x.rows[i].stroke_amplitude_m
            );
        }
        println!();
    }
    println!("vibration elapsed {:?}", el);
}
