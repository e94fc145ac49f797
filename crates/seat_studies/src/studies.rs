//! The paper's three studies: the crash at one sink rate (Fig. 4), the sink-rate sweep (Fig. 5)
//! and the vibration transmissibility (Fig. 3). Runs are independent, so the sweeps use every
//! core (rayon).

use injury::{first_crossing, rms_over, Thresholds};
use rayon::prelude::*;
use seat_config::Config;
use std::sync::Arc;

use seat_sim::{FloorSteps, ForcesKn, Recording, RunError, RunMeasures, RunResult, RunSpec, Simulation, Suspension};
use serde::Serialize;

use crate::closed_loop::{drive, offline_run, offline_simulation, RclfController};

/// Fig. 4: one crash per suspension. Sequential: three sub-millisecond runs finish sooner on
/// one thread than handed to a pool (measured 0.9 ms vs 1.3 ms on a busy 2-core machine).
pub fn shock(cfg: &Config, sink_rate: f64, duration: f64, suspensions: &[Suspension]) -> Result<Vec<RunResult>, RunError> {
    suspensions.iter().map(|&s| offline_run(cfg, RunSpec::crash(cfg, s, sink_rate, duration))).collect()
}

/// As [`shock`], the semi-active seat's controller reading the estimate built from the rig's
/// instruments (`cfg.sensors`) instead of the state (the passive seats have no controller).
pub fn shock_through_sensors(cfg: &Config, sink_rate: f64, duration: f64, suspensions: &[Suspension]) -> Result<Vec<RunResult>, RunError> {
    suspensions
        .iter()
        .map(|&s| {
            let spec = RunSpec::crash(cfg, s, sink_rate, duration);
            if s.is_controlled() {
                let mut law = crate::RclfController::from_model(&cfg.model)?;
                Ok(crate::sensed::sensed_loop(&cfg.model, spec, &cfg.sensors, &mut law)?.simulation.finish(&cfg.model))
            } else {
                offline_run(cfg, spec)
            }
        })
        .collect()
}

/// One sink rate of the sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepRow {
    pub sink_rate: f64,
    #[serde(rename = "forces_kN")]
    pub forces_kn: ForcesKn,
    pub hic15: f64,
    pub max_stroke_m: f64,
    pub end_stop_hit: bool,
}

/// Sink rate (m/s) at which a measure first reaches its moderate / severe threshold, if it does.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    pub moderate: Option<f64>,
    pub severe: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossings {
    pub pelvis: Crossing,
    pub upper_torso_compression: Crossing,
    pub upper_torso_tension: Crossing,
    pub viscera: Crossing,
    pub hic15: Crossing,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSeries {
    pub suspension: Suspension,
    pub rows: Vec<SweepRow>,
    pub crossings: Crossings,
}

/// The sink rates from..=to by step (the end included when it falls on the grid within 1e-9).
pub fn sink_rates(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step + 1e-9).floor() as i64;
    (0..=n.max(0)).map(|i| from + i as f64 * step).collect()
}

/// Fig. 5: peak forces and HIC15 per sink rate per suspension, with the threshold crossings.
/// `progress` is called once per finished run (from any thread).
pub fn sweep(
    cfg: &Config,
    rates: &[f64],
    duration: f64,
    suspensions: &[Suspension],
    thresholds: &Thresholds,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<SweepSeries>, RunError> {
    let jobs: Vec<(Suspension, f64)> = suspensions.iter().flat_map(|&s| rates.iter().map(move |&v| (s, v))).collect();
    let rows: Vec<(Suspension, SweepRow)> = jobs
        .par_iter()
        .map(|&(s, v0)| {
            // Only the measures are returned: no history recorded (the same numbers bit for bit).
            let mut spec = RunSpec::crash(cfg, s, v0, duration);
            spec.recording = Recording::Measures;
            let r = offline_run(cfg, spec)?;
            progress();
            let m: RunMeasures = r.measures;
            Ok((
                s,
                SweepRow {
                    sink_rate: v0,
                    forces_kn: m.forces_kn,
                    hic15: m.hic15,
                    max_stroke_m: m.max_stroke_m,
                    end_stop_hit: m.end_stop.hit,
                },
            ))
        })
        .collect::<Result<_, RunError>>()?;
    Ok(suspensions
        .iter()
        .map(|&s| {
            let rows: Vec<SweepRow> = rows.iter().filter(|(x, _)| *x == s).map(|(_, r)| *r).collect();
            let xs: Vec<f64> = rows.iter().map(|r| r.sink_rate).collect();
            let cross = |ys: Vec<f64>, th: injury::Threshold, scale: f64| Crossing {
                moderate: first_crossing(&xs, &ys, th.moderate * scale),
                severe: first_crossing(&xs, &ys, th.severe * scale),
            };
            let kn = 1e-3;
            let crossings = Crossings {
                pelvis: cross(rows.iter().map(|r| r.forces_kn.pelvis).collect(), thresholds.pelvis, kn),
                upper_torso_compression: cross(
                    rows.iter().map(|r| r.forces_kn.upper_torso_compression).collect(),
                    thresholds.upper_torso_compression,
                    kn,
                ),
                upper_torso_tension: cross(
                    rows.iter().map(|r| r.forces_kn.upper_torso_tension).collect(),
                    thresholds.upper_torso_tension,
                    kn,
                ),
                viscera: cross(rows.iter().map(|r| r.forces_kn.viscera).collect(), thresholds.viscera, kn),
                hic15: cross(rows.iter().map(|r| r.hic15).collect(), thresholds.hic15, 1.0),
            };
            SweepSeries { suspension: s, rows, crossings }
        })
        .collect())
}

/// Transmissibility of each body at one frequency: rms z̈_i / rms z̈0 over the steady state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Transmissibility {
    pub seat: f64,
    pub pelvis: f64,
    pub upper_torso: f64,
    pub viscera: f64,
    pub head: f64,
}

impl Transmissibility {
    pub fn as_array(&self) -> [f64; 5] {
        [self.seat, self.pelvis, self.upper_torso, self.viscera, self.head]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VibrationRow {
    pub frequency_hz: f64,
    pub transmissibility: Transmissibility,
    /// max |z1 - z0 - rest stroke| over the steady state, m.
    pub stroke_amplitude_m: f64,
    pub end_stop_hit: bool,
    /// How far the steady state still moves: the largest relative difference, over the five
    /// segments, between the transmissibility of the measurement's first half and its second,
    /// |T₂ - T₁| / T (a settled periodic response gives 0: each half is whole half-cycles).
    pub settling_spread: f64,
    /// `settling_spread` within `vibration.settle_tolerance`: false flags a point with no steady
    /// state (the passive MR seat breaking away and re-sticking) or one that needs a longer settle.
    pub settled: bool,
}

/// [`VibrationRow::settling_spread`] from each half's rms (floor first, then z̈1..z̈5) and the
/// whole window's transmissibilities.
fn settling_spread(first: [f64; 6], second: [f64; 6], whole: &Transmissibility) -> f64 {
    let t = whole.as_array();
    // NaN (a half without samples, a diverged run) stays NaN: never "settled".
    (0..5)
        .map(|i| ((second[i + 1] / second[0] - first[i + 1] / first[0]) / t[i]).abs())
        .fold(0.0, |m, x| if x.is_nan() || x > m { x } else { m })
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VibrationSeries {
    pub suspension: Suspension,
    pub rows: Vec<VibrationRow>,
}

/// `points` frequencies from `from` to `to`, evenly spaced on a log scale (transmissibility
/// plots are read on log frequency; the resonance near 2 Hz gets as many points as 4-8 Hz).
pub fn log_frequencies(from: f64, to: f64, points: usize) -> Vec<f64> {
    if points <= 1 {
        return vec![from];
    }
    let (a, b) = (from.ln(), to.ln());
    (0..points).map(|i| (a + (b - a) * i as f64 / (points - 1) as f64).exp()).collect()
}

/// One vibration run's steady-state transmissibilities.
pub fn vibration_point(cfg: &Config, s: Suspension, f: f64) -> Result<VibrationRow, RunError> {
    vibration_point_on(cfg, s, f, None)
}

/// [`vibration_point`], reading the floor from `floor` when given (computed once for every
/// suspension at this frequency: the same values).
fn vibration_point_on(cfg: &Config, s: Suspension, f: f64, floor: Option<&Arc<FloorSteps>>) -> Result<VibrationRow, RunError> {
    // The steady state measured as it comes (Recording::Rms: the same sums rms_over makes on the
    // recorded steady state, bit for bit), no history kept.
    let mut spec = RunSpec::vibration(cfg, s, f);
    spec.recording = Recording::Rms;
    let mut sim = Simulation::new(&cfg.model, spec)?;
    if let Some(steps) = floor {
        sim.use_floor_steps(Arc::clone(steps));
    }
    let sim = drive(sim, &mut RclfController::from_model(&cfg.model)?, 0)?;
    let r = sim.rms_stream().expect("an rms run");
    let floor = r.rms(0);
    let tr = |i: usize| r.rms(i + 1) / floor;
    let z_st = cfg.model.end_stop.free_travel;
    let transmissibility = Transmissibility { seat: tr(0), pelvis: tr(1), upper_torso: tr(2), viscera: tr(3), head: tr(4) };
    let halves: [(f64, f64); 6] = std::array::from_fn(|k| r.halves(k));
    let spread = settling_spread(halves.map(|h| h.0), halves.map(|h| h.1), &transmissibility);
    Ok(VibrationRow {
        frequency_hz: f,
        transmissibility,
        stroke_amplitude_m: r.stroke_amplitude(),
        end_stop_hit: r.max_abs_stroke() > z_st,
        settling_spread: spread,
        settled: spread <= cfg.scenario.vibration.settle_tolerance,
    })
}

/// [`vibration_point`] from a recorded history (`Recording::Accelerations`, the steady state
/// only): the reference the streamed figures are tested against.
pub fn vibration_point_from_history(cfg: &Config, s: Suspension, f: f64) -> Result<VibrationRow, RunError> {
    let spec = RunSpec::vibration(cfg, s, f);
    let mid = spec.measure_midpoint();
    let sim = offline_simulation(cfg, spec)?;
    let rest = sim.plant().rest_stroke();
    let h = sim.history();
    // The history starts at the end of the settling time (RunSpec::vibration's record_from).
    let floor = rms_over(&h.time, &h.floor_acceleration, h.time[0]);
    let tr = |i: usize| rms_over(&h.time, &h.acceleration[i], h.time[0]) / floor;
    let z_st = cfg.model.end_stop.free_travel;
    let transmissibility = Transmissibility { seat: tr(0), pelvis: tr(1), upper_torso: tr(2), viscera: tr(3), head: tr(4) };
    // The halves split at the first sample at or after the middle, from the sums of squares
    // as RmsStream adds them (trapezoid, in time order).
    let m = h.time.iter().position(|&t| t >= mid).expect("the split is inside the window");
    let channel = |k: usize| if k == 0 { &h.floor_acceleration } else { &h.acceleration[k - 1] };
    let sum_to = |x: &[f64], end: usize| {
        h.time[..=end].windows(2).zip(x.windows(2)).fold(0.0, |s, (t, x)| s + 0.5 * (x[0] * x[0] + x[1] * x[1]) * (t[1] - t[0]))
    };
    let times = (h.time[0], h.time[m], h.time[h.len() - 1]);
    let halves: [(f64, f64); 6] =
        std::array::from_fn(|k| seat_sim::halves_rms(times, sum_to(channel(k), m), sum_to(channel(k), h.len() - 1)));
    let spread = settling_spread(halves.map(|x| x.0), halves.map(|x| x.1), &transmissibility);
    Ok(VibrationRow {
        frequency_hz: f,
        transmissibility,
        stroke_amplitude_m: h.stroke.iter().fold(0.0, |m, s| m.max((s - rest).abs())),
        end_stop_hit: h.stroke.iter().any(|s| s.abs() > z_st),
        settling_spread: spread,
        settled: spread <= cfg.scenario.vibration.settle_tolerance,
    })
}

/// Fig. 3: transmissibility per segment per suspension.
pub fn vibration(
    cfg: &Config,
    frequencies: &[f64],
    suspensions: &[Suspension],
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<VibrationSeries>, RunError> {
    // Per frequency, the floor motion is computed once (two sin_cos per step: a seventh of a
    // run) and read by every suspension's run.
    let rows: Vec<Vec<VibrationRow>> = frequencies
        .par_iter()
        .map(|&f| {
            let floor = match suspensions.first() {
                Some(&s) if suspensions.len() > 1 => {
                    Some(Arc::new(Simulation::new(&cfg.model, RunSpec::vibration(cfg, s, f))?.floor_steps()))
                }
                _ => None,
            };
            suspensions
                .par_iter()
                .map(|&s| {
                    let row = vibration_point_on(cfg, s, f, floor.as_ref())?;
                    progress();
                    Ok(row)
                })
                .collect::<Result<Vec<_>, RunError>>()
        })
        .collect::<Result<_, RunError>>()?;
    Ok(suspensions.iter().enumerate().map(|(k, &s)| VibrationSeries { suspension: s, rows: rows.iter().map(|r| r[k]).collect() }).collect())
}

// ISO 2631-1 / ISO 10326-1: the SEAT value of each seat from the vibration study.

/// Log-equal sub-intervals each interval of the study's frequencies is split into for the SEAT
/// integrals (the study's log grid is coarse for the trapezoid rule: 24 points over 0.5-20 Hz).
pub const SEAT_SUBDIVISIONS: usize = 64;

/// Level of [`flat_floor_psd`], (m/s²)²/Hz. A SEAT value does not depend on the level; the
/// weighted rms scale with its square root.
pub const FLAT_FLOOR_PSD: f64 = 1.0;

/// The default floor spectrum of the SEAT values: flat (white) acceleration over the study's
/// frequency range, [`FLAT_FLOOR_PSD`] (m/s²)²/Hz at every frequency.
pub fn flat_floor_psd(_f_hz: f64) -> f64 {
    FLAT_FLOOR_PSD
}

/// Blade-pass frequency of a UH-60 class rotor: 4 blades at the commonly cited 258 rpm
/// (4.3 Hz), 4/rev = 17.2 Hz, inside the study's default 0.5-20 Hz.
pub const UH60_BLADE_PASS_HZ: f64 = 4.0 * 258.0 / 60.0;
/// PSD of [`helicopter_floor_psd`]'s blade-pass peak over its broadband level (20 dB).
pub const HELICOPTER_PEAK_RATIO: f64 = 100.0;
/// Standard deviation of the blade-pass peak as a fraction of its frequency.
pub const HELICOPTER_PEAK_WIDTH: f64 = 0.03;

/// An illustrative helicopter floor spectrum (a shape, not a measured one): the flat
/// [`FLAT_FLOOR_PSD`] broadband plus a Gaussian peak [`HELICOPTER_PEAK_RATIO`] times higher at
/// the blade-pass frequency `blade_pass_hz` (N blades × rotor speed; [`UH60_BLADE_PASS_HZ`]),
/// of standard deviation [`HELICOPTER_PEAK_WIDTH`]·`blade_pass_hz`. The SEAT integrals cover
/// the study's frequencies only: a peak outside them is not counted.
pub fn helicopter_floor_psd(blade_pass_hz: f64) -> impl Fn(f64) -> f64 {
    let sigma = HELICOPTER_PEAK_WIDTH * blade_pass_hz;
    move |f| FLAT_FLOOR_PSD * (1.0 + HELICOPTER_PEAK_RATIO * (-0.5 * ((f - blade_pass_hz) / sigma).powi(2)).exp())
}

/// One seat's SEAT value for one floor spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SuspensionSeatValue {
    pub suspension: Suspension,
    /// Wk-weighted rms on the floor and on the seat pan (m/s²) and their ratio.
    #[serde(flatten)]
    pub value: injury::SeatValue,
}

/// Why a seat's SEAT value cannot be computed: the series and the integration's complaint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatValueError {
    pub suspension: Suspension,
    pub error: injury::WkError,
}

impl std::fmt::Display for SeatValueError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SEAT value of the {} seat: {}", self.suspension.name(), self.error)
    }
}

impl std::error::Error for SeatValueError {}

/// The integration grid of [`seat_value_of`] and the seat transmissibility on it: each interval
/// [f_k, f_k+1] of the rows' frequencies split into [`SEAT_SUBDIVISIONS`] log-equal parts, the
/// rows' frequencies included, |T| linear in ln f between them.
pub fn seat_transmissibility_grid(rows: &[VibrationRow]) -> (Vec<f64>, Vec<f64>) {
    let mut freqs = Vec::with_capacity(rows.len().saturating_sub(1) * SEAT_SUBDIVISIONS + 1);
    let mut tr = Vec::with_capacity(freqs.capacity());
    for w in rows.windows(2) {
        let (f0, f1) = (w[0].frequency_hz, w[1].frequency_hz);
        let (t0, t1) = (w[0].transmissibility.seat, w[1].transmissibility.seat);
        let (l0, l1) = (f0.ln(), f1.ln());
        for j in 0..SEAT_SUBDIVISIONS {
            let x = j as f64 / SEAT_SUBDIVISIONS as f64;
            freqs.push(if j == 0 { f0 } else { (l0 + (l1 - l0) * x).exp() });
            tr.push(t0 + (t1 - t0) * x);
        }
    }
    if let Some(last) = rows.last() {
        freqs.push(last.frequency_hz);
        tr.push(last.transmissibility.seat);
    }
    (freqs, tr)
}

/// The SEAT value (ISO 10326-1: Wk-weighted rms on the seat pan over that on the floor, ISO
/// 2631-1's Wk, [`injury::seat_value`]) of a seat whose sinusoidal transmissibility is the rows'
/// `transmissibility.seat` (increasing frequencies, at least two), for the one-sided floor
/// acceleration PSD `floor_psd` ((m/s²)²/Hz of f in Hz), integrated by the trapezoid rule over
/// the rows' frequency range on [`seat_transmissibility_grid`].
///
/// The seat is z1, the seat bucket on its suspension: the model has no cushion-surface point
/// (ISO 10326-1's seat-pad accelerometer), the cushion being lumped with the pelvis contact.
/// This treats the seat as linear: the seat's spectrum is |T(f)|²·G(f). The MR seats are not
/// linear, and the study measures T with a fixed floor displacement (25.4 mm by default), so
/// its floor acceleration grows as f² (0.03 g at 0.5 Hz, 41 g at 20 Hz): the SEAT value is that
/// of the seat as it behaves at the study's levels, a ranking under a spectrum, not a
/// prediction for random floor motion of another level.
pub fn seat_value_of(rows: &[VibrationRow], floor_psd: &dyn Fn(f64) -> f64) -> Result<injury::SeatValue, injury::WkError> {
    let (freqs, tr) = seat_transmissibility_grid(rows);
    let psd: Vec<f64> = freqs.iter().map(|&f| floor_psd(f)).collect();
    injury::seat_value(&freqs, &psd, &tr)
}

/// [`seat_value_of`] of every series of a vibration study, in the series' order.
pub fn seat_values(series: &[VibrationSeries], floor_psd: &dyn Fn(f64) -> f64) -> Result<Vec<SuspensionSeatValue>, SeatValueError> {
    series
        .iter()
        .map(|s| {
            seat_value_of(&s.rows, floor_psd)
                .map(|value| SuspensionSeatValue { suspension: s.suspension, value })
                .map_err(|error| SeatValueError { suspension: s.suspension, error })
        })
        .collect()
}
