//! Which writer a node listens to, on the ROS side: the GUID of each sample's writer, the
//! binding's verdict (`seat_loop::writer_binding`: one writer per topic per run) and the one log
//! line a verdict is worth. The plant admits commands with it, the controller states.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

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
    /// The peer by identity takes the binding from whoever spoke first: `(previous, writer)`.
    pub prefer: fn(&str, &str) -> String,
    /// The first sample of another writer, rejected: `(writer)`.
    pub reject: fn(&str) -> String,
}

/// The plant's: commands on `seat/yield_force_command`.
pub const COMMANDS: Role = Role {
    bind: |w| format!("obeying command writer {w} (the first heard from)"),
    rebind: |prev, w| format!("command writer {prev} silent: obeying {w} now (a restarted controller?)"),
    prefer: |prev, w| format!("obeying the controller by identity, command writer {w}, instead of {prev} (rejected from now on)"),
    reject: |w| format!("a second writer {w} publishes seat/yield_force_command: its commands are rejected and counted"),
};

/// The controller's: states on `seat/state`.
pub const STATES: Role = Role {
    bind: |w| format!("answering the plant at state writer {w}"),
    rebind: |prev, w| format!("state writer {prev} silent: answering {w} now (a restarted plant?)"),
    prefer: |prev, w| format!("answering the plant by identity, state writer {w}, instead of {prev} (rejected from now on)"),
    reject: |w| format!("a second writer {w} publishes seat/state: its states are rejected and counted"),
};

/// A sample's verdict and what to tell the operator about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Whether the sample goes on (false: another writer's, rejected and counted).
    pub accepted: bool,
    pub notice: Option<(Level, String)>,
}

/// A rejected writer whose participant announces no ROS node is ignored once it has been heard
/// from this long: a ROS peer's `ros_discovery_info` has named it by then (its first samples
/// may come before its name), a plain DDS flooder never names itself.
pub const IGNORE_UNNAMED_AFTER: Duration = Duration::from_secs(1);

/// One topic's binding, shared by whoever reads it (a reader thread, the report, /diagnostics).
#[derive(Clone)]
pub struct Admitter {
    binding: Arc<Mutex<WriterBinding>>,
    names: PeerNames,
    role: &'static Role,
    /// The peer by identity: the fully qualified name of its ROS node (`/ns/seat_plant_node`).
    prefer: Option<Arc<str>>,
    /// Where rejected writers are ignored (their samples dropped on arrival), and which are.
    dropping: Option<(rustdds::DomainParticipant, Arc<Mutex<Vec<Guid>>>)>,
}

/// The fully qualified name of the node `peer` in the namespace of the node `id`: the peer a
/// node prefers by identity (`/rig2/seat_plant_node` for `/rig2/mr_controller_node`).
pub fn peer_in_namespace(id: &ros_node_kit::NodeIdentity, peer: &str) -> String {
    let fqn = id.fully_qualified_name();
    let ns = fqn.rsplit_once('/').map_or("", |(ns, _)| ns);
    format!("{ns}/{peer}")
}

/// The writer of a received sample (the first 16 bytes of its ROS gid).
pub fn writer_of(info: &MessageInfo) -> Guid {
    let mut writer = [0u8; 16];
    writer.copy_from_slice(&info.publisher_gid().as_bytes()[..16]);
    writer
}

impl Admitter {
    pub fn new(binding: WriterBinding, names: PeerNames, role: &'static Role) -> Self {
        Admitter { binding: Arc::new(Mutex::new(binding)), names, role, prefer: None, dropping: None }
    }

    /// The peer by identity: a writer whose participant announces the node `fqn` takes the
    /// binding from one that does not, at once (whoever spoke first does not keep it).
    pub fn preferring(mut self, fqn: &str) -> Self {
        self.prefer = Some(fqn.into());
        self
    }

    /// Rejected writers are ignored by `participant` (DDS ignore_publication): a flood of them
    /// costs receiving datagrams, and cannot evict the peer's samples from the reader's history.
    pub fn dropping_with(mut self, participant: rustdds::DomainParticipant) -> Self {
        self.dropping = Some((participant, Arc::default()));
        self
    }

    /// A new run's binding (pinned or not, its rebind delay).
    pub fn rebind(&self, binding: WriterBinding) {
        *self.binding.lock().unwrap() = binding;
    }

    /// Forgets the writers of the last run, keeping the pin and the delay.
    pub fn reset(&self) {
        self.binding.lock().unwrap().reset();
    }

    /// Whether `writer` holds the binding now (its next sample is accepted without a word).
    pub fn is_bound(&self, writer: &Guid) -> bool {
        self.binding.lock().unwrap().bound() == Some(*writer)
    }

    /// Whether `writer`'s participant announces the preferred peer's node.
    fn is_peer(&self, writer: &Guid) -> bool {
        self.prefer.as_deref().is_some_and(|want| self.names.hosts(writer, want))
    }

    /// The verdict on one sample of `writer` (`plausible`: it could be the peer's).
    pub fn admit(&self, writer: Guid, plausible: bool, now: Instant) -> Verdict {
        let peer = self.is_peer(&writer);
        let mut b = self.binding.lock().unwrap();
        let bound_is_peer = b.bound().is_some_and(|w| self.is_peer(&w));
        let by_identity = peer && !bound_is_peer && b.bound_silent_for(now).is_some_and(|d| d < b.rebind_after());
        let verdict = b.admit_as(writer, now, plausible, peer && !bound_is_peer);
        let bound_is_peer = bound_is_peer || (peer && matches!(verdict, Admission::Bind | Admission::Rebind { .. }));
        let ignore = matches!(verdict, Admission::Reject { .. }) && !peer && self.ignorable(&b, &writer, now, bound_is_peer);
        drop(b);
        // Formatted only for a log line, never per sample.
        let label = || labelled(&format_guid(&writer), self.names.node_of(&writer).as_deref());
        let notice = match verdict {
            Admission::Bind => Some((Level::Info, (self.role.bind)(&label()))),
            Admission::Rebind { previous } if by_identity => Some((Level::Warn, (self.role.prefer)(&format_guid(&previous), &label()))),
            Admission::Rebind { previous } => Some((Level::Warn, (self.role.rebind)(&format_guid(&previous), &label()))),
            Admission::Reject { first: true } => Some((Level::Warn, (self.role.reject)(&label()))),
            Admission::Reject { first: false } | Admission::Accept | Admission::Unbound => None,
        };
        let notice = if ignore { self.ignore(writer, notice) } else { notice };
        Verdict { accepted: !matches!(verdict, Admission::Reject { .. }), notice }
    }

    /// A rejected writer (not the peer's) is ignored at once when the binding is the peer's by
    /// identity or its participant names other ROS nodes; else (no named peer: a plain DDS rig)
    /// once it has been heard from for [`IGNORE_UNNAMED_AFTER`].
    fn ignorable(&self, b: &WriterBinding, writer: &Guid, now: Instant, bound_is_peer: bool) -> bool {
        let Some((_, ignored)) = &self.dropping else { return false };
        let named = self.prefer.is_some() && self.names.node_of(writer).is_some();
        let long_enough = b.known_for(writer, now).is_some_and(|d| d >= IGNORE_UNNAMED_AFTER);
        (bound_is_peer || named || long_enough) && !ignored.lock().unwrap().contains(writer)
    }

    /// Ignores `writer`; the notice says so after the rejection's own (if any).
    fn ignore(&self, writer: Guid, notice: Option<(Level, String)>) -> Option<(Level, String)> {
        let Some((participant, ignored)) = self.dropping.as_ref() else { return notice };
        participant.ignore_publication(rustdds::GUID::from_bytes(writer));
        ignored.lock().unwrap().push(writer);
        let label = labelled(&format_guid(&writer), self.names.node_of(&writer).as_deref());
        let ignoring = format!("ignoring writer {label} from now on: its samples are dropped on arrival");
        let text = match notice {
            Some((_, said)) => format!("{said}; {ignoring}"),
            None => ignoring,
        };
        Some((Level::Warn, text))
    }

    /// Called every few hundred ms: once the bound writer has been silent for the rebind delay,
    /// every ignored writer is heard again (a restarted peer must be able to bind).
    pub fn maintain(&self, now: Instant) -> Option<(Level, String)> {
        let (participant, ignored) = self.dropping.as_ref()?;
        let b = self.binding.lock().unwrap();
        let silent = b.bound_silent_for(now).is_some_and(|d| d >= b.rebind_after());
        let mut ignored = ignored.lock().unwrap();
        if !silent || ignored.is_empty() {
            return None;
        }
        participant.unignore_all();
        let n = std::mem::take(&mut *ignored).len();
        Some((Level::Info, format!("the bound writer is silent: hearing the {n} ignored writer(s) again")))
    }

    /// Datagrams and submessages dropped because their writer was ignored.
    pub fn dropped(&self) -> u64 {
        self.dropping.as_ref().map_or(0, |(p, _)| p.ignored_message_count())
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

    #[test]
    fn the_peer_by_identity_takes_over_from_a_writer_that_spoke_first() {
        let names = PeerNames::default();
        names.set([1; 12], vec!["/rig2/seat_plant_node".into()]);
        let a = Admitter::new(WriterBinding::new(None, Duration::from_secs(1)), names, &STATES).preferring("/rig2/seat_plant_node");
        let t = Instant::now();
        let (plant, flood) = ([1u8; 16], [9u8; 16]);
        assert!(a.admit(flood, true, t).accepted, "nobody else yet: the first plausible writer binds");
        let v = a.admit(plant, true, t + Duration::from_millis(5));
        assert!(v.accepted);
        assert!(v.notice.unwrap().1.starts_with("answering the plant by identity"));
        assert!(!a.admit(flood, true, t + Duration::from_millis(6)).accepted);
        assert!(a.admit(plant, true, t + Duration::from_millis(7)).accepted);
        assert_eq!(a.writers().iter().find(|w| w.bound).unwrap().node.as_deref(), Some("/rig2/seat_plant_node"));
    }
}
