//! One writer per command (or state) topic per run: the node binds to one DDS writer and
//! rejects, counts and names every other one.
//!
//! Without DDS Security anyone on the domain can publish `seat/yield_force_command`; a second
//! controller (or a rogue) sending plausible forces for the right `state_seq` would otherwise be
//! applied as if it were the controller. The binding is made with the first writer of the run
//! whose command is plausible (it answers a state just published, with finite forces in
//! [0, F_max]: a writer of garbage binds nothing, its samples go on to the command gate, which
//! rejects and counts them), or pinned by parameter to a GUID prefix (the participant's: `ros2 node info` /
//! `ros_discovery_info` show it, and the controller logs its own at start). An unpinned binding
//! follows the controller across a restart: a new writer is accepted only once the bound one has
//! been silent for `rebind_after` (the fail-safe is on by then), so a second writer can never
//! take over from a controller that is still answering.

use std::time::{Duration, Instant};

/// A DDS GUID: 12-byte participant prefix + 4-byte entity id (the first 16 bytes of a ROS gid).
pub type Guid = [u8; 16];

/// What to do with one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Admission {
    /// The first writer of the run with a plausible command: bound to it, sample accepted.
    Bind,
    /// Nobody bound yet and this sample is not plausible: it binds nothing (the command gate
    /// rejects it on its values).
    Unbound,
    /// The bound writer: accepted.
    Accept,
    /// The bound writer was silent for `rebind_after`: bound to this one instead, accepted.
    Rebind { previous: Guid },
    /// Another writer: rejected (`first`: the first sample of that writer).
    Reject { first: bool },
}

/// Every writer heard from in a run (the report's `command_writers` / `state_writers`).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct WriterSeen {
    /// GUID as ROS 2 tools print it: prefix and entity id in hex, dot-separated bytes.
    pub guid: String,
    pub accepted: u64,
    pub rejected: u64,
    /// Bound at the end of the run.
    pub bound: bool,
    /// The ROS node(s) of the writer's participant, from `ros_discovery_info` (absent for a
    /// participant that announces none, like a plain DDS application).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<String>,
}

#[derive(Debug, Clone)]
pub struct WriterBinding {
    pinned: Option<[u8; 12]>,
    rebind_after: Duration,
    bound: Option<(Guid, Instant)>,
    /// Every writer heard from: GUID, accepted, rejected, when first heard.
    seen: Vec<(Guid, u64, u64, Instant)>,
    rebinds: u64,
}

impl WriterBinding {
    /// `pinned`: only writers of this participant are ever accepted; `rebind_after`: how long
    /// the bound writer must have been silent before an unpinned binding moves to another.
    pub fn new(pinned: Option<[u8; 12]>, rebind_after: Duration) -> Self {
        WriterBinding { pinned, rebind_after, bound: None, seen: Vec::new(), rebinds: 0 }
    }

    /// A new run: no writer bound, nobody seen (the pin stays).
    pub fn reset(&mut self) {
        (self.bound, self.rebinds) = (None, 0);
        self.seen.clear();
    }

    /// One sample of `writer` received at `now`; `plausible`: it answers a state just published
    /// with finite forces in range (only such a sample binds or rebinds).
    pub fn admit(&mut self, writer: Guid, now: Instant, plausible: bool) -> Admission {
        self.admit_as(writer, now, plausible, false)
    }

    /// As [`Self::admit`]; a `preferred` writer (the peer named by identity, where the bound
    /// one is not) rebinds an unpinned binding at once, without waiting for the bound writer's
    /// silence: whoever spoke first cannot keep the node from its peer.
    pub fn admit_as(&mut self, writer: Guid, now: Instant, plausible: bool, preferred: bool) -> Admission {
        let i = match self.seen.iter().position(|s| s.0 == writer) {
            Some(i) => i,
            None => {
                self.seen.push((writer, 0, 0, now));
                self.seen.len() - 1
            }
        };
        let first = self.seen[i].1 + self.seen[i].2 == 0;
        let verdict = match (self.pinned, self.bound) {
            (Some(p), _) if writer[..12] != p => Admission::Reject { first },
            (_, None) if plausible => Admission::Bind,
            (_, None) => Admission::Unbound,
            (_, Some((b, _))) if b == writer => Admission::Accept,
            (_, Some((b, last)))
                if plausible && self.pinned.is_none() && (preferred || now.saturating_duration_since(last) >= self.rebind_after) =>
            {
                Admission::Rebind { previous: b }
            }
            // Pinned to a participant with several writers on the topic: only the bound one.
            _ => Admission::Reject { first },
        };
        match verdict {
            Admission::Reject { .. } => self.seen[i].2 += 1,
            Admission::Rebind { .. } => {
                self.rebinds += 1;
                self.seen[i].1 += 1;
                self.bound = Some((writer, now));
            }
            Admission::Unbound => self.seen[i].1 += 1,
            _ => {
                self.seen[i].1 += 1;
                self.bound = Some((writer, now));
            }
        }
        verdict
    }

    /// Samples rejected this run.
    pub fn rejected(&self) -> u64 {
        self.seen.iter().map(|s| s.2).sum()
    }

    pub fn rebinds(&self) -> u64 {
        self.rebinds
    }

    pub fn bound(&self) -> Option<Guid> {
        self.bound.map(|b| b.0)
    }

    /// How long the bound writer has been silent (None: nobody bound).
    pub fn bound_silent_for(&self, now: Instant) -> Option<Duration> {
        self.bound.map(|(_, last)| now.saturating_duration_since(last))
    }

    /// How long ago `writer` was first heard from this run (None: never).
    pub fn known_for(&self, writer: &Guid, now: Instant) -> Option<Duration> {
        self.seen.iter().find(|s| s.0 == *writer).map(|s| now.saturating_duration_since(s.3))
    }

    /// The silence after which an unpinned binding moves to another writer.
    pub fn rebind_after(&self) -> Duration {
        self.rebind_after
    }

    /// Every writer of this run, in the order first heard, without node names.
    pub fn writers(&self) -> Vec<WriterSeen> {
        self.writers_named(|_| None)
    }

    /// Every writer of this run, in the order first heard; `node_of` names a participant's
    /// ROS node(s) from its GUID prefix.
    pub fn writers_named(&self, node_of: impl Fn(&[u8; 12]) -> Option<String>) -> Vec<WriterSeen> {
        self.seen
            .iter()
            .map(|&(g, accepted, rejected, _)| {
                let prefix: [u8; 12] = g[..12].try_into().expect("a GUID holds a 12-byte prefix");
                WriterSeen { guid: format_guid(&g), accepted, rejected, bound: self.bound() == Some(g), node: node_of(&prefix) }
            })
            .collect()
    }
}

impl WriterSeen {
    /// The GUID, with its node when known: how logs and `/diagnostics` name a writer.
    pub fn label(&self) -> String {
        labelled(&self.guid, self.node.as_deref())
    }
}

/// `guid` followed by ` (node /x)` when the writer's node is known.
pub fn labelled(guid: &str, node: Option<&str>) -> String {
    match node {
        Some(n) => format!("{guid} (node {n})"),
        None => guid.to_owned(),
    }
}

/// `01.0f.1a.2b.3c.4d.5e.6f.70.81.92.a3|0.0.12.3` as RustDDS and Fast DDS print a GUID
/// (prefix bytes, then the entity id).
pub fn format_guid(g: &Guid) -> String {
    let hex = |b: &[u8]| b.iter().map(|x| format!("{x:02x}")).collect::<Vec<_>>().join(".");
    format!("{}|{}", hex(&g[..12]), hex(&g[12..]))
}

/// A participant's GUID prefix from its 24 hex digits, with any `.`, `:`, `-` or space between
/// them (a whole GUID's 32 digits are accepted too: its first 12 bytes).
pub fn parse_guid_prefix(s: &str) -> Result<[u8; 12], String> {
    let prefix = s.split('|').next().unwrap_or_default();
    let digits: String = prefix.chars().filter(|c| !matches!(c, '.' | ':' | '-' | ' ')).collect();
    if !(digits.len() == 24 || digits.len() == 32) || !digits.chars().all(|c| c.is_ascii_hexdigit()) {
        return Err(format!(
            "`{s}`: allowed a GUID prefix of 24 hex digits (12 bytes, separators . : - allowed), or empty for the first writer"
        ));
    }
    let mut out = [0u8; 12];
    for (i, o) in out.iter_mut().enumerate() {
        *o = u8::from_str_radix(&digits[2 * i..2 * i + 2], 16).expect("hex checked");
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn guid(p: u8, e: u8) -> Guid {
        let mut g = [p; 16];
        g[15] = e;
        g
    }

    #[test]
    fn binds_to_the_first_rejects_the_others_and_follows_a_restart_only_after_silence() {
        let t0 = Instant::now();
        let at = |ms: u64| t0 + Duration::from_millis(ms);
        let (ctrl, rogue, restarted) = (guid(1, 3), guid(2, 3), guid(3, 3));
        let mut b = WriterBinding::new(None, Duration::from_millis(1000));
        assert_eq!(b.admit(ctrl, at(0), true), Admission::Bind);
        assert_eq!(b.admit(ctrl, at(1), true), Admission::Accept);
        assert_eq!(b.admit(rogue, at(2), true), Admission::Reject { first: true });
        assert_eq!(b.admit(rogue, at(3), true), Admission::Reject { first: false });
        // The controller keeps answering: the rogue never takes over, however long it tries.
        for k in 0..50 {
            assert_eq!(b.admit(ctrl, at(100 * k), true), Admission::Accept);
            assert!(matches!(b.admit(rogue, at(100 * k + 50), true), Admission::Reject { .. }));
        }
        // The controller dies at 4.9 s; 1 s of silence later its restart is accepted.
        assert!(matches!(b.admit(restarted, at(5800), true), Admission::Reject { first: true }));
        assert_eq!(b.admit(restarted, at(5900), true), Admission::Rebind { previous: ctrl });
        assert_eq!(b.admit(ctrl, at(5901), true), Admission::Reject { first: false });
        assert_eq!((b.rejected(), b.rebinds(), b.bound()), (2 + 50 + 1 + 1, 1, Some(restarted)));
        let w = b.writers();
        assert_eq!(w.len(), 3);
        assert_eq!((w[0].accepted, w[0].rejected, w[0].bound), (52, 1, false));
        assert_eq!((w[1].accepted, w[1].rejected), (0, 52));
        assert_eq!((w[2].accepted, w[2].rejected, w[2].bound), (1, 1, true));
        assert!(w.iter().all(|x| x.node.is_none()));
        let named = b.writers_named(|p| (p[0] == 1).then(|| "/mr_controller_node".to_owned()));
        assert_eq!(named[0].node.as_deref(), Some("/mr_controller_node"));
        assert_eq!((named[1].node.as_ref(), named[1].accepted), (None, 0));
        assert_eq!(named[0].label(), format!("{} (node /mr_controller_node)", named[0].guid));
        assert_eq!(named[1].label(), named[1].guid);
        b.reset();
        assert_eq!((b.rejected(), b.bound(), b.writers().len()), (0, None, 0));
        assert_eq!(b.admit(rogue, at(6000), true), Admission::Bind, "a new run binds afresh");
    }

    #[test]
    fn only_a_plausible_command_binds() {
        let t0 = Instant::now();
        let (garbage, ctrl) = (guid(7, 3), guid(1, 3));
        let mut b = WriterBinding::new(None, Duration::from_millis(1000));
        // A rogue flooding NaN before the controller answers binds nothing...
        assert_eq!(b.admit(garbage, t0, false), Admission::Unbound);
        assert_eq!(b.admit(garbage, t0, false), Admission::Unbound);
        assert_eq!(b.admit(ctrl, t0, true), Admission::Bind);
        // ... and is foreign from then on, plausible or not.
        assert_eq!(b.admit(garbage, t0, true), Admission::Reject { first: false });
        assert_eq!(b.admit(garbage, t0 + Duration::from_secs(5), false), Admission::Reject { first: false });
        assert_eq!((b.rejected(), b.bound()), (2, Some(ctrl)));
    }

    #[test]
    fn the_preferred_peer_takes_over_from_whoever_spoke_first_at_once() {
        let t0 = Instant::now();
        let (flood, plant) = (guid(9, 3), guid(1, 3));
        let mut b = WriterBinding::new(None, Duration::from_millis(1000));
        assert_eq!(b.admit(flood, t0, true), Admission::Bind);
        assert_eq!(b.admit_as(plant, t0 + Duration::from_millis(1), true, true), Admission::Rebind { previous: flood });
        assert_eq!(b.admit(flood, t0 + Duration::from_millis(2), true), Admission::Reject { first: false });
        assert_eq!(b.known_for(&flood, t0 + Duration::from_millis(1500)), Some(Duration::from_millis(1500)));
        assert_eq!(b.bound_silent_for(t0 + Duration::from_millis(11)), Some(Duration::from_millis(10)));
        // Preferred or not, an implausible sample binds nothing and a pin is never left.
        assert!(matches!(b.admit_as(flood, t0, false, true), Admission::Reject { .. }));
        let mut pinned = WriterBinding::new(Some([2; 12]), Duration::from_millis(1));
        assert_eq!(pinned.admit(guid(2, 3), t0, true), Admission::Bind);
        assert!(matches!(pinned.admit_as(plant, t0, true, true), Admission::Reject { .. }));
    }

    #[test]
    fn a_pin_admits_only_its_participant_and_never_rebinds() {
        let t0 = Instant::now();
        let mut b = WriterBinding::new(Some([2; 12]), Duration::from_millis(1));
        assert_eq!(b.admit(guid(1, 3), t0, true), Admission::Reject { first: true });
        assert_eq!(b.admit(guid(2, 3), t0, true), Admission::Bind);
        // Another writer of the pinned participant, even after long silence: only the bound one.
        assert_eq!(b.admit(guid(2, 4), t0 + Duration::from_secs(10), true), Admission::Reject { first: true });
        assert_eq!(b.admit(guid(1, 3), t0 + Duration::from_secs(10), true), Admission::Reject { first: false });
    }

    #[test]
    fn guid_prefixes_parse_and_print() {
        let p = parse_guid_prefix("01.0f.1a.2b.3c.4d.5e.6f.70.81.92.a3").unwrap();
        assert_eq!(p, [0x01, 0x0f, 0x1a, 0x2b, 0x3c, 0x4d, 0x5e, 0x6f, 0x70, 0x81, 0x92, 0xa3]);
        assert_eq!(parse_guid_prefix("010f1a2b3c4d5e6f708192a3").unwrap(), p);
        let mut g = [0u8; 16];
        g[..12].copy_from_slice(&p);
        g[12..].copy_from_slice(&[0, 0, 0x12, 0x03]);
        let s = format_guid(&g);
        assert_eq!(s, "01.0f.1a.2b.3c.4d.5e.6f.70.81.92.a3|00.00.12.03");
        assert_eq!(parse_guid_prefix(&s).unwrap(), p, "a printed GUID is accepted back");
        for bad in ["", "01.0f", "zz0f1a2b3c4d5e6f708192a3", "010f1a2b3c4d5e6f708192a3ff"] {
            let e = parse_guid_prefix(bad).unwrap_err();
            assert!(e.contains("24 hex digits"), "{bad}: {e}");
        }
    }
}
