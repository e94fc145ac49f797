//! The controller's ROS parameters: names, defaults (the model configuration) and the law they
//! make. Only the model keys the law reads are declared, so every declared parameter matters.

use mr_control::{ControlLaw, ControllerParams, RclfParams};
use ros2_client::ParameterValue;
use seat_config::{Config, ModelConfig};

pub type Params = Vec<(String, ParameterValue)>;

/// The model keys the law reads (Eq. 30 and the clip/lag); only these are parameters here.
pub const LAW_KEYS: [&str; 12] = [
    "spring.k1",
    "mr_damper.c1",
    "mr_damper.lambda1",
    "mr_damper.lambda2",
    "mr_damper.max_yield_force",
    "mr_damper.tau",
    "controller.delta_gain",
    "seat.mass",
    "pelvis.mass",
    "upper_torso.mass",
    "viscera.mass",
    "head.mass",
];

pub fn defaults(cfg: &Config, file: &str) -> Params {
    let mut d: Params = vec![
        ("law".into(), ParameterValue::String("rclf".into())),
        ("constant_force".into(), ParameterValue::Double(cfg.model.mr_damper.passive_yield_force)),
        ("model_config_file".into(), ParameterValue::String(file.into())),
        ("use_sim_time".into(), ParameterValue::Boolean(false)),
        ("stamp_tolerance".into(), ParameterValue::Double(0.001)),
        ("input".into(), ParameterValue::String("state".into())),
        ("impact_velocity".into(), ParameterValue::Double(0.0)),
    ];
    d.extend(seat_node::model_parameters(&cfg.model, Some(&LAW_KEYS)));
    d
}

/// Every declared parameter's descriptor (`ros2 param describe`), from the limits table.
pub fn descriptors(cfg: &Config) -> Vec<ros2_client::parameters::ParameterDescriptor> {
    use seat_config::limits;
    defaults(cfg, "")
        .iter()
        .map(|(name, _)| {
            let read_only = refusal(name).is_some();
            if let Some(d) = seat_node::model_descriptor(name) {
                return d;
            }
            let (text, limit) = match name.as_str() {
                "law" => ("the yield-force law: rclf (the paper's Sontag RCLF, Eqs. 22-30) | constant | off", None),
                "constant_force" => ("F0 of the constant law, at most model.mr_damper.max_yield_force", Some(&limits::YIELD_FORCE)),
                "model_config_file" => ("TOML file of the model (Table 1 overrides) and [sensors.estimator]", None),
                "use_sim_time" => ("stamp commands with /clock's sim time", None),
                "stamp_tolerance" => (limits::STAMP_TOLERANCE.description, Some(&limits::STAMP_TOLERANCE)),
                "input" => ("state (read seat/state) | sensors (estimate from seat/sensors/*, seat/state as the tick)", None),
                "impact_velocity" => (limits::IMPACT_VELOCITY.description, Some(&limits::IMPACT_VELOCITY)),
                other => panic!("parameter `{other}` has no description"),
            };
            seat_node::descriptor(name, text, limit, read_only)
        })
        .collect()
}

/// Why a parameter cannot be set at run time (None: it can; it applies from the next run).
pub fn refusal(name: &str) -> Option<String> {
    (name == "model_config_file" || name == "use_sim_time" || name == "input")
        .then(|| format!("`{name}` is read at start-up only; restart the node to change it"))
}

/// What the node's parameters make: the law, and how far back a stamp may jitter, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub law: ControllerParams,
    pub stamp_tolerance: f64,
    /// `input`: read the law's inputs from `seat/state`, or estimate them from the sensor topics.
    pub input: Input,
    /// `impact_velocity` (m/s downward) when no light-gate message comes; None when 0 (unset).
    pub impact_velocity: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    State,
    Sensors,
}

/// The node's settings from its parameters; errors name the parameter and its range.
pub fn settings(base: &ModelConfig, p: &Params) -> Result<Settings, String> {
    let stamp_tolerance = seat_node::param_f64(p, "stamp_tolerance", &seat_config::limits::STAMP_TOLERANCE).map_err(|e| e.to_string())?;
    let input = match seat_node::param_string(p, "input").map_err(|e| e.to_string())?.as_str() {
        "state" => Input::State,
        "sensors" => Input::Sensors,
        other => return Err(format!("parameter `input` = `{other}`: allowed state (seat/state), sensors (seat/sensors/*)")),
    };
    let v = seat_node::param_f64(p, "impact_velocity", &seat_config::limits::IMPACT_VELOCITY).map_err(|e| e.to_string())?;
    Ok(Settings { law: controller_params(base, p)?, stamp_tolerance, input, impact_velocity: (v > 0.0).then_some(v) })
}

/// The controller's parameters from the node's parameters; errors name the parameter.
pub fn controller_params(base: &ModelConfig, p: &Params) -> Result<ControllerParams, String> {
    let cfg = seat_node::config_from_parameters(base, p).map_err(|e| e.to_string())?;
    let law = match seat_node::param_string(p, "law").map_err(|e| e.to_string())?.as_str() {
        "rclf" => ControlLaw::Rclf(RclfParams::from_model(&cfg)),
        "constant" => ControlLaw::Constant(seat_node::param_yield_force(p, "constant_force", &cfg).map_err(|e| e.to_string())?),
        "off" => ControlLaw::Off,
        other => return Err(format!("parameter `law` = `{other}`: allowed rclf, constant, off")),
    };
    let params = ControllerParams::from_model(&cfg, law);
    params.validate().map_err(|e| e.to_string())?;
    Ok(params)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(p: &mut Params, name: &str, v: ParameterValue) {
        p.iter_mut().find(|(n, _)| n == name).unwrap().1 = v;
    }

    #[test]
    fn every_parameter_changes_the_law_or_is_refused_with_a_reason() {
        let cfg = Config::default();
        let defaults = defaults(&cfg, "");
        assert_eq!(defaults.iter().filter(|(n, _)| n.starts_with("model.")).count(), LAW_KEYS.len());
        let mut refused = Vec::new();
        for (name, value) in &defaults {
            if let Some(why) = refusal(name) {
                assert!(why.contains(name.as_str()) && why.contains("start-up"), "{why}");
                refused.push(name.as_str());
                continue;
            }
            let mut before = defaults.clone();
            let other = match (name.as_str(), value) {
                ("law", _) => ParameterValue::String("constant".into()),
                ("impact_velocity", _) => ParameterValue::Double(6.0),
                ("constant_force", ParameterValue::Double(f)) => {
                    // Only the constant law reads it.
                    set(&mut before, "law", ParameterValue::String("constant".into()));
                    ParameterValue::Double(f * 0.5)
                }
                ("model.mr_damper.max_yield_force", ParameterValue::Double(f)) => ParameterValue::Double(f * 1.1),
                (_, ParameterValue::Double(f)) => ParameterValue::Double(f * 0.9),
                (n, v) => panic!("{n}: no other value for {v:?}"),
            };
            let mut after = before.clone();
            set(&mut after, name, other.clone());
            let a = settings(&cfg.model, &before).unwrap();
            let b = settings(&cfg.model, &after).unwrap_or_else(|e| panic!("{name} = {other:?} refused: {e}"));
            assert_ne!(a, b, "{name}: setting it changes nothing");
        }
        assert_eq!(refused, ["model_config_file", "use_sim_time", "input"]);
    }

    #[test]
    fn every_parameter_describes_itself() {
        let cfg = Config::default();
        let d = descriptors(&cfg);
        assert_eq!(d.len(), defaults(&cfg, "").len());
        assert!(d.iter().all(|x| x.description.len() > 10 && x.read_only == refusal(&x.name).is_some()), "{d:?}");
        let tau = d.iter().find(|x| x.name == "model.mr_damper.tau").unwrap();
        assert!(tau.description.contains("lag") && tau.description.ends_with("[s]"), "{tau:?}");
    }

    #[test]
    fn bad_values_name_the_parameter() {
        let cfg = Config::default();
        for (name, v, expect) in [
            ("law", ParameterValue::String("pid".into()), "rclf, constant, off"),
            ("model.mr_damper.tau", ParameterValue::Double(0.0), "mr_damper.tau"),
            ("model.seat.mass", ParameterValue::Double(f64::NAN), "seat.mass"),
        ] {
            let mut p = defaults(&cfg, "");
            set(&mut p, name, v);
            let e = controller_params(&cfg.model, &p).unwrap_err();
            assert!(e.contains(expect), "{name}: {e}");
        }
        let mut p = defaults(&cfg, "");
        set(&mut p, "law", ParameterValue::String("constant".into()));
        set(&mut p, "constant_force", ParameterValue::Double(1600.0));
        let e = controller_params(&cfg.model, &p).unwrap_err();
        assert!(e.contains("constant_force") && e.contains("max_yield_force"), "{e}");
    }
}
