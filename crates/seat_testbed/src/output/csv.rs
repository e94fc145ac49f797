//! CSV files written with `--out DIR` (the data behind each figure). SI units, one header line,
//! floats in shortest round-trip form.

use std::io::Write;

use seat_sim::History;

use crate::report::{ShockReport, SweepReport, VibrationReport};

pub const SWEEP_HEADER: &str = "suspension,sink_rate_m_s,pelvis_force_n,upper_torso_compression_force_n,\
upper_torso_tension_force_n,viscera_force_n,hic15,max_stroke_m,end_stop_hit";

pub const VIBRATION_HEADER: &str = "suspension,frequency_hz,seat_transmissibility,pelvis_transmissibility,\
upper_torso_transmissibility,viscera_transmissibility,head_transmissibility,stroke_amplitude_m,end_stop_hit";

/// The shock histories: one `shock_<suspension>.csv` per run, header [`History::CSV_HEADER`].
pub fn shock(r: &ShockReport, dir: &std::path::Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    let mut files = Vec::new();
    for run in &r.runs {
        let path = dir.join(format!("shock_{}.csv", run.suspension.name()));
        write_history(&run.history, &path)?;
        files.push(path);
    }
    Ok(files)
}

fn write_history(h: &History, path: &std::path::Path) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    h.write_csv(&mut w, 1)?;
    w.flush()
}

pub fn sweep(r: &SweepReport, path: &std::path::Path) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "{SWEEP_HEADER}")?;
    for (s, e) in r.suspensions.iter() {
        for row in &e.rows {
            let f = row.forces_kn.to_newtons();
            writeln!(
                w,
                "{},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
                s.name(),
                row.sink_rate,
                f.pelvis,
                f.upper_torso_compression,
                f.upper_torso_tension,
                f.viscera,
                row.hic15,
                row.max_stroke_m,
                row.end_stop_hit
            )?;
        }
    }
    w.flush()
}

pub fn vibration(r: &VibrationReport, path: &std::path::Path) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "{VIBRATION_HEADER}")?;
    for (s, e) in r.suspensions.iter() {
        for row in &e.rows {
            let t = row.transmissibility;
            writeln!(
                w,
                "{},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
                s.name(),
                row.frequency_hz,
                t.seat,
                t.pelvis,
                t.upper_torso,
                t.viscera,
                t.head,
                row.stroke_amplitude_m,
                row.end_stop_hit
            )?;
        }
    }
    w.flush()
}
