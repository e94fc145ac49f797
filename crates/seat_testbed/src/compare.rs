//! `seat-testbed compare`: the laws × occupants × pulses × sink rates study, its tables, JSON,
//! CSV and figures.

use std::path::Path;

use seat_config::{Config, Occupant, PulsePreset};
use seat_studies::compare::{self, BoundResult, CaseResult, Grid, Objective, Share};
use serde::Serialize;

use crate::cli::{CompareArgs, ObjectiveArg};
use crate::{Failure, Out};

/// Everything `compare --format json` prints (and compare.json holds).
#[derive(Serialize)]
struct CompareReport {
    study: &'static str,
    grid: Grid,
    lumbar_limit_kn: f64,
    cases: Vec<CaseResult>,
    /// The mass-aware laws told the occupant (right) and the paper's 50th male (wrong).
    told: Vec<(CaseResult, CaseResult)>,
    bounds: Vec<BoundResult>,
    /// With `--bound`: what it minimised, over how many segments and how long.
    #[serde(skip_serializing_if = "Option::is_none")]
    bound_settings: Option<BoundSettings>,
    wall_time_s: f64,
    /// `--shard I/N`: which share this is, and the whole grid's sizes (merge checks them).
    #[serde(skip_serializing_if = "Option::is_none")]
    shard: Option<ShardInfo>,
}

#[derive(Serialize)]
struct BoundSettings {
    objective: Objective,
    segments: u32,
    horizon_s: f64,
}

#[derive(Serialize)]
struct ShardInfo {
    index: usize,
    count: usize,
    /// Cases and bounds of the whole grid.
    cases: usize,
    bounds: usize,
}

pub(crate) fn run(cfg: &Config, a: &CompareArgs, out: Out) -> Result<(), Failure> {
    crate::shares::refuse_out_for_share(a.shard.is_some(), out)?;
    let grid =
        Grid { laws: a.laws.clone(), occupants: a.occupants.clone(), pulses: a.pulses.clone(), sink_rate_fractions: a.fractions.clone() };
    let occupants = check_names(cfg, &grid)?;
    let t0 = std::time::Instant::now();
    let total = grid.laws.len() * grid.occupants.len() * grid.pulses.len() * grid.sink_rate_fractions.len();
    let bar = crate::progress::bar(total as u64, "compare");
    let share = a.shard.unwrap_or(Share::WHOLE);
    let cases =
        compare::compare_share(cfg, &grid, share, &|done, _| bar.set_position(done as u64)).map_err(crate::run_err("compare run"))?;
    bar.finish_and_clear();
    let mass_aware: Vec<&str> = ["rclf", "soft_landing"].into_iter().filter(|l| grid.laws.iter().any(|g| g == l)).collect();
    let told = if share.index == 0 {
        compare::told_study(cfg, &mass_aware, &occupants, PulsePreset::Paper).map_err(crate::run_err("told-mass run"))?
    } else {
        Vec::new()
    };
    let objective = match a.objective {
        ObjectiveArg::LumbarLoad => Objective::LumbarLoad,
        ObjectiveArg::SeatDeceleration => Objective::SeatDeceleration,
    };
    let bounds = if a.bound {
        compare::bounds_share(cfg, &grid, objective, (a.segments as usize, a.horizon), share).map_err(crate::run_err("bound"))?
    } else {
        Vec::new()
    };
    let shard =
        a.shard.map(|s| ShardInfo { index: s.index, count: s.count, cases: total, bounds: grid.pulses.len() * grid.occupants.len() });
    let report = CompareReport {
        study: "compare",
        shard,
        grid,
        lumbar_limit_kn: compare::LUMBAR_LIMIT_KN,
        cases,
        told,
        bounds,
        bound_settings: a.bound.then_some(BoundSettings { objective, segments: a.segments, horizon_s: a.horizon }),
        wall_time_s: t0.elapsed().as_secs_f64(),
    };
    out.emit(|| table(&report), &report);
    match out.dir {
        Some(dir) => write_files(cfg, &report, dir),
        None => Ok(()),
    }
}

/// The grid's law, occupant and pulse names, checked before anything runs (a typo is a usage
/// error, not a failed study); the occupants, for the told-mass study.
fn check_names(cfg: &Config, grid: &Grid) -> Result<Vec<Occupant>, Failure> {
    let usage = |e: seat_sim::RunError| Failure::Usage(e.to_string());
    for l in &grid.laws {
        compare::law(l, &cfg.model).map_err(usage)?;
    }
    let occupants: Vec<Occupant> = grid
        .occupants
        .iter()
        .map(|o| o.parse::<Occupant>().map_err(|e| Failure::Usage(format!("--occupants: {e}"))))
        .collect::<Result<_, _>>()?;
    for p in &grid.pulses {
        p.parse::<PulsePreset>().map_err(|e| Failure::Usage(format!("--pulses: {e}")))?;
    }
    Ok(occupants)
}

/// `--out DIR`: compare.json, compare.csv, the heat map and (with `--bound`) the force figure.
fn write_files(cfg: &Config, report: &CompareReport, dir: &Path) -> Result<(), Failure> {
    crate::write_json(report, &dir.join("compare.json"))?;
    write_csv(&report.cases, &dir.join("compare.csv")).map_err(crate::run_err("writing compare.csv"))?;
    let own = own_rate(report);
    let cells: Vec<_> = own
        .iter()
        .map(|c| (c.case.pulse.clone(), c.case.law.clone(), c.case.occupant.clone(), c.lumbar_margin, c.measures.lumbar_load_kn))
        .collect();
    crate::plots::compare_heatmap(&cells, &report.grid.pulses, &report.grid.laws, &report.grid.occupants, &dir.join("compare_heatmap.png"))
        .map_err(|e| Failure::Run(format!("compare_heatmap.png: {e}")))?;
    if let Some(b) = report.bounds.first() {
        plot_forces(cfg, b, &dir.join("compare_forces.png"))?;
    }
    Ok(())
}

/// The cases at each pulse's own sink rate (fraction 1).
fn own_rate(r: &CompareReport) -> Vec<&CaseResult> {
    r.cases
        .iter()
        .filter(|c| PulsePreset::from_name(&c.case.pulse).is_some_and(|p| (c.case.sink_rate / p.pulse().1 - 1.0).abs() < 1e-9))
        .collect()
}

/// The two MR laws closest to the bound, and the bound's own history, for its case.
fn plot_forces(cfg: &Config, b: &BoundResult, path: &Path) -> Result<(), Failure> {
    let (Some(pulse), Some(occupant)) = (PulsePreset::from_name(&b.pulse), Occupant::from_name(&b.occupant)) else { return Ok(()) };
    let case = compare::case_config(cfg, occupant, pulse, b.sink_rate);
    let mut best: Vec<&(String, f64, f64)> = b.gaps.iter().filter(|g| g.0 != "hydraulic").collect();
    best.sort_by(|x, y| x.1.total_cmp(&y.1));
    let mut series = Vec::new();
    for (law, v, gap) in best.into_iter().take(2) {
        let (t, f) = compare::law_force_history(&case, law).map_err(crate::run_err("law history"))?;
        series.push((format!("{law} ({v:.2}, +{:.1}%)", 100.0 * gap), t.into_iter().zip(f).collect::<Vec<_>>()));
    }
    let seg = b.bound.segment;
    let end = case.scenario.crash.run_duration;
    let mut pts = Vec::new();
    for (i, f) in b.bound.yield_force.iter().enumerate() {
        let t1 = if i + 1 == b.bound.yield_force.len() { end } else { (i + 1) as f64 * seg };
        pts.push((i as f64 * seg, *f));
        pts.push((t1, *f));
    }
    let title =
        format!("{} {} at {:.2} m/s: applied F0, bound {:.2} {}", b.pulse, b.occupant, b.sink_rate, b.bound.value, unit(b.bound.objective));
    crate::plots::compare_forces(&title, &series, &pts, path).map_err(|e| Failure::Run(format!("{}: {e}", path.display())))
}

fn unit(o: Objective) -> &'static str {
    match o {
        Objective::LumbarLoad => "kN",
        Objective::SeatDeceleration => "g",
    }
}

#[derive(Serialize)]
struct CsvRow<'a> {
    law: &'a str,
    occupant: &'a str,
    pulse: &'a str,
    sink_rate_m_s: f64,
    lumbar_load_kn: f64,
    lumbar_margin: f64,
    seat_peak_g: f64,
    physical_floor_g: f64,
    dri: f64,
    hic15: f64,
    pelvis_kn: f64,
    max_stroke_m: f64,
    end_stop_hit: bool,
}

fn write_csv(cases: &[CaseResult], path: &Path) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_path(path)?;
    for c in cases {
        let m = &c.measures;
        w.serialize(CsvRow {
            law: &c.case.law,
            occupant: &c.case.occupant,
            pulse: &c.case.pulse,
            sink_rate_m_s: c.case.sink_rate,
            lumbar_load_kn: m.lumbar_load_kn,
            lumbar_margin: c.lumbar_margin,
            seat_peak_g: m.peaks.seat.decel_g,
            physical_floor_g: c.physical_floor_g,
            dri: m.dri,
            hic15: m.hic15,
            pelvis_kn: m.forces_kn.pelvis,
            max_stroke_m: m.max_stroke_m,
            end_stop_hit: m.end_stop.hit,
        })?;
    }
    w.flush()?;
    Ok(())
}

fn table(r: &CompareReport) -> String {
    let mut s = String::new();
    s += &format!(
        "Laws × occupants at each pulse's own sink rate: lumbar load kN (margin to {:.2} kN) / seat g / DRI\n",
        compare::LUMBAR_LIMIT_KN
    );
    let own = own_rate(r);
    for p in &r.grid.pulses {
        let Some(first) = own.iter().find(|c| &c.case.pulse == p) else { continue };
        s += &format!(
            "\n{p} at {:.2} m/s (no force history can keep the seat below {:.1} g)\n",
            first.case.sink_rate, first.physical_floor_g
        );
        let mut rows = vec![std::iter::once("law".to_string()).chain(r.grid.occupants.iter().cloned()).collect::<Vec<_>>()];
        for l in &r.grid.laws {
            let mut row = vec![l.clone()];
            for o in &r.grid.occupants {
                row.push(own.iter().find(|c| &c.case.pulse == p && &c.case.law == l && &c.case.occupant == o).map_or("-".into(), |c| {
                    let m = &c.measures;
                    format!("{:.2} ({:+.0}%) / {:.1} / {:.1}", m.lumbar_load_kn, 100.0 * c.lumbar_margin, m.peaks.seat.decel_g, m.dri)
                }));
            }
            rows.push(row);
        }
        if !r.bounds.is_empty() {
            let mut row = vec![format!("bound ({})", unit(r.bounds[0].bound.objective))];
            for o in &r.grid.occupants {
                row.push(r.bounds.iter().find(|b| &b.pulse == p && &b.occupant == o).map_or("-".into(), |b| {
                    let m = &b.bound.measures;
                    format!("{:.2} / {:.1} / {:.1}", m.lumbar_load_kn, m.peaks.seat.decel_g, m.dri)
                }));
            }
            rows.push(row);
        }
        s += &crate::output::table::grid(&rows);
    }
    if !r.bounds.is_empty() {
        s += "\nGap of each law to the bound (law / bound - 1) at each pulse's own sink rate\n";
        let mut rows = vec![std::iter::once("pulse, occupant".to_string()).chain(r.grid.laws.iter().cloned()).collect::<Vec<_>>()];
        for b in &r.bounds {
            let mut row = vec![format!("{}, {}", b.pulse, b.occupant)];
            for l in &r.grid.laws {
                row.push(b.gaps.iter().find(|g| &g.0 == l).map_or("-".into(), |g| format!("{:+.1}%", 100.0 * g.2)));
            }
            rows.push(row);
        }
        s += &crate::output::table::grid(&rows);
    }
    if !r.told.is_empty() {
        s += "\nTold the occupant vs told the paper's 50th male (paper pulse, 6.71 m/s): lumbar load kN / seat g\n";
        let mut rows = vec![vec!["law".to_string(), "occupant".into(), "told right".into(), "told 50th".into()]];
        for (right, wrong) in &r.told {
            let f = |c: &CaseResult| format!("{:.3} / {:.1}", c.measures.lumbar_load_kn, c.measures.peaks.seat.decel_g);
            rows.push(vec![right.case.law.clone(), right.case.occupant.clone(), f(right), f(wrong)]);
        }
        s += &crate::output::table::grid(&rows);
    }
    s += &format!("\n{} runs in {:.1} s\n", r.cases.len(), r.wall_time_s);
    s
}

/// The shares of `compare --shard I/N` (JSON values, labelled for errors: their files) joined:
/// the unsharded study's JSON (the same values; `wall_time_s` the shares' sum). Every share
/// exactly once, all of one grid and one count; anything else is refused naming the share.
pub fn merge_shares(values: Vec<(String, serde_json::Value)>) -> Result<serde_json::Value, Failure> {
    let header = |v: &serde_json::Value| Some((v["shard"]["index"].as_u64()? as usize, v["shard"]["count"].as_u64()? as usize));
    let headers: Vec<(&str, Option<(usize, usize)>)> = values.iter().map(|(l, v)| (l.as_str(), header(v))).collect();
    let order = crate::shares::share_order("compare", &headers)?;
    let first = &values[order[0]].1;
    for (label, v) in &values {
        for key in ["grid", "lumbar_limit_kn", "bound_settings"] {
            if first[key] != v[key] {
                return Err(Failure::Usage(format!("merge {label}: its `{key}` differs from the other shares'")));
            }
        }
    }
    let shares: Vec<&serde_json::Value> = order.iter().map(|&k| &values[k].1).collect();
    let joined =
        |key: &str| -> Vec<serde_json::Value> { shares.iter().flat_map(|v| v[key].as_array().cloned().unwrap_or_default()).collect() };
    let mut merged = shares[0].clone();
    let (cases, bounds) = (joined("cases"), joined("bounds"));
    for (key, got) in [("cases", cases.len()), ("bounds", bounds.len())] {
        let want = merged["shard"][key].as_u64().unwrap_or(0) as usize;
        // Bounds exist only in a --bound run: then all of them, else none.
        if got != want && !(key == "bounds" && got == 0) {
            return Err(Failure::Usage(format!("merge: the shares hold {got} {key}, the grid has {want}")));
        }
    }
    merged["cases"] = cases.into();
    merged["bounds"] = bounds.into();
    merged["wall_time_s"] = shares.iter().map(|v| v["wall_time_s"].as_f64().unwrap_or(0.0)).sum::<f64>().into();
    if let Some(m) = merged.as_object_mut() {
        m.remove("shard");
    }
    Ok(merged)
}
