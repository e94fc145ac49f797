//! ROS 2 names: validation, expansion and remapping the way rcl does it.
//!
//! Rules (rcl `validate_topic_name.c`, `expand_topic_name.c`, `remap.c`, rmw `validate_*.c`):
//! * a node name is `[A-Za-z_][A-Za-z0-9_]*`;
//! * a namespace is `/` or `/tok(/tok)*`, every token `[A-Za-z_][A-Za-z0-9_]*`;
//! * a topic or service name may be relative (`chatter`), absolute (`/a/b`), private (`~`,
//!   `~/x`) and may use the substitutions `{node}`, `{ns}`, `{namespace}`;
//! * expansion: `~` becomes the node's fully-qualified name, a relative name is put under the
//!   namespace;
//! * remap: the first rule (in argv order) whose *expanded* `from` equals the expanded name
//!   wins; its `to` is expanded the same way. Node-targeted rules apply only when their node
//!   prefix equals the node's (remapped) name.

use crate::args::{RemapKind, RemapRule, RosArgs};
use crate::syntax::{check_absolute_tokens, invalid};
pub use crate::syntax::{validate_namespace, validate_node_name, validate_topic_name, NameError};

/// Expands a topic/service name against a node (rcl `rcl_expand_topic_name`), then checks
/// that the result is a valid fully-qualified name.
pub fn expand_name(name: &str, node_name: &str, namespace: &str) -> Result<String, NameError> {
    validate_topic_name(name)?;
    let fqn_node = if namespace == "/" { format!("/{node_name}") } else { format!("{namespace}/{node_name}") };
    let mut s = if let Some(rest) = name.strip_prefix('~') { format!("{fqn_node}{rest}") } else { name.to_owned() };
    // Substitutions, as rcl's defaults: {node}, {ns}, {namespace}.
    while let Some(open) = s.find('{') {
        let close = s[open..].find('}').map(|c| open + c).expect("validated balanced braces");
        let key = &s[open + 1..close];
        let value = match key {
            "node" => node_name.to_owned(),
            "ns" | "namespace" => namespace.to_owned(),
            other => {
                return Err(invalid(
                    "topic or service name",
                    name,
                    format!("unknown substitution {{{other}}}; allowed: {{node}}, {{ns}}, {{namespace}}"),
                ))
            }
        };
        s.replace_range(open..=close, &value);
    }
    if !s.starts_with('/') {
        s = if namespace == "/" { format!("/{s}") } else { format!("{namespace}/{s}") };
    }
    // A substitution can produce "//" (e.g. "{ns}/x" with ns "/"): rcl rejects that too.
    check_absolute_tokens("expanded topic or service name", &s)?;
    Ok(s)
}

/// Who this node is after remapping, and the rules to resolve its topic and service names.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeIdentity {
    /// Node base name, e.g. `talker`.
    pub name: String,
    /// Absolute namespace, e.g. `/rig2` or `/`.
    pub namespace: String,
    name_rules: Vec<RemapRule>,
}

impl NodeIdentity {
    /// Applies `__node`/`__name` and `__ns` remaps to the node's defaults, like rcl_node_init:
    /// the node-name rule is matched against the default name, the namespace rule against
    /// the remapped name. An empty default namespace means `/`; a relative one gets a `/`.
    pub fn new(default_name: &str, default_namespace: &str, args: &RosArgs) -> Result<NodeIdentity, NameError> {
        validate_node_name(default_name)?;
        let mut ns = if default_namespace.is_empty() {
            "/".to_owned()
        } else if default_namespace.starts_with('/') {
            default_namespace.to_owned()
        } else {
            format!("/{default_namespace}")
        };
        validate_namespace(&ns)?;
        let targets = |rule: &RemapRule, node: &str| rule.node.iter().all(|n| n == node);

        let mut name = default_name.to_owned();
        if let Some(to) = args.remaps.iter().find_map(|r| match &r.kind {
            RemapKind::NodeName(to) if targets(r, default_name) => Some(to.clone()),
            _ => None,
        }) {
            name = to;
        }
        validate_node_name(&name)?;
        if let Some(to) = args.remaps.iter().find_map(|r| match &r.kind {
            RemapKind::Namespace(to) if targets(r, &name) => Some(to.clone()),
            _ => None,
        }) {
            ns = to;
        }
        validate_namespace(&ns)?;
        let name_rules = args.remaps.iter().filter(|r| matches!(r.kind, RemapKind::Name { .. }) && targets(r, &name)).cloned().collect();
        Ok(NodeIdentity { name, namespace: ns, name_rules })
    }

    /// `/rig2/talker` (or `/talker` in the root namespace).
    pub fn fully_qualified_name(&self) -> String {
        if self.namespace == "/" {
            format!("/{}", self.name)
        } else {
            format!("{}/{}", self.namespace, self.name)
        }
    }

    /// The ros2-client node name for `Context::new_node`.
    pub fn node_name(&self) -> Result<ros2_client::NodeName, NameError> {
        ros2_client::NodeName::new(&self.namespace, &self.name)
            .map_err(|e| invalid("node name", &self.fully_qualified_name(), format!("ros2-client: {e}")))
    }

    /// Expands without remapping.
    pub fn expand(&self, name: &str) -> Result<String, NameError> {
        expand_name(name, &self.name, &self.namespace)
    }

    /// Fully-qualified topic name after expansion and remapping, e.g. `chatter` → `/rig2/chatter`
    /// (or whatever `-r chatter:=...` says).
    pub fn resolve_topic(&self, name: &str) -> Result<String, NameError> {
        self.resolve(name)
    }

    /// Same as [`Self::resolve_topic`] for services (rcl applies the same `-r` rules to both).
    pub fn resolve_service(&self, name: &str) -> Result<String, NameError> {
        self.resolve(name)
    }

    fn resolve(&self, name: &str) -> Result<String, NameError> {
        let expanded = self.expand(name)?;
        for rule in &self.name_rules {
            if let RemapKind::Name { from, to } = &rule.kind {
                // A rule whose `from` cannot be expanded is skipped, as rcl does.
                if self.expand(from).ok().as_deref() == Some(expanded.as_str()) {
                    return self.expand(to);
                }
            }
        }
        Ok(expanded)
    }
}

/// Splits a fully-qualified topic name (`/x/y`) into ros2-client's [`ros2_client::Name`]
/// (namespace `/x`, base `y`) for `Node::create_topic`. Because the name is absolute,
/// ros2-client does not prefix the node namespace again.
pub fn to_ros2_name(fqn: &str) -> Result<ros2_client::Name, NameError> {
    if !fqn.starts_with('/') {
        return Err(invalid("fully-qualified name", fqn, "must start with '/'; resolve it first"));
    }
    check_absolute_tokens("fully-qualified name", fqn)?;
    ros2_client::Name::parse(fqn).map_err(|e| invalid("fully-qualified name", fqn, format!("ros2-client: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ident(argv: &[&str]) -> NodeIdentity {
        let mut full = vec!["prog", "--ros-args"];
        full.extend_from_slice(argv);
        let (args, _) = RosArgs::parse(full).unwrap();
        NodeIdentity::new("talker", "", &args).unwrap()
    }

    #[test]
    fn relative_absolute_private() {
        let id = ident(&["-r", "__ns:=/rig2"]);
        assert_eq!(id.fully_qualified_name(), "/rig2/talker");
        assert_eq!(id.resolve_topic("chatter").unwrap(), "/rig2/chatter");
        assert_eq!(id.resolve_topic("a/b").unwrap(), "/rig2/a/b");
        assert_eq!(id.resolve_topic("/abs").unwrap(), "/abs");
        assert_eq!(id.resolve_topic("~").unwrap(), "/rig2/talker");
        assert_eq!(id.resolve_topic("~/state").unwrap(), "/rig2/talker/state");
        assert_eq!(id.resolve_topic("{node}/x").unwrap(), "/rig2/talker/x");
        assert_eq!(id.resolve_topic("{ns}/x").unwrap(), "/rig2/x");
        let root = ident(&[]);
        assert_eq!(root.resolve_topic("chatter").unwrap(), "/chatter");
        assert_eq!(root.resolve_topic("~/p").unwrap(), "/talker/p");
    }

    #[test]
    fn remap_from_is_resolved_before_matching() {
        // `chatter` in the rule and `/rig2/chatter` in the code are the same name after expansion.
        let id = ident(&["-r", "__ns:=/rig2", "-r", "chatter:=/x/y"]);
        assert_eq!(id.resolve_topic("chatter").unwrap(), "/x/y");
        assert_eq!(id.resolve_topic("/rig2/chatter").unwrap(), "/x/y");
        assert_eq!(id.resolve_topic("/chatter").unwrap(), "/chatter");
        // Relative replacement is expanded against the node too.
        let id = ident(&["-r", "__ns:=/rig2", "-r", "/chatter:=out"]);
        assert_eq!(id.resolve_topic("/chatter").unwrap(), "/rig2/out");
        assert_eq!(id.resolve_service("/chatter").unwrap(), "/rig2/out");
        // Private names can be remapped and can be targets.
        let id = ident(&["-r", "~/in:=~/renamed"]);
        assert_eq!(id.resolve_topic("~/in").unwrap(), "/talker/renamed");
    }

    #[test]
    fn first_matching_rule_wins() {
        let id = ident(&["-r", "a:=/first", "-r", "a:=/second"]);
        assert_eq!(id.resolve_topic("a").unwrap(), "/first");
    }

    #[test]
    fn node_targeted_rules() {
        let id = ident(&["-r", "other:chatter:=/no", "-r", "talker:chatter:=/yes"]);
        assert_eq!(id.resolve_topic("chatter").unwrap(), "/yes");
        let id = ident(&["-r", "other:__ns:=/no", "-r", "other:__node:=nope"]);
        assert_eq!(id.fully_qualified_name(), "/talker");
        // __ns rule targets the remapped name, as rcl_node_init does.
        let id = ident(&["-r", "__node:=speaker", "-r", "speaker:__ns:=/rig3", "-r", "speaker:x:=/y"]);
        assert_eq!(id.fully_qualified_name(), "/rig3/speaker");
        assert_eq!(id.resolve_topic("x").unwrap(), "/y");
        let id = ident(&["-r", "__name:=alias"]);
        assert_eq!(id.name, "alias");
    }

    #[test]
    fn ros2_name_split() {
        let n = to_ros2_name("/x/y").unwrap();
        assert_eq!(n.to_string(), "/x/y");
        assert!(n.is_absolute());
        assert_eq!(to_ros2_name("/chatter").unwrap().to_string(), "/chatter");
        assert!(to_ros2_name("x/y").is_err());
        assert!(to_ros2_name("/x//y").is_err());
    }

    #[test]
    fn invalid_names() {
        for bad in ["", "1abc", "a//b", "a/", "~abc", "a~", "a b", "a/1b", "{x", "x}", "a-b"] {
            assert!(validate_topic_name(bad).is_err(), "{bad:?} should be rejected");
        }
        for good in ["a", "~", "~/a", "/a/b_c", "{node}/x", "_hidden"] {
            validate_topic_name(good).unwrap();
        }
        assert!(validate_namespace("rig2").is_err());
        assert!(validate_namespace("/rig2/").is_err());
        assert!(validate_namespace("/2rig").is_err());
        assert!(validate_namespace("/ri-g").is_err());
        validate_namespace("/").unwrap();
        validate_namespace("/a/b").unwrap();
        assert!(validate_node_name("9lives").is_err());
        assert!(validate_node_name("a.b").is_err());
        let id = ident(&[]);
        // As in rcl: "{ns}/x" in the root namespace expands to "//x", which is then invalid.
        let e = id.resolve_topic("{ns}/x").unwrap_err().to_string();
        assert!(e.contains("`//x`") && e.contains("'//'"), "{e}");
        let e = id.resolve_topic("{bogus}/x").unwrap_err().to_string();
        assert!(e.contains("unknown substitution {bogus}"), "{e}");
    }

    #[test]
    fn default_namespace_forms() {
        let (args, _) = RosArgs::parse(["p"]).unwrap();
        assert_eq!(NodeIdentity::new("n", "", &args).unwrap().namespace, "/");
        assert_eq!(NodeIdentity::new("n", "rig", &args).unwrap().namespace, "/rig");
        assert!(NodeIdentity::new("n-1", "/", &args).is_err());
    }
}
