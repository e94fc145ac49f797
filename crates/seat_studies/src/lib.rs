//! The offline closed loop and the paper's three studies on it: the 6.71 m/s crash (Fig. 4),
//! the sink-rate sweep (Fig. 5) and the vibration transmissibility (Fig. 3).
//!
//! [`closed_loop`] runs a `seat_sim` plant with any [`SeatController`] in one process; the
//! paper's law (`mr_control`, behind [`RclfController`]) is the one the studies use.
//! [`sensed::sensed_loop`] closes the same loop through a rig's instruments and the estimator.
//! [`compare`] goes beyond the paper: every law × occupant × certification pulse × sink rate,
//! and the bound (the best yield-force history of the same damper).

pub mod closed_loop;
pub mod compare;
pub mod monte_carlo;
pub mod sensed;
pub mod studies;

pub use closed_loop::{closed_loop, closed_loop_delayed, offline_run, offline_simulation, RclfController, SeatController};
