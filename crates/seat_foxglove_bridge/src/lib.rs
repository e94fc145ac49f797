//! seat_foxglove_bridge: the live view. A ROS node of its own (as ROS 2's `foxglove_bridge` is)
//! that subscribes to every topic of the seat_msgs table on its domain and namespace (the pair's,
//! or a rig's: `-r __ns:=/rig2`) and serves them to Foxglove Studio or Lichtblick over the
//! Foxglove WebSocket protocol at `ws://HOST:port`, each channel with its type's `ros2msg` schema
//! and CDR messages, decimated to `max_rate` per topic so a 10 kHz loop does not flood a browser.
//!
//! ```text
//! seat_foxglove_bridge [--ros-args -p port:=8765 -p max_rate:=200.0 -p address:=0.0.0.0]
//! ```
//!
//! It only reads: it offers no client publishing, no services and no parameters to Foxglove, and
//! reads the pair's volatile topics best effort (a reliable reader would ask the controller's
//! reliable command writer for repairs), so it cannot slow the loop beyond the receiving.
//! Stdout: `{"event": "start", ...}` once serving, `{"event": "exit", ...}` with each topic's
//! counts at SIGINT/SIGTERM.

pub mod forward;
pub mod params;

use std::future::Future;
use std::pin::Pin;
use std::process::ExitCode;
use std::sync::Arc;

use foxglove::{Context, WebSocketServer, WebSocketServerHandle};
use ros2_client::qos::{Durability, Reliability};
use ros2_client::{Node, QosProfile};
use ros_node_kit::{close_node, make_context, node_options, NodeIdentity, RosArgs, ShutdownSignal};
use seat_msgs::topics::{typed, Topic};

use forward::{Counts, Forwarder, Latched, Stamped};

pub const NODE_NAME: &str = "seat_foxglove_bridge";
const ABOUT: &str = "ROS 2 node: the seat topics served to Foxglove (WebSocket) for a live view";

/// Why the bridge could not start (exit 2).
#[derive(Debug, thiserror::Error)]
enum StartError {
    #[error("{0}")]
    Startup(String),
    #[error("{0}")]
    Parameters(String),
    #[error("parameter `port`/`address`: cannot serve on {addr}: {why}")]
    Serve { addr: String, why: String },
    #[error("{0}")]
    Dds(String),
}

fn startup_err(e: impl std::fmt::Display) -> StartError {
    StartError::Startup(e.to_string())
}

fn dds_err(e: impl std::fmt::Debug) -> StartError {
    StartError::Dds(format!("{e:?}"))
}

/// The executable `seat_foxglove_bridge` of the ROS 2 package seat_testbed is this function.
pub fn main() -> ExitCode {
    let rt = match tokio::runtime::Builder::new_current_thread().enable_all().build() {
        Ok(rt) => rt,
        Err(e) => {
            eprintln!("{NODE_NAME}: error: tokio runtime: {e}");
            return ExitCode::from(2);
        }
    };
    match rt.block_on(run()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{NODE_NAME}: error: {e}");
            ExitCode::from(2)
        }
    }
}

/// `--ros-args`, logging, the ROS_* environment, the node's name and its parameters (defaults
/// < params files < `-p`; an override naming no parameter is warned about and ignored).
fn startup() -> Result<(RosArgs, ros_node_kit::DdsEnv, NodeIdentity, params::Params), StartError> {
    let (ros, rest) = RosArgs::from_env().map_err(startup_err)?;
    clap::Command::new(NODE_NAME).about(ABOUT).get_matches_from(rest);
    ros_node_kit::init_logging(&ros).map_err(startup_err)?;
    let dds = ros_node_kit::DdsEnv::from_env().map_err(startup_err)?;
    let id = NodeIdentity::new(NODE_NAME, "/", &ros).map_err(startup_err)?;
    let declared = params::defaults();
    let refs: Vec<(&str, ros2_client::ParameterValue)> = declared.iter().map(|(k, v)| (k.as_str(), v.clone())).collect();
    let mut p = ros_node_kit::resolve_parameters(&ros, &id, &refs).map_err(startup_err)?;
    p.retain(|(name, _)| {
        let known = declared.iter().any(|(d, _)| d == name);
        if !known {
            tracing::warn!("parameter override `{name}` matches no parameter of {NODE_NAME}: ignored");
        }
        known
    });
    Ok((ros, dds, id, p))
}

async fn run() -> Result<(), StartError> {
    let mut stop = ShutdownSignal::install().map_err(startup_err)?;
    let (ros, dds, id, p) = startup()?;
    let settings = params::settings(&p).map_err(StartError::Parameters)?;
    // Before any other thread exists: each one (the SDK's runtime, RustDDS's) inherits it.
    if settings.background_scheduling {
        background_scheduling();
    }
    // The server first: a port in use costs no DDS participant.
    let fox = Context::new();
    let latched = Arc::new(Latched::default());
    let server = serve(&fox, &settings, latched.clone())?;
    let store = seat_node::ParameterStore::new(&p);
    let options = store.hooks(node_options(&ros, &p).describe_parameters(params::descriptors()), params::refusal, |_| Ok(()));
    let context = make_context(&dds, &ros).map_err(|e| StartError::Dds(e.to_string()))?;
    let mut node = context.new_node(id.node_name().map_err(startup_err)?, options).map_err(dds_err)?;
    let spinner = ros_node_kit::spawn_spinner(node.spinner().map_err(dds_err)?);
    let bridge = Bridge { node: &mut node, id: &id, fox: &fox, latched, max_rate: settings.max_rate };
    let (tasks, counts) = bridge.every_topic()?;
    let topics: Vec<&String> = counts.iter().map(|(t, _)| t).collect();
    println!(
        "{}",
        serde_json::json!({"event": "start", "node": id.fully_qualified_name(), "address": settings.address,
            "port": server.port(), "max_rate_hz": settings.max_rate, "nice": nice(), "topics": topics})
    );
    tracing::info!("serving {} topics on ws://{}:{} at most {} Hz each", counts.len(), settings.address, server.port(), settings.max_rate);
    let signal = tokio::select! {
        s = stop.recv() => s,
        _ = futures::future::join_all(tasks) => unreachable!("forwarders run until dropped"),
    };
    let per_topic: serde_json::Map<String, serde_json::Value> = counts.iter().map(|(t, c)| (t.clone(), c.json())).collect();
    println!("{}", serde_json::json!({"event": "exit", "signal": format!("{signal:?}"), "topics": per_topic}));
    server.stop().wait().await;
    close_node((), node, Some(spinner), context).await;
    Ok(())
}

/// The nice value of a bridge in the background: CFS then gives it about a tenth of a core's
/// share against the pair's threads (nice 0) when they compete, and wakes theirs first, yet it
/// still runs on a machine that is busy with other work (SCHED_IDLE starved it for seconds on
/// the loaded 2-core test machine, and a late client waited).
pub const BACKGROUND_NICE: i32 = 10;

/// Lowers the calling thread to [`BACKGROUND_NICE`] (on Linux nice is per thread, and threads
/// it creates inherit it). Lowering one's own priority needs no privilege; a refusal is logged
/// and the bridge runs as it is.
fn background_scheduling() {
    // SAFETY: plain syscalls on the calling thread (who = 0).
    let r = unsafe { libc::setpriority(libc::PRIO_PROCESS, 0, BACKGROUND_NICE) };
    if r != 0 {
        tracing::warn!("background_scheduling: nice {BACKGROUND_NICE} refused ({}); running as started", std::io::Error::last_os_error());
    }
}

/// The Foxglove WebSocket server on `address:port`, read-only (no capabilities), on its own
/// runtime: the SDK's multi-threaded one, so serving a browser never waits on the DDS side.
fn serve(fox: &Arc<Context>, s: &params::Settings, latched: Arc<Latched>) -> Result<WebSocketServerHandle, StartError> {
    let (fox, addr, port) = (fox.clone(), s.address.clone(), s.port);
    // start_blocking may not run inside an async context: a thread of its own.
    let started = std::thread::spawn(move || {
        WebSocketServer::new().name(NODE_NAME).bind(addr, port).context(&fox).listener(latched).start_blocking()
    })
    .join()
    .map_err(|_| StartError::Serve { addr: format!("{}:{}", s.address, s.port), why: "server thread panicked".into() })?;
    started.map_err(|e| StartError::Serve { addr: format!("{}:{}", s.address, s.port), why: e.to_string() })
}

/// The calling thread's nice value, as the start line reports it.
fn nice() -> i32 {
    // SAFETY: a plain syscall on the calling thread (who = 0).
    unsafe { libc::getpriority(libc::PRIO_PROCESS, 0) }
}

type Task = Pin<Box<dyn Future<Output = ()>>>;
/// Each topic's counts, by its resolved name.
type TopicCounts = Vec<(String, Arc<Counts>)>;

/// What the forwarders are made from.
struct Bridge<'a> {
    node: &'a mut Node,
    id: &'a NodeIdentity,
    fox: &'a Arc<Context>,
    latched: Arc<Latched>,
    max_rate: f64,
}

impl Bridge<'_> {
    /// A forwarder for every topic of the seat_msgs table, and each one's counts by name.
    fn every_topic(mut self) -> Result<(Vec<Task>, TopicCounts), StartError> {
        let mut tasks = Vec::new();
        let mut counts = Vec::new();
        self.add(&typed::SEAT_STATE, &mut tasks, &mut counts)?;
        self.add(&typed::BODY_ACCELERATIONS, &mut tasks, &mut counts)?;
        self.add(&typed::YIELD_FORCE_COMMAND, &mut tasks, &mut counts)?;
        self.add(&typed::INJURY_ASSESSMENT, &mut tasks, &mut counts)?;
        self.add(&typed::CLOCK, &mut tasks, &mut counts)?;
        self.add(&typed::FLOOR_IMU, &mut tasks, &mut counts)?;
        self.add(&typed::SEAT_IMU, &mut tasks, &mut counts)?;
        self.add(&typed::STROKE, &mut tasks, &mut counts)?;
        self.add(&typed::IMPACT_VELOCITY, &mut tasks, &mut counts)?;
        self.add(&typed::ESTIMATED_STATE, &mut tasks, &mut counts)?;
        self.add(&typed::DIAGNOSTICS, &mut tasks, &mut counts)?;
        Ok((tasks, counts))
    }

    fn add<M: Stamped>(&mut self, topic: &Topic<M>, tasks: &mut Vec<Task>, counts: &mut TopicCounts) -> Result<(), StartError> {
        let (dds_topic, resolved) = seat_node::create_topic(self.node, self.id, topic).map_err(|e| StartError::Dds(e.to_string()))?;
        let sub = self.node.create_subscription::<M>(&dds_topic, Some(reader_qos(topic.qos.clone()))).map_err(dds_err)?;
        let channel = forward::channel::<M>(self.fox, &resolved).map_err(|e| StartError::Dds(format!("channel {resolved}: {e}")))?;
        let latched = (topic.qos.durability == Durability::TransientLocal).then(|| self.latched.clone());
        let c = Arc::new(Counts::default());
        counts.push((resolved, c.clone()));
        let interval = std::time::Duration::from_secs_f64(1.0 / self.max_rate);
        tasks.push(Box::pin(Forwarder { sub, channel, counts: c, latched, interval }.run()));
        Ok(())
    }
}

/// The bridge's reader QoS: the table's, read best effort where the topic is volatile (a
/// monitor's reader: no acknowledgements asked of the pair's writers, no repairs), and reliable
/// where it is latched (transient local needs a reliable reader to get the stored sample).
fn reader_qos(table: QosProfile) -> QosProfile {
    match table.durability {
        Durability::TransientLocal => table,
        _ => QosProfile { reliability: Reliability::BestEffort, ..table },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn volatile_topics_are_read_best_effort_latched_ones_as_offered() {
        assert_eq!(reader_qos(typed::YIELD_FORCE_COMMAND.qos.clone()).reliability, Reliability::BestEffort);
        assert_eq!(reader_qos(typed::DIAGNOSTICS.qos.clone()).reliability, Reliability::BestEffort);
        assert_eq!(reader_qos(typed::INJURY_ASSESSMENT.qos.clone()), typed::INJURY_ASSESSMENT.qos);
        assert_eq!(reader_qos(typed::SEAT_STATE.qos.clone()), typed::SEAT_STATE.qos);
    }
}
