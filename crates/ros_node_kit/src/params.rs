//! Parameter overrides: `--params-file` YAML and `-p`, typed the way rcl_yaml_param_parser does.
//!
//! * Scalars: quoted or tagged `!!str` → string; else `true/false/yes/no/on/off/y/n` (three
//!   casings) → bool; `strtoll(…, 0)` → integer (so `0x10`, `010` work); `strtod` or `.inf`/`.nan`
//!   → double; anything else → string (even `null`: rcl has no null parameter).
//! * Sequences: all elements of one type → that array type; mixed or empty → error.
//! * Files: `NODE: ros__parameters: {...}`, where NODE is `/**`, `name`, `/ns/name`,
//!   `/**/name`, `/*/name` or nested maps (`rig2: talker: ros__parameters:`); nested parameter
//!   maps flatten to dotted names. A NODE without a leading `/` is in the root namespace (rclcpp
//!   prefixes `/`), so `talker:` does *not* match `/rig2/talker`: write `/**/talker` for that.
//! * Precedence: files in argv order (within a file, later entries win), then every `-p` in
//!   argv order. (rcl merges `-p` into the same table as the files, so a node-specific file
//!   entry seen after `/**` could beat a plain `-p`; here `-p` always wins.)

use std::path::Path;

use crate::args::RosArgs;
use crate::names::NodeIdentity;
pub use crate::syntax::{node_pattern_matches, validate_node_pattern};
pub use crate::yaml::parse_yaml_value;
use crate::yaml::{kind_name, parse_tree, value_of, Node};
use ros2_client::ParameterValue;

/// A bad parameter source or value; names the file (or `-p`), the key and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    #[error("params file {file}: cannot read: {why}")]
    Read { file: String, why: String },
    /// The file as a whole is refused: its size, its encoding, its YAML, its nesting, an alias.
    #[error("params file {file}: {why}")]
    File { file: String, why: String },
    #[error("params file {file}: line {line}: key `{key}`: {why}")]
    Yaml { file: String, line: usize, key: String, why: String },
    #[error("parameter `{name}`: expected {expected}, got {got}")]
    Type { name: String, expected: &'static str, got: String },
    #[error("parameter `{name}` is not set (no default, not in params files or -p)")]
    Missing { name: String },
}

// ----- params files -----

/// One `NODE: ros__parameters:` section: the node key and its flattened parameters in order.
pub type NodeSection = (String, Vec<(String, ParameterValue)>);

/// Parses a params file's text; `source` names it in errors.
pub fn parse_params_yaml(text: &str, source: &str) -> Result<Vec<NodeSection>, ParamError> {
    let err = |line: usize, key: &str, why: String| ParamError::Yaml { file: source.to_owned(), line, key: key.to_owned(), why };
    let docs = parse_tree(text).map_err(|(line, why)| ParamError::File { file: source.to_owned(), why: format!("line {line}: {why}") })?;
    let mut sections = Vec::new();
    for doc in &docs {
        match doc {
            Node::Map { .. } => walk_node_level(doc, "", &mut sections, &err)?,
            // An empty file is an empty document: nothing to apply.
            Node::Scalar { text, quoted: false, .. } if text.is_empty() => {}
            other => return Err(err(other.line(), "", "top level must be a map of node names".into())),
        }
    }
    Ok(sections)
}

type ErrFn<'a> = dyn Fn(usize, &str, String) -> ParamError + 'a;

fn key_text<'n>(k: &'n Node, err: &ErrFn, ctx: &str) -> Result<&'n str, ParamError> {
    match k {
        Node::Scalar { text, .. } if !text.is_empty() => Ok(text),
        other => Err(err(other.line(), ctx, "keys must be non-empty scalars".into())),
    }
}

fn walk_node_level(map: &Node, ns: &str, out: &mut Vec<NodeSection>, err: &ErrFn) -> Result<(), ParamError> {
    let Node::Map { entries, .. } = map else { unreachable!() };
    for (k, v) in entries {
        let key = key_text(k, err, ns)?;
        if key == "ros__parameters" {
            if ns.is_empty() {
                return Err(err(k.line(), key, "there is no node name before ros__parameters".into()));
            }
            validate_node_pattern(ns).map_err(|why| err(k.line(), ns, why))?;
            let mut params = Vec::new();
            match v {
                Node::Map { .. } => flatten(v, "", &mut params, err)?,
                Node::Scalar { text, quoted: false, .. } if text.is_empty() => {}
                other => return Err(err(other.line(), ns, "ros__parameters must be a map".into())),
            }
            out.push((ns.to_owned(), params));
        } else {
            // Not yet at ros__parameters: the key is (part of) the node's name.
            let path = if ns.is_empty() || ns.ends_with('/') { format!("{ns}{key}") } else { format!("{ns}/{key}") };
            match v {
                Node::Map { .. } => walk_node_level(v, &path, out, err)?,
                other => {
                    return Err(err(
                        other.line(),
                        &path,
                        "expected a map holding ros__parameters (a value cannot come before ros__parameters)".into(),
                    ))
                }
            }
        }
    }
    Ok(())
}

fn flatten(map: &Node, prefix: &str, out: &mut Vec<(String, ParameterValue)>, err: &ErrFn) -> Result<(), ParamError> {
    let Node::Map { entries, .. } = map else { unreachable!() };
    for (k, v) in entries {
        let key = key_text(k, err, prefix)?;
        let name = if prefix.is_empty() { key.to_owned() } else { format!("{prefix}.{key}") };
        match v {
            Node::Map { .. } => flatten(v, &name, out, err)?,
            _ => {
                let value = value_of(v).map_err(|why| err(v.line(), &name, why))?;
                upsert(out, &name, value);
            }
        }
    }
    Ok(())
}

fn upsert(list: &mut Vec<(String, ParameterValue)>, name: &str, value: ParameterValue) {
    match list.iter_mut().find(|(n, _)| n == name) {
        Some(slot) => slot.1 = value,
        None => list.push((name.to_owned(), value)),
    }
}

/// The largest params file read: 1 MiB (a node's parameters are a few KiB). Memory follows the
/// number of values, not the bytes: a 4 MiB file of one-digit array elements (2 million values)
/// took a plant to 339 MB of RSS; at 1 MiB the worst case is about a quarter of that.
pub const MAX_PARAMS_FILE_BYTES: u64 = 1 << 20;

/// Reads and parses one params file: at most [`MAX_PARAMS_FILE_BYTES`] (refused by its size
/// before reading; a FIFO or device by reading one byte past it), UTF-8 (invalid bytes refused
/// naming line, column and byte offset; a byte-order mark dropped; CRLF read).
pub fn load_params_file(path: &Path) -> Result<Vec<NodeSection>, ParamError> {
    let file = path.display().to_string();
    let text = read_bounded(path, MAX_PARAMS_FILE_BYTES).map_err(|e| match e {
        Bounded::Io(why) => ParamError::Read { file: file.clone(), why },
        Bounded::Refused(why) => ParamError::File { file: file.clone(), why },
    })?;
    parse_params_yaml(&text, &file)
}

enum Bounded {
    Io(String),
    Refused(String),
}

/// The file's text, without a UTF-8 byte-order mark, if it is at most `limit` bytes of UTF-8.
fn read_bounded(path: &Path, limit: u64) -> Result<String, Bounded> {
    use std::io::Read;
    let io = |e: std::io::Error| Bounded::Io(e.to_string());
    let f = std::fs::File::open(path).map_err(io)?;
    let too_large = |size: u64| {
        Bounded::Refused(format!("{size} bytes is larger than the limit of {limit} bytes ({} MiB); refused before reading", limit >> 20))
    };
    let size = f.metadata().map_err(io)?.len();
    if size > limit {
        return Err(too_large(size));
    }
    let mut bytes = Vec::with_capacity(size as usize);
    f.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    let bom = if bytes.starts_with(b"\xEF\xBB\xBF") { 3 } else { 0 };
    match String::from_utf8(bytes) {
        Ok(mut text) => {
            text.drain(..bom);
            Ok(text)
        }
        Err(e) => {
            let offset = e.utf8_error().valid_up_to();
            let before = &e.as_bytes()[..offset];
            let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
            let column = 1 + before.iter().rev().take_while(|&&b| b != b'\n').count();
            Err(Bounded::Refused(format!(
                "line {line}, column {column} (byte offset {offset}): invalid UTF-8 (the file must be UTF-8 text)"
            )))
        }
    }
}

/// The node's parameter overrides: params files in order, then `-p` (see module doc).
/// `defaults` come first, so a node's declared defaults keep their order and are overridden.
pub fn resolve_parameters(
    args: &RosArgs,
    node: &NodeIdentity,
    defaults: &[(&str, ParameterValue)],
) -> Result<Vec<(String, ParameterValue)>, ParamError> {
    let fqn = node.fully_qualified_name();
    let mut out: Vec<(String, ParameterValue)> = defaults.iter().map(|(n, v)| (n.to_string(), v.clone())).collect();
    for path in &args.params_files {
        for (key, params) in load_params_file(path)? {
            if node_pattern_matches(&key, &fqn) {
                for (n, v) in params {
                    upsert(&mut out, &n, v);
                }
            }
        }
    }
    for p in &args.params {
        if p.node.iter().all(|pat| node_pattern_matches(pat, &fqn)) {
            upsert(&mut out, &p.name, p.value.clone());
        }
    }
    Ok(out)
}

/// Looks a parameter up by name.
pub fn get<'a>(params: &'a [(String, ParameterValue)], name: &str) -> Option<&'a ParameterValue> {
    params.iter().find(|(n, _)| n == name).map(|(_, v)| v)
}

fn describe(v: &ParameterValue) -> String {
    match v {
        ParameterValue::Boolean(b) => format!("bool {b}"),
        ParameterValue::Integer(i) => format!("integer {i}"),
        ParameterValue::Double(d) => format!("double {d}"),
        ParameterValue::String(s) => format!("string {s:?}"),
        other => kind_name(other).to_owned(),
    }
}

/// A double; an integer is accepted too (`-p rate:=5` types as integer in rcl).
pub fn as_f64(name: &str, v: &ParameterValue) -> Result<f64, ParamError> {
    match v {
        ParameterValue::Double(d) => Ok(*d),
        ParameterValue::Integer(i) if i.unsigned_abs() <= (1u64 << 53) => Ok(*i as f64),
        other => Err(ParamError::Type { name: name.into(), expected: "a double (e.g. 5.0)", got: describe(other) }),
    }
}

pub fn as_i64(name: &str, v: &ParameterValue) -> Result<i64, ParamError> {
    match v {
        ParameterValue::Integer(i) => Ok(*i),
        other => Err(ParamError::Type { name: name.into(), expected: "an integer", got: describe(other) }),
    }
}

pub fn as_bool(name: &str, v: &ParameterValue) -> Result<bool, ParamError> {
    match v {
        ParameterValue::Boolean(b) => Ok(*b),
        other => Err(ParamError::Type { name: name.into(), expected: "a bool (true/false)", got: describe(other) }),
    }
}

pub fn as_string(name: &str, v: &ParameterValue) -> Result<String, ParamError> {
    match v {
        ParameterValue::String(s) => Ok(s.clone()),
        other => Err(ParamError::Type { name: name.into(), expected: "a string", got: describe(other) }),
    }
}

/// `get` + `as_f64`, failing with [`ParamError::Missing`] when absent.
pub fn get_f64(params: &[(String, ParameterValue)], name: &str) -> Result<f64, ParamError> {
    as_f64(name, get(params, name).ok_or_else(|| ParamError::Missing { name: name.into() })?)
}

/// JSON form of a value (for start-up reports); NaN/inf become strings since JSON has none.
pub fn to_json(v: &ParameterValue) -> serde_json::Value {
    use serde_json::Value as J;
    let num = |d: f64| serde_json::Number::from_f64(d).map(J::Number).unwrap_or_else(|| J::String(d.to_string()));
    match v {
        ParameterValue::NotSet => J::Null,
        ParameterValue::Boolean(b) => J::Bool(*b),
        ParameterValue::Integer(i) => J::from(*i),
        ParameterValue::Double(d) => num(*d),
        ParameterValue::String(s) => J::String(s.clone()),
        ParameterValue::ByteArray(b) => J::from(b.clone()),
        ParameterValue::BooleanArray(b) => J::from(b.clone()),
        ParameterValue::IntegerArray(a) => J::from(a.clone()),
        ParameterValue::DoubleArray(a) => J::Array(a.iter().map(|d| num(*d)).collect()),
        ParameterValue::StringArray(a) => J::from(a.clone()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ParameterValue::*;

    #[test]
    fn scalar_typing_like_rcl() {
        let t = |s: &str| parse_yaml_value(s).unwrap();
        assert_eq!(t("true"), Boolean(true));
        assert_eq!(t("Yes"), Boolean(true));
        assert_eq!(t("y"), Boolean(true));
        assert_eq!(t("OFF"), Boolean(false));
        assert_eq!(t("tRUE"), String("tRUE".into()));
        assert_eq!(t("42"), Integer(42));
        assert_eq!(t("-7"), Integer(-7));
        assert_eq!(t("0x10"), Integer(16));
        assert_eq!(t("010"), Integer(8));
        assert_eq!(t("9223372036854775807"), Integer(i64::MAX));
        assert_eq!(t("9223372036854775808"), Double(9223372036854775808.0));
        assert_eq!(t("5.0"), Double(5.0));
        assert_eq!(t("1e3"), Double(1000.0));
        assert_eq!(t(".5"), Double(0.5));
        assert_eq!(t("-.inf"), Double(f64::NEG_INFINITY));
        assert!(matches!(t(".nan"), Double(d) if d.is_nan()));
        assert_eq!(t("1e999"), String("1e999".into()));
        assert_eq!(t("'true'"), String("true".into()));
        assert_eq!(t("\"5\""), String("5".into()));
        assert_eq!(t("!!str 5"), String("5".into()));
        assert_eq!(t("null"), String("null".into()));
        assert_eq!(t("hello world"), String("hello world".into()));
        assert_eq!(t("''"), String(std::string::String::new()));
        assert_eq!(t("[true, no]"), BooleanArray(vec![true, false]));
        assert_eq!(t("[1, 0x2]"), IntegerArray(vec![1, 2]));
        assert_eq!(t("[1.0, 2.5]"), DoubleArray(vec![1.0, 2.5]));
        assert_eq!(t("[a, 'b']"), StringArray(vec!["a".into(), "b".into()]));
        assert!(parse_yaml_value("[]").unwrap_err().contains("empty sequence"));
        assert!(parse_yaml_value("[1, a]").unwrap_err().contains("same type"));
        assert!(parse_yaml_value("[[1]]").unwrap_err().contains("scalars"));
        assert!(parse_yaml_value("").is_err());
        assert!(parse_yaml_value("[1,").unwrap_err().contains("not valid YAML"));
    }

    const FILE: &str = r#"
/**:
  ros__parameters:
    rate: 10
    mode: all
talker:
  ros__parameters:
    only_root: true
/rig2/talker:
  ros__parameters:
    gains:
      kp: 1.5
      inner: {ki: 2}
    names: [a, b]
/**/talker:
  ros__parameters:
    deep: 1
/*/talker:
  ros__parameters:
    one_level: 1
/*/*/talker:
  ros__parameters:
    two_levels: 1
rig2:
  listener:
    ros__parameters:
      nested_ns: yes
/rig2/other:
  ros__parameters:
    rate: 99
"#;

    #[test]
    fn file_forms_nesting_and_sections() {
        let s = parse_params_yaml(FILE, "f.yaml").unwrap();
        let keys: Vec<&str> = s.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["/**", "talker", "/rig2/talker", "/**/talker", "/*/talker", "/*/*/talker", "rig2/listener", "/rig2/other"]);
        assert_eq!(
            s[2].1,
            vec![
                ("gains.kp".to_string(), Double(1.5)),
                ("gains.inner.ki".to_string(), Integer(2)),
                ("names".to_string(), StringArray(vec!["a".into(), "b".into()])),
            ]
        );
        assert_eq!(s[6].1, vec![("nested_ns".to_string(), Boolean(true))]);
    }

    #[test]
    fn wildcard_matching() {
        assert!(node_pattern_matches("/**", "/talker"));
        assert!(node_pattern_matches("/**", "/a/b/talker"));
        assert!(node_pattern_matches("talker", "/talker"));
        assert!(!node_pattern_matches("talker", "/rig2/talker"));
        assert!(node_pattern_matches("/rig2/talker", "/rig2/talker"));
        assert!(!node_pattern_matches("/rig2/talker", "/rig3/talker"));
        assert!(node_pattern_matches("/**/talker", "/talker"));
        assert!(node_pattern_matches("/**/talker", "/a/b/talker"));
        assert!(!node_pattern_matches("/**/talker", "/a/b/listener"));
        assert!(node_pattern_matches("/*/talker", "/rig2/talker"));
        assert!(!node_pattern_matches("/*/talker", "/talker"));
        assert!(!node_pattern_matches("/*/talker", "/a/b/talker"));
        assert!(node_pattern_matches("/rig2/*", "/rig2/x"));
        assert!(node_pattern_matches("rig2/listener", "/rig2/listener"));
    }

    fn tmp_file(name: &str, text: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("ros_node_kit_test_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    fn resolve(argv: &[&str]) -> Vec<(std::string::String, ParameterValue)> {
        let (args, _) = RosArgs::parse(argv.iter().copied()).unwrap();
        let id = NodeIdentity::new("talker", "/", &args).unwrap();
        resolve_parameters(&args, &id, &[("rate", Double(1.0)), ("untouched", Integer(7))]).unwrap()
    }

    #[test]
    fn precedence_and_selection() {
        let f1 = tmp_file("p1.yaml", FILE);
        let f2 = tmp_file("p2.yaml", "/rig2/talker:\n  ros__parameters:\n    rate: 20.0\n    mode: two\n");
        let (f1, f2) = (f1.to_str().unwrap(), f2.to_str().unwrap());
        let p = resolve(&["p", "--ros-args", "-r", "__ns:=/rig2", "--params-file", f1, "--params-file", f2]);
        assert_eq!(get(&p, "untouched"), Some(&Integer(7)));
        assert_eq!(get(&p, "rate"), Some(&Double(20.0)), "second file beats first");
        assert_eq!(get(&p, "mode"), Some(&String("two".into())));
        assert_eq!(get(&p, "gains.inner.ki"), Some(&Integer(2)));
        assert_eq!(get(&p, "deep"), Some(&Integer(1)));
        assert_eq!(get(&p, "one_level"), Some(&Integer(1)));
        assert_eq!(get(&p, "two_levels"), None);
        assert_eq!(get(&p, "only_root"), None, "bare `talker:` is the root namespace only");
        assert_eq!(get(&p, "nested_ns"), None);
        // -p beats every file; node-targeted -p only for matching nodes; later -p wins.
        let p = resolve(&[
            "p",
            "--ros-args",
            "-r",
            "__ns:=/rig2",
            "--params-file",
            f1,
            "-p",
            "rate:=5.0",
            "-p",
            "other:mode:=x",
            "-p",
            "/**/talker:deep:=2",
            "-p",
            "deep:=3",
            "--params-file",
            f2,
        ]);
        assert_eq!(get(&p, "rate"), Some(&Double(5.0)));
        assert_eq!(get(&p, "mode"), Some(&String("two".into())));
        assert_eq!(get(&p, "deep"), Some(&Integer(3)));
        // Root namespace: bare name matches, /*/talker does not.
        let p = resolve(&["p", "--ros-args", "--params-file", f1]);
        assert_eq!(get(&p, "only_root"), Some(&Boolean(true)));
        assert_eq!(get(&p, "one_level"), None);
        assert_eq!(get(&p, "rate"), Some(&Integer(10)));
    }

    #[test]
    fn file_errors_name_file_key_and_why() {
        let e = |t: &str| parse_params_yaml(t, "bad.yaml").unwrap_err().to_string();
        let m = e("/**:\n  ros__parameters:\n    a: [1, 2.0]\n");
        assert!(m.contains("bad.yaml") && m.contains("line 3") && m.contains("`a`") && m.contains("same type"), "{m}");
        let m = e("/**:\n  ros__parameters:\n    g:\n      b: []\n");
        assert!(m.contains("`g.b`") && m.contains("empty sequence"), "{m}");
        let m = e("talker:\n  rate: 5\n");
        assert!(m.contains("`talker/rate`") && m.contains("before ros__parameters"), "{m}");
        let m = e("ros__parameters:\n  a: 1\n");
        assert!(m.contains("no node name"), "{m}");
        let m = e("/bad-name:\n  ros__parameters:\n    a: 1\n");
        assert!(m.contains("`/bad-name`") && m.contains("not allowed"), "{m}");
        let m = e("/**:\n  ros__parameters:\n    a: &x 1\n    b: *x\n");
        assert!(m.contains("line 4: alias *x") && m.contains("aliases are not allowed"), "{m}");
        let m = e("/**:\n  ros__parameters:\n    a:\n");
        assert!(m.contains("`a`") && m.contains("no value"), "{m}");
        let m = e("- 1\n- 2\n");
        assert!(m.contains("top level must be a map"), "{m}");
        let m = e("/**: [unclosed\n");
        assert!(m.contains("not valid YAML"), "{m}");
        let missing = load_params_file(Path::new("/nonexistent/x.yaml")).unwrap_err().to_string();
        assert!(missing.contains("/nonexistent/x.yaml") && missing.contains("cannot read"), "{missing}");
        assert!(parse_params_yaml("", "empty.yaml").unwrap().is_empty());
    }

    #[test]
    fn typed_getters() {
        assert_eq!(as_f64("rate", &Integer(5)).unwrap(), 5.0);
        assert_eq!(as_f64("rate", &Double(2.5)).unwrap(), 2.5);
        let e = as_f64("rate", &String("fast".into())).unwrap_err().to_string();
        assert_eq!(e, "parameter `rate`: expected a double (e.g. 5.0), got string \"fast\"");
        assert_eq!(as_i64("n", &Integer(3)).unwrap(), 3);
        assert!(as_i64("n", &Double(3.0)).unwrap_err().to_string().contains("expected an integer, got double 3"));
        assert!(as_bool("b", &Boolean(true)).unwrap());
        assert!(as_bool("b", &Integer(1)).is_err());
        assert_eq!(as_string("s", &String("x".into())).unwrap(), "x");
        let p = vec![("rate".to_string(), Double(4.0))];
        assert_eq!(get_f64(&p, "rate").unwrap(), 4.0);
        assert!(get_f64(&p, "nope").unwrap_err().to_string().contains("`nope` is not set"));
        assert_eq!(to_json(&DoubleArray(vec![1.0, f64::NAN])), serde_json::json!([1.0, "NaN"]));
    }

    fn load_err(name: &str, bytes: &[u8]) -> (std::string::String, std::string::String) {
        let p = tmp_file(name, "");
        std::fs::write(&p, bytes).unwrap();
        let t = std::time::Instant::now();
        let e = load_params_file(&p).unwrap_err().to_string();
        assert!(t.elapsed().as_secs_f64() < 1.0, "{name}: {:?}", t.elapsed());
        (e, p.display().to_string())
    }

    #[test]
    fn hostile_alias_bomb_is_refused_at_the_first_alias() {
        let bomb = "/**:\n  ros__parameters:\n    a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n    b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n    c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\n";
        let (e, f) = load_err("bomb.yaml", bomb.as_bytes());
        assert_eq!(e, format!("params file {f}: line 4: alias *a: YAML aliases are not allowed in parameter files (as in rcl)"));
        // A scalar alias and a merge key too.
        let (e, _) = load_err("alias.yaml", b"/**:\n  ros__parameters:\n    x: &x 1.0\n    y: *x\n");
        assert!(e.contains("line 4: alias *x"), "{e}");
        let (e, _) = load_err("merge.yaml", b"base: &b {ros__parameters: {x: 1}}\n/**:\n  <<: *b\n");
        assert!(e.contains("line 3: alias *b"), "{e}");
    }

    #[test]
    fn hostile_deep_nesting_is_refused_by_depth_without_recursing() {
        for (name, text, line) in [
            ("block.yaml", format!("/**:\n  ros__parameters:\n    x:\n      {}1\n", "- ".repeat(400_000)), 4),
            ("flow.yaml", format!("/**:\n  ros__parameters:\n    x: {}1{}\n", "[".repeat(200), "]".repeat(200)), 3),
            ("maps.yaml", format!("/**:\n  ros__parameters:\n    x: {}1{}\n", "{a: ".repeat(100), "}".repeat(100)), 3),
            (
                "indent.yaml",
                (0..70).map(|i| format!("{}a{i}:\n", " ".repeat(i))).collect::<std::string::String>() + &" ".repeat(70) + "x: 1\n",
                65,
            ),
        ] {
            let (e, f) = load_err(name, text.as_bytes());
            assert_eq!(
                e,
                format!("params file {f}: line {line}: maps and sequences nested deeper than allowed: at most 64 levels"),
                "{name}"
            );
        }
        // 64 levels are read: the nested names flatten to a dotted name.
        let text: std::string::String =
            (0..61).map(|i| format!("{}a{i}:\n", " ".repeat(i))).collect::<std::string::String>() + &" ".repeat(61) + "x: 1\n";
        let p = tmp_file(
            "deep_ok.yaml",
            &format!("/**:\n ros__parameters:\n{}", text.lines().map(|l| format!("  {l}\n")).collect::<std::string::String>()),
        );
        let s = load_params_file(&p).unwrap();
        assert!(s[0].1[0].0.ends_with("a60.x"), "{:?}", s[0].1[0].0);
    }

    #[test]
    fn hostile_size_utf8_bom_and_crlf() {
        let p = tmp_file("huge.yaml", "");
        std::fs::File::options().write(true).open(&p).unwrap().set_len(1 << 30).unwrap();
        let t = std::time::Instant::now();
        let e = load_params_file(&p).unwrap_err().to_string();
        std::fs::remove_file(&p).unwrap();
        assert!(t.elapsed().as_millis() < 100, "{:?}", t.elapsed());
        assert_eq!(
            e,
            format!(
                "params file {}: 1073741824 bytes is larger than the limit of 1048576 bytes (1 MiB); refused before reading",
                p.display()
            )
        );
        let (e, f) = load_err("latin1.yaml", b"/**:\n  ros__parameters:\n    name: caf\xe9\n");
        assert_eq!(e, format!("params file {f}: line 3, column 14 (byte offset 37): invalid UTF-8 (the file must be UTF-8 text)"));
        let p = tmp_file("bom.yaml", "");
        std::fs::write(&p, b"\xEF\xBB\xBF/**:\r\n  ros__parameters:\r\n    rate: 5.0\r\n    name: \"a b\"\r\n").unwrap();
        assert_eq!(
            load_params_file(&p).unwrap(),
            vec![("/**".to_string(), vec![("rate".to_string(), Double(5.0)), ("name".to_string(), String("a b".into()))])]
        );
    }
}
