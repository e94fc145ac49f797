//! The offline closed loop and the paper's three studies on it: the 6.71 m/s crash (Fig. 4),
//! the sink-rate sweep (Fig. 5) and the vibration transmissibility (Fig. 3).
//!
//! [`closed_loop`] runs a `seat_sim` plant with any [`SeatController`] in one process; the
//! paper's law (`mr_control`, behind [`RclfController`]) is the one the studies use.
//! [`sensed::sensed_loop`] closes the same loop through a rig's instruments and the estimator.

pub mod closed_loop;
pub mod sensed;
pub mod studies;

pub use closed_loop::{closed_loop, closed_loop_delayed, offline_run, offline_simulation, RclfController, SeatController};
