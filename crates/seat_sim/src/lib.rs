//! Runs of the seat model: one [`Simulation`] steps the plant one control period at a time with
//! the yield-force magnitude F0 held (zero-order hold), so the same stepping serves the offline
//! closed loop here and the DDS plant node (which gets F0 from the wire instead of from
//! [`mr_control`] in-process). On top of it: the measures of one run ([`RunMeasures`]) and the
//! paper's three studies — the 6.71 m/s crash (Fig. 4), the sink-rate sweep (Fig. 5) and the
//! vibration transmissibility (Fig. 3).

mod history;
mod measures;
mod run;
pub mod studies;

pub use history::History;
pub use measures::{DecelPeak, EndStopHit, ForcesKn, RunMeasures, SegmentPeaks, SEGMENTS};
pub use run::{
    controller_params, offline_run, offline_simulation, rclf_params, stamp_seconds, Recording, RunError, RunResult, RunSpec, SeatSample,
    Simulation,
};
pub use seat_physics::Suspension;
