//! `~/start_run` (std_srvs/srv/Trigger): start the plant's next run by a service call, as
//! `ros2 service call /seat_plant_node/start_run std_srvs/srv/Trigger` does. Answered at once: true
//! when a run will start, false with the reason while one is in progress. (The `start_run`
//! parameter stays: it costs nothing and labs' launch files set it.)

use serde::{Deserialize, Serialize};

/// std_srvs/srv/Trigger request: empty, which rosidl maps to one placeholder byte.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct TriggerRequest {
    pub structure_needs_at_least_one_member: u8,
}
impl ros2_client::Message for TriggerRequest {}

/// std_srvs/srv/Trigger response.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct TriggerResponse {
    pub success: bool,
    pub message: String,
}
impl ros2_client::Message for TriggerResponse {}

/// std_srvs/srv/Trigger_Request as REP-2011 describes it (rosidl's placeholder byte included).
pub static TRIGGER_REQUEST: seat_msgs::MsgDesc = seat_msgs::MsgDesc {
    package: "std_srvs",
    name: "Trigger_Request",
    fields: &[seat_msgs::desc::FieldDesc { name: "structure_needs_at_least_one_member", ty: seat_msgs::FieldType::UInt8 }],
    constants: &[],
    definition: "",
};

/// std_srvs/srv/Trigger_Response as REP-2011 describes it.
pub static TRIGGER_RESPONSE: seat_msgs::MsgDesc = seat_msgs::MsgDesc {
    package: "std_srvs",
    name: "Trigger_Response",
    fields: &[
        seat_msgs::desc::FieldDesc { name: "success", ty: seat_msgs::FieldType::Bool },
        seat_msgs::desc::FieldDesc { name: "message", ty: seat_msgs::FieldType::String },
    ],
    constants: &[],
    definition: "bool success\nstring message\n",
};

/// The `<node>/start_run` server, in the service mapping of `RMW_IMPLEMENTATION` (as the parameter
/// services).
pub fn create(node: &mut ros2_client::Node) -> Result<ros2_client::Server<TriggerRequest, TriggerResponse>, String> {
    let fqn = node.fully_qualified_name();
    let name = ros2_client::Name::new(&fqn, "start_run").map_err(|e| format!("start_run service name: {e:?}"))?;
    let mapping = ros2_client::ServiceMapping::from_rmw_implementation(std::env::var("RMW_IMPLEMENTATION").ok().as_deref());
    let qos = ros2_client::DEFAULT_PUBLISHER_QOS.history(ros2_client::qos::History::KeepLast { depth: 1 });
    // Its request and response endpoints announce the two messages' hashes, as rmw does.
    let ty = ros2_client::ServiceTypeName::new("std_srvs", "Trigger")
        .with_type_hashes(&TRIGGER_REQUEST.type_hash(), &TRIGGER_RESPONSE.type_hash());
    node.create_server(mapping, &name, &ty, qos.clone(), qos).map_err(|e| format!("start_run service: {e:?}"))
}

/// What a start request gets: `running` says whether a run is in progress.
pub fn answer(running: bool) -> TriggerResponse {
    if running {
        TriggerResponse { success: false, message: "a run is in progress: the next one can start when it ends".into() }
    } else {
        TriggerResponse { success: true, message: "run starting".into() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hashes rosidl generates for std_srvs/srv/Trigger's two messages: `rosidl_generator_c`'s
    /// `trigger__description.c` as micro-ROS ships it for Kilted (github.com/hpmicro/hpm_sdk,
    /// commit a52d08d1, middleware/microros/kilted/include/std_srvs/std_srvs/srv/detail/); its
    /// Trigger.srv is Jazzy's. What `start_run` announces is computed by seat_msgs' REP-2011 code.
    #[test]
    fn trigger_hashes_are_rosidls() {
        assert_eq!(TRIGGER_REQUEST.full_name(), "std_srvs/srv/Trigger_Request");
        assert_eq!(TRIGGER_REQUEST.type_hash(), "RIHS01_d010825374ce8918e72bfd826c82603e60f45419e932ea976f807b74a863a199");
        assert_eq!(TRIGGER_RESPONSE.type_hash(), "RIHS01_2d946c21e2fc3f1e9ca6986a8191d85fcc70097a8bb7771a053564bc47009cdf");
    }
}
