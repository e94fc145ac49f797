//! The complete yield-force controller: law → clip → lag (Eqs. 22-24, 30, 32).

use serde::{Deserialize, Serialize};

use crate::{
    clip_yield_force, groundhook_force, rclf_force, skyhook_force, soft_landing_force, ControlError, FirstOrderLag, GroundhookParams,
    Measured, RclfParams, SkyhookParams, SoftLandingParams,
};

/// Which yield-force law drives the MR damper (the paper's cases 2 and 3, off, and the
/// reference laws of [`crate::skyhook`], [`crate::groundhook`] and [`crate::soft_landing`]).
///
/// Serialised internally tagged by `type` with snake_case names:
/// `{ type = "rclf", k1 = 22600.0, ... }` (missing RCLF fields take the paper's
/// defaults), `{ type = "constant", force = 1500.0 }`, `{ type = "off" }`,
/// `{ type = "skyhook", c_sky = 2631.5 }`, `{ type = "groundhook", on_force = 1500.0 }`,
/// `{ type = "soft_landing", margin = 0.9, ... }` (missing fields take the defaults of the
/// default model; unknown fields are errors).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "ControlLawRepr", into = "ControlLawRepr")]
pub enum ControlLaw {
    /// Semi-active MR seat: the RCLF law of Eqs. 22-30.
    Rclf(RclfParams),
    /// Passive MR seat: constant yield force F0, N, in [0, f_max].
    Constant(f64),
    /// Coil off: F0 = 0.
    Off,
    /// Continuous semi-active skyhook (Karnopp et al. 1974), [`crate::skyhook`].
    Skyhook(SkyhookParams),
    /// On-off groundhook, [`crate::groundhook`].
    Groundhook(GroundhookParams),
    /// Constant-deceleration stroking ideal, [`crate::soft_landing`].
    SoftLanding(SoftLandingParams),
}

/// Which law, without its parameters: the `law` a user names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawKind {
    Rclf,
    Constant,
    Off,
    Skyhook,
    Groundhook,
    SoftLanding,
}

impl seat_config::Choice for LawKind {
    const ALL: &'static [Self] =
        &[LawKind::Rclf, LawKind::Constant, LawKind::Off, LawKind::Skyhook, LawKind::Groundhook, LawKind::SoftLanding];
    fn name(self) -> &'static str {
        match self {
            LawKind::Rclf => "rclf",
            LawKind::Constant => "constant",
            LawKind::Off => "off",
            LawKind::Skyhook => "skyhook",
            LawKind::Groundhook => "groundhook",
            LawKind::SoftLanding => "soft_landing",
        }
    }
}
seat_config::choice_from_str!(LawKind);

impl ControlLaw {
    /// Every law's name, as [`ControlLaw::name`] gives it and [`ControlLaw::from_name`] takes it
    /// (the names of [`LawKind`], in its order: tested).
    pub const NAMES: [&'static str; 6] = ["rclf", "constant", "off", "skyhook", "groundhook", "soft_landing"];

    /// The law's kind.
    pub fn kind(&self) -> LawKind {
        match self {
            ControlLaw::Rclf(_) => LawKind::Rclf,
            ControlLaw::Constant(_) => LawKind::Constant,
            ControlLaw::Off => LawKind::Off,
            ControlLaw::Skyhook(_) => LawKind::Skyhook,
            ControlLaw::Groundhook(_) => LawKind::Groundhook,
            ControlLaw::SoftLanding(_) => LawKind::SoftLanding,
        }
    }

    /// The law's name (its serde `type`): one of [`ControlLaw::NAMES`].
    pub fn name(&self) -> &'static str {
        seat_config::Choice::name(self.kind())
    }

    /// The law called `name` (exactly as in [`ControlLaw::NAMES`]) with its defaults from `cfg`.
    /// None for an unknown name.
    pub fn from_name(name: &str, cfg: &seat_config::ModelConfig) -> Option<ControlLaw> {
        name.parse().ok().map(|kind| ControlLaw::of_kind(kind, cfg))
    }

    /// The law of `kind` with its defaults from `cfg`: each parameter struct's `from_model`, and
    /// for `constant` the passive MR seat's `mr_damper.passive_yield_force`.
    pub fn of_kind(kind: LawKind, cfg: &seat_config::ModelConfig) -> ControlLaw {
        match kind {
            LawKind::Rclf => ControlLaw::Rclf(RclfParams::from_model(cfg)),
            LawKind::Constant => ControlLaw::Constant(cfg.mr_damper.passive_yield_force),
            LawKind::Off => ControlLaw::Off,
            LawKind::Skyhook => ControlLaw::Skyhook(SkyhookParams::from_model(cfg)),
            LawKind::Groundhook => ControlLaw::Groundhook(GroundhookParams::from_model(cfg)),
            LawKind::SoftLanding => ControlLaw::SoftLanding(SoftLandingParams::from_model(cfg)),
        }
    }
}

impl Default for ControlLaw {
    fn default() -> Self {
        ControlLaw::Rclf(RclfParams::default())
    }
}

#[derive(Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
enum ControlLawRepr {
    Rclf(RclfParams),
    Constant(ConstantForce),
    Off,
    Skyhook(SkyhookParams),
    Groundhook(GroundhookParams),
    SoftLanding(SoftLandingParams),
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
            ControlLawRepr::Skyhook(p) => ControlLaw::Skyhook(p),
            ControlLawRepr::Groundhook(p) => ControlLaw::Groundhook(p),
            ControlLawRepr::SoftLanding(p) => ControlLaw::SoftLanding(p),
        }
    }
}

impl From<ControlLaw> for ControlLawRepr {
    fn from(l: ControlLaw) -> Self {
        match l {
            ControlLaw::Rclf(p) => ControlLawRepr::Rclf(p),
            ControlLaw::Constant(force) => ControlLawRepr::Constant(ConstantForce { force }),
            ControlLaw::Off => ControlLawRepr::Off,
            ControlLaw::Skyhook(p) => ControlLawRepr::Skyhook(p),
            ControlLaw::Groundhook(p) => ControlLawRepr::Groundhook(p),
            ControlLaw::SoftLanding(p) => ControlLawRepr::SoftLanding(p),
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
            ControlLaw::Skyhook(p) => p.validate(),
            ControlLaw::Groundhook(p) => p.validate(self.f_max),
            ControlLaw::SoftLanding(p) => p.validate(),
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
    /// previous accepted step; on error nothing changes). Then, for the feedback laws (`Rclf`,
    /// `Skyhook`, `Groundhook`, `SoftLanding`), `desired = clip(u(m), 0, f_max)` with u the law's
    /// unclipped force, and `yield = lag.update(time, desired)`:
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
        let f_max = self.params.f_max;
        let out = match self.params.law {
            ControlLaw::Rclf(p) => self.feedback(time, rclf_force(&p, m))?,
            ControlLaw::Skyhook(p) => self.feedback(time, skyhook_force(&p, m))?,
            ControlLaw::Groundhook(p) => self.feedback(time, groundhook_force(&p, f_max, m))?,
            ControlLaw::SoftLanding(p) => self.feedback(time, soft_landing_force(&p, m))?,
            ControlLaw::Constant(f0) => {
                let f = clip_yield_force(f0, f_max);
                YieldForceOutput { desired_force: f, yield_force: f }
            }
            ControlLaw::Off => YieldForceOutput::default(),
        };
        self.last_time = Some(time);
        Ok(out)
    }

    /// A feedback law's unclipped force `u` → clip → lag.
    fn feedback(&mut self, time: f64, u: f64) -> Result<YieldForceOutput, ControlError> {
        let desired = clip_yield_force(u, self.params.f_max);
        let yield_force = self.lag.update(time, desired)?;
        Ok(YieldForceOutput { desired_force: desired, yield_force })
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

    /// The lag's current output u_pf (for the feedback laws; the lag is idle for `Constant` and `Off`).
    pub fn lag_output(&self) -> f64 {
        self.lag.output()
    }
}
