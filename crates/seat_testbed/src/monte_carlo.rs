//! `seat-testbed monte-carlo`: the three seats over spreads of occupant, pulse and damper; its
//! table, JSON, and the join of its shares.

use std::collections::BTreeMap;

use seat_config::Config;
use seat_studies::compare::Share;
use seat_studies::monte_carlo::{self, Draw, SeatRuns, Spread, Summary};
use serde::{Deserialize, Serialize};

use crate::cli::MonteCarloArgs;
use crate::{Failure, Out};

/// Everything `monte-carlo --format json` prints. A share (`--shard`) holds its runs' draws and
/// results and no summary; [`merge_shares`] joins the shares and summarises the whole.
#[derive(Debug, Serialize, Deserialize)]
pub struct MonteCarloReport {
    pub study: String,
    pub runs: usize,
    pub seed: u64,
    pub spread: Spread,
    /// The nominal pulse and damper the spreads are around.
    pub nominal: Nominal,
    #[serde(rename = "lumbar_limit_kN")]
    pub lumbar_limit_kn: f64,
    /// Per seat: the lumbar load's and the seat deceleration's distribution over every run.
    pub summary: Option<BTreeMap<String, SeatSummary>>,
    pub seats: Vec<SeatRuns>,
    pub draws: Vec<Draw>,
    pub wall_time_s: f64,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub shard: Option<Share>,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Nominal {
    pub body_mass_kg: f64,
    pub duration_s: f64,
    pub sink_rate_m_s: f64,
    pub max_yield_force_n: f64,
    pub tau_s: f64,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct SeatSummary {
    #[serde(rename = "lumbar_load_kN")]
    pub lumbar_load_kn: Summary,
    pub seat_decel_g: Summary,
}

fn summaries(seats: &[SeatRuns]) -> BTreeMap<String, SeatSummary> {
    seats
        .iter()
        .map(|s| {
            let (lumbar_load_kn, seat_decel_g) = monte_carlo::summarise(s);
            (s.suspension.name().to_string(), SeatSummary { lumbar_load_kn, seat_decel_g })
        })
        .collect()
}

pub(crate) fn run(cfg: &Config, a: &MonteCarloArgs, out: Out) -> Result<(), Failure> {
    crate::shares::refuse_out_for_share(a.shard.is_some(), out)?;
    let spread = Spread {
        mass_cv: a.mass_cv,
        duration_cv: a.duration_cv,
        sink_rate_cv: a.sink_rate_cv,
        max_yield_force_cv: a.max_yield_force_cv,
        tau_cv: a.tau_cv,
    };
    seat_studies::monte_carlo::check(cfg, &spread).map_err(Failure::Usage)?;
    let runs = a.runs as usize;
    let range = a.shard.unwrap_or(Share::WHOLE).range(runs);
    let t0 = std::time::Instant::now();
    let draws = monte_carlo::draws(cfg, &spread, a.seed, range);
    let suspensions = a.suspension.list();
    let bar = crate::progress::bar(draws.len() as u64, "monte-carlo");
    let seats = monte_carlo::run(cfg, &draws, &suspensions, &|| bar.inc(1)).map_err(crate::run_err("monte-carlo run"))?;
    bar.finish_and_clear();
    let (c, d) = (&cfg.scenario.crash, &cfg.model.mr_damper);
    let report = MonteCarloReport {
        study: "monte_carlo".into(),
        runs,
        seed: a.seed,
        spread,
        nominal: Nominal {
            body_mass_kg: seat_config::HYBRID_III_50M_MASS,
            duration_s: c.duration,
            sink_rate_m_s: c.sink_rate,
            max_yield_force_n: d.max_yield_force,
            tau_s: d.tau,
        },
        lumbar_limit_kn: seat_studies::compare::LUMBAR_LIMIT_KN,
        summary: a.shard.is_none().then(|| summaries(&seats)),
        seats,
        draws,
        wall_time_s: t0.elapsed().as_secs_f64(),
        shard: a.shard,
    };
    out.emit(|| table(&report), &report);
    match out.dir {
        Some(dir) => crate::write_json(&report, &dir.join("monte_carlo.json")),
        None => Ok(()),
    }
}

/// The summary table: per seat, the lumbar load's and the seat deceleration's distribution.
fn table(r: &MonteCarloReport) -> String {
    let s = &r.spread;
    let mut out = format!(
        "Monte Carlo: {} runs (seed {}), log-normal spreads (cv): mass {}, duration {}, sink rate {}, F_max {}, tau {}\n",
        r.runs, r.seed, s.mass_cv, s.duration_cv, s.sink_rate_cv, s.max_yield_force_cv, s.tau_cv
    );
    let Some(summary) = &r.summary else {
        return out + "(a share: its runs only; seat-testbed merge joins the shares)\n";
    };
    out += &format!(
        "{:<12} {:>9} {:>7} {:>7} {:>7} {:>7} {:>7} {:>11}   {:>9} {:>7}\n",
        "seat", "lumbar kN", "sd", "p5", "p50", "p95", "max", "> 6.67 kN", "seat g p50", "p95"
    );
    for (name, x) in summary {
        let (l, g) = (x.lumbar_load_kn, x.seat_decel_g);
        out += &format!(
            "{name:<12} {:>9.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>10.1}%   {:>9.1} {:>7.1}\n",
            l.mean,
            l.sd,
            l.p5,
            l.p50,
            l.p95,
            l.max,
            100.0 * l.share_above_limit,
            g.p50,
            g.p95
        );
    }
    out
}

/// The shares of `monte-carlo --shard I/N` (JSON values, labelled for errors) joined: draws and
/// results concatenated in run order, the summary of the whole computed as the unsharded run
/// computes it (so equal to it bit for bit), `wall_time_s` the shares' sum.
pub fn merge_shares(values: Vec<(String, serde_json::Value)>) -> Result<serde_json::Value, Failure> {
    let mut shares: Vec<(String, MonteCarloReport)> = Vec::new();
    for (label, v) in values {
        let r: MonteCarloReport =
            serde_json::from_value(v).map_err(|e| Failure::Usage(format!("merge {label}: not a monte-carlo share: {e}")))?;
        shares.push((label, r));
    }
    let headers: Vec<(&str, Option<(usize, usize)>)> =
        shares.iter().map(|(l, r)| (l.as_str(), r.shard.map(|s| (s.index, s.count)))).collect();
    let order = crate::shares::share_order("monte-carlo", &headers)?;
    let seats = |r: &MonteCarloReport| r.seats.iter().map(|s| s.suspension).collect::<Vec<_>>();
    let first = &shares[order[0]].1;
    for (label, r) in &shares {
        let bad = |why: &str| Failure::Usage(format!("merge {label}: {why}"));
        if (r.runs, r.seed, r.spread, r.nominal) != (first.runs, first.seed, first.spread, first.nominal) {
            return Err(bad("its runs, seed, spread or nominal values differ from the other shares'"));
        }
        if seats(r) != seats(first) {
            return Err(bad("its seats (--suspension) differ from the other shares'"));
        }
        if r.seats.iter().any(|s| s.lumbar_load_kn.len() != r.draws.len() || s.seat_decel_g.len() != r.draws.len()) {
            return Err(bad("a seat holds another number of runs than the share's draws"));
        }
    }
    shares.sort_by_key(|(_, r)| r.shard.map(|s| s.index));
    let mut it = shares.into_iter().map(|(_, r)| r);
    let mut whole = it.next().expect("share_order refuses an empty set");
    for r in it {
        whole.draws.extend(r.draws);
        for (a, b) in whole.seats.iter_mut().zip(r.seats) {
            a.lumbar_load_kn.extend(b.lumbar_load_kn);
            a.seat_decel_g.extend(b.seat_decel_g);
        }
        whole.wall_time_s += r.wall_time_s;
    }
    if whole.draws.len() != whole.runs {
        return Err(Failure::Usage(format!("merge: the shares hold {} runs, the study has {}", whole.draws.len(), whole.runs)));
    }
    whole.summary = Some(summaries(&whole.seats));
    whole.shard = None;
    Ok(serde_json::to_value(&whole).expect("a report serialises"))
}
