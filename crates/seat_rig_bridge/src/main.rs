//! seat_rig_bridge: what a lab writes between its drop tower's DAQ and ROS 2, shown on a recorded
//! drop. It reads the raw channels (CSV `time_s, floor_g, seat_g, stroke_mm`: specific force z up
//! in g, stroke in mm, t = 0 at impact; `seat-testbed drop-record` makes one from the simulation)
//! and the light gate's velocity, and publishes them as a rig would: `seat/sensors/floor_imu`,
//! `seat/sensors/seat_imu` (sensor_msgs/Imu), `seat/sensors/stroke` (sensor_msgs/JointState),
//! `seat/sensors/impact_velocity` (geometry_msgs/TwistStamped, latched) and, per frame after
//! impact, a `seat/state` tick (header and seq; every value NaN: a rig measures none of them).
//! mr_controller_node with `input:=sensors` answers each tick; the commands are recorded, not
//! applied (open loop): the way a lab checks a controller on real data before a live drop. Each
//! answer is set beside the one the default estimator and law give offline on the same frames
//! (`seat_studies::sensed::replay_drop`): with `--lockstep` (each frame once the previous tick
//! is answered) an unchanged controller gives the same commands to the bit.
//!
//!
//! With `--bag DIR` it replays a recorded run instead (the plant's rosbag2 directory, as `ros2
//! bag play` would): its `seat/state`s in order at their recorded pace, or with `--lockstep` each
//! once the previous one is answered, and sets each answer beside the command the bag recorded
//! for the same state (a lockstep recording replayed with `--lockstep` into an unchanged
//! controller gives the same commands to the bit).
//!
//! ```text
//! seat_rig_bridge --drop drop.csv [--impact-velocity 6.71] [--lockstep | --speed 1] --out commands.csv
//! seat_rig_bridge --bag out/semi-active [--lockstep | --speed 0.1] --out answers.csv
//! ```

mod bag;

use std::collections::BTreeMap;
use std::error::Error;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Parser;
use ros2_client::{Node, Publisher, Subscription};
use seat_msgs::geometry_msgs::TwistStamped;
use seat_msgs::msg::{SeatState, YieldForceCommand};
use seat_msgs::sensor_msgs::{Imu, JointState};
use seat_msgs::topics::typed;
use seat_node::sensor_wire::{self, SensorMessage};
use seat_sensors::SensorSample;
use seat_studies::sensed::DropFrame;

/// Why the bridge stopped (every one exits 2).
#[derive(Debug, thiserror::Error)]
enum BridgeError {
    /// A flag or the drop's files (CSV, JSON beside it) are unusable.
    #[error("{0}")]
    Input(String),
    /// ROS 2 set-up: arguments, environment, node, topics, endpoints.
    #[error("{0}")]
    Ros(Box<dyn Error>),
    /// No controller matched, or the first tick went unanswered.
    #[error("{0}")]
    Controller(String),
    /// The answers file could not be created.
    #[error("{}: {source}", path.display())]
    CreateAnswers { path: PathBuf, source: csv::Error },
    /// Writing a row of the answers file failed.
    #[error(transparent)]
    WriteAnswers(#[from] csv::Error),
    /// Flushing the answers file failed.
    #[error(transparent)]
    FlushAnswers(#[from] std::io::Error),
}

/// `?` on ROS 2 set-up errors (ros_node_kit, seat_node, ros2-client), displayed as they are.
fn ros_err<E: Into<Box<dyn Error>>>(e: E) -> BridgeError {
    BridgeError::Ros(e.into())
}

#[derive(Debug, Parser)]
#[command(
    name = "seat_rig_bridge",
    about = "Replays a recorded drop test's DAQ channels on the sensor topics; records the controller's answers"
)]
struct Args {
    /// The drop's raw channels: CSV with columns time_s, floor_g, seat_g, stroke_mm
    #[arg(long, value_name = "CSV", required_unless_present = "bag", conflicts_with = "bag")]
    drop: Option<PathBuf>,
    /// A recorded run to replay instead: the plant's rosbag2 directory (<output_dir>/<suspension>)
    #[arg(long, value_name = "DIR")]
    bag: Option<PathBuf>,
    /// Send each state (with --drop: each frame's samples, then its tick) once the previous one
    /// is answered (re-sent every 5 ms until it is), as the plant's lockstep mode does, instead
    /// of at the recorded pace
    #[arg(long)]
    lockstep: bool,
    /// Light-gate impact velocity, m/s downward [default: impact_velocity_m_s of the JSON beside
    /// the CSV (drop.json for drop.csv)]
    #[arg(long, value_name = "M_S")]
    impact_velocity: Option<f64>,
    /// Replay speed: 1 = the recorded rate, 0.1 = ten times slower, in (0, 1]
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// Where the answers go: CSV time_s, state_seq, yield_force_n, desired_force_n (empty when
    /// unanswered), then with --bag recorded_yield_force_n, with --drop offline_yield_force_n
    /// (the same estimator and law run in-process on the same frames), and difference_n
    #[arg(long, value_name = "CSV")]
    out: PathBuf,
    /// Wait this long for the controller to match, s
    #[arg(long, default_value_t = 10.0)]
    startup_timeout: f64,
}

#[tokio::main(flavor = "current_thread")]
async fn main() -> ExitCode {
    match run().await {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("seat_rig_bridge: error: {e}");
            ExitCode::from(2)
        }
    }
}

fn read_drop(path: &std::path::Path) -> Result<Vec<DropFrame>, String> {
    let mut r = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut frames: Vec<DropFrame> = Vec::new();
    for (i, row) in r.deserialize::<DropFrame>().enumerate() {
        let f = row.map_err(|e| format!("{}: row {}: {e}", path.display(), i + 2))?;
        for (name, v) in [("time_s", f.time_s), ("floor_g", f.floor_g), ("seat_g", f.seat_g), ("stroke_mm", f.stroke_mm)] {
            if !v.is_finite() {
                return Err(format!("{}: row {}: `{name}` = {v}, must be finite", path.display(), i + 2));
            }
        }
        if frames.last().is_some_and(|p| f.time_s <= p.time_s) {
            return Err(format!("{}: row {}: time_s = {} does not increase", path.display(), i + 2, f.time_s));
        }
        frames.push(f);
    }
    if !frames.iter().any(|f| f.time_s >= 0.0) {
        return Err(format!("{}: no frame at or after impact (time_s >= 0)", path.display()));
    }
    Ok(frames)
}

fn impact_velocity(args: &Args, drop: &Path) -> Result<f64, String> {
    let v = match args.impact_velocity {
        Some(v) => v,
        None => {
            let meta = drop.with_extension("json");
            let text = std::fs::read_to_string(&meta)
                .map_err(|e| format!("--impact-velocity not given and {} unreadable: {e}", meta.display()))?;
            let j: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", meta.display()))?;
            j["impact_velocity_m_s"].as_f64().ok_or_else(|| format!("{}: no number `impact_velocity_m_s`", meta.display()))?
        }
    };
    seat_config::limits::SINK_RATE.check("--impact-velocity", v).map_err(|e| e.to_string())
}

/// The bridge's endpoints: the sensor channels and state ticks it publishes, the commands it
/// records (dropped in this order when closed).
struct Endpoints {
    floor: Publisher<Imu>,
    seat: Publisher<Imu>,
    stroke: Publisher<JointState>,
    gate: Publisher<TwistStamped>,
    ticks: Publisher<SeatState>,
    commands: Subscription<YieldForceCommand>,
}

impl Endpoints {
    fn create(node: &mut Node, id: &ros_node_kit::NodeIdentity) -> Result<Self, Box<dyn Error>> {
        let (floor_t, _) = seat_node::create_topic(node, id, &typed::FLOOR_IMU)?;
        let (seat_t, _) = seat_node::create_topic(node, id, &typed::SEAT_IMU)?;
        let (stroke_t, _) = seat_node::create_topic(node, id, &typed::STROKE)?;
        let (gate_t, _) = seat_node::create_topic(node, id, &typed::IMPACT_VELOCITY)?;
        let (state_t, _) = seat_node::create_topic(node, id, &typed::SEAT_STATE)?;
        let (cmd_t, _) = seat_node::create_topic(node, id, &typed::YIELD_FORCE_COMMAND)?;
        Ok(Endpoints {
            floor: node.create_publisher::<Imu>(&floor_t, None)?,
            seat: node.create_publisher::<Imu>(&seat_t, None)?,
            stroke: node.create_publisher::<JointState>(&stroke_t, None)?,
            gate: node.create_publisher::<TwistStamped>(&gate_t, None)?,
            ticks: node.create_publisher::<SeatState>(&state_t, None)?,
            commands: node.create_subscription::<YieldForceCommand>(&cmd_t, None)?,
        })
    }

    /// Waits (up to `timeout` s) until a controller reads the ticks and writes commands, and,
    /// with `sensors` (a drop replay feeds a controller with `input:=sensors`), reads the stroke
    /// and the light gate too; then half a second more for the rest of discovery.
    async fn wait_for_controller(&self, node: &Node, timeout: f64, sensors: bool) -> Result<(), BridgeError> {
        let matched = async {
            self.ticks.wait_for_subscription(node).await;
            if sensors {
                self.stroke.wait_for_subscription(node).await;
                self.gate.wait_for_subscription(node).await;
            }
            self.commands.wait_for_publisher(node).await;
        };
        if tokio::time::timeout(Duration::from_secs_f64(timeout), matched).await.is_err() {
            let hint = if sensors { " with input:=sensors" } else { "" };
            return Err(BridgeError::Controller(format!(
                "no controller matched within {timeout} s (is mr_controller_node running{hint}?)"
            )));
        }
        tokio::time::sleep(Duration::from_millis(500)).await;
        Ok(())
    }

    /// Waits up to `wait` for the answer to state `seq`, keeping every answer that comes.
    async fn answer_to(&self, seq: u64, wait: Duration, answers: &mut BTreeMap<u64, YieldForceCommand>) -> bool {
        let deadline = tokio::time::Instant::now() + wait;
        while !answers.contains_key(&seq) {
            match tokio::time::timeout_at(deadline, self.commands.async_take()).await {
                Ok(Ok((c, _))) => {
                    answers.insert(c.state_seq, c);
                }
                Ok(Err(_)) => {}
                Err(_) => return false,
            }
        }
        true
    }

    /// One DAQ sample on its sensor topic. The noise each channel's covariance states is
    /// unknown for a recorded file, so none (0).
    fn publish(&self, s: SensorSample) {
        match sensor_wire::to_message(&s, 0.0) {
            SensorMessage::Floor(m) => drop(self.floor.publish(m)),
            SensorMessage::Seat(m) => drop(self.seat.publish(m)),
            SensorMessage::Stroke(m) => drop(self.stroke.publish(m)),
        }
    }

    /// Every command received so far, keyed by the state it answers.
    fn take(&self, answers: &mut BTreeMap<u64, YieldForceCommand>) {
        while let Ok(Some((c, _))) = self.commands.take() {
            answers.insert(c.state_seq, c);
        }
    }
}

/// A frame's `seat/state` tick: header and seq, every value NaN (a rig measures none of them).
fn tick(f: &DropFrame, seq: u64) -> SeatState {
    let nan = f64::NAN;
    SeatState {
        header: seat_node::header(f.time_s),
        seq,
        floor_position: nan,
        floor_velocity: nan,
        floor_acceleration: nan,
        seat_position: nan,
        seat_velocity: nan,
        seat_acceleration: nan,
    }
}

/// What the replay sent and heard: each tick's (seq, frame time) and the answers by seq.
struct Replay {
    seq_times: Vec<(u64, f64)>,
    answers: BTreeMap<u64, YieldForceCommand>,
    /// When the paced replay started (after the handshake).
    start: Instant,
}

/// The start-up handshake, as the plant's real-time mode does it: the pre-trigger record and
/// the first frame after impact, then its tick re-sent every 5 ms until it is answered (a
/// re-sent tick gets the same answer; one that came before the light gate had arrived is
/// refused, so the gate's reliable delivery is awaited here rather than guessed).
async fn handshake(
    ep: &Endpoints,
    frames: &[DropFrame],
    first_after: usize,
    timeout: f64,
    answers: &mut BTreeMap<u64, YieldForceCommand>,
) -> Result<(), BridgeError> {
    for f in &frames[..=first_after] {
        for s in f.samples() {
            ep.publish(s);
        }
    }
    let handshake = Instant::now();
    loop {
        let _ = ep.ticks.publish(tick(&frames[first_after], 0));
        tokio::time::sleep(Duration::from_millis(5)).await;
        ep.take(answers);
        if answers.contains_key(&0) {
            return Ok(());
        }
        if handshake.elapsed().as_secs_f64() > timeout {
            return Err(BridgeError::Controller(format!(
                "the first tick got no answer within {timeout} s (see the controller's log for why)"
            )));
        }
    }
}

/// The light gate (reliable, latched: delivered once the reader has the writer), the handshake,
/// then every later frame paced from impact at `speed`, and the stragglers' answers.
async fn replay(ep: &Endpoints, frames: &[DropFrame], v0: f64, args: &Args) -> Result<Replay, BridgeError> {
    let _ = ep.gate.publish(sensor_wire::impact_velocity_message(v0));
    let mut answers = BTreeMap::new();
    let first_after = frames.iter().position(|f| f.time_s >= 0.0).expect("checked");
    handshake(ep, frames, first_after, args.startup_timeout, &mut answers).await?;
    let start = Instant::now();
    let mut seq_times = vec![(0u64, frames[first_after].time_s)];
    for (i, f) in frames.iter().enumerate().skip(first_after + 1) {
        // Paced from impact: the frame at t goes out t / speed after the first one.
        let due = start + Duration::from_secs_f64((f.time_s - frames[first_after].time_s).max(0.0) / args.speed);
        if let Some(wait) = due.checked_duration_since(Instant::now()).filter(|_| !args.lockstep) {
            std::thread::sleep(wait);
        }
        for s in f.samples() {
            ep.publish(s);
        }
        let seq = (i - first_after) as u64;
        seq_times.push((seq, f.time_s));
        if args.lockstep {
            let give_up = Instant::now() + Duration::from_secs(1);
            loop {
                let _ = ep.ticks.publish(tick(f, seq));
                if ep.answer_to(seq, Duration::from_millis(5), &mut answers).await || Instant::now() > give_up {
                    break;
                }
            }
        } else {
            let _ = ep.ticks.publish(tick(f, seq));
            ep.take(&mut answers);
        }
    }
    // Stragglers: answers still on their way.
    let end = Instant::now() + Duration::from_millis(500);
    while Instant::now() < end {
        ep.take(&mut answers);
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    Ok(Replay { seq_times, answers, start })
}

/// `--bag`: state 0 re-sent every 5 ms until answered (the controller restarts its lag at seq
/// 0), then every later state, paced by its recorded log time at `speed` or, with `--lockstep`,
/// sent once the previous one is answered (re-sent every 5 ms, given up after 1 s), then the
/// stragglers' answers. Returns the answers and when the replay proper started.
async fn replay_bag(ep: &Endpoints, r: &bag::Recorded, args: &Args) -> Result<(BTreeMap<u64, YieldForceCommand>, Instant), BridgeError> {
    let mut answers = BTreeMap::new();
    let handshake = Instant::now();
    let (log0, first) = &r.states[0];
    loop {
        let _ = ep.ticks.publish(first.clone());
        if ep.answer_to(0, Duration::from_millis(5), &mut answers).await {
            break;
        }
        if handshake.elapsed().as_secs_f64() > args.startup_timeout {
            return Err(BridgeError::Controller(format!(
                "state 0 got no answer within {} s (see the controller's log for why)",
                args.startup_timeout
            )));
        }
    }
    let start = Instant::now();
    for (log_ns, s) in r.states.iter().skip(1) {
        if args.lockstep {
            let give_up = Instant::now() + Duration::from_secs(1);
            loop {
                let _ = ep.ticks.publish(s.clone());
                if ep.answer_to(s.seq, Duration::from_millis(5), &mut answers).await || Instant::now() > give_up {
                    break;
                }
            }
        } else {
            let due = start + Duration::from_secs_f64(log_ns.saturating_sub(*log0) as f64 * 1e-9 / args.speed);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
            let _ = ep.ticks.publish(s.clone());
            ep.take(&mut answers);
        }
    }
    let end = Instant::now() + Duration::from_millis(500);
    while Instant::now() < end {
        ep.take(&mut answers);
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    Ok((answers, start))
}

/// The answers CSV of a bag replay: one row per recorded state.
fn write_bag_answers(path: &Path, rows: &[bag::AnswerRow]) -> Result<(), BridgeError> {
    let mut w = csv::Writer::from_path(path).map_err(|source| BridgeError::CreateAnswers { path: path.to_path_buf(), source })?;
    for row in rows {
        w.serialize(row)?;
    }
    w.flush()?;
    Ok(())
}

/// The answers CSV: one row per tick (time_s, state_seq, yield_force_n, desired_force_n, the
/// forces empty when unanswered, then the offline answer and the difference); returns how many
/// were answered and how they compare with the offline ones.
fn write_answers(path: &Path, r: &Replay, offline: &[f64]) -> Result<(usize, bag::Comparison), BridgeError> {
    let mut w = csv::Writer::from_path(path).map_err(|source| BridgeError::CreateAnswers { path: path.to_path_buf(), source })?;
    w.write_record(["time_s", "state_seq", "yield_force_n", "desired_force_n", "offline_yield_force_n", "difference_n"])?;
    let mut cmp = bag::Comparison { states: r.seq_times.len(), ..Default::default() };
    let cell = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for (seq, t) in &r.seq_times {
        let now = r.answers.get(seq);
        let then = offline.get(*seq as usize).copied();
        let difference = now.zip(then).map(|(a, b)| a.yield_force - b);
        if let (Some(a), Some(b), Some(d)) = (now, then, difference) {
            cmp.identical += (a.yield_force.to_bits() == b.to_bits()) as usize;
            cmp.max_abs_difference_n = cmp.max_abs_difference_n.max(d.abs());
        }
        cmp.answered += now.is_some() as usize;
        let (y, d) = (now.map(|c| c.yield_force), now.map(|c| c.desired_force));
        w.write_record([t.to_string(), seq.to_string(), cell(y), cell(d), cell(then), cell(difference)])?;
    }
    w.flush()?;
    Ok((cmp.answered, cmp))
}

/// The yield force the controller's defaults (estimator and the paper's law) give each tick of
/// `frames` offline, in tick order. The frames' times as the controller reads them: rounded to
/// the nanosecond of their stamps (a law at its switching point tells 0.2190000000000002 s from
/// 0.219 s).
fn offline_answers(frames: &[DropFrame], v0: f64) -> Result<Vec<f64>, BridgeError> {
    let cfg = seat_config::Config::default();
    let frames = frames.iter().map(|f| DropFrame { time_s: sim_time::stamp_seconds(f.time_s), ..*f }).collect();
    let record = seat_studies::sensed::DropRecord { frames, impact_velocity: v0 };
    let out = seat_studies::sensed::replay_drop(&cfg.model, &record, &cfg.sensors)
        .map_err(|e| BridgeError::Input(format!("offline replay: {e}")))?;
    Ok(out.into_iter().map(|(_, _, f)| f).collect())
}

async fn run() -> Result<(), BridgeError> {
    let (ros, rest) = ros_node_kit::RosArgs::from_env().map_err(ros_err)?;
    let args = Args::parse_from(rest);
    if !(args.speed > 0.0 && args.speed <= 1.0) {
        return Err(BridgeError::Input(format!("--speed = {}: allowed (0, 1]", args.speed)));
    }
    ros_node_kit::init_logging(&ros).map_err(ros_err)?;
    // Everything the run needs is read before DDS starts: a bad file costs no participant.
    let input = match (&args.drop, &args.bag) {
        (_, Some(dir)) => Input::Bag(bag::read(dir).map_err(BridgeError::Input)?),
        (Some(drop), None) => {
            let frames = read_drop(drop).map_err(BridgeError::Input)?;
            let v0 = impact_velocity(&args, drop).map_err(BridgeError::Input)?;
            Input::Drop(frames, v0)
        }
        (None, None) => unreachable!("clap requires --drop or --bag"),
    };
    let dds = ros_node_kit::DdsEnv::from_env().map_err(ros_err)?;
    let id = ros_node_kit::NodeIdentity::new("seat_rig_bridge", "/", &ros).map_err(ros_err)?;
    let context = ros_node_kit::make_context(&dds, &ros).map_err(ros_err)?;
    let mut node = context.new_node(id.node_name().map_err(ros_err)?, ros_node_kit::node_options(&ros, &[])).map_err(ros_err)?;
    let spinner = ros_node_kit::spawn_spinner(node.spinner().map_err(ros_err)?);
    let ep = Endpoints::create(&mut node, &id).map_err(BridgeError::Ros)?;
    let summary = match input {
        Input::Drop(frames, v0) => {
            ep.wait_for_controller(&node, args.startup_timeout, true).await?;
            let r = replay(&ep, &frames, v0, &args).await?;
            let wall = r.start.elapsed().as_secs_f64();
            let (answered, cmp) = write_answers(&args.out, &r, &offline_answers(&frames, v0)?)?;
            serde_json::json!({"event": "summary", "frames": frames.len(), "ticks": r.seq_times.len(), "commands": answered, "impact_velocity_m_s": v0,
                "lockstep": args.lockstep, "offline": cmp, "wall_s": wall, "out": args.out})
        }
        Input::Bag(recorded) => {
            ep.wait_for_controller(&node, args.startup_timeout, false).await?;
            let (answers, start) = replay_bag(&ep, &recorded, &args).await?;
            let wall = start.elapsed().as_secs_f64();
            let (rows, cmp) = bag::compare(&recorded, &answers);
            write_bag_answers(&args.out, &rows)?;
            serde_json::json!({"event": "summary", "bag": recorded.mcap, "lockstep": args.lockstep, "recorded_commands": recorded.commands.len(),
                "comparison": cmp, "wall_s": wall, "out": args.out})
        }
    };
    println!("{summary}");
    ros_node_kit::close_node(ep, node, Some(spinner), context).await;
    Ok(())
}

/// What the bridge replays: a drop's DAQ frames and its light-gate velocity, or a recorded run.
enum Input {
    Drop(Vec<DropFrame>, f64),
    Bag(bag::Recorded),
}
