//! Writes every case of every type (see seat_msgs_interop/cases.rs) to an MCAP file with
//! `McapRecorder`, for the read-back test with the Python `mcap` + `mcap-ros2-support` packages
//! (tests/msgs/test_mcap.py). The five node-pair types go on their real topics, the nested-only
//! types on `/samples/<Type>`. Log time of the k-th message written: (k + 1) ms.
//!
//! Usage: seat_msgs_mcap_sample OUT.mcap

#[path = "seat_msgs_interop/cases.rs"]
#[allow(dead_code)]
mod cases;

use seat_msgs::{topics, McapRecorder};

fn topic_for(type_name: &str) -> String {
    match type_name {
        "SeatState" => topics::SEAT_STATE.into(),
        "BodyAccelerations" => topics::BODY_ACCELERATIONS.into(),
        "YieldForceCommand" => topics::YIELD_FORCE_COMMAND.into(),
        "InjuryAssessment" => topics::INJURY_ASSESSMENT.into(),
        "Clock" => topics::CLOCK.into(),
        other => format!("/samples/{other}"),
    }
}

fn main() {
    let out = std::env::args().nth(1).expect("usage: seat_msgs_mcap_sample OUT.mcap");
    let mut rec = McapRecorder::create(&out).expect("create");
    let mut k: u64 = 0;
    macro_rules! write {
        ($t:ident, $f:ident) => {
            for (_case, msg) in cases::$f() {
                k += 1;
                rec.record(&topic_for(stringify!($t)), &msg, k * 1_000_000).expect("record");
            }
        };
    }
    for_each_type!(write);
    rec.finish().expect("finish");
    println!("wrote {k} messages to {out}");
}
