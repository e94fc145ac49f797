//! The complete yield-force controller: law → clip → lag (Eqs. 22-24, 30, 32).

use serde::{Deserialize, Serialize};

use crate::{clip_yield_force, rclf_force, ControlError, FirstOrderLag, Measured, RclfParams};

/// Which yield-force law drives the MR damper (the paper's cases 2 and 3, plus off).
///
/// Serialised internally tagged by `type` with lowercase names:
/// `{ type = "rclf", k1 = 22600.0, ... }` (missing RCLF fields take the paper's
/// defaults), `{ type = "constant", force = 1500.0 }`, `{ type = "off" }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "ControlLawRepr", into = "ControlLawRepr")]
pub enum ControlLaw {
    /// Semi-active MR seat: the RCLF law of Eqs. 22-30.
    Rclf(RclfParams),
    /// Passive MR seat: constant yield force F0, N, in [0, f_max].
    Constant(f64),
    /// Coil off: F0 = 0.
    Off,
}

impl Default for ControlLaw {
    fn default() -> Self {
        ControlLaw::Rclf(RclfParams::default())
    }
}

#[derive(Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
enum ControlLawRepr {
    Rclf(RclfParams),
    Constant(ConstantForce),
    Off,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConstantForce {
    force: f64,
}

impl From<ControlLawRepr> for ControlLaw {
    fn from(r: ControlLawRepr) -> Self {
        match r {
            ControlLawRepr::Rclf(p) => ControlLaw::Rclf(p),
            ControlLawRepr::Constant(ConstantForce { force }) => ControlLaw::Constant(force),
            ControlLawRepr::Off => ControlLaw::Off,
        }
    }
}

impl From<ControlLaw> for ControlLawRepr {
    fn from(l: ControlLaw) -> Self {
        match l {
            ControlLaw::Rclf(p) => ControlLawRepr::Rclf(p),
            ControlLaw::Constant(force) => ControlLawRepr::Constant(ConstantForce { force }),
            ControlLaw::Off => ControlLawRepr::Off,
        }
    }
}

/// Controller configuration. Defaults: RCLF with the paper's parameters,
/// F_max = 1.5 kN, τ = 10 ms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerParams {
    /// The yield-force law.
    pub law: ControlLaw,
    /// Maximum yield force F_max, N (finite, > 0).
    pub f_max: f64,
    /// Time constant τ of the lag of Eq. 32, s (finite, > 0).
    pub tau: f64,
}

impl Default for ControllerParams {
    /// RCLF with the paper's values (F_max = 1.5 kN, τ = 10 ms), from the configuration defaults.
    fn default() -> Self {
        Self::from_model(&seat_config::ModelConfig::default(), ControlLaw::default())
    }
}

impl ControllerParams {
    /// `law` with the clip F_max and the lag τ of the model configuration's MR damper.
    pub fn from_model(cfg: &seat_config::ModelConfig, law: ControlLaw) -> Self {
        Self { law, f_max: cfg.mr_damper.max_yield_force, tau: cfg.mr_damper.tau }
    }
}

impl ControllerParams {
    /// Checks every range; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<(), ControlError> {
        if !(self.tau.is_finite() && self.tau > 0.0) {
            return Err(ControlError::InvalidParameter { name: "tau", value: self.tau, allowed: "finite, > 0 s" });
        }
        if !(self.f_max.is_finite() && self.f_max > 0.0) {
            return Err(ControlError::InvalidParameter { name: "f_max", value: self.f_max, allowed: "finite, > 0 N" });
        }
        match self.law {
            ControlLaw::Rclf(p) => p.validate(),
            ControlLaw::Constant(f) if !(f >= 0.0 && f <= self.f_max) => {
                Err(ControlError::InvalidParameter { name: "constant.force", value: f, allowed: "finite, in [0, f_max] N" })
            }
            ControlLaw::Constant(_) | ControlLaw::Off => Ok(()),
        }
    }
}

/// One controller answer.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct YieldForceOutput {
    /// The clipped law output clip(u_p, 0, F_max), N (the lag's input).
    pub desired_force: f64,
    /// The filtered u_pf of Eq. 32, N: apply this as the yield-force magnitude F0.
    pub yield_force: f64,
}

/// Law → clip → lag, advanced by the time stamps of the measurements it is given.
///
/// Pure: no I/O, no wall clock, no knowledge of whether the measurements are
/// simulated. The same sequence of (stamp, measurement) always gives the same outputs.
#[derive(Debug, Clone)]
pub struct Controller {
    params: ControllerParams,
    lag: FirstOrderLag,
    last_time: Option<f64>,
}

impl Controller {
    /// Validates `params` (see [`ControllerParams::validate`]) and starts at u_pf = 0.
    pub fn new(params: ControllerParams) -> Result<Self, ControlError> {
        params.validate()?;
        let lag = FirstOrderLag::try_new(params.tau)?;
        Ok(Self { params, lag, last_time: None })
    }

    /// Answers the state measured at stamp `time` (s).
    ///
    /// Validates first (all four fields finite, `time` finite and not earlier than the
    /// previous accepted step; on error nothing changes). Then
    /// `desired = clip(u_p(m), 0, f_max)` and `yield = lag.update(time, desired)`:
    /// the command answering the state at t_k is u_pf(t_k) after the lag advanced over
    /// [t_{k-1}, t_k] with the newest desired force held; the plant then applies it as
    /// a zero-order hold until the next command. The first step therefore answers
    /// u_pf(t0) = 0 (Eq. 32's initial condition).
    ///
    /// `Constant(f0)` bypasses the lag: desired = yield = clip(f0) from the first step
    /// (a passive MR damper's coil is energised long before impact, so driving a
    /// semi-active plant with `Constant(1500)` reproduces the passive MR seat exactly).
    /// `Off` gives 0 for both.
    pub fn step(&mut self, time: f64, m: &Measured) -> Result<YieldForceOutput, ControlError> {
        if !time.is_finite() {
            return Err(ControlError::NonFinite { field: "time", value: time });
        }
        m.validate()?;
        if let Some(previous) = self.last_time {
            if time < previous {
                return Err(ControlError::TimeWentBackwards { previous, now: time });
            }
        }
        let out = match self.params.law {
            ControlLaw::Rclf(p) => {
                let desired = clip_yield_force(rclf_force(&p, m), self.params.f_max);
                let yield_force = self.lag.update(time, desired)?;
                YieldForceOutput { desired_force: desired, yield_force }
            }
            ControlLaw::Constant(f0) => {
                let f = clip_yield_force(f0, self.params.f_max);
                YieldForceOutput { desired_force: f, yield_force: f }
            }
            ControlLaw::Off => YieldForceOutput::default(),
        };
        self.last_time = Some(time);
        Ok(out)
    }

    /// Back to the initial state (u_pf = 0, no previous stamp), e.g. for a new run.
    pub fn reset(&mut self) {
        self.lag.reset();
        self.last_time = None;
    }

    /// The validated parameters.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// Stamp of the last accepted step, if any.
    pub fn last_time(&self) -> Option<f64> {
        self.last_time
    }

    /// The lag's current output u_pf (for `Rclf`; the lag is idle for other laws).
    pub fn lag_output(&self) -> f64 {
        self.lag.output()
    }
}
