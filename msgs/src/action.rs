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
    text.split("\n---")
        .map(|part| {
            part.lines()
                .map(|l| l.split('#').next().unwrap_or("").trim())
                .filter(|l| !l.is_empty())
                .filter_map(|l| l.split_whitespace().nth(1).map(str::to_string))
                .collect()
        })
        .collect()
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

    #[test]
    fn the_rust_types_follow_the_action_file_field_by_field() {
        let parts = action_file_fields(RUN_ACTION_FILE);
        assert_eq!(parts.len(), 3, "goal, result, feedback");
        assert_eq!(fields(&RunGoal::default()), parts[0]);
        assert_eq!(fields(&RunResult::default()), parts[1]);
        assert_eq!(fields(&RunFeedback::default()), parts[2]);
    }
}
