//! The plant's tasks beside its runs, each on the node's thread: the `~/start_run` service, the
//! `~/run` action, /diagnostics once a second, the incompatible-QoS watch, and the signal that
//! stops it.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use ros_node_kit::ShutdownSignal;
use seat_msgs::diagnostic_msgs::DiagnosticArray;
use tokio::task::JoinHandle;

use crate::diagnostics::{plant_diagnostics, Status};
use crate::run::PlantShell;

/// What the tasks and the runs share.
#[derive(Clone, Default)]
pub struct Flags {
    /// A run is in progress.
    pub running: Arc<AtomicBool>,
    /// `~/start_run` granted a start, not taken yet.
    pub start_by_service: Arc<AtomicBool>,
    /// SIGINT/SIGTERM: stop the current run at the next period (it still reports), then exit 0.
    pub stop: Arc<AtomicBool>,
    /// What the current run's loop watches: raised by a signal or by the run action's cancel.
    pub run_stop: Arc<AtomicBool>,
    /// The run action's cancel stopped (or will stop) the current run.
    pub cancelled: Arc<AtomicBool>,
    /// A run the `~/run` action accepted, not taken yet.
    pub action: Arc<Mutex<Option<crate::action::ActionStart>>>,
    pub stopped: Arc<tokio::sync::Notify>,
    /// The last run's failure ("" if it did not fail).
    pub last_error: Arc<Mutex<String>>,
}

pub struct Tasks {
    start: JoinHandle<()>,
    action: JoinHandle<()>,
    diagnostics: JoinHandle<()>,
    qos: JoinHandle<()>,
    signal: JoinHandle<()>,
}

impl Tasks {
    pub fn spawn(
        shell: &mut PlantShell,
        id: &ros_node_kit::NodeIdentity,
        flags: &Flags,
        store: &seat_node::ParameterStore,
        base: &seat_config::Config,
        endpoints: Vec<(seat_node::qos_watch::GUID, String)>,
        signal: ShutdownSignal,
    ) -> Result<Tasks, String> {
        let log = shell.node.logging_handle();
        let a = crate::action::ActionNode {
            flags: flags.clone(),
            store: store.clone(),
            base: base.clone(),
            progress: shell.progress.clone(),
            log,
        };
        Ok(Tasks {
            start: start_service(shell, flags, store)?,
            action: crate::action::spawn(&mut shell.node, a)?,
            diagnostics: diagnostics(shell, id, flags)?,
            qos: qos_watch(shell, endpoints),
            signal: stop_on(signal, flags),
        })
    }

    /// Stops every task; the server and the publisher go with theirs, before the node.
    pub async fn close(self) {
        for t in [&self.signal, &self.qos, &self.start, &self.action, &self.diagnostics] {
            t.abort();
        }
        let _ = self.start.await;
        let _ = self.action.await;
        let _ = self.diagnostics.await;
    }
}

/// `~/start_run` (std_srvs/Trigger): answered at once, from its own task; a start it grants is
/// taken by the node's loop like the `start_run` parameter.
fn start_service(shell: &mut PlantShell, flags: &Flags, store: &seat_node::ParameterStore) -> Result<JoinHandle<()>, String> {
    let server = seat_node::start_service::create(&mut shell.node)?;
    let (running, granted, notify) = (flags.running.clone(), flags.start_by_service.clone(), store.notify.clone());
    Ok(tokio::spawn(async move {
        loop {
            match server.async_receive_request().await {
                Ok((id, _)) => {
                    let busy = running.load(Ordering::SeqCst) || granted.load(Ordering::SeqCst);
                    let answer = seat_node::start_service::answer(busy);
                    if answer.success {
                        granted.store(true, Ordering::SeqCst);
                        notify.notify_one();
                    }
                    let _ = server.async_send_response(id, answer).await;
                }
                // An undecodable request: never spin on it.
                Err(_) => tokio::time::sleep(Duration::from_millis(1)).await,
            }
        }
    }))
}

/// /diagnostics once a second: idle / running (the loop's counters as of its latest period) / on
/// the fail-safe, and the last run's failure if it failed.
fn diagnostics(shell: &mut PlantShell, id: &ros_node_kit::NodeIdentity, flags: &Flags) -> Result<JoinHandle<()>, String> {
    let (topic, _) = seat_node::create_topic(&shell.node, id, &seat_msgs::topics::typed::DIAGNOSTICS).map_err(|e| e.to_string())?;
    let publisher = shell.node.create_publisher::<DiagnosticArray>(&topic, None).map_err(|e| format!("{e:?}"))?;
    let (flags, progress, admitter) = (flags.clone(), shell.progress.clone(), shell.admitter.clone());
    let name = format!("{}: loop", id.fully_qualified_name().trim_start_matches('/'));
    Ok(tokio::spawn(async move {
        let mut tick = tokio::time::interval(Duration::from_secs(1));
        loop {
            tick.tick().await;
            let writers = admitter.writers();
            let status = Status {
                running: flags.running.load(Ordering::SeqCst),
                progress: *progress.lock().unwrap(),
                writers: &writers,
                last_error: &flags.last_error.lock().unwrap(),
            };
            let _ = publisher.publish(plant_diagnostics(&name, &status));
        }
    }))
}

/// Incompatible-QoS matches, named (logged at once, and listed in every later report).
fn qos_watch(shell: &PlantShell, endpoints: Vec<(seat_node::qos_watch::GUID, String)>) -> JoinHandle<()> {
    let seen = shell.incompatible.clone();
    let events = shell.node.status_receiver().expect("spinner running");
    tokio::spawn(seat_node::qos_watch::watch(events, endpoints, shell.admitter.names().clone(), move |m| {
        tracing::warn!("{m}");
        seen.lock().unwrap().push(m);
    }))
}

fn stop_on(mut signal: ShutdownSignal, flags: &Flags) -> JoinHandle<()> {
    let (stop, run_stop, stopped) = (flags.stop.clone(), flags.run_stop.clone(), flags.stopped.clone());
    tokio::spawn(async move {
        let _ = signal.recv().await;
        stop.store(true, Ordering::SeqCst);
        run_stop.store(true, Ordering::SeqCst);
        stopped.notify_one();
    })
}
