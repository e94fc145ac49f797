//! Times one crash run's parts (integration, measures) sequentially: a quick look.
use seat_config::ModelConfig;
use seat_sim::{offline_run, RunMeasures, RunSpec, Simulation, Suspension};
fn main() {
    let cfg = ModelConfig::default();
    let n = 200;
    for s in Suspension::ALL {
        let t0 = std::time::Instant::now();
        let mut last = None;
        for _ in 0..n {
            last = Some(offline_run(&cfg, RunSpec::crash(&cfg, s, 6.71, 0.03)).unwrap());
        }
        let run = t0.elapsed() / n;
        let r = last.unwrap();
        let sim = Simulation::new(&cfg, RunSpec::crash(&cfg, s, 6.71, 0.03)).unwrap();
        let t0 = std::time::Instant::now();
        for _ in 0..n {
            std::hint::black_box(RunMeasures::from_history(&cfg, sim.plant(), &r.history));
        }
        let meas = t0.elapsed() / n;
        let t0 = std::time::Instant::now();
        let g: Vec<f64> = r.history.acceleration[4].iter().map(|a| a / 9.80665).collect();
        for _ in 0..n {
            std::hint::black_box(injury::hic15(&r.history.time, &g));
        }
        let hic = t0.elapsed() / n;
        println!("{}: run {:?} (of which measures {:?}, hic {:?}), {} samples", s.name(), run, meas, hic, r.history.len());
    }
    let mut seq = Vec::new();
    let mut par = Vec::new();
    for _ in 0..51 {
        let t0 = std::time::Instant::now();
        for s in Suspension::ALL {
            std::hint::black_box(offline_run(&cfg, RunSpec::crash(&cfg, s, 6.71, 0.03)).unwrap());
        }
        seq.push(t0.elapsed().as_secs_f64() * 1e3);
        let t0 = std::time::Instant::now();
        std::hint::black_box(seat_sim::studies::shock(&cfg, 6.71, 0.03, &Suspension::ALL).unwrap());
        par.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    let mut scoped = Vec::new();
    for _ in 0..51 {
        let t0 = std::time::Instant::now();
        std::thread::scope(|sc| {
            let h = sc.spawn(|| offline_run(&cfg, RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03)).unwrap());
            for s in [Suspension::Hydraulic, Suspension::PassiveMr] {
                std::hint::black_box(offline_run(&cfg, RunSpec::crash(&cfg, s, 6.71, 0.03)).unwrap());
            }
            std::hint::black_box(h.join().unwrap());
        });
        scoped.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    scoped.sort_by(f64::total_cmp);
    println!("scoped thread median {:.3} ms", scoped[25]);
    seq.sort_by(f64::total_cmp);
    par.sort_by(f64::total_cmp);
    println!("three crash runs: sequential median {:.3} ms, rayon median {:.3} ms", seq[25], par[25]);
}

#[allow(dead_code)]
fn unused() {}
