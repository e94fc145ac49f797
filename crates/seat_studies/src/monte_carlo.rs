//! Monte Carlo: the three seats over spreads of the occupant's mass, the crash pulse's duration
//! and sink rate, and the damper's F_max and τ. Run k draws its values from its own generator,
//! seeded from (seed, k), so any share of the runs (a job array's task, a Dask task) gives the
//! same numbers as the whole study, bit for bit.

use rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xorshift::XorShiftRng;
use rayon::prelude::*;
use seat_config::{Config, Occupant, MASS_RANGE};
use seat_sim::{Recording, RunError, RunSpec, Suspension};
use serde::{Deserialize, Serialize};

use crate::closed_loop::offline_run;
use crate::compare::LUMBAR_LIMIT_KN;

/// Spreads as log-normal coefficients of variation: value = nominal · exp(cv · z), z a
/// standard normal truncated to |z| <= 3 (every draw positive, and within the model's ranges
/// for cv <= [`MAX_CV`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Occupant whole-body mass around the Hybrid III 50th male's 78.2 kg (scaled as `compare`).
    pub mass_cv: f64,
    /// Crash pulse duration t_s around the config's `crash.duration`.
    pub duration_cv: f64,
    /// Sink rate (the pulse's Δv) around `crash.sink_rate`.
    pub sink_rate_cv: f64,
    /// The damper's F_max (the passive MR seat's F0 with it: one damper) around Table 1's.
    pub max_yield_force_cv: f64,
    /// The lag τ of Eq. 32 around its configured value.
    pub tau_cv: f64,
}

/// The largest spread taken: at 3σ a mass of 78.2 kg · exp(±0.9) stays in 20-200 kg.
pub const MAX_CV: f64 = 0.3;

/// What run k drew.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Draw {
    pub run: usize,
    pub body_mass_kg: f64,
    pub duration_s: f64,
    pub sink_rate_m_s: f64,
    pub max_yield_force_n: f64,
    pub tau_s: f64,
}

/// One seat's results over the runs, in run order, and their summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeatRuns {
    pub suspension: Suspension,
    #[serde(rename = "lumbar_load_kN")]
    pub lumbar_load_kn: Vec<f64>,
    pub seat_decel_g: Vec<f64>,
}

/// Distribution of one measure: mean, standard deviation, nearest-rank percentiles, the
/// share of runs above a limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub mean: f64,
    pub sd: f64,
    pub p5: f64,
    pub p50: f64,
    pub p95: f64,
    pub max: f64,
    pub share_above_limit: f64,
}

impl Summary {
    pub fn of(values: &[f64], limit: f64) -> Summary {
        let n = values.len().max(1) as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let rank = |p: f64| sorted.get(((p * n).ceil() as usize).clamp(1, sorted.len().max(1)) - 1).copied().unwrap_or(f64::NAN);
        Summary {
            mean,
            sd,
            p5: rank(0.05),
            p50: rank(0.5),
            p95: rank(0.95),
            max: sorted.last().copied().unwrap_or(f64::NAN),
            share_above_limit: values.iter().filter(|&&v| v > limit).count() as f64 / n,
        }
    }
}

/// Refuses spreads whose extreme draws (nominal · e^{±3 cv}) leave the model's ranges: a sink
/// rate beyond its limit, a pulse longer than the run (it would be cut off and measured as if
/// whole), named with the flag and the value reached.
pub fn check(cfg: &Config, s: &Spread) -> Result<(), String> {
    let c = &cfg.scenario.crash;
    let (v_max, d_max) = (c.sink_rate * (3.0 * s.sink_rate_cv).exp(), c.duration * (3.0 * s.duration_cv).exp());
    seat_config::limits::SINK_RATE
        .check("crash.sink_rate", v_max)
        .map_err(|e| format!("--sink-rate-cv {}: the largest draw, {v_max:.3} m/s, is out of range: {e}", s.sink_rate_cv))?;
    seat_config::check_pulse(("crash.duration", d_max), ("crash.run_duration", c.run_duration))
        .map_err(|e| format!("--duration-cv {}: the longest pulse drawn, {d_max:.4} s: {e}", s.duration_cv))
}

/// The draws of runs `range` of a study seeded `seed`.
pub fn draws(cfg: &Config, spread: &Spread, seed: u64, range: std::ops::Range<usize>) -> Vec<Draw> {
    range.map(|k| draw(cfg, spread, seed, k)).collect()
}

/// Run k's generator: splitmix64 of (seed, k), so neighbouring runs and seeds are unrelated.
fn generator(seed: u64, k: usize) -> XorShiftRng {
    let mut z = seed ^ (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    XorShiftRng::seed_from_u64(z ^ (z >> 31))
}

fn draw(cfg: &Config, s: &Spread, seed: u64, k: usize) -> Draw {
    let mut rng = generator(seed, k);
    let mut factor = |cv: f64| {
        let z = loop {
            let z: f64 = StandardNormal.sample(&mut rng);
            if z.abs() <= 3.0 {
                break z;
            }
        };
        (cv * z).exp()
    };
    let (c, d) = (&cfg.scenario.crash, &cfg.model.mr_damper);
    Draw {
        run: k,
        body_mass_kg: (seat_config::HYBRID_III_50M_MASS * factor(s.mass_cv)).clamp(*MASS_RANGE.start(), *MASS_RANGE.end()),
        duration_s: c.duration * factor(s.duration_cv),
        sink_rate_m_s: c.sink_rate * factor(s.sink_rate_cv),
        max_yield_force_n: d.max_yield_force * factor(s.max_yield_force_cv),
        tau_s: d.tau * factor(s.tau_cv),
    }
}

/// The config of one draw: the occupant scaled to its mass, its pulse, its damper.
pub fn draw_config(base: &Config, d: &Draw) -> Config {
    let mut cfg = base.clone();
    cfg.model = Occupant::Mass(d.body_mass_kg).apply(&base.model);
    let ratio = d.max_yield_force_n / base.model.mr_damper.max_yield_force;
    let m = &mut cfg.model.mr_damper;
    (m.max_yield_force, m.passive_yield_force, m.tau) = (d.max_yield_force_n, m.passive_yield_force * ratio, d.tau_s);
    cfg.scenario.crash.duration = d.duration_s;
    cfg.scenario.crash.sink_rate = d.sink_rate_m_s;
    cfg
}

/// Runs `draws` on every core for each of `suspensions`: per seat, the lumbar load and the peak
/// seat deceleration of every run, in the draws' order.
pub fn run(base: &Config, draws: &[Draw], suspensions: &[Suspension], progress: &(dyn Fn() + Sync)) -> Result<Vec<SeatRuns>, RunError> {
    let per_run: Vec<Vec<(f64, f64)>> = draws
        .par_iter()
        .map(|d| {
            let cfg = draw_config(base, d);
            let out = suspensions
                .iter()
                .map(|&s| {
                    let mut spec = RunSpec::crash(&cfg, s, d.sink_rate_m_s, d.duration_s);
                    spec.recording = Recording::Measures;
                    let m = offline_run(&cfg, spec)?.measures;
                    Ok((m.lumbar_load_kn, m.peaks.seat.decel_g))
                })
                .collect::<Result<Vec<_>, RunError>>();
            progress();
            out
        })
        .collect::<Result<_, _>>()?;
    Ok(suspensions
        .iter()
        .enumerate()
        .map(|(i, &s)| SeatRuns {
            suspension: s,
            lumbar_load_kn: per_run.iter().map(|r| r[i].0).collect(),
            seat_decel_g: per_run.iter().map(|r| r[i].1).collect(),
        })
        .collect())
}

/// The summaries of a seat's lumbar load (limit: 1500 lbf) and seat deceleration (no limit).
pub fn summarise(seat: &SeatRuns) -> (Summary, Summary) {
    (Summary::of(&seat.lumbar_load_kn, LUMBAR_LIMIT_KN), Summary::of(&seat.seat_decel_g, f64::INFINITY))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::Share;

    #[test]
    fn a_run_draws_the_same_values_in_any_share() {
        let cfg = Config::default();
        let s = Spread { mass_cv: 0.2, duration_cv: 0.1, sink_rate_cv: 0.1, max_yield_force_cv: 0.1, tau_cv: 0.3 };
        let whole = draws(&cfg, &s, 7, 0..100);
        let parts: Vec<Draw> = (0..3).flat_map(|i| draws(&cfg, &s, 7, Share { index: i, count: 3 }.range(100))).collect();
        assert_eq!(whole, parts);
        // Another seed draws otherwise; no spread draws the nominal values exactly.
        assert_ne!(draws(&cfg, &s, 8, 0..1)[0].body_mass_kg, whole[0].body_mass_kg);
        let none = Spread { mass_cv: 0.0, duration_cv: 0.0, sink_rate_cv: 0.0, max_yield_force_cv: 0.0, tau_cv: 0.0 };
        let d = draws(&cfg, &none, 7, 5..6)[0];
        assert_eq!((d.body_mass_kg, d.duration_s, d.sink_rate_m_s, d.max_yield_force_n, d.tau_s), (78.2, 0.03, 6.71, 1500.0, 0.01));
    }

    #[test]
    fn draws_follow_their_spread() {
        let cfg = Config::default();
        let s = Spread { mass_cv: 0.2, duration_cv: 0.0, sink_rate_cv: 0.0, max_yield_force_cv: 0.0, tau_cv: 0.0 };
        let ln: Vec<f64> = draws(&cfg, &s, 1, 0..20_000).iter().map(|d| (d.body_mass_kg / 78.2).ln()).collect();
        let mean = ln.iter().sum::<f64>() / ln.len() as f64;
        let sd = (ln.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / ln.len() as f64).sqrt();
        // A standard normal truncated at 3σ has sd 0.9865: 0.2 · 0.9865 = 0.1973; 20k draws
        // put the mean within 3 · 0.2 / sqrt(20k) = 0.0042 and the sd within ~1%.
        assert!(mean.abs() < 0.0042 && (sd / 0.1973 - 1.0).abs() < 0.015, "{mean} {sd}");
        assert!(ln.iter().all(|x| x.abs() <= 0.6 + 1e-12));
    }

    #[test]
    fn summary_percentiles_are_nearest_rank() {
        let v: Vec<f64> = (1..=100).rev().map(f64::from).collect();
        let s = Summary::of(&v, 90.0);
        assert_eq!((s.p5, s.p50, s.p95, s.max, s.mean), (5.0, 50.0, 95.0, 100.0, 50.5));
        assert_eq!(s.share_above_limit, 0.1);
        assert!((s.sd - 29.011_491_975_882_016).abs() < 1e-12);
    }
}
