//! Human-readable tables (the default `--format table`). Units are in the headers; values are in
//! ms, mm, kN and g here only — JSON and CSV stay SI.

use injury::format_injury_tables;
use seat_sim::Suspension;

use crate::report::{crossing_of, ShockReport, SweepReport, VibrationReport, PAPER_CROSSINGS};

/// Lays out rows of cells: first column left-aligned, the others right-aligned, two spaces apart.
pub(crate) fn grid(rows: &[Vec<String>]) -> String {
    let ncol = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> =
        (0..ncol).map(|c| rows.iter().filter_map(|r| r.get(c)).map(|s| s.chars().count()).max().unwrap_or(0)).collect();
    let mut out = String::new();
    for r in rows {
        let mut line = String::new();
        for (c, cell) in r.iter().enumerate() {
            if c > 0 {
                line.push_str("  ");
                line.push_str(&format!("{cell:>w$}", w = widths[c]));
            } else {
                line.push_str(&format!("{cell:<w$}", w = widths[c]));
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "-".to_string(), |v| format!("{v:.digits$}"))
}

pub fn shock(r: &ShockReport) -> String {
    let shape = match r.runs.first().map(|run| &run.spec.excitation) {
        Some(seat_physics::Excitation::Triangle { .. }) => "triangular",
        _ => "half-sine",
    };
    let mut out = format!(
        "Crash: sink rate v0 = {} m/s, {shape} floor pulse t_s = {:.1} ms, gravity {}\n\n",
        r.sink_rate,
        r.shock_duration * 1e3,
        format!("{:?}", r.gravity).to_lowercase()
    );
    out.push_str("Injury assessment (level in parentheses when a threshold is reached)\n");
    let cols: Vec<(&str, Vec<injury::InjuryRow>)> = r.suspensions.iter().map(|(s, e)| (s.name(), e.injury.clone())).collect();
    out.push_str(&format_injury_tables(&cols));

    out.push_str("\nPeak deceleration per segment (g) and when it occurs (ms after impact)\n");
    let mut rows = vec![{
        let mut h = vec!["segment".to_string()];
        for (s, _) in r.suspensions.iter() {
            h.push(format!("{} (g)", s.name()));
            h.push("at (ms)".to_string());
        }
        h
    }];
    for (i, seg) in seat_sim::SEGMENTS.iter().enumerate() {
        let mut row = vec![seg.to_string()];
        for (_, e) in r.suspensions.iter() {
            let p = e.measures.peaks.as_array()[i];
            row.push(format!("{:.2}", p.decel_g));
            row.push(format!("{:.2}", p.time_s * 1e3));
        }
        rows.push(row);
    }
    let mut line = |name: &str, f: &dyn Fn(&seat_sim::RunMeasures) -> String| {
        let mut row = vec![name.to_string()];
        for (_, e) in r.suspensions.iter() {
            row.push(f(&e.measures));
            row.push(String::new());
        }
        rows.push(row);
    };
    line("max stroke (mm)", &|m| format!("{:.1}", m.max_stroke_m * 1e3));
    line("end-stop hit at (ms)", &|m| m.end_stop.time_s.map_or("no".to_string(), |t| format!("{:.2}", t * 1e3)));
    line("end-stop peak force (kN)", &|m| format!("{:.2}", m.end_stop.peak_force_n / 1e3));
    line("HIC15", &|m| format!("{:.1}", m.hic15));
    line("HIC15 window (ms)", &|m| format!("{:.1}-{:.1}", m.hic15_window_s[0] * 1e3, m.hic15_window_s[1] * 1e3));
    out.push_str(&grid(&rows));
    out
}

/// Whether `v` is on the `every` grid counted from `from` (so table mode prints 6.1, 6.6, ...).
fn on_grid(v: f64, from: f64, every: f64) -> bool {
    let k = (v - from) / every;
    (k - k.round()).abs() < 1e-6
}

pub fn sweep(r: &SweepReport, table_step: f64) -> String {
    let mut out = format!(
        "Sink-rate sweep {}..{} m/s step {} m/s, half-sine t_s = {:.1} ms (table: every {} m/s; JSON/CSV: every rate)\n",
        r.from,
        r.to,
        r.step,
        r.shock_duration * 1e3,
        table_step
    );
    for (s, e) in r.suspensions.iter() {
        out.push_str(&format!("\n{}\n", s.name()));
        let mut rows = vec![[
            "sink rate (m/s)",
            "pelvis (kN)",
            "UT compression (kN)",
            "UT tension (kN)",
            "viscera (kN)",
            "HIC15",
            "max stroke (mm)",
            "end-stop",
        ]
        .map(String::from)
        .to_vec()];
        let n = e.rows.len();
        for (i, row) in e.rows.iter().enumerate() {
            if !(on_grid(row.sink_rate, r.from, table_step) || i + 1 == n) {
                continue;
            }
            let f = row.forces_kn;
            rows.push(vec![
                format!("{:.2}", row.sink_rate),
                format!("{:.2}", f.pelvis),
                format!("{:.2}", f.upper_torso_compression),
                format!("{:.2}", f.upper_torso_tension),
                format!("{:.2}", f.viscera),
                format!("{:.1}", row.hic15),
                format!("{:.1}", row.max_stroke_m * 1e3),
                if row.end_stop_hit { "hit" } else { "-" }.to_string(),
            ]);
        }
        out.push_str(&grid(&rows));
    }

    out.push_str("\nThreshold crossings: sink rate (m/s) at which each measure first reaches the threshold\n");
    out.push_str("(linear interpolation between swept rates; \"-\" = not reached in the swept range; paper: MR = semi-active MR seat)\n");
    let mut head = vec!["measure".to_string(), "level".to_string(), "threshold".to_string()];
    head.extend(r.suspensions.iter().map(|(s, _)| s.name().to_string()));
    head.extend(["paper MR".to_string(), "paper hydraulic".to_string()]);
    let mut rows = vec![head];
    let th = r.thresholds.fields();
    for p in PAPER_CROSSINGS {
        let (_, t, unit) = th.iter().find(|(n, _, _)| *n == p.measure).copied().expect("known measure");
        let value = if p.level == "moderate" { t.moderate } else { t.severe };
        let thr = if unit == "N" { format!("{:.1} kN", value / 1e3) } else { format!("{value}") };
        let mut row = vec![p.measure.to_string(), p.level.to_string(), thr];
        row.extend(r.suspensions.iter().map(|(_, e)| opt(crossing_of(&e.crossings, p.measure, p.level), 2)));
        row.push(p.mr.map_or("never".to_string(), |v| format!("{v:.1}")));
        row.push(p.hydraulic.map_or("never".to_string(), |v| format!("{v:.1}")));
        rows.push(row);
    }
    out.push_str(&grid(&rows));
    let hic: Vec<String> = r.suspensions.iter().map(|(s, e)| format!("{} {:.1}", s.name(), e.max_hic15)).collect();
    out.push_str(&format!("Max HIC15 over the sweep: {} (paper: around or below 100)\n", hic.join(", ")));
    out
}

const SEG_SHORT: [&str; 5] = ["seat", "pelvis", "torso", "viscera", "head"];

pub fn vibration(r: &VibrationReport) -> String {
    let mut out = format!(
        "Vibration transmissibility (rms segment acceleration / rms floor acceleration, steady state), \
         z0 = {:.1} mm sin(2πft), gravity {}\n",
        r.amplitude_m * 1e3,
        format!("{:?}", r.gravity).to_lowercase()
    );
    let names: Vec<Suspension> = r.suspensions.iter().map(|(s, _)| *s).collect();
    let mut head = vec!["f (Hz)".to_string()];
    for _ in &names {
        head.extend(SEG_SHORT.iter().map(|s| s.to_string()));
    }
    let mut rows = vec![head];
    for (i, f) in r.frequencies_hz.iter().enumerate() {
        let mut row = vec![format!("{f:.2}")];
        for (_, e) in r.suspensions.iter() {
            // `*`: the point has not settled (VibrationRow::settled).
            let mark = if e.rows[i].settled { "" } else { "*" };
            row.extend(e.rows[i].transmissibility.as_array().iter().map(|t| format!("{t:.3}{mark}")));
        }
        rows.push(row);
    }
    let body = grid(&rows);
    // A group label line: each suspension's name starts above its "seat" column.
    let first = body.lines().next().unwrap_or("");
    let mut label = String::new();
    let mut from = 0usize;
    for s in &names {
        let Some(p) = first[from..].find(" seat") else { break };
        let at = from + p + 1;
        from = at + 4;
        if !label.is_empty() {
            label.push(' ');
        }
        while label.len() < at {
            label.push(' ');
        }
        label.push_str(s.name());
    }
    out.push_str(label.trim_end());
    out.push('\n');
    out.push_str(&body);
    out.push_str(&unsettled_note(r));
    out
}

/// The footnote of the `*` marks: how many points have not settled, and the worst.
fn unsettled_note(r: &VibrationReport) -> String {
    let points: Vec<(Suspension, &seat_studies::studies::VibrationRow)> =
        r.suspensions.iter().flat_map(|(s, e)| e.rows.iter().filter(|x| !x.settled).map(move |x| (*s, x))).collect();
    let Some((s, worst)) = points.iter().max_by(|a, b| a.1.settling_spread.total_cmp(&b.1.settling_spread)) else {
        return String::new();
    };
    format!(
        "* not settled ({} points): the measurement's two halves differ by more than {:.1}% \
         (vibration.settle_tolerance); worst {} at {:.2} Hz, {:.1}%\n",
        points.len(),
        100.0 * r.settle_tolerance,
        s.name(),
        worst.frequency_hz,
        100.0 * worst.settling_spread
    )
}

/// The sensing study: one line per instrument variant and control period.
pub fn sensing(rows: &[seat_studies::sensed::SensingRow]) -> String {
    let mut out = String::from(
        "Semi-active seat through the instruments and the estimator vs reading the state itself\n\
         (worst = largest relative change of seat peak, pelvis, upper torso, viscera, HIC15, stroke)\n\n",
    );
    out.push_str(&format!(
        "{:<44} {:>8} {:>8} {:>10} {:>10} {:>10} {:>10}  {}\n",
        "instruments", "period", "worst %", "ż1 rms", "ż1 max", "z1-z0 rms", "z1-z0 max", "beats passive MR"
    ));
    out.push_str(&format!("{:<44} {:>8} {:>8} {:>10} {:>10} {:>10} {:>10}\n", "", "ms", "", "m/s", "m/s", "mm", "mm"));
    for r in rows {
        let e = &r.errors;
        out.push_str(&format!(
            "{:<44} {:>8} {:>8.2} {:>10.3} {:>10.3} {:>10.3} {:>10.3}  {}\n",
            r.variant,
            r.control_period_s * 1e3,
            r.worst_relative * 100.0,
            e.seat_velocity_rms,
            e.seat_velocity_max,
            e.stroke_rms * 1e3,
            e.stroke_max * 1e3,
            if r.beats_passive_mr { "yes" } else { "NO" }
        ));
    }
    out
}
