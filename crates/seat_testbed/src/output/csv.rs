//! CSV files written with `--out DIR` (the data behind each figure), through the `csv` crate
//! with serde row structs (the header is the struct's field names). SI units, one header line,
//! floats in shortest round-trip form.

use seat_sim::History;
use serde::Serialize;

use crate::report::{ShockReport, SweepReport, VibrationReport};

/// One row of `sweep.csv` (the field names are its header).
#[derive(Serialize)]
struct SweepCsvRow<'a> {
    suspension: &'a str,
    sink_rate_m_s: f64,
    pelvis_force_n: f64,
    upper_torso_compression_force_n: f64,
    upper_torso_tension_force_n: f64,
    viscera_force_n: f64,
    hic15: f64,
    max_stroke_m: f64,
    end_stop_hit: bool,
}

/// One row of `vibration.csv` (the field names are its header).
#[derive(Serialize)]
struct VibrationCsvRow<'a> {
    suspension: &'a str,
    frequency_hz: f64,
    seat_transmissibility: f64,
    pelvis_transmissibility: f64,
    upper_torso_transmissibility: f64,
    viscera_transmissibility: f64,
    head_transmissibility: f64,
    stroke_amplitude_m: f64,
    end_stop_hit: bool,
    settling_spread: f64,
    settled: bool,
}

/// The shock histories: one `shock_<suspension>.csv` per run, header [`History::csv_header`].
pub fn shock(r: &ShockReport, dir: &std::path::Path) -> Result<Vec<std::path::PathBuf>, csv::Error> {
    let mut files = Vec::new();
    for run in &r.runs {
        let path = dir.join(format!("shock_{}.csv", run.suspension.name()));
        write_history(&run.history, &path)?;
        files.push(path);
    }
    Ok(files)
}

fn write_history(h: &History, path: &std::path::Path) -> Result<(), csv::Error> {
    h.write_csv(std::io::BufWriter::new(std::fs::File::create(path)?), 1)
}

pub fn sweep(r: &SweepReport, path: &std::path::Path) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_path(path)?;
    for (s, e) in r.suspensions.iter() {
        for row in &e.rows {
            let f = row.forces_kn.to_newtons();
            w.serialize(SweepCsvRow {
                suspension: s.name(),
                sink_rate_m_s: row.sink_rate,
                pelvis_force_n: f.pelvis,
                upper_torso_compression_force_n: f.upper_torso_compression,
                upper_torso_tension_force_n: f.upper_torso_tension,
                viscera_force_n: f.viscera,
                hic15: row.hic15,
                max_stroke_m: row.max_stroke_m,
                end_stop_hit: row.end_stop_hit,
            })?;
        }
    }
    w.flush()?;
    Ok(())
}

pub fn vibration(r: &VibrationReport, path: &std::path::Path) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_path(path)?;
    for (s, e) in r.suspensions.iter() {
        for row in &e.rows {
            let t = row.transmissibility;
            w.serialize(VibrationCsvRow {
                suspension: s.name(),
                frequency_hz: row.frequency_hz,
                seat_transmissibility: t.seat,
                pelvis_transmissibility: t.pelvis,
                upper_torso_transmissibility: t.upper_torso,
                viscera_transmissibility: t.viscera,
                head_transmissibility: t.head,
                stroke_amplitude_m: row.stroke_amplitude_m,
                end_stop_hit: row.end_stop_hit,
                settling_spread: row.settling_spread,
                settled: row.settled,
            })?;
        }
    }
    w.flush()?;
    Ok(())
}
