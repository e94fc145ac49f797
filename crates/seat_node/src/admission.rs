//! Which writer a node listens to, on the ROS side: the GUID of each sample's writer, the
//! binding's verdict (`seat_loop::writer_binding`: one writer per topic per run) and the one log
//! line a verdict is worth. The plant admits commands with it, the controller states.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use ros2_client::MessageInfo;
pub use seat_loop::writer_binding::{format_guid, labelled, parse_guid_prefix, Admission, Guid, WriterBinding, WriterSeen};
pub use seat_loop::Level;

use crate::peer_names::PeerNames;

/// A notice's level on /rosout.
pub fn log_level(l: Level) -> ros_node_kit::LogLevel {
    match l {
        Level::Info => ros_node_kit::LogLevel::Info,
        Level::Warn => ros_node_kit::LogLevel::Warn,
        Level::Error => ros_node_kit::LogLevel::Error,
    }
}

/// How a node words its verdicts (what it does with the bound writer's samples).
pub struct Role {
    /// The first plausible writer is bound: `(writer)`.
    pub bind: fn(&str) -> String,
    /// The bound writer fell silent and another is bound: `(previous, writer)`.
    pub rebind: fn(&str, &str) -> String,
    /// The first sample of another writer, rejected: `(writer)`.
    pub reject: fn(&str) -> String,
}

/// The plant's: commands on `seat/yield_force_command`.
pub const COMMANDS: Role = Role {
    bind: |w| format!("obeying command writer {w} (the first heard from)"),
    rebind: |prev, w| format!("command writer {prev} silent: obeying {w} now (a restarted controller?)"),
    reject: |w| format!("a second writer {w} publishes seat/yield_force_command: its commands are rejected and counted"),
};

/// The controller's: states on `seat/state`.
pub const STATES: Role = Role {
    bind: |w| format!("answering the plant at state writer {w}"),
    rebind: |prev, w| format!("state writer {prev} silent: answering {w} now (a restarted plant?)"),
    reject: |w| format!("a second writer {w} publishes seat/state: its states are rejected and counted"),
};

/// A sample's verdict and what to tell the operator about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Whether the sample goes on (false: another writer's, rejected and counted).
    pub accepted: bool,
    pub notice: Option<(Level, String)>,
}

/// One topic's binding, shared by whoever reads it (a reader thread, the report, /diagnostics).
#[derive(Clone)]
pub struct Admitter {
    binding: Arc<Mutex<WriterBinding>>,
    names: PeerNames,
    role: &'static Role,
}

/// The writer of a received sample (the first 16 bytes of its ROS gid).
pub fn writer_of(info: &MessageInfo) -> Guid {
    let mut writer = [0u8; 16];
    writer.copy_from_slice(&info.publisher_gid().as_bytes()[..16]);
    writer
}

impl Admitter {
    pub fn new(binding: WriterBinding, names: PeerNames, role: &'static Role) -> Self {
        Admitter { binding: Arc::new(Mutex::new(binding)), names, role }
    }

    /// A new run's binding (pinned or not, its rebind delay).
    pub fn rebind(&self, binding: WriterBinding) {
        *self.binding.lock().unwrap() = binding;
    }

    /// Forgets the writers of the last run, keeping the pin and the delay.
    pub fn reset(&self) {
        self.binding.lock().unwrap().reset();
    }

    /// The verdict on one sample of `writer` (`plausible`: it could be the peer's).
    pub fn admit(&self, writer: Guid, plausible: bool, now: Instant) -> Verdict {
        let verdict = self.binding.lock().unwrap().admit(writer, now, plausible);
        // Formatted only for a log line, never per sample.
        let label = || labelled(&format_guid(&writer), self.names.node_of(&writer).as_deref());
        let notice = match verdict {
            Admission::Bind => Some((Level::Info, (self.role.bind)(&label()))),
            Admission::Rebind { previous } => Some((Level::Warn, (self.role.rebind)(&format_guid(&previous), &label()))),
            Admission::Reject { first: true } => Some((Level::Warn, (self.role.reject)(&label()))),
            Admission::Reject { first: false } | Admission::Accept | Admission::Unbound => None,
        };
        Verdict { accepted: !matches!(verdict, Admission::Reject { .. }), notice }
    }

    /// Samples rejected so far (other writers').
    pub fn rejected(&self) -> u64 {
        self.binding.lock().unwrap().rejected()
    }

    /// Every writer heard from, named by node where its participant announced one.
    pub fn writers(&self) -> Vec<WriterSeen> {
        self.binding.lock().unwrap().writers_named(|p| self.names.of(p))
    }

    /// The writers and the rejected count from one snapshot (a reader thread may count a last
    /// straggler between two separate reads).
    pub fn snapshot(&self) -> (Vec<WriterSeen>, u64) {
        let b = self.binding.lock().unwrap();
        (b.writers_named(|p| self.names.of(p)), b.rejected())
    }

    /// The names of the peers, to refresh from the node's discovery bookkeeping.
    pub fn names(&self) -> &PeerNames {
        &self.names
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn the_first_plausible_writer_binds_and_a_second_is_rejected_and_named_once() {
        let names = PeerNames::default();
        names.set([1; 12], vec!["/mr_controller_node".into()]);
        let a = Admitter::new(WriterBinding::new(None, Duration::from_secs(1)), names, &COMMANDS);
        let t = Instant::now();
        let (ours, rogue) = ([1u8; 16], [9u8; 16]);
        assert_eq!(a.admit(ours, false, t), Verdict { accepted: true, notice: None }, "an implausible sample binds nothing");
        let bind = a.admit(ours, true, t);
        assert!(bind.accepted);
        let (level, text) = bind.notice.unwrap();
        assert_eq!(level, Level::Info);
        assert!(text.starts_with("obeying command writer 01.01") && text.contains("(node /mr_controller_node)"), "{text}");
        let first = a.admit(rogue, true, t);
        assert!(!first.accepted && first.notice.unwrap().1.contains("its commands are rejected"));
        assert_eq!(a.admit(rogue, true, t), Verdict { accepted: false, notice: None }, "named once");
        assert_eq!(a.rejected(), 2);
        let (writers, rejected) = a.snapshot();
        assert_eq!((writers.len(), rejected), (2, 2));
        assert_eq!(writers.iter().find(|w| w.bound).unwrap().node.as_deref(), Some("/mr_controller_node"));
    }
}
