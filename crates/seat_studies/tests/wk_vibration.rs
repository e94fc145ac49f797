//! ISO 2631-1 Wk SEAT values (ISO 10326-1) of the vibration study's seats, checked against a
//! trapezoid computation written out here.

use injury::wk_weight;
use seat_config::Config;
use seat_sim::Suspension;
use seat_studies::studies::{self, Transmissibility, VibrationRow, VibrationSeries};

/// A floor PSD, (m/s²)²/Hz of f in Hz.
type Psd<'a> = &'a dyn Fn(f64) -> f64;

fn row(f: f64, t_seat: f64) -> VibrationRow {
    VibrationRow {
        frequency_hz: f,
        transmissibility: Transmissibility { seat: t_seat, pelvis: 1.0, upper_torso: 1.0, viscera: 1.0, head: 1.0 },
        stroke_amplitude_m: 0.0,
        end_stop_hit: false,
        settling_spread: 0.0,
        settled: true,
    }
}

/// The SEAT value by hand: each interval of the study's log grid split into `k` log-equal parts,
/// |T| linear in ln f on it, trapezoid rule on Wk²·G and Wk²·|T|²·G. Returns (floor a_w, seat a_w).
fn by_hand_k(rows: &[VibrationRow], psd: &dyn Fn(f64) -> f64, k: usize) -> (f64, f64) {
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for i in 0..rows.len() - 1 {
        let (a, b) = (&rows[i], &rows[i + 1]);
        for j in 0..k {
            let x = j as f64 / k as f64;
            let f = a.frequency_hz * (b.frequency_hz / a.frequency_hz).powf(x);
            pts.push((f, a.transmissibility.seat * (1.0 - x) + b.transmissibility.seat * x));
        }
    }
    let last = rows.last().unwrap();
    pts.push((last.frequency_hz, last.transmissibility.seat));
    let (mut floor, mut seat) = (0.0, 0.0);
    for w in pts.windows(2) {
        let g = |(f, t): (f64, f64)| {
            let w2 = wk_weight(f).powi(2) * psd(f);
            (w2, w2 * t * t)
        };
        let ((f0, s0), (f1, s1)) = (g(w[0]), g(w[1]));
        let df = w[1].0 - w[0].0;
        floor += 0.5 * (f0 + f1) * df;
        seat += 0.5 * (s0 + s1) * df;
    }
    (floor.sqrt(), seat.sqrt())
}

/// As the library: 64 parts ([`studies::SEAT_SUBDIVISIONS`]).
fn by_hand(rows: &[VibrationRow], psd: &dyn Fn(f64) -> f64) -> (f64, f64) {
    by_hand_k(rows, psd, 64)
}

#[test]
fn unit_transmissibility_has_seat_value_one() {
    let f = studies::log_frequencies(0.5, 20.0, 24);
    let series = vec![VibrationSeries { suspension: Suspension::Hydraulic, rows: f.iter().map(|&f| row(f, 1.0)).collect() }];
    for psd in [&studies::flat_floor_psd as &dyn Fn(f64) -> f64, &studies::helicopter_floor_psd(studies::UH60_BLADE_PASS_HZ)] {
        let v = studies::seat_values(&series, psd).unwrap();
        assert_eq!(v.len(), 1);
        assert!((v[0].value.seat - 1.0).abs() < 1e-9, "{:?}", v[0]);
    }
    // Half the transmissibility everywhere halves the weighted rms.
    let half = vec![VibrationSeries { suspension: Suspension::PassiveMr, rows: f.iter().map(|&f| row(f, 0.5)).collect() }];
    let v = studies::seat_values(&half, &studies::flat_floor_psd).unwrap();
    assert!((v[0].value.seat - 0.5).abs() < 1e-9);
    // One frequency is not a spectrum.
    let one = vec![VibrationSeries { suspension: Suspension::SemiActive, rows: vec![row(5.0, 1.0)] }];
    let e = studies::seat_values(&one, &studies::flat_floor_psd).unwrap_err().to_string();
    assert!(e.contains("semi-active") && e.contains("at least 2"), "{e}");
}

/// SEAT values measured on the 0.5-20 Hz, 24-point study (hydraulic, passive MR, semi-active).
const FLAT: [f64; 3] = [0.770266, 0.974228, 0.794569];
const HELICOPTER: [f64; 3] = [0.729755, 0.898287, 0.763579];

#[test]
fn seat_values_of_the_three_seats() {
    let f = studies::log_frequencies(0.5, 20.0, 24);
    let series = studies::vibration(&Config::default(), &f, &Suspension::ALL, &|| {}).unwrap();
    let heli = studies::helicopter_floor_psd(studies::UH60_BLADE_PASS_HZ);
    let spectra: [(&str, Psd, [f64; 3]); 2] = [("flat", &studies::flat_floor_psd, FLAT), ("helicopter 17.2 Hz", &heli, HELICOPTER)];
    for (name, psd, expected) in spectra {
        let v = studies::seat_values(&series, psd).unwrap();
        assert_eq!(v.iter().map(|x| x.suspension).collect::<Vec<_>>(), Suspension::ALL);
        for ((s, x), want) in series.iter().zip(&v).zip(expected) {
            let (floor, seat) = by_hand(&s.rows, psd);
            let (df, ds) = (x.value.floor_aw / floor - 1.0, x.value.seat_aw / seat - 1.0);
            println!(
                "{name:18} {:11} SEAT {:.6} (seat a_w {:.6} m/s², floor a_w {:.6} m/s²); by hand: floor {df:+.1e}, seat {ds:+.1e}",
                x.suspension.name(),
                x.value.seat,
                x.value.seat_aw,
                x.value.floor_aw,
            );
            // The same integral summed in another order: agreement to rounding (measured 1e-15).
            assert!(df.abs() < 1e-6 && ds.abs() < 1e-6, "{name} {:?}", x.suspension);
            assert!((x.value.seat / (seat / floor) - 1.0).abs() < 1e-6);
            // 64 parts per interval is converged: 8 times finer moves the SEAT value < 1e-5.
            let (floor8, seat8) = by_hand_k(&s.rows, psd, 512);
            let refine = (seat8 / floor8) / x.value.seat - 1.0;
            println!("{:>30} 512 parts per interval: {refine:+.1e}", "");
            assert!(refine.abs() < 1e-5, "{name} {:?}: {refine}", x.suspension);
            // The study's runs are deterministic; 1e-5 is the printed figures' rounding.
            assert!((x.value.seat / want - 1.0).abs() < 1e-5, "{name} {:?}: {} vs {want}", x.suspension, x.value.seat);
        }
        // On both spectra the hydraulic seat isolates best, the semi-active one next (it beats
        // the hydraulic seat over 3.5-9 Hz but loses at 2.5-3 Hz and above 10 Hz), and the
        // passive MR seat hardly isolates at all: its 1.5 kN yield force keeps the stroke locked
        // (|T| = 1.00 +- 0.03) except near 2.5 Hz and above 14 Hz.
        let seat: Vec<f64> = v.iter().map(|x| x.value.seat).collect();
        assert!(seat[0] < seat[2] && seat[2] < seat[1], "{name}: {seat:?}");
    }
}
