//! Rust side of the live interop tests (tests/suites/20-msgs.sh runs it against a Cyclone DDS
//! Python peer and a Fast DDS C++ peer, in one private network namespace).
//!
//! For every message type T it publishes the cases of `cases.rs` on `/interop/rust_to_peer/T`
//! (one case per type every round, round robin, so depth-1 readers see each) and subscribes to
//! `/interop/peer_to_rust/T`, where the peer publishes the same cases built its own way. Every
//! received sample is re-encoded and must equal, byte for byte, the encoding of one case: that
//! is a bit-exact comparison of every field (NaN payloads, -0.0, strings). Each topic uses the
//! QoS profile the nodes use for that type (crate::qos), so matching those profiles is tested too.
//!
//! Exits 0 once every case of every type has arrived bit-exact and nothing else arrived, after
//! `--linger` more seconds of publishing (so the peer gets ours too); 1 on a mismatch or timeout.
//!
//! Usage: seat_msgs_interop [--peer NAME] [--timeout S] [--linger S]   (ROS_DOMAIN_ID honoured)

mod cases;

use std::collections::BTreeSet;
use std::time::{Duration, Instant};

use ros2_client::qos::{Durability, History, Liveliness, Reliability, WhenFull};
use ros2_client::{Context, ContextOptions, Name, Node, NodeName, NodeOptions, Publisher, QosProfile, Subscription};
use seat_msgs::{cdr, qos, RosMsg};

/// The QoS of the interop topic for a type: the profile of the real topic carrying it, reliable
/// keep-last 10 for the types that only travel nested.
fn qos_for(type_name: &str) -> QosProfile {
    match type_name {
        "SeatState" => qos::SEAT_STATE,
        "BodyAccelerations" => qos::BODY_ACCELERATIONS,
        "YieldForceCommand" => qos::YIELD_FORCE_COMMAND,
        "InjuryAssessment" => qos::INJURY_ASSESSMENT,
        "Clock" => qos::CLOCK,
        _ => QosProfile {
            reliability: Reliability::Reliable { when_full: WhenFull::Wait(Duration::from_millis(100)) },
            durability: Durability::Volatile,
            history: History::KeepLast { depth: 10 },
            deadline: None,
            lifespan: None,
            liveliness: Liveliness::Automatic,
            liveliness_lease: None,
        },
    }
}

trait Check {
    fn name(&self) -> &'static str;
    fn publish(&self, round: usize);
    fn drain(&mut self);
    fn done(&self) -> bool;
    fn missing(&self) -> Vec<&'static str>;
    fn mismatches(&self) -> usize;
}

struct Pair<T: RosMsg> {
    name: &'static str,
    cases: Vec<(&'static str, T)>,
    encoded: Vec<Vec<u8>>,
    publisher: Publisher<T>,
    subscription: Subscription<T>,
    received: BTreeSet<&'static str>,
    mismatches: usize,
}

impl<T: RosMsg> Pair<T> {
    fn new(node: &mut Node, name: &'static str, cases: Vec<(&'static str, T)>) -> Self {
        let q = qos_for(name);
        let out = node.create_topic(&Name::new("/interop/rust_to_peer", name).unwrap(), T::type_name(), &q).unwrap();
        let inp = node.create_topic(&Name::new("/interop/peer_to_rust", name).unwrap(), T::type_name(), &q).unwrap();
        let publisher = node.create_publisher::<T>(&out, None).unwrap();
        let subscription = node.create_subscription::<T>(&inp, None).unwrap();
        let encoded = cases.iter().map(|(_, m)| cdr::encode(m).unwrap()).collect();
        Pair { name, cases, encoded, publisher, subscription, received: BTreeSet::new(), mismatches: 0 }
    }
}

impl<T: RosMsg> Check for Pair<T> {
    fn name(&self) -> &'static str {
        self.name
    }
    fn publish(&self, round: usize) {
        let (_, m) = &self.cases[round % self.cases.len()];
        if let Err(e) = self.publisher.publish(m.clone()) {
            eprintln!("interop: publish {} failed: {e:?}", self.name);
        }
    }
    fn drain(&mut self) {
        loop {
            match self.subscription.take() {
                Ok(Some((m, _info))) => {
                    let bytes = cdr::encode(&m).unwrap();
                    match self.encoded.iter().position(|e| *e == bytes) {
                        Some(i) => {
                            let case = self.cases[i].0;
                            if self.received.insert(case) {
                                println!("interop: received {}.{case} bit-exact", self.name);
                            }
                        }
                        None => {
                            self.mismatches += 1;
                            let hex: String = bytes.iter().take(96).map(|b| format!("{b:02x}")).collect();
                            eprintln!("interop: MISMATCH {}: a sample equal to no case: {hex}...", self.name);
                        }
                    }
                }
                Ok(None) => break,
                Err(e) => {
                    self.mismatches += 1;
                    eprintln!("interop: {}: undecodable sample: {e:?}", self.name);
                    break;
                }
            }
        }
    }
    fn done(&self) -> bool {
        self.received.len() == self.cases.len()
    }
    fn missing(&self) -> Vec<&'static str> {
        self.cases.iter().map(|(c, _)| *c).filter(|c| !self.received.contains(c)).collect()
    }
    fn mismatches(&self) -> usize {
        self.mismatches
    }
}

fn arg(args: &[String], key: &str, default: &str) -> String {
    args.iter().position(|a| a == key).and_then(|i| args.get(i + 1)).cloned().unwrap_or(default.into())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let peer = arg(&args, "--peer", "peer");
    let timeout = Duration::from_secs_f64(arg(&args, "--timeout", "40").parse().unwrap());
    let linger = Duration::from_secs_f64(arg(&args, "--linger", "3").parse().unwrap());
    let domain: u16 = std::env::var("ROS_DOMAIN_ID").ok().and_then(|s| s.parse().ok()).unwrap_or(0);

    let ctx = Context::with_options(ContextOptions::new().domain_id(domain)).expect("DDS context");
    let mut node = ctx.new_node(NodeName::new("/", "seat_msgs_interop").unwrap(), NodeOptions::new()).expect("node");

    let mut checks: Vec<Box<dyn Check>> = Vec::new();
    macro_rules! add {
        ($t:ident, $f:ident) => {
            checks.push(Box::new(Pair::<seat_msgs::$t>::new(&mut node, stringify!($t), cases::$f())));
        };
    }
    for_each_type!(add);

    let start = Instant::now();
    let mut all_done_at: Option<Instant> = None;
    let mut round = 0usize;
    let mut next_round = Instant::now();
    loop {
        let now = Instant::now();
        if now >= next_round {
            for c in &checks {
                c.publish(round);
            }
            round += 1;
            next_round = now + Duration::from_millis(50);
        }
        for c in checks.iter_mut() {
            c.drain();
        }
        if all_done_at.is_none() && checks.iter().all(|c| c.done()) {
            println!("interop: all cases from {peer} received after {:.2} s", start.elapsed().as_secs_f64());
            all_done_at = Some(now);
        }
        if let Some(t) = all_done_at {
            if now - t >= linger {
                break;
            }
        }
        if now - start >= timeout {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }

    let mismatches: usize = checks.iter().map(|c| c.mismatches()).sum();
    let mut ok = mismatches == 0;
    let (mut passed, mut failed) = (0, 0);
    for c in &checks {
        let missing = c.missing();
        if missing.is_empty() && c.mismatches() == 0 {
            passed += 1;
        } else {
            failed += 1;
            ok = false;
            eprintln!("interop: {} from {peer}: missing {missing:?}, {} mismatching", c.name(), c.mismatches());
        }
    }
    println!("interop rust<-{peer}: {passed} types passed, {failed} failed");
    // Shutdown order that leaves no ghost endpoints (ROS2-NOTES): entities, node, pause, context.
    drop(checks);
    drop(node);
    std::thread::sleep(Duration::from_millis(200));
    drop(ctx);
    std::process::exit(if ok { 0 } else { 1 });
}
