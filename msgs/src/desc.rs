//! Self-description of every message type: field names and ROS types in .msg order, constants,
//! the .msg text, the `ros2msg` schema (as rosbag2 writes it) and the REP-2011 type hash.
//!
//! The descriptors are produced by the same macro invocation that declares each Rust struct
//! (see `ros_message!` in lib.rs), so they cannot drift from the struct; the tests compare them
//! with the .msg files and with what `rosidl translate` makes of those files, so the struct
//! cannot drift from the .msg files either.

use sha2::{Digest, Sha256};

/// The ROS IDL type of one field (only the kinds seat_msgs uses, plus the other primitives so a
/// new field of any primitive type needs no change here).
#[derive(Clone, Copy, Debug)]
pub enum FieldType {
    Bool,
    Byte,
    Char,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Float32,
    Float64,
    /// Unbounded UTF-8 string.
    String,
    /// A nested message: its descriptor.
    Nested(fn() -> &'static MsgDesc),
    /// A fixed-size array `T[N]` (sensor_msgs/Imu's covariances).
    Array(&'static FieldType, u32),
    /// An unbounded sequence `T[]` (sensor_msgs/JointState's names and values).
    Sequence(&'static FieldType),
    /// A bounded sequence `T[<=N]` (rcl_interfaces/ParameterDescriptor's ranges).
    BoundedSequence(&'static FieldType, u32),
}

impl PartialEq for FieldType {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            // Compare nested types by name: fn pointers are not reliably comparable.
            (FieldType::Nested(a), FieldType::Nested(b)) => a().full_name() == b().full_name(),
            (FieldType::Array(a, n), FieldType::Array(b, m)) => n == m && a == b,
            (FieldType::Sequence(a), FieldType::Sequence(b)) => a == b,
            (FieldType::BoundedSequence(a, n), FieldType::BoundedSequence(b, m)) => n == m && a == b,
            (a, b) => std::mem::discriminant(a) == std::mem::discriminant(b),
        }
    }
}

impl FieldType {
    /// The type as written in a .msg file (nested types fully qualified as `pkg/Type`).
    pub fn msg_name(&self) -> String {
        match self {
            FieldType::Bool => "bool".into(),
            FieldType::Byte => "byte".into(),
            FieldType::Char => "char".into(),
            FieldType::Int8 => "int8".into(),
            FieldType::UInt8 => "uint8".into(),
            FieldType::Int16 => "int16".into(),
            FieldType::UInt16 => "uint16".into(),
            FieldType::Int32 => "int32".into(),
            FieldType::UInt32 => "uint32".into(),
            FieldType::Int64 => "int64".into(),
            FieldType::UInt64 => "uint64".into(),
            FieldType::Float32 => "float32".into(),
            FieldType::Float64 => "float64".into(),
            FieldType::String => "string".into(),
            FieldType::Nested(d) => d().msg_name(),
            FieldType::Array(t, n) => format!("{}[{n}]", t.msg_name()),
            FieldType::Sequence(t) => format!("{}[]", t.msg_name()),
            FieldType::BoundedSequence(t, n) => format!("{}[<={n}]", t.msg_name()),
        }
    }

    /// The element type of an array or sequence (the type itself otherwise).
    pub fn element(&self) -> &FieldType {
        match self {
            FieldType::Array(t, _) | FieldType::Sequence(t) | FieldType::BoundedSequence(t, _) => t,
            t => t,
        }
    }

    /// `capacity` of REP-2011's FieldType: the array size or sequence bound (0 for everything else).
    pub fn capacity(&self) -> u32 {
        match self {
            FieldType::Array(_, n) | FieldType::BoundedSequence(_, n) => *n,
            _ => 0,
        }
    }

    /// The type as `rosidl translate --to idl` writes it (`double`, `std_msgs::msg::Header`).
    pub fn idl_name(&self) -> String {
        match self {
            FieldType::Bool => "boolean".into(),
            FieldType::Byte => "octet".into(),
            FieldType::Char => "uint8".into(),
            FieldType::Float32 => "float".into(),
            FieldType::Float64 => "double".into(),
            FieldType::Nested(d) => format!("{}::{}::{}", d().package, d().interface(), d().name),
            FieldType::Array(t, n) => format!("{}[{n}]", t.idl_name()),
            FieldType::Sequence(t) => format!("sequence<{}>", t.idl_name()),
            FieldType::BoundedSequence(t, n) => format!("sequence<{}, {n}>", t.idl_name()),
            other => other.msg_name(),
        }
    }

    /// `type_id` of type_description_interfaces/msg/FieldType (REP-2011).
    pub fn type_id(&self) -> u8 {
        match self {
            // REP 2011: arrays are the element's id + 48, bounded sequences + 96, unbounded + 144.
            FieldType::Array(t, _) => t.type_id() + 48,
            FieldType::BoundedSequence(t, _) => t.type_id() + 96,
            FieldType::Sequence(t) => t.type_id() + 144,
            FieldType::Nested(_) => 1,
            FieldType::Int8 => 2,
            FieldType::UInt8 => 3,
            FieldType::Int16 => 4,
            FieldType::UInt16 => 5,
            FieldType::Int32 => 6,
            FieldType::UInt32 => 7,
            FieldType::Int64 => 8,
            FieldType::UInt64 => 9,
            FieldType::Float32 => 10,
            FieldType::Float64 => 11,
            // rosidl maps .msg `char` to IDL uint8, and hashes the IDL type.
            FieldType::Char => 3,
            FieldType::Bool => 15,
            FieldType::Byte => 16,
            FieldType::String => 17,
        }
    }
}

/// One field of a message, in .msg order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldDesc {
    pub name: &'static str,
    pub ty: FieldType,
}

/// One constant of a message (`uint8 LEVEL_SEVERE = 2`); `value` is the Rust literal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstDesc {
    pub name: &'static str,
    pub ty: FieldType,
    pub value: &'static str,
}

/// Everything known about one message type.
#[derive(Debug)]
pub struct MsgDesc {
    /// ROS package, e.g. `seat_msgs`.
    pub package: &'static str,
    /// Type name, e.g. `SeatState`.
    pub name: &'static str,
    pub fields: &'static [FieldDesc],
    pub constants: &'static [ConstDesc],
    /// The .msg file text (for seat_msgs: the file itself, embedded at compile time).
    pub definition: &'static str,
}

impl MsgDesc {
    /// `seat_msgs/msg/SeatState`: the name ROS 2 tools, rosbag2 and MCAP schemas use.
    pub fn full_name(&self) -> String {
        format!("{}/{}/{}", self.package, self.interface(), self.name)
    }

    /// `seat_msgs::msg::dds_::SeatState_`: the DDS type name on the wire.
    pub fn dds_type_name(&self) -> String {
        format!("{}::{}::dds_::{}_", self.package, self.interface(), self.name)
    }

    /// `msg`; `srv` for the request or response of a service (`Trigger_Request`); `action` for
    /// the types rosidl derives from an action (`Run_Goal`, `Run_SendGoal_Request`, …). An
    /// interface's own name has no `_` (rosidl's `^[A-Z][A-Za-z0-9]*$`), so the suffix after the
    /// first `_` tells them apart.
    pub fn interface(&self) -> &'static str {
        match self.name.split_once('_').map(|(_, suffix)| suffix) {
            None => "msg",
            Some("Request" | "Response") => "srv",
            Some(_) => "action",
        }
    }

    /// Every message type this one refers to, directly or not, depth first, each once.
    pub fn dependencies(&self) -> Vec<&'static MsgDesc> {
        fn walk(d: &MsgDesc, out: &mut Vec<&'static MsgDesc>) {
            for f in d.fields {
                if let FieldType::Nested(sub) = *f.ty.element() {
                    let sub = sub();
                    if !out.iter().any(|o| o.full_name() == sub.full_name()) {
                        out.push(sub);
                        walk(sub, out);
                    }
                }
            }
        }
        let mut out = Vec::new();
        walk(self, &mut out);
        out
    }

    /// The `ros2msg` schema text exactly as Jazzy's rosbag2 writes it into an MCAP
    /// (`LocalMessageDefinitionSource::get_full_text` in rosbag2_cpp): this type's .msg file
    /// verbatim, then for each type its text names (read with rosbag2's own regex, unqualified
    /// names in the text's package, in sorted order, each once over the whole schema, depth
    /// first) a newline, a line of 80 `=`, `MSG: ` and the name *as the field wrote it*
    /// (`std_msgs/Header`, not `std_msgs/msg/Header`: Foxglove's parser looks the field's type up
    /// by that heading), and that type's schema in turn.
    pub fn ros2msg_schema(&self) -> String {
        let known = self.dependencies();
        let mut seen = std::collections::HashSet::new();
        append_definition(self, &known, &mut seen)
    }

    /// `pkg/Type`: how a .msg field names this type, and how rosbag2 heads its definition.
    pub fn msg_name(&self) -> String {
        format!("{}/{}", self.package, self.name)
    }

    /// The JSON that REP-2011 hashes: the type description and its referenced types (sorted by
    /// name), without default values, serialised like Python's
    /// `json.dumps(..., separators=(', ', ': '), ensure_ascii=True)` in rosidl_generator_type_description.
    pub fn type_description_json(&self) -> String {
        let mut refs = self.dependencies();
        refs.sort_by_key(|d| d.full_name());
        let refs: Vec<String> = refs.into_iter().map(description_json).collect();
        format!("{{\"type_description\": {}, \"referenced_type_descriptions\": [{}]}}", description_json(self), refs.join(", "))
    }

    /// REP-2011 type hash `RIHS01_<sha256 hex>`, as Jazzy's rosidl computes it from the .msg.
    pub fn type_hash(&self) -> String {
        let digest = Sha256::digest(self.type_description_json().as_bytes());
        let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
        format!("RIHS01_{hex}")
    }
}

/// rosbag2's `MSG_FIELD_TYPE_REGEX` (Jazzy): the first word of each line that starts with one,
/// i.e. every field's and constant's type (comment lines start with `#` and do not match).
const MSG_FIELD_TYPE: &str = r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+";

/// rosbag2's `PRIMITIVE_TYPES`: field types that are not messages.
const PRIMITIVES: [&str; 14] =
    ["bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "string"];

/// The message types a .msg `text` of `package` refers to, as rosbag2's `parse_msg_dependencies`
/// finds them: sorted (a `std::set` there), unqualified names prefixed with the package.
pub fn text_dependencies(text: &str, package: &str) -> std::collections::BTreeSet<String> {
    static RE: std::sync::OnceLock<regex::Regex> = std::sync::OnceLock::new();
    let re = RE.get_or_init(|| regex::Regex::new(MSG_FIELD_TYPE).expect("rosbag2's regex"));
    re.captures_iter(text)
        .map(|c| c[1].to_string())
        .filter(|t| !PRIMITIVES.contains(&t.as_str()))
        .map(|t| if t.contains('/') { t } else { format!("{package}/{t}") })
        .collect()
}

/// `append_recursive` of rosbag2's `get_full_text`: `d`'s text, then each dependency not yet in
/// `seen` under its heading, followed by its own expansion. `known`: the descriptors of every
/// type the root nests. A name in a .msg that no nested descriptor has is a defect of this
/// crate's static tables (`tests/mcap_rec.rs` expands every type), hence the panic.
fn append_definition(d: &MsgDesc, known: &[&'static MsgDesc], seen: &mut std::collections::HashSet<String>) -> String {
    let mut out = d.definition.to_string();
    for dep in text_dependencies(d.definition, d.package) {
        if !seen.insert(dep.clone()) {
            continue;
        }
        let sub = known
            .iter()
            .find(|k| k.msg_name() == dep)
            .unwrap_or_else(|| panic!("{}: its .msg names {dep}, which its descriptor does not nest", d.full_name()));
        out.push('\n');
        out.push_str(&"=".repeat(80));
        out.push_str("\nMSG: ");
        out.push_str(&dep);
        out.push('\n');
        out.push_str(&append_definition(sub, known, seen));
    }
    out
}

/// One type's entry of the REP-2011 JSON: its name and fields.
fn description_json(d: &MsgDesc) -> String {
    let fields: Vec<String> = d.fields.iter().map(field_json).collect();
    format!("{{\"type_name\": {}, \"fields\": [{}]}}", json_str(&d.full_name()), fields.join(", "))
}

/// One field of the REP-2011 JSON: name, type id, capacity and the nested type's name (empty
/// for a primitive); `string_capacity` is 0, as no field of these types is a bounded string.
fn field_json(f: &FieldDesc) -> String {
    let nested = match *f.ty.element() {
        FieldType::Nested(sub) => sub().full_name(),
        _ => String::new(),
    };
    let ty = format!(
        "{{\"type_id\": {}, \"capacity\": {}, \"string_capacity\": 0, \"nested_type_name\": {}}}",
        f.ty.type_id(),
        f.ty.capacity(),
        json_str(&nested)
    );
    format!("{{\"name\": {}, \"type\": {ty}}}", json_str(f.name))
}

/// A JSON string literal with Python's ensure_ascii escaping (names here are ASCII anyway).
fn json_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 || (c as u32) > 0x7e => {
                let mut buf = [0u16; 2];
                for u in c.encode_utf16(&mut buf) {
                    o.push_str(&format!("\\u{:04x}", u));
                }
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// A Rust type usable as a message field; implemented for the primitives here and for every
/// message type by `ros_message!`.
pub trait RosFieldType {
    const TYPE: FieldType;
}

macro_rules! prim {
  ($($t:ty => $v:ident),* $(,)?) => { $(impl RosFieldType for $t { const TYPE: FieldType = FieldType::$v; })* };
}
prim!(bool => Bool, i8 => Int8, u8 => UInt8, i16 => Int16, u16 => UInt16, i32 => Int32,
      u32 => UInt32, i64 => Int64, u64 => UInt64, f32 => Float32, f64 => Float64,
      String => String);

impl<T: RosFieldType, const N: usize> RosFieldType for [T; N] {
    const TYPE: FieldType = FieldType::Array(&T::TYPE, N as u32);
}

impl<T: RosFieldType> RosFieldType for Vec<T> {
    const TYPE: FieldType = FieldType::Sequence(&T::TYPE);
}

/// A ROS 2 message type of this crate.
pub trait RosMsg: ros2_client::Message + Clone + std::fmt::Debug + 'static {
    fn desc() -> &'static MsgDesc;

    /// ros2-client's name for the type, for `Node::create_topic`, with its REP-2011 hash: every
    /// endpoint on the topic announces it in discovery (`typehash=RIHS01_…;`), as ROS 2 does.
    fn type_name() -> ros2_client::MessageTypeName {
        let d = Self::desc();
        ros2_client::MessageTypeName::new(d.package, d.name).with_type_hash(&d.type_hash())
    }
}
