//! The plant's DDS endpoints and its MCAP recording: every message sent or received goes
//! through here, so the recording is complete by construction.

use ros2_client::{Node, Publisher, Subscription};
use seat_msgs::msg::{BodyAccelerations, InjuryAssessment, SeatState, YieldForceCommand};
use seat_msgs::rosgraph_msgs::Clock;
use seat_msgs::{topics, McapRecorder};
use seat_sim::Simulation;

pub struct Io {
    pub clock: Publisher<Clock>,
    pub state: Publisher<SeatState>,
    pub body: Publisher<BodyAccelerations>,
    pub injury: Publisher<InjuryAssessment>,
    pub commands: Subscription<YieldForceCommand>,
    /// Resolved names, for the recording and the logs.
    pub names: Names,
    pub recorder: Option<McapRecorder>,
    pub publish_clock: bool,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct Names {
    pub clock: String,
    pub state: String,
    pub body: String,
    pub injury: String,
    pub commands: String,
}

fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

impl Io {
    pub fn create(node: &mut Node, id: &ros_node_kit::NodeIdentity) -> Result<Self, Box<dyn std::error::Error>> {
        let (clock_t, clock) = seat_node::create_topic(node, id, topics::CLOCK, "rosgraph_msgs", "Clock")?;
        let (state_t, state) = seat_node::create_topic(node, id, topics::SEAT_STATE, "seat_msgs", "SeatState")?;
        let (body_t, body) = seat_node::create_topic(node, id, topics::BODY_ACCELERATIONS, "seat_msgs", "BodyAccelerations")?;
        let (inj_t, injury) = seat_node::create_topic(node, id, topics::INJURY_ASSESSMENT, "seat_msgs", "InjuryAssessment")?;
        let (cmd_t, commands) = seat_node::create_topic(node, id, topics::YIELD_FORCE_COMMAND, "seat_msgs", "YieldForceCommand")?;
        Ok(Io {
            clock: node.create_publisher(&clock_t, None)?,
            state: node.create_publisher(&state_t, None)?,
            body: node.create_publisher(&body_t, None)?,
            injury: node.create_publisher(&inj_t, None)?,
            commands: node.create_subscription(&cmd_t, None)?,
            names: Names { clock, state, body, injury, commands },
            recorder: None,
            publish_clock: true,
        })
    }

    /// Publishes /clock, SeatState and BodyAccelerations for the simulation's current sample.
    /// Returns the state (to re-send it if its answer is lost).
    pub fn publish_sample(&mut self, sim: &Simulation) -> SeatState {
        let s = sim.seat_state();
        let a = sim.accelerations();
        let header = seat_node::header(s.time);
        let state = SeatState {
            header: header.clone(),
            seq: s.seq,
            floor_position: s.floor.position,
            floor_velocity: s.floor.velocity,
            floor_acceleration: s.floor.acceleration,
            seat_position: s.seat_position,
            seat_velocity: s.seat_velocity,
            seat_acceleration: s.seat_acceleration,
        };
        let body = BodyAccelerations {
            header,
            seq: s.seq,
            seat_acceleration: a[0],
            pelvis_acceleration: a[1],
            upper_torso_acceleration: a[2],
            viscera_acceleration: a[3],
            head_acceleration: a[4],
        };
        // The state first: it is the latency-critical one (the controller answers it).
        let _ = self.state.publish(state.clone());
        if self.publish_clock {
            let c = Clock { clock: state.header.stamp.clone() };
            let _ = self.clock.publish(c.clone());
            self.record(&self.names.clock.clone(), &c, s.time);
        }
        let _ = self.body.publish(body.clone());
        self.record(&self.names.state.clone(), &state, s.time);
        self.record(&self.names.body.clone(), &body, s.time);
        state
    }

    pub fn republish_state(&self, state: &SeatState) {
        let _ = self.state.publish(state.clone());
    }

    /// Records a message at sim time `t` (s) if recording.
    pub fn record<T: seat_msgs::RosMsg>(&mut self, topic: &str, msg: &T, t: f64) {
        if let Some(r) = self.recorder.as_mut() {
            if let Err(e) = r.record(topic, msg, nanos(t)) {
                tracing::warn!("MCAP recording failed, stopping it: {e}");
                self.recorder = None;
            }
        }
    }
}
