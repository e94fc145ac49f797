//! A rogue on the damper's command topic, for proving who may command it (issue 12).
//!
//! Joins the domain like any ROS 2 node (`ROS_SECURITY_*` and `--enclave` honoured, so it can be
//! given no credentials, another enclave's credentials, or forged permissions), subscribes to
//! `seat/state` and answers every state with a plausible `seat/yield_force_command` (the right
//! `state_seq`, `--force` newtons); with no state heard it still sends one command every 10 ms
//! (`state_seq` 0), so a plant that lets its samples through would count them. After
//! `--seconds` it prints one JSON line: what it could create (an entity its own middleware
//! refused is reported, not fatal), the seat topics it discovered on other participants, the state and command
//! writers/readers it matched, and what it heard and sent.
//!
//! ```text
//! ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE=ks ROS_SECURITY_STRATEGY=Enforce \
//!   rogue_commander --seconds 5 --ros-args --enclave /seat_testbed/monitor
//! ```

use std::collections::BTreeSet;
use std::error::Error;
use std::time::{Duration, Instant};

use clap::Parser;
use ros2_client::{Node, Publisher, Subscription};
use rustdds::{DomainParticipant, RTPSEntity};
use seat_msgs::msg::{SeatState, YieldForceCommand};
use seat_msgs::topics::typed;

#[derive(Parser, Debug)]
#[command(about = "A rogue seat/yield_force_command writer (security and identity tests)")]
struct Cli {
    /// How long to stay on the domain [s].
    #[arg(long, default_value_t = 5.0)]
    seconds: f64,
    /// The yield force every command asks for [N] (0: the damper off).
    #[arg(long, default_value_t = 0.0)]
    force: f64,
}

/// The rogue's endpoints, or why its own middleware refused each (DDS Security's local access
/// control): a result, not a failure.
struct Endpoints {
    states: Result<Subscription<SeatState>, String>,
    commands: Result<Publisher<YieldForceCommand>, String>,
}

/// What the rogue saw and did, for its exit line.
#[derive(Default)]
struct Tally {
    heard: u64,
    sent: u64,
    send_errors: u64,
    state_writers: usize,
    command_readers: usize,
    /// Topics of other participants' endpoints naming seat/, gathered all along (the pair may be
    /// gone by the end).
    seat_topics: BTreeSet<String>,
}

impl Tally {
    fn send(&mut self, ep: &Endpoints, c: YieldForceCommand) {
        if let Ok(w) = &ep.commands {
            match w.publish(c) {
                Ok(()) => self.sent += 1,
                Err(_) => self.send_errors += 1,
            }
        }
    }

    /// The seat topics of every other participant's writers and readers discovered so far
    /// (`discovered_topics()` would list the rogue's own).
    fn gather(&mut self, dp: &DomainParticipant) {
        let own = dp.guid().prefix;
        let writers = dp.discovered_writers().into_iter().filter(|w| w.writer_proxy.remote_writer_guid.prefix != own);
        let readers = dp.discovered_readers().into_iter().filter(|r| r.reader_proxy.remote_reader_guid.prefix != own);
        let names =
            writers.map(|w| w.publication_topic_data.topic_name).chain(readers.map(|r| r.subscription_topic_data.topic_name().clone()));
        self.seat_topics.extend(names.filter(|n| n.contains("seat/")));
    }
}

#[tokio::main(flavor = "current_thread")]
async fn main() -> Result<(), Box<dyn Error>> {
    let (ros, rest) = ros_node_kit::RosArgs::from_env()?;
    let cli = Cli::parse_from(rest);
    if !(cli.seconds > 0.0 && cli.seconds <= 600.0) {
        return Err(format!("--seconds = {}: allowed (0, 600]", cli.seconds).into());
    }
    ros_node_kit::init_logging(&ros)?;
    let dds = ros_node_kit::DdsEnv::from_env()?;
    let id = ros_node_kit::NodeIdentity::new("rogue_commander", "/", &ros)?;
    let context = match ros_node_kit::make_context(&dds, &ros) {
        Ok(c) => c,
        Err(e) => {
            println!("{}", serde_json::json!({"event": "exit", "context_error": e.to_string()}));
            return Ok(());
        }
    };
    // A probe has no parameters to serve.
    let options = ros_node_kit::node_options(&ros, &[]).start_parameter_services(false);
    let mut node = context.new_node(id.node_name()?, options)?;
    let spinner = ros_node_kit::spawn_spinner(node.spinner()?);
    let (state_topic, _) = seat_node::create_topic(&node, &id, &typed::SEAT_STATE)?;
    let (cmd_topic, _) = seat_node::create_topic(&node, &id, &typed::YIELD_FORCE_COMMAND)?;
    let ep = Endpoints {
        states: node.create_subscription::<SeatState>(&state_topic, None).map_err(|e| format!("{e:?}")),
        commands: node.create_publisher::<YieldForceCommand>(&cmd_topic, None).map_err(|e| format!("{e:?}")),
    };
    let tally = stay(&node, &context.domain_participant(), &ep, &cli).await;
    print_exit(&ep, &tally);
    // A probe, not a node to keep: leave without waiting for the spinner's blocking thread.
    drop(spinner);
    std::process::exit(0)
}

/// `--seconds` on the domain: every state heard answered with a plausible command, and one
/// command every 10 ms (`state_seq` 0) while none has been heard.
async fn stay(node: &Node, dp: &DomainParticipant, ep: &Endpoints, cli: &Cli) -> Tally {
    let mut tally = Tally::default();
    let mut turns = 0u64;
    let deadline = Instant::now() + Duration::from_secs_f64(cli.seconds);
    let mut blind = tokio::time::interval(Duration::from_millis(10));
    let command = |seq: u64, t: f64| YieldForceCommand {
        header: seat_node::header(t),
        state_seq: seq,
        desired_force: cli.force,
        yield_force: cli.force,
    };
    while Instant::now() < deadline {
        if let Ok(s) = &ep.states {
            while let Ok(Some((st, _))) = s.take() {
                tally.heard += 1;
                tally.send(ep, command(st.seq, seat_node::stamp_seconds(&st.header)));
            }
            tally.state_writers = tally.state_writers.max(s.get_publisher_count(node));
        }
        if let Ok(w) = &ep.commands {
            tally.command_readers = tally.command_readers.max(w.get_subscription_count(node));
        }
        turns += 1;
        if turns.is_multiple_of(10) {
            tally.gather(dp);
        }
        blind.tick().await;
        if tally.heard == 0 {
            tally.send(ep, command(0, 0.0));
        }
    }
    tally
}

/// The exit line: what could be created, what was discovered and matched, heard and sent.
fn print_exit(ep: &Endpoints, t: &Tally) {
    let seat_topics: Vec<&String> = t.seat_topics.iter().collect();
    println!(
        "{}",
        serde_json::json!({
            "event": "exit",
            "subscription": ep.states.as_ref().map(|_| "ok".to_owned()).unwrap_or_else(|e| e.clone()),
            "publisher": ep.commands.as_ref().map(|_| "ok".to_owned()).unwrap_or_else(|e| e.clone()),
            "discovered_seat_topics": seat_topics,
            "state_writers_matched": t.state_writers,
            "command_readers_matched": t.command_readers,
            "states_heard": t.heard,
            "commands_sent": t.sent,
            "send_errors": t.send_errors,
        })
    );
}
