//! A streamed run (`Recording::Stream`: no history kept, the node's recording mode) gives the same
//! rows and the same measures as a fully recorded one.

use seat_config::Config;
use seat_sim::{HistoryRow, Recording, RunSpec, Simulation, Suspension};
use seat_studies::{closed_loop, RclfController};

fn run(cfg: &Config, suspension: Suspension, recording: Recording) -> (Vec<HistoryRow>, seat_sim::RunMeasures) {
    let mut spec = RunSpec::crash(cfg, suspension, 6.71, 0.03);
    spec.recording = recording;
    spec.duration = 0.3;
    let mut sim = Simulation::new(&cfg.model, spec).unwrap();
    let mut law = RclfController::from_model(&cfg.model).unwrap();
    let mut rows = Vec::new();
    // The closed loop, one period at a time, collecting what a recorder would get.
    while !sim.is_finished() {
        let s = sim.sample_now();
        let (f, d) = if suspension.is_controlled() {
            seat_studies::SeatController::command(&mut law, &s).unwrap()
        } else {
            (sim.passive_yield_force(), sim.passive_yield_force())
        };
        sim.advance(f, d).unwrap();
        rows.extend_from_slice(sim.streamed_rows());
    }
    if recording == Recording::Full {
        rows = (0..sim.history().len()).map(|i| sim.history().row(i)).collect();
    } else {
        assert_eq!(sim.history().len(), 0, "a streamed run keeps no history");
    }
    (rows, sim.finish(&cfg.model).measures)
}

#[test]
fn streamed_equals_full() {
    let cfg = Config::default();
    for s in Suspension::ALL {
        let (rf, mf) = run(&cfg, s, Recording::Full);
        let (rs, ms) = run(&cfg, s, Recording::Stream);
        assert_eq!(rf.len(), 3001);
        assert_eq!(rf, rs, "{s:?}: rows differ");
        let rel = (mf.hic15 - ms.hic15).abs() / mf.hic15;
        assert!(rel < 1e-12, "{s:?}: HIC15 {} vs {}", mf.hic15, ms.hic15);
        let mut ms2 = ms;
        ms2.hic15 = mf.hic15;
        assert_eq!(mf, ms2, "{s:?}: measures differ");
        // Measures only (the sweep's and the comparison's mode): no rows, the same measures bit
        // for bit.
        let (rm, mm) = run(&cfg, s, Recording::Measures);
        assert!(rm.is_empty(), "{s:?}: a measures-only run hands out no rows");
        assert_eq!(format!("{mf:?}"), format!("{mm:?}"), "{s:?}: measures-only differs");
    }
    // And the offline loop helper agrees with it (the same engine).
    let full = closed_loop(
        &cfg.model,
        RunSpec::crash(&cfg, Suspension::SemiActive, 6.71, 0.03),
        &mut RclfController::from_model(&cfg.model).unwrap(),
    )
    .unwrap();
    assert_eq!(full.history().len(), 3001);
}

/// The vibration study's streamed steady state (Recording::Rms) gives the transmissibilities and
/// stroke figures of the recorded history bit for bit.
#[test]
fn streamed_vibration_equals_the_recorded_history() {
    let cfg = Config::default();
    for s in Suspension::ALL {
        for f in [0.5, 1.9, 4.7, 17.0] {
            let a = seat_studies::studies::vibration_point(&cfg, s, f).unwrap();
            let b = seat_studies::studies::vibration_point_from_history(&cfg, s, f).unwrap();
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "{s:?} at {f} Hz");
        }
    }
}
