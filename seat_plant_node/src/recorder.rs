//! A run's recordings in `output_dir`: the rosbag2 directory (its MCAP of every message sent and
//! received, its metadata.yaml at the end), the CSV history streamed row by row, and every write
//! that failed, named by path. Flushed at least every [`FLUSH_INTERVAL`], so a killed plant loses
//! at most that much.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use seat_loop::Level;
use seat_msgs::McapRecorder;

use crate::notices::Notices;

/// Recordings are flushed at least this often (each flush closes the MCAP's chunk): a killed
/// plant loses at most this much wall time of recording.
pub const FLUSH_INTERVAL: Duration = Duration::from_millis(50);

/// The history CSV of a run, written row by row as the steps are integrated.
struct CsvStream {
    path: PathBuf,
    writer: csv::Writer<std::io::BufWriter<std::fs::File>>,
    rows: usize,
    /// Sim time between two rows, s (0: every row); the next row due is the first at or after
    /// `next · period`.
    period: f64,
    next: u64,
}

impl CsvStream {
    /// `period`: sim time between two rows, s (0: every physics step).
    fn create(path: PathBuf, period: f64) -> Result<Self, String> {
        let file = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(CsvStream { path, writer: csv::Writer::from_writer(std::io::BufWriter::new(file)), rows: 0, period, next: 0 })
    }

    /// Whether the row at sim time `t` is on the decimated grid (always when not decimating).
    fn due(&mut self, t: f64) -> bool {
        if self.period <= 0.0 {
            return true;
        }
        // A millionth of a period of slack: step times are k·dt, not exact multiples.
        if t + 1e-6 * self.period < self.next as f64 * self.period {
            return false;
        }
        self.next = ((t / self.period) + 1e-6).floor() as u64 + 1;
        true
    }

    /// Writes the history's rows not yet written and a streamed run's newest rows, and flushes
    /// them to the file when `flush`.
    fn write_new(&mut self, h: &seat_sim::History, streamed: &[seat_sim::HistoryRow], flush: bool) -> Result<(), csv::Error> {
        while self.rows < h.len() {
            let row = h.row(self.rows);
            if self.due(row.time_s) {
                self.writer.serialize(row)?;
            }
            self.rows += 1;
        }
        for r in streamed {
            if self.due(r.time_s) {
                self.writer.serialize(r)?;
            }
        }
        if flush {
            self.writer.flush()?;
        }
        Ok(())
    }
}

/// The MCAP inside the run's rosbag2 directory.
struct Bag {
    mcap: McapRecorder,
    path: PathBuf,
    dir: PathBuf,
    file: String,
}

/// One run's recordings (none when `output_dir` is empty).
#[derive(Default)]
pub struct Recorder {
    bag: Option<Bag>,
    csv: Option<CsvStream>,
    errors: Vec<String>,
    last_flush: Option<Instant>,
    notices: Notices,
}

/// Where one run writes, named by the suspension.
pub struct OutputPaths {
    pub dir: PathBuf,
    pub name: &'static str,
}

impl OutputPaths {
    pub fn report(&self) -> PathBuf {
        self.dir.join(format!("{}_report.json", self.name))
    }
}

impl Recorder {
    /// Opens the run's recordings: the placeholder report first (from here on, whatever is left
    /// in the directory says it is incomplete), the rosbag2 directory `<name>/` with its MCAP
    /// (`<name>.mcap` links to it for the scripts that open it there), the CSV.
    pub fn open(out: &OutputPaths, started: &seat_loop::RunStarted, record_period: f64) -> Result<Recorder, String> {
        let (dir, name) = (&out.dir, out.name);
        std::fs::create_dir_all(dir).map_err(|e| format!("output_dir {}: {e}", dir.display()))?;
        let report = out.report();
        let text = serde_json::to_string_pretty(started).expect("serialises");
        std::fs::write(&report, text).map_err(|e| format!("{}: {e}", report.display()))?;
        let mut rec = Recorder { bag: Some(Bag::create(dir, name)?), last_flush: Some(Instant::now()), ..Recorder::default() };
        let csv = CsvStream::create(dir.join(format!("{name}.csv")), record_period);
        match csv {
            Ok(c) => rec.csv = Some(c),
            Err(e) => {
                rec.finish();
                return Err(e);
            }
        }
        Ok(rec)
    }

    /// Where the recorder's failures go while a run is attached.
    pub fn tell(&mut self, notices: Notices) {
        self.notices = notices;
    }

    /// Records a message at sim time `t` (s); a failed write stops the MCAP and says so.
    pub fn record<T: seat_msgs::RosMsg>(&mut self, topic: &str, msg: &T, t: f64) {
        let Some(bag) = self.bag.as_mut() else { return };
        if let Err(e) = bag.mcap.record(topic, msg, sim_time::to_nanos(t.max(0.0)) as u64) {
            self.mcap_failed(e);
        }
    }

    fn mcap_failed(&mut self, e: impl std::fmt::Display) {
        if let Some(bag) = self.bag.take() {
            self.failed(format!("{}: {e} (MCAP recording stopped)", bag.path.display()));
        }
    }

    /// A failed output write: kept for the report and told at once.
    fn failed(&mut self, what: String) {
        tracing::error!("{what}");
        self.notices.send(Level::Error, format!("output: {what}"));
        self.errors.push(what);
    }

    /// Streams the history's new rows to the CSV; flushes both recordings every
    /// [`FLUSH_INTERVAL`]. (A streamed run's rows are handed out once, after their period.)
    pub fn after_period(&mut self, sim: &seat_sim::Simulation) {
        let flush = self.last_flush.is_none_or(|t| t.elapsed() >= FLUSH_INTERVAL);
        self.stream_csv(sim.history(), sim.streamed_rows(), false);
        if flush {
            self.flush(sim.history());
        }
    }

    fn stream_csv(&mut self, h: &seat_sim::History, streamed: &[seat_sim::HistoryRow], flush: bool) {
        if let Some(Err(e)) = self.csv.as_mut().map(|c| c.write_new(h, streamed, flush)) {
            let path = self.csv.take().map(|c| c.path.display().to_string()).unwrap_or_default();
            self.failed(format!("{path}: {e} (CSV recording stopped)"));
        }
    }

    /// Writes what the CSV has not got yet and flushes both recordings (also at the end of a run).
    pub fn flush(&mut self, h: &seat_sim::History) {
        self.stream_csv(h, &[], true);
        if let Some(Err(e)) = self.bag.as_mut().map(|b| b.mcap.flush()) {
            self.mcap_failed(e);
        }
        self.last_flush = Some(Instant::now());
    }

    /// Closes the CSV and finishes the MCAP (summary and footer), then the bag's metadata.yaml
    /// (the directory opens as a rosbag2 bag once it is there); each attempted whatever happened
    /// to the others. Returns every output failure of the run.
    pub fn finish(&mut self) -> Vec<String> {
        self.csv = None;
        if let Some(bag) = self.bag.take() {
            let summary = bag.mcap.summary();
            if let Err(e) = bag.mcap.finish() {
                self.failed(format!("{}: {e}", bag.path.display()));
            }
            let path = bag.dir.join("metadata.yaml");
            if let Err(e) = std::fs::write(&path, summary.metadata_yaml(&bag.file)) {
                self.failed(format!("{}: {e}", path.display()));
            }
        }
        std::mem::take(&mut self.errors)
    }
}

impl Bag {
    /// A rosbag2 directory per run (`ros2 bag info DIR/<name>`), its old metadata.yaml removed
    /// until the run ends, and `DIR/<name>.mcap` linking to its MCAP.
    fn create(dir: &Path, name: &str) -> Result<Bag, String> {
        let bag = dir.join(name);
        std::fs::create_dir_all(&bag).map_err(|e| format!("output_dir {}: {e}", bag.display()))?;
        let _ = std::fs::remove_file(bag.join("metadata.yaml"));
        let file = format!("{name}_0.mcap");
        let path = bag.join(&file);
        let mcap = McapRecorder::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let link = dir.join(format!("{name}.mcap"));
        let _ = std::fs::remove_file(&link);
        if let Err(e) = std::os::unix::fs::symlink(format!("{name}/{file}"), &link) {
            // Finish what was opened before saying why the run cannot record (no metadata.yaml:
            // the bag is not a run's).
            let _ = mcap.finish();
            return Err(format!("{}: {e}", link.display()));
        }
        let b = Bag { mcap, path, dir: bag, file };
        Ok(b)
    }
}
