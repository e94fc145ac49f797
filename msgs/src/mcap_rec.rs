//! Recording message streams to an MCAP file with the ROS 2 profile, as Jazzy's rosbag2 writes it:
//! profile `ros2`, one `ros2msg` schema per type (its .msg text followed by its dependencies, each
//! after a line of 80 `=` and `MSG: pkg/Type`, in rosbag2's order: [`crate::MsgDesc::ros2msg_schema`]),
//! channels with message encoding `cdr` and rosbag2's `offered_qos_profiles` and `topic_type_hash`
//! metadata, each message as plain CDR with the 4-byte encapsulation header, and at the end the
//! `rosbag2` metadata record. Foxglove Studio, PlotJuggler, `ros2 bag`
//! and the Python `mcap-ros2-support` reader decode it with no other file.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use crate::desc::RosMsg;

#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The OS's cause of an I/O failure is shown (the mcap crate's own message for it says only
    /// "I/O error from writing, or reading a compression stream").
    #[error("MCAP: {}", cause(.0))]
    Mcap(#[from] mcap::McapError),
    #[error("creating {path}: {source}")]
    Create { path: String, source: std::io::Error },
    #[error(transparent)]
    Cdr(#[from] crate::cdr::CdrError),
    #[error("topic {topic} was first recorded with type {first}, now with {now}")]
    TypeChanged { topic: String, first: String, now: String },
}

fn cause(e: &mcap::McapError) -> String {
    match e {
        mcap::McapError::Io(io) => io.to_string(),
        other => other.to_string(),
    }
}

struct Channel {
    id: u16,
    type_name: String,
    sequence: u32,
    /// For the bag's metadata.
    qos_yaml: String,
    type_hash: String,
    count: u64,
}

/// A chunk is closed once it holds this many bytes (the mcap crate's default is 768 KiB). An
/// open chunk is unreadable until closed (its length is written last), so this bounds what a
/// full disk or a kill costs when messages come faster than the plant's 50 ms flush: a lockstep
/// run writes ~4.5 MB/s of messages, i.e. ~225 KB between two flushes. The cost is a chunk
/// index and message index headers per chunk: ~220 bytes per 64 KiB, 0.3% of the file.
pub const CHUNK_BYTES: u64 = 64 * 1024;

/// Writes messages of this crate's types to an MCAP file.
///
/// ```no_run
/// # use seat_msgs::{McapRecorder, SeatState};
/// let mut rec = McapRecorder::create("run.mcap")?;
/// rec.record("seat/state", &SeatState::default(), 1_000_000)?;
/// rec.finish()?;
/// # Ok::<(), seat_msgs::mcap_rec::RecordError>(())
/// ```
pub struct McapRecorder {
    writer: Option<mcap::Writer<BufWriter<File>>>,
    channels: HashMap<String, Channel>,
    schemas: HashMap<String, u16>,
    /// First and last log time written, ns.
    span: Option<(u64, u64)>,
    /// The file's name, as the bag's metadata lists it.
    file_name: String,
}

impl McapRecorder {
    /// Creates (truncates) the file and writes the MCAP header (profile `ros2`). Chunks are not
    /// compressed: every MCAP reader handles that, and it needs no C library.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, RecordError> {
        let path = path.as_ref();
        let file = File::create(path).map_err(|source| RecordError::Create { path: path.display().to_string(), source })?;
        let writer = mcap::WriteOptions::new()
            .profile("ros2")
            .library(concat!("seat_msgs-", env!("CARGO_PKG_VERSION")))
            .compression(None)
            .chunk_size(Some(CHUNK_BYTES))
            .create(BufWriter::new(file))?;
        let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        Ok(McapRecorder { writer: Some(writer), channels: HashMap::new(), schemas: HashMap::new(), span: None, file_name })
    }

    /// Records one message on `topic` (made absolute as rosbag2 stores it: `seat/state` ->
    /// `/seat/state`) at `log_time_ns` (nanoseconds; the run's simulation time or the receive
    /// time), which is also used as the publish time.
    pub fn record<T: RosMsg>(&mut self, topic: &str, msg: &T, log_time_ns: u64) -> Result<(), RecordError> {
        self.record_at(topic, msg, log_time_ns, log_time_ns)
    }

    /// As [`Self::record`] with a separate publish time (e.g. the message's header stamp).
    pub fn record_at<T: RosMsg>(&mut self, topic: &str, msg: &T, log_time_ns: u64, publish_time_ns: u64) -> Result<(), RecordError> {
        let data = crate::cdr::encode(msg)?;
        let topic = if topic.starts_with('/') { topic.to_string() } else { format!("/{topic}") };
        let desc = T::desc();
        let type_name = desc.full_name();
        let writer = self.writer.as_mut().expect("recorder used after finish");
        if !self.channels.contains_key(&topic) {
            let schema_id = match self.schemas.get(&type_name) {
                Some(id) => *id,
                None => {
                    let id = writer.add_schema(&type_name, "ros2msg", desc.ros2msg_schema().as_bytes())?;
                    self.schemas.insert(type_name.clone(), id);
                    id
                }
            };
            let mut metadata = BTreeMap::new();
            // What rosbag2 (Jazzy) stores per channel; `ros2 bag play` re-offers this QoS.
            let qos_yaml = crate::qos::for_topic(topic.trim_start_matches('/'))
                .or_else(|| crate::qos::for_topic(&topic))
                .map(|q| rosbag2_qos_yaml(&q))
                .unwrap_or_default();
            if !qos_yaml.is_empty() {
                metadata.insert("offered_qos_profiles".to_string(), qos_yaml.clone());
            }
            let type_hash = desc.type_hash();
            metadata.insert("topic_type_hash".to_string(), type_hash.clone());
            let id = writer.add_channel(schema_id, &topic, "cdr", &metadata)?;
            self.channels.insert(topic.clone(), Channel { id, type_name: type_name.clone(), sequence: 0, qos_yaml, type_hash, count: 0 });
        }
        let ch = self.channels.get_mut(&topic).expect("inserted above");
        if ch.type_name != type_name {
            return Err(RecordError::TypeChanged { topic, first: ch.type_name.clone(), now: type_name });
        }
        ch.sequence = ch.sequence.wrapping_add(1);
        ch.count += 1;
        self.span = Some(match self.span {
            None => (log_time_ns, log_time_ns),
            Some((a, b)) => (a.min(log_time_ns), b.max(log_time_ns)),
        });
        writer.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: ch.id,
                sequence: ch.sequence,
                log_time: log_time_ns,
                publish_time: publish_time_ns,
            },
            &data,
        )?;
        Ok(())
    }

    /// What has been recorded so far, for a rosbag2 `metadata.yaml` ([`crate::bag`]); topics by name.
    pub fn summary(&self) -> crate::bag::BagSummary {
        let mut topics: Vec<crate::bag::BagTopic> = self
            .channels
            .iter()
            .map(|(name, c)| crate::bag::BagTopic {
                name: name.clone(),
                type_name: c.type_name.clone(),
                offered_qos_profiles: c.qos_yaml.clone(),
                type_hash: c.type_hash.clone(),
                message_count: c.count,
            })
            .collect();
        topics.sort_by(|a, b| a.name.cmp(&b.name));
        let (start_ns, end_ns) = self.span.unwrap_or((0, 0));
        crate::bag::BagSummary { topics, start_ns, end_ns }
    }

    /// Closes the current chunk and flushes it to the file, so that everything recorded so far
    /// is readable even if the process is killed before [`Self::finish`].
    pub fn flush(&mut self) -> Result<(), RecordError> {
        if let Some(w) = self.writer.as_mut() {
            w.flush()?;
        }
        Ok(())
    }

    /// Writes the bag's `rosbag2` metadata record (as rosbag2's MCAP plugin does when its writer
    /// closes), the summary and the footer, and flushes the file. Dropping without `finish`
    /// leaves a file without summary (readable by streaming readers only).
    pub fn finish(mut self) -> Result<(), RecordError> {
        let metadata = rosbag2_metadata_record(&self.summary(), &self.file_name);
        if let Some(mut w) = self.writer.take() {
            w.write_metadata(&metadata)?;
            w.finish()?;
            use std::io::Write;
            w.into_inner().flush().map_err(mcap::McapError::Io)?;
        }
        Ok(())
    }
}

/// The MCAP metadata record rosbag2's storage plugin writes (`MCAPStorage::update_metadata`):
/// name `rosbag2`, key `serialized_metadata`, the bag's metadata YAML. Readers of a bag without
/// metadata.yaml (rosbag2's own, `ros2 bag reindex`) take the metadata from it.
pub fn rosbag2_metadata_record(summary: &crate::bag::BagSummary, file_name: &str) -> mcap::records::Metadata {
    let metadata = BTreeMap::from([("serialized_metadata".to_string(), summary.serialized_metadata(file_name))]);
    mcap::records::Metadata { name: "rosbag2".into(), metadata }
}

/// rosbag2's YAML for one offered QoS profile, as Jazzy (metadata version 9) writes it with
/// yaml-cpp (`rosbag2_storage/qos.cpp`): a one-element sequence, the policies by rmw's names
/// (`rmw_qos_*_policy_to_str`), durations as `{sec, nsec}` maps with rmw's infinite
/// `RMW_DURATION_INFINITE` = 9223372036 s 854775807 ns (what rmw reports for an unset deadline,
/// lifespan and lease). The same text is the MCAP channel's `offered_qos_profiles` and, indented,
/// the list under the topic in `metadata.yaml`.
fn rosbag2_qos_yaml(q: &ros2_client::QosProfile) -> String {
    use ros2_client::qos::{Durability, History, Liveliness, Reliability};
    let (history, depth) = match q.history {
        History::KeepLast { depth } => ("keep_last", depth),
        History::KeepAll => ("keep_all", 0),
    };
    let reliability = match q.reliability {
        Reliability::Reliable { .. } => "reliable",
        Reliability::BestEffort => "best_effort",
    };
    let durability = match q.durability {
        Durability::TransientLocal => "transient_local",
        Durability::Volatile => "volatile",
    };
    let liveliness = match q.liveliness {
        Liveliness::Automatic => "automatic",
        Liveliness::ManualByTopic => "manual_by_topic",
    };
    let duration = |d: Option<std::time::Duration>| match d {
        None => "\n    sec: 9223372036\n    nsec: 854775807".to_string(),
        Some(d) => format!("\n    sec: {}\n    nsec: {}", d.as_secs(), d.subsec_nanos()),
    };
    format!(
        "- history: {history}\n  depth: {depth}\n  reliability: {reliability}\n  durability: {durability}\n  \
     deadline:{}\n  lifespan:{}\n  liveliness: {liveliness}\n  liveliness_lease_duration:{}\n  \
     avoid_ros_namespace_conventions: false",
        duration(q.deadline),
        duration(q.lifespan),
        duration(q.liveliness_lease),
    )
}
