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

mod answer;
mod diagnostics;
mod params;
mod responder;
mod sensor_readers;
mod sensors;

use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use ros2_client::{Publisher, Subscription};
use ros_node_kit::{close_node, make_context, node_options, rosout, LogLevel, ShutdownSignal, Signal};
use seat_msgs::diagnostic_msgs::DiagnosticArray;
use seat_msgs::msg::{SeatState, YieldForceCommand};
use seat_msgs::rosgraph_msgs::Clock;
use seat_msgs::topics::typed;
use seat_node::admission::{self, Admitter, WriterBinding};

use answer::{Answering, ToTask};
use params::{defaults, settings};
use responder::Responder;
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

/// The controller's DDS endpoints (the state reader, the command writer and the sensor readers
/// move into [`Answering`]).
struct Endpoints {
    states: Subscription<SeatState>,
    commands: Publisher<YieldForceCommand>,
    /// Only under `use_sim_time` (its stamps are read for nothing otherwise).
    clock: Option<Subscription<Clock>>,
    diagnostics: Publisher<DiagnosticArray>,
    sensors: Option<SensorReaders>,
}

/// The node: the answering (shared with the state listener), the rest of its endpoints, and the
/// task's side of the listener's hand-offs.
struct Controller {
    node: ros2_client::Node,
    context: ros2_client::Context,
    spinner: tokio::task::JoinHandle<Result<(), String>>,
    answering: Arc<Mutex<Answering>>,
    from_listener: tokio::sync::mpsc::UnboundedReceiver<ToTask>,
    clock: Option<Subscription<Clock>>,
    diagnostics: Publisher<DiagnosticArray>,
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
        let (io, names) = Endpoints::create(&mut node, &id, first.input == params::Input::Sensors, use_sim_time)
            .map_err(|e| StartError::Dds(e.to_string()))?;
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
        let (to_task, from_listener) = tokio::sync::mpsc::unbounded_channel();
        let Endpoints { states, commands, clock, diagnostics, sensors } = io;
        let sensed = sensors::SensorInput::new(&base.sensors.estimator, first.impact_velocity);
        let answering = Arc::new(Mutex::new(Answering::new(
            states,
            commands,
            sensors,
            responder,
            sensed,
            plant.clone(),
            store,
            base.model,
            use_sim_time,
            to_task,
        )));
        Answering::listen(&answering).map_err(StartError::Dds)?;
        Ok(Controller {
            node,
            context,
            spinner,
            answering,
            from_listener,
            clock,
            diagnostics,
            plant,
            incompatible,
            qos_task,
            diag_name: format!("{}: law", id.fully_qualified_name().trim_start_matches('/')),
        })
    }

    fn answering(&self) -> std::sync::MutexGuard<'_, Answering> {
        self.answering.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Serves until a signal: the states the listener hands over, its log lines and deferred
    /// commands, /clock, discovery bookkeeping and /diagnostics.
    async fn serve(&mut self, stop: &mut ShutdownSignal) -> Signal {
        let mut diag_tick = tokio::time::interval(Duration::from_secs(1));
        // ros_discovery_info, read from the spinner's bookkeeping (its status events can be dropped).
        let mut names_tick = tokio::time::interval(Duration::from_millis(200));
        loop {
            tokio::select! {
                s = stop.recv() => break s,
                _ = names_tick.tick() => self.maintain(),
                _ = diag_tick.tick() => self.publish_diagnostics(),
                c = async { self.clock.as_ref().expect("guarded").async_take().await }, if self.clock.is_some() => {
                    if let Ok((c, _)) = c {
                        self.answering().sim_now = Some(c.clock.as_secs_f64());
                    }
                }
                m = self.from_listener.recv() => match m {
                    Some(m) => self.on_listener_message(m).await,
                    None => break Signal::Interrupt,
                },
            }
        }
    }

    /// What the listener could not do itself.
    async fn on_listener_message(&self, m: ToTask) {
        match m {
            ToTask::State(state, info) => self.answering().on_handed_state(*state, &info),
            ToTask::Log(level, text) => rosout(&self.node, level, &text),
            ToTask::Command(cmd) => {
                // Retried for the command QoS's blocking time (`seat_msgs::qos`, 1 ms) without
                // holding the lock in between (the listener needs it, and the event loop under
                // it is what makes room), then reported as a write that waited would be.
                let give_up = Instant::now() + Duration::from_millis(1);
                let mut cmd = cmd;
                loop {
                    let sent = self.answering().commands.try_publish(cmd);
                    match sent {
                        Err(ros2_client::ros2::WriteError::WouldBlock { data }) if Instant::now() < give_up => {
                            cmd = data;
                            tokio::time::sleep(Duration::from_micros(100)).await;
                        }
                        Ok(()) => break,
                        Err(e) => {
                            rosout(&self.node, LogLevel::Warn, &format!("publish failed: {e:?}"));
                            break;
                        }
                    }
                }
            }
        }
    }

    /// The peers' names from discovery; ignored writers heard again once the plant is silent;
    /// states the listener left behind (none, unless it was lost).
    fn maintain(&self) {
        self.answering().take_waiting();
        self.plant.names().refresh(&self.node);
        if let Some((level, text)) = self.plant.maintain(Instant::now()) {
            rosout(&self.node, admission::log_level(level), &text);
        }
    }

    fn publish_diagnostics(&self) {
        let a = self.answering();
        let plants = a.states.get_publisher_count(&self.node);
        let sensed = a.sensors.is_some().then_some(&a.sensed.counters);
        let status = diagnostics::controller_diagnostics(&self.diag_name, &a.responder.counters, plants, sensed);
        drop(a);
        let _ = self.diagnostics.publish(status);
    }

    /// The exit line (counters, writers), then every endpoint before the node and the context.
    async fn close(self, signal: Signal) {
        self.qos_task.abort();
        self.plant.names().refresh(&self.node);
        let exit = {
            let a = self.answering();
            let _ = a.states.set_on_data_available(None);
            serde_json::json!({
                "event": "exit", "signal": format!("{signal:?}"), "counters": a.responder.counters,
                "sensors": a.sensors.is_some().then_some(a.sensed.counters), "paths": a.paths,
                "incompatible_qos_matches": self.incompatible.load(Ordering::Relaxed), "state_writers": self.plant.writers(),
                "ignored_messages": self.plant.dropped(),
            })
        };
        println!("{exit}");
        // The listener holds only a weak reference: this is the last strong one.
        let answering = Arc::into_inner(self.answering).map(|m| m.into_inner().unwrap_or_else(|p| p.into_inner()));
        let (states, commands, sensors) = match answering {
            Some(a) => (Some(a.states), Some(a.commands), a.sensors),
            None => (None, None, None),
        };
        close_node((states, commands, self.clock, self.diagnostics, sensors), self.node, Some(self.spinner), self.context).await;
    }
}

impl Endpoints {
    /// The endpoints and the resolved (state, command) topic names.
    fn create(
        node: &mut ros2_client::Node,
        id: &ros_node_kit::NodeIdentity,
        sensor_input: bool,
        use_sim_time: bool,
    ) -> Result<(Endpoints, (String, String)), Box<dyn std::error::Error>> {
        let (state_topic, state_name) = seat_node::create_topic(node, id, &typed::SEAT_STATE)?;
        let (cmd_topic, cmd_name) = seat_node::create_topic(node, id, &typed::YIELD_FORCE_COMMAND)?;
        let clock =
            if use_sim_time { Some(node.create_subscription(&seat_node::create_topic(node, id, &typed::CLOCK)?.0, None)?) } else { None };
        let (diag_topic, _) = seat_node::create_topic(node, id, &typed::DIAGNOSTICS)?;
        let sensors = if sensor_input { Some(SensorReaders::create(node, id)?) } else { None };
        let io = Endpoints {
            states: node.create_subscription(&state_topic, None)?,
            commands: node.create_publisher(&cmd_topic, None)?,
            clock,
            diagnostics: node.create_publisher(&diag_topic, None)?,
            sensors,
        };
        Ok((io, (state_name, cmd_name)))
    }

    /// Every endpoint with its resolved name, for the QoS watch (a bridge with the wrong
    /// reliability would otherwise leave the controller silent without a word).
    fn endpoints(&self, id: &ros_node_kit::NodeIdentity, names: &(String, String)) -> Vec<(seat_node::qos_watch::GUID, String)> {
        let mut e = vec![(self.states.guid(), names.0.clone()), (self.commands.guid(), names.1.clone())];
        if let Some(c) = &self.clock {
            e.push((c.guid(), "/clock".to_string()));
        }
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
