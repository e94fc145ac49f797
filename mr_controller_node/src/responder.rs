//! The controller's reaction to one SeatState, DDS-free: validate, detect a new run or a
//! repeated sample, step the law, and say what to publish. The lag runs on the states' own
//! header stamps, so the same code serves lockstep and real time and never reads a clock.

use mr_control::{ControlError, Controller, ControllerParams, Measured};
use seat_msgs::msg::SeatState;

/// What to do with one SeatState.
#[derive(Debug, Clone, PartialEq)]
pub enum Response {
    /// A new command answering `state_seq`.
    Command { state_seq: u64, desired_force: f64, yield_force: f64 },
    /// The same state again (a plant re-sending a sample it got no answer to): repeat the
    /// answer already given, without stepping the lag twice.
    Repeat { state_seq: u64, desired_force: f64, yield_force: f64 },
    /// Rejected; no command. The reason names the field.
    Reject(String),
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Counters {
    pub states_received: u64,
    pub commands_sent: u64,
    pub repeats: u64,
    pub rejected_non_finite: u64,
    pub rejected_backwards: u64,
    pub runs_started: u64,
}

#[derive(Debug)]
pub struct Responder {
    params: ControllerParams,
    controller: Controller,
    last: Option<(u64, f64, f64, f64)>,
    pub counters: Counters,
}

impl Responder {
    pub fn new(params: ControllerParams) -> Result<Self, ControlError> {
        Ok(Responder { controller: Controller::new(params)?, params, last: None, counters: Counters::default() })
    }

    /// Replaces the law's parameters; they take effect at the next run (seq 0).
    pub fn set_params(&mut self, params: ControllerParams) -> Result<(), ControlError> {
        Controller::new(params)?;
        self.params = params;
        Ok(())
    }

    pub fn on_state(&mut self, s: &SeatState) -> Response {
        self.counters.states_received += 1;
        let t = seat_node::stamp_seconds(&s.header);
        let fields = [
            ("header.stamp", t),
            ("floor_position", s.floor_position),
            ("floor_velocity", s.floor_velocity),
            ("floor_acceleration", s.floor_acceleration),
            ("seat_position", s.seat_position),
            ("seat_velocity", s.seat_velocity),
            ("seat_acceleration", s.seat_acceleration),
        ];
        if let Some((name, v)) = fields.iter().find(|(_, v)| !v.is_finite()) {
            self.counters.rejected_non_finite += 1;
            return Response::Reject(format!("SeatState seq {}: `{name}` is {v}, must be finite", s.seq));
        }
        if let Some((seq, stamp, desired, yield_force)) = self.last {
            if s.seq == seq && t == stamp {
                self.counters.repeats += 1;
                return Response::Repeat { state_seq: seq, desired_force: desired, yield_force };
            }
        }
        // seq 0 starts a run (the plant numbers each run's samples from 0): a fresh lag
        // (u_pf(0) = 0, Eq. 32) with the newest parameters.
        if s.seq == 0 {
            self.controller = Controller::new(self.params).expect("validated in set_params/new");
            self.counters.runs_started += 1;
        }
        let m = Measured {
            seat_position: s.seat_position,
            seat_velocity: s.seat_velocity,
            floor_position: s.floor_position,
            floor_velocity: s.floor_velocity,
        };
        match self.controller.step(t, &m) {
            Ok(out) => {
                self.counters.commands_sent += 1;
                self.last = Some((s.seq, t, out.desired_force, out.yield_force));
                Response::Command { state_seq: s.seq, desired_force: out.desired_force, yield_force: out.yield_force }
            }
            Err(ControlError::TimeWentBackwards { previous, now }) => {
                self.counters.rejected_backwards += 1;
                Response::Reject(format!("SeatState seq {}: header.stamp {now} s went backwards (previous {previous} s)", s.seq))
            }
            Err(e) => {
                self.counters.rejected_non_finite += 1;
                Response::Reject(format!("SeatState seq {}: {e}", s.seq))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mr_control::{ControlLaw, RclfParams};
    use seat_msgs::std_msgs::Header;

    fn state(seq: u64, t: f64, z1: f64, v1: f64) -> SeatState {
        SeatState { header: seat_node::header(t), seq, seat_position: z1, seat_velocity: v1, floor_velocity: 0.0, ..Default::default() }
    }

    fn params() -> ControllerParams {
        ControllerParams { law: ControlLaw::Rclf(RclfParams::default()), f_max: 1500.0, tau: 0.01 }
    }

    #[test]
    fn answers_repeats_and_rejects() {
        let mut r = Responder::new(params()).unwrap();
        // Seat moving down relative to a still floor: LgV < 0, so the law asks for F_max.
        let Response::Command { state_seq: 0, desired_force, yield_force } = r.on_state(&state(0, 0.0, 0.0, 1.0)) else { panic!() };
        assert_eq!((desired_force, yield_force), (1500.0, 0.0));
        let Response::Command { yield_force: y1, .. } = r.on_state(&state(1, 0.001, 0.001, 1.0)) else { panic!() };
        assert!((y1 - 1500.0 * (1.0 - (-0.1f64).exp())).abs() < 1e-9);
        assert_eq!(r.on_state(&state(1, 0.001, 0.001, 1.0)), Response::Repeat { state_seq: 1, desired_force: 1500.0, yield_force: y1 });
        let Response::Reject(why) = r.on_state(&state(2, 0.0005, 0.0, 1.0)) else { panic!() };
        assert!(why.contains("backwards"), "{why}");
        let mut bad = state(2, 0.002, 0.0, 1.0);
        bad.seat_velocity = f64::NAN;
        let Response::Reject(why) = r.on_state(&bad) else { panic!() };
        assert!(why.contains("seat_velocity"), "{why}");
        assert_eq!(
            r.counters,
            Counters { states_received: 5, commands_sent: 2, repeats: 1, rejected_non_finite: 1, rejected_backwards: 1, runs_started: 1 }
        );
        // A new run restarts the lag from 0, whatever the stamps did before.
        let Response::Command { yield_force, .. } = r.on_state(&state(0, 0.0, 0.0, 1.0)) else { panic!() };
        assert_eq!(yield_force, 0.0);
        let _ = Header::default();
    }
}
