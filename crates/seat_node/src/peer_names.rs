//! Which ROS nodes a DDS participant holds, from `ros_discovery_info`, so that a writer can be
//! named in logs and reports by node, not only by GUID. Only ROS 2 participants announce their
//! nodes; a plain DDS application (or a rogue) stays unnamed.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// Participant GUID prefix → the fully qualified names of its nodes, as last announced.
#[derive(Debug, Clone, Default)]
pub struct PeerNames(Arc<Mutex<BTreeMap<[u8; 12], Vec<String>>>>);

impl PeerNames {
    /// Takes one `ros_discovery_info` sample (the participant's whole node list).
    pub fn record(&self, info: &ros2_client::entities_info::ParticipantEntitiesInfo) {
        self.set_gid(&info.gid(), info.nodes());
    }

    /// Takes the node's whole `ros_discovery_info` bookkeeping (vendored ros2-client fix 7):
    /// complete, where the status events `record` takes may have been dropped.
    pub fn refresh(&self, node: &ros2_client::Node) {
        for (gid, nodes) in node.discovered_nodes() {
            self.set_gid(&gid, &nodes);
        }
    }

    fn set_gid(&self, gid: &ros2_client::Gid, nodes: &[ros2_client::entities_info::NodeEntitiesInfo]) {
        let mut prefix = [0u8; 12];
        prefix.copy_from_slice(&gid.as_bytes()[..12]);
        self.set(prefix, nodes.iter().map(|n| n.fully_qualified_name()).collect());
    }

    /// A participant's node list. An empty list (its nodes closed, the participant leaving)
    /// keeps the names it had: a report names who wrote, not who is still there.
    pub fn set(&self, prefix: [u8; 12], nodes: Vec<String>) {
        let mut map = self.0.lock().unwrap();
        if nodes.is_empty() && map.contains_key(&prefix) {
            return;
        }
        map.insert(prefix, nodes);
    }

    /// The node(s) of a writer's participant, from the writer's GUID.
    pub fn node_of(&self, writer: &[u8; 16]) -> Option<String> {
        let prefix: [u8; 12] = writer[..12].try_into().expect("a GUID holds a 12-byte prefix");
        self.of(&prefix)
    }

    /// Whether a writer's participant announces the node `fqn` (per sample: no allocation).
    pub fn hosts(&self, writer: &[u8; 16], fqn: &str) -> bool {
        let prefix: [u8; 12] = writer[..12].try_into().expect("a GUID holds a 12-byte prefix");
        self.0.lock().unwrap().get(&prefix).is_some_and(|nodes| nodes.iter().any(|n| n == fqn))
    }

    /// The participant's nodes, comma-separated; `None` if it announced none.
    pub fn of(&self, prefix: &[u8; 12]) -> Option<String> {
        self.0.lock().unwrap().get(prefix).filter(|n| !n.is_empty()).map(|n| n.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_by_prefix_and_keeps_a_name_once_known() {
        let names = PeerNames::default();
        assert_eq!(names.of(&[1; 12]), None);
        names.set([1; 12], vec!["/mr_controller_node".into()]);
        names.set([2; 12], vec!["/a".into(), "/rig2/b".into()]);
        names.set([3; 12], vec![]);
        assert_eq!(names.of(&[1; 12]).as_deref(), Some("/mr_controller_node"));
        assert_eq!(names.of(&[2; 12]).as_deref(), Some("/a, /rig2/b"));
        assert_eq!(names.of(&[3; 12]), None);
        assert_eq!(names.node_of(&[1; 16]).as_deref(), Some("/mr_controller_node"));
        assert_eq!(names.node_of(&[3; 16]), None);
        assert!(names.hosts(&[2; 16], "/rig2/b") && !names.hosts(&[2; 16], "/rig2") && !names.hosts(&[4; 16], "/a"));
        // A later announcement replaces the earlier one, but an empty one (the node closed)
        // does not forget it.
        names.set([1; 12], vec!["/other".into()]);
        names.set([1; 12], vec![]);
        assert_eq!(names.of(&[1; 12]).as_deref(), Some("/other"));
    }
}
