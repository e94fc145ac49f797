//! PNG versions of the paper's Figs. 3, 4 and 5 (plotters, bitmap backend). Text is drawn with
//! the DejaVu Sans shipped in `assets/` through ab_glyph, so a machine without fontconfig or any
//! system font still renders labels. Line styles follow the paper's caption of Fig. 3: semi-active
//! thick solid, passive MR thin solid, hydraulic dashed (colours added for screens).

use std::path::Path;
use std::sync::Once;

use plotters::coord::ranged1d::AsRangedCoord;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use seat_config::G;
use seat_sim::Suspension;

use crate::report::{ShockReport, SweepReport, VibrationReport};

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

fn init_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded TTF is known-good; if ab_glyph ever refused it, text would just be missing.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
        let _ = plotters::style::register_font(FAMILY, FontStyle::Bold, FONT);
    });
}

pub type PlotError = String;

fn err<E: std::fmt::Display>(e: E) -> PlotError {
    e.to_string()
}

/// Colour, width and dash of each suspension's curve.
fn look(s: Suspension) -> (RGBColor, u32, bool) {
    match s {
        Suspension::SemiActive => (RGBColor(0, 0, 0), 3, false),
        Suspension::PassiveMr => (RGBColor(200, 30, 30), 1, false),
        Suspension::Hydraulic => (RGBColor(30, 90, 210), 2, true),
    }
}

fn label(s: Suspension) -> &'static str {
    match s {
        Suspension::SemiActive => "semi-active MR",
        Suspension::PassiveMr => "passive MR",
        Suspension::Hydraulic => "passive hydraulic",
    }
}

/// Draws one curve with the suspension's look and a legend entry.
macro_rules! curve {
    ($chart:expr, $pts:expr, $color:expr, $width:expr, $dashed:expr, $label:expr) => {{
        let style: ShapeStyle = $color.stroke_width($width);
        if $dashed {
            $chart
                .draw_series(DashedLineSeries::new($pts, 9, 6, style))
                .map_err(err)?
                .label($label)
                .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 28, y)], 7, 4, style));
        } else {
            $chart
                .draw_series(LineSeries::new($pts, style))
                .map_err(err)?
                .label($label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 28, y)], style));
        }
    }};
}

macro_rules! legend {
    ($chart:expr, $pos:expr) => {
        $chart
            .configure_series_labels()
            .position($pos)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.5))
            .label_font((FAMILY, 15))
            .draw()
            .map_err(err)?
    };
}

/// Draws a chart's mesh and axis descriptions in the figures' one style; each `$method($arg)`
/// (label formatters) is applied before the common style, where the defaults would not do.
macro_rules! mesh {
    ($chart:expr, $x_desc:expr, $y_desc:expr $(, $method:ident($arg:expr))* $(,)?) => {
        $chart
            .configure_mesh()
            .x_desc($x_desc)
            .y_desc($y_desc)
            $(.$method($arg))*
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 16))
            .light_line_style(BLACK.mix(0.06))
            .draw()
            .map_err(err)?
    };
}

type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
type Chart<'a, 'b, X, Y> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<X, Y>>;

/// One panel's chart: its caption, and room for the axis labels (`y_label_area` pixels for the
/// y labels: wider where they have more digits).
fn panel<'a, 'b, X: AsRangedCoord, Y: AsRangedCoord>(
    area: &'a Area<'b>,
    caption: impl AsRef<str>,
    y_label_area: u32,
    x: X,
    y: Y,
) -> Result<Chart<'a, 'b, X::CoordDescType, Y::CoordDescType>, PlotError> {
    ChartBuilder::on(area)
        .caption(caption, (FAMILY, 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(y_label_area)
        .build_cartesian_2d(x, y)
        .map_err(err)
}

fn nice_max(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    v * 1.08
}

/// Fig. 3: transmissibility of pelvis, upper torso, viscera and head vs frequency (log x).
pub fn fig3(r: &VibrationReport, path: &Path) -> Result<(), PlotError> {
    init_font();
    let root = BitMapBackend::new(path, (1400, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled("Fig. 3  Vibration transmissibility (rms segment / rms floor acceleration), z0 = 25.4 mm sin 2πft", (FAMILY, 22))
        .map_err(err)?;
    let panels = root.split_evenly((2, 2));
    let segs = [(1usize, "a) Pelvis"), (2, "b) Upper torso"), (3, "c) Viscera"), (4, "d) Head")];
    let (f_lo, f_hi) = (
        r.frequencies_hz.first().copied().unwrap_or(0.5),
        r.frequencies_hz.last().copied().unwrap_or(20.0).max(r.frequencies_hz.first().copied().unwrap_or(0.5) * 1.01),
    );
    for (area, (seg, title)) in panels.iter().zip(segs) {
        let ymax =
            r.suspensions.iter().flat_map(|(_, e)| e.rows.iter().map(move |row| row.transmissibility.as_array()[seg])).fold(0.0, f64::max);
        let key_points =
            [0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 50.0].into_iter().filter(|f| *f >= f_lo && *f <= f_hi).collect::<Vec<f64>>();
        let mut chart = panel(area, title, 58, (f_lo..f_hi).log_scale().with_key_points(key_points), 0.0..nice_max(ymax))?;
        mesh!(
            chart,
            "frequency (Hz)",
            "transmissibility (-)",
            x_label_formatter(&|x| if *x >= 1.0 { format!("{x:.0}") } else { format!("{x:.1}") }),
            y_label_formatter(&|y| format!("{y:.1}")),
        );
        for s in [Suspension::Hydraulic, Suspension::PassiveMr, Suspension::SemiActive] {
            let Some(e) = r.suspensions.get(s) else { continue };
            let pts: Vec<(f64, f64)> = e.rows.iter().map(|row| (row.frequency_hz, row.transmissibility.as_array()[seg])).collect();
            let (c, w, d) = look(s);
            curve!(chart, pts, c, w, d, label(s));
        }
        legend!(chart, SeriesLabelPosition::UpperRight);
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Fig. 4: decelerations of seat, pelvis, upper torso, viscera, head vs time, and the
/// semi-active seat's applied yield force F0 and desired force.
pub fn fig4(r: &ShockReport, path: &Path) -> Result<(), PlotError> {
    init_font();
    let root = BitMapBackend::new(path, (1400, 1500)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let title = format!(
        "Fig. 4  Shock response, sink rate {} m/s, half-sine t_s = {:.0} ms (deceleration = -acceleration, in g)",
        r.sink_rate,
        r.shock_duration * 1e3
    );
    let root = root.titled(&title, (FAMILY, 22)).map_err(err)?;
    let panels = root.split_evenly((3, 2));
    let titles = ["a) Seat", "b) Pelvis", "c) Upper torso", "d) Viscera", "e) Head"];
    // The whole run (0.3 s by default: the rebound and the occupant's lift-off after the paper's
    // 150 ms axis).
    let t_end_ms = r.runs.iter().map(|run| run.history.time.last().copied().unwrap_or(0.0)).fold(0.0, f64::max) * 1e3;
    let t_end_ms = t_end_ms.max(1.0);
    for (i, title) in titles.iter().enumerate() {
        fig4_segment(&panels[i], r, i, title, t_end_ms)?;
    }
    fig4_yield_force(&panels[5], r, t_end_ms)?;
    root.present().map_err(err)?;
    Ok(())
}

/// One of Fig. 4's deceleration panels: segment `i` of the history (0 the seat, 1-4 the body)
/// of every suspension run, over [0, `t_end_ms`].
fn fig4_segment(area: &Area, r: &ShockReport, i: usize, title: &str, t_end_ms: f64) -> Result<(), PlotError> {
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for run in &r.runs {
        for a in &run.history.acceleration[i] {
            lo = lo.min(-a / G);
            hi = hi.max(-a / G);
        }
    }
    let pad = 0.06 * (hi - lo).max(1.0);
    let mut chart = panel(area, title, 58, 0.0..t_end_ms, (lo - pad)..(hi + pad))?;
    mesh!(chart, "time (ms)", "deceleration (g)", x_label_formatter(&|x| format!("{x:.0}")), y_label_formatter(&|y| format!("{y:.0}")));
    for s in [Suspension::Hydraulic, Suspension::PassiveMr, Suspension::SemiActive] {
        let Some(run) = r.runs.iter().find(|run| run.suspension == s) else { continue };
        let h = &run.history;
        let pts: Vec<(f64, f64)> =
            h.time.iter().zip(&h.acceleration[i]).filter(|(t, _)| **t * 1e3 <= t_end_ms + 1e-9).map(|(t, a)| (t * 1e3, -a / G)).collect();
        let (c, w, d) = look(s);
        curve!(chart, pts, c, w, d, label(s));
    }
    // The body curves start flat at 0 for the first ~20 ms: the upper left is free there.
    legend!(chart, if i == 0 { SeriesLabelPosition::UpperRight } else { SeriesLabelPosition::UpperLeft });
    Ok(())
}

/// Fig. 4 f): the semi-active seat's applied yield force and the law's desired force.
fn fig4_yield_force(area: &Area, r: &ShockReport, t_end_ms: f64) -> Result<(), PlotError> {
    let mut chart = panel(area, "f) Semi-active MR: yield force", 58, 0.0..t_end_ms, 0.0..1.75)?;
    mesh!(chart, "time (ms)", "force (kN)", x_label_formatter(&|x| format!("{x:.0}")));
    if let Some(run) = r.runs.iter().find(|run| run.suspension == Suspension::SemiActive) {
        let h = &run.history;
        let keep = |t: &f64| *t * 1e3 <= t_end_ms + 1e-9;
        let applied: Vec<(f64, f64)> =
            h.time.iter().zip(&h.yield_force_command).filter(|(t, _)| keep(t)).map(|(t, f)| (t * 1e3, f / 1e3)).collect();
        let desired: Vec<(f64, f64)> =
            h.time.iter().zip(&h.desired_force).filter(|(t, _)| keep(t)).map(|(t, f)| (t * 1e3, f / 1e3)).collect();
        curve!(chart, desired, RGBColor(230, 120, 0), 2, true, "desired force u_p");
        curve!(chart, applied, RGBColor(0, 0, 0), 2, false, "applied yield force F0 = u_pf");
        legend!(chart, SeriesLabelPosition::UpperRight);
    } else {
        area.draw(&Text::new("semi-active seat not run", (200, 200), (FAMILY, 18))).map_err(err)?;
    }
    Ok(())
}

/// Fig. 5: peak forces and HIC15 vs sink rate, with the moderate and severe thresholds.
pub fn fig5(r: &SweepReport, path: &Path) -> Result<(), PlotError> {
    init_font();
    let root = BitMapBackend::new(path, (1400, 1500)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let title = format!(
        "Fig. 5  Injury measures vs sink rate (half-sine t_s = {:.0} ms); dashed orange: moderate, dashed red: severe threshold",
        r.shock_duration * 1e3
    );
    let root = root.titled(&title, (FAMILY, 20)).map_err(err)?;
    let panels = root.split_evenly((3, 2));
    for (area, m) in panels.iter().zip(fig5_measures(&r.thresholds)) {
        fig5_panel(area, r, &m)?;
    }
    fig5_crossings(&panels[5], r)?;
    root.present().map_err(err)?;
    Ok(())
}

type Pick = fn(&seat_studies::studies::SweepRow) -> f64;

/// One of Fig. 5's measures: the panel's title and y label, the measure of a sweep row, and its
/// moderate and severe thresholds in the panel's unit.
struct Fig5Measure {
    title: &'static str,
    y_desc: &'static str,
    pick: Pick,
    moderate: f64,
    severe: f64,
}

fn fig5_measures(th: &injury::Thresholds) -> [Fig5Measure; 5] {
    let force = |title: &'static str, pick: Pick, t: injury::Threshold| Fig5Measure {
        title,
        y_desc: "force (kN)",
        pick,
        moderate: t.moderate / 1e3,
        severe: t.severe / 1e3,
    };
    [
        force("a) Pelvis force", |x| x.forces_kn.pelvis, th.pelvis),
        force("b) Upper torso compression (cervical)", |x| x.forces_kn.upper_torso_compression, th.upper_torso_compression),
        force("c) Upper torso tension (cervical)", |x| x.forces_kn.upper_torso_tension, th.upper_torso_tension),
        force("d) Viscera force", |x| x.forces_kn.viscera, th.viscera),
        Fig5Measure { title: "e) HIC15", y_desc: "HIC15 (-)", pick: |x| x.hic15, moderate: th.hic15.moderate, severe: th.hic15.severe },
    ]
}

/// One of Fig. 5's measure panels: every suspension's curve over the swept sink rates and the
/// two thresholds as labelled dashed lines.
fn fig5_panel(area: &Area, r: &SweepReport, m: &Fig5Measure) -> Result<(), PlotError> {
    let (x_lo, x_hi) = (r.from, if r.to > r.from { r.to } else { r.from + 0.1 });
    let data_max = r.suspensions.iter().flat_map(|(_, e)| e.rows.iter().map(m.pick)).fold(0.0, f64::max);
    let ymax = nice_max(data_max.max(m.severe));
    let mut chart = panel(area, m.title, 62, x_lo..x_hi, 0.0..ymax)?;
    mesh!(
        chart,
        "sink rate (m/s)",
        m.y_desc,
        x_label_formatter(&|x| format!("{x:.1}")),
        y_label_formatter(&|y| if *y >= 100.0 { format!("{y:.0}") } else { format!("{y:.1}") }),
    );
    for (level, value, color) in [("moderate", m.moderate, RGBColor(240, 150, 0)), ("severe", m.severe, RGBColor(210, 0, 0))] {
        chart.draw_series(DashedLineSeries::new(vec![(x_lo, value), (x_hi, value)], 12, 5, color.stroke_width(2))).map_err(err)?;
        let text = if m.y_desc.starts_with("force") { format!("{level} {value:.1} kN") } else { format!("{level} {value:.0}") };
        chart
            .draw_series(std::iter::once(Text::new(
                text,
                (x_lo + 0.62 * (x_hi - x_lo), value + 0.055 * ymax),
                (FAMILY, 14).into_font().color(&color),
            )))
            .map_err(err)?;
    }
    for s in [Suspension::Hydraulic, Suspension::PassiveMr, Suspension::SemiActive] {
        let Some(e) = r.suspensions.get(s) else { continue };
        let pts: Vec<(f64, f64)> = e.rows.iter().map(|row| (row.sink_rate, (m.pick)(row))).collect();
        let (c, w, d) = look(s);
        curve!(chart, pts, c, w, d, label(s));
    }
    legend!(chart, SeriesLabelPosition::UpperLeft);
    Ok(())
}

/// Fig. 5's sixth panel: the moderate-threshold crossings the text compares with the paper.
fn fig5_crossings(area: &Area, r: &SweepReport) -> Result<(), PlotError> {
    let mut y = 40;
    area.draw(&Text::new("Moderate-threshold crossings (m/s)", (30, y), (FAMILY, 19))).map_err(err)?;
    y += 34;
    for p in crate::report::PAPER_CROSSINGS.iter().filter(|p| p.level == "moderate") {
        let ours: Vec<String> = r
            .suspensions
            .iter()
            .map(|(s, e)| {
                let v = crate::report::crossing_of(&e.crossings, p.measure, p.level);
                format!("{} {}", short(*s), v.map_or("-".to_string(), |v| format!("{v:.2}")))
            })
            .collect();
        let paper = match (p.mr, p.hydraulic) {
            (Some(m), Some(h)) => format!("paper: MR {m:.1}, hydr. {h:.1}"),
            _ => "paper: never".to_string(),
        };
        area.draw(&Text::new(p.measure.replace('_', " "), (30, y), (FAMILY, 16))).map_err(err)?;
        area.draw(&Text::new(format!("  {}   ({paper})", ours.join(", ")), (30, y + 20), (FAMILY, 15))).map_err(err)?;
        y += 50;
    }
    Ok(())
}

fn short(s: Suspension) -> &'static str {
    match s {
        Suspension::SemiActive => "SA",
        Suspension::PassiveMr => "PMR",
        Suspension::Hydraulic => "hydr.",
    }
}

/// A sweep variable read back from a variant's name ("latency 5 ms" -> 5).
type XOf = fn(&str) -> Option<f64>;

/// One way the sensing study's instruments get worse: its name, its sweep variable read back from
/// a variant's name, and the x axis label.
struct Degradation {
    name: &'static str,
    x_of: XOf,
    x_desc: &'static str,
}

const DEGRADATIONS: [Degradation; 2] = [
    Degradation {
        name: "latency",
        x_of: |v| if v == "default DAQ" { Some(0.2) } else { v.strip_prefix("latency ")?.strip_suffix(" ms")?.parse().ok() },
        x_desc: "sensing latency (ms)",
    },
    Degradation {
        name: "noise",
        x_of: |v| if v == "default DAQ" { Some(1.0) } else { v.strip_prefix("noise x")?.parse().ok() },
        x_desc: "noise density (× a crash accelerometer's)",
    },
];

/// One measure of the sensing figure: its key in a row's measures, the y label, and its index in
/// the references' [pelvis kN, seat g] pairs.
struct SensedMeasure {
    key: &'static str,
    y_desc: &'static str,
    index: usize,
}

const SENSED_MEASURES: [SensedMeasure; 2] = [
    SensedMeasure { key: "pelvis_kN", y_desc: "pelvis load (kN)", index: 0 },
    SensedMeasure { key: "seat_peak_g", y_desc: "seat deceleration (g)", index: 1 },
];

/// The sensing figure's references: the loop that reads the state at each control period (s)
/// and the passive MR seat, each as [pelvis kN, seat g].
struct SensingReferences<'a> {
    ideal: &'a [(f64, [f64; 2])],
    passive: [f64; 2],
}

/// The sensing study as a figure: how the semi-active seat's pelvis load and seat deceleration
/// grow as the instruments' latency and noise get worse (both control rates), against the passive
/// MR seat (dashed) and the loop that reads the state itself (dotted): where a curve crosses the
/// dashed line, the semi-active seat stops beating the passive one.
pub fn sensing(
    rows: &[seat_studies::sensed::SensingRow],
    ideal: &[(f64, [f64; 2])],
    passive: [f64; 2],
    path: &Path,
) -> Result<(), PlotError> {
    init_font();
    let root = BitMapBackend::new(path, (1400, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled("Semi-active seat through a drop tower's instruments (6.71 m/s)", (FAMILY, 22)).map_err(err)?;
    let panels = root.split_evenly((2, 2));
    let refs = SensingReferences { ideal, passive };
    for (i, area) in panels.iter().enumerate() {
        sensing_panel(area, rows, &refs, &DEGRADATIONS[i % 2], &SENSED_MEASURES[i / 2])?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// One measure against one degradation, per control period, sorted by the sweep variable.
fn sensing_series(
    rows: &[seat_studies::sensed::SensingRow],
    refs: &SensingReferences,
    deg: &Degradation,
    m: &SensedMeasure,
) -> Vec<(f64, Vec<(f64, f64)>)> {
    refs.ideal
        .iter()
        .map(|&(p, _)| {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.control_period_s == p)
                .filter_map(|r| Some(((deg.x_of)(&r.variant)?, r.measures.iter().find(|x| x.0 == m.key)?.1)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            (p, pts)
        })
        .collect()
}

/// One panel of the sensing figure (left blank when no variant of `deg` was run).
fn sensing_panel(
    area: &Area,
    rows: &[seat_studies::sensed::SensingRow],
    refs: &SensingReferences,
    deg: &Degradation,
    m: &SensedMeasure,
) -> Result<(), PlotError> {
    let (ideal, passive, mi) = (refs.ideal, refs.passive, m.index);
    let series = sensing_series(rows, refs, deg, m);
    let xs = series.iter().flat_map(|(_, s)| s.iter().map(|p| p.0));
    let (x_lo, x_hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if !x_lo.is_finite() {
        return Ok(());
    }
    let y_hi = series.iter().flat_map(|(_, s)| s.iter().map(|p| p.1)).fold(passive[mi], f64::max);
    let y_lo =
        series.iter().flat_map(|(_, s)| s.iter().map(|p| p.1)).fold(ideal.iter().map(|i| i.1[mi]).fold(f64::INFINITY, f64::min), f64::min);
    let caption = format!("{} vs {}", m.y_desc.split(" (").next().unwrap_or(m.y_desc), deg.name);
    let mut chart = panel(area, caption, 58, (x_lo..x_hi * 1.05).log_scale(), (y_lo * 0.95)..(y_hi * 1.05))?;
    mesh!(chart, deg.x_desc, m.y_desc);
    let colours = [RGBColor(0, 0, 0), RGBColor(30, 90, 210)];
    for (k, (p, pts)) in series.iter().enumerate() {
        let c = colours[k % 2];
        let name = format!("through the instruments, {} kHz control", 1e-3 / p);
        chart
            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(3)))
            .map_err(err)?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 28, y)], c.stroke_width(3)));
        let yi = ideal[k].1[mi];
        let dotted = c.stroke_width(1);
        chart
            .draw_series(DashedLineSeries::new(vec![(x_lo, yi), (x_hi, yi)], 2, 4, dotted))
            .map_err(err)?
            .label(format!("reading the state, {} kHz", 1e-3 / p))
            .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 28, y)], 2, 4, dotted));
    }
    let red = RGBColor(200, 30, 30).stroke_width(2);
    chart
        .draw_series(DashedLineSeries::new(vec![(x_lo, passive[mi]), (x_hi, passive[mi])], 9, 6, red))
        .map_err(err)?
        .label("passive MR seat")
        .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 28, y)], 7, 4, red));
    legend!(chart, SeriesLabelPosition::UpperLeft);
    Ok(())
}

/// The comparison's heat map: one panel per pulse, laws down, occupants across; each cell the
/// margin to the rotorcraft lumbar limit (1 - load / 6.67 kN) at the pulse's own sink rate,
/// green when it passes, red when it fails, the load written in it.
pub fn compare_heatmap(
    cells: &[(String, String, String, f64, f64)],
    pulses: &[String],
    laws: &[String],
    occupants: &[String],
    path: &Path,
) -> Result<(), PlotError> {
    init_font();
    let width = 420 * pulses.len().max(1) as u32 + 120;
    let root = BitMapBackend::new(path, (width, 120 + 44 * laws.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled("Margin to the 6.67 kN lumbar limit at each pulse's own sink rate (load in kN)", (FAMILY, 20)).map_err(err)?;
    let panels = root.split_evenly((1, pulses.len().max(1)));
    // Names are drawn as text in the chart's own margin cells (x < 0, y > laws): plotters' axis
    // labels sit on cell edges, not centres.
    let (nl, no) = (laws.len() as f64, occupants.len() as f64);
    for (area, pulse) in panels.iter().zip(pulses) {
        let mut chart =
            ChartBuilder::on(area).caption(pulse, (FAMILY, 18)).margin(8).build_cartesian_2d(-1.1..no, 0.0..nl + 0.6).map_err(err)?;
        let text = |s: String, x: f64, y: f64| Text::new(s, (x, y), (FAMILY, 14));
        for (oi, o) in occupants.iter().enumerate() {
            chart.draw_series(std::iter::once(text(o.clone(), oi as f64 + 0.1, nl + 0.45))).map_err(err)?;
        }
        for (li, law) in laws.iter().enumerate() {
            let y = nl - 1.0 - li as f64;
            chart.draw_series(std::iter::once(text(law.clone(), -1.05, y + 0.65))).map_err(err)?;
            for (oi, o) in occupants.iter().enumerate() {
                let Some(&(_, _, _, margin, load)) = cells.iter().find(|c| &c.0 == pulse && &c.1 == law && &c.2 == o) else { continue };
                let m = margin.clamp(-0.3, 0.3) / 0.3;
                let colour = if m >= 0.0 {
                    RGBColor((255.0 * (1.0 - m)) as u8, 200, (255.0 * (1.0 - m)) as u8)
                } else {
                    RGBColor(230, (255.0 * (1.0 + m)) as u8, (255.0 * (1.0 + m)) as u8)
                };
                let x = oi as f64;
                chart
                    .draw_series(std::iter::once(Rectangle::new([(x + 0.02, y + 0.04), (x + 0.98, y + 0.96)], colour.filled())))
                    .map_err(err)?;
                chart.draw_series(std::iter::once(text(format!("{load:.2} ({:+.0}%)", 100.0 * margin), x + 0.1, y + 0.65))).map_err(err)?;
            }
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// The applied yield force of the best laws against the bound's history, for one case.
pub fn compare_forces(title: &str, series: &[(String, Vec<(f64, f64)>)], bound: &[(f64, f64)], path: &Path) -> Result<(), PlotError> {
    init_font();
    let root = BitMapBackend::new(path, (1200, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let t_end = series.iter().flat_map(|(_, s)| s.last().map(|p| p.0)).fold(bound.last().map_or(0.0, |p| p.0), f64::max).max(1e-3);
    let f_hi = series.iter().flat_map(|(_, s)| s.iter().map(|p| p.1)).chain(bound.iter().map(|p| p.1)).fold(0.0, f64::max);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FAMILY, 20))
        .margin(14)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..t_end * 1e3, 0.0..nice_max(f_hi / 1e3))
        .map_err(err)?;
    mesh!(chart, "time (ms)", "applied yield force F0 (kN)");
    let colours = [RGBColor(30, 90, 210), RGBColor(200, 30, 30), RGBColor(20, 140, 60), RGBColor(150, 60, 170)];
    for (k, (name, pts)) in series.iter().enumerate() {
        let c = colours[k % colours.len()].stroke_width(2);
        chart
            .draw_series(LineSeries::new(pts.iter().map(|(t, f)| (t * 1e3, f / 1e3)), c))
            .map_err(err)?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 28, y)], c));
    }
    let b = BLACK.stroke_width(3);
    chart
        .draw_series(LineSeries::new(bound.iter().map(|(t, f)| (t * 1e3, f / 1e3)), b))
        .map_err(err)?
        .label("bound (best history found)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 28, y)], b));
    legend!(chart, SeriesLabelPosition::UpperRight);
    root.present().map_err(err)?;
    Ok(())
}
