//! `seat-testbed report DIR`: the shock study's report rebuilt from the node pair's recordings
//! (`seat_plant_node -p output_dir:=DIR` writes `<suspension>_report.json` and `<suspension>.csv`
//! per run), so the injury and peak tables of a DDS run print exactly as `seat-testbed shock`
//! prints the offline engine's.
//!
//! The measures are read back from the report JSON (serde_json writes f64 in shortest
//! round-trip form, so they are bit-exact); the injury rows are recomputed from them with the
//! same thresholds the plant used (`Thresholds::default()`), as `seat-testbed shock` does. The
//! CSV time histories, when present, feed Fig. 4.

use std::path::{Path, PathBuf};

use injury::{injury_table, Thresholds};
use seat_config::ModelConfig;
use seat_sim::{DecelPeak, EndStopHit, ForcesKn, History, RunMeasures, RunResult, RunSpec, SegmentPeaks, Suspension};
use serde_json::Value;

use crate::report::{BySuspension, ShockEntry, ShockReport};

/// What a node-pair run said besides its measures (for the table's closing section).
#[derive(Debug, Clone)]
pub struct RunInfo {
    pub suspension: Suspension,
    pub file: PathBuf,
    pub mode: String,
    pub control_period: f64,
    pub interrupted: bool,
    pub fallback_active_at_end: bool,
    /// `counters` of the report, in the file's key order.
    pub counters: Vec<(String, u64)>,
}

pub struct PlantReports {
    pub shock: ShockReport,
    pub runs: Vec<RunInfo>,
}

fn num(v: &Value, path: &str, file: &Path) -> Result<f64, String> {
    let mut cur = v;
    for key in path.split('.') {
        cur = match key.parse::<usize>() {
            Ok(i) => cur.get(i),
            Err(_) => cur.get(key),
        }
        .ok_or_else(|| format!("{}: key `{path}` missing", file.display()))?;
    }
    match cur {
        // serde_json writes a non-finite float as null (a diverged run).
        Value::Null => Ok(f64::NAN),
        Value::Number(n) => n.as_f64().ok_or_else(|| format!("{}: `{path}` is not a number", file.display())),
        _ => Err(format!("{}: `{path}` is not a number", file.display())),
    }
}

fn measures(v: &Value, file: &Path) -> Result<RunMeasures, String> {
    let n = |p: &str| num(v, p, file);
    let peak = |seg: &str| -> Result<DecelPeak, String> {
        Ok(DecelPeak { decel_g: n(&format!("peaks.{seg}.decel_g"))?, time_s: n(&format!("peaks.{seg}.time_s"))? })
    };
    let end_stop_time = match v.pointer("/end_stop/time_s") {
        Some(Value::Null) | None => None,
        Some(_) => Some(n("end_stop.time_s")?),
    };
    Ok(RunMeasures {
        peaks: SegmentPeaks {
            seat: peak("seat")?,
            pelvis: peak("pelvis")?,
            upper_torso: peak("upper_torso")?,
            viscera: peak("viscera")?,
            head: peak("head")?,
        },
        forces_kn: ForcesKn {
            pelvis: n("forces_kN.pelvis")?,
            upper_torso_compression: n("forces_kN.upper_torso_compression")?,
            upper_torso_tension: n("forces_kN.upper_torso_tension")?,
            viscera: n("forces_kN.viscera")?,
        },
        hic15: n("hic15")?,
        hic15_window_s: [n("hic15_window_s.0")?, n("hic15_window_s.1")?],
        max_stroke_m: n("max_stroke_m")?,
        end_stop: EndStopHit {
            hit: v
                .pointer("/end_stop/hit")
                .and_then(Value::as_bool)
                .ok_or_else(|| format!("{}: `end_stop.hit` missing", file.display()))?,
            time_s: end_stop_time,
            peak_force_n: n("end_stop.peak_force_n")?,
        },
        peak_damper_yield_force_n: n("peak_damper_yield_force_n")?,
    })
}

/// Reads a `<suspension>.csv` written by the plant (header [`History::CSV_HEADER`]).
pub fn read_history(path: &Path) -> Result<History, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("");
    if header != History::CSV_HEADER {
        return Err(format!("{}: unexpected CSV header (want seat_sim::History::CSV_HEADER)", path.display()));
    }
    let ncol = History::CSV_HEADER.split(',').count();
    let mut h = History::with_capacity(text.len() / 400);
    for (i, line) in lines.enumerate() {
        if line.is_empty() {
            continue;
        }
        let row: Vec<f64> = line
            .split(',')
            .map(|c| c.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{}: line {}: {e}", path.display(), i + 2))?;
        if row.len() != ncol {
            return Err(format!("{}: line {}: {} columns, want {ncol}", path.display(), i + 2, row.len()));
        }
        h.time.push(row[0]);
        h.floor_position.push(row[1]);
        h.floor_velocity.push(row[2]);
        h.floor_acceleration.push(row[3]);
        for b in 0..5 {
            h.position[b].push(row[4 + b]);
            h.velocity[b].push(row[9 + b]);
            h.acceleration[b].push(row[14 + b]);
        }
        h.stroke.push(row[19]);
        h.yield_force_command.push(row[20]);
        h.desired_force.push(row[21]);
        h.damper_yield_force.push(row[22]);
        h.end_stop_force.push(row[23]);
        h.neck_compression.push(row[24]);
    }
    Ok(h)
}

/// Reads every `DIR/<suspension>_report.json` (paper order: hydraulic, passive-mr, semi-active).
/// Err(usage) when there is none or they disagree on the crash; the CSVs are read when
/// `with_history` (for Fig. 4).
pub fn read(cfg: &ModelConfig, dir: &Path, th: &Thresholds, with_history: bool) -> Result<PlantReports, String> {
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
        let text = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
        let v: Value = serde_json::from_str(&text).map_err(|e| format!("{}: not JSON: {e}", file.display()))?;
        match v.get("suspension").and_then(Value::as_str) {
            Some(name) if name == s.name() => {}
            other => return Err(format!("{}: `suspension` is {other:?}, want \"{}\"", file.display(), s.name())),
        }
        if v.get("scenario").and_then(Value::as_str).is_some_and(|sc| sc != "crash") {
            return Err(format!("{}: scenario is not `crash`: the shock tables only describe crash runs", file.display()));
        }
        let v0 = num(&v, "sink_rate", &file)?;
        let ts = num(&v, "shock_duration", &file)?;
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
        let m = measures(&v, &file)?;
        entries.push((s, ShockEntry { measures: m, injury: injury_table(&m.forces_kn.to_newtons(), m.hic15, th) }));
        let counters = v
            .get("counters")
            .and_then(Value::as_object)
            .map(|o| o.iter().map(|(k, x)| (k.clone(), x.as_u64().unwrap_or(0))).collect())
            .unwrap_or_default();
        let csv = dir.join(format!("{}.csv", s.name()));
        if with_history && csv.exists() {
            let h = read_history(&csv)?;
            let mut spec = RunSpec::crash(cfg, s, v0, ts);
            spec.control_period = num(&v, "control_period", &file).unwrap_or(spec.control_period);
            runs.push(RunResult { suspension: s, spec, history: h, measures: m, rest_stroke: 0.0 });
        }
        infos.push(RunInfo {
            suspension: s,
            file: file.clone(),
            mode: v.get("mode").and_then(Value::as_str).unwrap_or("?").to_string(),
            control_period: num(&v, "control_period", &file).unwrap_or(f64::NAN),
            interrupted: v.get("interrupted").and_then(Value::as_bool).unwrap_or(false),
            fallback_active_at_end: v.get("fallback_active_at_end").and_then(Value::as_bool).unwrap_or(false),
            counters,
        });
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
            gravity: cfg.crash.gravity,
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
        let c = |k: &str| r.counters.iter().find(|(n, _)| n == k).map_or(0, |(_, v)| *v);
        out.push_str(&format!(
            "  {:<12} {} period {} s: states {}, commands {} (missing {}, late {}, rejected {}), fallback activations {}{}{}  [{}]\n",
            r.suspension.name(),
            r.mode,
            r.control_period,
            c("states_published"),
            c("commands_received"),
            c("commands_missing"),
            c("commands_late"),
            c("commands_rejected"),
            c("fallback_activations"),
            if r.fallback_active_at_end { ", ON FALLBACK AT END" } else { "" },
            if r.interrupted { ", INTERRUPTED" } else { "" },
            r.file.display()
        ));
    }
    out
}
