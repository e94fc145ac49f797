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

mod gate;
mod io;
mod loops;
mod report;
mod settings;

use std::error::Error;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use ros2_client::ParameterValue;
use ros_node_kit::{close_node, make_context, node_options, rosout, LogLevel, ShutdownSignal};

use settings::{Mode, RunSettings};

#[tokio::main(flavor = "current_thread")]
async fn main() -> ExitCode {
    match run().await {
        Ok(code) => code,
        Err(e) => {
            eprintln!("seat_plant_node: error: {e}");
            ExitCode::from(2)
        }
    }
}

async fn run() -> Result<ExitCode, Box<dyn Error>> {
    let mut stop_signal = ShutdownSignal::install()?;
    let seat_node::Startup { ros, dds, id, base, params } = seat_node::startup(
        "seat_plant_node",
        "ROS 2 node: the simulated MR crew seat and occupant (Choi & Wereley 2005)",
        settings::defaults,
    )?;
    // Refuse a bad start-up configuration at once, naming the parameter.
    settings::run_settings(&base, &params)?;

    let store = seat_node::ParameterStore::new(&params);
    let running = Arc::new(AtomicBool::new(false));
    let (vbase, vrunning) = (base.clone(), running.clone());
    let options = store.hooks(
        node_options(&ros, &params),
        move |name| {
            if name == "model_config_file" {
                Some("`model_config_file` is read at start-up only; set `model.*` parameters or restart the node".into())
            } else if vrunning.load(Ordering::SeqCst) && settings::is_model_parameter(name) {
                Some(format!("`{name}` is a model parameter and a run is in progress: refused (set it between runs)"))
            } else {
                None
            }
        },
        move |p| settings::run_settings(&vbase, &p.to_vec()).map(|_| ()).map_err(|e| e.to_string()),
    );

    let context = make_context(&dds)?;
    let mut node = context.new_node(id.node_name()?, options)?;
    let spinner = ros_node_kit::spawn_spinner(node.spinner()?);
    let mut io = io::Io::create(&mut node, &id)?;
    println!(
        "{}",
        serde_json::json!({"event": "start", "node": id.fully_qualified_name(), "topics": io.names, "domain_id": dds.domain_id, "localhost_only": dds.localhost_only})
    );
    rosout(&node, LogLevel::Info, &format!("{} up", id.fully_qualified_name()));

    // SIGINT/SIGTERM: stop the current run at the next period (it still reports), then exit 0.
    let stop = Arc::new(AtomicBool::new(false));
    let stop_task = {
        let stop = stop.clone();
        tokio::spawn(async move {
            let s = stop_signal.recv().await;
            stop.store(true, Ordering::SeqCst);
            s
        })
    };

    let mut first_run = true;
    let mut exit = ExitCode::SUCCESS;
    loop {
        if stop.load(Ordering::SeqCst) {
            break;
        }
        let p = store.snapshot();
        let start_requested = matches!(ros_node_kit::params::get(&p, "start_run"), Some(ParameterValue::Boolean(true)));
        let autostart = seat_node::param_bool(&p, "autostart").unwrap_or(true);
        if !(start_requested || (first_run && autostart)) {
            tokio::time::sleep(Duration::from_millis(50)).await;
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
        running.store(true, Ordering::SeqCst);
        let result = one_run(&node, &mut io, &s, &stop).await;
        running.store(false, Ordering::SeqCst);
        if let Err(e) = result {
            rosout(&node, LogLevel::Error, &format!("run failed: {e}"));
            exit = ExitCode::from(1);
        }
        if s.exit_after_run {
            break;
        }
    }
    stop_task.abort();
    let io::Io { clock, state, body, injury, commands, .. } = io;
    close_node((clock, state, body, injury, commands), node, Some(spinner), context).await;
    Ok(exit)
}

async fn one_run(node: &ros2_client::Node, io: &mut io::Io, s: &RunSettings, stop: &AtomicBool) -> Result<(), Box<dyn Error>> {
    io.publish_clock = s.publish_clock;
    if !s.output_dir.is_empty() {
        std::fs::create_dir_all(&s.output_dir)?;
        let path = std::path::Path::new(&s.output_dir).join(format!("{}.mcap", s.suspension.name()));
        io.recorder = Some(seat_msgs::McapRecorder::create(&path)?);
    }
    if s.suspension.is_controlled() {
        // Wait (bounded) until a controller is there both ways, so the first state is not lost
        // to discovery; without one the run still goes ahead and the watchdog takes over.
        let wait = async {
            io.state.wait_for_subscription(node).await;
            io.commands.wait_for_publisher(node).await;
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
    rosout(node, LogLevel::Info, &format!("run: {} {} {:?}, period {} s", s.suspension.name(), s.scenario, s.mode, s.spec.control_period));
    let t0 = std::time::Instant::now();
    let outcome = match s.mode {
        Mode::Lockstep => loops::lockstep(node, io, s, stop).await?,
        Mode::Realtime => loops::realtime(node, io, s, stop).await?,
    };
    let wall = t0.elapsed().as_secs_f64();
    let fallback_at_end = outcome.gate.in_fallback();
    let counters = outcome.gate.counters;
    let end_time = outcome.sim.time();
    let result = outcome.sim.finish(&s.cfg);
    let msg = report::assessment(s, &result, &counters, fallback_at_end, end_time);
    io.record(&io.names.injury.clone(), &msg, end_time);
    io.injury.async_publish(msg).await.map_err(|e| format!("publish injury assessment: {e:?}"))?;
    let mut rep = serde_json::to_value(report::Report {
        event: "report",
        suspension: s.suspension.name(),
        mode: match s.mode {
            Mode::Lockstep => "lockstep",
            Mode::Realtime => "realtime",
        },
        scenario: &s.scenario,
        sink_rate: msg_sink_rate(s),
        shock_duration: match s.spec.excitation {
            seat_physics::Excitation::HalfSine { duration, .. } => duration,
            _ => f64::NAN,
        },
        control_period: s.spec.control_period,
        physics_step: s.spec.time_step,
        measures: result.measures,
        injury: report::rows(&result.measures),
        counters,
        fallback_active_at_end: fallback_at_end,
    })?;
    rep["interrupted"] = outcome.interrupted.into();
    rep["fallback_times"] = serde_json::to_value(&outcome.fallback_times)?;
    rep["wall_time_s"] = wall.into();
    rep["sim_time_s"] = end_time.into();
    println!("{rep}");
    if !s.output_dir.is_empty() {
        let dir = std::path::Path::new(&s.output_dir);
        std::fs::write(dir.join(format!("{}_report.json", s.suspension.name())), serde_json::to_string_pretty(&rep)?)?;
        let csv = std::fs::File::create(dir.join(format!("{}.csv", s.suspension.name())))?;
        result.history.write_csv(std::io::BufWriter::new(csv), 1)?;
        if let Some(r) = io.recorder.take() {
            r.finish()?;
        }
    }
    if counters.fallback_activations > 0 {
        rosout(
            node,
            LogLevel::Warn,
            &format!(
                "run finished with {} fallback activation(s), {} periods on fallback",
                counters.fallback_activations, counters.fallback_periods
            ),
        );
    }
    // Give the reliable, latched assessment a moment to reach late subscribers' first
    // handshake before a possible exit (publishing is asynchronous).
    tokio::time::sleep(Duration::from_millis(100)).await;
    Ok(())
}

fn msg_sink_rate(s: &RunSettings) -> f64 {
    match s.spec.excitation {
        seat_physics::Excitation::HalfSine { sink_rate, .. } => sink_rate,
        _ => f64::NAN,
    }
}
