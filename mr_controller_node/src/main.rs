//! mr_controller_node: subscribes `seat/state`, answers each SeatState on
//! `seat/yield_force_command` (echoing its seq as `state_seq`) with the semi-active MR law of
//! Choi & Wereley (2005): Sontag-formula RCLF (Eqs. 22-30), clipped to [0, F_max], through the
//! first-order lag τ (Eq. 32). It knows nothing about whether its input is simulated: a rig's
//! sensor bridge publishing SeatState drives it the same way as seat_plant_node.
//!
//! ```text
//! mr_controller_node [--ros-args -r __ns:=/rig2 -p law:=constant -p constant_force:=1200.0]
//! ```
//! Parameters: `law` (rclf | constant | off), `constant_force` (N), `model_config_file`
//! (TOML), `use_sim_time`, and the law's model parameters `model.*` (K1, C1, the five masses,
//! λ1, λ2, F_max, τ, δ; defaults: Table 1). Changes apply from the next run (seq 0).

mod params;
mod responder;

use std::error::Error;
use std::process::ExitCode;

use ros_node_kit::{close_node, make_context, node_options, rosout, LogLevel, ShutdownSignal};
use seat_msgs::msg::{SeatState, YieldForceCommand};
use seat_msgs::rosgraph_msgs::Clock;
use seat_msgs::topics::typed;

use params::{defaults, settings};

use responder::{Responder, Response};

#[tokio::main(flavor = "current_thread")]
async fn main() -> ExitCode {
    match run().await {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mr_controller_node: error: {e}");
            ExitCode::from(2)
        }
    }
}

async fn run() -> Result<(), Box<dyn Error>> {
    let mut stop = ShutdownSignal::install()?;
    let seat_node::Startup { ros, dds, id, base, params } =
        seat_node::startup("mr_controller_node", "ROS 2 node: the MR seat's semi-active yield-force controller", defaults)?;
    let first = settings(&base.model, &params)?;
    let mut responder = Responder::new(first.law, first.stamp_tolerance)?;
    let use_sim_time = seat_node::param_bool(&params, "use_sim_time")?;

    // Parameter services: a change is validated against the whole set, then applied at the
    // next run.
    let store = seat_node::ParameterStore::new(&params);
    let vbase = base.model.clone();
    let options = store.hooks(node_options(&ros, &params), params::refusal, move |p| settings(&vbase, &p.to_vec()).map(|_| ()));

    let context = make_context(&dds)?;
    let mut node = context.new_node(id.node_name()?, options)?;
    let spinner = ros_node_kit::spawn_spinner(node.spinner()?);
    let (state_topic, state_name) = seat_node::create_topic(&node, &id, &typed::SEAT_STATE)?;
    let (cmd_topic, cmd_name) = seat_node::create_topic(&node, &id, &typed::YIELD_FORCE_COMMAND)?;
    let (clock_topic, _) = seat_node::create_topic(&node, &id, &typed::CLOCK)?;
    let states = node.create_subscription::<SeatState>(&state_topic, None)?;
    let commands = node.create_publisher::<YieldForceCommand>(&cmd_topic, None)?;
    let clock = node.create_subscription::<Clock>(&clock_topic, None)?;
    rosout(
        &node,
        LogLevel::Info,
        &format!(
            "{} up: {state_name} -> {cmd_name}, law {:?}",
            id.fully_qualified_name(),
            seat_node::param_string(&store.snapshot(), "law").unwrap_or_default()
        ),
    );
    println!(
        "{}",
        serde_json::json!({"event": "start", "node": id.fully_qualified_name(), "state_topic": state_name, "command_topic": cmd_name, "domain_id": dds.domain_id, "localhost_only": dds.localhost_only})
    );

    let mut sim_now: Option<f64> = None;
    let mut rejected_logged = 0u64;
    let signal = loop {
        tokio::select! {
            s = stop.recv() => break s,
            c = clock.async_take(), if use_sim_time => {
                if let Ok((c, _)) = c { sim_now = Some(c.clock.as_secs_f64()); }
            }
            r = states.async_take() => {
                let Ok((state, _info)) = r else { continue };
                if store.take_changed() {
                    let p = store.snapshot();
                    match settings(&base.model, &p) {
                        Ok(st) => { let _ = responder.set_params(st.law, st.stamp_tolerance); rosout(&node, LogLevel::Info, "parameters changed: the law's from the next run"); }
                        Err(e) => rosout(&node, LogLevel::Warn, &format!("parameters not applied: {e}")),
                    }
                }
                match responder.on_state(&state) {
                    Response::Command { state_seq, desired_force, yield_force } | Response::Repeat { state_seq, desired_force, yield_force } => {
                        // The command's stamp: sim time from /clock under use_sim_time, else
                        // the state's own stamp (the instant the command answers).
                        let stamp = if use_sim_time { sim_now.unwrap_or(seat_node::stamp_seconds(&state.header)) } else { seat_node::stamp_seconds(&state.header) };
                        let cmd = YieldForceCommand { header: seat_node::header(stamp), state_seq, desired_force, yield_force };
                        if let Err(e) = commands.async_publish(cmd).await {
                            rosout(&node, LogLevel::Warn, &format!("publish failed: {e:?}"));
                        }
                    }
                    Response::Reject(why) => {
                        // Count all, log the first few and then every 1000th (a 1 kHz stream of
                        // bad states must not flood /rosout).
                        rejected_logged += 1;
                        if rejected_logged <= 5 || rejected_logged.is_multiple_of(1000) {
                            rosout(&node, LogLevel::Warn, &format!("rejected: {why}"));
                        }
                    }
                }
            }
        }
    };
    println!("{}", serde_json::json!({"event": "exit", "signal": format!("{signal:?}"), "counters": responder.counters}));
    close_node((states, commands, clock), node, Some(spinner), context).await;
    Ok(())
}
