//! The data-available listener (rustdds fix 8, ros2-client fix 12) and the write that never waits
//! (rustdds fix 9), over real DDS between two participants on loopback. The suite runs inside a
//! private network namespace (tests/run-all.sh); run alone, wrap it the same way
//! (`../shared/tools/isolated cargo test -p seat_node --test data_available`).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use ros2_client::qos::{History, WhenFull};
use ros2_client::ros2::WriteError;
use ros2_client::{Context, ContextOptions, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher, QosProfile, Subscription};
use seat_msgs::msg::YieldForceCommand;

/// Each test on its own domain, so that tests running in parallel do not see each other.
fn node(domain: u16, name: &str) -> (Context, Node) {
    let context = Context::with_options(ContextOptions::new().domain_id(domain)).expect("participant");
    let node = context.new_node(NodeName::new("/", name).unwrap(), NodeOptions::new().enable_rosout(false)).expect("node");
    (context, node)
}

const RELIABLE: QosProfile = QosProfile::publisher_default()
    .reliability_reliable(WhenFull::Wait(Duration::from_millis(500)))
    .history(History::KeepLast { depth: 1000 });

fn topic(node: &Node, name: &str) -> rustdds::Topic {
    node.create_topic(&Name::new("/", name).unwrap(), MessageTypeName::new("seat_msgs", "YieldForceCommand"), &RELIABLE).expect("topic")
}

fn command(seq: u64) -> YieldForceCommand {
    YieldForceCommand { state_seq: seq, ..Default::default() }
}

/// Waits until `done()` or `secs` pass.
fn wait(secs: f64, done: impl Fn() -> bool) -> bool {
    let end = Instant::now() + Duration::from_secs_f64(secs);
    while Instant::now() < end {
        if done() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    done()
}

/// A publisher on one participant and a subscription on another, matched.
fn pair(domain: u16, name: &str) -> (Vec<(Context, Node)>, Publisher<YieldForceCommand>, Subscription<YieldForceCommand>) {
    let (ca, mut a) = node(domain, "writer");
    let (cb, mut b) = node(domain, "reader");
    let publisher = a.create_publisher(&topic(&a, name), Some(RELIABLE)).unwrap();
    let subscription = b.create_subscription(&topic(&b, name), Some(RELIABLE)).unwrap();
    // Matched once a probe gets through (no spinner runs here to count matches).
    assert!(
        wait(20.0, || {
            publisher.publish(command(u64::MAX)).unwrap();
            std::thread::sleep(Duration::from_millis(20));
            matches!(subscription.take(), Ok(Some(_)))
        }),
        "not matched in 20 s"
    );
    std::thread::sleep(Duration::from_millis(50));
    while let Ok(Some(_)) = subscription.take() {}
    (vec![(ca, a), (cb, b)], publisher, subscription)
}

/// The listener runs on the reader's participant's event-loop thread (where the sample was
/// received), finds each sample already stored (it takes them itself: none is left for anyone
/// else), and is called for all of them.
#[test]
fn the_listener_takes_each_sample_on_the_event_loop_thread() {
    let (_nodes, publisher, subscription) = pair(71, "listener_takes");
    let subscription = Arc::new(Mutex::new(subscription));
    let taken = Arc::new(Mutex::new(Vec::<u64>::new()));
    let threads = Arc::new(Mutex::new(std::collections::BTreeSet::<String>::new()));
    let (s, t, th) = (subscription.clone(), taken.clone(), threads.clone());
    let listener = move || {
        th.lock().unwrap().insert(std::thread::current().name().unwrap_or("?").to_string());
        while let Ok(Some((m, _))) = s.lock().unwrap().take() {
            t.lock().unwrap().push(m.state_seq);
        }
    };
    subscription.lock().unwrap().set_on_data_available(Some(Box::new(listener))).unwrap();
    std::thread::sleep(Duration::from_millis(200)); // the command reaches the event loop
    for k in 0..50 {
        publisher.publish(command(k)).unwrap();
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(wait(10.0, || taken.lock().unwrap().len() == 50), "taken by the listener: {:?}", taken.lock().unwrap());
    assert_eq!(*taken.lock().unwrap(), (0..50).collect::<Vec<_>>());
    let threads = threads.lock().unwrap().clone();
    assert_eq!(threads.len(), 1, "{threads:?}");
    let name = threads.iter().next().unwrap();
    assert!(name.starts_with("RustDDS Participant") && name.ends_with("event loop"), "called on {name:?}");
}

/// A listener that panics is removed; the samples after it still arrive by `take`.
#[test]
fn a_panicking_listener_is_removed_and_delivery_goes_on() {
    let (_nodes, publisher, subscription) = pair(72, "listener_panics");
    let calls = Arc::new(AtomicUsize::new(0));
    let c = calls.clone();
    subscription
        .set_on_data_available(Some(Box::new(move || {
            c.fetch_add(1, Ordering::SeqCst);
            panic!("a listener's bug");
        })))
        .unwrap();
    std::thread::sleep(Duration::from_millis(200));
    let got = Mutex::new(Vec::new());
    for k in 0..20 {
        publisher.publish(command(k)).unwrap();
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(wait(10.0, || {
        let mut got = got.lock().unwrap();
        while let Ok(Some((m, _))) = subscription.take() {
            got.push(m.state_seq);
        }
        got.len() == 20
    }));
    // The first sample (the one the listener was called for) is taken by `take` too: the
    // listener took nothing.
    assert_eq!(*got.lock().unwrap(), (0..20).collect::<Vec<_>>());
    assert_eq!(calls.load(Ordering::SeqCst), 1, "called once, then removed");
}

/// On the event-loop thread nothing can drain a writer's unsent backlog, so a writer of the
/// reader's own participant fills it (8192 samples, RustDDS's default window) inside the
/// listener. `try_publish` then says WouldBlock at once; `publish` (the control) waits its QoS's
/// whole `max_blocking_time` (500 ms) for nothing, stalling the participant meanwhile.
#[test]
fn try_publish_never_waits_where_publish_would() {
    let (mut nodes, publisher, subscription) = pair(73, "try_publish");
    let answers: Publisher<YieldForceCommand> = {
        let b = &mut nodes[1].1;
        let t = topic(b, "try_publish_answers");
        b.create_publisher(&t, Some(RELIABLE)).unwrap()
    };
    let result = Arc::new(Mutex::new(None::<(usize, Duration, Duration)>));
    let r = result.clone();
    let mut done = false;
    subscription
        .set_on_data_available(Some(Box::new(move || {
            if done {
                return;
            }
            done = true;
            let mut admitted = 0;
            let t0 = Instant::now();
            let would_block = loop {
                match answers.try_publish(command(admitted as u64)) {
                    Ok(()) => admitted += 1,
                    Err(WriteError::WouldBlock { .. }) => break t0.elapsed(),
                    Err(e) => panic!("{e:?}"),
                }
                assert!(admitted <= 100_000, "never full");
            };
            let t1 = Instant::now();
            assert!(matches!(answers.publish(command(0)), Err(WriteError::WouldBlock { .. })));
            *r.lock().unwrap() = Some((admitted, would_block, t1.elapsed()));
        })))
        .unwrap();
    std::thread::sleep(Duration::from_millis(200));
    publisher.publish(command(0)).unwrap();
    assert!(wait(20.0, || result.lock().unwrap().is_some()), "the listener did not run");
    let (admitted, try_elapsed, publish_elapsed) = result.lock().unwrap().unwrap();
    println!("admitted {admitted}; try_publish: {try_elapsed:?} for all; publish: {publish_elapsed:?}");
    assert_eq!(admitted, 8192, "RustDDS's default window");
    assert!(publish_elapsed >= Duration::from_millis(450), "publish waited {publish_elapsed:?}");
    // 8192 serialisations and admissions, then the refusal: no wait in it.
    assert!(try_elapsed < Duration::from_millis(400), "try_publish took {try_elapsed:?}");
}
