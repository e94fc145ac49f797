//! A flood on the pair's topics, for proving that it cannot take the seat: a plain DDS
//! participant (RustDDS, no ROS node, so it never names itself on `ros_discovery_info`, like an
//! attacker on a lab network without DDS Security) that writes `seat/state` samples and
//! plausible 0 N `seat/yield_force_command` samples as fast as it can, or at `--rate` each, for
//! `--seconds`. The states are well-formed (finite, a seq counting up) so they bind a controller
//! that has no plant yet; the commands echo the newest `seat/state` seq it heard from anyone.
//! Prints one JSON line at the end: what it sent.
//!
//! ```text
//! flooder --seconds 5 --rate 100000
//! ```

use std::time::{Duration, Instant};

use clap::Parser;
use rustdds::no_key::{DataReader, DataWriter};
use rustdds::{CDRDeserializerAdapter, CDRSerializerAdapter, DomainParticipant, QosPolicyBuilder, TopicKind};
use seat_msgs::msg::{SeatState, YieldForceCommand};

#[derive(Parser, Debug)]
#[command(about = "A plain DDS flood of seat/state and seat/yield_force_command (flood tests)")]
struct Cli {
    /// How long to flood [s].
    #[arg(long, default_value_t = 5.0)]
    seconds: f64,
    /// Samples per second on each topic (0: as fast as it can).
    #[arg(long, default_value_t = 0.0)]
    rate: f64,
    /// Write no states (only commands).
    #[arg(long)]
    no_states: bool,
    /// Write no commands (only states).
    #[arg(long)]
    no_commands: bool,
}

type Writer<M> = DataWriter<M, CDRSerializerAdapter<M>>;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Cli::parse();
    let domain = std::env::var("ROS_DOMAIN_ID").ok().and_then(|d| d.parse().ok()).unwrap_or(0);
    let dp = DomainParticipant::new(domain)?;
    // Best effort, keep last 1: what the pair's readers accept, and no repair traffic.
    let qos = QosPolicyBuilder::new()
        .reliability(rustdds::policy::Reliability::BestEffort)
        .history(rustdds::policy::History::KeepLast { depth: 1 })
        .build();
    let topic = |name: &str, ty: &str| dp.create_topic(name.into(), ty.into(), &qos, TopicKind::NoKey);
    let states_t = topic("rt/seat/state", "seat_msgs::msg::dds_::SeatState_")?;
    let cmds_t = topic("rt/seat/yield_force_command", "seat_msgs::msg::dds_::YieldForceCommand_")?;
    let (publisher, subscriber) = (dp.create_publisher(&qos)?, dp.create_subscriber(&qos)?);
    let states: Writer<SeatState> = publisher.create_datawriter_no_key(&states_t, None)?;
    let commands: Writer<YieldForceCommand> = publisher.create_datawriter_no_key(&cmds_t, None)?;
    let mut heard: DataReader<SeatState, CDRDeserializerAdapter<SeatState>> = subscriber.create_datareader_no_key(&states_t, None)?;
    // Let discovery match the pair's readers first.
    std::thread::sleep(Duration::from_millis(500));
    let t0 = Instant::now();
    let (mut sent_states, mut sent_commands, mut newest_seq) = (0u64, 0u64, 0u64);
    let period = (cli.rate > 0.0).then(|| Duration::from_secs_f64(1.0 / cli.rate));
    let mut k = 0u64;
    while t0.elapsed().as_secs_f64() < cli.seconds {
        if k.is_multiple_of(64) {
            while let Ok(Some(s)) = heard.take_next_sample() {
                newest_seq = newest_seq.max(s.value().seq);
            }
        }
        let t = sim_time::stamp_seconds(k as f64 * 1e-4);
        if !cli.no_states {
            let s = SeatState { header: seat_node::header(t), seq: k, seat_position: 0.01, ..Default::default() };
            sent_states += u64::from(states.write(s, None).is_ok());
        }
        if !cli.no_commands {
            let c = YieldForceCommand { header: seat_node::header(t), state_seq: newest_seq, desired_force: 0.0, yield_force: 0.0 };
            sent_commands += u64::from(commands.write(c, None).is_ok());
        }
        k += 1;
        if let Some(p) = period {
            let due = t0 + p * k as u32;
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let line = serde_json::json!({
        "event": "exit", "states_sent": sent_states, "commands_sent": sent_commands, "wall_s": wall,
        "states_per_s": sent_states as f64 / wall, "commands_per_s": sent_commands as f64 / wall,
        "guid_prefix": format!("{:?}", rustdds::RTPSEntity::guid(&dp).prefix),
    });
    println!("{line}");
    Ok(())
}
