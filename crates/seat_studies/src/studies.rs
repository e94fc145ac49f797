//! The paper's three studies: the crash at one sink rate (Fig. 4), the sink-rate sweep (Fig. 5)
//! and the vibration transmissibility (Fig. 3). Runs are independent, so the sweeps use every
//! core (rayon).

use injury::{first_crossing, rms_over, Thresholds};
use rayon::prelude::*;
use seat_config::Config;
use seat_sim::{ForcesKn, RunError, RunMeasures, RunResult, RunSpec, Suspension};
use serde::Serialize;

use crate::closed_loop::{offline_run, offline_simulation};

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
            let r = offline_run(cfg, RunSpec::crash(cfg, s, v0, duration))?;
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
    let sim = offline_simulation(cfg, RunSpec::vibration(cfg, s, f))?;
    let rest = sim.plant().rest_stroke();
    let h = sim.history();
    // The history starts at the end of the settling time (RunSpec::vibration's record_from).
    let floor = rms_over(&h.time, &h.floor_acceleration, h.time[0]);
    let tr = |i: usize| rms_over(&h.time, &h.acceleration[i], h.time[0]) / floor;
    let z_st = cfg.model.end_stop.free_travel;
    Ok(VibrationRow {
        frequency_hz: f,
        transmissibility: Transmissibility { seat: tr(0), pelvis: tr(1), upper_torso: tr(2), viscera: tr(3), head: tr(4) },
        stroke_amplitude_m: h.stroke.iter().fold(0.0, |m, s| m.max((s - rest).abs())),
        end_stop_hit: h.stroke.iter().any(|s| s.abs() > z_st),
    })
}

/// Fig. 3: transmissibility per segment per suspension.
pub fn vibration(
    cfg: &Config,
    frequencies: &[f64],
    suspensions: &[Suspension],
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<VibrationSeries>, RunError> {
    let jobs: Vec<(Suspension, f64)> = suspensions.iter().flat_map(|&s| frequencies.iter().map(move |&f| (s, f))).collect();
    let rows: Vec<(Suspension, VibrationRow)> = jobs
        .par_iter()
        .map(|&(s, f)| {
            let row = vibration_point(cfg, s, f)?;
            progress();
            Ok((s, row))
        })
        .collect::<Result<_, RunError>>()?;
    Ok(suspensions
        .iter()
        .map(|&s| VibrationSeries { suspension: s, rows: rows.iter().filter(|(x, _)| *x == s).map(|(_, r)| *r).collect() })
        .collect())
}
