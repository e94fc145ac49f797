//! The paper's claims (MODEL-NOTES.md, "What the paper claims") as assertions. Where the model
//! does not reproduce a claim the test asserts what it does do, and says so (README, "Where the
//! model departs from the paper").

use injury::Thresholds;
use seat_config::Config;
use seat_sim::{RunResult, Suspension};
use seat_studies::studies::{self, sink_rates};

fn shock_671() -> Vec<RunResult> {
    studies::shock(&Config::default(), 6.71, 0.030, &Suspension::ALL).unwrap()
}

fn by(runs: &[RunResult], s: Suspension) -> &RunResult {
    runs.iter().find(|r| r.suspension == s).unwrap()
}

/// Claim 1: at 6.71 m/s the seat's peak deceleration comes around 60 ms after impact, when the
/// suspension bottoms out on the end-stop.
#[test]
fn seat_peak_comes_near_60_ms_when_bottoming_out() {
    let runs = shock_671();
    for r in &runs {
        let m = &r.measures;
        let t = m.peaks.seat.time_s;
        assert!((0.050..=0.065).contains(&t), "{}: seat peak at {t} s", r.suspension.name());
        assert!(m.end_stop.hit, "{}: end-stop not reached", r.suspension.name());
        // The peak is the bottoming: it comes after the end-stop is first touched.
        assert!(m.end_stop.time_s.unwrap() < t);
        // Deceleration (not acceleration): z̈1 < 0 at the peak.
        let i = r.history.time.iter().position(|&x| x == t).unwrap();
        assert!(r.history.acceleration[0][i] < 0.0);
    }
}

/// Claim 1: the semi-active seat's peak is lower than the hydraulic one and ~6.4 ms later.
/// Measured: 6.6 ms later (within 1 ms). The passive MR seat's peak is 8.4 ms later; the paper
/// gives one delay for both MR seats.
#[test]
fn mr_seat_peaks_are_later_than_hydraulic() {
    let runs = shock_671();
    let t = |s| by(&runs, s).measures.peaks.seat.time_s;
    let semi = t(Suspension::SemiActive) - t(Suspension::Hydraulic);
    assert!((semi - 0.0064).abs() < 0.001, "semi-active delay {semi} s");
    let passive = t(Suspension::PassiveMr) - t(Suspension::Hydraulic);
    assert!((passive - 0.0084).abs() < 0.001, "passive MR delay {passive} s (paper: ~6.4 ms)");
}

/// Claim 1: the seat's peak deceleration is lower with MR than hydraulic. Reproduced for the
/// semi-active seat (52.6 g vs 54.0 g); NOT for the passive MR seat, whose constant 1.5 kN
/// yield force stiffens the bottoming (59.6 g).
#[test]
fn seat_peak_deceleration_orderings() {
    let runs = shock_671();
    let g = |s| by(&runs, s).measures.peaks.seat.decel_g;
    let (hyd, pmr, semi) = (g(Suspension::Hydraulic), g(Suspension::PassiveMr), g(Suspension::SemiActive));
    assert!((hyd - 53.98).abs() < 0.1, "hydraulic seat {hyd} g");
    assert!(semi < hyd, "semi-active {semi} g vs hydraulic {hyd} g");
    assert!(pmr > hyd, "passive MR {pmr} g: the model does not reproduce a lower passive-MR seat peak");
}

/// Claim 1: each body segment's peak is lower with MR (passive and semi-active) than hydraulic.
#[test]
fn every_body_segment_peak_is_lower_with_mr() {
    let runs = shock_671();
    let hyd = by(&runs, Suspension::Hydraulic).measures.peaks.as_array();
    for s in [Suspension::PassiveMr, Suspension::SemiActive] {
        let mr = by(&runs, s).measures.peaks.as_array();
        for (i, name) in seat_sim::SEGMENTS.iter().enumerate().skip(1) {
            assert!(mr[i].decel_g < hyd[i].decel_g, "{}: {name} {} g vs hydraulic {} g", s.name(), mr[i].decel_g, hyd[i].decel_g);
        }
    }
}

/// Claim 1: in shock the semi-active seat is about as good as the passive MR seat: every
/// segment force within 6% of each other (measured: at most 4.7%, cervical compression).
#[test]
fn semi_active_is_about_passive_mr_in_shock() {
    let runs = shock_671();
    let (p, s) = (by(&runs, Suspension::PassiveMr).measures, by(&runs, Suspension::SemiActive).measures);
    let pairs = [
        ("pelvis", p.forces_kn.pelvis, s.forces_kn.pelvis),
        ("cervical compression", p.forces_kn.upper_torso_compression, s.forces_kn.upper_torso_compression),
        ("viscera", p.forces_kn.viscera, s.forces_kn.viscera),
    ];
    for (name, a, b) in pairs {
        // The README's "forces within 5%".
        assert!((a - b).abs() / a < 0.05, "{name}: passive MR {a} kN vs semi-active {b} kN");
    }
    // HIC15 is small (~15) in both; within 20%.
    assert!((s.hic15 - p.hic15).abs() / p.hic15 < 0.2, "HIC15 {} vs {}", s.hic15, p.hic15);
}

fn sweep() -> Vec<studies::SweepSeries> {
    let cfg = Config::default();
    studies::sweep(&cfg, &sink_rates(6.1, 12.2, 0.1), 0.030, &Suspension::ALL, &Thresholds::default(), &|| {}).unwrap()
}

/// Claim 2: the sink rates at which the moderate thresholds are first crossed, within ±0.2 m/s
/// of the paper's (MR: pelvis 7.8, cervical compression 7.6, viscera 6.7; hydraulic: 7.3, 7.3,
/// 6.3), for both MR seats.
#[test]
fn moderate_threshold_crossings_match_the_paper() {
    let series = sweep();
    for s in &series {
        let (pelvis, comp, visc) = match s.suspension {
            Suspension::Hydraulic => (7.3, 7.3, 6.3),
            _ => (7.8, 7.6, 6.7),
        };
        let c = &s.crossings;
        for (name, got, paper) in [
            ("pelvis", c.pelvis.moderate, pelvis),
            ("cervical compression", c.upper_torso_compression.moderate, comp),
            ("viscera", c.viscera.moderate, visc),
        ] {
            let got = got.unwrap_or_else(|| panic!("{}: {name} never crosses", s.suspension.name()));
            assert!((got - paper).abs() <= 0.2, "{}: {name} crosses at {got:.2} m/s, paper {paper}", s.suspension.name());
        }
    }
}

/// Claim 2: no severe threshold is crossed from 6.1 to 12.2 m/s; cervical tension never reaches
/// 1.6 kN; HIC15 stays around or below 100 (max measured 102.0 at 12.2 m/s, hydraulic).
#[test]
fn no_severe_injury_and_low_hic_over_the_sweep() {
    let th = Thresholds::default();
    for s in sweep() {
        let c = &s.crossings;
        for (name, x) in [
            ("pelvis", c.pelvis),
            ("compression", c.upper_torso_compression),
            ("tension", c.upper_torso_tension),
            ("viscera", c.viscera),
            ("hic15", c.hic15),
        ] {
            assert_eq!(x.severe, None, "{}: {name} severe crossing", s.suspension.name());
        }
        assert_eq!(c.upper_torso_tension.moderate, None);
        for r in &s.rows {
            assert!(r.forces_kn.upper_torso_tension < th.upper_torso_tension.moderate / 1e3);
            // The README's "HIC15 <= 102" (its table: 102.0, 99.0, 101.9 at 12.2 m/s).
            assert!(r.hic15 <= 102.05, "{} at {}: HIC15 {}", s.suspension.name(), r.sink_rate, r.hic15);
            assert!(r.hic15 > 0.0);
        }
        // HIC rises with the sink rate: the highest value is at 12.2 m/s, close to 100.
        let last = s.rows.last().unwrap();
        assert!((95.0..=102.05).contains(&last.hic15), "{}: {}", s.suspension.name(), last.hic15);
    }
}

/// Claim 2 ordering: the hydraulic seat crosses every moderate threshold at a lower sink rate
/// than either MR seat.
#[test]
fn hydraulic_crosses_first() {
    let series = sweep();
    let get = |s: Suspension| series.iter().find(|x| x.suspension == s).unwrap().crossings.clone();
    let h = get(Suspension::Hydraulic);
    for s in [Suspension::PassiveMr, Suspension::SemiActive] {
        let m = get(s);
        assert!(m.pelvis.moderate.unwrap() > h.pelvis.moderate.unwrap() + 0.2);
        assert!(m.upper_torso_compression.moderate.unwrap() > h.upper_torso_compression.moderate.unwrap() + 0.1);
        assert!(m.viscera.moderate.unwrap() > h.viscera.moderate.unwrap() + 0.1);
    }
}
