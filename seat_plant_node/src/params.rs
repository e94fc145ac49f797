//! The plant's ROS parameters, each declared once (name, type, default, description, range or
//! allowed names, start-up only): the defaults, descriptors, refusals and the README's table are
//! made from [`PARAMETERS`]; `settings.rs` reads a run from them.

use ros2_client::ParameterValue;
use seat_config::{limits, Choice, Gravity, Limit, Occupant, PulseShape};
use seat_loop::Mode;
use seat_node::param_table::{self, names_of, Defaults, Kind, Param};
use seat_node::ModelKeys;
use seat_physics::Suspension;

pub type Params = Vec<(String, ParameterValue)>;

/// What excites the seat in a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// The crash pulse of `pulse_shape`.
    Crash,
    /// z0 = A sin 2 pi f t.
    Vibration,
    /// A measured floor pulse from `floor_csv`.
    FloorCsv,
}

impl Choice for Scenario {
    const ALL: &'static [Self] = &[Scenario::Crash, Scenario::Vibration, Scenario::FloorCsv];
    fn name(self) -> &'static str {
        match self {
            Scenario::Crash => "crash",
            Scenario::Vibration => "vibration",
            Scenario::FloorCsv => "floor_csv",
        }
    }
}
seat_config::choice_from_str!(Scenario);

/// `gravity`: the scenario's own (crash none, vibration static), or one for every scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GravitySetting {
    Auto,
    Fixed(Gravity),
}

impl Choice for GravitySetting {
    const ALL: &'static [Self] = &[GravitySetting::Auto, GravitySetting::Fixed(Gravity::None), GravitySetting::Fixed(Gravity::Static)];
    fn name(self) -> &'static str {
        match self {
            GravitySetting::Auto => "auto",
            GravitySetting::Fixed(g) => g.name(),
        }
    }
}
seat_config::choice_from_str!(GravitySetting);

const fn number(name: &'static str, limit: &'static Limit, default: fn(&Defaults) -> ParameterValue) -> Param {
    Param { name, kind: Kind::Number(limit), default, description: "", start_up_only: None }
}

const fn flag(name: &'static str, default: bool, description: &'static str) -> Param {
    // A fn pointer cannot capture `default`: the two values are two functions.
    let default: fn(&Defaults) -> ParameterValue =
        if default { |_| ParameterValue::Boolean(true) } else { |_| ParameterValue::Boolean(false) };
    Param { name, kind: Kind::Flag, default, description, start_up_only: None }
}

fn text(v: &str) -> ParameterValue {
    ParameterValue::String(v.into())
}

pub const MODE: Param = Param {
    name: "mode",
    kind: Kind::Choice(names_of::<Mode>),
    default: |_| text("lockstep"),
    description: "lockstep (wait for each answer; reproducible) | realtime (wall-clock loop at realtime_period)",
    start_up_only: None,
};
pub const SUSPENSION: Param = Param {
    name: "suspension",
    kind: Kind::Choice(names_of::<Suspension>),
    default: |_| text("semi-active"),
    description: "hydraulic | passive-mr | semi-active (the paper's three seats)",
    start_up_only: None,
};
pub const SCENARIO: Param = Param {
    name: "scenario",
    kind: Kind::Choice(names_of::<Scenario>),
    default: |_| text("crash"),
    description: "crash (pulse of pulse_shape) | vibration (z0 = A sin 2 pi f t) | floor_csv (a measured pulse)",
    start_up_only: None,
};
pub const SINK_RATE: Param = number("sink_rate", &limits::SINK_RATE, |d| ParameterValue::Double(d.cfg.scenario.crash.sink_rate));
pub const SHOCK_DURATION: Param =
    number("shock_duration", &limits::PULSE_DURATION, |d| ParameterValue::Double(d.cfg.scenario.crash.duration));
pub const PULSE_SHAPE: Param = Param {
    name: "pulse_shape",
    kind: Kind::Choice(names_of::<PulseShape>),
    default: |d| text(d.cfg.scenario.crash.pulse_shape.name()),
    description: "crash pulse shape: half_sine (Eq. 8) | triangle (the certification pulses' shape), Δv = sink_rate over shock_duration",
    start_up_only: None,
};
pub const OCCUPANT: Param = Param {
    name: "occupant",
    kind: Kind::Choice(Occupant::allowed),
    default: |_| text("hybrid3-50m"),
    description: "hybrid3-5f | hybrid3-50m (the paper's) | hybrid3-95m | a whole-body mass in kg (20-200): the model.* occupant scaled from the 50th male (Mertz)",
    start_up_only: None,
};
pub const VIBRATION_FREQUENCY: Param = number("vibration_frequency", &limits::VIBRATION_FREQUENCY, |_| ParameterValue::Double(5.0));
pub const VIBRATION_AMPLITUDE: Param =
    number("vibration_amplitude", &limits::VIBRATION_AMPLITUDE, |d| ParameterValue::Double(d.cfg.scenario.vibration.amplitude));
pub const GRAVITY: Param = Param {
    name: "gravity",
    kind: Kind::Choice(names_of::<GravitySetting>),
    default: |_| text("auto"),
    description: "auto (crash none, vibration static) | none | static",
    start_up_only: None,
};
pub const FLOOR_CSV: Param = Param {
    name: "floor_csv",
    kind: Kind::Text,
    default: |_| text(""),
    description: "CSV of a measured floor pulse (time_s, acceleration_m_s2) for scenario floor_csv",
    start_up_only: None,
};
pub const RUN_DURATION: Param =
    number("run_duration", &limits::RUN_DURATION, |d| ParameterValue::Double(d.cfg.scenario.crash.run_duration));
pub const CONTROL_PERIOD: Param =
    number("control_period", &limits::CONTROL_PERIOD, |d| ParameterValue::Double(d.cfg.numerics.control_period));
pub const REALTIME_PERIOD: Param = number("realtime_period", &limits::REALTIME_PERIOD, |_| ParameterValue::Double(0.001));
pub const PHYSICS_STEP: Param = number("physics_step", &limits::TIME_STEP, |d| ParameterValue::Double(d.cfg.numerics.time_step));
pub const COMMAND_TIMEOUT: Param = number("command_timeout", &limits::COMMAND_TIMEOUT, |_| ParameterValue::Double(0.02));
pub const LOCKSTEP_TIMEOUT: Param = number("lockstep_timeout", &limits::LOCKSTEP_TIMEOUT, |_| ParameterValue::Double(0.5));
pub const DISCOVERY_SETTLE: Param = number("discovery_settle", &limits::DISCOVERY_SETTLE, |_| ParameterValue::Double(0.5));
pub const STARTUP_TIMEOUT: Param = number("startup_timeout", &limits::STARTUP_TIMEOUT, |_| ParameterValue::Double(10.0));
pub const FALLBACK_YIELD_FORCE: Param = Param {
    name: "fallback_yield_force",
    kind: Kind::YieldForce(&limits::YIELD_FORCE),
    default: |_| ParameterValue::Double(0.0),
    description: "",
    start_up_only: None,
};
pub const COMMAND_DELAY: Param = number("command_delay", &limits::COMMAND_DELAY, |_| ParameterValue::Double(0.0));
pub const OUTPUT_DIR: Param = Param {
    name: "output_dir",
    kind: Kind::Text,
    default: |_| text(""),
    description: "where each run writes its CSV, MCAP and report JSON (empty: nothing written)",
    start_up_only: None,
};
pub const AUTOSTART: Param =
    Param { start_up_only: Some("set `start_run` to start a run"), ..flag("autostart", true, "start the first run at start-up") };
pub const START_RUN: Param = flag("start_run", false, "set true to start the next run (back to false when it starts)");
pub const EXIT_AFTER_RUN: Param = flag("exit_after_run", false, "exit after the run (code 1 if it failed)");
pub const PUBLISH_CLOCK: Param = flag("publish_clock", true, "publish /clock (sim time) during a run");
pub const CLOCK_PERIOD: Param = number("clock_period", &limits::CLOCK_PERIOD, |_| ParameterValue::Double(0.0));
pub const RECORD_PERIOD: Param = number("record_period", &limits::RECORD_PERIOD, |_| ParameterValue::Double(0.0));
pub const REALTIME_SCHEDULING: Param =
    flag("realtime_scheduling", true, "real time: run the loop thread SCHED_FIFO 50 with memory locked, where the OS allows");
pub const PUBLISH_SENSORS: Param =
    flag("publish_sensors", false, "publish the [sensors] DAQ on seat/sensors/* (sensor_msgs/Imu, JointState, TwistStamped)");
pub const MAX_FALLBACK_SHARE: Param = number("max_fallback_share", &limits::FALLBACK_SHARE, |_| ParameterValue::Double(0.05));
pub const CONTROLLER_WRITER: Param = Param {
    name: "controller_writer",
    kind: Kind::Text,
    default: |_| text(""),
    description:
        "GUID prefix (24 hex digits) of the only participant whose commands are obeyed; empty: the first command writer heard from in a run",
    start_up_only: None,
};
pub const CONTROLLER_REBIND_AFTER: Param = number("controller_rebind_after", &REBIND_AFTER, |_| ParameterValue::Double(1.0));
pub const MODEL_CONFIG_FILE: Param = Param {
    name: "model_config_file",
    kind: Kind::Text,
    default: |d| text(d.model_config_file),
    description: "TOML file of the model (Table 1 overrides) and [sensors]",
    start_up_only: Some("set `model.*` parameters or restart the node"),
};

/// `controller_rebind_after`: how long the obeyed command writer must have been silent before an
/// unpinned plant obeys another (seat_loop::writer_binding). Only this node has it.
pub const REBIND_AFTER: Limit = Limit {
    key: "controller_rebind_after",
    unit: "s",
    min: seat_config::Bound::Exclusive(0.0),
    max: seat_config::Bound::Inclusive(3600.0),
    description: "silence of the obeyed command writer after which another is obeyed (a restarted controller); a writer is never obeyed while the bound one answers",
};

/// Every parameter of the plant but the model's, in declaration order.
pub const PARAMETERS: [&Param; 34] = [
    &MODE,
    &SUSPENSION,
    &SCENARIO,
    &SINK_RATE,
    &SHOCK_DURATION,
    &PULSE_SHAPE,
    &OCCUPANT,
    &VIBRATION_FREQUENCY,
    &VIBRATION_AMPLITUDE,
    &GRAVITY,
    &FLOOR_CSV,
    &RUN_DURATION,
    &CONTROL_PERIOD,
    &REALTIME_PERIOD,
    &PHYSICS_STEP,
    &COMMAND_TIMEOUT,
    &LOCKSTEP_TIMEOUT,
    &DISCOVERY_SETTLE,
    &STARTUP_TIMEOUT,
    &FALLBACK_YIELD_FORCE,
    &COMMAND_DELAY,
    &OUTPUT_DIR,
    &AUTOSTART,
    &START_RUN,
    &EXIT_AFTER_RUN,
    &PUBLISH_CLOCK,
    &CLOCK_PERIOD,
    &RECORD_PERIOD,
    &REALTIME_SCHEDULING,
    &PUBLISH_SENSORS,
    &MAX_FALLBACK_SHARE,
    &CONTROLLER_WRITER,
    &CONTROLLER_REBIND_AFTER,
    &MODEL_CONFIG_FILE,
];

/// Model quantities only the controller reads (the lag τ of Eq. 32, δ of Eq. 30): parameters
/// of mr_controller_node, not of the plant, where setting them would change nothing.
pub const CONTROLLER_ONLY: [&str; 2] = ["mr_damper.tau", "controller.delta_gain"];

/// The model keys the plant declares (`model.<key>`): all but [`CONTROLLER_ONLY`].
const MODEL_KEYS: ModelKeys = ModelKeys::Except(&CONTROLLER_ONLY);

/// Parameters that define the model: refused while a run is in progress (a run must stay
/// one model from start to end).
pub fn is_model_parameter(name: &str) -> bool {
    name.starts_with(seat_node::MODEL_PREFIX) || name == PHYSICS_STEP.name
}

/// Why a parameter cannot be set now (None: it can). `running`: a run is in progress.
pub fn refusal(name: &str, running: bool) -> Option<String> {
    if let Some(why) = param_table::refusal(&PARAMETERS, name) {
        return Some(why);
    }
    (running && is_model_parameter(name))
        .then(|| format!("`{name}` is a model parameter and a run is in progress: refused (set it between runs)"))
}

/// Every parameter with its default.
pub fn defaults(cfg: &seat_config::Config, model_config_file: &str) -> Params {
    param_table::defaults(&PARAMETERS, &Defaults { cfg, model_config_file }, MODEL_KEYS)
}

/// Every declared parameter's descriptor (`ros2 param describe`).
pub fn descriptors(cfg: &seat_config::Config) -> Vec<ros2_client::parameters::ParameterDescriptor> {
    param_table::descriptors(&PARAMETERS, cfg, MODEL_KEYS)
}

/// The README's tables of the plant's parameters (`seat_plant_node --print-parameters`).
pub fn markdown(cfg: &seat_config::Config) -> String {
    param_table::markdown("seat_plant_node", &PARAMETERS, cfg, MODEL_KEYS)
}

/// The numeric parameters and their limits (the edge tests walk them).
#[cfg(test)]
pub fn numeric() -> Vec<(&'static str, &'static Limit)> {
    PARAMETERS
        .iter()
        .filter_map(|p| match p.kind {
            Kind::Number(l) | Kind::YieldForce(l) => Some((p.name, l)),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readme_lists_every_parameter_as_the_node_declares_it() {
        let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md")).unwrap();
        let section = param_table::generated_section(&readme, "seat_plant_node parameters")
            .expect("README.md has no GENERATED seat_plant_node parameters section");
        let want = markdown(&seat_config::Config::default());
        assert!(
            section.trim() == want.trim(),
            "README.md's plant parameters differ from the node's; replace the section with \
             the output of `seat_plant_node --print-parameters`:\n{want}"
        );
    }

    #[test]
    fn names_are_unique_and_every_choice_default_is_allowed() {
        let cfg = seat_config::Config::default();
        let d = Defaults { cfg: &cfg, model_config_file: "" };
        for (i, p) in PARAMETERS.iter().enumerate() {
            assert!(PARAMETERS[..i].iter().all(|q| q.name != p.name), "{} declared twice", p.name);
            if let Kind::Choice(names) = &p.kind {
                let ParameterValue::String(v) = (p.default)(&d) else { panic!("{}", p.name) };
                assert!(names().contains(&v), "{}: default {v} not allowed", p.name);
            }
        }
    }
}
