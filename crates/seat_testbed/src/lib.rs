//! `seat-testbed`: the command-line face of the crew-seat simulation (Choi & Wereley 2005).
//!
//! Subcommands run the paper's three studies on the pure engine (`seat_sim`):
//! `shock` (Fig. 4, one crash per suspension), `sweep` (Fig. 5, sink rates 6.1-12.2 m/s and the
//! rates at which injury thresholds are first crossed), `vibration` (Fig. 3, transmissibility)
//! and `figures` (all three as PNG + CSV + JSON); `report DIR` prints the `shock` tables of
//! node-pair runs from the reports `seat_plant_node` wrote into DIR. Each prints a table by default or JSON with
//! `--format json` (schema in README.md); `--out DIR` also writes CSV files, the study's JSON and
//! its PNG figure. `config` / `--dump-config` prints the effective model configuration as TOML.
//!
//! Exit codes: 0 success, 2 bad command line or configuration (the message names the flag or
//! key and the allowed range), 1 a run or an output file failed.

mod cli;
mod compare;
mod monte_carlo;
mod output;
mod plant_reports;
mod plots;
mod progress;
mod report;
mod shares;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{CommandFactory, Parser};
use injury::Thresholds;
use seat_config::{check_pulse, limits, Config};

use cli::{check_range, Cli, Command, Format};

/// A failure and the exit code it maps to ([`Failure::exit_code`]).
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// Bad input: exit 2, like clap's own usage errors.
    #[error("{0}")]
    Usage(String),
    /// A run, a plot or a file write failed: exit 1.
    #[error("{0}")]
    Run(String),
}

impl Failure {
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Failure::Usage(_) => ExitCode::from(2),
            Failure::Run(_) => ExitCode::from(1),
        }
    }
}

fn run_err<E: std::fmt::Display>(what: &str) -> impl FnOnce(E) -> Failure + '_ {
    move |e| Failure::Run(format!("{what}: {e}"))
}

/// Where a subcommand's results go: stdout in `format`, and files into `dir` (`--out`, created
/// before the subcommand runs) when given.
#[derive(Debug, Clone, Copy)]
struct Out<'a> {
    format: Format,
    dir: Option<&'a Path>,
    /// Where the output goes instead of stdout ([`run_captured`]).
    capture: Option<&'a std::cell::RefCell<Captured>>,
}

impl Out<'_> {
    /// Prints the table (built only when asked for) or the JSON of `value`.
    fn emit<T: serde::Serialize>(&self, table: impl FnOnce() -> String, value: &T) {
        match (self.format, self.capture) {
            (Format::Json, Some(c)) => c.borrow_mut().json = output::json::to_string(value),
            (Format::Table, _) => print!("{}", table()),
            (Format::Json, None) => print!("{}", output::json::to_string(value)),
        }
    }
}

/// The `seat-testbed` command: parses the process's arguments, runs, prints, exits.
pub fn cli_main() -> ExitCode {
    match run(Cli::parse(), None) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("seat-testbed: error: {e}");
            e.exit_code()
        }
    }
}

/// The CLI's declared command line (its subcommands, their flags and ranges), for the Python
/// module's keyword arguments.
pub fn cli_command() -> clap::Command {
    Cli::command()
}

/// `seat-testbed merge` on texts instead of files: the shares of `compare --shard I/N` or
/// `monte-carlo --shard I/N` (each labelled for the errors) joined into the unsharded study's
/// JSON text.
pub fn merge_shares(texts: &[(String, String)]) -> Result<String, Failure> {
    merged(texts).map(|(_, v)| output::json::to_string(&v))
}

/// The shares parsed, of one study, joined by that study's rule: (the study, the whole).
fn merged(texts: &[(String, String)]) -> Result<(String, serde_json::Value), Failure> {
    let mut values = Vec::new();
    for (label, text) in texts {
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| Failure::Usage(format!("merge {label}: not JSON: {e}")))?;
        values.push((label.clone(), v));
    }
    let study = values.first().and_then(|(_, v)| v["study"].as_str()).unwrap_or("").to_string();
    if let Some((label, _)) = values.iter().find(|(_, v)| v["study"] != study.as_str()) {
        return Err(Failure::Usage(format!("merge {label}: another study's output than the first share's ({study})")));
    }
    let whole = match study.as_str() {
        "compare" => compare::merge_shares(values)?,
        "monte_carlo" => monte_carlo::merge_shares(values)?,
        _ => return Err(Failure::Usage("merge: the shares are not `compare` or `monte-carlo --shard I/N` outputs".into())),
    };
    Ok((study, whole))
}

/// `merge FILE...`: the joined study on stdout (JSON), and into --out DIR as <study>.json.
fn merge(files: &[PathBuf], out: Out) -> Result<(), Failure> {
    let mut texts = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(f).map_err(|e| Failure::Usage(format!("merge {}: {e}", f.display())))?;
        texts.push((f.display().to_string(), text));
    }
    let (study, whole) = merged(&texts)?;
    let text = output::json::to_string(&whole);
    out.emit(|| text.clone(), &whole);
    match out.dir {
        Some(dir) => write_json(&whole, &dir.join(format!("{study}.json"))),
        None => Ok(()),
    }
}

/// What a study printed with `--format json`, captured instead of printed (the Python module's
/// results: the very output of the CLI), and the shock runs' histories when asked for.
#[derive(Debug, Default)]
pub struct Captured {
    pub json: String,
    pub want_histories: bool,
    /// Per shock run: its suspension, history and the five masses M1..M5 it ran with, kg.
    pub histories: Vec<(seat_sim::Suspension, seat_sim::History, [f64; 5])>,
}

/// Runs `seat-testbed ARGS...` (without the program name) as the CLI does, forced to
/// `--format json`, and returns what it would have printed. A usage error is
/// [`Failure::Usage`] with clap's or the range check's message (naming the flag).
pub fn run_captured(args: &[String], want_histories: bool) -> Result<Captured, Failure> {
    let cli = parse_study(args)?;
    let captured = std::cell::RefCell::new(Captured { want_histories, ..Default::default() });
    run(cli, Some(&captured))?;
    Ok(captured.into_inner())
}

/// [`parse_study`] without running anything: the flags' own range checks (a cluster checks its
/// tasks' command lines before sending them).
pub fn check_study(args: &[String]) -> Result<(), Failure> {
    parse_study(args).map(|_| ())
}

/// `seat-testbed ARGS... --format json` parsed as the CLI parses it, and refused unless it is a
/// study (what [`run_captured`] runs).
fn parse_study(args: &[String]) -> Result<Cli, Failure> {
    let argv = std::iter::once("seat-testbed".to_string()).chain(args.iter().cloned()).chain(["--format".into(), "json".into()]);
    let cli = Cli::try_parse_from(argv).map_err(|e| Failure::Usage(e.render().to_string()))?;
    // The studies print their result as JSON; the other subcommands write files or TOML.
    if !matches!(
        cli.command,
        Some(
            Command::Shock(_)
                | Command::Sweep(_)
                | Command::Vibration(_)
                | Command::Compare(_)
                | Command::Sensing(_)
                | Command::MonteCarlo(_)
        )
    ) || cli.dump_config
    {
        return Err(Failure::Usage(
            "only the studies run captured (shock, sweep, vibration, compare, sensing, monte-carlo); use the CLI for the others".into(),
        ));
    }
    Ok(cli)
}

/// Loads the configuration, handles `config` / `--dump-config`, creates `--out`, and hands the
/// subcommand to its function.
fn run(cli: Cli, capture: Option<&std::cell::RefCell<Captured>>) -> Result<(), Failure> {
    let cfg = match &cli.common.config {
        Some(path) => Config::from_toml_file(path).map_err(|e| Failure::Usage(format!("--config: {e}")))?,
        None => Config::default(),
    };
    if cli.dump_config || matches!(cli.command, Some(Command::Config)) {
        print!("{}", cfg.to_toml_string());
        return Ok(());
    }
    let Some(command) = cli.command else {
        let _ = Cli::command().print_help();
        return Err(Failure::Usage(
            "no subcommand given (shock, sweep, vibration, figures, report, sensing, drop-record, compare, merge, bag, config)".into(),
        ));
    };
    let out = Out { format: cli.common.format, dir: cli.common.out.as_deref(), capture };
    if let Some(dir) = out.dir {
        std::fs::create_dir_all(dir).map_err(|e| Failure::Run(format!("--out {}: {e}", dir.display())))?;
    }
    match command {
        Command::Shock(a) => shock(&cfg, &a, out),
        Command::Sweep(a) => sweep(&cfg, &a, out),
        Command::Vibration(a) => vibration(&cfg, &a, out),
        Command::Figures(a) => figures(&cfg, &a, out),
        Command::Report(a) => match &a.recording {
            Some(path) => report_recording(path, out),
            None => report_runs(&cfg, a.dir.as_deref().expect("clap requires DIR without --recording"), out),
        },
        Command::Sensing(a) => sensing(&cfg, &a, out),
        Command::DropRecord(a) => drop_record(&cfg, &a, out),
        Command::Compare(a) => compare::run(&cfg, &a, out),
        Command::MonteCarlo(a) => monte_carlo::run(&cfg, &a, out),
        Command::Merge(a) => merge(&a.files, out),
        Command::Bag(cli::BagCommand::Repair { dir }) => bag_repair(&dir, out),
        Command::Config => unreachable!("handled above"),
    }
}

/// `bag repair DIR`: the bag rebuilt; what it kept (JSON with `--format json`).
fn bag_repair(dir: &Path, out: Out) -> Result<(), Failure> {
    let r = seat_msgs::bag::repair(dir).map_err(|e| Failure::Run(e.to_string()))?;
    let s = &r.summary;
    let topics: Vec<_> =
        s.topics.iter().map(|t| serde_json::json!({"name": t.name, "type": t.type_name, "message_count": t.message_count})).collect();
    match out.format {
        Format::Json => {
            let j = serde_json::json!({"mcap": r.mcap, "message_count": s.message_count(), "topics": topics,
                "start_ns": s.start_ns, "end_ns": s.end_ns, "cut_off": r.cut_off});
            println!("{j}");
        }
        Format::Table => {
            println!("{}: {} messages kept, {} topics", r.mcap.display(), s.message_count(), s.topics.len());
            if let Some(why) = &r.cut_off {
                println!("read up to a damaged record ({why}); metadata.yaml written");
            }
        }
    }
    Ok(())
}

/// `shock`: one crash per suspension (Fig. 4), for the occupant and pulse preset if given.
fn shock(cfg: &Config, a: &cli::ShockArgs, out: Out) -> Result<(), Failure> {
    let mut cfg = cfg.clone();
    if let Some(o) = &a.occupant {
        let occ: seat_config::Occupant = o.parse().map_err(|e| Failure::Usage(format!("--occupant {e}")))?;
        cfg.model = occ.apply(&cfg.model);
    }
    if let Some(p) = &a.pulse {
        let preset: seat_config::PulsePreset = p.parse().map_err(|e| Failure::Usage(format!("--pulse {e}")))?;
        preset.apply(&mut cfg.scenario.crash);
    }
    let v0 = a.v0.unwrap_or(cfg.scenario.crash.sink_rate);
    let ts = a.ts.unwrap_or(cfg.scenario.crash.duration);
    check_crash(&cfg, v0, ts)?;
    let spec = report::ShockSpec { sink_rate: v0, shock_duration: ts, suspensions: a.suspension.list(), input: a.input.into() };
    let r = report::shock(&cfg, &spec, &Thresholds::default()).map_err(run_err("shock run"))?;
    out.emit(|| output::table::shock(&r), &r);
    if let Some(c) = out.capture.filter(|c| c.borrow().want_histories) {
        let m = &cfg.model;
        let masses = [m.seat.mass, m.pelvis.mass, m.upper_torso.mass, m.viscera.mass, m.head.mass];
        c.borrow_mut().histories = r.runs.iter().map(|run| (run.suspension, run.history.clone(), masses)).collect();
    }
    if let Some(dir) = out.dir {
        write_shock(&r, dir)?;
    }
    Ok(())
}

/// `sweep`: peak forces and HIC15 over sink rates, and the threshold crossings (Fig. 5).
fn sweep(cfg: &Config, a: &cli::SweepArgs, out: Out) -> Result<(), Failure> {
    check_range(a.from, a.to, Some(a.step), "m/s").map_err(Failure::Usage)?;
    let ts = a.ts.unwrap_or(cfg.scenario.crash.duration);
    check_crash(cfg, a.from, ts)?;
    let spec = report::SweepSpec { from: a.from, to: a.to, step: a.step, shock_duration: ts, suspensions: a.suspension.list() };
    let r = report::sweep(cfg, &spec, &Thresholds::default()).map_err(run_err("sweep run"))?;
    out.emit(|| output::table::sweep(&r, a.table_step), &r);
    if let Some(dir) = out.dir {
        write_sweep(&r, dir)?;
    }
    Ok(())
}

/// `vibration`: transmissibility per segment over log-spaced frequencies (Fig. 3).
fn vibration(cfg: &Config, a: &cli::VibrationArgs, out: Out) -> Result<(), Failure> {
    check_range(a.from, a.to, None, "Hz").map_err(Failure::Usage)?;
    let spec = report::VibrationSpec { from: a.from, to: a.to, points: a.points, suspensions: a.suspension.list() };
    let r = report::vibration(cfg, &spec).map_err(run_err("vibration run"))?;
    out.emit(|| output::table::vibration(&r), &r);
    if let Some(dir) = out.dir {
        write_vibration(&r, dir)?;
    }
    Ok(())
}

/// `figures`: the three studies over the paper's ranges, every file into `--out`, the list of
/// files on stdout.
fn figures(cfg: &Config, a: &cli::FiguresArgs, out: Out) -> Result<(), Failure> {
    let Some(dir) = out.dir else {
        return Err(Failure::Usage("figures needs --out DIR (where the PNG, CSV and JSON files go)".into()));
    };
    let v0 = a.v0.unwrap_or(cfg.scenario.crash.sink_rate);
    let ts = a.ts.unwrap_or(cfg.scenario.crash.duration);
    check_crash(cfg, v0, ts)?;
    let (th, all) = (Thresholds::default(), seat_sim::Suspension::ALL.to_vec());
    let shock_spec =
        report::ShockSpec { sink_rate: v0, shock_duration: ts, suspensions: all.clone(), input: report::ControllerInput::State };
    let sweep_spec = report::SweepSpec { from: 6.1, to: 12.2, step: a.step, shock_duration: ts, suspensions: all.clone() };
    let vibration_spec = report::VibrationSpec { from: 0.5, to: 20.0, points: a.points, suspensions: all };
    // The vibration study (on rayon's pool) beside the crash studies and their plots (this
    // thread; the plots are single-threaded): the same files, sooner.
    let (crash, vibration) = std::thread::scope(|sc| {
        let vibration = sc.spawn(|| -> Result<Vec<PathBuf>, Failure> {
            let vib = report::vibration(cfg, &vibration_spec).map_err(run_err("vibration run"))?;
            write_vibration(&vib, dir)
        });
        let crash = (|| -> Result<Vec<PathBuf>, Failure> {
            let shock = report::shock(cfg, &shock_spec, &th).map_err(run_err("shock run"))?;
            let mut files = write_shock(&shock, dir)?;
            let sweep = report::sweep(cfg, &sweep_spec, &th).map_err(run_err("sweep run"))?;
            files.extend(write_sweep(&sweep, dir)?);
            Ok(files)
        })();
        (crash, vibration.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
    });
    let mut files = crash?;
    files.extend(vibration?);
    match out.format {
        Format::Json => {
            let list: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
            print!("{}", output::json::to_string(&serde_json::json!({ "study": "figures", "files": list })));
        }
        Format::Table => {
            println!("Wrote {} files into {}:", files.len(), dir.display());
            for f in &files {
                println!("  {}", f.display());
            }
        }
    }
    Ok(())
}

/// `report --recording CSV`: the J211-filtered certification measures of one recording.
fn report_recording(path: &Path, out: Out) -> Result<(), Failure> {
    let usage = |e: &dyn std::fmt::Display| Failure::Usage(format!("--recording {}: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| usage(&e))?;
    let h = seat_sim::history_from_channels_csv(file).map_err(|e| usage(&e))?;
    let c = seat_sim::certification(&h).map_err(|e| usage(&e))?;
    out.emit(|| certification_table(&c), &c);
    if let Some(dir) = out.dir {
        write_json(&c, &dir.join("certification.json"))?;
    }
    Ok(())
}

/// `report DIR`: the shock tables of the node pair's runs from the plant's reports in `dir`;
/// with `--out`, their JSON and Fig. 4 from the recorded histories.
fn report_runs(cfg: &Config, dir: &Path, out: Out) -> Result<(), Failure> {
    let histories = if out.dir.is_some() { plant_reports::Histories::Read } else { plant_reports::Histories::Skip };
    let pr = plant_reports::read(cfg, dir, &Thresholds::default(), histories).map_err(Failure::Usage)?;
    out.emit(|| output::table::shock(&pr.shock) + &plant_reports::runs_table(&pr.runs), &pr.shock);
    if let Some(dir) = out.dir {
        write_json(&pr.shock, &dir.join("shock.json"))?;
        if !pr.shock.runs.is_empty() {
            plots::fig4(&pr.shock, &dir.join("fig4_shock_response.png")).map_err(run_err("plotting Fig. 4"))?;
        }
    }
    Ok(())
}

/// `sensing`: the semi-active seat through the drop tower's instruments and the estimator, at
/// each control period and for each instrument variant; with `--out`, its JSON and figure.
fn sensing(cfg: &Config, a: &cli::SensingArgs, out: Out) -> Result<(), Failure> {
    let v0 = a.v0.unwrap_or(cfg.scenario.crash.sink_rate);
    check_crash(cfg, v0, cfg.scenario.crash.duration)?;
    for &p in &a.control_periods {
        seat_config::limits::CONTROL_PERIOD.check("--control-periods", p).map_err(|e| Failure::Usage(e.to_string()))?;
    }
    let mut variants = seat_studies::sensed::sensing_variants();
    if a.default_only {
        variants.truncate(1);
    }
    let rows = seat_studies::sensed::sensing_study(cfg, v0, &a.control_periods, &variants).map_err(run_err("sensing run"))?;
    out.emit(|| output::table::sensing(&rows), &rows);
    if let Some(dir) = out.dir {
        write_json(&rows, &dir.join("sensing.json"))?;
        sensing_figure(cfg, v0, &a.control_periods, &rows, &dir.join("sensing.png"))?;
    }
    Ok(())
}

/// The sensing figure, drawn against its references: the passive MR seat and the loop that
/// reads the state, at each control period.
fn sensing_figure(cfg: &Config, v0: f64, periods: &[f64], rows: &[seat_studies::sensed::SensingRow], png: &Path) -> Result<(), Failure> {
    let measure = |m: &seat_sim::RunMeasures| [m.forces_kn.pelvis, m.peaks.seat.decel_g];
    let ts = cfg.scenario.crash.duration;
    let passive = seat_studies::offline_run(cfg, seat_sim::RunSpec::crash(cfg, seat_sim::Suspension::PassiveMr, v0, ts))
        .map_err(run_err("passive MR run"))?;
    let mut ideal = Vec::new();
    for &p in periods {
        let mut c = cfg.clone();
        c.numerics.control_period = p;
        let r = seat_studies::offline_run(&c, seat_sim::RunSpec::crash(&c, seat_sim::Suspension::SemiActive, v0, ts))
            .map_err(run_err("semi-active run"))?;
        ideal.push((p, measure(&r.measures)));
    }
    plots::sensing(rows, &ideal, measure(&passive.measures), png).map_err(|e| Failure::Run(format!("{}: {e}", png.display())))
}

/// `drop-record`: a simulated drop of one seat as the DAQ's raw channels (drop.csv) and its
/// light-gate velocity (drop.json) in `--out`.
fn drop_record(cfg: &Config, a: &cli::DropRecordArgs, out: Out) -> Result<(), Failure> {
    let Some(dir) = out.dir else {
        return Err(Failure::Usage("drop-record needs --out DIR (where drop.csv and drop.json go)".into()));
    };
    let v0 = a.v0.unwrap_or(cfg.scenario.crash.sink_rate);
    check_crash(cfg, v0, cfg.scenario.crash.duration)?;
    let suspension = a.suspension.list();
    let [suspension] = suspension[..] else {
        return Err(Failure::Usage("drop-record records one seat: --suspension hydraulic | passive-mr | semi-active".into()));
    };
    let spec = seat_sim::RunSpec::crash(cfg, suspension, v0, cfg.scenario.crash.duration);
    let rec = seat_studies::sensed::record_drop(cfg, spec, &cfg.sensors).map_err(run_err("drop record"))?;
    let csv_path = dir.join("drop.csv");
    write_csv_rows(&rec.frames, &csv_path)?;
    let meta = serde_json::json!({
        "impact_velocity_m_s": rec.impact_velocity,
        "sink_rate_m_s": v0,
        "suspension": suspension.name(),
        "source": "simulated by `seat-testbed drop-record` through the [sensors] DAQ models, not a measured drop",
        "columns": {"time_s": "s, 0 at impact", "floor_g": "floor accelerometer, specific force z up, g", "seat_g": "seat-pan accelerometer, specific force z up, g", "stroke_mm": "stroke z1 - z0, compression positive, mm"},
    });
    write_json(&meta, &dir.join("drop.json"))?;
    eprintln!(
        "drop-record: {} frames -> {}, light gate {:.3} m/s -> {}",
        rec.frames.len(),
        csv_path.display(),
        rec.impact_velocity,
        dir.join("drop.json").display()
    );
    Ok(())
}

/// Re-checks v0 and t_s when they come from the config file (clap checked the flags), and that
/// the pulse fits in the simulated run (else the measures would see half a pulse).
fn check_crash(cfg: &Config, v0: f64, ts: f64) -> Result<(), Failure> {
    let usage = |e: seat_config::ConfigError| Failure::Usage(e.to_string());
    limits::SINK_RATE.check("--v0 (or crash.sink_rate)", v0).map_err(usage)?;
    limits::PULSE_DURATION.check("--ts (or crash.duration)", ts).map_err(usage)?;
    check_pulse(("--ts (or crash.duration)", ts), ("crash.run_duration", cfg.scenario.crash.run_duration)).map_err(usage)
}

/// The certification measures of a recording, with the channel class each was filtered at.
fn certification_table(c: &seat_sim::Certification) -> String {
    let f = |x: f64, d: usize| if x.is_nan() { "not recorded".to_string() } else { format!("{x:.d$}") };
    let classes: Vec<String> = c.classes.iter().map(|(ch, cfc)| format!("{ch} CFC {cfc}")).collect();
    format!(
        "Certification measures (SAE J211 filtered; {:.0} Hz; {})\nlumbar load (kN, limit 6.67)  {}\nDRI (seat pan, 18 = 5% risk)  {}\nHIC15                         {}\nseat / pelvis / head peak (g)  {} / {} / {}\n",
        c.sample_rate_hz,
        classes.join(", "),
        f(c.lumbar_load_kn, 3),
        f(c.dri, 2),
        f(c.hic15, 1),
        f(c.seat_peak_g, 1),
        f(c.pelvis_peak_g, 1),
        f(c.head_peak_g, 1)
    )
}

fn write_json<T: serde::Serialize>(value: &T, path: &Path) -> Result<(), Failure> {
    std::fs::write(path, output::json::to_string(value)).map_err(|e| Failure::Run(format!("{}: {e}", path.display())))
}

/// One CSV file of serde rows (the header is the row type's field names).
fn write_csv_rows<T: serde::Serialize>(rows: &[T], path: &Path) -> Result<(), Failure> {
    let fail = |e: csv::Error| Failure::Run(format!("{}: {e}", path.display()));
    let mut w = csv::Writer::from_path(path).map_err(fail)?;
    for row in rows {
        w.serialize(row).map_err(fail)?;
    }
    w.flush().map_err(|e| Failure::Run(format!("{}: {e}", path.display())))
}

fn write_shock(r: &report::ShockReport, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let mut files = output::csv::shock(r, dir).map_err(run_err("writing shock CSV"))?;
    let json = dir.join("shock.json");
    write_json(r, &json)?;
    let png = dir.join("fig4_shock_response.png");
    plots::fig4(r, &png).map_err(run_err("plotting Fig. 4"))?;
    files.extend([json, png]);
    Ok(files)
}

fn write_sweep(r: &report::SweepReport, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let csv = dir.join("sweep.csv");
    output::csv::sweep(r, &csv).map_err(run_err("writing sweep CSV"))?;
    let json = dir.join("sweep.json");
    write_json(r, &json)?;
    let png = dir.join("fig5_sink_rate.png");
    plots::fig5(r, &png).map_err(run_err("plotting Fig. 5"))?;
    Ok(vec![csv, json, png])
}

fn write_vibration(r: &report::VibrationReport, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let csv = dir.join("vibration.csv");
    output::csv::vibration(r, &csv).map_err(run_err("writing vibration CSV"))?;
    let json = dir.join("vibration.json");
    write_json(r, &json)?;
    let png = dir.join("fig3_transmissibility.png");
    plots::fig3(r, &png).map_err(run_err("plotting Fig. 3"))?;
    Ok(vec![csv, json, png])
}
