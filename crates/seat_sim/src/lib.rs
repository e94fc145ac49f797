//! One run of the seat model, the plant only: a [`Simulation`] steps the plant one control
//! period at a time with the yield-force magnitude F0 held (zero-order hold) and records every
//! step in a [`History`]; [`RunMeasures`] are what the paper reports of a run. Who chooses F0 is
//! outside: the offline closed loop (`seat_studies`), or seat_plant_node with F0 from the wire.

mod certification;
mod history;
mod measures;
mod run;
mod stream;

pub use certification::{certification, history_from_channels_csv, Certification, CertificationError, ChannelsCsvError, UNIFORM_REL_TOL};
pub use history::{History, HistoryRow};
pub use measures::{DecelPeak, EndStopHit, ForcesKn, RunMeasures, SegmentPeaks, SEGMENTS};
pub use run::{
    vibration_window, DelayLine, FloorSteps, ForceChange, Recording, RunError, RunResult, RunSpec, SeatSample, Simulation, StepSample,
};
pub use seat_physics::Suspension;
pub use stream::{halves_rms, MeasureStream, RmsStream};
