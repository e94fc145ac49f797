//! The offline closed loop: the controller samples the seat at the start of every control
//! period and its filtered command is held over the period (zero-order hold).

use mr_control::{ControlLaw, Controller, ControllerParams, Measured, RclfParams};
use seat_config::{Config, ModelConfig};
use seat_sim::{DelayLine, ForceChange, RunError, RunResult, RunSpec, SeatSample, Simulation};

/// Whatever chooses the semi-active seat's F0 from a sample.
pub trait SeatController {
    /// (F0 to hold over the period starting at `sample`, the unfiltered desired force u_p).
    fn command(&mut self, sample: &SeatSample) -> Result<(f64, f64), RunError>;
}

/// The paper's controller (`mr_control`: law, clip to [0, F_max], lag τ), fed stamp times as the
/// DDS controller node gets them, so the node pair reproduces an offline run bit for bit.
pub struct RclfController(Controller);

impl RclfController {
    pub fn new(params: ControllerParams) -> Result<Self, RunError> {
        Controller::new(params).map(RclfController).map_err(|e| RunError::Control(e.to_string()))
    }

    /// The RCLF law with every parameter from the model (Eq. 30, F_max, τ).
    pub fn from_model(model: &ModelConfig) -> Result<Self, RunError> {
        Self::new(ControllerParams::from_model(model, ControlLaw::Rclf(RclfParams::from_model(model))))
    }
}

/// The controller's input x = [z1, ż1], w = [z0, ż0].
pub fn measured(s: &SeatSample) -> Measured {
    Measured {
        seat_position: s.seat_position,
        seat_velocity: s.seat_velocity,
        floor_position: s.floor.position,
        floor_velocity: s.floor.velocity,
    }
}

impl SeatController for RclfController {
    fn command(&mut self, s: &SeatSample) -> Result<(f64, f64), RunError> {
        let out = self.0.step(sim_time::stamp_seconds(s.time), &measured(s)).map_err(|e| RunError::Control(e.to_string()))?;
        Ok((out.yield_force, out.desired_force))
    }
}

/// Steps `spec` to its end; the semi-active seat asks `controller` every period, the passive
/// seats hold their own F0.
pub fn closed_loop(model: &ModelConfig, spec: RunSpec, controller: &mut dyn SeatController) -> Result<Simulation, RunError> {
    closed_loop_delayed(model, spec, controller, 0)
}

/// As [`closed_loop`], with the command answering the sample at step k taking effect at step
/// k + `delay_steps` (a transport delay between controller and damper; 0 = none).
pub fn closed_loop_delayed(
    model: &ModelConfig,
    spec: RunSpec,
    controller: &mut dyn SeatController,
    delay_steps: u64,
) -> Result<Simulation, RunError> {
    drive(Simulation::new(model, spec)?, controller, delay_steps)
}

/// As [`closed_loop_delayed`], on a simulation already made (e.g. given shared floor steps).
pub fn drive(mut sim: Simulation, controller: &mut dyn SeatController, delay_steps: u64) -> Result<Simulation, RunError> {
    let controlled = sim.spec().suspension.is_controlled();
    let mut line = DelayLine::default();
    // One buffer for every period's changes: nothing is allocated per step.
    let mut changes = Vec::with_capacity(4);
    while !sim.is_finished() {
        let first = sim.step_index();
        if controlled && delay_steps == 0 {
            // No delay: the command takes effect at the period's first step (what the line
            // would return, without its queue).
            let (f0, desired) = controller.command(&sim.sample_now())?;
            changes.clear();
            changes.push(ForceChange { step: 0, yield_force: f0, desired_force: desired });
        } else if controlled {
            let (f0, desired) = controller.command(&sim.sample_now())?;
            line.push(first + delay_steps, f0, desired);
            line.take_period_into(first, sim.steps_per_period(), &mut changes);
        } else {
            let f0 = sim.passive_yield_force();
            changes.clear();
            changes.push(ForceChange { step: 0, yield_force: f0, desired_force: f0 });
        }
        sim.advance_with_changes(&changes)?;
    }
    Ok(sim)
}

/// The closed loop with the paper's law, returning the finished simulation (its history).
pub fn offline_simulation(cfg: &Config, spec: RunSpec) -> Result<Simulation, RunError> {
    closed_loop(&cfg.model, spec, &mut RclfController::from_model(&cfg.model)?)
}

/// The closed loop with the paper's law and the run's measures.
pub fn offline_run(cfg: &Config, spec: RunSpec) -> Result<RunResult, RunError> {
    Ok(offline_simulation(cfg, spec)?.finish(&cfg.model))
}
