//! seat_plant_node: the simulated helicopter crew seat of Choi & Wereley (2005) as a ROS 2
//! node. It integrates the floor excitation, the suspension (coil spring, damper, MR yield
//! force, end-stop) and the occupant, publishes `seat/state`, `seat/body_accelerations` and
//! `/clock` every control period and `seat/injury_assessment` at the end of a run, and applies
//! the `yield_force` of each `seat/yield_force_command` as F0 (semi-active seat only).
//!
//! ```text
//! seat_plant_node --ros-args -p suspension:=semi-active -p mode:=lockstep -p output_dir:=out
//! ```
//! Every setting is a declared ROS parameter (see `settings.rs`); `ros2 param set` changes the
//! scenario for the next run (`start_run := true` starts one), model parameters are refused
//! while a run is in progress.
//!
//! The shell only: the loop itself (pacing, command gate, fail-safe, report) is `seat_loop`,
//! run on its own OS thread over [`dds_link::DdsLink`]; this thread keeps the ROS side (signals,
//! parameters, rosout, the latched assessment).

mod dds_link;
mod report;
mod settings;

use std::error::Error;
use std::path::Path;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use ros2_client::{ParameterValue, Publisher};
use ros_node_kit::{close_node, make_context, node_options, rosout, LogLevel, ShutdownSignal};
use seat_loop::{Level, RunInfo, RunReport};
use seat_msgs::msg::InjuryAssessment;

use dds_link::DdsLink;
use settings::RunSettings;

/// The node: the `seat_plant_node` executable of the ROS 2 package seat_testbed (crates/seat_testbed/src/bin)
/// is this function and nothing else.
#[tokio::main(flavor = "current_thread")]
pub async fn main() -> ExitCode {
    match run().await {
        Ok(code) => code,
        Err(e) => {
            eprintln!("seat_plant_node: error: {e}");
            ExitCode::from(2)
        }
    }
}

fn log_level(l: Level) -> LogLevel {
    match l {
        Level::Info => LogLevel::Info,
        Level::Warn => LogLevel::Warn,
        Level::Error => LogLevel::Error,
    }
}

async fn run() -> Result<ExitCode, Box<dyn Error>> {
    let mut stop_signal = ShutdownSignal::install()?;
    let seat_node::Startup { ros, dds, id, base, params } = seat_node::startup(
        "seat_plant_node",
        "ROS 2 node: the simulated MR crew seat and occupant (Choi & Wereley 2005)",
        settings::defaults,
    )?;
    // Refuse a bad start-up configuration at once, naming the parameter, and an output_dir
    // that cannot be written before any DDS discovery is waited for.
    let first = settings::run_settings(&base, &params)?;
    if !first.output_dir.is_empty() {
        check_writable(Path::new(&first.output_dir))?;
    }

    let store = seat_node::ParameterStore::new(&params);
    let running = Arc::new(AtomicBool::new(false));
    let (vbase, vrunning) = (base.clone(), running.clone());
    let options = store.hooks(
        node_options(&ros, &params).describe_parameters(settings::descriptors(&base)),
        move |name| settings::refusal(name, vrunning.load(Ordering::SeqCst)),
        move |p| settings::run_settings(&vbase, &p.to_vec()).map(|_| ()).map_err(|e| e.to_string()),
    );

    let context = make_context(&dds, &ros)?;
    let mut node = context.new_node(id.node_name()?, options)?;
    let spinner = ros_node_kit::spawn_spinner(node.spinner()?);
    let (link, injury) = DdsLink::create(&mut node, &id)?;
    // `~/start_run` (std_srvs/Trigger): answered at once, from its own task; a start it grants is
    // taken by the loop below like the `start_run` parameter.
    let start_by_service = Arc::new(AtomicBool::new(false));
    let start_task = {
        let server = seat_node::start_service::create(&mut node)?;
        let (running, flag, notify) = (running.clone(), start_by_service.clone(), store.notify.clone());
        tokio::spawn(async move {
            loop {
                match server.async_receive_request().await {
                    Ok((id, _)) => {
                        let busy = running.load(Ordering::SeqCst) || flag.load(Ordering::SeqCst);
                        let answer = seat_node::start_service::answer(busy);
                        if answer.success {
                            flag.store(true, Ordering::SeqCst);
                            notify.notify_one();
                        }
                        let _ = server.async_send_response(id, answer).await;
                    }
                    // An undecodable request: never spin on it.
                    Err(_) => tokio::time::sleep(Duration::from_millis(1)).await,
                }
            }
        })
    };
    // /diagnostics once a second, from its own task: idle / running (the loop's counters as of
    // its latest period) / on the fail-safe, and the last run's failure if it failed.
    let last_error = Arc::new(std::sync::Mutex::new(String::new()));
    let diag_task = {
        let (topic, _) = seat_node::create_topic(&node, &id, &seat_msgs::topics::typed::DIAGNOSTICS)?;
        let publisher = node.create_publisher::<seat_msgs::diagnostic_msgs::DiagnosticArray>(&topic, None)?;
        let (running, progress, last_error) = (running.clone(), link.progress.clone(), last_error.clone());
        let (binding, names) = (link.binding.clone(), link.peer_names.clone());
        let name = format!("{}: loop", id.fully_qualified_name().trim_start_matches('/'));
        tokio::spawn(async move {
            let mut tick = tokio::time::interval(Duration::from_secs(1));
            loop {
                tick.tick().await;
                let writers = binding.lock().unwrap().writers_named(|p| names.of(p));
                let _ = publisher.publish(plant_diagnostics(
                    &name,
                    running.load(Ordering::SeqCst),
                    *progress.lock().unwrap(),
                    &writers,
                    &last_error.lock().unwrap(),
                ));
            }
        })
    };
    // Incompatible-QoS matches, named (logged at once, and listed in every later report).
    let incompatible = Arc::new(std::sync::Mutex::new(Vec::<String>::new()));
    let qos_task = {
        let seen = incompatible.clone();
        let events = node.status_receiver().expect("spinner running");
        tokio::spawn(seat_node::qos_watch::watch(events, link.endpoints(&injury), link.peer_names.clone(), move |m| {
            tracing::warn!("{m}");
            seen.lock().unwrap().push(m);
        }))
    };
    println!(
        "{}",
        serde_json::json!({"event": "start", "node": id.fully_qualified_name(), "topics": link.names, "domain_id": dds.domain_id, "localhost_only": dds.localhost_only})
    );
    rosout(&node, LogLevel::Info, &format!("{} up", id.fully_qualified_name()));

    // SIGINT/SIGTERM: stop the current run at the next period (it still reports), then exit 0.
    let stop = Arc::new(AtomicBool::new(false));
    let stopped = Arc::new(tokio::sync::Notify::new());
    let stop_task = {
        let (stop, stopped) = (stop.clone(), stopped.clone());
        tokio::spawn(async move {
            let s = stop_signal.recv().await;
            stop.store(true, Ordering::SeqCst);
            stopped.notify_one();
            s
        })
    };

    let mut link = Some(link);
    let mut first_run = true;
    let mut exit = ExitCode::SUCCESS;
    loop {
        if stop.load(Ordering::SeqCst) {
            break;
        }
        let p = store.snapshot();
        let start_requested = matches!(ros_node_kit::params::get(&p, "start_run"), Some(ParameterValue::Boolean(true)))
            || start_by_service.swap(false, Ordering::SeqCst);
        let autostart = seat_node::param_bool(&p, "autostart").unwrap_or(true);
        if !(start_requested || (first_run && autostart)) {
            // A run starts on `start_run := true`: wait for a parameter change (or a signal).
            tokio::select! {
                _ = store.notify.notified() => {}
                _ = stopped.notified() => {}
            }
            continue;
        }
        first_run = false;
        if start_requested {
            let _ = node.set_parameter("start_run", ParameterValue::Boolean(false));
        }
        let s = match settings::run_settings(&base, &p) {
            Ok(s) => s,
            Err(e) => {
                rosout(&node, LogLevel::Error, &format!("run not started: {e}"));
                exit = ExitCode::from(2);
                if seat_node::param_bool(&p, "exit_after_run").unwrap_or(false) {
                    break;
                }
                continue;
            }
        };
        let Some(l) = link.take() else { break };
        running.store(true, Ordering::SeqCst);
        let (back, result) = one_run(&node, l, &injury, &s, &stop, &incompatible).await;
        running.store(false, Ordering::SeqCst);
        link = back;
        *last_error.lock().unwrap() = match &result {
            Err(e) => e.to_string(),
            Ok(()) => String::new(),
        };
        if let Err(e) = result {
            rosout(&node, LogLevel::Error, &format!("run failed: {e}"));
            exit = ExitCode::from(1);
        }
        if s.exit_after_run || link.is_none() {
            break;
        }
    }
    stop_task.abort();
    qos_task.abort();
    start_task.abort();
    diag_task.abort();
    // The server and the publisher go with their tasks: before the node and the context.
    let _ = start_task.await;
    let _ = diag_task.await;
    if let Some(DdsLink { clock, state, body, commands, sensor_topics, .. }) = link {
        // The run's watch has dropped its clones: these are the last handles (every endpoint
        // goes before the node and the context, or RustDDS cannot remove it cleanly).
        close_node(
            (clock, std::sync::Arc::try_unwrap(state).ok(), body, std::sync::Arc::try_unwrap(commands).ok(), injury, sensor_topics),
            node,
            Some(spinner),
            context,
        )
        .await;
    } else {
        close_node(injury, node, Some(spinner), context).await;
    }
    Ok(exit)
}

/// One run: match the controller, run the loop on its own thread, report. Gives the link back
/// (None only if the loop thread died).
async fn one_run(
    node: &ros2_client::Node,
    mut link: DdsLink,
    injury: &Publisher<InjuryAssessment>,
    s: &RunSettings,
    stop: &Arc<AtomicBool>,
    incompatible: &std::sync::Mutex<Vec<String>>,
) -> (Option<DdsLink>, Result<(), Box<dyn Error>>) {
    link.publish_clock = s.publish_clock;
    link.clock_period = s.clock_period;
    *link.progress.lock().unwrap() = None;
    link.sensor_run = s.sensors.clone().map(|setup| dds_link::SensorRun::new(setup, s.spec.time_step));
    link.output_errors.clear();
    if !s.output_dir.is_empty() {
        if let Err(e) = open_outputs(&mut link, s) {
            link.finish_recordings();
            return (Some(link), Err(e.into()));
        }
    }
    if s.suspension.is_controlled() {
        // Wait (bounded) until a controller is there both ways, so the first state is not lost
        // to discovery; without one the run still goes ahead and the watchdog takes over.
        let wait = async {
            link.state.wait_for_subscription(node).await;
            link.commands.wait_for_publisher(node).await;
        };
        if tokio::time::timeout(Duration::from_secs_f64(s.startup_timeout), wait).await.is_err() {
            rosout(
                node,
                LogLevel::Warn,
                &format!("no controller matched within startup_timeout = {} s: running anyway (fallback will engage)", s.startup_timeout),
            );
        } else {
            // Matching comes early in discovery; the rest of it (both participants' endpoints,
            // ros_discovery_info) briefly keeps the DDS threads busy enough to delay samples by
            // tens of ms. Start once it is over.
            tokio::time::sleep(Duration::from_secs_f64(s.discovery_settle)).await;
        }
    }
    rosout(
        node,
        LogLevel::Info,
        // Tests and lab scripts read this line (the mode as `Lockstep` / `Realtime`).
        &format!("run: {} {} {:?}, period {} s", s.suspension.name(), s.scenario, s.pacing.mode, s.spec.control_period),
    );
    // The machine-readable start of a run (as `start` and the report): tests and lab scripts
    // wait on this, never on the wording of a log line.
    println!(
        "{}",
        serde_json::json!({"event": "run", "suspension": s.suspension.name(), "scenario": s.scenario, "mode": s.pacing.mode.name(), "control_period": s.spec.control_period, "time_step": s.spec.time_step})
    );

    // The loop on its own OS thread; its notices come back here for rosout.
    let t0 = std::time::Instant::now();
    let (commands, state) = (link.commands.clone(), link.state.clone());
    let count = || (commands.get_publisher_count(node) as u64, state.get_subscription_count(node) as u64);
    let mut peers = seat_loop::Peers::default();
    (peers.command_publishers_at_start, peers.state_subscribers_at_start) = count();
    let mut watch = tokio::time::interval(Duration::from_millis(200));
    let mut controller_there = peers.command_publishers_at_start > 0;
    let (done_tx, mut done_rx) = tokio::sync::oneshot::channel();
    let (note_tx, mut note_rx) = tokio::sync::mpsc::unbounded_channel();
    let (model, mut spec, pacing, stop_flag) = (s.model.clone(), s.spec.clone(), s.pacing, stop.clone());
    // Streamed: the rows go to the CSV as each period ends and the measures are computed as
    // they come, so memory stays flat however long the run.
    spec.recording = seat_sim::Recording::Stream;
    let rt_wanted = s.realtime_scheduling;
    // Which command writer this run obeys (the first heard from, or the pinned participant's).
    *link.binding.lock().unwrap() = seat_loop::WriterBinding::new(s.controller_writer, Duration::from_secs_f64(s.rebind_after));
    let (binding, peer_names) = (link.binding.clone(), link.peer_names.clone());
    link.f_max = s.model.mr_damper.max_yield_force;
    let spawned = std::thread::Builder::new().name("plant-loop".into()).spawn(move || {
        // Before the command reader thread starts, which inherits the class (arrivals are
        // stamped as promptly as the loop runs).
        let scheduling = (pacing.mode == seat_loop::Mode::Realtime).then(|| seat_loop::rt::enter(rt_wanted));
        let out = match link.attach(note_tx) {
            Ok(()) => seat_loop::run(&model, spec, &pacing, &mut link, &stop_flag).map_err(|e| e.to_string()),
            Err(e) => Err(format!("loop runtime: {e}")),
        };
        link.detach();
        let _ = done_tx.send((link, out, scheduling));
    });
    if let Err(e) = spawned {
        return (None, Err(format!("loop thread: {e}").into()));
    }
    let (mut link, outcome, scheduling) = loop {
        tokio::select! {
            Some((level, text)) = note_rx.recv() => rosout(node, log_level(level), &text),
            _ = watch.tick(), if s.suspension.is_controlled() => {
                let there = count().0 > 0;
                let at = t0.elapsed().as_secs_f64();
                if controller_there && !there {
                    peers.controller_lost_at_s.push(at);
                    rosout(node, LogLevel::Warn, &format!("the controller is gone: no YieldForceCommand publisher matched ({at:.3} s into the run)"));
                } else if !controller_there && there {
                    peers.controller_back_at_s.push(at);
                    rosout(node, LogLevel::Info, &format!("a controller is matched again ({at:.3} s into the run)"));
                }
                controller_there = there;
            }
            done = &mut done_rx => match done {
                Ok(d) => break d,
                Err(_) => return (None, Err("the plant loop thread died".into())),
            },
        }
    };
    while let Ok((level, text)) = note_rx.try_recv() {
        rosout(node, log_level(level), &text);
    }
    if let Some(sc) = &scheduling {
        rosout(node, LogLevel::Info, &format!("real-time loop ran {}, memory {}", sc.class, sc.memory));
    }
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => {
            // The placeholder report stays: it says the run did not complete.
            link.finish_recordings();
            return (Some(link), Err(e.into()));
        }
    };
    let (summary, result) = outcome.finish(&s.model);
    let info = RunInfo { mode: s.pacing.mode, scenario: &s.scenario, wall_time_s: t0.elapsed().as_secs_f64() };
    let mut rep = RunReport::new(&info, &summary, &result);
    (peers.command_publishers_at_end, peers.state_subscribers_at_end) = count();
    if s.suspension.is_controlled() && peers.command_publishers_at_end == 0 {
        rosout(node, LogLevel::Warn, "no controller matched at the end of the run (no YieldForceCommand publisher)");
    }
    peers.incompatible_qos = incompatible.lock().unwrap().clone();
    {
        // One snapshot of the binding for both (its reader thread may count a last straggler
        // after the loop's own copy of the counter was taken).
        let b = binding.lock().unwrap();
        peer_names.refresh(node);
        peers.command_writers = b.writers_named(|p| peer_names.of(p));
        rep.counters.commands_foreign = b.rejected();
    }
    rep.peers = peers;
    rep.timing.scheduling = scheduling;
    rep.problems = problems(&rep, s);
    for p in &rep.problems {
        rosout(node, LogLevel::Error, p);
    }
    let msg = report::assessment(&rep);
    link.record(|n| &n.injury, &msg, rep.sim_time_s);
    // Finish every recording (each attempted whatever happened to the others), then the report,
    // then tell the world (a script reacting to the assessment finds the files complete).
    link.flush_recordings(&result.history);
    link.finish_recordings();
    rep.output_errors = std::mem::take(&mut link.output_errors);
    if !s.output_dir.is_empty() {
        let path = report_path(s);
        let text = serde_json::to_string_pretty(&rep).expect("a report serialises");
        // Written beside and renamed over the placeholder: a kill mid-write leaves the
        // placeholder, never half a report.
        let tmp = path.with_extension("json.tmp");
        if let Err(e) = std::fs::write(&tmp, text).and_then(|_| std::fs::rename(&tmp, &path)) {
            rep.output_errors.push(format!("{}: {e}", path.display()));
        }
    }
    let published = injury.async_publish(msg).await.map_err(|e| format!("publish injury assessment: {e:?}"));
    match serde_json::to_string(&rep) {
        Ok(line) => println!("{line}"),
        Err(e) => eprintln!("seat_plant_node: report: {e}"),
    }
    let mut failed = rep.output_errors.clone();
    failed.extend(rep.problems.iter().cloned());
    if rep.diverged {
        failed.push("the run diverged: a measure is not finite (see the report); its numbers mean nothing".into());
    }
    if rep.counters.fallback_activations > 0 {
        let c = rep.counters;
        rosout(
            node,
            LogLevel::Warn,
            &format!("run finished with {} fallback activation(s), {} periods on fallback", c.fallback_activations, c.fallback_periods),
        );
    }
    // Give the reliable, latched assessment a moment to reach late subscribers' first
    // handshake before a possible exit (publishing is asynchronous).
    tokio::time::sleep(Duration::from_millis(100)).await;
    if let Err(e) = published {
        failed.push(e);
    }
    let result = if failed.is_empty() { Ok(()) } else { Err(failed.join("; ").into()) };
    (Some(link), result)
}

/// The plant's /diagnostics status; `writers`: the run's command writers so far.
fn plant_diagnostics(
    name: &str,
    running: bool,
    p: Option<dds_link::RunProgress>,
    writers: &[seat_loop::WriterSeen],
    last_error: &str,
) -> seat_msgs::diagnostic_msgs::DiagnosticArray {
    use seat_msgs::diagnostic_msgs::DiagnosticStatus as S;
    let mut values = vec![("state", if running { "running" } else { "idle" }.to_string())];
    let (level, message) = match (running, p) {
        (true, Some(p)) => {
            let c = p.counters;
            values.extend([
                ("sim_time_s", format!("{:.6}", p.sim_time)),
                ("states_published", c.states_published.to_string()),
                ("commands_received", c.commands_received.to_string()),
                ("commands_rejected", c.commands_rejected.to_string()),
                ("commands_late", c.commands_late.to_string()),
                ("commands_foreign", c.commands_foreign.to_string()),
                ("commands_missing", c.commands_missing.to_string()),
                ("fallback_active", p.in_fallback.to_string()),
                ("fallback_activations", c.fallback_activations.to_string()),
                ("fallback_periods", c.fallback_periods.to_string()),
            ]);
            if let Some(w) = writers.iter().find(|w| w.bound) {
                values.push(("command_writer", w.label()));
            }
            let others: Vec<String> =
                writers.iter().filter(|w| !w.bound).map(|w| format!("{}: {} rejected", w.label(), w.rejected)).collect();
            if !others.is_empty() {
                values.push(("foreign_command_writers", others.join("; ")));
            }
            if p.in_fallback {
                (S::WARN, "running on the fail-safe: no valid yield-force command".to_string())
            } else if !others.is_empty() {
                (S::WARN, format!("running; commands of {} other writer(s) rejected", others.len()))
            } else {
                (S::OK, "running".to_string())
            }
        }
        (true, None) => (S::OK, "starting a run".to_string()),
        (false, _) if !last_error.is_empty() => (S::WARN, format!("idle; the last run failed: {last_error}")),
        (false, _) => (S::OK, "idle".to_string()),
    };
    values.push(("last_error", last_error.to_string()));
    seat_node::diagnostics::array(vec![seat_node::diagnostics::status(name, level, &message, &values)])
}

/// Why a completed controlled run still failed: its controller never answered (every period on
/// the fail-safe), or more than `max_fallback_share` of its periods ran on it.
fn problems(rep: &RunReport, s: &RunSettings) -> Vec<String> {
    let c = &rep.counters;
    // A run stopped by SIGINT/SIGTERM is not judged (the node then exits 0, as ROS nodes do).
    if !s.suspension.is_controlled() || c.states_published == 0 || rep.interrupted {
        return Vec::new();
    }
    let accepted = c.commands_received.saturating_sub(c.commands_rejected + c.commands_duplicate);
    if accepted == 0 {
        return vec![format!(
            "the controller never answered: all {} periods ran on the fail-safe (is mr_controller_node running, on this \
             ROS_DOMAIN_ID and namespace, with matching QoS?)",
            c.states_published
        )];
    }
    let share = c.fallback_periods as f64 / c.states_published as f64;
    if share > s.max_fallback_share {
        return vec![format!(
            "{} of {} periods ({:.1} %) ran on the fail-safe: more than max_fallback_share = {}",
            c.fallback_periods,
            c.states_published,
            share * 100.0,
            s.max_fallback_share
        )];
    }
    Vec::new()
}

/// `dir` exists (created if missing) and a file can be written in it; the error names the path.
fn check_writable(dir: &Path) -> Result<(), String> {
    let probe = dir.join(".seat_plant_node-write-test");
    std::fs::create_dir_all(dir)
        .and_then(|_| std::fs::write(&probe, b"ok"))
        .and_then(|_| std::fs::remove_file(&probe))
        .map_err(|e| format!("parameter `output_dir` = {}: cannot write there: {e}", dir.display()))
}

fn report_path(s: &RunSettings) -> std::path::PathBuf {
    Path::new(&s.output_dir).join(format!("{}_report.json", s.suspension.name()))
}

/// Opens the run's recordings in `output_dir`: the MCAP and the CSV (both streamed, flushed every
/// [`dds_link::FLUSH_INTERVAL`]) and a placeholder report marked incomplete, replaced at the end.
fn open_outputs(link: &mut DdsLink, s: &RunSettings) -> Result<(), String> {
    let dir = Path::new(&s.output_dir);
    std::fs::create_dir_all(dir).map_err(|e| format!("output_dir {}: {e}", dir.display()))?;
    let name = s.suspension.name();
    // The placeholder first: from here on, whatever is left in the directory says it is incomplete.
    let started = seat_loop::RunStarted::new(name, s.pacing.mode, &s.scenario, s.spec.control_period, s.spec.time_step);
    let path = report_path(s);
    std::fs::write(&path, serde_json::to_string_pretty(&started).expect("serialises")).map_err(|e| format!("{}: {e}", path.display()))?;
    // A rosbag2 directory per run (`ros2 bag info DIR/<suspension>`): the MCAP in it, its
    // metadata.yaml written when the run ends; DIR/<suspension>.mcap links to the MCAP for the
    // scripts that open it there.
    let bag = dir.join(name);
    std::fs::create_dir_all(&bag).map_err(|e| format!("output_dir {}: {e}", bag.display()))?;
    let _ = std::fs::remove_file(bag.join("metadata.yaml"));
    let file = format!("{name}_0.mcap");
    link.mcap_path = bag.join(&file);
    link.recorder = Some(seat_msgs::McapRecorder::create(&link.mcap_path).map_err(|e| format!("{}: {e}", link.mcap_path.display()))?);
    let link_path = dir.join(format!("{name}.mcap"));
    let _ = std::fs::remove_file(&link_path);
    std::os::unix::fs::symlink(format!("{name}/{file}"), &link_path).map_err(|e| format!("{}: {e}", link_path.display()))?;
    link.bag = Some((bag, file));
    link.csv = Some(dds_link::CsvStream::create(dir.join(format!("{name}.csv")), s.record_period)?);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagnostics_name_the_obeyed_and_the_foreign_command_writers() {
        let progress = dds_link::RunProgress { counters: Default::default(), in_fallback: false, sim_time: 0.1 };
        let w = |guid: &str, bound, rejected, node: Option<&str>| seat_loop::WriterSeen {
            guid: guid.into(),
            accepted: if bound { 10 } else { 0 },
            rejected,
            bound,
            node: node.map(str::to_owned),
        };
        let values = |a: &seat_msgs::diagnostic_msgs::DiagnosticArray| -> Vec<(String, String)> {
            a.status[0].values.iter().map(|kv| (kv.key.clone(), kv.value.clone())).collect()
        };
        let alone = plant_diagnostics("loop", true, Some(progress), &[w("c", true, 0, Some("/mr_controller_node"))], "");
        assert_eq!(alone.status[0].level, seat_msgs::diagnostic_msgs::DiagnosticStatus::OK);
        assert!(values(&alone).contains(&("command_writer".into(), "c (node /mr_controller_node)".into())));
        assert!(!values(&alone).iter().any(|(k, _)| k == "foreign_command_writers"));
        let rogue = plant_diagnostics("loop", true, Some(progress), &[w("c", true, 0, None), w("r", false, 42, None)], "");
        assert_eq!(rogue.status[0].level, seat_msgs::diagnostic_msgs::DiagnosticStatus::WARN);
        assert!(rogue.status[0].message.contains("1 other writer"), "{}", rogue.status[0].message);
        assert!(values(&rogue).contains(&("foreign_command_writers".into(), "r: 42 rejected".into())));
    }
}
