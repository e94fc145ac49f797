//! seat_plant_node: the simulated helicopter crew seat of Choi & Wereley (2005) as a ROS 2
//! node. It integrates the floor excitation, the suspension (coil spring, damper, MR yield
//! force, end-stop) and the occupant, publishes `seat/state`, `seat/body_accelerations` and
//! `/clock` every control period and `seat/injury_assessment` at the end of a run, and applies
//! the `yield_force` of each `seat/yield_force_command` as F0 (semi-active seat only).
//!
//! ```text
//! seat_plant_node --ros-args -p suspension:=semi-active -p mode:=lockstep -p output_dir:=out
//! ```
//! Every setting is a declared ROS parameter (`params.rs`, one table); `ros2 param set` changes
//! the scenario for the next run (`start_run := true` starts one), model parameters are refused
//! while a run is in progress. `--print-parameters` prints the table as the README has it.
//!
//! The shell only: the loop itself (pacing, command gate, fail-safe, report) is `seat_loop`, run
//! on its own OS thread over [`link::DdsLink`] ([`run::Run`]); this thread keeps the ROS side
//! (signals, parameters, rosout, the services and /diagnostics of [`tasks`]).

mod action;
mod commands;
mod daq;
mod diagnostics;
mod error;
mod judge;
mod link;
mod notices;
mod params;
mod publishers;
mod recorder;
mod report;
mod run;
mod settings;
mod tasks;

use std::path::Path;
use std::process::ExitCode;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};

use ros2_client::ParameterValue;
use ros_node_kit::{close_node, make_context, node_options, rosout, LogLevel, ShutdownSignal};
use seat_config::Config;
use seat_node::admission::{self, Admitter, WriterBinding};
use std::time::Duration;

use run::{PlantShell, Run};
use tasks::Flags;

const ABOUT: &str = "ROS 2 node: the simulated MR crew seat and occupant (Choi & Wereley 2005)";

/// Why the node could not start (exit 2).
#[derive(Debug, thiserror::Error)]
enum StartError {
    #[error("{0}")]
    Startup(Box<dyn std::error::Error>),
    #[error("{0}")]
    Node(#[from] seat_node::NodeError),
    #[error("parameter `output_dir` = {dir}: cannot write there: {why}")]
    OutputDir { dir: String, why: std::io::Error },
    #[error("{0}")]
    Dds(String),
}

/// The node: the `seat_plant_node` executable of the ROS 2 package seat_testbed (crates/seat_testbed/src/bin)
/// is this function and nothing else.
#[tokio::main(flavor = "current_thread")]
pub async fn main() -> ExitCode {
    if std::env::args().any(|a| a == "--print-parameters") {
        print!("{}", params::markdown(&Config::default()));
        return ExitCode::SUCCESS;
    }
    match run().await {
        Ok(code) => code,
        Err(e) => {
            eprintln!("seat_plant_node: error: {e}");
            ExitCode::from(2)
        }
    }
}

async fn run() -> Result<ExitCode, StartError> {
    let stop_signal = ShutdownSignal::install().map_err(|e| StartError::Startup(e.into()))?;
    let startup = seat_node::startup("seat_plant_node", ABOUT, params::defaults).map_err(StartError::Startup)?;
    // Refuse a bad start-up configuration at once, naming the parameter, and an output_dir
    // that cannot be written before any DDS discovery is waited for.
    let first = settings::run_settings(&startup.base, &startup.params)?;
    if !first.output_dir.is_empty() {
        check_writable(Path::new(&first.output_dir))?;
    }
    let plant = Plant::create(startup, stop_signal)?;
    let code = plant.serve().await;
    plant.close().await;
    Ok(code)
}

/// The node between runs: its ROS side, and what a run needs of it.
struct Plant {
    shell: PlantShell,
    context: ros2_client::Context,
    spinner: tokio::task::JoinHandle<Result<(), String>>,
    store: seat_node::ParameterStore,
    base: Config,
    flags: Flags,
    tasks: tasks::Tasks,
}

impl Plant {
    fn create(startup: seat_node::Startup, stop_signal: ShutdownSignal) -> Result<Plant, StartError> {
        let seat_node::Startup { ros, dds, id, base, params } = startup;
        let store = seat_node::ParameterStore::new(&params);
        let flags = Flags::default();
        let (vbase, vrunning) = (base.clone(), flags.running.clone());
        let options = store.hooks(
            node_options(&ros, &params).describe_parameters(params::descriptors(&base)),
            move |name| params::refusal(name, vrunning.load(Ordering::SeqCst)),
            move |p| settings::run_settings(&vbase, &p.to_vec()).map(|_| ()).map_err(|e| e.to_string()),
        );
        let context = make_context(&dds, &ros).map_err(|e| StartError::Dds(e.to_string()))?;
        let mut node = context
            .new_node(id.node_name().map_err(|e| StartError::Dds(e.to_string()))?, options)
            .map_err(|e| StartError::Dds(format!("{e:?}")))?;
        let spinner = ros_node_kit::spawn_spinner(node.spinner().map_err(|e| StartError::Dds(format!("{e:?}")))?);
        let topics = publishers::Topics::create(&mut node, &id)?;
        let endpoints = topics.endpoints();
        // Commands from its controller by identity; every other writer's dropped on arrival.
        let admitter = Admitter::new(WriterBinding::new(None, Duration::from_secs(1)), Default::default(), &admission::COMMANDS)
            .preferring(&admission::peer_in_namespace(&id, "mr_controller_node"))
            .dropping_with(context.domain_participant());
        let reader = commands::CommandReader::new(topics.commands, admitter.clone());
        let (state, commands) = (topics.publishers.state.clone(), reader.subscription().clone());
        let progress = link::Progress::default();
        let link = link::DdsLink::new(topics.publishers, topics.names.clone(), reader, progress.clone());
        let mut shell = PlantShell {
            node,
            link: Arc::new(Mutex::new(link)),
            injury: topics.injury,
            names: topics.names,
            admitter,
            incompatible: Default::default(),
            state,
            commands,
            progress,
        };
        let tasks = tasks::Tasks::spawn(&mut shell, &id, &flags, &store, &base, endpoints, stop_signal).map_err(StartError::Dds)?;
        let start = serde_json::json!({
            "event": "start", "node": id.fully_qualified_name(), "topics": shell.names,
            "domain_id": dds.domain_id, "localhost_only": dds.localhost_only,
        });
        println!("{start}");
        rosout(&shell.node, LogLevel::Info, &format!("{} up", id.fully_qualified_name()));
        Ok(Plant { shell, context, spinner, store, base, flags, tasks })
    }

    /// Runs whenever one is asked for (at start-up with `autostart`, `start_run`, `~/start_run`,
    /// `~/run`) until a signal or `exit_after_run`; the exit code: 2 for settings refused, 1 for a
    /// failed run.
    async fn serve(&self) -> ExitCode {
        let mut first_run = true;
        let mut exit = ExitCode::SUCCESS;
        while !self.flags.stop.load(Ordering::SeqCst) {
            let action = self.flags.action.lock().unwrap().take();
            let p = self.store.snapshot();
            if action.is_none() && !self.start_wanted(&p, first_run) {
                // A run starts on `start_run := true`: wait for a parameter change (or a signal).
                tokio::select! {
                    _ = self.store.notify.notified() => {}
                    _ = self.flags.stopped.notified() => {}
                }
                continue;
            }
            first_run = false;
            // An action's run: its overrides for this run only (checked when it was accepted).
            let p = action.as_ref().map_or(p.clone(), |a| action::merged(&p, &a.overrides));
            let s = match settings::run_settings(&self.base, &p) {
                Ok(s) => s,
                Err(e) => {
                    rosout(&self.shell.node, LogLevel::Error, &format!("run not started: {e}"));
                    exit = ExitCode::from(2);
                    if let Some(a) = action {
                        let _ = a.done.send(action::RunEnd { assessment: None, error: Some(e.to_string()) });
                    }
                    if seat_node::param_bool(&p, params::EXIT_AFTER_RUN.name).unwrap_or(false) {
                        break;
                    }
                    continue;
                }
            };
            self.flags.running.store(true, Ordering::SeqCst);
            // A signal raised before this point still stops the run.
            self.flags.run_stop.store(self.flags.stop.load(Ordering::SeqCst), Ordering::SeqCst);
            let (assessment, result) = Run::execute(&self.shell, &s, &self.flags.run_stop).await;
            self.flags.running.store(false, Ordering::SeqCst);
            *self.flags.last_error.lock().unwrap() = result.as_ref().err().map(ToString::to_string).unwrap_or_default();
            if let Err(e) = &result {
                rosout(&self.shell.node, LogLevel::Error, &format!("run failed: {e}"));
                exit = ExitCode::from(1);
            }
            if let Some(a) = action {
                let _ = a.done.send(action::RunEnd { assessment, error: result.as_ref().err().map(ToString::to_string) });
            }
            if s.exit_after_run || result.is_err_and(|e| e.is_fatal()) {
                break;
            }
        }
        exit
    }

    /// Whether a run should start now (a start taken resets `start_run`).
    fn start_wanted(&self, p: &[(String, ParameterValue)], first_run: bool) -> bool {
        let by_param = matches!(ros_node_kit::params::get(p, params::START_RUN.name), Some(ParameterValue::Boolean(true)));
        let requested = by_param || self.flags.start_by_service.swap(false, Ordering::SeqCst);
        let autostart = seat_node::param_bool(p, params::AUTOSTART.name).unwrap_or(true);
        if requested {
            let _ = self.shell.node.set_parameter(params::START_RUN.name, ParameterValue::Boolean(false));
        }
        requested || (first_run && autostart)
    }

    /// Every endpoint goes before the node and the context, or RustDDS cannot remove it cleanly.
    async fn close(self) {
        self.tasks.close().await;
        let PlantShell { node, link, injury, state, commands, .. } = self.shell;
        // The run's thread has dropped its clone of the link: this is the last handle.
        let link = Arc::try_unwrap(link).ok().map(|m| m.into_inner().unwrap_or_else(|p| p.into_inner()));
        close_node((link, injury, state, commands), node, Some(self.spinner), self.context).await;
    }
}

/// `dir` exists (created if missing) and a file can be written in it; the error names the path.
fn check_writable(dir: &Path) -> Result<(), StartError> {
    let probe = dir.join(".seat_plant_node-write-test");
    std::fs::create_dir_all(dir)
        .and_then(|_| std::fs::write(&probe, b"ok"))
        .and_then(|_| std::fs::remove_file(&probe))
        .map_err(|why| StartError::OutputDir { dir: dir.display().to_string(), why })
}
