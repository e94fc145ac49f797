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
    /// directory).
    pub fn metadata_yaml(&self, relative_path: &str) -> String {
        let duration = self.end_ns.saturating_sub(self.start_ns);
        let mut y = String::from("rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n");
        y += &format!("  duration:\n    nanoseconds: {duration}\n  starting_time:\n    nanoseconds_since_epoch: {}\n", self.start_ns);
        y += &format!("  message_count: {}\n  topics_with_message_count:\n", self.message_count());
        for t in &self.topics {
            y += &format!(
                "    - topic_metadata:\n        name: {}\n        type: {}\n        serialization_format: cdr\n        offered_qos_profiles: {}\n        type_description_hash: {}\n      message_count: {}\n",
                t.name,
                t.type_name,
                yaml_block(&t.offered_qos_profiles, 10),
                t.type_hash,
                t.message_count
            );
        }
        y += "  compression_format: \"\"\n  compression_mode: \"\"\n";
        y += &format!("  relative_file_paths:\n    - {relative_path}\n");
        y += &format!(
            "  files:\n    - path: {relative_path}\n      starting_time:\n        nanoseconds_since_epoch: {}\n      duration:\n        nanoseconds: {duration}\n      message_count: {}\n",
            self.start_ns,
            self.message_count()
        );
        y += "  custom_data: ~\n  ros_distro: jazzy\n";
        y
    }
}

/// A YAML string scalar for multi-line text (rosbag2 stores the QoS profiles as a YAML string).
fn yaml_block(text: &str, indent: usize) -> String {
    if text.is_empty() {
        return "\"\"".into();
    }
    let pad = " ".repeat(indent);
    let mut s = String::from("|-\n");
    for (i, line) in text.lines().enumerate() {
        if i > 0 {
            s.push('\n');
        }
        s.push_str(&pad);
        s.push_str(line);
    }
    s
}
