//! The controller's ROS parameters, each declared once ([`PARAMETERS`]: name, type, default,
//! description, range or allowed names, start-up only), and the law they make. Only the model keys
//! the law reads are declared, so every declared parameter matters.

use mr_control::{ControlLaw, ControllerParams, LawKind, SkyhookParams, SoftLandingParams};
use ros2_client::ParameterValue;
use seat_config::{limits, Bound, Choice, Config, Limit, ModelConfig};
use seat_node::param_table::{self, names_of, Defaults, Kind, Param, Values};
use seat_node::ModelKeys;

pub type Params = Vec<(String, ParameterValue)>;

/// `skyhook_damping`: c_sky of the skyhook law (the range of `skyhook.c_sky` in mr_control).
/// Kept here, not in seat_config's limits table: only this node has the parameter.
pub const SKYHOOK_DAMPING: Limit = Limit {
    key: "skyhook_damping",
    unit: "N*s/m",
    min: Bound::Inclusive(0.0),
    max: Bound::Unbounded,
    description: "c_sky of the skyhook law, F0 = c_sky |seat velocity| while the damper can oppose it (default 2 sqrt(K1 M))",
};

/// `soft_landing_margin`: the fraction of the end-stop's free travel the soft-landing law aims
/// to use (the range of `soft_landing.margin` in mr_control).
pub const SOFT_LANDING_MARGIN: Limit = Limit {
    key: "soft_landing_margin",
    unit: "",
    min: Bound::Exclusive(0.0),
    max: Bound::Inclusive(1.0),
    description: "fraction of model.end_stop.free_travel the soft-landing law stops the stroke within",
};

/// Where the law's inputs come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// `seat/state`.
    State,
    /// The estimator over `seat/sensors/*`, `seat/state` being only the tick.
    Sensors,
}

impl Choice for Input {
    const ALL: &'static [Self] = &[Input::State, Input::Sensors];
    fn name(self) -> &'static str {
        match self {
            Input::State => "state",
            Input::Sensors => "sensors",
        }
    }
}
seat_config::choice_from_str!(Input);

const RESTART: Option<&str> = Some("restart the node to change it");

pub const LAW: Param = Param {
    name: "law",
    kind: Kind::Choice(names_of::<LawKind>),
    default: |_| ParameterValue::String("rclf".into()),
    description: "the yield-force law: rclf (the paper's Sontag RCLF, Eqs. 22-30) | constant | off | skyhook (Karnopp) | \
                  groundhook (on-off) | soft_landing (constant deceleration to the end of the usable stroke)",
    start_up_only: None,
};
pub const CONSTANT_FORCE: Param = Param {
    name: "constant_force",
    kind: Kind::YieldForce(&limits::YIELD_FORCE),
    default: |d| ParameterValue::Double(d.cfg.model.mr_damper.passive_yield_force),
    description: "F0 of the constant law, at most model.mr_damper.max_yield_force",
    start_up_only: None,
};
pub const SKYHOOK: Param = Param {
    name: "skyhook_damping",
    kind: Kind::Number(&SKYHOOK_DAMPING),
    default: |d| ParameterValue::Double(SkyhookParams::from_model(&d.cfg.model).c_sky),
    description: "",
    start_up_only: None,
};
pub const SOFT_LANDING: Param = Param {
    name: "soft_landing_margin",
    kind: Kind::Number(&SOFT_LANDING_MARGIN),
    default: |_| ParameterValue::Double(SoftLandingParams::DEFAULT_MARGIN),
    description: "",
    start_up_only: None,
};
pub const MODEL_CONFIG_FILE: Param = Param {
    name: "model_config_file",
    kind: Kind::Text,
    default: |d| ParameterValue::String(d.model_config_file.into()),
    description: "TOML file of the model (Table 1 overrides) and [sensors.estimator]",
    start_up_only: RESTART,
};
pub const USE_SIM_TIME: Param = Param {
    name: "use_sim_time",
    kind: Kind::Flag,
    default: |_| ParameterValue::Boolean(false),
    description: "stamp commands with /clock's sim time",
    start_up_only: RESTART,
};
pub const STAMP_TOLERANCE: Param = Param {
    name: "stamp_tolerance",
    kind: Kind::Number(&limits::STAMP_TOLERANCE),
    default: |_| ParameterValue::Double(0.001),
    description: "",
    start_up_only: None,
};
pub const INPUT: Param = Param {
    name: "input",
    kind: Kind::Choice(names_of::<Input>),
    default: |_| ParameterValue::String("state".into()),
    description: "state (read seat/state) | sensors (estimate from seat/sensors/*, seat/state as the tick)",
    start_up_only: RESTART,
};
pub const IMPACT_VELOCITY: Param = Param {
    name: "impact_velocity",
    kind: Kind::Number(&limits::IMPACT_VELOCITY),
    default: |_| ParameterValue::Double(0.0),
    description: "",
    start_up_only: None,
};

pub const PLANT_WRITER: Param = Param {
    name: "plant_writer",
    kind: Kind::Text,
    default: |_| ParameterValue::String(String::new()),
    description: "GUID prefix (24 hex digits) of the only participant whose states are answered; empty: the one announcing \
                  seat_plant_node in this namespace, else (a plain DDS rig) the first plausible writer",
    start_up_only: RESTART,
};

/// Every parameter of the controller but the model's, in declaration order.
pub const PARAMETERS: [&Param; 10] = [
    &LAW,
    &CONSTANT_FORCE,
    &SKYHOOK,
    &SOFT_LANDING,
    &MODEL_CONFIG_FILE,
    &USE_SIM_TIME,
    &STAMP_TOLERANCE,
    &INPUT,
    &IMPACT_VELOCITY,
    &PLANT_WRITER,
];

/// The model keys the laws read (Eq. 30, the clip/lag, the soft landing's free travel); only
/// these are parameters here.
pub const LAW_KEYS: [&str; 13] = [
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
    "end_stop.free_travel",
];

pub fn defaults(cfg: &Config, file: &str) -> Params {
    param_table::defaults(&PARAMETERS, &Defaults { cfg, model_config_file: file }, ModelKeys::Only(&LAW_KEYS))
}

/// Every declared parameter's descriptor (`ros2 param describe`), from the limits table.
pub fn descriptors(cfg: &Config) -> Vec<ros2_client::parameters::ParameterDescriptor> {
    param_table::descriptors(&PARAMETERS, cfg, ModelKeys::Only(&LAW_KEYS))
}

/// The README's tables of the controller's parameters (`mr_controller_node --print-parameters`).
pub fn markdown(cfg: &Config) -> String {
    param_table::markdown("mr_controller_node", &PARAMETERS, cfg, ModelKeys::Only(&LAW_KEYS))
}

/// Why a parameter cannot be set at run time (None: it can; it applies from the next run).
pub fn refusal(name: &str) -> Option<String> {
    param_table::refusal(&PARAMETERS, name)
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
    /// `plant_writer`: the only participant answered (None: the plant by name, else the first).
    pub plant_writer: Option<[u8; 12]>,
}

/// The node's settings from its parameters; errors name the parameter and its range.
pub fn settings(base: &ModelConfig, p: &Params) -> Result<Settings, String> {
    let v = Values(p);
    let stamp_tolerance = v.number(&STAMP_TOLERANCE).map_err(|e| e.to_string())?;
    let input = v.choice(&INPUT).map_err(|e| e.to_string())?;
    let speed = v.number(&IMPACT_VELOCITY).map_err(|e| e.to_string())?;
    let plant_writer = v.guid_prefix(&PLANT_WRITER).map_err(|e| e.to_string())?;
    let law = controller_params(base, p)?;
    Ok(Settings { law, stamp_tolerance, input, impact_velocity: (speed > 0.0).then_some(speed), plant_writer })
}

/// The controller's parameters from the node's parameters; errors name the parameter.
pub fn controller_params(base: &ModelConfig, p: &Params) -> Result<ControllerParams, String> {
    let v = Values(p);
    let cfg = seat_node::config_from_parameters(base, p).map_err(|e| e.to_string())?;
    let kind: LawKind = v.choice(&LAW).map_err(|e| e.to_string())?;
    // Each law with its defaults from the model, then the node's own parameters of that law.
    let law = match ControlLaw::of_kind(kind, &cfg) {
        ControlLaw::Constant(_) => ControlLaw::Constant(v.yield_force(&CONSTANT_FORCE, &cfg).map_err(|e| e.to_string())?),
        ControlLaw::Skyhook(_) => ControlLaw::Skyhook(SkyhookParams { c_sky: v.number(&SKYHOOK).map_err(|e| e.to_string())? }),
        ControlLaw::SoftLanding(d) => {
            ControlLaw::SoftLanding(SoftLandingParams { margin: v.number(&SOFT_LANDING).map_err(|e| e.to_string())?, ..d })
        }
        law => law,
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

    /// The states a plant sends in a crash at `v0` (the semi-active seat under the paper's law,
    /// offline), 0.1 ms apart, with one state stamped 0.95 ms before the one ahead of it (jitter
    /// inside the default 1 ms stamp_tolerance).
    fn crash_states(cfg: &Config, v0: f64) -> Vec<seat_msgs::msg::SeatState> {
        use seat_sim::{RunSpec, Suspension};
        let spec = RunSpec::crash(cfg, Suspension::SemiActive, v0, 0.03);
        let mut law = seat_studies::RclfController::from_model(&cfg.model).unwrap();
        let sim = seat_studies::closed_loop(&cfg.model, spec, &mut law).unwrap();
        let h = sim.history();
        (0..h.time.len())
            .map(|k| seat_msgs::msg::SeatState {
                header: seat_node::header(if k == 1000 { h.time[k] - 0.00095 - 1e-4 } else { h.time[k] }),
                seq: k as u64,
                floor_position: h.floor_position[k],
                floor_velocity: h.floor_velocity[k],
                floor_acceleration: h.floor_acceleration[k],
                seat_position: h.position[0][k],
                seat_velocity: h.velocity[0][k],
                seat_acceleration: h.acceleration[0][k],
            })
            .collect()
    }

    /// The RCLF law's parameters that move no command at the paper's values: its unclipped u_p
    /// (Eq. 22) is either negative or far above F_max at every state tried (the δ term keeps Ψ
    /// large and positive), so the clipped command is F_max exactly when Lg V < 0, i.e. when
    /// (x1 + x2)·tanh{[(x2 - w2) + λ1(x1 - w1)]λ2} > 0, whatever k1, c1, the masses or λ2 (> 0)
    /// are. The law reads them (asserted); a change that makes any of them matter, or another
    /// parameter stop mattering, fails this list. In alphabetical order, as declared.
    const SATURATED_LAW_KEYS: [&str; 8] = [
        "model.head.mass",
        "model.mr_damper.c1",
        "model.mr_damper.lambda2",
        "model.pelvis.mass",
        "model.seat.mass",
        "model.spring.k1",
        "model.upper_torso.mass",
        "model.viscera.mass",
    ];

    /// The law's unclipped u_p over [`state_cloud`] (the RCLF law's; empty for the others).
    fn unclipped(s: &Settings) -> Vec<f64> {
        let mr_control::ControlLaw::Rclf(p) = s.law.law else { return Vec::new() };
        let m = |st: &seat_msgs::msg::SeatState| mr_control::Measured {
            seat_position: st.seat_position,
            seat_velocity: st.seat_velocity,
            floor_position: st.floor_position,
            floor_velocity: st.floor_velocity,
        };
        state_cloud().iter().map(|st| mr_control::rclf_force(&p, &m(st))).collect()
    }

    /// 20,000 states spread over what a crash reaches (positions ±0.1 m, velocities ±8 m/s),
    /// from a fixed-seed generator: where the clipped law is bang-bang along a trajectory, some of
    /// these lie where a parameter moves its switch.
    fn state_cloud() -> Vec<seat_msgs::msg::SeatState> {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = |scale: f64| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            scale * ((x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0)
        };
        (0..20_000u64)
            .map(|k| seat_msgs::msg::SeatState {
                header: seat_node::header(k as f64 * 1e-4),
                seq: k,
                floor_position: next(0.1),
                floor_velocity: next(8.0),
                floor_acceleration: 0.0,
                seat_position: next(0.1),
                seat_velocity: next(8.0),
                seat_acceleration: 0.0,
            })
            .collect()
    }

    /// What the node does with settings `s`: its responses to the paper's crash, to a 1 m/s one
    /// and to [`state_cloud`] (at 6.71 and 1 m/s the paper's law is bang-bang, 0 or F_max at every
    /// state), and whether the sensed input has an estimate at impact with no light-gate message.
    fn behaviour(cfg: &Config, s: &Settings) -> (Vec<crate::responder::Response>, bool) {
        let mut answers = Vec::new();
        for states in [crash_states(cfg, 6.71), crash_states(cfg, 1.0), state_cloud()] {
            let mut r = crate::responder::Responder::new(s.law, s.stamp_tolerance).unwrap();
            answers.extend(states.iter().map(|st| r.on_state(st)));
        }
        let mut input = crate::sensors::SensorInput::new(&cfg.sensors.estimator, s.impact_velocity);
        for t in [-0.001, 0.0] {
            input.on_sample(t, seat_estimator::Reading::FloorAcceleration(seat_config::G));
        }
        (answers, input.estimate(0.0).is_ok())
    }

    #[test]
    fn every_parameter_changes_the_law_or_is_refused_with_a_reason() {
        let cfg = Config::default();
        let defaults = defaults(&cfg, "");
        assert_eq!(defaults.iter().filter(|(n, _)| n.starts_with("model.")).count(), LAW_KEYS.len());
        let (mut refused, mut saturated) = (Vec::new(), Vec::new());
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
                ("skyhook_damping", ParameterValue::Double(f)) => {
                    set(&mut before, "law", ParameterValue::String("skyhook".into()));
                    ParameterValue::Double(f * 0.9)
                }
                ("soft_landing_margin" | "model.end_stop.free_travel", ParameterValue::Double(f)) => {
                    // Only the soft-landing law reads them.
                    set(&mut before, "law", ParameterValue::String("soft_landing".into()));
                    ParameterValue::Double(f * 0.9)
                }
                ("model.mr_damper.max_yield_force", ParameterValue::Double(f)) => ParameterValue::Double(f * 1.1),
                // The law's answers in both crashes are the same for every δ from 2.7 to 300 (its
                // robustness term moves no switching instant by a sample there): 0 removes it.
                ("model.controller.delta_gain", _) => ParameterValue::Double(0.0),
                (_, ParameterValue::Double(f)) => ParameterValue::Double(f * 0.9),
                (n, v) => panic!("{n}: no other value for {v:?}"),
            };
            let mut after = before.clone();
            set(&mut after, name, other.clone());
            let a = settings(&cfg.model, &before).unwrap();
            let b = settings(&cfg.model, &after).unwrap_or_else(|e| panic!("{name} = {other:?} refused: {e}"));
            assert_ne!(a, b, "{name}: setting it changes nothing");
            // ... and what the node does with it: its answers to a crash, or (impact_velocity)
            // whether the sensed law can start without a light gate.
            if behaviour(&cfg, &a) == behaviour(&cfg, &b) {
                // Read by the law (its unclipped u_p moves), yet no command changes: see
                // SATURATED_LAW_KEYS.
                assert_ne!(unclipped(&a), unclipped(&b), "{name} = {other:?}: stored, but not even the unclipped law reads it");
                saturated.push(name.as_str());
            }
        }
        assert_eq!(refused, ["model_config_file", "use_sim_time", "input", "plant_writer"]);
        assert_eq!(saturated, SATURATED_LAW_KEYS, "the parameters that change no command");
        // Why: at the paper's values the unclipped law never lands inside (0, F_max).
        let d = settings(&cfg.model, &defaults).unwrap();
        let inside = unclipped(&d).iter().filter(|&&u| u > 0.0 && u < d.law.f_max).count();
        assert_eq!(inside, 0, "states where u_p is inside (0, F_max)");
    }

    #[test]
    fn the_readme_lists_every_parameter_as_the_node_declares_it() {
        let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md")).unwrap();
        let section = param_table::generated_section(&readme, "mr_controller_node parameters")
            .expect("README.md has no GENERATED mr_controller_node parameters section");
        let want = markdown(&Config::default());
        assert!(
            section.trim() == want.trim(),
            "README.md's controller parameters differ from the node's; replace the section with the output of \
             `mr_controller_node --print-parameters`:\n{want}"
        );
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
            ("law", ParameterValue::String("pid".into()), "allowed rclf, constant, off, skyhook, groundhook, soft_landing"),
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
        // The new laws' parameters, checked when their law is selected.
        for (law, name, v, expect) in [
            ("skyhook", "skyhook_damping", -1.0, "finite, >= 0 N*s/m"),
            ("skyhook", "skyhook_damping", f64::INFINITY, "finite, >= 0 N*s/m"),
            ("soft_landing", "soft_landing_margin", 0.0, "finite, (0, 1]"),
            ("soft_landing", "soft_landing_margin", 1.5, "finite, (0, 1]"),
            ("soft_landing", "model.end_stop.free_travel", 0.0, "end_stop.free_travel"),
        ] {
            let mut p = defaults(&cfg, "");
            set(&mut p, "law", ParameterValue::String(law.into()));
            set(&mut p, name, ParameterValue::Double(v));
            let e = controller_params(&cfg.model, &p).unwrap_err();
            assert!(e.contains(name.trim_start_matches("model.")) && e.contains(expect), "{name} = {v}: {e}");
        }
    }

    #[test]
    fn every_law_by_name_with_the_node_parameters() {
        use mr_control::{GroundhookParams, RclfParams};
        let cfg = Config::default();
        let law = |name: &str, extra: &[(&str, f64)]| {
            let mut p = defaults(&cfg, "");
            set(&mut p, "law", ParameterValue::String(name.into()));
            for (k, v) in extra {
                set(&mut p, k, ParameterValue::Double(*v));
            }
            controller_params(&cfg.model, &p).unwrap()
        };
        // Defaults: each law as mr_control::ControlLaw::from_name gives it, F_max and tau of the model.
        for name in ControlLaw::NAMES {
            let got = law(name, &[]);
            assert_eq!(got, ControllerParams::from_model(&cfg.model, ControlLaw::from_name(name, &cfg.model).unwrap()), "{name}");
            assert_eq!(got.law.name(), name);
        }
        assert_eq!(law("rclf", &[]).law, ControlLaw::Rclf(RclfParams::default()));
        // c_sky = 2 sqrt(22600 * 76.6) = 2631.47 N*s/m unless set.
        match law("skyhook", &[]).law {
            ControlLaw::Skyhook(p) => assert!((p.c_sky - 2631.471071473141).abs() < 1e-9, "{p:?}"),
            l => panic!("{l:?}"),
        }
        assert_eq!(law("skyhook", &[("skyhook_damping", 1000.0)]).law, ControlLaw::Skyhook(SkyhookParams { c_sky: 1000.0 }));
        assert_eq!(law("groundhook", &[]).law, ControlLaw::Groundhook(GroundhookParams { on_force: None }));
        let sl = law("soft_landing", &[("soft_landing_margin", 0.5), ("model.end_stop.free_travel", 0.1), ("model.spring.k1", 20000.0)]);
        assert_eq!(sl.law, ControlLaw::SoftLanding(SoftLandingParams { margin: 0.5, free_travel: 0.1, k1: 20000.0, ..Default::default() }));
    }

    #[test]
    fn the_new_parameters_describe_their_unit_and_range() {
        let d = descriptors(&Config::default());
        let sky = d.iter().find(|x| x.name == "skyhook_damping").unwrap();
        assert!(sky.description.contains("c_sky") && sky.description.ends_with("[N*s/m]"), "{sky:?}");
        assert_eq!(sky.additional_constraints, "finite, >= 0 N*s/m");
        let m = d.iter().find(|x| x.name == "soft_landing_margin").unwrap();
        assert!(m.description.contains("free_travel"), "{m:?}");
        assert_eq!(m.additional_constraints, "finite, (0, 1]");
        let ft = d.iter().find(|x| x.name == "model.end_stop.free_travel").unwrap();
        assert!(ft.description.contains("free stroke") && ft.description.ends_with("[m]"), "{ft:?}");
        let law = d.iter().find(|x| x.name == "law").unwrap();
        assert!(ControlLaw::NAMES.iter().all(|n| law.description.contains(n)), "{law:?}");
    }
}
