//! The semi-active MR seat controller of Choi & Wereley (2005), "Nonlinear Optimal
//! Control for MR Seat Suspensions": the occupant is lumped into the seat mass to give
//! the reduced model ẋ = f(x) + g(x,w)u + Σ d_k w_k (Eqs. 14-17) with x = [z1, ż1],
//! w = [z0, ż0] (positive downward) and u = F0 the damper's yield-force magnitude.
//! With the robust control Lyapunov function V = ½x1² + ½(x1+x2)² (Eq. 29) and its
//! Lie derivatives (Eq. 30), Sontag's formula (Eqs. 22-24) gives the inverse-optimal
//! force u_p = -p·LgV; it is clipped to [0, F_max] because the damper is semi-active,
//! and passed through the first-order lag of Eq. 32 (τ = 10 ms) whose output u_pf is
//! applied as F0. p is typically huge, so the law is nearly bang-bang. The crate is
//! pure: no DDS, no I/O, no wall clock; time is whatever stamp the caller passes.
//!
//! Besides the paper's law the crate has reference yield-force laws, each a pure function of the
//! same measured state returning the unclipped force that the same clip and lag follow:
//! [`skyhook`] (continuous semi-active skyhook, Karnopp et al. 1974), [`groundhook`] (on-off
//! groundhook, Valášek et al. 1997) and [`soft_landing`] (the stroke-aware constant-deceleration
//! stroking ideal, Hiemenz, Choi & Wereley 2007). [`ControlLaw::from_name`] selects any law by
//! name with its defaults from the model configuration.
//!
//! Modules: [`lie`] (Eqs. 24, 29-30), [`law`] (Eqs. 22-23, clip), [`lag`] (Eq. 32),
//! [`skyhook`], [`groundhook`], [`soft_landing`], [`controller`] (the whole chain).

pub mod controller;
mod error;
pub mod groundhook;
pub mod lag;
pub mod law;
pub mod lie;
pub mod skyhook;
pub mod soft_landing;

pub use controller::{ControlLaw, Controller, ControllerParams, LawKind, YieldForceOutput};
pub use error::ControlError;
pub use groundhook::{groundhook_force, groundhook_on, GroundhookParams};
pub use lag::FirstOrderLag;
pub use law::{clip_yield_force, rclf_force, sontag_gain, SontagGain};
pub use lie::{lie_derivatives, LieDerivatives, Measured, RclfParams};
pub use skyhook::{skyhook_force, skyhook_on, SkyhookParams};
pub use soft_landing::{soft_landing_force, SoftLandingParams};
