//! What seat_plant_node and mr_controller_node share, kept out of both binaries so each stays a
//! thin shell: the physical model exposed as ROS parameters (`model.<section>.<key>`, the
//! paper's Table 1 as their defaults, a `model_config_file` TOML in between), range-checked
//! run parameters from [`seat_config::limits`], topic creation from the [`seat_msgs::topics`]
//! table, header stamps, and the rig's instruments on standard topics ([`sensor_wire`]).

pub mod admission;
pub mod diagnostics;
pub mod param_table;
pub mod peer_names;
pub mod qos_watch;
pub mod sensor_wire;
pub mod start_service;

use ros2_client::{Node, ParameterValue};
use ros_node_kit::NodeIdentity;
use rustdds::Topic;
use seat_config::{Config, Limit, ModelConfig};
use seat_msgs::builtin_interfaces::Time;
use seat_msgs::std_msgs::Header;
use serde_json::Value;

/// Prefix of the model parameters.
pub const MODEL_PREFIX: &str = "model.";
/// The frame every seat_msgs header names: the seat's floor mount.
pub const FRAME_ID: &str = "seat_base";

#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    #[error("{0}")]
    Config(#[from] seat_config::ConfigError),
    #[error("parameter `{name}`: {why}")]
    Param { name: String, why: String },
    #[error("{0}")]
    Kit(String),
}

/// A JSON leaf of the flattened config as a ROS parameter value.
pub fn json_to_param(v: &Value) -> ParameterValue {
    match v {
        Value::Bool(b) => ParameterValue::Boolean(*b),
        Value::Number(n) if n.is_i64() || n.is_u64() => ParameterValue::Integer(n.as_i64().unwrap_or(i64::MAX)),
        Value::Number(n) => ParameterValue::Double(n.as_f64().unwrap_or(f64::NAN)),
        Value::String(s) => ParameterValue::String(s.clone()),
        Value::Array(a) => ParameterValue::DoubleArray(a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect()),
        Value::Null | Value::Object(_) => ParameterValue::NotSet,
    }
}

/// Which model keys a node declares as `model.<key>` parameters.
#[derive(Debug, Clone, Copy)]
pub enum ModelKeys<'a> {
    All,
    /// Only these (the controller: the keys its laws read).
    Only(&'a [&'a str]),
    /// All but these (the plant: all but the controller's τ and δ).
    Except(&'a [&'a str]),
}

impl ModelKeys<'_> {
    pub fn includes(&self, key: &str) -> bool {
        match self {
            ModelKeys::All => true,
            ModelKeys::Only(keys) => keys.contains(&key),
            ModelKeys::Except(keys) => !keys.contains(&key),
        }
    }
}

/// The model parameters (`model.*`) of `cfg` with the keys `keys` includes.
pub fn model_parameters(cfg: &ModelConfig, keys: ModelKeys) -> Vec<(String, ParameterValue)> {
    cfg.flatten().into_iter().filter(|(k, _)| keys.includes(k)).map(|(k, v)| (format!("{MODEL_PREFIX}{k}"), json_to_param(&v))).collect()
}

/// Loads the base config: the paper's, or the TOML file named by `model_config_file` ("" = none).
pub fn base_config(model_config_file: &str) -> Result<Config, NodeError> {
    if model_config_file.is_empty() {
        Ok(Config::default())
    } else {
        Ok(Config::from_toml_file(std::path::Path::new(model_config_file))?)
    }
}

/// `base` with every `model.*` parameter applied, validated (errors name the parameter).
pub fn config_from_parameters(base: &ModelConfig, params: &[(String, ParameterValue)]) -> Result<ModelConfig, NodeError> {
    let entries: Vec<(String, Value)> = params
        .iter()
        .filter_map(|(k, v)| k.strip_prefix(MODEL_PREFIX).map(|key| (key.to_string(), ros_node_kit::params::to_json(v))))
        .collect();
    base.with_overrides(&entries).map_err(|e| NodeError::Param { name: "model.*".into(), why: e.to_string() })
}

/// Every declared parameter's current value, read back from the node (after `ros2 param set`).
pub fn current_parameters(node: &Node, names: &[String]) -> Vec<(String, ParameterValue)> {
    names.iter().filter_map(|n| node.get_parameter(n).map(|v| (n.clone(), v))).collect()
}

/// Reads a string parameter.
pub fn param_string(params: &[(String, ParameterValue)], name: &str) -> Result<String, NodeError> {
    match ros_node_kit::params::get(params, name) {
        Some(v) => ros_node_kit::as_string(name, v).map_err(|e| NodeError::Kit(e.to_string())),
        None => Err(NodeError::Param { name: name.into(), why: "not declared".into() }),
    }
}

/// Reads a number parameter and checks it against its [`Limit`] (errors name the parameter and
/// the range).
pub fn param_f64(params: &[(String, ParameterValue)], name: &str, limit: &Limit) -> Result<f64, NodeError> {
    let v = ros_node_kit::params::get_f64(params, name).map_err(|e| NodeError::Kit(e.to_string()))?;
    Ok(limit.check(name, v)?)
}

/// Reads a yield-force parameter and checks it lies in [0, mr_damper.max_yield_force] of `model`.
pub fn param_yield_force(params: &[(String, ParameterValue)], name: &str, model: &ModelConfig) -> Result<f64, NodeError> {
    let v = ros_node_kit::params::get_f64(params, name).map_err(|e| NodeError::Kit(e.to_string()))?;
    Ok(seat_config::check_yield_force(name, v, model)?)
}

/// Reads a bool parameter.
pub fn param_bool(params: &[(String, ParameterValue)], name: &str) -> Result<bool, NodeError> {
    match ros_node_kit::params::get(params, name) {
        Some(v) => ros_node_kit::as_bool(name, v).map_err(|e| NodeError::Kit(e.to_string())),
        None => Err(NodeError::Param { name: name.into(), why: "not declared".into() }),
    }
}

/// Creates a topic of the [`seat_msgs::topics::typed`] table (relative names resolved and
/// remapped for this node), with its type and QoS. Returns the topic and its resolved name.
pub fn create_topic<M: seat_msgs::RosMsg>(
    node: &Node,
    id: &NodeIdentity,
    topic: &seat_msgs::topics::Topic<M>,
) -> Result<(Topic, String), NodeError> {
    let resolved = id.resolve_topic(topic.name).map_err(|e| NodeError::Kit(e.to_string()))?;
    let ros_name = ros_node_kit::to_ros2_name(&resolved).map_err(|e| NodeError::Kit(e.to_string()))?;
    let dds_topic = node
        .create_topic(&ros_name, topic.type_name(), &topic.qos)
        .map_err(|e| NodeError::Kit(format!("create topic {resolved}: {e:?}")))?;
    Ok((dds_topic, resolved))
}

/// A seat_msgs header at time `t` (s).
pub fn header(t: f64) -> Header {
    Header { stamp: Time::from_secs_f64(t), frame_id: FRAME_ID.into() }
}

/// Seconds of a header stamp.
pub fn stamp_seconds(h: &Header) -> f64 {
    h.stamp.as_secs_f64()
}

/// What both nodes resolve before they create their DDS node.
pub struct Startup {
    pub ros: ros_node_kit::RosArgs,
    pub dds: ros_node_kit::DdsEnv,
    pub id: NodeIdentity,
    /// The paper's configuration, or the `model_config_file` named by the parameters.
    pub base: Config,
    /// Every parameter with its start-up value: defaults < model_config_file < params files < -p.
    pub params: Vec<(String, ParameterValue)>,
}

/// Parses `--ros-args` (the rest through clap, for `--help`), sets up logging, reads the
/// `ROS_*` environment, resolves the node's name and its parameters. `defaults(cfg, file)`
/// gives every parameter's default for a model configuration and its file name.
pub fn startup(
    node_name: &'static str,
    about: &'static str,
    defaults: impl Fn(&Config, &str) -> Vec<(String, ParameterValue)>,
) -> Result<Startup, Box<dyn std::error::Error>> {
    let (ros, rest) = ros_node_kit::RosArgs::from_env()?;
    // Exits by itself: 0 for --help, 2 with a usage message for anything unknown.
    clap::Command::new(node_name).about(about).get_matches_from(rest);
    ros_node_kit::init_logging(&ros)?;
    let dds = ros_node_kit::DdsEnv::from_env()?;
    let id = NodeIdentity::new(node_name, "/", &ros)?;
    let resolve = |d: Vec<(String, ParameterValue)>| {
        let refs: Vec<(&str, ParameterValue)> = d.iter().map(|(k, v)| (k.as_str(), v.clone())).collect();
        ros_node_kit::resolve_parameters(&ros, &id, &refs)
    };
    // model_config_file is itself a parameter: resolve once with Table 1 to find it, then again
    // with its values as the defaults, so files and -p still win over it.
    let first = resolve(defaults(&Config::default(), ""))?;
    let file = param_string(&first, "model_config_file")?;
    let base = base_config(&file)?;
    let declared = defaults(&base, &file);
    let mut params = resolve(declared.clone())?;
    // As rcl does, an override naming no parameter of this node is not declared; unlike a
    // silent rcl, say so (a misspelt `-p sink_rte:=8` would otherwise change nothing quietly).
    params.retain(|(name, _)| {
        let known = declared.iter().any(|(d, _)| d == name);
        if !known {
            tracing::warn!("parameter override `{name}` matches no parameter of {node_name}: ignored");
        }
        known
    });
    Ok(Startup { ros, dds, id, base, params })
}

/// The node's parameter store behind the standard parameter services: a set is validated
/// against the whole candidate set (`check`), unless `refuse` says no first; accepted values
/// land in the store and raise `changed`. Re-declaring or setting an unchanged value is always
/// accepted (ros2-client validates the declarations at node creation too).
#[derive(Clone)]
pub struct ParameterStore {
    pub values: std::sync::Arc<std::sync::Mutex<Vec<(String, ParameterValue)>>>,
    pub changed: std::sync::Arc<std::sync::atomic::AtomicBool>,
    /// Raised on every accepted change (a node waits on it instead of polling).
    pub notify: std::sync::Arc<tokio::sync::Notify>,
}

impl ParameterStore {
    pub fn new(params: &[(String, ParameterValue)]) -> Self {
        ParameterStore {
            values: std::sync::Arc::new(std::sync::Mutex::new(params.to_vec())),
            changed: std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false)),
            notify: std::sync::Arc::new(tokio::sync::Notify::new()),
        }
    }

    /// A copy of the current values.
    pub fn snapshot(&self) -> Vec<(String, ParameterValue)> {
        self.values.lock().unwrap().clone()
    }

    /// True once after any accepted change.
    pub fn take_changed(&self) -> bool {
        self.changed.swap(false, std::sync::atomic::Ordering::SeqCst)
    }

    /// `options` with the validator and set action of this store.
    pub fn hooks(
        &self,
        options: ros2_client::NodeOptions,
        refuse: impl Fn(&str) -> Option<String> + Send + Sync + 'static,
        check: impl Fn(&[(String, ParameterValue)]) -> Result<(), String> + Send + Sync + 'static,
    ) -> ros2_client::NodeOptions {
        let (vstore, sstore, changed, notify) = (self.values.clone(), self.values.clone(), self.changed.clone(), self.notify.clone());
        options
            .parameter_validator(Box::new(move |name, value| {
                let mut candidate = vstore.lock().unwrap().clone();
                let Some(slot) = candidate.iter_mut().find(|(n, _)| n == name) else {
                    return Err(format!("unknown parameter `{name}`"));
                };
                if slot.1 == *value {
                    return Ok(());
                }
                if let Some(why) = refuse(name) {
                    return Err(why);
                }
                slot.1 = value.clone();
                check(&candidate)
            }))
            .parameter_set_action(Box::new(move |name, value| {
                if let Some(slot) = sstore.lock().unwrap().iter_mut().find(|(n, _)| n == name) {
                    if slot.1 != *value {
                        slot.1 = value.clone();
                        changed.store(true, std::sync::atomic::Ordering::SeqCst);
                        notify.notify_one();
                    }
                }
                Ok(())
            }))
    }
}

/// What `ros2 param describe` and rqt_reconfigure show for a parameter, from the same table that
/// validates it: the description with its unit, the allowed range as `additional_constraints`
/// (`finite, (0, 100] m/s`), a floating-point range when both bounds are finite (ROS ranges are
/// inclusive: an exclusive bound is the range's end and the constraint text says it is excluded),
/// and `read_only` for what is read at start-up only.
pub fn descriptor(name: &str, description: &str, limit: Option<&Limit>, read_only: bool) -> ros2_client::parameters::ParameterDescriptor {
    use ros2_client::parameters::{NumericRange, ParameterDescriptor, ParameterType};
    let (range, mut constraints) = match limit {
        Some(l) => match l.bounds() {
            (Some(from_value), Some(to_value)) => (NumericRange::FloatingPointRange { from_value, to_value, step: 0.0 }, l.allowed()),
            _ => (NumericRange::NotSpecified, l.allowed()),
        },
        None => (NumericRange::NotSpecified, String::new()),
    };
    if read_only {
        constraints = if constraints.is_empty() { "read at start-up only".into() } else { format!("{constraints}; read at start-up only") };
    }
    let description = match limit.map(|l| l.unit).filter(|u| !u.is_empty()) {
        Some(unit) => format!("{description} [{unit}]"),
        None => description.to_string(),
    };
    ParameterDescriptor {
        name: name.to_string(),
        // The store fills in the type from the current value.
        param_type: ParameterType::NotSet,
        description,
        additional_constraints: constraints,
        read_only,
        dynamic_typing: false,
        range,
    }
}

/// The descriptor of a `model.<key>` parameter, from the model's limits table.
pub fn model_descriptor(name: &str) -> Option<ros2_client::parameters::ParameterDescriptor> {
    let key = name.strip_prefix(MODEL_PREFIX)?;
    match seat_config::limits::model(key) {
        Some(l) => Some(descriptor(name, l.description, Some(l), false)),
        None => seat_config::READINGS.iter().find(|(k, _)| *k == key).map(|(_, what)| descriptor(name, what, None, false)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_match_the_offline_quantisation() {
        // The offline engine hands the controller sim_time stamp times; the nodes get them from
        // the header. They must be the same f64 for lockstep == offline, bit for bit.
        for k in 0..20000u64 {
            let t = k as f64 * 1e-4;
            assert_eq!(stamp_seconds(&header(t)).to_bits(), sim_time::stamp_seconds(t).to_bits(), "at {t}");
        }
    }

    #[test]
    fn model_parameters_round_trip() {
        let cfg = ModelConfig::default();
        let p = model_parameters(&cfg, ModelKeys::All);
        assert!(p.iter().all(|(k, _)| !k.starts_with("model.crash") && !k.starts_with("model.numerics")), "{p:?}");
        assert!(p.iter().any(|(k, v)| k == "model.pelvis.mass" && *v == ParameterValue::Double(29.0)));
        assert!(p.iter().any(|(k, v)| k == "model.upper_torso.k3_reading" && matches!(v, ParameterValue::String(_))));
        assert_eq!(config_from_parameters(&cfg, &p).unwrap(), cfg);
        let bad = vec![("model.head.mass".to_string(), ParameterValue::Double(-1.0))];
        let e = config_from_parameters(&cfg, &bad).unwrap_err().to_string();
        assert!(e.contains("head.mass"), "{e}");
        let only = model_parameters(&cfg, ModelKeys::Only(&["spring.k1"]));
        assert_eq!(only, vec![("model.spring.k1".to_string(), ParameterValue::Double(22600.0))]);
    }
}
