//! The estimator against kinematics known in closed form: a half-sine floor pulse (Eq. 8) and a
//! seat moving on it by r(t) = R (1 - cos 2πft).

use super::*;
use seat_sensors::{ChannelId, Daq, Truth};

const V0: f64 = 6.71;
const TS: f64 = 0.03;
const R: f64 = 0.05;
const F: f64 = 10.0;
const REST: f64 = 0.01;

/// (z0, ż0, z̈0, r, ṙ, r̈) at t >= 0.
fn truth(t: f64) -> [f64; 6] {
    use std::f64::consts::PI;
    let w = PI / TS;
    let (a0, v0, z0) = if t <= TS {
        (-(PI * V0 / (2.0 * TS)) * (w * t).sin(), V0 - V0 / 2.0 * (1.0 - (w * t).cos()), V0 * t - V0 / 2.0 * (t - (w * t).sin() / w))
    } else {
        (0.0, 0.0, V0 * TS - V0 / 2.0 * TS)
    };
    let o = 2.0 * PI * F;
    [z0, v0, a0, R * (1.0 - (o * t).cos()), R * o * (o * t).sin(), R * o * o * (o * t).cos()]
}

fn truth_at(t: f64) -> Truth {
    let k = truth(t);
    Truth { floor_acceleration: k[2], seat_acceleration: k[2] + k[5], stroke: REST + k[3] }
}

fn reading(s: &seat_sensors::SensorSample) -> Reading {
    match s.channel {
        ChannelId::FloorAccelerometer => Reading::FloorAcceleration(s.value),
        ChannelId::SeatAccelerometer => Reading::SeatAcceleration(s.value),
        ChannelId::Stroke => Reading::Stroke(s.value),
    }
}

/// Runs the DAQ over 0.15 s at dt = 0.1 ms, estimating every 1 ms; returns the worst errors
/// (ż0, z1 - z0, ż1) and the estimator. `keep` decides which samples arrive.
fn run(sensors: &seat_config::Sensors, mut keep: impl FnMut(u64) -> bool) -> ([f64; 3], Estimator) {
    let dt = 1e-4;
    let mut daq = Daq::new(sensors, dt, V0).unwrap();
    let mut est = Estimator::new(&sensors.estimator);
    est.set_impact_velocity(daq.impact_velocity());
    for s in daq.pre_trigger(&Truth { floor_acceleration: 0.0, seat_acceleration: 0.0, stroke: REST }) {
        est.add(s.time, reading(&s));
    }
    let mut worst = [0.0f64; 3];
    let mut n = 0u64;
    for step in 0..=1500u64 {
        let t = step as f64 * dt;
        for s in daq.available(t) {
            n += 1;
            if keep(n) {
                est.add(s.time, reading(&s));
            }
        }
        if step % 10 == 0 {
            let e = est.estimate(t).unwrap();
            let k = truth(t);
            let errs = [e.floor_velocity - k[1], (e.seat_position - e.floor_position) - k[3], e.seat_velocity - (k[1] + k[4])];
            for (w, x) in worst.iter_mut().zip(errs) {
                *w = w.max(x.abs());
            }
        }
        daq.step(step, &truth_at(t));
    }
    (worst, est)
}

fn ideal() -> seat_config::Sensors {
    let mut s = seat_config::Sensors::default();
    for c in [&mut s.floor_accelerometer, &mut s.seat_accelerometer, &mut s.stroke] {
        c.noise_density = 0.0;
        c.bias = 0.0;
        c.scale_error = 0.0;
        c.resolution_bits = 32;
        c.latency = 0.0;
    }
    s.impact_velocity.noise = 0.0;
    s
}

#[test]
fn ideal_instruments_give_the_state() {
    let (w, est) = run(&ideal(), |_| true);
    // Limited only by the anti-alias filter's delay (2 kHz, ~0.1 ms) on a 35 g pulse:
    // |ż0| error <= 35 g * 0.11 ms ~ 0.04 m/s at the pulse's steepest.
    assert!(w[0] < 0.05 && w[1] < 1e-3 && w[2] < 0.08, "worst {w:?}");
    assert_eq!(est.counters().out_of_order + est.counters().non_finite, 0);
}

#[test]
fn biases_are_removed_before_impact() {
    let mut s = ideal();
    s.floor_accelerometer.bias = 2.0; // 0.2 g: 0.3 m/s of ż0 over 0.15 s if left in
    s.seat_accelerometer.bias = -3.0;
    s.stroke.bias = 0.004;
    let (w, est) = run(&s, |_| true);
    let (b0, b1, rest) = est.calibration().unwrap();
    assert!((b0 - 2.0).abs() < 1e-6 && (b1 + 3.0).abs() < 1e-6 && (rest - 0.014).abs() < 1e-9, "{b0} {b1} {rest}");
    assert!(w[0] < 0.05 && w[1] < 1e-3 && w[2] < 0.08, "worst {w:?}");
}

#[test]
fn default_daq_errors_stay_small() {
    let (w, _) = run(&seat_config::Sensors::default(), |_| true);
    // Scale errors ±0.5 % of a 6.7 m/s velocity change, the light gate's 0.02 m/s, noise.
    assert!(w[0] < 0.1 && w[1] < 2e-3 && w[2] < 0.15, "worst {w:?}");
}

#[test]
fn missing_samples_are_predicted() {
    // Every third sample of every channel lost: still an estimate at every instant, errors
    // within twice the ideal ones.
    let (w, est) = run(&ideal(), |n| n % 3 != 0);
    assert!(w[0] < 0.1 && w[1] < 2e-3 && w[2] < 0.16, "worst {w:?}");
    assert_eq!(est.counters().out_of_order, 0);
}

#[test]
fn late_and_bad_samples_are_counted_not_used() {
    let mut est = Estimator::new(&seat_config::EstimatorConfig::default());
    assert!(est.estimate(0.0).is_none(), "no impact velocity: no estimate");
    est.add(0.001, Reading::FloorAcceleration(G));
    assert_eq!(est.counters().out_of_order, 1);
    est.set_impact_velocity(V0);
    est.add(0.002, Reading::FloorAcceleration(G + 100.0));
    est.add(0.001, Reading::FloorAcceleration(G)); // older than the newest floor sample
    est.add(0.003, Reading::Stroke(f64::NAN));
    assert_eq!(est.counters(), Counters { used: 1, out_of_order: 2, non_finite: 1, pre_trigger: 0 });
    let e = est.estimate(0.002).unwrap();
    // From 0 to 2 ms the acceleration went linearly from 0 to -100 m/s²: ż0 = v0 - 0.1.
    assert!((e.floor_velocity - (V0 - 0.1)).abs() < 1e-12, "{e:?}");
}
