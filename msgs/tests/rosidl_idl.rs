//! ROS 2's own interface tooling accepts the package, and what it makes of the .msg files equals
//! the Rust types: `rosidl translate --to idl` (Debian `rosidl-tools` / `python3-rosidl`, the
//! parser colcon uses) must translate every .msg, and the IDL structs' members and constants must
//! equal the descriptors of the Rust structs, in order and type.
//!
//! Needs the `rosidl` command (tests/apt.d/msgs.txt installs it); without it the test fails,
//! because a skipped agreement check would prove nothing.

use seat_msgs::desc::MsgDesc;
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Debug, Default, PartialEq)]
struct IdlStruct {
    members: Vec<(String, String)>,           // (idl type, name)
    constants: Vec<(String, String, String)>, // (idl type, name, value)
}

/// Parses what rosidl_adapter's msg.idl.em emits: `module pkg { module msg { module
/// T_Constants { const uint8 A = 0; }; struct T { <annotations> type name; ... }; }; };`.
fn parse_idl(text: &str, type_name: &str) -> IdlStruct {
    let mut out = IdlStruct::default();
    let mut in_struct = false;
    let mut in_consts = false;
    for raw in text.lines() {
        let l = raw.trim();
        if l.starts_with(&format!("struct {type_name} ")) {
            in_struct = true;
            continue;
        }
        if l.starts_with(&format!("module {type_name}_Constants ")) {
            in_consts = true;
            continue;
        }
        if l == "};" {
            in_struct = false;
            in_consts = false;
            continue;
        }
        // Annotations (@verbatim, @unit, @default) and their continuation lines ("text" "\n").
        if l.is_empty() || l.starts_with('@') || l.starts_with('"') || l.starts_with("//") {
            continue;
        }
        if in_consts {
            let l = l.strip_prefix("const ").expect(l).trim_end_matches(';');
            let (lhs, value) = l.split_once('=').unwrap();
            let (ty, name) = lhs.trim().rsplit_once(' ').unwrap();
            out.constants.push((ty.into(), name.into(), value.trim().into()));
        } else if in_struct {
            let l = l.strip_suffix(';').unwrap_or_else(|| panic!("unexpected IDL line in {type_name}: {raw}"));
            let (ty, name) = l.rsplit_once(' ').unwrap();
            out.members.push((ty.trim().into(), name.into()));
        }
    }
    out
}

fn expected(d: &MsgDesc) -> IdlStruct {
    IdlStruct {
        members: d.fields.iter().map(|f| (f.ty.idl_name(), f.name.to_string())).collect(),
        constants: d.constants.iter().map(|c| (c.ty.idl_name(), c.name.to_string(), c.value.to_string())).collect(),
    }
}

fn translate(pkg_dir: &Path, pkg: &str, files: &[String], out: &Path) {
    let res = Command::new("rosidl")
        .current_dir(pkg_dir)
        .args(["translate", "--to", "idl", "-o"])
        .arg(out)
        .arg(pkg)
        .args(files)
        .output()
        .expect("`rosidl` not found: install rosidl-tools python3-rosidl (tests/apt.d/msgs.txt)");
    assert!(res.status.success(), "rosidl translate rejected {pkg} {files:?}:\n{}", String::from_utf8_lossy(&res.stderr));
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("seat_msgs_idl_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn rosidl_translates_every_msg_and_agrees_with_the_rust_types() {
    let pkg_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let types = seat_msgs::seat_msgs_types();
    let files: Vec<String> = types.iter().map(|d| format!("msg/{}.msg", d.name)).collect();
    let out = tmp("seat");
    translate(&pkg_dir, "seat_msgs", &files, &out);
    for d in types {
        let idl = std::fs::read_to_string(out.join(format!("msg/{}.idl", d.name))).unwrap();
        assert_eq!(parse_idl(&idl, d.name), expected(d), "{}: IDL differs from the Rust type", d.name);
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn rosidl_accepts_the_embedded_ros_definitions() {
    // Header, Time, Clock: the .msg text we embed in MCAP schemas must be what ROS would parse into
    // the Rust struct's fields.
    for d in [seat_msgs::Header::desc_ref(), seat_msgs::Time::desc_ref(), seat_msgs::Clock::desc_ref()] {
        let pkg_dir = tmp(d.package);
        std::fs::create_dir_all(pkg_dir.join("msg")).unwrap();
        std::fs::write(pkg_dir.join(format!("msg/{}.msg", d.name)), d.definition).unwrap();
        let out = pkg_dir.join("out");
        translate(&pkg_dir, d.package, &[format!("msg/{}.msg", d.name)], &out);
        let idl = std::fs::read_to_string(out.join(format!("msg/{}.idl", d.name))).unwrap();
        assert_eq!(parse_idl(&idl, d.name), expected(d), "{}", d.name);
        std::fs::remove_dir_all(&pkg_dir).ok();
    }
}

#[test]
fn rosidl_rejects_what_colcon_would_reject() {
    // Proves the tool is a real check: an invalid field name (upper case) must be refused.
    let pkg_dir = tmp("bad");
    std::fs::create_dir_all(pkg_dir.join("msg")).unwrap();
    std::fs::write(pkg_dir.join("msg/Bad.msg"), "float64 Bad_Name\n").unwrap();
    let res = Command::new("rosidl")
        .current_dir(&pkg_dir)
        .args(["translate", "--to", "idl", "-o", "out", "bad_msgs", "msg/Bad.msg"])
        .output()
        .expect("rosidl");
    assert!(!res.status.success(), "rosidl accepted an invalid field name");
    std::fs::remove_dir_all(&pkg_dir).ok();
}

#[test]
fn idl_parser_sees_a_drift() {
    let d = seat_msgs::SegmentPeak::desc_ref();
    let idl = "module seat_msgs {\n  module msg {\n    struct SegmentPeak {\n      double peak_deceleration;\n\n      float time;\n    };\n  };\n};\n";
    let parsed = parse_idl(idl, "SegmentPeak");
    assert_eq!(parsed.members.len(), 2);
    assert_ne!(parsed, expected(d));
}

trait DescRef {
    fn desc_ref() -> &'static MsgDesc;
}
impl<T: seat_msgs::RosMsg> DescRef for T {
    fn desc_ref() -> &'static MsgDesc {
        T::desc()
    }
}
