//! The .msg files and the Rust types agree field by field (names, order, types, constants), and
//! every field of a seat_msgs .msg carries a comment (unit and sign convention) right above it.
//! A tool-free check: `rosidl_idl.rs` repeats it with ROS 2's own parser.

use seat_msgs::desc::MsgDesc;
use std::path::PathBuf;

#[derive(Debug, PartialEq)]
enum Line {
    Field { ty: String, name: String },
    Const { ty: String, name: String, value: String },
}

/// Minimal .msg parser: `TYPE NAME`, `TYPE NAME DEFAULT`, `TYPE NAME = VALUE`; `#` comments.
/// Returns each item with whether a comment line (or trailing comment) documents it.
fn parse_msg(text: &str, pkg: &str) -> Vec<(Line, bool)> {
    let mut out = Vec::new();
    let mut prev_comment = false;
    for raw in text.lines() {
        let (code, comment) = match raw.find('#') {
            Some(i) => (&raw[..i], true),
            None => (raw, false),
        };
        let code = code.trim();
        if code.is_empty() {
            // A comment line documents the next item; a blank line breaks the link.
            prev_comment = comment;
            continue;
        }
        let documented = prev_comment || comment;
        prev_comment = false;
        let qualify = |t: &str| -> String {
            if t.contains('/') {
                let mut p = t.splitn(2, '/');
                format!("{}/{}", p.next().unwrap(), p.next().unwrap())
            } else if t.chars().next().unwrap().is_uppercase() {
                format!("{pkg}/{t}")
            } else {
                t.to_string()
            }
        };
        if let Some(eq) = code.find('=') {
            let (lhs, value) = (code[..eq].trim(), code[eq + 1..].trim());
            let mut it = lhs.split_whitespace();
            let ty = qualify(it.next().unwrap());
            let name = it.next().unwrap().to_string();
            out.push((Line::Const { ty, name, value: value.to_string() }, documented));
        } else {
            let mut it = code.split_whitespace();
            let ty = qualify(it.next().unwrap());
            let name = it.next().unwrap().to_string();
            // A default value (`float64 w 1` in geometry_msgs/Quaternion) is not a field's type
            // or name; seat_msgs uses none (`every_msg_file_matches_its_rust_type`).
            assert!(pkg != "seat_msgs" || it.next().is_none(), "default values are not used in seat_msgs: {raw}");
            out.push((Line::Field { ty, name }, documented));
        }
    }
    out
}

fn expected(d: &MsgDesc) -> Vec<Line> {
    let mut v: Vec<Line> =
        d.constants.iter().map(|c| Line::Const { ty: c.ty.msg_name(), name: c.name.into(), value: c.value.into() }).collect();
    v.extend(d.fields.iter().map(|f| Line::Field { ty: f.ty.msg_name(), name: f.name.into() }));
    v
}

fn msg_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("msg")
}

#[test]
fn every_msg_file_matches_its_rust_type() {
    for d in seat_msgs::seat_msgs_types() {
        let path = msg_dir().join(format!("{}.msg", d.name));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        // The embedded definition (MCAP schemas) is the file itself.
        assert_eq!(d.definition, text, "{}", d.name);
        let mut parsed = parse_msg(&text, "seat_msgs");
        // Constants first in our descriptors; in the file they may sit anywhere.
        parsed.sort_by_key(|(l, _)| !matches!(l, Line::Const { .. }));
        let lines: Vec<Line> = parsed.into_iter().map(|(l, _)| l).collect();
        assert_eq!(lines, expected(d), "{} differs from its .msg", d.name);
    }
}

#[test]
fn every_field_is_documented() {
    for d in seat_msgs::seat_msgs_types() {
        let text = d.definition;
        for (line, documented) in parse_msg(text, "seat_msgs") {
            if let Line::Field { name, .. } = &line {
                assert!(documented, "{}.{name} has no comment (unit, sign convention)", d.name);
            }
        }
    }
}

#[test]
fn every_msg_file_has_a_rust_type() {
    let mut files: Vec<String> = std::fs::read_dir(msg_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".msg"))
        .map(|n| n.trim_end_matches(".msg").to_string())
        .collect();
    files.sort();
    let mut types: Vec<String> = seat_msgs::seat_msgs_types().iter().map(|d| d.name.to_string()).collect();
    types.sort();
    assert_eq!(files, types);
    // And CMakeLists.txt generates every one of them (colcon would silently skip a forgotten file).
    let cmake = std::fs::read_to_string(msg_dir().join("../CMakeLists.txt")).unwrap();
    for f in files {
        assert!(cmake.contains(&format!("\"msg/{f}.msg\"")), "CMakeLists.txt misses msg/{f}.msg");
    }
}

/// The standard types' definitions are ROS's own Jazzy files, vendored verbatim under
/// `msgs/ros/<pkg>/msg/` (they go into the MCAP schemas as rosbag2 would read them from an
/// installed ROS 2), and each describes exactly the fields and constants of its Rust struct:
/// names, order, types (`byte` included: DiagnosticStatus's level).
#[test]
fn ros_dependency_definitions_are_the_vendored_files_and_parse_to_their_rust_fields() {
    let ros_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("ros");
    let mut types = vec![seat_msgs::Header::desc_ref(), seat_msgs::Time::desc_ref(), seat_msgs::Clock::desc_ref()];
    types.extend(seat_msgs::sensor_types());
    types.push(seat_msgs::diagnostic_msgs::DiagnosticArray::desc_ref());
    types.push(seat_msgs::diagnostic_msgs::DiagnosticStatus::desc_ref());
    types.push(seat_msgs::diagnostic_msgs::KeyValue::desc_ref());
    let mut files = Vec::new();
    for d in types {
        let path = ros_dir.join(d.package).join("msg").join(format!("{}.msg", d.name));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(d.definition, text, "{} is not its vendored file", d.full_name());
        let mut parsed = parse_msg(&text, d.package);
        parsed.sort_by_key(|(l, _)| !matches!(l, Line::Const { .. }));
        let lines: Vec<Line> = parsed.into_iter().map(|(l, _)| l).collect();
        assert_eq!(lines, expected(d), "{}", d.full_name());
        files.push(format!("{}/msg/{}.msg", d.package, d.name));
    }
    // Every vendored file is one of those types (no stale copy).
    let mut on_disk: Vec<String> = Vec::new();
    for pkg in std::fs::read_dir(&ros_dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_dir()) {
        for f in std::fs::read_dir(pkg.join("msg")).unwrap() {
            let f = f.unwrap().path();
            on_disk.push(format!("{}/msg/{}", pkg.file_name().unwrap().to_string_lossy(), f.file_name().unwrap().to_string_lossy()));
        }
    }
    files.sort();
    files.dedup();
    on_disk.sort();
    assert_eq!(on_disk, files);
}

#[test]
fn parser_catches_a_drift() {
    // The check above can fail: a renamed or retyped field is a difference.
    let d = seat_msgs::SegmentPeak::desc_ref();
    let drifted = d.definition.replace("float64 time", "float32 time");
    let lines: Vec<Line> = parse_msg(&drifted, "seat_msgs").into_iter().map(|(l, _)| l).collect();
    assert_ne!(lines, expected(d));
}

trait DescRef {
    fn desc_ref() -> &'static MsgDesc;
}
impl<T: seat_msgs::RosMsg> DescRef for T {
    fn desc_ref() -> &'static MsgDesc {
        T::desc()
    }
}
