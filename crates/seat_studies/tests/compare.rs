//! The comparison and the bound: every law in range, the bound never beaten, the physical floor
//! never beaten.

use seat_config::{Config, Occupant, PulsePreset};
use seat_studies::compare::{self, Objective, LAWS};

#[test]
fn the_bound_is_never_beaten_by_a_law_nor_the_physical_floor_by_the_bound() {
    let base = Config::default();
    let (segments, horizon) = (50, 0.15);
    for occupant in [Occupant::Hybrid3Male50th, Occupant::Hybrid3Male95th] {
        let cfg = compare::case_config(&base, occupant, PulsePreset::Paper, 6.71);
        let starts: Vec<Vec<f64>> = LAWS[1..].iter().map(|l| compare::law_history(&cfg, l, segments, horizon).unwrap()).collect();
        let t0 = std::time::Instant::now();
        let b = compare::bound(&cfg, Objective::LumbarLoad, segments, horizon, &starts).unwrap();
        eprintln!("{}: bound {:.3} kN in {} evaluations, {:.1} s", occupant.name(), b.value, b.evaluations, t0.elapsed().as_secs_f64());
        let f_max = cfg.model.mr_damper.max_yield_force;
        assert!(b.yield_force.iter().all(|f| (0.0..=f_max).contains(f)));
        assert_eq!(b.value, b.measures.lumbar_load_kn);
        for l in LAWS {
            let r = compare::run_case(&base, l, occupant, PulsePreset::Paper, 6.71, None).unwrap();
            eprintln!("  {l}: lumbar {:.3} kN, seat {:.1} g", r.measures.lumbar_load_kn, r.measures.peaks.seat.decel_g);
            if l != "hydraulic" {
                assert!(b.value <= r.measures.lumbar_load_kn, "{l} beats the bound: {} < {}", r.measures.lumbar_load_kn, b.value);
            }
        }
        assert!(b.measures.peaks.seat.decel_g >= b.physical_floor_g, "{} g < {} g", b.measures.peaks.seat.decel_g, b.physical_floor_g);
    }
}

/// The resumed search is the plain compass search, trial for trial: on every pulse and occupant
/// of the default grid (the nine cases of `compare --bound`), for both objectives, the same
/// history, value, measures and evaluation count as every trial run whole from t = 0.
#[test]
fn the_resumed_bound_equals_the_plain_compass_search_on_all_nine_cases() {
    let base = Config::default();
    let (segments, horizon) = (50, 0.15);
    let mut jobs = Vec::new();
    for pulse in PulsePreset::ALL {
        for occupant in Occupant::PRESETS {
            jobs.push((pulse, occupant, Objective::LumbarLoad));
        }
    }
    // The other objective on one case (the CLI's --objective seat-deceleration).
    jobs.push((PulsePreset::Paper, Occupant::Hybrid3Male50th, Objective::SeatDeceleration));
    let check = |&(pulse, occupant, objective): &(PulsePreset, Occupant, Objective)| {
        let cfg = compare::case_config(&base, occupant, pulse, pulse.pulse().1);
        let starts: Vec<Vec<f64>> = LAWS[1..].iter().map(|l| compare::law_history(&cfg, l, segments, horizon).unwrap()).collect();
        let (t0, fast) = (std::time::Instant::now(), compare::bound(&cfg, objective, segments, horizon, &starts).unwrap());
        let (t1, plain) = (std::time::Instant::now(), compare::bound_by_full_runs(&cfg, objective, segments, horizon, &starts).unwrap());
        eprintln!(
            "{} {} {objective:?}: {:.4} in {} evaluations; resumed {:.2} s, plain {:.2} s",
            pulse.name(),
            occupant.name(),
            fast.value,
            fast.evaluations,
            t1.duration_since(t0).as_secs_f64(),
            t1.elapsed().as_secs_f64()
        );
        assert_eq!(format!("{fast:?}"), format!("{plain:?}"), "{} {}", pulse.name(), occupant.name());
    };
    std::thread::scope(|s| {
        let (a, b) = jobs.split_at(jobs.len() / 2);
        let h = s.spawn(|| a.iter().for_each(check));
        b.iter().for_each(check);
        h.join().unwrap();
    });
}
