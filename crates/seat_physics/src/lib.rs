//! The plant of Choi & Wereley (2005), DDS-free: the floor excitation (Eq. 8 half-sine crash
//! pulse, sinusoids, sweeps, measured pulses), the seat on coil spring + damper + MR yield force
//! (Eq. 12) + end-stop buffer (Eq. 13), the cushion in series with the pelvis (Eq. 7, 9), and the
//! occupant's pelvis, upper torso (Eq. 10), viscera and head (Eqs. 1-5, 11).
//!
//! Coordinates: z0 floor, z1 seat, z2 pelvis, z3 upper torso, z4 viscera, z5 head, all positive
//! downward; deceleration = -z̈. The state is `[z1..z5, ż1..ż5]` in an nalgebra vector; the floor
//! is prescribed. The yield force magnitude F0 is an input, so the same plant serves the passive
//! seats (F0 constant) and the semi-active one (F0 from a controller, held between samples).

pub mod excitation;
pub mod fast_tanh;
pub mod integrator;
pub mod plant;

pub use excitation::{Excitation, ExcitationError, FloorMotion, FloorTable};
pub use integrator::{rk4_step, rk4_step_floors, rk4_step_with};
pub use plant::{Forces, Plant, State, Suspension};
