//! Example node using all of ros_node_kit: `--ros-args`, environment, names, parameters,
//! logging, rosout and clean shutdown. Publishes std_msgs/String on `chatter` at `rate` Hz
//! (default 10), or with `--listen` subscribes to it instead (node name `listener`).
//!
//! stdout gets JSON lines only: one at start (resolved names, environment, parameters), one
//! at the first received sample in listener mode, one at exit (count). Logs go to stderr.
//!
//! ```text
//! talker --ros-args -r __ns:=/rig2 -r chatter:=/x/y -p rate:=5.0 --params-file p.yaml
//! ```

use std::error::Error;
use std::io::Write;
use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use ros2_client::{MessageTypeName, ParameterValue, DEFAULT_PUBLISHER_QOS, DEFAULT_SUBSCRIPTION_QOS};
use ros_node_kit::params::{get, get_f64, to_json};
use ros_node_kit::{
    close_node, init_logging, make_context, node_options, resolve_parameters, rosout, to_ros2_name, DdsEnv, LogLevel, NodeIdentity,
    ParamError, RosArgs, ShutdownSignal, Signal,
};
use serde::{Deserialize, Serialize};

/// std_msgs/msg/String: DDS type `std_msgs::msg::dds_::String_`, one CDR string field.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct StringMsg {
    data: String,
}
impl ros2_client::Message for StringMsg {}

#[derive(Parser, Debug)]
#[command(about = "ros_node_kit example: talker (or listener with --listen) on `chatter`")]
struct Cli {
    /// Subscribe to `chatter` instead of publishing (default node name becomes `listener`).
    #[arg(long)]
    listen: bool,
}

fn emit(v: serde_json::Value) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{v}");
    let _ = out.flush();
}

#[tokio::main(flavor = "current_thread")]
async fn main() -> ExitCode {
    match run().await {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("talker: error: {e}");
            ExitCode::from(2)
        }
    }
}

async fn run() -> Result<(), Box<dyn Error>> {
    // First, so a SIGTERM during start-up still ends in a clean exit.
    let mut stop = ShutdownSignal::install()?;
    let (ros, rest) = RosArgs::from_env()?;
    let cli = Cli::parse_from(rest);
    init_logging(&ros)?;
    let dds = DdsEnv::from_env()?;

    let id = NodeIdentity::new(if cli.listen { "listener" } else { "talker" }, "/", &ros)?;
    let params =
        resolve_parameters(&ros, &id, &[("rate", ParameterValue::Double(10.0)), ("message", ParameterValue::String("hello".into()))])?;
    let rate = get_f64(&params, "rate")?;
    if !(rate.is_finite() && rate > 0.0 && rate <= 1000.0) {
        return Err(Box::new(ParamError::Type { name: "rate".into(), expected: "a rate in (0, 1000] Hz", got: rate.to_string() }));
    }
    let text = match get(&params, "message") {
        Some(ParameterValue::String(s)) => s.clone(),
        Some(other) => ros_node_kit::as_string("message", other)?,
        None => "hello".into(),
    };
    let topic_name = id.resolve_topic("chatter")?;

    let context = make_context(&dds, &ros)?;
    let mut node = context.new_node(id.node_name()?, node_options(&ros, &params))?;
    let spinner = tokio::spawn(node.spinner()?.spin());
    // std_msgs/msg/String's REP-2011 hash (Jazzy's; msgs/tests/type_hash.rs computes the same),
    // announced in the endpoints' USER_DATA as rmw does.
    let string_type = MessageTypeName::new("std_msgs", "String")
        .with_type_hash("RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18");
    let topic = node.create_topic(&to_ros2_name(&topic_name)?, string_type, &DEFAULT_PUBLISHER_QOS)?;

    let params_json: serde_json::Map<String, serde_json::Value> = params.iter().map(|(n, v)| (n.clone(), to_json(v))).collect();
    emit(serde_json::json!({
        "event": "start",
        "mode": if cli.listen { "listener" } else { "talker" },
        "node": id.name,
        "namespace": id.namespace,
        "fqn": id.fully_qualified_name(),
        "topic": topic_name,
        "domain_id": dds.domain_id,
        "localhost_only": dds.localhost_only,
        "params": params_json,
    }));
    rosout(&node, LogLevel::Info, &format!("{} up on {topic_name}", id.fully_qualified_name()));

    let signal;
    let mut count: u64 = 0;
    if cli.listen {
        let sub = node.create_subscription::<StringMsg>(&topic, Some(DEFAULT_SUBSCRIPTION_QOS))?;
        signal = loop {
            tokio::select! {
                s = stop.recv() => break s,
                r = sub.async_take() => match r {
                    Ok((msg, _)) => {
                        count += 1;
                        if count == 1 {
                            emit(serde_json::json!({"event": "first_sample", "data": msg.data}));
                        }
                    }
                    Err(e) => tracing::warn!("receive error: {e:?}"),
                },
            }
        };
        finish(signal, count);
        close_node(sub, node, Some(spinner), context).await;
    } else {
        let publisher = node.create_publisher::<StringMsg>(&topic, None)?;
        let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / rate));
        signal = loop {
            tokio::select! {
                s = stop.recv() => break s,
                _ = tick.tick() => {
                    count += 1;
                    if let Err(e) = publisher.publish(StringMsg { data: format!("{text} {count}") }) {
                        rosout(&node, LogLevel::Warn, &format!("publish failed: {e:?}"));
                    }
                }
            }
        };
        finish(signal, count);
        close_node(publisher, node, Some(spinner), context).await;
    }
    Ok(())
}

fn finish(signal: Signal, count: u64) {
    let name = match signal {
        Signal::Interrupt => "SIGINT",
        Signal::Terminate => "SIGTERM",
    };
    emit(serde_json::json!({"event": "exit", "signal": name, "count": count}));
}
