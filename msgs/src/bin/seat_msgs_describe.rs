//! Prints every message type of the crate as JSON: ROS and DDS names, fields in order, constants,
//! REP-2011 type hash and the ros2msg schema. The Python tests and a curious user read it.
//!
//! `--hashes` prints the `TYPE_HASHES` table for lib.rs instead; `--action-types` the types
//! derived from `action/Run.action` (name, DDS name, hash: what the `~/run` endpoints announce).

use seat_msgs::desc::FieldType;
use serde_json::json;

fn main() {
    let types = seat_msgs::all_types();
    if std::env::args().any(|a| a == "--hashes") {
        println!("pub const TYPE_HASHES: &[(&str, &str)] = &[");
        for d in &types {
            println!("  (\"{}\", \"{}\"),", d.full_name(), d.type_hash());
        }
        println!("];");
        return;
    }
    if std::env::args().any(|a| a == "--action-types") {
        let out: Vec<_> = seat_msgs::action::desc::derived_types()
            .iter()
            .map(|d| json!({"name": d.full_name(), "dds_type_name": d.dds_type_name(), "type_hash": d.type_hash()}))
            .collect();
        println!("{}", serde_json::to_string_pretty(&out).unwrap());
        return;
    }
    let out: Vec<_> = types
        .iter()
        .map(|d| {
            json!({
              "name": d.full_name(),
              "dds_type_name": d.dds_type_name(),
              "fields": d.fields.iter().map(|f| json!({
                "name": f.name,
                "msg_type": f.ty.msg_name(),
                "idl_type": f.ty.idl_name(),
                "nested": matches!(f.ty, FieldType::Nested(_)),
              })).collect::<Vec<_>>(),
              "constants": d.constants.iter().map(|c| json!({
                "name": c.name, "msg_type": c.ty.msg_name(), "value": c.value,
              })).collect::<Vec<_>>(),
              "type_hash": d.type_hash(),
              "type_description_json": d.type_description_json(),
              "ros2msg_schema": d.ros2msg_schema(),
            })
        })
        .collect();
    println!("{}", serde_json::to_string_pretty(&out).unwrap());
}
