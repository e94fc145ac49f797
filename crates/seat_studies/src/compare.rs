//! Beyond the paper: every yield-force law against every occupant, certification pulse and sink
//! rate, and the best any yield-force history of the same damper could do (the bound).
//!
//! A *law* here is what drives the seat: `hydraulic` (the paper's passive hydraulic seat) or a
//! `mr_control` law on the MR seat (`off`, `constant` = the passive MR seat's F0, `rclf` = the
//! paper's, `skyhook`, `groundhook`, `soft_landing`). Each law is told the occupant's mass (the
//! model it is built from) unless [`Case::told`] says otherwise.

use mr_control::{ControlLaw, ControllerParams};
use rayon::prelude::*;
use seat_config::{Config, ModelConfig, Occupant, PulsePreset};
use seat_sim::{Recording, RunError, RunMeasures, RunSpec, Simulation, Suspension};
use serde::Serialize;

use crate::closed_loop::{closed_loop, RclfController};

/// The rotorcraft lumbar load limit: 1,500 lbf (14 CFR 27.562(c)(7), 29.562(c)(7)), kN.
pub const LUMBAR_LIMIT_KN: f64 = 1500.0 * 4.448_221_615_260_5e-3;

/// Every law the comparison knows, in table order.
pub const LAWS: [&str; 7] = ["hydraulic", "off", "constant", "rclf", "skyhook", "groundhook", "soft_landing"];

/// One simulated case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    pub law: String,
    pub occupant: String,
    pub pulse: String,
    pub sink_rate: f64,
    /// The occupant the law's model was built for (None: the seated one).
    pub told: Option<String>,
}

/// The measures of one case and what no law can beat there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    #[serde(flatten)]
    pub case: Case,
    pub measures: RunMeasures,
    /// 1 - lumbar load / 6.67 kN: > 0 passes the rotorcraft lumbar limit.
    pub lumbar_margin: f64,
    /// v0² / (2 (S + d)) in g: the lowest peak seat-pan deceleration any force history allows
    /// with stroke S and floor travel d ([`physical_floor_g`]).
    pub physical_floor_g: f64,
}

/// The crash configuration of a case: the occupant scaled from `base`, the pulse's shape and
/// duration at `sink_rate` (every pulse keeps its preset duration, as the paper's sweep keeps t_s).
pub fn case_config(base: &Config, occupant: Occupant, pulse: PulsePreset, sink_rate: f64) -> Config {
    let mut cfg = base.clone();
    cfg.model = occupant.apply(&base.model);
    pulse.apply(&mut cfg.scenario.crash);
    cfg.scenario.crash.sink_rate = sink_rate;
    cfg
}

/// The lowest peak deceleration that stops a seat moving at v0 within its stroke S plus the
/// floor's travel d during the pulse (constant deceleration over S + d), in g.
/// Both pulse shapes (half-sine, symmetric triangle) take the floor v0·t/2 while stopping it.
pub fn physical_floor_g(model: &ModelConfig, sink_rate: f64, duration: f64) -> f64 {
    let d = 0.5 * sink_rate * duration;
    sink_rate * sink_rate / (2.0 * (model.end_stop.free_travel + d)) / seat_config::G
}

/// A law by name with its defaults built from `told` (the model the controller believes in).
pub fn law(name: &str, told: &ModelConfig) -> Result<(Suspension, Option<ControllerParams>), RunError> {
    if name == "hydraulic" {
        return Ok((Suspension::Hydraulic, None));
    }
    let law = ControlLaw::from_name(name, told).ok_or_else(|| RunError::Control(format!("law `{name}`: allowed {}", LAWS.join(", "))))?;
    Ok((Suspension::SemiActive, Some(ControllerParams::from_model(told, law))))
}

/// Runs one case; `told` overrides the occupant the law is built for.
pub fn run_case(
    base: &Config,
    law_name: &str,
    occupant: Occupant,
    pulse: PulsePreset,
    sink_rate: f64,
    told: Option<Occupant>,
) -> Result<CaseResult, RunError> {
    let cfg = case_config(base, occupant, pulse, sink_rate);
    let told_model = told.map_or_else(|| cfg.model.clone(), |o| o.apply(&base.model));
    let measures = simulate(&cfg, law_name, &told_model, Recording::Measures)?.finish(&cfg.model).measures;
    let c = &cfg.scenario.crash;
    Ok(CaseResult {
        case: Case {
            law: law_name.into(),
            occupant: occupant.name(),
            pulse: pulse.name().into(),
            sink_rate,
            told: told.map(Occupant::name),
        },
        lumbar_margin: 1.0 - measures.lumbar_load_kn / LUMBAR_LIMIT_KN,
        physical_floor_g: physical_floor_g(&cfg.model, c.sink_rate, c.duration),
        measures,
    })
}

/// The crash of `cfg` driven by `law_name` built for the model `told`, recording as asked.
fn simulate(cfg: &Config, law_name: &str, told: &ModelConfig, recording: Recording) -> Result<Simulation, RunError> {
    let (suspension, params) = law(law_name, told)?;
    let c = &cfg.scenario.crash;
    let mut spec = RunSpec::crash(cfg, suspension, c.sink_rate, c.duration);
    spec.recording = recording;
    match params {
        Some(p) => closed_loop(&cfg.model, spec, &mut RclfController::new(p)?),
        None => closed_loop(&cfg.model, spec, &mut NoController),
    }
}

/// The passive seats hold their own F0; closed_loop never asks them.
struct NoController;
impl crate::SeatController for NoController {
    fn command(&mut self, _: &seat_sim::SeatSample) -> Result<(f64, f64), RunError> {
        Err(RunError::Control("a passive seat has no controller".into()))
    }
}

/// The comparison's axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Grid {
    pub laws: Vec<String>,
    pub occupants: Vec<String>,
    pub pulses: Vec<String>,
    /// Sink rates as fractions of each pulse's own (certification) sink rate.
    pub sink_rate_fractions: Vec<f64>,
}

impl Default for Grid {
    /// 7 laws × 3 occupants × 3 pulses × 10 sink rates (55% to 100% of each pulse's Δv).
    fn default() -> Self {
        Grid {
            laws: LAWS.iter().map(|s| s.to_string()).collect(),
            occupants: Occupant::PRESETS.iter().map(|o| o.name()).collect(),
            pulses: PulsePreset::ALL.iter().map(|p| p.name().to_string()).collect(),
            sink_rate_fractions: (0..10).map(|k| 0.55 + 0.05 * k as f64).collect(),
        }
    }
}

/// One job's share of a study: the `index`-th of `count` contiguous runs of its work list (a
/// job array, a Dask task). Joined in index order, the shares are the whole list, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Share {
    pub index: usize,
    pub count: usize,
}

impl Share {
    pub const WHOLE: Share = Share { index: 0, count: 1 };

    /// The positions of this share in a list of `len`.
    pub fn range(self, len: usize) -> std::ops::Range<usize> {
        (len * self.index / self.count)..(len * (self.index + 1) / self.count)
    }
}

/// Every case of the grid, on every core; `progress(done, total)` after each.
pub fn compare(base: &Config, grid: &Grid, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<Vec<CaseResult>, RunError> {
    compare_share(base, grid, Share::WHOLE, progress)
}

/// The cases of `share` of the grid (in the grid's order: pulse, occupant, sink rate, law).
pub fn compare_share(
    base: &Config,
    grid: &Grid,
    share: Share,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<CaseResult>, RunError> {
    let mut cases = Vec::new();
    for p in &grid.pulses {
        let pulse: PulsePreset = p.parse().map_err(|e| RunError::Control(format!("pulse {e}")))?;
        for o in &grid.occupants {
            let occupant: Occupant = o.parse().map_err(|e| RunError::Control(format!("occupant {e}")))?;
            for &f in &grid.sink_rate_fractions {
                for l in &grid.laws {
                    law(l, &base.model)?;
                    cases.push((l.clone(), occupant, pulse, f * pulse.pulse().1));
                }
            }
        }
    }
    let cases = &cases[share.range(cases.len())];
    let done = std::sync::atomic::AtomicUsize::new(0);
    cases
        .par_iter()
        .map(|(l, o, p, v)| {
            let r = run_case(base, l, *o, *p, *v, None);
            progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, cases.len());
            r
        })
        .collect()
}

/// What the bound minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Peak lumbar load, kN.
    LumbarLoad,
    /// Peak seat-pan deceleration, g.
    SeatDeceleration,
}

impl Objective {
    pub fn of(self, m: &RunMeasures) -> f64 {
        match self {
            Objective::LumbarLoad => m.lumbar_load_kn,
            Objective::SeatDeceleration => m.peaks.seat.decel_g,
        }
    }
}

/// The best yield-force history found for one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bound {
    pub objective: Objective,
    /// The objective's value with the best history (kN or g).
    pub value: f64,
    /// F0 of each segment, N (the last one held to the end of the run).
    pub yield_force: Vec<f64>,
    /// Segment length, s.
    pub segment: f64,
    pub measures: RunMeasures,
    pub evaluations: usize,
    pub physical_floor_g: f64,
}

/// The MR seat with F0 = `forces[i]` over segment i (applied as it is: an ideal damper with no
/// lag, so no lagged law can do what the history cannot), the last segment held to the end.
pub fn run_history(cfg: &Config, forces: &[f64], segment: f64) -> Result<RunMeasures, RunError> {
    let c = &cfg.scenario.crash;
    let mut spec = RunSpec::crash(cfg, Suspension::SemiActive, c.sink_rate, c.duration);
    spec.recording = Recording::Measures;
    let mut sim = Simulation::new(&cfg.model, spec)?;
    while !sim.is_finished() {
        let i = ((sim.time() / segment + 1e-9).floor() as usize).min(forces.len() - 1);
        sim.advance(forces[i], forces[i])?;
    }
    Ok(sim.finish(&cfg.model).measures)
}

/// Minimises `objective` over piecewise-constant F0 histories in [0, F_max] (`segments` equal
/// segments over `horizon` s) by a compass (pattern) search: from the best of the constant
/// histories and the `starts` given (e.g. each law's own history), try ± a step on each segment,
/// keep what lowers the objective, halve the step when nothing does, down to F_max/256. A
/// local method: what it returns is an upper estimate of the true bound, which is why the
/// laws' histories are among its starts.
///
/// The search is [`bound_by_full_runs`]'s, trial for trial, with two exact shortcuts that change
/// no decision: a trial that changes segment i resumes from the current history's simulation at
/// the start of segment i (the run is deterministic and identical until then), and a trial stops
/// as soon as its objective so far (a running maximum) reaches the value it would have to beat,
/// so it cannot be kept. Same history, value, measures and evaluation count (tested on every
/// pulse and occupant of the default grid).
pub fn bound(cfg: &Config, objective: Objective, segments: usize, horizon: f64, starts: &[Vec<f64>]) -> Result<Bound, RunError> {
    let f_max = cfg.model.mr_damper.max_yield_force;
    let segment = horizon / segments as f64;
    let runner = Runner::new(cfg, objective, segment, segments)?;
    let mut evaluations = 0;
    let mut candidates: Vec<Vec<f64>> = (0..=4).map(|k| vec![f_max * k as f64 / 4.0; segments]).collect();
    candidates.extend(starts.iter().filter(|s| s.len() == segments).cloned());
    // The best start: a candidate is kept only if strictly lower than the best so far.
    let mut best = None::<(f64, Vec<f64>)>;
    for c in candidates {
        evaluations += 1;
        let give_up = best.as_ref().map_or(f64::INFINITY, |b| b.0);
        if let Some((v, _)) = runner.run(&runner.fresh, &c, give_up, None)? {
            if best.as_ref().is_none_or(|b| v < b.0) {
                best = Some((v, c));
            }
        }
    }
    let (mut value, mut x) = best.expect("at least the constant starts");
    // The current history's simulation at the start of every segment.
    let mut snaps: Vec<Simulation> = Vec::with_capacity(segments);
    snaps.push(runner.fresh.clone());
    let mut scratch: Vec<Simulation> = Vec::with_capacity(segments);
    let (_, mut measures) = runner.run(&runner.fresh, &x, f64::INFINITY, Some((0, &mut scratch)))?.expect("never given up");
    snaps.append(&mut scratch);
    let mut step = f_max / 4.0;
    while step >= f_max / 256.0 {
        let mut improved = false;
        for i in 0..segments {
            for dir in [1.0, -1.0] {
                let trial = (x[i] + dir * step).clamp(0.0, f_max);
                if trial == x[i] {
                    continue;
                }
                let old = std::mem::replace(&mut x[i], trial);
                evaluations += 1;
                scratch.clear();
                // Kept only if v < value - 1e-12: reaching that so far rules it out.
                let r = runner.run(&snaps[i], &x, value - 1e-12, Some((i, &mut scratch)))?;
                if let Some((v, m)) = r.filter(|(v, _)| *v < value - 1e-12) {
                    (value, measures, improved) = (v, m, true);
                    snaps.truncate(i + 1);
                    snaps.append(&mut scratch);
                    break;
                }
                x[i] = old;
            }
        }
        if !improved {
            step /= 2.0;
        }
    }
    let c = &cfg.scenario.crash;
    Ok(Bound {
        objective,
        value,
        yield_force: x,
        segment,
        measures,
        evaluations,
        physical_floor_g: physical_floor_g(&cfg.model, c.sink_rate, c.duration),
    })
}

/// The bound's runs: the MR seat driven by a piecewise-constant history, measures only.
struct Runner<'a> {
    cfg: &'a Config,
    objective: Objective,
    segment: f64,
    segments: usize,
    /// The run at t = 0.
    fresh: Simulation,
}

impl<'a> Runner<'a> {
    fn new(cfg: &'a Config, objective: Objective, segment: f64, segments: usize) -> Result<Self, RunError> {
        let c = &cfg.scenario.crash;
        let mut spec = RunSpec::crash(cfg, Suspension::SemiActive, c.sink_rate, c.duration);
        spec.recording = Recording::Measures;
        Ok(Runner { cfg, objective, segment, segments, fresh: Simulation::new(&cfg.model, spec)? })
    }

    /// The segment whose force is held over the period starting at `t` ([`run_history`]'s rule).
    fn segment_at(&self, t: f64) -> usize {
        ((t / self.segment + 1e-9).floor() as usize).min(self.segments - 1)
    }

    /// Runs `forces` on from `from` (a simulation of the same history so far) to the end, as
    /// [`run_history`] does; None as soon as the objective so far is >= `give_up`. With
    /// `snaps = (k, buf)`, the simulation at the start of each segment after k is pushed to buf.
    fn run(
        &self,
        from: &Simulation,
        forces: &[f64],
        give_up: f64,
        mut snaps: Option<(usize, &mut Vec<Simulation>)>,
    ) -> Result<Option<(f64, RunMeasures)>, RunError> {
        let mut sim = from.clone();
        let so_far = |sim: &Simulation| {
            let m = sim.measure_stream().expect("a measures-only run");
            match self.objective {
                Objective::LumbarLoad => m.lumbar_load_kn(),
                Objective::SeatDeceleration => m.seat_decel_g(),
            }
        };
        while !sim.is_finished() {
            if so_far(&sim) >= give_up {
                return Ok(None);
            }
            let i = self.segment_at(sim.time());
            if let Some((k, buf)) = snaps.as_mut() {
                while *k < i {
                    *k += 1;
                    buf.push(sim.clone());
                }
            }
            sim.advance(forces[i], forces[i])?;
        }
        if let Some((k, buf)) = snaps.as_mut() {
            // Segments no period starts in (past the run's end) start where the run ends.
            while *k + 1 < self.segments {
                *k += 1;
                buf.push(sim.clone());
            }
        }
        let m = sim.finish(&self.cfg.model).measures;
        Ok(Some((self.objective.of(&m), m)))
    }
}

/// [`bound`] as it was first written, every trial a whole run from t = 0: the reference the
/// resumed search is tested against (same history, value and evaluation count).
///
/// Minimises `objective` over piecewise-constant F0 histories in [0, F_max] (`segments` equal
/// segments over `horizon` s) by a compass (pattern) search: from the best of the constant
/// histories and the `starts` given (e.g. each law's own history), try ± a step on each segment,
/// keep what lowers the objective, halve the step when nothing does, down to F_max/256. A
/// local method: what it returns is an upper estimate of the true bound, which is why the
/// laws' histories are among its starts.
pub fn bound_by_full_runs(
    cfg: &Config,
    objective: Objective,
    segments: usize,
    horizon: f64,
    starts: &[Vec<f64>],
) -> Result<Bound, RunError> {
    let f_max = cfg.model.mr_damper.max_yield_force;
    let segment = horizon / segments as f64;
    let mut evaluations = 0;
    let mut eval = |f: &[f64]| -> Result<(f64, RunMeasures), RunError> {
        evaluations += 1;
        let m = run_history(cfg, f, segment)?;
        Ok((objective.of(&m), m))
    };
    let mut candidates: Vec<Vec<f64>> = (0..=4).map(|k| vec![f_max * k as f64 / 4.0; segments]).collect();
    candidates.extend(starts.iter().filter(|s| s.len() == segments).cloned());
    let mut best = None::<(f64, RunMeasures, Vec<f64>)>;
    for c in candidates {
        let (v, m) = eval(&c)?;
        if best.as_ref().is_none_or(|b| v < b.0) {
            best = Some((v, m, c));
        }
    }
    let (mut value, mut measures, mut x) = best.expect("at least the constant starts");
    let mut step = f_max / 4.0;
    while step >= f_max / 256.0 {
        let mut improved = false;
        for i in 0..segments {
            for dir in [1.0, -1.0] {
                let trial = (x[i] + dir * step).clamp(0.0, f_max);
                if trial == x[i] {
                    continue;
                }
                let old = std::mem::replace(&mut x[i], trial);
                let (v, m) = eval(&x)?;
                if v < value - 1e-12 {
                    (value, measures, improved) = (v, m, true);
                    break;
                }
                x[i] = old;
            }
        }
        if !improved {
            step /= 2.0;
        }
    }
    let c = &cfg.scenario.crash;
    Ok(Bound {
        objective,
        value,
        yield_force: x,
        segment,
        measures,
        evaluations,
        physical_floor_g: physical_floor_g(&cfg.model, c.sink_rate, c.duration),
    })
}

/// A law's applied F0 at every physics step of the case: (time s, F0 N).
pub fn law_force_history(cfg: &Config, law_name: &str) -> Result<(Vec<f64>, Vec<f64>), RunError> {
    let sim = simulate(cfg, law_name, &cfg.model, Recording::Full)?;
    let h = sim.history();
    Ok((h.time.clone(), h.yield_force_command.clone()))
}

/// A law's applied F0 history averaged into the bound's segments (a start for [`bound`]).
pub fn law_history(cfg: &Config, law_name: &str, segments: usize, horizon: f64) -> Result<Vec<f64>, RunError> {
    let (time, force) = law_force_history(cfg, law_name)?;
    let segment = horizon / segments as f64;
    let mut sum = vec![(0.0, 0usize); segments];
    for (t, f) in time.iter().zip(&force) {
        let i = ((t / segment) as usize).min(segments - 1);
        sum[i].0 += f.abs();
        sum[i].1 += 1;
    }
    Ok(sum.into_iter().map(|(s, n)| if n > 0 { s / n as f64 } else { 0.0 }).collect())
}

/// The bound of one pulse and occupant at the pulse's own sink rate, started from every MR law's
/// history; with the gap of each law to it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundResult {
    pub occupant: String,
    pub pulse: String,
    pub sink_rate: f64,
    pub bound: Bound,
    /// (law, its value of the objective, value / bound - 1).
    pub gaps: Vec<(String, f64, f64)>,
}

/// [`bound`] for every (pulse, occupant) of the grid at the pulse's own sink rate, on every core.
pub fn bounds(base: &Config, grid: &Grid, objective: Objective, segments: usize, horizon: f64) -> Result<Vec<BoundResult>, RunError> {
    bounds_share(base, grid, objective, (segments, horizon), Share::WHOLE)
}

/// The bounds of `share` of the grid's (pulse, occupant) cases, in the grid's order.
pub fn bounds_share(
    base: &Config,
    grid: &Grid,
    objective: Objective,
    (segments, horizon): (usize, f64),
    share: Share,
) -> Result<Vec<BoundResult>, RunError> {
    let mut jobs = Vec::new();
    for p in &grid.pulses {
        for o in &grid.occupants {
            jobs.push((p.clone(), o.clone()));
        }
    }
    jobs[share.range(jobs.len())]
        .par_iter()
        .map(|(p, o)| {
            let pulse: PulsePreset = p.parse().map_err(|e| RunError::Control(format!("pulse {e}")))?;
            let occupant: Occupant = o.parse().map_err(|e| RunError::Control(format!("occupant {e}")))?;
            let v0 = pulse.pulse().1;
            let cfg = case_config(base, occupant, pulse, v0);
            let mr: Vec<&String> = grid.laws.iter().filter(|l| l.as_str() != "hydraulic").collect();
            let starts = mr.iter().map(|l| law_history(&cfg, l, segments, horizon)).collect::<Result<Vec<_>, _>>()?;
            let b = bound(&cfg, objective, segments, horizon, &starts)?;
            let gaps = grid
                .laws
                .iter()
                .map(|l| {
                    let r = run_case(base, l, occupant, pulse, v0, None)?;
                    let v = objective.of(&r.measures);
                    Ok((l.clone(), v, v / b.value - 1.0))
                })
                .collect::<Result<Vec<_>, RunError>>()?;
            Ok(BoundResult { occupant: o.clone(), pulse: p.clone(), sink_rate: v0, bound: b, gaps })
        })
        .collect()
}

/// The mass-aware laws with the occupant's model and with the paper's 50th male's: what an MR
/// seat gains by being told who sits in it.
pub fn told_study(
    base: &Config,
    laws: &[&str],
    occupants: &[Occupant],
    pulse: PulsePreset,
) -> Result<Vec<(CaseResult, CaseResult)>, RunError> {
    let v0 = pulse.pulse().1;
    let mut out = Vec::new();
    for l in laws {
        for &o in occupants {
            let right = run_case(base, l, o, pulse, v0, None)?;
            let wrong = run_case(base, l, o, pulse, v0, Some(Occupant::Hybrid3Male50th))?;
            out.push((right, wrong));
        }
    }
    Ok(out)
}
