//! seat_msgs/action/Run (`action/Run.action`): goal, result and feedback in the file's field
//! order (CDR is positional). ros2-client wraps them in the action's service and topic types
//! (`Run_SendGoal_Request` = goal id + goal, and so on).

use serde::{Deserialize, Serialize};

use crate::msg::InjuryAssessment;

/// The package and name of the action type, as `ros2 action send_goal` spells it.
pub const RUN_ACTION: (&str, &str) = ("seat_msgs", "Run");

/// The `.action` file, compiled in: what labs' tools generate the type from.
pub const RUN_ACTION_FILE: &str = include_str!("../action/Run.action");

/// Run_Goal: empty strings and zeros keep the node's parameter of the same name.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RunGoal {
    pub suspension: String,
    pub scenario: String,
    pub sink_rate: f64,
    pub shock_duration: f64,
    pub pulse_shape: String,
    pub occupant: String,
    pub vibration_frequency: f64,
    pub vibration_amplitude: f64,
    pub run_duration: f64,
}
impl ros2_client::Message for RunGoal {}

/// Run_Result.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    pub assessment: InjuryAssessment,
    pub message: String,
}
impl ros2_client::Message for RunResult {}

/// Run_Feedback.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct RunFeedback {
    pub sim_time: f64,
    pub stroke: f64,
    pub peak_seat_deceleration: f64,
}
impl ros2_client::Message for RunFeedback {}

/// The field names of each part of the `.action` file (goal, result, feedback), in order.
pub fn action_file_fields(text: &str) -> Vec<Vec<String>> {
    action_file_typed_fields(text).into_iter().map(|part| part.into_iter().map(|(_, name)| name).collect()).collect()
}

/// The (type, name) of each field of each part of the `.action` file, in order.
pub fn action_file_typed_fields(text: &str) -> Vec<Vec<(String, String)>> {
    text.split("\n---")
        .map(|part| {
            part.lines()
                .map(|l| l.split('#').next().unwrap_or("").trim())
                .filter(|l| !l.is_empty())
                .filter_map(|l| {
                    let mut w = l.split_whitespace();
                    Some((w.next()?.to_string(), w.next()?.to_string()))
                })
                .collect()
        })
        .collect()
}

/// The REP-2011 descriptors of the types rosidl derives from `Run.action` (`rosidl_parser`'s
/// `Action`: the goal, result and feedback, the send_goal and get_result services' requests and
/// responses, the feedback message), from which the hashes every endpoint of `~/run` announces
/// are computed. They are not .msg files, so `definition` is empty (nothing records them in a
/// bag).
pub mod desc {
    use crate::builtin_interfaces::Time;
    use crate::desc::{FieldDesc, FieldType as T, MsgDesc, RosMsg};
    use crate::msg::InjuryAssessment;

    macro_rules! action_desc {
        ($id:ident, $pkg:literal, $name:literal, [$($f:literal : $t:expr),* $(,)?]) => {
            pub static $id: MsgDesc = MsgDesc {
                package: $pkg,
                name: $name,
                fields: &[$(FieldDesc { name: $f, ty: $t }),*],
                constants: &[],
                definition: "",
            };
        };
    }

    fn uuid() -> &'static MsgDesc {
        &UUID
    }
    fn goal() -> &'static MsgDesc {
        &RUN_GOAL
    }
    fn result() -> &'static MsgDesc {
        &RUN_RESULT
    }
    fn feedback() -> &'static MsgDesc {
        &RUN_FEEDBACK
    }

    // unique_identifier_msgs/msg/UUID: every action's goal id.
    action_desc!(UUID, "unique_identifier_msgs", "UUID", ["uuid": T::Array(&T::UInt8, 16)]);
    action_desc!(RUN_GOAL, "seat_msgs", "Run_Goal", [
        "suspension": T::String, "scenario": T::String, "sink_rate": T::Float64,
        "shock_duration": T::Float64, "pulse_shape": T::String, "occupant": T::String,
        "vibration_frequency": T::Float64, "vibration_amplitude": T::Float64, "run_duration": T::Float64,
    ]);
    action_desc!(RUN_RESULT, "seat_msgs", "Run_Result", [
        "assessment": T::Nested(<InjuryAssessment as RosMsg>::desc), "message": T::String,
    ]);
    action_desc!(RUN_FEEDBACK, "seat_msgs", "Run_Feedback", [
        "sim_time": T::Float64, "stroke": T::Float64, "peak_seat_deceleration": T::Float64,
    ]);
    action_desc!(RUN_SEND_GOAL_REQUEST, "seat_msgs", "Run_SendGoal_Request", [
        "goal_id": T::Nested(uuid), "goal": T::Nested(goal),
    ]);
    action_desc!(RUN_SEND_GOAL_RESPONSE, "seat_msgs", "Run_SendGoal_Response", [
        "accepted": T::Bool, "stamp": T::Nested(<Time as RosMsg>::desc),
    ]);
    action_desc!(RUN_GET_RESULT_REQUEST, "seat_msgs", "Run_GetResult_Request", ["goal_id": T::Nested(uuid)]);
    action_desc!(RUN_GET_RESULT_RESPONSE, "seat_msgs", "Run_GetResult_Response", [
        "status": T::Int8, "result": T::Nested(result),
    ]);
    action_desc!(RUN_FEEDBACK_MESSAGE, "seat_msgs", "Run_FeedbackMessage", [
        "goal_id": T::Nested(uuid), "feedback": T::Nested(feedback),
    ]);

    /// Every type derived from Run.action, in rosidl's order.
    pub fn derived_types() -> [&'static MsgDesc; 8] {
        [
            &RUN_GOAL,
            &RUN_RESULT,
            &RUN_FEEDBACK,
            &RUN_SEND_GOAL_REQUEST,
            &RUN_SEND_GOAL_RESPONSE,
            &RUN_GET_RESULT_REQUEST,
            &RUN_GET_RESULT_RESPONSE,
            &RUN_FEEDBACK_MESSAGE,
        ]
    }
}

/// ros2-client's name for the action type, with the hashes of its derived types: every endpoint
/// of the action announces its type's hash in discovery, as ROS 2 does (the `action_msgs` ones,
/// cancel_goal and status, come from ros2-client).
pub fn run_action_type_name() -> ros2_client::ActionTypeName {
    use desc::*;
    let (pkg, ty) = RUN_ACTION;
    ros2_client::ActionTypeName::new(pkg, ty).with_type_hashes(ros2_client::ActionTypeHashes {
        send_goal: (RUN_SEND_GOAL_REQUEST.type_hash(), RUN_SEND_GOAL_RESPONSE.type_hash()),
        get_result: (RUN_GET_RESULT_REQUEST.type_hash(), RUN_GET_RESULT_RESPONSE.type_hash()),
        feedback_message: RUN_FEEDBACK_MESSAGE.type_hash(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The top-level keys of a JSON object, in the order they are written.
    struct Keys(Vec<String>);
    impl<'de> Deserialize<'de> for Keys {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            struct V;
            impl<'de> serde::de::Visitor<'de> for V {
                type Value = Keys;
                fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                    f.write_str("an object")
                }
                fn visit_map<A: serde::de::MapAccess<'de>>(self, mut m: A) -> Result<Keys, A::Error> {
                    let mut keys = Vec::new();
                    while let Some((k, _)) = m.next_entry::<String, serde::de::IgnoredAny>()? {
                        keys.push(k);
                    }
                    Ok(Keys(keys))
                }
            }
            d.deserialize_map(V)
        }
    }

    /// Field names of a struct in declaration order (serde writes them so).
    fn fields<T: Serialize>(v: &T) -> Vec<String> {
        serde_json::from_str::<Keys>(&serde_json::to_string(v).unwrap()).unwrap().0
    }

    /// The hashed descriptors say what the .action file says, type by type.
    #[test]
    fn the_descriptors_follow_the_action_file_field_by_field() {
        let parts = action_file_typed_fields(RUN_ACTION_FILE);
        for (d, part) in [&desc::RUN_GOAL, &desc::RUN_RESULT, &desc::RUN_FEEDBACK].into_iter().zip(&parts) {
            let fields: Vec<(String, String)> = d.fields.iter().map(|f| (f.ty.msg_name(), f.name.to_string())).collect();
            assert_eq!(&fields, part, "{}", d.full_name());
        }
    }

    #[test]
    fn the_rust_types_follow_the_action_file_field_by_field() {
        let parts = action_file_fields(RUN_ACTION_FILE);
        assert_eq!(parts.len(), 3, "goal, result, feedback");
        assert_eq!(fields(&RunGoal::default()), parts[0]);
        assert_eq!(fields(&RunResult::default()), parts[1]);
        assert_eq!(fields(&RunFeedback::default()), parts[2]);
    }
}
