//! `seat-testbed report DIR`: the shock study's report rebuilt from the node pair's recordings
//! (`seat_plant_node -p output_dir:=DIR` writes `<suspension>_report.json` and `<suspension>.csv`
//! per run), so the injury and peak tables of a DDS run print exactly as `seat-testbed shock`
//! prints the offline engine's.
//!
//! The report is read back as the plant's own type (`seat_loop::RunReport`; serde_json writes
//! f64 in shortest round-trip form, so the measures are bit-exact); the injury rows are
//! recomputed from them with the given thresholds, as `seat-testbed shock` does. The CSV time
//! histories, when present, feed Fig. 4.

use std::path::{Path, PathBuf};

use injury::Thresholds;
use seat_config::Config;
use seat_loop::RunReport;
use seat_sim::{History, RunResult, RunSpec, Suspension};

use crate::report::{BySuspension, ShockEntry, ShockReport};

/// What a node-pair run said besides its measures (for the table's closing section).
#[derive(Debug, Clone)]
pub struct RunInfo {
    pub suspension: Suspension,
    pub file: PathBuf,
    pub report: RunReport,
}

pub struct PlantReports {
    pub shock: ShockReport,
    pub runs: Vec<RunInfo>,
}

/// Reads a `<suspension>_report.json` written by the plant.
pub fn read_report(file: &Path) -> Result<RunReport, String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: not JSON: {e}", file.display()))?;
    if v.get("complete") == Some(&serde_json::Value::Bool(false)) {
        return Err(format!(
            "{}: incomplete: the plant stopped before the end of its run (its CSV and MCAP hold what was recorded up to then)",
            file.display()
        ));
    }
    serde_json::from_value(v).map_err(|e| format!("{}: not a seat_plant_node report: {e}", file.display()))
}

/// Reads a `<suspension>.csv` written by the plant (header [`History::csv_header`]).
pub fn read_history(path: &Path) -> Result<History, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    History::read_csv(std::io::BufReader::new(file)).map_err(|e| format!("{}: {e}", path.display()))
}

/// Whether [`read`] also loads each run's recorded time history (`<suspension>.csv`): Fig. 4
/// needs them, the tables do not.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Histories {
    Skip,
    Read,
}

/// Reads every `DIR/<suspension>_report.json` (paper order: hydraulic, passive-mr, semi-active).
/// Err(usage) when there is none or they disagree on the crash; the CSVs are read (where
/// present) when `histories` is [`Histories::Read`].
pub fn read(cfg: &Config, dir: &Path, th: &Thresholds, histories: Histories) -> Result<PlantReports, String> {
    if !dir.is_dir() {
        return Err(format!("report: `{}` is not a directory", dir.display()));
    }
    let mut entries = Vec::new();
    let mut infos = Vec::new();
    let mut runs = Vec::new();
    let mut crash: Option<(f64, f64, PathBuf)> = None;
    for s in Suspension::ALL {
        let file = dir.join(format!("{}_report.json", s.name()));
        if !file.exists() {
            continue;
        }
        let rep = read_report(&file)?;
        if rep.suspension != s.name() {
            return Err(format!("{}: `suspension` is \"{}\", want \"{}\"", file.display(), rep.suspension, s.name()));
        }
        if rep.scenario != "crash" {
            return Err(format!("{}: scenario is not `crash`: the shock tables only describe crash runs", file.display()));
        }
        let (Some(v0), Some(ts)) = (rep.sink_rate, rep.shock_duration) else {
            return Err(format!("{}: `sink_rate` or `shock_duration` missing: not a half-sine crash", file.display()));
        };
        match &crash {
            None => crash = Some((v0, ts, file.clone())),
            Some((v, t, first)) if *v != v0 || *t != ts => {
                return Err(format!(
                    "{} (v0 = {v0} m/s, t_s = {ts} s) and {} (v0 = {v} m/s, t_s = {t} s) are different crashes: one table needs one crash",
                    file.display(),
                    first.display()
                ))
            }
            Some(_) => {}
        }
        let m = rep.measures;
        entries.push((s, ShockEntry { measures: m, injury: m.injury(th) }));
        let csv = dir.join(format!("{}.csv", s.name()));
        if histories == Histories::Read && csv.exists() {
            let h = read_history(&csv)?;
            let mut spec = RunSpec::crash(cfg, s, v0, ts);
            spec.control_period = rep.control_period;
            runs.push(RunResult { suspension: s, spec, history: h, measures: m, rest_stroke: 0.0 });
        }
        infos.push(RunInfo { suspension: s, file: file.clone(), report: rep });
    }
    let Some((v0, ts, _)) = crash else {
        return Err(format!(
            "report: no plant report in `{}` (want hydraulic_report.json, passive-mr_report.json or semi-active_report.json, written by seat_plant_node -p output_dir:=DIR)",
            dir.display()
        ));
    };
    Ok(PlantReports {
        shock: ShockReport {
            study: "shock",
            sink_rate: v0,
            shock_duration: ts,
            gravity: cfg.scenario.crash.gravity,
            suspensions: BySuspension(entries),
            runs,
        },
        runs: infos,
    })
}

/// The closing section of the table: where each column came from and how the DDS loop went.
pub fn runs_table(runs: &[RunInfo]) -> String {
    let mut out = String::from("\nNode-pair runs (seat_plant_node reports)\n");
    for r in runs {
        let (rep, c) = (&r.report, &r.report.counters);
        out.push_str(&format!(
            "  {:<12} {} period {} s: states {}, commands {} (missing {}, late {}, rejected {}), fallback activations {}{}{}  [{}]\n",
            r.suspension.name(),
            rep.mode,
            rep.control_period,
            c.states_published,
            c.commands_received,
            c.commands_missing,
            c.commands_late,
            c.commands_rejected,
            c.fallback_activations,
            if rep.fallback_active_at_end { ", ON FALLBACK AT END" } else { "" },
            if rep.interrupted { ", INTERRUPTED" } else { "" },
            r.file.display()
        ));
    }
    out
}
