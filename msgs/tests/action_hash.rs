//! The REP-2011 hashes of an action's endpoints, as ROS 2 announces them: the types rosidl derives
//! from a `.action` file (`<A>_SendGoal_Request`, …) and the `action_msgs` types every action uses,
//! computed with this crate's code and checked against the values rosidl itself generated.

#[macro_use]
mod common;

use seat_msgs::action::desc::{self as run, UUID};
use seat_msgs::{FieldType as T, MsgDesc, RosMsg, Time};

fn uuid() -> &'static MsgDesc {
    &UUID
}

/// Each descriptor's REP-2011 hash is `RIHS01_` + the hex given.
fn assert_hashes(want: &[(&MsgDesc, &str)]) {
    for (d, hash) in want {
        assert_eq!(d.type_hash(), format!("RIHS01_{hash}"), "{}", d.full_name());
    }
}

// action_msgs (Jazzy's msg/GoalInfo.msg, GoalStatus.msg, GoalStatusArray.msg, srv/CancelGoal.srv;
// constants are not hashed).
desc!(GOAL_INFO, goal_info, "action_msgs", "GoalInfo", ["goal_id": T::Nested(uuid), "stamp": T::Nested(Time::desc)]);
desc!(GOAL_STATUS, goal_status, "action_msgs", "GoalStatus", ["goal_info": T::Nested(goal_info), "status": T::Int8]);
desc!(GOAL_STATUS_ARRAY, _gsa, "action_msgs", "GoalStatusArray", ["status_list": T::Sequence(&T::Nested(goal_status))]);
desc!(CANCEL_GOAL_RQ, _cq, "action_msgs", "CancelGoal_Request", ["goal_info": T::Nested(goal_info)]);
desc!(CANCEL_GOAL_RS, _cs, "action_msgs", "CancelGoal_Response",
      ["return_code": T::Int8, "goals_canceling": T::Sequence(&T::Nested(goal_info))]);

/// Against `rosidl_generator_c`'s `<type>__description.c` for Kilted as micro-ROS ships them
/// (github.com/hpmicro/hpm_sdk, commit a52d08d1, middleware/microros/kilted/include/action_msgs/
/// and the UUID hash those files expect); action_msgs and unique_identifier_msgs are unchanged
/// since Jazzy.
#[test]
fn action_msgs_hash_as_rosidl_generates() {
    assert_hashes(&[
        (&UUID, "1b8e8aca958cbea28fe6ef60bf6c19b683c97a9ef60bb34752067d0f2f7ab437"),
        (&GOAL_INFO, "6398fe763154554353930716b225947f93b672f0fb2e49fdd01bb7a7e37933e9"),
        (&GOAL_STATUS, "32f4cfd717735d17657e1178f24431c1ce996c878c515230f6c5b3476819dbb9"),
        (&GOAL_STATUS_ARRAY, "6c1684b00f177d37438febe6e709fc4e2b0d4248dca4854946f9ed8b30cda83e"),
        (&CANCEL_GOAL_RQ, "3d3c84653c1f96918086887e1dcb236faec88b81a5b14fd4cf4840065bcdf8af"),
        (&CANCEL_GOAL_RS, "35e682cf3f510e83c70a82a4aac888496dedee56773bf9d8e5e0aa81f9e1c960"),
    ]);
}

/// What ros2-client announces on every action's cancel_goal service and status topic.
#[test]
fn ros2_client_announces_the_action_msgs_hashes_computed_here() {
    use ros2_client::type_hash as th;
    assert_eq!(th::CANCEL_GOAL, (CANCEL_GOAL_RQ.type_hash().as_str(), CANCEL_GOAL_RS.type_hash().as_str()));
    assert_eq!(th::GOAL_STATUS_ARRAY, GOAL_STATUS_ARRAY.type_hash());
}

// roomie_msgs/action/PerformTask (a lab's action, whose generated description lists every field;
// see below), derived exactly as seat_msgs derives Run's types.
desc!(PT_GOAL, pt_goal, "roomie_msgs", "PerformTask_Goal", [
    "robot_id": T::Int32, "task_id": T::Int32, "task_type_id": T::Int32, "task_status_id": T::Int32,
    "target_location_id": T::Int32, "pickup_location_id": T::Int32, "order_info": T::String,
]);
desc!(PT_RESULT, pt_result, "roomie_msgs", "PerformTask_Result",
      ["robot_id": T::Int32, "task_id": T::Int32, "success": T::Bool, "message": T::String]);
desc!(PT_FEEDBACK, pt_feedback, "roomie_msgs", "PerformTask_Feedback",
      ["robot_id": T::Int32, "task_id": T::Int32, "task_status_id": T::Int32]);
desc!(PT_SEND_GOAL_RQ, _p1, "roomie_msgs", "PerformTask_SendGoal_Request",
      ["goal_id": T::Nested(uuid), "goal": T::Nested(pt_goal)]);
desc!(PT_SEND_GOAL_RS, _p2, "roomie_msgs", "PerformTask_SendGoal_Response",
      ["accepted": T::Bool, "stamp": T::Nested(Time::desc)]);
desc!(PT_GET_RESULT_RQ, _p3, "roomie_msgs", "PerformTask_GetResult_Request", ["goal_id": T::Nested(uuid)]);
desc!(PT_GET_RESULT_RS, _p4, "roomie_msgs", "PerformTask_GetResult_Response",
      ["status": T::Int8, "result": T::Nested(pt_result)]);
desc!(PT_FEEDBACK_MESSAGE, _p5, "roomie_msgs", "PerformTask_FeedbackMessage",
      ["goal_id": T::Nested(uuid), "feedback": T::Nested(pt_feedback)]);

/// The derivation rule (type names `<pkg>/action/<A>_…`, the fields rosidl_parser's `Action`
/// adds) against an action rosidl compiled: `rosidl_generator_c`'s
/// `perform_task__description.c` in an install tree (github.com/jinhyuk2me/Roomie, commit
/// 24c4e8e7, install/roomie_msgs/include/roomie_msgs/roomie_msgs/action/detail/), which lists
/// each type's fields beside its hash. (Generated headers of example_interfaces' and test_msgs'
/// Fibonacci were tried first: their goals hash otherwise than `int32 order` does, so those
/// trees were not built from the .action files we know, and they prove nothing either way.)
#[test]
fn an_actions_derived_types_hash_as_rosidl_generates() {
    assert_hashes(&[
        (&PT_GOAL, "a1fe9fae120505524afa3975ec8282ebd22356eca5fbaa0d8f8968302f10c4a2"),
        (&PT_RESULT, "2ece17698376b3e4021d08ac4e6f57ce990a31ac91c5bb932fb6d05053075e81"),
        (&PT_FEEDBACK, "a17e26a68f8f57443f5bc3ea92d68a65da0dce97c509324856aabef922ec657c"),
        (&PT_SEND_GOAL_RQ, "a172d6d9e0fb3836c69ae7f5d2deebb62e326f2ce788193df19d616b45b54afd"),
        (&PT_SEND_GOAL_RS, "6303a074a702581dbb8f3d9e5b0eb820c4c78235a3cc511afb4fb8275b747cb5"),
        (&PT_GET_RESULT_RQ, "faa3b22cc7002050bd2663ddbffb5575693127bff6fd4844136b05c7f401f9df"),
        (&PT_GET_RESULT_RS, "af03b8bbea4ee7c7508d5a41d59986fabf00f84d14a38c1eea6166ebf318ed11"),
        (&PT_FEEDBACK_MESSAGE, "63e1850aa8311ae4d68dfe45c4b6ee665e680554372d90d918c3280e22bfe68c"),
    ]);
}

/// Run's derived types are built as PerformTask's: the same shapes around Run's goal, result and
/// feedback (so the rule checked above is the one used), and their hashes pinned; the action
/// type name the plant serves carries exactly these.
#[test]
fn run_actions_derived_types_are_perform_tasks_shapes_and_pinned() {
    let shape = |d: &MsgDesc| d.fields.iter().map(|f| (f.name, f.ty.msg_name().replace("PerformTask", "Run"))).collect::<Vec<_>>();
    let pairs = [
        (&run::RUN_SEND_GOAL_REQUEST, &PT_SEND_GOAL_RQ),
        (&run::RUN_SEND_GOAL_RESPONSE, &PT_SEND_GOAL_RS),
        (&run::RUN_GET_RESULT_REQUEST, &PT_GET_RESULT_RQ),
        (&run::RUN_GET_RESULT_RESPONSE, &PT_GET_RESULT_RS),
        (&run::RUN_FEEDBACK_MESSAGE, &PT_FEEDBACK_MESSAGE),
    ];
    for (r, f) in pairs {
        assert_eq!(r.full_name(), f.full_name().replace("roomie_msgs", "seat_msgs").replace("PerformTask", "Run"));
        assert_eq!(shape(r).iter().map(|(n, _)| *n).collect::<Vec<_>>(), shape(f).iter().map(|(n, _)| *n).collect::<Vec<_>>());
        for ((_, rt), (_, ft)) in shape(r).iter().zip(shape(f)) {
            // The goal, result and feedback are Run's own; everything else is the same type.
            let ft = ft.replace("roomie_msgs", "seat_msgs");
            assert_eq!(rt, &ft, "{}", r.full_name());
        }
    }
    let hashes = seat_msgs::action::run_action_type_name();
    let h = hashes.type_hashes().expect("the run action's hashes");
    assert_eq!(h.send_goal, (run::RUN_SEND_GOAL_REQUEST.type_hash(), run::RUN_SEND_GOAL_RESPONSE.type_hash()));
    assert_eq!(h.get_result, (run::RUN_GET_RESULT_REQUEST.type_hash(), run::RUN_GET_RESULT_RESPONSE.type_hash()));
    assert_eq!(h.feedback_message, run::RUN_FEEDBACK_MESSAGE.type_hash());
    // Pinned: a change to Run.action changes these (and ROS 2 peers built from the old file then
    // report a mismatch); regenerate by printing `type_hash()` of each.
    let pinned = [
        (&run::RUN_SEND_GOAL_REQUEST, "RIHS01_38ce1d256cc852b24c58d585a999f65bc9148e1683b2edcd8f926ca8375e36d2"),
        (&run::RUN_SEND_GOAL_RESPONSE, "RIHS01_f2184a130b0c2ea11879b4f0f1837f4b26458313e9385717d35573c529aecaaa"),
        (&run::RUN_GET_RESULT_REQUEST, "RIHS01_b733f6e923a987a6e085f60044f40964b30565821b8e54db4ae01f4a4a6c7042"),
        (&run::RUN_GET_RESULT_RESPONSE, "RIHS01_7013b18cb51caa3277e29d4a3e4b153de033d87ebacebc4ba577b0143c5176b2"),
        (&run::RUN_FEEDBACK_MESSAGE, "RIHS01_22d84fe884d08d145c1d630b24f30eab99a13f824af2aaaad24f92fba0c2120e"),
    ];
    for (d, hash) in pinned {
        assert_eq!(d.type_hash(), hash, "{}", d.full_name());
    }
}
