//! Command-line surface (clap derive). Every numeric flag is range-checked by its value parser,
//! so a bad value is refused by clap with the flag's name and the allowed range (exit code 2);
//! checks that involve two flags (`--from` <= `--to`) live in [`check_range`].

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use seat_config::{limits, Limit};
use seat_sim::Suspension;

#[derive(Debug, Parser)]
#[command(
    name = "seat-testbed",
    version,
    about = "Crash and vibration studies of an MR-damped helicopter crew seat (Choi & Wereley 2005)",
    after_help = "Units: SI in JSON/CSV except the documented forces_kN and decel_g fields; tables and plots show ms, kN and g."
)]
pub struct Cli {
    #[command(flatten)]
    pub common: Common,
    /// Print the effective model configuration (defaults + --config) as TOML and exit.
    #[arg(long, global = true)]
    pub dump_config: bool,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Flags every study accepts, before or after the subcommand.
#[derive(Debug, Args)]
pub struct Common {
    /// TOML file overriding any subset of the model parameters (unknown keys are refused).
    #[arg(long, global = true, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Output on stdout: a readable table, or JSON for machines.
    #[arg(long, global = true, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Also write CSV, JSON and the study's PNG figure into this directory (created if missing).
    #[arg(long, global = true, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Table,
    Json,
}

/// Which suspensions to run; names are `Suspension::name()`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SuspensionArg {
    Hydraulic,
    PassiveMr,
    SemiActive,
    All,
}

impl SuspensionArg {
    pub fn list(self) -> Vec<Suspension> {
        match self {
            SuspensionArg::Hydraulic => vec![Suspension::Hydraulic],
            SuspensionArg::PassiveMr => vec![Suspension::PassiveMr],
            SuspensionArg::SemiActive => vec![Suspension::SemiActive],
            SuspensionArg::All => Suspension::ALL.to_vec(),
        }
    }
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Fig. 4: one crash per suspension (injury table, peak decelerations, stroke, HIC15).
    Shock(ShockArgs),
    /// Fig. 5: peak forces and HIC15 over a range of sink rates, and where thresholds are crossed.
    Sweep(SweepArgs),
    /// Fig. 3: steady-state transmissibility per segment over a range of frequencies.
    Vibration(VibrationArgs),
    /// All three studies as the paper's Figs. 3, 4 and 5 (PNG, CSV and JSON into --out DIR).
    Figures(FiguresArgs),
    /// The shock tables of node-pair runs: reads DIR/<suspension>_report.json written by
    /// seat_plant_node (output_dir) and prints the same tables as `shock`; --out DIR2 also
    /// writes shock.json and Fig. 4 from the recorded DIR/<suspension>.csv.
    Report(ReportArgs),
    /// The loop through a drop tower's instruments and the state estimator ([sensors] of the
    /// config) against the ideal loop: every injury measure, the estimate's error, and where
    /// worse instruments stop the semi-active seat beating the passive MR one.
    Sensing(SensingArgs),
    /// A simulated drop test as raw DAQ channels (CSV: time_s, floor_g, seat_g, stroke_mm, the
    /// pre-trigger record first; specific force z up in g) and its light-gate velocity (JSON
    /// beside it): the sample input of the rig bridge's replay. Needs --out DIR.
    DropRecord(DropRecordArgs),
    /// Beyond the paper: every yield-force law × occupant × certification pulse × sink rate
    /// (lumbar load, seat deceleration, DRI, HIC15, stroke; margins to the rotorcraft limits),
    /// the mass-aware laws told the right and the wrong occupant, and with --bound the best any
    /// yield-force history of the same damper achieves (the gap of every law to it).
    Compare(CompareArgs),
    /// The three seats over spreads of the occupant's mass, the pulse's duration and sink rate,
    /// and the damper's F_max and τ (log-normal, seeded: any share gives the same runs): the
    /// lumbar load's and the seat deceleration's distribution per seat
    MonteCarlo(MonteCarloArgs),
    /// Join the JSON outputs of `compare --shard I/N` or `monte-carlo --shard I/N` (one per
    /// share, any order, each once) into the output of the unsharded run; prints JSON (and
    /// writes <study>.json into --out DIR)
    Merge(MergeArgs),
    /// Recorded bags: `bag repair DIR` rebuilds a bag its writer did not finish (a killed
    /// plant): the MCAP up to its first damaged record, with a summary, and metadata.yaml.
    #[command(subcommand)]
    Bag(BagCommand),
    /// Print the effective model configuration as TOML (same as --dump-config).
    Config,
}

#[derive(Debug, Subcommand)]
pub enum BagCommand {
    /// Rebuild DIR (a rosbag2 directory, e.g. OUTPUT_DIR/semi-active) so every reader opens it,
    /// as `ros2 bag reindex` does for its metadata.
    Repair {
        /// The bag directory (holding the MCAP)
        #[arg(value_name = "DIR")]
        dir: PathBuf,
    },
}

#[derive(Debug, Args)]
pub struct MonteCarloArgs {
    /// Number of runs (each runs every --suspension), in [1, 1000000]
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub runs: u64,
    /// Seed of the draws (run k's generator is seeded from the seed and k)
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Spread of the occupant's whole-body mass around 78.2 kg (coefficient of variation), in [0, 0.3]
    #[arg(long, value_name = "CV", default_value_t = 0.1, value_parser = parse_cv)]
    pub mass_cv: f64,
    /// Spread of the pulse duration around crash.duration, in [0, 0.3]
    #[arg(long, value_name = "CV", default_value_t = 0.1, value_parser = parse_cv)]
    pub duration_cv: f64,
    /// Spread of the sink rate (the pulse's amplitude, Δv) around crash.sink_rate, in [0, 0.3]
    #[arg(long, value_name = "CV", default_value_t = 0.1, value_parser = parse_cv)]
    pub sink_rate_cv: f64,
    /// Spread of the damper's F_max (and the passive MR seat's F0 with it), in [0, 0.3]
    #[arg(long, value_name = "CV", default_value_t = 0.05, value_parser = parse_cv)]
    pub max_yield_force_cv: f64,
    /// Spread of the lag τ (Eq. 32), in [0, 0.3]
    #[arg(long, value_name = "CV", default_value_t = 0.1, value_parser = parse_cv)]
    pub tau_cv: f64,
    #[arg(long, value_enum, default_value_t = SuspensionArg::All)]
    pub suspension: SuspensionArg,
    /// Run only share I of N of the runs (0 <= I < N <= 10000); `seat-testbed merge` joins them
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<seat_studies::compare::Share>,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shares' JSON files (`compare --shard I/N --format json` each)
    #[arg(value_name = "FILE", required = true)]
    pub files: Vec<PathBuf>,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Laws (comma-separated): hydraulic, off, constant, rclf, skyhook, groundhook, soft_landing
    #[arg(long, value_delimiter = ',', default_values_t = seat_studies::compare::LAWS.map(String::from))]
    pub laws: Vec<String>,
    /// Occupants: hybrid3-5f, hybrid3-50m, hybrid3-95m or whole-body masses such as 85kg
    #[arg(long, value_delimiter = ',', default_values_t = ["hybrid3-5f", "hybrid3-50m", "hybrid3-95m"].map(String::from))]
    pub occupants: Vec<String>,
    /// Pulses: paper (half-sine 6.71 m/s, 30 ms), 14cfr27.562 (triangle 30 ft/s, 30 g), mil-s-58095a (triangle 50 ft/s, 48 g)
    #[arg(long, value_delimiter = ',', default_values_t = ["paper", "14cfr27.562", "mil-s-58095a"].map(String::from))]
    pub pulses: Vec<String>,
    /// Sink rates as fractions of each pulse's own sink rate, in (0, 2]
    #[arg(long, value_delimiter = ',', value_parser = parse_fraction,
          default_values_t = (0..10).map(|k| 0.55 + 0.05 * k as f64).collect::<Vec<_>>())]
    pub fractions: Vec<f64>,
    /// Also optimise the yield-force history (the bound) for every pulse and occupant at the
    /// pulse's own sink rate (about 1-3 s per case)
    #[arg(long)]
    pub bound: bool,
    /// Run only share I of N of the grid (0 <= I < N <= 10000; a job array's task): contiguous
    /// runs of the cases and of the bounds, the told-mass study in share 0. `seat-testbed merge`
    /// joins the N outputs into the unsharded one
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<seat_studies::compare::Share>,
    /// What the bound minimises
    #[arg(long, value_enum, default_value_t = ObjectiveArg::LumbarLoad)]
    pub objective: ObjectiveArg,
    /// Piecewise-constant segments of the bound's yield-force history, in [2, 400]
    #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u32).range(2..=400))]
    pub segments: u32,
    /// How long the bound's history is optimised for (the last segment is held after), s, in (0, 1]
    #[arg(long, default_value_t = 0.15, value_parser = parse_horizon)]
    pub horizon: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    LumbarLoad,
    SeatDeceleration,
}

fn parse_fraction(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    if v > 0.0 && v <= 2.0 {
        Ok(v)
    } else {
        Err(format!("{v}: allowed (0, 2] (a fraction of the pulse's sink rate)"))
    }
}

fn parse_horizon(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    if v > 0.0 && v <= 1.0 {
        Ok(v)
    } else {
        Err(format!("{v}: allowed (0, 1] s"))
    }
}

#[derive(Debug, Args)]
pub struct SensingArgs {
    /// Sink rate v0, m/s, in (0, 100] [default: crash.sink_rate of the config]
    #[arg(long, value_name = "M_S", value_parser = parse_sink_rate)]
    pub v0: Option<f64>,
    /// Control periods to compare at, s (comma-separated)
    #[arg(long, value_name = "S", value_delimiter = ',', default_values_t = vec![1e-3, 1e-4])]
    pub control_periods: Vec<f64>,
    /// Only the default instruments (no degradation variants)
    #[arg(long)]
    pub default_only: bool,
}

#[derive(Debug, Args)]
pub struct DropRecordArgs {
    /// Sink rate v0, m/s, in (0, 100] [default: crash.sink_rate of the config]
    #[arg(long, value_name = "M_S", value_parser = parse_sink_rate)]
    pub v0: Option<f64>,
    /// The seat that was dropped
    #[arg(long, value_enum, default_value_t = SuspensionArg::PassiveMr)]
    pub suspension: SuspensionArg,
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Directory holding the plant's <suspension>_report.json (and <suspension>.csv) files
    #[arg(value_name = "DIR", required_unless_present = "recording")]
    pub dir: Option<PathBuf>,
    /// Instead: the certification measures (SAE J211-filtered lumbar load, DRI, HIC15, peaks) of
    /// one recording, a CSV with `time_s` and any of the history's channels (seat-testbed's or
    /// seat_plant_node's CSV, or a rig's: z down, SI)
    #[arg(long, value_name = "CSV", conflicts_with = "dir")]
    pub recording: Option<PathBuf>,
}

#[derive(Debug, Args)]
// Lets `--ts -0.01` reach the range check (and its message) instead of reading as a flag.
#[command(allow_negative_numbers = true)]
pub struct ShockArgs {
    /// Initial sink rate v0, m/s, in (0, 100] [default: crash.sink_rate of the config, 6.71]
    #[arg(long, value_name = "M_S", value_parser = parse_sink_rate)]
    pub v0: Option<f64>,
    /// Half-sine pulse duration t_s, s, in (0, 1] and shorter than crash.run_duration [default: crash.duration of the config, 0.030]
    #[arg(long, value_name = "S", value_parser = parse_duration)]
    pub ts: Option<f64>,
    #[arg(long, value_enum, default_value_t = SuspensionArg::All)]
    pub suspension: SuspensionArg,
    /// What the semi-active seat's controller reads: the state itself, or the estimate from the
    /// rig's instruments ([sensors] of the config), as mr_controller_node's `input` parameter
    #[arg(long, value_enum, default_value_t = InputArg::State)]
    pub input: InputArg,
    /// The occupant: hybrid3-5f, hybrid3-50m (the paper's), hybrid3-95m, or a whole-body mass
    /// such as 85kg (the segments scaled from the 50th male; every law told that occupant)
    #[arg(long, value_name = "OCCUPANT")]
    pub occupant: Option<String>,
    /// A named pulse (shape, sink rate and duration; --v0/--ts still override): paper,
    /// 14cfr27.562, mil-s-58095a
    #[arg(long, value_name = "PRESET")]
    pub pulse: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InputArg {
    State,
    Sensors,
}

impl From<InputArg> for crate::report::ControllerInput {
    fn from(a: InputArg) -> Self {
        match a {
            InputArg::State => crate::report::ControllerInput::State,
            InputArg::Sensors => crate::report::ControllerInput::Sensors,
        }
    }
}

#[derive(Debug, Args)]
// Lets `--ts -0.01` reach the range check (and its message) instead of reading as a flag.
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// First sink rate, m/s, in (0, 100]
    #[arg(long, value_name = "M_S", default_value_t = 6.1, value_parser = parse_sink_rate)]
    pub from: f64,
    /// Last sink rate, m/s, in (0, 100], >= --from
    #[arg(long, value_name = "M_S", default_value_t = 12.2, value_parser = parse_sink_rate)]
    pub to: f64,
    /// Sink-rate step, m/s, > 0
    #[arg(long, value_name = "M_S", default_value_t = 0.1, value_parser = parse_step)]
    pub step: f64,
    /// Half-sine pulse duration t_s, s, > 0 [default: crash.duration of the config]
    #[arg(long, value_name = "S", value_parser = parse_duration)]
    pub ts: Option<f64>,
    #[arg(long, value_enum, default_value_t = SuspensionArg::All)]
    pub suspension: SuspensionArg,
    /// Table mode only: print a row every this many m/s (JSON and CSV always hold every rate)
    #[arg(long, value_name = "M_S", default_value_t = 0.5, value_parser = parse_step)]
    pub table_step: f64,
}

#[derive(Debug, Args)]
// Lets `--ts -0.01` reach the range check (and its message) instead of reading as a flag.
#[command(allow_negative_numbers = true)]
pub struct VibrationArgs {
    /// Lowest frequency, Hz, in (0, 100]
    #[arg(long, value_name = "HZ", default_value_t = 0.5, value_parser = parse_frequency)]
    pub from: f64,
    /// Highest frequency, Hz, in (0, 100], >= --from
    #[arg(long, value_name = "HZ", default_value_t = 20.0, value_parser = parse_frequency)]
    pub to: f64,
    /// Number of frequencies, log-spaced, >= 2
    #[arg(long, value_name = "N", default_value_t = 40, value_parser = parse_points)]
    pub points: usize,
    #[arg(long, value_enum, default_value_t = SuspensionArg::All)]
    pub suspension: SuspensionArg,
}

#[derive(Debug, Args)]
// Lets `--ts -0.01` reach the range check (and its message) instead of reading as a flag.
#[command(allow_negative_numbers = true)]
pub struct FiguresArgs {
    /// Sink rate of Fig. 4, m/s, in (0, 100] [default: crash.sink_rate of the config]
    #[arg(long, value_name = "M_S", value_parser = parse_sink_rate)]
    pub v0: Option<f64>,
    /// Half-sine pulse duration t_s of Figs. 4 and 5, s, > 0 [default: crash.duration]
    #[arg(long, value_name = "S", value_parser = parse_duration)]
    pub ts: Option<f64>,
    /// Sink-rate step of Fig. 5 (6.1..12.2 m/s), m/s, > 0
    #[arg(long, value_name = "M_S", default_value_t = 0.1, value_parser = parse_step)]
    pub step: f64,
    /// Number of frequencies of Fig. 3 (0.5..20 Hz), >= 2
    #[arg(long, value_name = "N", default_value_t = 40, value_parser = parse_points)]
    pub points: usize,
}

/// `I/N`: share I (from 0) of N.
fn parse_shard(s: &str) -> Result<seat_studies::compare::Share, String> {
    let bad = || format!("`{s}` is not a share I/N (whole numbers, 0 <= I < N <= 10000)");
    let (i, n) = s.trim().split_once('/').ok_or_else(bad)?;
    let (index, count): (usize, usize) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if index < count && count <= 10_000 {
        Ok(seat_studies::compare::Share { index, count })
    } else {
        Err(bad())
    }
}

/// A spread (coefficient of variation) within [0, MAX_CV].
fn parse_cv(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    let max = seat_studies::monte_carlo::MAX_CV;
    if v.is_finite() && (0.0..=max).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} is out of range: allowed [0, {max}]"))
    }
}

fn parse_f64(s: &str) -> Result<f64, String> {
    s.trim().parse::<f64>().map_err(|_| format!("`{s}` is not a number"))
}

/// A value checked against its one range in `seat_config::limits` (clap names the flag).
fn parse_limited(s: &str, limit: &Limit) -> Result<f64, String> {
    let v = parse_f64(s)?;
    if limit.contains(v) {
        Ok(v)
    } else {
        Err(format!("{v} {} is out of range: allowed {} ({})", limit.unit, limit.allowed(), limit.key))
    }
}

fn parse_sink_rate(s: &str) -> Result<f64, String> {
    parse_limited(s, &limits::SINK_RATE)
}

fn parse_duration(s: &str) -> Result<f64, String> {
    parse_limited(s, &limits::PULSE_DURATION)
}

fn parse_step(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} is out of range: allowed finite, > 0"))
    }
}

fn parse_frequency(s: &str) -> Result<f64, String> {
    parse_limited(s, &limits::VIBRATION_FREQUENCY)
}

fn parse_points(s: &str) -> Result<usize, String> {
    let n: usize = s.trim().parse().map_err(|_| format!("`{s}` is not a whole number"))?;
    if (2..=10_000).contains(&n) {
        Ok(n)
    } else {
        Err(format!("{n} is out of range: allowed 2..=10000"))
    }
}

/// `--from` <= `--to`, and not so many points that a typo runs for hours.
pub fn check_range(from: f64, to: f64, step: Option<f64>, unit: &str) -> Result<(), String> {
    if from > to {
        return Err(format!("--from {from} {unit} must be <= --to {to} {unit}"));
    }
    if let Some(step) = step {
        let n = (to - from) / step;
        if n > 10_000.0 {
            return Err(format!("--step {step} {unit} gives {n:.0} runs from --from {from} to --to {to}: allowed at most 10000"));
        }
    }
    Ok(())
}
