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

/// The `<node>/start_run` server, in the service mapping of `RMW_IMPLEMENTATION` (as the parameter
/// services).
pub fn create(node: &mut ros2_client::Node) -> Result<ros2_client::Server<TriggerRequest, TriggerResponse>, String> {
    let fqn = node.fully_qualified_name();
    let name = ros2_client::Name::new(&fqn, "start_run").map_err(|e| format!("start_run service name: {e:?}"))?;
    let mapping = ros2_client::ServiceMapping::from_rmw_implementation(std::env::var("RMW_IMPLEMENTATION").ok().as_deref());
    let qos = ros2_client::DEFAULT_PUBLISHER_QOS.history(ros2_client::qos::History::KeepLast { depth: 1 });
    node.create_server(mapping, &name, &ros2_client::ServiceTypeName::new("std_srvs", "Trigger"), qos.clone(), qos)
        .map_err(|e| format!("start_run service: {e:?}"))
}

/// What a start request gets: `running` says whether a run is in progress.
pub fn answer(running: bool) -> TriggerResponse {
    if running {
        TriggerResponse { success: false, message: "a run is in progress: the next one can start when it ends".into() }
    } else {
        TriggerResponse { success: true, message: "run starting".into() }
    }
}
