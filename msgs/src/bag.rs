//! rosbag2's `metadata.yaml` for an MCAP this crate wrote, so the recording directory opens as a
//! bag: `ros2 bag info DIR`, `ros2 bag play DIR`, rosbag2's own reader and the `rosbags` library.
//! The layout is rosbag2's (Jazzy, metadata version 9): the bag directory holds the metadata and
//! the MCAP files it lists by relative path.

/// One topic of a recording: what rosbag2 lists under `topics_with_message_count`.
#[derive(Debug, Clone, PartialEq)]
pub struct BagTopic {
    /// Absolute, as recorded (`/seat/state`).
    pub name: String,
    /// `seat_msgs/msg/SeatState`.
    pub type_name: String,
    /// rosbag2's YAML of the offered QoS profiles ("" when unknown).
    pub offered_qos_profiles: String,
    /// REP-2011 hash (`RIHS01_...`).
    pub type_hash: String,
    pub message_count: u64,
}

/// What a recording holds, for its metadata.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BagSummary {
    pub topics: Vec<BagTopic>,
    /// First and last log time, ns (0, 0 when empty).
    pub start_ns: u64,
    pub end_ns: u64,
}

impl BagSummary {
    pub fn message_count(&self) -> u64 {
        self.topics.iter().map(|t| t.message_count).sum()
    }

    /// `metadata.yaml` for a bag of the one MCAP file `relative_path` (relative to the bag
    /// directory): [`Self::serialized_metadata`] under `rosbag2_bagfile_information:`, as
    /// rosbag2's `MetadataIo::write_metadata` writes it.
    pub fn metadata_yaml(&self, relative_path: &str) -> String {
        let mut y = String::from("rosbag2_bagfile_information:\n");
        for line in self.serialized_metadata(relative_path).lines() {
            y += "  ";
            y += line;
            y.push('\n');
        }
        y
    }

    /// rosbag2's `BagMetadata` (version 9) as Jazzy's yaml-cpp dumps it: what `metadata.yaml`
    /// holds and what the MCAP storage plugin stores in the file's `rosbag2` metadata record
    /// (key `serialized_metadata`), so a bag whose metadata.yaml is lost still says what it is.
    /// `offered_qos_profiles` is a YAML list (version 9; before, a string).
    pub fn serialized_metadata(&self, relative_path: &str) -> String {
        let duration = self.end_ns.saturating_sub(self.start_ns);
        let mut y = String::from("version: 9\nstorage_identifier: mcap\n");
        y += &format!("duration:\n  nanoseconds: {duration}\nstarting_time:\n  nanoseconds_since_epoch: {}\n", self.start_ns);
        y += &format!("message_count: {}\ntopics_with_message_count:", self.message_count());
        // yaml-cpp writes an empty sequence as `[]`; a bare key would be null, which rosbag2's
        // readers (and rosbags) refuse as a topic list.
        y += if self.topics.is_empty() { " []\n" } else { "\n" };
        for t in &self.topics {
            y += &format!(
                "  - topic_metadata:\n      name: {}\n      type: {}\n      serialization_format: cdr\n      offered_qos_profiles:{}\n      type_description_hash: {}\n    message_count: {}\n",
                t.name,
                t.type_name,
                yaml_list(&t.offered_qos_profiles, 8),
                t.type_hash,
                t.message_count
            );
        }
        y += "compression_format: \"\"\ncompression_mode: \"\"\n";
        y += &format!("relative_file_paths:\n  - {relative_path}\n");
        y += &format!(
            "files:\n  - path: {relative_path}\n    starting_time:\n      nanoseconds_since_epoch: {}\n    duration:\n      nanoseconds: {duration}\n    message_count: {}\n",
            self.start_ns,
            self.message_count()
        );
        y += "custom_data: ~\nros_distro: jazzy\n";
        y
    }
}

/// A block YAML list (`text`, a top-level `- ...` sequence) nested under a key at `indent`
/// spaces; `[]` when there is none.
fn yaml_list(text: &str, indent: usize) -> String {
    if text.trim().is_empty() {
        return " []".into();
    }
    let pad = " ".repeat(indent);
    text.lines().map(|line| format!("\n{pad}{line}")).collect()
}

/// Why a bag could not be repaired.
#[derive(Debug, thiserror::Error)]
pub enum RepairError {
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}: no MCAP file in the bag directory")]
    NoMcap { path: String },
    #[error("{path}: not an MCAP file, or nothing readable in it: {why}")]
    Unreadable { path: String, why: String },
}

/// What [`repair`] kept of a bag.
#[derive(Debug, Clone, PartialEq)]
pub struct Repaired {
    pub mcap: std::path::PathBuf,
    pub summary: BagSummary,
    /// Why reading stopped before the end of the file (None: the file was whole).
    pub cut_off: Option<String>,
}

/// Rebuilds a bag directory that its writer did not finish (a killed plant): every message of
/// its MCAP readable up to the first damaged record is written into a new MCAP with a summary
/// and footer (so indexed readers open it), which replaces the old one, and `metadata.yaml` is
/// written from it, as `ros2 bag reindex` does for the metadata. Topic types, QoS profiles and
/// type hashes come from the MCAP's own schemas and channel metadata.
pub fn repair(dir: &std::path::Path) -> Result<Repaired, RepairError> {
    let io = |path: &std::path::Path| {
        let path = path.display().to_string();
        move |source| RepairError::Io { path, source }
    };
    let mcap = std::fs::read_dir(dir)
        .map_err(io(dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "mcap"))
        .ok_or_else(|| RepairError::NoMcap { path: dir.display().to_string() })?;
    let bytes = std::fs::read(&mcap).map_err(io(&mcap))?;
    let unreadable = |why: String| RepairError::Unreadable { path: mcap.display().to_string(), why };
    let stream =
        mcap::MessageStream::new_with_options(&bytes, mcap::read::Options::IgnoreEndMagic.into()).map_err(|e| unreadable(e.to_string()))?;
    let tmp = mcap.with_extension("mcap.repair");
    let result = rewrite(stream, &tmp);
    let (summary, cut_off) = match result {
        Ok(r) => r,
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            return Err(unreadable(e.to_string()));
        }
    };
    std::fs::rename(&tmp, &mcap).map_err(io(&mcap))?;
    let name = mcap.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let yaml = dir.join("metadata.yaml");
    std::fs::write(&yaml, summary.metadata_yaml(&name)).map_err(io(&yaml))?;
    Ok(Repaired { mcap, summary, cut_off })
}

/// Copies the readable messages into a finished MCAP at `to`; the summary of what was kept and
/// why reading stopped early, if it did.
fn rewrite(stream: mcap::MessageStream, to: &std::path::Path) -> Result<(BagSummary, Option<String>), mcap::McapError> {
    let file = std::io::BufWriter::new(std::fs::File::create(to)?);
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .library(concat!("seat_msgs-", env!("CARGO_PKG_VERSION"), " (bag repair)"))
        .compression(None)
        .create(file)?;
    let (mut topics, mut span, mut cut_off) = (std::collections::BTreeMap::<String, BagTopic>::new(), None, None);
    for m in stream {
        let m = match m {
            Ok(m) => m,
            // The record the writer was in the middle of: everything before it is kept.
            Err(e) => {
                cut_off = Some(e.to_string());
                break;
            }
        };
        w.write(&m)?;
        let c = &m.channel;
        let t = topics.entry(c.topic.clone()).or_insert_with(|| BagTopic {
            name: c.topic.clone(),
            type_name: c.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default(),
            offered_qos_profiles: c.metadata.get("offered_qos_profiles").cloned().unwrap_or_default(),
            type_hash: c.metadata.get("topic_type_hash").cloned().unwrap_or_default(),
            message_count: 0,
        });
        t.message_count += 1;
        span = Some(span.map_or((m.log_time, m.log_time), |(a, b): (u64, u64)| (a.min(m.log_time), b.max(m.log_time))));
    }
    let (start_ns, end_ns) = span.unwrap_or((0, 0));
    let summary = BagSummary { topics: topics.into_values().collect(), start_ns, end_ns };
    let name = to.with_extension("").file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    w.write_metadata(&crate::mcap_rec::rosbag2_metadata_record(&summary, &name))?;
    w.finish()?;
    use std::io::Write;
    w.into_inner().flush()?;
    Ok((summary, cut_off))
}

#[cfg(test)]
mod metadata_tests {
    use super::*;

    #[test]
    fn an_empty_bag_lists_no_topics_as_an_empty_sequence() {
        let y = BagSummary::default().metadata_yaml("b_0.mcap");
        assert!(y.contains("\n  message_count: 0\n  topics_with_message_count: []\n  compression_format"), "{y}");
    }

    #[test]
    fn offered_qos_profiles_are_a_version_9_list_under_the_topic() {
        let t = BagTopic {
            name: "/seat/state".into(),
            type_name: "seat_msgs/msg/SeatState".into(),
            offered_qos_profiles: "- history: keep_last\n  depth: 5".into(),
            type_hash: "RIHS01_x".into(),
            message_count: 3,
        };
        let y = BagSummary { topics: vec![t], start_ns: 1, end_ns: 4 }.metadata_yaml("b_0.mcap");
        let want = "        offered_qos_profiles:\n          - history: keep_last\n            depth: 5\n        type_description_hash: RIHS01_x\n      message_count: 3\n";
        assert!(y.contains(want), "{y}");
        assert!(
            y.starts_with("rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n  duration:\n    nanoseconds: 3\n"),
            "{y}"
        );
    }
}

#[cfg(test)]
mod repair_tests {
    use super::*;
    use crate::msg::SeatState;

    #[test]
    fn a_killed_bag_is_rebuilt_with_every_flushed_message_and_its_metadata() {
        let dir = std::env::temp_dir().join(format!("bag-repair-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("run_0.mcap");
        let mut rec = crate::McapRecorder::create(&path).unwrap();
        let mut flushed = 0;
        for k in 0..100u64 {
            rec.record("seat/state", &SeatState { seq: k, ..Default::default() }, k * 1_000_000).unwrap();
            if k == 59 {
                rec.flush().unwrap();
                flushed = std::fs::metadata(&path).unwrap().len();
            }
        }
        rec.flush().unwrap();
        // Killed while writing the second chunk: never finished (no summary or footer; dropping
        // would finish it), and the file ends 50 bytes into that chunk.
        std::mem::forget(rec);
        let f = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        f.set_len(flushed + 50).unwrap();
        drop(f);
        assert!(mcap::Summary::read(&std::fs::read(&path).unwrap()).is_err(), "an indexed reader refuses the killed file");
        let r = repair(&dir).unwrap();
        assert!(r.cut_off.is_some(), "{r:?}");
        let t = &r.summary.topics;
        assert_eq!(
            (t.len(), t[0].name.as_str(), t[0].type_name.as_str(), t[0].message_count),
            (1, "/seat/state", "seat_msgs/msg/SeatState", 60)
        );
        assert!(t[0].type_hash.starts_with("RIHS01_") && t[0].offered_qos_profiles.contains("reliability"), "{t:?}");
        assert_eq!((r.summary.start_ns, r.summary.end_ns), (0, 59_000_000));
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary now");
        assert_eq!(summary.stats.unwrap().message_count, 60);
        let yaml = std::fs::read_to_string(dir.join("metadata.yaml")).unwrap();
        assert!(yaml.contains("message_count: 60") && yaml.contains("relative_file_paths:\n    - run_0.mcap"), "{yaml}");
        assert!(!dir.join("run_0.mcap.repair").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
