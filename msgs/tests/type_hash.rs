//! REP-2011 type hashes. The algorithm is checked against hashes that Jazzy's rosidl publishes
//! for standard types (from `/opt/ros/jazzy/share/<pkg>/msg/<Type>.json`), so a wrong JSON
//! layout, type id or sort order fails here; the seat_msgs hashes are then pinned so that any
//! change of a .msg field (which changes the hash ROS 2 would compute) is a visible decision.
//! The rcl_interfaces types of the parameter services, /rosout and /parameter_events (which
//! ros2-client writes by hand) are described from Jazzy's files, hashed here and checked against
//! rosidl's values, against what ros2-client announces, and against ros2-client's structs' layout.

#[macro_use]
mod common;

use seat_msgs::desc::{FieldDesc, FieldType, MsgDesc, RosMsg};
use seat_msgs::*;

#[test]
fn standard_types_hash_as_jazzy_does() {
    assert_eq!(Time::desc().type_hash(), "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197");
    // Header exercises a nested field and a referenced type description.
    assert_eq!(Header::desc().type_hash(), "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01");
    assert_eq!(Clock::desc().type_hash(), "RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564");
    // std_msgs/String: a string field (type id 17).
    static STRING: MsgDesc = MsgDesc {
        package: "std_msgs",
        name: "String",
        fields: &[FieldDesc { name: "data", ty: FieldType::String }],
        constants: &[],
        definition: "string data\n",
    };
    assert_eq!(STRING.type_hash(), "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18");
    // std_msgs/Float64: a float64 field (type id 11).
    static FLOAT64: MsgDesc = MsgDesc {
        package: "std_msgs",
        name: "Float64",
        fields: &[FieldDesc { name: "data", ty: FieldType::Float64 }],
        constants: &[],
        definition: "float64 data\n",
    };
    assert_eq!(FLOAT64.type_hash(), "RIHS01_705ba9c3d1a09df43737eb67095534de36fd426c0587779bda2bc51fe790182a");
}

/// Every other standard type the nodes publish or nest, against the hash rosidl itself generated
/// for it: `rosidl_generator_c`'s `<type>__description.c` for ROS 2 Kilted, as micro-ROS ships
/// them (github.com/hpmicro/hpm_sdk, middleware/microros/kilted, commit a52d08d1). These .msg
/// files are the same in Jazzy (`msgs/ros/`), and the hash depends on nothing else: the Header
/// and Time hashes of those files are the Jazzy values above. DiagnosticStatus's matches only
/// with its level typed `byte` (type id 16), as its .msg says, not `uint8`.
#[test]
fn sensor_and_diagnostic_types_hash_as_rosidl_generates() {
    use seat_msgs::{diagnostic_msgs as diag, geometry_msgs as geo, sensor_msgs as sensor};
    let want = [
        (sensor::Imu::desc(), "7d9a00ff131080897a5ec7e26e315954b8eae3353c3f995c55faf71574000b5b"),
        (sensor::JointState::desc(), "a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e"),
        (geo::Quaternion::desc(), "8a765f66778c8ff7c8ab94afcc590a2ed5325a1d9a076ffff38fbce36f458684"),
        (geo::Vector3::desc(), "cc12fe83e4c02719f1ce8070bfd14aecd40f75a96696a67a2a1f37f7dbb0765d"),
        (geo::Twist::desc(), "9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a"),
        (geo::TwistStamped::desc(), "5f0fcd4f81d5d06ad9b4c4c63e3ea51b82d6ae4d0558f1d475229b1121db6f64"),
        (diag::KeyValue::desc(), "d68081eaa540288c5440753baecef0c4e16e81a5f78ad68902ded5100413bb42"),
        (diag::DiagnosticStatus::desc(), "b0e3e692ea2d54a8af2f4ef1930e81556a2db55216b771f8a7d2724ed47bf0e4"),
        (diag::DiagnosticArray::desc(), "5a8a36efb05fb25070fa0fb3810290c0e6cd4862b54a8fb975a1ee8dc55a333e"),
    ];
    for (d, hash) in want {
        assert_eq!(d.type_hash(), format!("RIHS01_{hash}"), "{}", d.full_name());
    }
}

#[test]
fn type_description_json_has_rosidl_layout() {
    assert_eq!(
        Header::desc().type_description_json(),
        "{\"type_description\": {\"type_name\": \"std_msgs/msg/Header\", \"fields\": [\
     {\"name\": \"stamp\", \"type\": {\"type_id\": 1, \"capacity\": 0, \"string_capacity\": 0, \
     \"nested_type_name\": \"builtin_interfaces/msg/Time\"}}, \
     {\"name\": \"frame_id\", \"type\": {\"type_id\": 17, \"capacity\": 0, \"string_capacity\": 0, \
     \"nested_type_name\": \"\"}}]}, \"referenced_type_descriptions\": [\
     {\"type_name\": \"builtin_interfaces/msg/Time\", \"fields\": [\
     {\"name\": \"sec\", \"type\": {\"type_id\": 6, \"capacity\": 0, \"string_capacity\": 0, \
     \"nested_type_name\": \"\"}}, \
     {\"name\": \"nanosec\", \"type\": {\"type_id\": 7, \"capacity\": 0, \"string_capacity\": 0, \
     \"nested_type_name\": \"\"}}]}]}"
    );
}

#[test]
fn referenced_types_are_sorted_and_unique() {
    // InjuryAssessment refers to Header (-> Time), SegmentPeak x5 and InjuryMeasure x5.
    let json = InjuryAssessment::desc().type_description_json();
    let refs = &json[json.find("referenced_type_descriptions").unwrap()..];
    let names: Vec<&str> = refs
        .match_indices("\"type_name\": \"")
        .map(|(i, m)| {
            let s = &refs[i + m.len()..];
            &s[..s.find('"').unwrap()]
        })
        .collect();
    assert_eq!(names, ["builtin_interfaces/msg/Time", "seat_msgs/msg/InjuryMeasure", "seat_msgs/msg/SegmentPeak", "std_msgs/msg/Header"]);
}

#[test]
fn seat_msgs_hashes_are_pinned() {
    // Regenerate with `cargo run -p seat_msgs --release --bin seat_msgs_describe` if a .msg
    // changes on purpose (and say so: ROS 2 peers built from the old .msg will report a mismatch).
    let got: Vec<(String, String)> = all_types().iter().map(|d| (d.full_name(), d.type_hash())).collect();
    let want = seat_msgs::TYPE_HASHES;
    assert_eq!(got.len(), want.len());
    for ((name, hash), (wname, whash)) in got.iter().zip(want.iter()) {
        assert_eq!((name.as_str(), hash.as_str()), (*wname, *whash));
    }
}

// ---------------------------------------------------------------------------------------------
// rcl_interfaces: the types of the parameter services, /rosout and /parameter_events, which
// ros2-client writes by hand (src/rcl_interfaces.rs, parameters.rs `raw`, log.rs) and whose hashes
// it announces (ros2_client::type_hash). Described here from Jazzy's .msg/.srv files
// (github.com/ros2/rcl_interfaces, branch jazzy, rcl_interfaces/msg and srv), hashed with this
// crate's REP-2011 code, and checked against (1) the hashes rosidl generates for them and (2)
// what ros2-client announces; and ros2-client's structs are checked to have the CDR layout of
// these descriptions (field types in order; ros2-client's field names differ in places, which
// the wire does not see).

use seat_msgs::Time;

use FieldType as T;
desc!(FLOATING_POINT_RANGE, fpr, "rcl_interfaces", "FloatingPointRange",
      ["from_value": T::Float64, "to_value": T::Float64, "step": T::Float64]);
desc!(INTEGER_RANGE, ir, "rcl_interfaces", "IntegerRange",
      ["from_value": T::Int64, "to_value": T::Int64, "step": T::UInt64]);
desc!(PARAMETER_VALUE, pv, "rcl_interfaces", "ParameterValue", [
    "type": T::UInt8, "bool_value": T::Bool, "integer_value": T::Int64, "double_value": T::Float64,
    "string_value": T::String, "byte_array_value": T::Sequence(&T::Byte),
    "bool_array_value": T::Sequence(&T::Bool), "integer_array_value": T::Sequence(&T::Int64),
    "double_array_value": T::Sequence(&T::Float64), "string_array_value": T::Sequence(&T::String),
]);
desc!(PARAMETER, par, "rcl_interfaces", "Parameter", ["name": T::String, "value": T::Nested(pv)]);
desc!(PARAMETER_DESCRIPTOR, pd, "rcl_interfaces", "ParameterDescriptor", [
    "name": T::String, "type": T::UInt8, "description": T::String, "additional_constraints": T::String,
    "read_only": T::Bool, "dynamic_typing": T::Bool,
    "floating_point_range": T::BoundedSequence(&T::Nested(fpr), 1),
    "integer_range": T::BoundedSequence(&T::Nested(ir), 1),
]);
desc!(SET_PARAMETERS_RESULT, spr, "rcl_interfaces", "SetParametersResult",
      ["successful": T::Bool, "reason": T::String]);
desc!(LIST_PARAMETERS_RESULT, lpr, "rcl_interfaces", "ListParametersResult",
      ["names": T::Sequence(&T::String), "prefixes": T::Sequence(&T::String)]);
desc!(LOG, _log, "rcl_interfaces", "Log", [
    "stamp": T::Nested(Time::desc), "level": T::UInt8, "name": T::String, "msg": T::String,
    "file": T::String, "function": T::String, "line": T::UInt32,
]);
desc!(PARAMETER_EVENT, _pe, "rcl_interfaces", "ParameterEvent", [
    "stamp": T::Nested(Time::desc), "node": T::String, "new_parameters": T::Sequence(&T::Nested(par)),
    "changed_parameters": T::Sequence(&T::Nested(par)), "deleted_parameters": T::Sequence(&T::Nested(par)),
]);
desc!(GET_PARAMETERS_RQ, _a1, "rcl_interfaces", "GetParameters_Request", ["names": T::Sequence(&T::String)]);
desc!(GET_PARAMETERS_RS, _a2, "rcl_interfaces", "GetParameters_Response", ["values": T::Sequence(&T::Nested(pv))]);
desc!(GET_PARAMETER_TYPES_RQ, _b1, "rcl_interfaces", "GetParameterTypes_Request", ["names": T::Sequence(&T::String)]);
desc!(GET_PARAMETER_TYPES_RS, _b2, "rcl_interfaces", "GetParameterTypes_Response", ["types": T::Sequence(&T::UInt8)]);
desc!(SET_PARAMETERS_RQ, _c1, "rcl_interfaces", "SetParameters_Request", ["parameters": T::Sequence(&T::Nested(par))]);
desc!(SET_PARAMETERS_RS, _c2, "rcl_interfaces", "SetParameters_Response", ["results": T::Sequence(&T::Nested(spr))]);
desc!(SET_PARAMETERS_ATOMICALLY_RQ, _d1, "rcl_interfaces", "SetParametersAtomically_Request",
      ["parameters": T::Sequence(&T::Nested(par))]);
desc!(SET_PARAMETERS_ATOMICALLY_RS, _d2, "rcl_interfaces", "SetParametersAtomically_Response", ["result": T::Nested(spr)]);
desc!(LIST_PARAMETERS_RQ, _e1, "rcl_interfaces", "ListParameters_Request",
      ["prefixes": T::Sequence(&T::String), "depth": T::UInt64]);
desc!(LIST_PARAMETERS_RS, _e2, "rcl_interfaces", "ListParameters_Response", ["result": T::Nested(lpr)]);
desc!(DESCRIBE_PARAMETERS_RQ, _f1, "rcl_interfaces", "DescribeParameters_Request", ["names": T::Sequence(&T::String)]);
desc!(DESCRIBE_PARAMETERS_RS, _f2, "rcl_interfaces", "DescribeParameters_Response",
      ["descriptors": T::Sequence(&T::Nested(pd))]);

/// The hashes rosidl generates for these types: `rosidl_generator_c`'s `<type>__description.c`
/// as micro-ROS ships them for Kilted (github.com/hpmicro/hpm_sdk, commit a52d08d1,
/// middleware/microros/kilted/include/rcl_interfaces/rcl_interfaces/{msg,srv}/detail/). Kilted's
/// rcl_interfaces .msg/.srv files are Jazzy's (`git diff jazzy rolling -- rcl_interfaces/msg
/// rcl_interfaces/srv` in github.com/ros2/rcl_interfaces is empty), and a hash depends on nothing
/// else; the services' own hashes there (GetParameters `bf9803d5…`, …) are also those ros2-client's
/// zenoh backend has from Jazzy's share/*.json.
const RCL_INTERFACES_JAZZY: &[(&MsgDesc, &str)] = &[
    (&LOG, "e28ce254ca8abc06abf92773b74602cdbf116ed34fbaf294fb9f81da9f318eac"),
    (&PARAMETER_EVENT, "043e627780fcad87a22d225bc2a037361dba713fca6a6b9f4b869a5aa0393204"),
    (&GET_PARAMETERS_RQ, "135a9e1c3d7cebef792f6687d7ddf99949b21a0bd9a320d863a9110a3f5cf4d6"),
    (&GET_PARAMETERS_RS, "9fa773b46e39cc5d02db6224d8fd520bb9caeeffc2b27c96c1e59431baba9f2a"),
    (&GET_PARAMETER_TYPES_RQ, "87d7ec5ef545d4daa289d500025d31fb2437bc8b8365ca367161c4dac4be33fd"),
    (&GET_PARAMETER_TYPES_RS, "ac1335dce67c478e669434f6ac2fbff34fcd529580f272d3006785ba8b54e47f"),
    (&SET_PARAMETERS_RQ, "130d46386b7e84ea9ecf60608a4d83cbe5e5cb7c6cc5b712b7a4e3a6c254e932"),
    (&SET_PARAMETERS_RS, "7a0e8140a0b8d98308fa81a5403a766e610af29a239caf54b7553227906fc266"),
    (&SET_PARAMETERS_ATOMICALLY_RQ, "db0bd950ed5ed867a0e90b225e44dea382d762c0762ff3e0ee842190042a59e5"),
    (&SET_PARAMETERS_ATOMICALLY_RS, "31b1a38c5b0b9d893ee24da45f69638f4561c78461d82d52750f429b534502b8"),
    (&LIST_PARAMETERS_RQ, "a1b0b5d6b967a5b8ac5bc8563c3ea678f349e312a6a4967227c5a96bc5ce38df"),
    (&LIST_PARAMETERS_RS, "31b937b82de3612426be79f231e386259f97e8dc843e3f2845288b4bfa296bdd"),
    (&DESCRIBE_PARAMETERS_RQ, "05dd1c2bc87dec2627105c8070d6f9725c781a4f2ab852975bf105462b82b644"),
    (&DESCRIBE_PARAMETERS_RS, "ad6747319613c6131589e062e095b469a46cc764f7d0f12a001a49e6cd893995"),
];

#[test]
fn rcl_interfaces_hash_as_rosidl_generates() {
    for (d, hash) in RCL_INTERFACES_JAZZY {
        assert_eq!(d.type_hash(), format!("RIHS01_{hash}"), "{}", d.full_name());
    }
    assert_eq!(GET_PARAMETERS_RQ.full_name(), "rcl_interfaces/srv/GetParameters_Request");
    assert_eq!(GET_PARAMETERS_RQ.dds_type_name(), "rcl_interfaces::srv::dds_::GetParameters_Request_");
}

#[test]
fn ros2_client_announces_the_hashes_computed_here() {
    use ros2_client::type_hash as th;
    let announced = [
        (&LOG, th::LOG),
        (&PARAMETER_EVENT, th::PARAMETER_EVENT),
        (&GET_PARAMETERS_RQ, th::GET_PARAMETERS.0),
        (&GET_PARAMETERS_RS, th::GET_PARAMETERS.1),
        (&GET_PARAMETER_TYPES_RQ, th::GET_PARAMETER_TYPES.0),
        (&GET_PARAMETER_TYPES_RS, th::GET_PARAMETER_TYPES.1),
        (&SET_PARAMETERS_RQ, th::SET_PARAMETERS.0),
        (&SET_PARAMETERS_RS, th::SET_PARAMETERS.1),
        (&SET_PARAMETERS_ATOMICALLY_RQ, th::SET_PARAMETERS_ATOMICALLY.0),
        (&SET_PARAMETERS_ATOMICALLY_RS, th::SET_PARAMETERS_ATOMICALLY.1),
        (&LIST_PARAMETERS_RQ, th::LIST_PARAMETERS.0),
        (&LIST_PARAMETERS_RS, th::LIST_PARAMETERS.1),
        (&DESCRIBE_PARAMETERS_RQ, th::DESCRIBE_PARAMETERS.0),
        (&DESCRIBE_PARAMETERS_RS, th::DESCRIBE_PARAMETERS.1),
    ];
    for (d, h) in announced {
        assert_eq!(d.type_hash(), h, "{}", d.full_name());
    }
    assert_eq!(Clock::desc().type_hash(), th::CLOCK);
}

/// The CDR layout a description implies: each field's kind in order, nested types in braces,
/// sequences as `seq<…>` (bounded ones too: the bound is not on the wire).
fn layout(d: &MsgDesc) -> String {
    fn kind(t: &FieldType) -> String {
        match t {
            T::Bool => "bool".into(),
            T::Byte | T::Char | T::UInt8 => "u8".into(),
            T::Int8 => "i8".into(),
            T::Int16 => "i16".into(),
            T::UInt16 => "u16".into(),
            T::Int32 => "i32".into(),
            T::UInt32 => "u32".into(),
            T::Int64 => "i64".into(),
            T::UInt64 => "u64".into(),
            T::Float32 => "f32".into(),
            T::Float64 => "f64".into(),
            T::String => "string".into(),
            T::Nested(sub) => layout(sub()),
            T::Array(e, n) => format!("[{}; {n}]", kind(e)),
            T::Sequence(e) | T::BoundedSequence(e, _) => format!("seq<{}>", kind(e)),
        }
    }
    let fields: Vec<String> = d.fields.iter().map(|f| kind(&f.ty)).collect();
    format!("{{{}}}", fields.join(" "))
}

/// The same layout of a Rust type, traced through its serde `Deserialize` (a deserializer that
/// answers each request with a default and notes what was requested; a sequence holds one
/// element, so that its element type is traced too).
mod trace {
    use serde::de::{self, DeserializeSeed, IntoDeserializer, SeqAccess, Visitor};

    #[derive(Debug)]
    pub struct Error(String);
    impl std::fmt::Display for Error {
        fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str(&self.0)
        }
    }
    impl std::error::Error for Error {}
    impl de::Error for Error {
        fn custom<M: std::fmt::Display>(m: M) -> Self {
            Error(m.to_string())
        }
    }

    pub fn layout<'de, T: serde::Deserialize<'de>>() -> String {
        let mut out = Vec::new();
        T::deserialize(&mut Tracer { out: &mut out }).expect("traceable");
        // Join, with no space after an opening or before a closing bracket.
        out.join(" ").replace("{ ", "{").replace(" }", "}").replace("< ", "<").replace(" >", ">")
    }

    struct Tracer<'a> {
        out: &'a mut Vec<String>,
    }

    struct Items<'a, 'b> {
        tracer: &'b mut Tracer<'a>,
        left: usize,
    }
    impl<'de> SeqAccess<'de> for Items<'_, '_> {
        type Error = Error;
        fn next_element_seed<S: DeserializeSeed<'de>>(&mut self, seed: S) -> Result<Option<S::Value>, Error> {
            if self.left == 0 {
                return Ok(None);
            }
            self.left -= 1;
            seed.deserialize(&mut *self.tracer).map(Some)
        }
    }

    macro_rules! prim {
        ($($m:ident $v:ident $val:expr, $name:literal;)*) => {$(
            fn $m<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
                self.out.push($name.into());
                v.$v($val)
            }
        )*};
    }

    impl<'de> de::Deserializer<'de> for &mut Tracer<'_> {
        type Error = Error;
        prim! {
            deserialize_bool visit_bool false, "bool";
            deserialize_u8 visit_u8 0, "u8";
            deserialize_i8 visit_i8 0, "i8";
            deserialize_u16 visit_u16 0, "u16";
            deserialize_i16 visit_i16 0, "i16";
            deserialize_u32 visit_u32 0, "u32";
            deserialize_i32 visit_i32 0, "i32";
            deserialize_u64 visit_u64 0, "u64";
            deserialize_i64 visit_i64 0, "i64";
            deserialize_f32 visit_f32 0.0, "f32";
            deserialize_f64 visit_f64 0.0, "f64";
            deserialize_string visit_string String::new(), "string";
            deserialize_str visit_string String::new(), "string";
        }
        fn deserialize_seq<V: Visitor<'de>>(self, v: V) -> Result<V::Value, Error> {
            self.out.push("seq<".into());
            let r = v.visit_seq(Items { tracer: &mut *self, left: 1 });
            self.out.push(">".into());
            r
        }
        fn deserialize_tuple<V: Visitor<'de>>(self, n: usize, v: V) -> Result<V::Value, Error> {
            self.out.push(format!("[{n}]"));
            v.visit_seq(Items { tracer: self, left: n })
        }
        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _name: &'static str,
            fields: &'static [&'static str],
            v: V,
        ) -> Result<V::Value, Error> {
            self.out.push("{".into());
            let r = v.visit_seq(Items { tracer: &mut *self, left: fields.len() });
            self.out.push("}".into());
            r
        }
        fn deserialize_newtype_struct<V: Visitor<'de>>(self, _name: &'static str, v: V) -> Result<V::Value, Error> {
            v.visit_newtype_struct(self)
        }
        fn deserialize_any<V: Visitor<'de>>(self, _v: V) -> Result<V::Value, Error> {
            Err(Error("a self-describing request: not a CDR layout".into()))
        }
        fn deserialize_enum<V: Visitor<'de>>(self, _n: &'static str, _variants: &'static [&'static str], v: V) -> Result<V::Value, Error> {
            self.out.push("u32".into()); // CDR writes an enum as its discriminant
            v.visit_enum(0u32.into_deserializer())
        }
        serde::forward_to_deserialize_any! {
            char bytes byte_buf option unit unit_struct tuple_struct map identifier ignored_any i128 u128
        }
    }
}

#[test]
fn ros2_clients_hand_written_rcl_interfaces_have_the_jazzy_layout() {
    use ros2_client::{parameters::raw, rcl_interfaces as rcl};
    let pairs: &[(&MsgDesc, String)] = &[
        (&LOG, trace::layout::<ros2_client::Log>()),
        (&PARAMETER_EVENT, trace::layout::<raw::ParameterEvent>()),
        (&PARAMETER_VALUE, trace::layout::<raw::ParameterValue>()),
        (&PARAMETER_DESCRIPTOR, trace::layout::<raw::ParameterDescriptor>()),
        (&GET_PARAMETERS_RQ, trace::layout::<rcl::GetParametersRequest>()),
        (&GET_PARAMETERS_RS, trace::layout::<rcl::GetParametersResponse>()),
        (&GET_PARAMETER_TYPES_RQ, trace::layout::<rcl::GetParameterTypesRequest>()),
        (&GET_PARAMETER_TYPES_RS, trace::layout::<rcl::GetParameterTypesResponse>()),
        (&SET_PARAMETERS_RQ, trace::layout::<rcl::SetParametersRequest>()),
        (&SET_PARAMETERS_RS, trace::layout::<rcl::SetParametersResponse>()),
        (&SET_PARAMETERS_ATOMICALLY_RS, trace::layout::<rcl::SetParametersAtomicallyResponse>()),
        (&LIST_PARAMETERS_RQ, trace::layout::<rcl::ListParametersRequest>()),
        (&LIST_PARAMETERS_RS, trace::layout::<rcl::ListParametersResponse>()),
        (&DESCRIBE_PARAMETERS_RQ, trace::layout::<rcl::DescribeParametersRequest>()),
        (&DESCRIBE_PARAMETERS_RS, trace::layout::<rcl::DescribeParametersResponse>()),
    ];
    for (d, got) in pairs {
        assert_eq!(got, &layout(d), "{}", d.full_name());
    }
}
