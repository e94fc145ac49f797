//! Certification measures: J211-filtered channels on a simulated 6.71 m/s crash,
//! against the unfiltered RunMeasures of the same run, and the same code on the run's CSV.

use seat_config::Config;
use seat_sim::{certification, history_from_channels_csv, CertificationError, History, RunMeasures, RunSpec, Simulation, Suspension};

/// A passive seat's crash at the paper's 6.71 m/s, 30 ms half-sine, default 10 kHz steps.
fn crash(s: Suspension) -> (History, RunMeasures) {
    let cfg = Config::default();
    assert_eq!(cfg.numerics.time_step, 1e-4);
    let mut sim = Simulation::new(&cfg.model, RunSpec::crash(&cfg, s, 6.71, 0.03)).unwrap();
    while !sim.is_finished() {
        let f0 = sim.passive_yield_force();
        sim.advance(f0, f0).unwrap();
    }
    let m = RunMeasures::from_history(&cfg.model, sim.plant(), sim.history());
    (sim.history().clone(), m)
}

fn csv_of(h: &History, every: usize) -> Vec<u8> {
    let mut bytes = Vec::new();
    h.write_csv(&mut bytes, every).unwrap();
    bytes
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn filtered_against_unfiltered_at_10_khz() {
    for s in [Suspension::Hydraulic, Suspension::PassiveMr] {
        let (h, m) = crash(s);
        let c = certification(&h).unwrap();
        println!(
            "{:11} lumbar {:.5} kN (unfiltered {:.5}, {:+.2e})  HIC15 {:.4} ({:.4}, {:+.2e})  DRI {:.4} ({:.4}, {:+.2e})",
            s.name(),
            c.lumbar_load_kn,
            m.lumbar_load_kn,
            c.lumbar_load_kn / m.lumbar_load_kn - 1.0,
            c.hic15,
            m.hic15,
            c.hic15 / m.hic15 - 1.0,
            c.dri,
            m.dri,
            c.dri / m.dri - 1.0,
        );
        println!(
            "{:11} seat {:.3} g (unfiltered {:.3}, {:+.2e})  pelvis {:.3} g ({:.3}, {:+.2e})  head {:.3} g ({:.3}, {:+.2e})  torso {:.3} g ({:.3})",
            "",
            c.seat_peak_g,
            m.peaks.seat.decel_g,
            c.seat_peak_g / m.peaks.seat.decel_g - 1.0,
            c.pelvis_peak_g,
            m.peaks.pelvis.decel_g,
            c.pelvis_peak_g / m.peaks.pelvis.decel_g - 1.0,
            c.head_peak_g,
            m.peaks.head.decel_g,
            c.head_peak_g / m.peaks.head.decel_g - 1.0,
            c.upper_torso_peak_g,
            m.peaks.upper_torso.decel_g,
        );
        assert_eq!(c.sample_rate_hz.round(), 10_000.0);
        let classes: Vec<(&str, u32)> = c.classes.iter().map(|(n, k)| (n.as_str(), *k)).collect();
        assert_eq!(
            classes,
            [
                ("head_acceleration", 1000),
                ("seat_acceleration", 180),
                ("pelvis_acceleration", 180),
                ("upper_torso_acceleration", 180),
                ("floor_acceleration", 60),
                ("lumbar_load", 600),
            ]
        );
        // The smooth channels. Each pass of J211's filter is a 2-pole Butterworth at 2.0775·CFC,
        // gain 1/sqrt(1 + (f/fc)^4), so the pair passes f at 1 - (f/fc)^4: for the spine force's
        // and the head's content (the body's modes, below ~30 Hz) through CFC 600 (fc = 1246 Hz)
        // and CFC 1000 (fc = 2078 Hz) that is 1 - 4e-7 at most, and the peaks, which are
        // rounded crests, move by less still: measured 7.6e-10 (lumbar) and 5.5e-10 (HIC15)
        // relative. 1e-6 keeps three decades of margin (the brief asked for "a few %" and 1%).
        assert!(rel(c.lumbar_load_kn, m.lumbar_load_kn) < 1e-6, "{s:?} lumbar");
        assert!(rel(c.hic15, m.hic15) < 1e-6, "{s:?} HIC15");
        assert!(rel(c.head_peak_g, m.peaks.head.decel_g) < 1e-6, "{s:?} head");
        // The pelvis (CFC 180, fc = 374 Hz) is as smooth: measured -1.3e-5 / -5.5e-6.
        assert!(rel(c.pelvis_peak_g, m.peaks.pelvis.decel_g) < 1e-4, "{s:?} pelvis");
        // DRI integrates the seat pan's acceleration through an 8.4 Hz spine: the filter's
        // changes to the pan's fast features hardly reach it (measured -1.5e-5 / +1.2e-4).
        assert!(rel(c.dri, m.dri) < 1e-3, "{s:?} DRI");
        // The seat pan's peak is the end-stop contact, a 54-60 g hump about 5 ms wide at 60% (its
        // crest a rounded maximum), not a spike: CFC 180 (-3 dB at 300 Hz) moves it by well
        // under 1%, and not always down. Hydraulic: the crest is lowered by 0.14%. Passive MR:
        // 1.8 ms after the crest the damper's yield force reverses (+1.5 kN to -1.5 kN within
        // 0.2 ms as the stroke turns), a 24 g step in z̈1; the zero-phase filter spreads that step
        // both ways in time and its overshoot lands on the crest, raising it by 0.62%.
        let seat = c.seat_peak_g / m.peaks.seat.decel_g - 1.0;
        assert!(seat.abs() < 0.01, "{s:?} seat {seat}");
        match s {
            Suspension::Hydraulic => assert!(seat < 0.0, "hydraulic seat: filtered {} vs {}", c.seat_peak_g, m.peaks.seat.decel_g),
            _ => assert!(seat > 0.0, "passive MR seat: filtered {} vs {}", c.seat_peak_g, m.peaks.seat.decel_g),
        }
    }
}

#[test]
fn csv_round_trip_certifies_identically() {
    let (h, _) = crash(Suspension::PassiveMr);
    let direct = certification(&h).unwrap();
    let bytes = csv_of(&h, 1);
    let back = history_from_channels_csv(bytes.as_slice()).unwrap();
    assert_eq!(certification(&back).unwrap(), direct);
    // The channel reader reads a full CSV as History::read_csv does, column for column.
    let full = History::read_csv(bytes.as_slice()).unwrap();
    assert_eq!(format!("{full:?}"), format!("{back:?}"));
}

/// A rig's recording: a few named columns in its own order, spaces after the commas.
fn rig_csv(h: &History, every: usize) -> String {
    let mut s = String::from("lumbar_load_n, time_s, seat_acceleration_m_s2, stroke_m\n");
    for i in (0..h.len()).step_by(every) {
        s += &format!("{:?}, {:?}, {:?}, {:?}\n", h.lumbar_load[i], h.time[i], h.acceleration[0][i], h.stroke[i]);
    }
    s
}

#[test]
fn channel_subset_gives_nan_for_the_missing() {
    let (h, _) = crash(Suspension::PassiveMr);
    let full = certification(&h).unwrap();
    let rig = history_from_channels_csv(rig_csv(&h, 1).as_bytes()).unwrap();
    assert_eq!(rig.len(), h.len());
    assert!(rig.acceleration[4].iter().all(|v| v.is_nan()));
    let c = certification(&rig).unwrap();
    // The recorded channels give the same numbers as the simulation's history.
    assert_eq!((c.lumbar_load_kn, c.dri, c.seat_peak_g), (full.lumbar_load_kn, full.dri, full.seat_peak_g));
    for (name, v) in [
        ("hic15", c.hic15),
        ("head", c.head_peak_g),
        ("pelvis", c.pelvis_peak_g),
        ("torso", c.upper_torso_peak_g),
        ("floor", c.floor_peak_g),
    ] {
        assert!(v.is_nan(), "{name} = {v}");
    }
    assert!(c.hic15_window_s.iter().all(|v| v.is_nan()));
    let classes: Vec<(&str, u32)> = c.classes.iter().map(|(n, k)| (n.as_str(), *k)).collect();
    assert_eq!(classes, [("seat_acceleration", 180), ("lumbar_load", 600)]);

    // At 2 kHz the seat channel (CFC 180 needs 1.8 kHz) can be certified once the lumbar load
    // (CFC 600 needs 6 kHz) is left out; its DRI is the 10 kHz one to 0.5%.
    let mut slow = History::default();
    for i in (0..h.len()).step_by(5) {
        slow.time.push(h.time[i]);
        slow.acceleration[0].push(h.acceleration[0][i]);
    }
    let c2 = certification(&slow).unwrap();
    println!("DRI at 2 kHz {:.4} vs 10 kHz {:.4}; seat peak {:.3} g vs {:.3} g", c2.dri, full.dri, c2.seat_peak_g, full.seat_peak_g);
    assert_eq!(c2.sample_rate_hz.round(), 2000.0);
    assert!(rel(c2.dri, full.dri) < 0.005);
}

#[test]
fn non_uniform_time_is_refused() {
    let (mut h, _) = crash(Suspension::Hydraulic);
    h.time[100] += 1e-9; // the steps either side move by 1e-5 relative
    let e = certification(&h).unwrap_err();
    assert!(matches!(e, CertificationError::NonUniform { index: 100, .. }), "{e:?}");
    let msg = e.to_string();
    println!("{msg}");
    assert!(msg.contains("time_s is not uniformly sampled") && msg.contains("1e-6"), "{msg}");
    // The same from a CSV.
    let (mut h, _) = crash(Suspension::Hydraulic);
    h.time[101] = 0.01011;
    let e = certification(&history_from_channels_csv(rig_csv(&h, 1).as_bytes()).unwrap()).unwrap_err();
    assert!(matches!(e, CertificationError::NonUniform { index: 101, .. }), "{e:?}");
}

#[test]
fn too_slow_a_rate_is_refused_naming_the_channels() {
    let (h, _) = crash(Suspension::PassiveMr);
    // 5 kHz: too slow for the head (CFC 1000: 10 kHz) and the lumbar load (CFC 600: 6 kHz).
    let five = history_from_channels_csv(csv_of(&h, 2).as_slice()).unwrap();
    let e = certification(&five).unwrap_err();
    let msg = e.to_string();
    println!("{msg}");
    match &e {
        CertificationError::SampleRateTooLow { rate_hz, needed_hz, channels, .. } => {
            assert!((rate_hz - 5000.0).abs() < 1e-6 && *needed_hz == 10_000.0, "{e:?}");
            assert_eq!(channels, &["head_acceleration", "lumbar_load"]);
        }
        _ => panic!("{e:?}"),
    }
    assert!(
        msg.contains("head_acceleration (CFC 1000 needs >= 10000 Hz)") && msg.contains("lumbar_load (CFC 600 needs >= 6000 Hz)"),
        "{msg}"
    );
    // 5 kHz is enough for the seat and the lumbar load's absence is not an error.
    let rig = history_from_channels_csv(rig_csv(&h, 2).as_bytes()).unwrap();
    let e = certification(&rig).unwrap_err().to_string();
    assert!(e.contains("lumbar_load") && !e.contains("seat_acceleration"), "{e}");
}

#[test]
fn reader_refuses_what_it_cannot_place() {
    let e = history_from_channels_csv("time_s,head_accel\n0,1\n".as_bytes()).unwrap_err().to_string();
    assert!(e.contains("unknown column `head_accel`") && e.contains("head_acceleration_m_s2"), "{e}");
    let e = history_from_channels_csv("seat_acceleration_m_s2\n1\n".as_bytes()).unwrap_err().to_string();
    assert!(e.contains("no time_s column"), "{e}");
    let e = history_from_channels_csv("time_s,stroke_m,time_s\n0,1,0\n".as_bytes()).unwrap_err().to_string();
    assert!(e.contains("`time_s` appears twice"), "{e}");
    let e = history_from_channels_csv("time_s,stroke_m\n0,1\n1e-4,x\n".as_bytes()).unwrap_err().to_string();
    assert!(e.contains("line 3, column stroke_m: `x` is not a number"), "{e}");
    // A column NaN in places is a damaged record, named.
    let h = history_from_channels_csv("time_s,pelvis_acceleration_m_s2\n0,1\n1e-4,NaN\n2e-4,1\n".as_bytes()).unwrap();
    let e = certification(&h).unwrap_err().to_string();
    assert!(e.contains("pelvis_acceleration_m_s2[1] = NaN"), "{e}");
}
