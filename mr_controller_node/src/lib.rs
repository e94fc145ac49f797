//! mr_controller_node: subscribes `seat/state`, answers each SeatState on
//! `seat/yield_force_command` (echoing its seq as `state_seq`) with the semi-active MR law of
//! Choi & Wereley (2005): Sontag-formula RCLF (Eqs. 22-30), clipped to [0, F_max], through the
//! first-order lag τ (Eq. 32). It knows nothing about whether its input is simulated: a rig's
//! sensor bridge publishing SeatState drives it the same way as seat_plant_node.
//!
//! ```text
//! mr_controller_node [--ros-args -r __ns:=/rig2 -p law:=constant -p constant_force:=1200.0]
//! ```
//! Parameters: one table, `params.rs` (`--print-parameters` prints it as the README has it).
//! Changes apply from the next run.
//!
//! With `input:=sensors` the law's inputs come from the estimator (`seat_estimator`, tuned by the
//! `[sensors.estimator]` table of `model_config_file`) fed by `seat/sensors/floor_imu`,
//! `seat/sensors/seat_imu`, `seat/sensors/stroke` and `seat/sensors/impact_velocity`; each
//! `seat/state` (a tick: only its stamp and seq are read) is answered with the estimate at its
//! stamp, which is also published on `seat/estimated_state`.

mod diagnostics;
mod params;
mod responder;
mod sensor_readers;
mod sensors;

use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ros2_client::{MessageInfo, Publisher, Subscription};
use ros_node_kit::{close_node, make_context, node_options, rosout, LogLevel, ShutdownSignal, Signal};
use seat_config::ModelConfig;
use seat_msgs::diagnostic_msgs::DiagnosticArray;
use seat_msgs::msg::{SeatState, YieldForceCommand};
use seat_msgs::rosgraph_msgs::Clock;
use seat_msgs::topics::typed;
use seat_node::admission::{self, Admitter, WriterBinding};

use params::{defaults, settings};
use responder::{Responder, Response};
use sensor_readers::SensorReaders;

const ABOUT: &str = "ROS 2 node: the MR seat's semi-active yield-force controller";

/// Why the node could not start (exit 2).
#[derive(Debug, thiserror::Error)]
enum StartError {
    #[error("{0}")]
    Startup(Box<dyn std::error::Error>),
    #[error("{0}")]
    Parameters(String),
    #[error("{0}")]
    Dds(String),
}

/// The node: the `mr_controller_node` executable of the ROS 2 package seat_testbed (crates/seat_testbed/src/bin)
/// is this function and nothing else.
#[tokio::main(flavor = "current_thread")]
pub async fn main() -> ExitCode {
    if std::env::args().any(|a| a == "--print-parameters") {
        print!("{}", params::markdown(&seat_config::Config::default()));
        return ExitCode::SUCCESS;
    }
    match run().await {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mr_controller_node: error: {e}");
            ExitCode::from(2)
        }
    }
}

async fn run() -> Result<(), StartError> {
    let mut stop = ShutdownSignal::install().map_err(|e| StartError::Startup(e.into()))?;
    let startup = seat_node::startup("mr_controller_node", ABOUT, defaults).map_err(StartError::Startup)?;
    let mut controller = Controller::create(startup)?;
    let signal = controller.serve(&mut stop).await;
    controller.close(signal).await;
    Ok(())
}

/// The controller's DDS endpoints.
struct Endpoints {
    states: Subscription<SeatState>,
    commands: Publisher<YieldForceCommand>,
    clock: Subscription<Clock>,
    diagnostics: Publisher<DiagnosticArray>,
    sensors: Option<SensorReaders>,
}

/// The node: its endpoints, the law's responder, and the one plant it answers.
struct Controller {
    node: ros2_client::Node,
    context: ros2_client::Context,
    spinner: tokio::task::JoinHandle<Result<(), String>>,
    io: Endpoints,
    store: seat_node::ParameterStore,
    base: ModelConfig,
    responder: Responder,
    sensed: sensors::SensorInput,
    use_sim_time: bool,
    /// Sim time of the newest /clock (under `use_sim_time`).
    sim_now: Option<f64>,
    rejected_logged: u64,
    /// One plant at a time: the first writer of a plausible state (its law fields finite; any
    /// tick on the sensor route), another only once that one has been silent for 1 s (a
    /// restarted plant).
    plant: Admitter,
    incompatible: Arc<AtomicU64>,
    qos_task: tokio::task::JoinHandle<()>,
    diag_name: String,
}

impl Controller {
    fn create(startup: seat_node::Startup) -> Result<Controller, StartError> {
        let seat_node::Startup { ros, dds, id, base, params } = startup;
        let first = settings(&base.model, &params).map_err(StartError::Parameters)?;
        let responder = Responder::new(first.law, first.stamp_tolerance).map_err(|e| StartError::Parameters(e.to_string()))?;
        let use_sim_time = seat_node::param_bool(&params, params::USE_SIM_TIME.name).map_err(|e| StartError::Parameters(e.to_string()))?;
        // Parameter services: a change is validated against the whole set, then applied at the
        // next run.
        let store = seat_node::ParameterStore::new(&params);
        let vbase = base.model.clone();
        let options = store.hooks(node_options(&ros, &params).describe_parameters(params::descriptors(&base)), params::refusal, move |p| {
            settings(&vbase, &p.to_vec()).map(|_| ())
        });
        let dds_err = |e: &dyn std::fmt::Debug| StartError::Dds(format!("{e:?}"));
        let context = make_context(&dds, &ros).map_err(|e| StartError::Dds(e.to_string()))?;
        let mut node = context.new_node(id.node_name().map_err(|e| StartError::Dds(e.to_string()))?, options).map_err(|e| dds_err(&e))?;
        let spinner = ros_node_kit::spawn_spinner(node.spinner().map_err(|e| dds_err(&e))?);
        let (io, names) =
            Endpoints::create(&mut node, &id, first.input == params::Input::Sensors).map_err(|e| StartError::Dds(e.to_string()))?;
        // The plant by identity (`plant_writer`, or the participant announcing
        // /ns/seat_plant_node); every other state writer's samples dropped on arrival.
        let plant = Admitter::new(WriterBinding::new(first.plant_writer, Duration::from_secs(1)), Default::default(), &admission::STATES)
            .preferring(&admission::peer_in_namespace(&id, "seat_plant_node"))
            .dropping_with(context.domain_participant());
        let incompatible = Arc::new(AtomicU64::new(0));
        let qos_task = qos_watch(&node, io.endpoints(&id, &names), &plant, &incompatible);
        let law = seat_node::param_string(&store.snapshot(), params::LAW.name).unwrap_or_default();
        rosout(&node, LogLevel::Info, &format!("{} up: {} -> {}, law {law:?}", id.fully_qualified_name(), names.0, names.1));
        let start = serde_json::json!({
            "event": "start", "node": id.fully_qualified_name(), "state_topic": names.0, "command_topic": names.1,
            "domain_id": dds.domain_id, "localhost_only": dds.localhost_only,
        });
        println!("{start}");
        Ok(Controller {
            node,
            context,
            spinner,
            io,
            store,
            responder,
            sensed: sensors::SensorInput::new(&base.sensors.estimator, first.impact_velocity),
            base: base.model,
            use_sim_time,
            sim_now: None,
            rejected_logged: 0,
            plant,
            incompatible,
            qos_task,
            diag_name: format!("{}: law", id.fully_qualified_name().trim_start_matches('/')),
        })
    }

    /// Answers states until a signal.
    async fn serve(&mut self, stop: &mut ShutdownSignal) -> Signal {
        let mut diag_tick = tokio::time::interval(Duration::from_secs(1));
        // ros_discovery_info, read from the spinner's bookkeeping (its status events can be dropped).
        let mut names_tick = tokio::time::interval(Duration::from_millis(200));
        loop {
            tokio::select! {
                s = stop.recv() => break s,
                _ = names_tick.tick() => self.maintain(),
                _ = diag_tick.tick() => self.publish_diagnostics(),
                c = self.io.clock.async_take(), if self.use_sim_time => {
                    if let Ok((c, _)) = c {
                        self.sim_now = Some(c.clock.as_secs_f64());
                    }
                }
                r = self.io.states.async_take() => {
                    if let Ok((state, info)) = r {
                        self.on_state(state, &info).await;
                    }
                }
            }
        }
    }

    /// The peers' names from discovery; ignored writers heard again once the plant is silent.
    fn maintain(&self) {
        self.plant.names().refresh(&self.node);
        if let Some((level, text)) = self.plant.maintain(Instant::now()) {
            rosout(&self.node, admission::log_level(level), &text);
        }
    }

    fn publish_diagnostics(&self) {
        let plants = self.io.states.get_publisher_count(&self.node);
        let sensed = self.io.sensors.is_some().then_some(&self.sensed.counters);
        let _ = self.io.diagnostics.publish(diagnostics::controller_diagnostics(&self.diag_name, &self.responder.counters, plants, sensed));
    }

    /// One state: admitted if it is the plant's, answered with the law's command.
    async fn on_state(&mut self, state: SeatState, info: &MessageInfo) {
        let plausible = self.io.sensors.is_some()
            || [state.floor_position, state.floor_velocity, state.seat_position, state.seat_velocity].iter().all(|x| x.is_finite());
        let verdict = self.plant.admit(admission::writer_of(info), plausible, Instant::now());
        if let Some((level, text)) = verdict.notice {
            rosout(&self.node, admission::log_level(level), &text);
        }
        if !verdict.accepted {
            self.responder.counters.rejected_foreign_writer += 1;
            return;
        }
        self.apply_parameter_changes();
        match self.respond(&state) {
            Response::Command { state_seq, desired_force, yield_force } | Response::Repeat { state_seq, desired_force, yield_force } => {
                self.send(&state, state_seq, desired_force, yield_force).await
            }
            Response::Reject(why) => self.rejected(&why),
        }
    }

    /// Parameters changed since the last state: the law's from the next run.
    fn apply_parameter_changes(&mut self) {
        if !self.store.take_changed() {
            return;
        }
        match settings(&self.base, &self.store.snapshot()) {
            Ok(st) => {
                let _ = self.responder.set_params(st.law, st.stamp_tolerance);
                self.sensed.set_fallback(st.impact_velocity);
                rosout(&self.node, LogLevel::Info, "parameters changed: the law's from the next run");
            }
            Err(e) => rosout(&self.node, LogLevel::Warn, &format!("parameters not applied: {e}")),
        }
    }

    /// The law's answer to a state, from the state itself or (sensor input) from the estimate at
    /// its stamp.
    fn respond(&mut self, state: &SeatState) -> Response {
        let Some(r) = &self.io.sensors else { return self.responder.on_state(state) };
        r.drain(&mut self.sensed);
        match self.sensed.estimate(seat_node::stamp_seconds(&state.header)) {
            Ok(e) => {
                let _ = r.estimated.publish(sensor_readers::estimated_state(state, &e));
                let m = mr_control::Measured {
                    seat_position: e.seat_position,
                    seat_velocity: e.seat_velocity,
                    floor_position: e.floor_position,
                    floor_velocity: e.floor_velocity,
                };
                self.responder.on_tick(state, m)
            }
            Err(why) => Response::Reject(format!("SeatState seq {}: {why}", state.seq)),
        }
    }

    /// The command answering `state`, stamped with sim time from /clock under `use_sim_time`,
    /// else with the state's own stamp (the instant the command answers).
    async fn send(&self, state: &SeatState, state_seq: u64, desired_force: f64, yield_force: f64) {
        let own = seat_node::stamp_seconds(&state.header);
        let stamp = if self.use_sim_time { self.sim_now.unwrap_or(own) } else { own };
        let cmd = YieldForceCommand { header: seat_node::header(stamp), state_seq, desired_force, yield_force };
        if let Err(e) = self.io.commands.async_publish(cmd).await {
            rosout(&self.node, LogLevel::Warn, &format!("publish failed: {e:?}"));
        }
    }

    /// Counts all, logs the first few and then every 1000th (a 1 kHz stream of bad states must
    /// not flood /rosout).
    fn rejected(&mut self, why: &str) {
        self.rejected_logged += 1;
        if self.rejected_logged <= 5 || self.rejected_logged.is_multiple_of(1000) {
            rosout(&self.node, LogLevel::Warn, &format!("rejected: {why}"));
        }
    }

    /// The exit line (counters, writers), then every endpoint before the node and the context.
    async fn close(self, signal: Signal) {
        self.qos_task.abort();
        self.plant.names().refresh(&self.node);
        let exit = serde_json::json!({
            "event": "exit", "signal": format!("{signal:?}"), "counters": self.responder.counters,
            "sensors": self.io.sensors.is_some().then_some(self.sensed.counters),
            "incompatible_qos_matches": self.incompatible.load(Ordering::Relaxed), "state_writers": self.plant.writers(),
            "ignored_messages": self.plant.dropped(),
        });
        println!("{exit}");
        let io = self.io;
        close_node((io.states, io.commands, io.clock, io.diagnostics, io.sensors), self.node, Some(self.spinner), self.context).await;
    }
}

impl Endpoints {
    /// The endpoints and the resolved (state, command) topic names.
    fn create(
        node: &mut ros2_client::Node,
        id: &ros_node_kit::NodeIdentity,
        sensor_input: bool,
    ) -> Result<(Endpoints, (String, String)), Box<dyn std::error::Error>> {
        let (state_topic, state_name) = seat_node::create_topic(node, id, &typed::SEAT_STATE)?;
        let (cmd_topic, cmd_name) = seat_node::create_topic(node, id, &typed::YIELD_FORCE_COMMAND)?;
        let (clock_topic, _) = seat_node::create_topic(node, id, &typed::CLOCK)?;
        let (diag_topic, _) = seat_node::create_topic(node, id, &typed::DIAGNOSTICS)?;
        let sensors = if sensor_input { Some(SensorReaders::create(node, id)?) } else { None };
        let io = Endpoints {
            states: node.create_subscription(&state_topic, None)?,
            commands: node.create_publisher(&cmd_topic, None)?,
            clock: node.create_subscription(&clock_topic, None)?,
            diagnostics: node.create_publisher(&diag_topic, None)?,
            sensors,
        };
        Ok((io, (state_name, cmd_name)))
    }

    /// Every endpoint with its resolved name, for the QoS watch (a bridge with the wrong
    /// reliability would otherwise leave the controller silent without a word).
    fn endpoints(&self, id: &ros_node_kit::NodeIdentity, names: &(String, String)) -> Vec<(seat_node::qos_watch::GUID, String)> {
        let mut e =
            vec![(self.states.guid(), names.0.clone()), (self.commands.guid(), names.1.clone()), (self.clock.guid(), "/clock".to_string())];
        if let Some(r) = &self.sensors {
            e.extend(r.endpoints(id));
        }
        e
    }
}

/// Incompatible-QoS matches of this node's endpoints, named and counted.
fn qos_watch(
    node: &ros2_client::Node,
    endpoints: Vec<(seat_node::qos_watch::GUID, String)>,
    plant: &Admitter,
    incompatible: &Arc<AtomicU64>,
) -> tokio::task::JoinHandle<()> {
    let n = incompatible.clone();
    let events = node.status_receiver().expect("spinner running");
    tokio::spawn(seat_node::qos_watch::watch(events, endpoints, plant.names().clone(), move |m| {
        tracing::warn!("{m}");
        n.fetch_add(1, Ordering::Relaxed);
    }))
}
