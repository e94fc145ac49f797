//! REP-2011 type hashes. The algorithm is checked against hashes that Jazzy's rosidl publishes
//! for standard types (from `/opt/ros/jazzy/share/<pkg>/msg/<Type>.json`), so a wrong JSON
//! layout, type id or sort order fails here; the seat_msgs hashes are then pinned so that any
//! change of a .msg field (which changes the hash ROS 2 would compute) is a visible decision.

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
