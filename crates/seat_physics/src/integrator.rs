//! Classical fixed-step RK4. Chosen over an adaptive solver because the closed loop holds F0
//! constant over each control period and the crash pulse ends at t_s: with the step dividing both,
//! every kink of the forcing falls on a step boundary, and a fixed step makes the lockstep node
//! and the offline engine identical bit for bit. Accuracy is proven by the step-halving test in
//! seat_sim (reported peaks move < 0.1%).

use crate::excitation::{Excitation, FloorMotion};
use crate::plant::{Plant, State};

/// One RK4 step of length `dt` from (t, y) with the yield-force magnitude `f0` held.
#[inline]
pub fn rk4_step(plant: &Plant, floor: &Excitation, t: f64, y: &State, dt: f64, f0: f64) -> State {
    let k1 = plant.derivative(&floor.at(t), y, f0);
    rk4_step_with(plant, floor, t, y, dt, f0, &k1, &floor.at(t + dt))
}

/// The same step when the caller already has k1 = f(t, y) (it computed the accelerations at t
/// to record them) and the floor motion at t + dt (the next step's start): saves one of the five
/// model evaluations and two of the four floor evaluations per step, with identical arithmetic.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn rk4_step_with(plant: &Plant, floor: &Excitation, t: f64, y: &State, dt: f64, f0: f64, k1: &State, floor_end: &FloorMotion) -> State {
    rk4_step_floors(plant, y, dt, f0, k1, &floor.at(t + 0.5 * dt), floor_end)
}

/// The same step when the caller also has the floor motion at the half step t + dt/2 (runs
/// sharing one excitation and time grid compute the floor once for all of them): identical
/// arithmetic.
#[inline]
pub fn rk4_step_floors(plant: &Plant, y: &State, dt: f64, f0: f64, k1: &State, floor_mid: &FloorMotion, floor_end: &FloorMotion) -> State {
    let h2 = 0.5 * dt;
    let fm = *floor_mid;
    let k2 = plant.derivative(&fm, &(y + k1 * h2), f0);
    let k3 = plant.derivative(&fm, &(y + k2 * h2), f0);
    let k4 = plant.derivative(floor_end, &(y + k3 * dt), f0);
    y + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0)
}
