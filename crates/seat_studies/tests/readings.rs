//! The readings of ambiguous text are selectable and do what MODEL-NOTES says they do.

use seat_config::{Config, DisplacementOrigin};
use seat_sim::Suspension;
use seat_studies::studies;

fn with_origin(o: DisplacementOrigin) -> Config {
    let mut c = Config::default();
    c.model.mr_damper.displacement_origin = o;
    c
}

/// Eq. 12's origin: the crash (gravity `none`, rest stroke 0) is the same run under both
/// readings, bit for bit; the vibration study (gravity `static`) moves the MR seats, whose
/// yield force holds the weight at rest under `free_length` (the hydraulic seat has none and
/// stays put, bit for bit).
#[test]
fn the_free_length_origin_changes_the_vibration_study_and_not_the_crash() {
    let (rest, free) = (with_origin(DisplacementOrigin::Rest), with_origin(DisplacementOrigin::FreeLength));
    let crash = |c: &Config| studies::shock(c, 6.71, 0.03, &Suspension::ALL).unwrap();
    for (a, b) in crash(&rest).iter().zip(&crash(&free)) {
        assert_eq!(format!("{:?}", a.measures), format!("{:?}", b.measures), "{:?}", a.suspension);
    }
    let f = studies::log_frequencies(0.5, 20.0, 24);
    let vib = |c: &Config| studies::vibration(c, &f, &Suspension::ALL, &|| {}).unwrap();
    let (a, b) = (vib(&rest), vib(&free));
    for (sa, sb) in a.iter().zip(&b) {
        let moved = sa
            .rows
            .iter()
            .zip(&sb.rows)
            .flat_map(|(ra, rb)| {
                ra.transmissibility.as_array().into_iter().zip(rb.transmissibility.as_array()).map(|(x, y)| (y / x - 1.0).abs())
            })
            .fold(0.0, f64::max);
        println!("{:?}: transmissibility moves up to {:.1}% under free_length", sa.suspension, 100.0 * moved);
        match sa.suspension {
            Suspension::Hydraulic => assert_eq!(format!("{:?}", sa.rows), format!("{:?}", sb.rows)),
            // MODEL-NOTES: an independent integration moves MR transmissibilities by up to 80%.
            _ => assert!(moved > 0.2, "{:?} moved only {moved}", sa.suspension),
        }
    }
}
