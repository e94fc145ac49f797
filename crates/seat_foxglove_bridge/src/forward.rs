//! One topic from DDS to the Foxglove server: its channel (the topic's resolved name, its type's
//! `ros2msg` schema from seat_msgs, message encoding `cdr`), and the forwarder that takes every
//! sample, decimates ([`Forwarder::run`]) and logs the chosen ones with log time = their stamp.
//!
//! The bytes forwarded are the sample re-encoded with seat_msgs' CDR (ros2-client hands out
//! deserialised messages only); that encoding is the wire's byte for byte (seat_msgs' golden
//! tests against Cyclone DDS), so a Foxglove client decodes what the pair sent.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{ChannelId, Context, PartialMetadata, RawChannel, Schema};
use ros2_client::Subscription;
use seat_msgs::RosMsg;

/// A message's time for Foxglove: its header stamp (sim time on the seat topics, as in the
/// plant's bag; the wall clock on /diagnostics), ns.
pub trait Stamped: RosMsg + serde::Serialize {
    fn stamp(&self) -> &seat_msgs::Time;

    fn log_time_ns(&self) -> u64 {
        u64::try_from(self.stamp().to_nanos()).unwrap_or(0)
    }
}

macro_rules! stamped_by_header {
    ($($t:ty),* $(,)?) => { $( impl Stamped for $t { fn stamp(&self) -> &seat_msgs::Time { &self.header.stamp } } )* };
}

stamped_by_header!(
    seat_msgs::msg::SeatState,
    seat_msgs::msg::BodyAccelerations,
    seat_msgs::msg::YieldForceCommand,
    seat_msgs::msg::InjuryAssessment,
    seat_msgs::sensor_msgs::Imu,
    seat_msgs::sensor_msgs::JointState,
    seat_msgs::geometry_msgs::TwistStamped,
    seat_msgs::diagnostic_msgs::DiagnosticArray,
);

impl Stamped for seat_msgs::rosgraph_msgs::Clock {
    fn stamp(&self) -> &seat_msgs::Time {
        &self.clock
    }
}

/// What a topic's forwarder counted.
#[derive(Debug, Default)]
pub struct Counts {
    pub received: AtomicU64,
    pub forwarded: AtomicU64,
    pub undecodable: AtomicU64,
}

impl Counts {
    pub fn json(&self) -> serde_json::Value {
        let get = |a: &AtomicU64| a.load(Ordering::Relaxed);
        serde_json::json!({"received": get(&self.received), "forwarded": get(&self.forwarded), "undecodable": get(&self.undecodable)})
    }
}

/// The Foxglove channel of a topic of the seat_msgs table, named as resolved for this node.
pub fn channel<M: RosMsg>(ctx: &Arc<Context>, resolved: &str) -> Result<Arc<RawChannel>, foxglove::FoxgloveError> {
    let desc = M::desc();
    ctx.channel_builder(resolved)
        .message_encoding("cdr")
        .schema(Schema::new(desc.full_name(), "ros2msg", desc.ros2msg_schema().into_bytes()))
        .build_raw()
}

/// The newest message of each latched topic (transient local in ROS: the assessment, the light
/// gate), handed to a Foxglove client when it subscribes, as a late-joining ROS reader gets it.
#[derive(Default)]
pub struct Latched {
    last: Mutex<HashMap<ChannelId, LastMessage>>,
}

/// A latched topic's newest message, as logged.
struct LastMessage {
    channel: Arc<RawChannel>,
    bytes: Vec<u8>,
    log_time: u64,
}

impl Latched {
    fn keep(&self, channel: &Arc<RawChannel>, bytes: &[u8], log_time: u64) {
        let last = LastMessage { channel: channel.clone(), bytes: bytes.to_vec(), log_time };
        self.last.lock().unwrap().insert(channel.id(), last);
    }
}

impl ServerListener for Latched {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        let Some(sink) = client.sink_id() else { return };
        if let Some(m) = self.last.lock().unwrap().get(&channel.id()) {
            m.channel.log_with_meta_to_sink(&m.bytes, PartialMetadata { log_time: Some(m.log_time) }, Some(sink));
        }
    }
}

/// One topic's forwarding: its subscription, channel and decimation.
pub struct Forwarder<M: Stamped> {
    pub sub: Subscription<M>,
    pub channel: Arc<RawChannel>,
    pub counts: Arc<Counts>,
    /// Set for a latched topic.
    pub latched: Option<Arc<Latched>>,
    /// 1 / max_rate.
    pub interval: Duration,
}

impl<M: Stamped> Forwarder<M> {
    /// Decimation by turns: idle, it waits for a message and forwards it at once; then it sleeps
    /// one interval (1 / max_rate) and takes everything that came meanwhile, forwarding only the
    /// newest, until a turn finds nothing. So two messages of a topic go out at least an interval
    /// apart (at most max_rate a second), the newest is never held back longer than an interval,
    /// and a fast topic costs one wake-up a turn instead of one a message (the reader's history,
    /// keep-last of the table's depth, holds the newest meanwhile). Runs until dropped.
    pub async fn run(self) {
        loop {
            let first = match self.sub.async_take().await {
                Ok((m, _)) => m,
                Err(_) => {
                    self.counts.undecodable.fetch_add(1, Ordering::Relaxed);
                    continue;
                }
            };
            self.counts.received.fetch_add(1, Ordering::Relaxed);
            let mut newest = Some(first);
            while let Some(m) = newest {
                self.log(&m);
                tokio::time::sleep(self.interval).await;
                newest = self.drain();
            }
        }
    }

    /// Every message waiting, counted; the newest.
    fn drain(&self) -> Option<M> {
        let mut newest = None;
        loop {
            match self.sub.take() {
                Ok(Some((m, _))) => {
                    self.counts.received.fetch_add(1, Ordering::Relaxed);
                    newest = Some(m);
                }
                Ok(None) => return newest,
                Err(_) => {
                    self.counts.undecodable.fetch_add(1, Ordering::Relaxed);
                }
            }
        }
    }

    fn log(&self, m: &M) {
        let Ok(bytes) = seat_msgs::cdr::encode(m) else {
            self.counts.undecodable.fetch_add(1, Ordering::Relaxed);
            return;
        };
        let t = m.log_time_ns();
        if let Some(l) = &self.latched {
            l.keep(&self.channel, &bytes, t);
        }
        self.channel.log_with_meta(&bytes, PartialMetadata { log_time: Some(t) });
        self.counts.forwarded.fetch_add(1, Ordering::Relaxed);
    }
}
