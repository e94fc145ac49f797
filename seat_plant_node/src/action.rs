//! `~/run` (seat_msgs/action/Run): a run as a ROS 2 action, beside the `~/start_run` Trigger.
//!
//! A goal carries this run's scenario overrides and suspension, checked by the parameters' own
//! rules (one out of range rejects the goal; the reason goes to /rosout naming the parameter and
//! its range); the node's parameters are not changed. Feedback every 50 ms of wall time while it
//! runs; the result is the run's InjuryAssessment. A cancel stops the run at the next period
//! (it still reports, as on SIGINT) and ends the goal as cancelled. One run at a time: a goal
//! while a run is in progress or due is rejected, as `~/start_run` refuses one.

use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Duration;

use ros2_client::action::{AsyncActionServer, ExecutingGoalHandle, GoalEndStatus, NewGoalHandle};
use ros2_client::{NodeLoggingHandle, ParameterValue};
use ros_node_kit::{rosout, LogLevel};
use seat_config::Config;
use seat_msgs::action::{RunFeedback, RunGoal, RunResult};
use seat_msgs::InjuryAssessment;
use tokio::sync::oneshot;
use tokio::task::JoinHandle;

use crate::link::Progress;
use crate::params;
use crate::tasks::Flags;

type Server = AsyncActionServer<RunGoal, RunResult, RunFeedback>;
type Goal = ExecutingGoalHandle<RunGoal>;

/// Wall time between two feedback messages (~20 Hz).
const FEEDBACK_PERIOD: Duration = Duration::from_millis(50);

/// A run the action asked for, until the node's loop takes it.
pub struct ActionStart {
    pub overrides: Vec<(String, ParameterValue)>,
    pub done: oneshot::Sender<RunEnd>,
}

/// How an action's run ended: its assessment (None if it ended before one) and its failure.
pub struct RunEnd {
    pub assessment: Option<InjuryAssessment>,
    pub error: Option<String>,
}

/// The goal's overrides as parameters: an empty string or a zero keeps the node's own (zero is
/// outside every one of these parameters' ranges; a NaN is not zero, and is refused).
pub fn overrides(goal: &RunGoal) -> Vec<(String, ParameterValue)> {
    let strings = [
        (params::SUSPENSION.name, &goal.suspension),
        (params::SCENARIO.name, &goal.scenario),
        (params::PULSE_SHAPE.name, &goal.pulse_shape),
        (params::OCCUPANT.name, &goal.occupant),
    ];
    let numbers = [
        (params::SINK_RATE.name, goal.sink_rate),
        (params::SHOCK_DURATION.name, goal.shock_duration),
        (params::VIBRATION_FREQUENCY.name, goal.vibration_frequency),
        (params::VIBRATION_AMPLITUDE.name, goal.vibration_amplitude),
        (params::RUN_DURATION.name, goal.run_duration),
    ];
    let strings = strings.into_iter().filter(|(_, v)| !v.is_empty()).map(|(n, v)| (n.to_string(), ParameterValue::String(v.clone())));
    let numbers = numbers.into_iter().filter(|(_, v)| *v != 0.0).map(|(n, v)| (n.to_string(), ParameterValue::Double(v)));
    strings.chain(numbers).collect()
}

/// The node's parameters with `overrides` in place of their namesakes.
pub fn merged(params: &[(String, ParameterValue)], overrides: &[(String, ParameterValue)]) -> Vec<(String, ParameterValue)> {
    let mut p = params.to_vec();
    for (name, value) in overrides {
        match p.iter_mut().find(|(n, _)| n == name) {
            Some(slot) => slot.1 = value.clone(),
            None => p.push((name.clone(), value.clone())),
        }
    }
    p
}

/// What the action task needs of the node.
pub struct ActionNode {
    pub flags: Flags,
    pub store: seat_node::ParameterStore,
    pub base: Config,
    pub progress: Progress,
    pub log: NodeLoggingHandle,
}

/// The `<node>/run` action server, answering each request in its own service mapping (as the
/// parameter services).
fn create(node: &mut ros2_client::Node) -> Result<Server, String> {
    let fqn = node.fully_qualified_name();
    let name = ros2_client::Name::new(&fqn, "run").map_err(|e| format!("run action name: {e:?}"))?;
    let mapping = ros2_client::ServiceMapping::from_rmw_implementation(std::env::var("RMW_IMPLEMENTATION").ok().as_deref());
    let server = node
        .create_action_server(mapping, &name, &seat_msgs::action::run_action_type_name(), qos())
        .map_err(|e| format!("run action: {e:?}"))?;
    Ok(AsyncActionServer::new(server))
}

/// rcl_action's defaults (the table in `seat_msgs::qos`).
fn qos() -> ros2_client::action::ActionServerQosPolicies {
    use seat_msgs::qos::{ACTION_SERVICES, ACTION_STATUS};
    ros2_client::action::ActionServerQosPolicies {
        goal_service: ACTION_SERVICES,
        result_service: ACTION_SERVICES,
        cancel_service: ACTION_SERVICES,
        feedback_publisher: ACTION_SERVICES,
        status_publisher: ACTION_STATUS,
    }
}

/// The action's task: goals and cancels as they come; each accepted goal's run is watched by a
/// task of its own (feedback, then the result).
pub fn spawn(node: &mut ros2_client::Node, a: ActionNode) -> Result<JoinHandle<()>, String> {
    let server = Arc::new(create(node)?);
    Ok(tokio::spawn(async move {
        let mut current: Option<(Goal, JoinHandle<()>)> = None;
        loop {
            tokio::select! {
                goal = server.receive_new_goal() => match goal {
                    Ok(handle) => {
                        if let Some(started) = a.consider(&server, handle).await {
                            // A goal whose result nobody asked for holds the result reader: let it go.
                            if let Some((_, old)) = current.replace(started) { old.abort(); }
                        }
                    }
                    Err(_) => tokio::time::sleep(Duration::from_millis(1)).await,
                },
                cancel = server.receive_cancel_request() => match cancel {
                    Ok(c) => {
                        let goal = current.as_ref().map(|(g, _)| g.goal_id()).filter(|g| c.contains_goal(g));
                        if goal.is_some() {
                            a.flags.cancelled.store(true, Ordering::SeqCst);
                            a.flags.run_stop.store(true, Ordering::SeqCst);
                        }
                        let _ = server.respond_to_cancel_requests(&c, goal.into_iter()).await;
                    }
                    Err(_) => tokio::time::sleep(Duration::from_millis(1)).await,
                },
            }
        }
    }))
}

impl ActionNode {
    /// Accepts the goal (and hands its run to the node's loop) or rejects it, saying why.
    async fn consider(&self, server: &Arc<Server>, handle: NewGoalHandle<RunGoal>) -> Option<(Goal, JoinHandle<()>)> {
        let goal = server.get_new_goal(handle.clone()).unwrap_or_default();
        let overrides = overrides(&goal);
        if let Err(why) = self.refusal(&overrides) {
            rosout(&self.log, LogLevel::Warn, &format!("run goal rejected: {why}"));
            let _ = server.reject_goal(handle).await;
            return None;
        }
        let accepted = server.accept_goal(handle).await.ok()?;
        let executing = server.start_executing_goal(accepted).await.ok()?;
        let (done, end) = oneshot::channel();
        self.flags.cancelled.store(false, Ordering::SeqCst);
        *self.flags.action.lock().unwrap() = Some(ActionStart { overrides, done });
        self.store.notify.notify_one();
        let watch = tokio::spawn(watch(server.clone(), executing.clone(), end, self.progress.clone(), self.flags.clone()));
        Some((executing, watch))
    }

    /// Why a goal cannot run now: a run in progress or due, or an override out of range.
    fn refusal(&self, overrides: &[(String, ParameterValue)]) -> Result<(), String> {
        let f = &self.flags;
        if f.running.load(Ordering::SeqCst) || f.start_by_service.load(Ordering::SeqCst) || f.action.lock().unwrap().is_some() {
            return Err("a run is in progress: the next one can start when it ends".into());
        }
        crate::settings::run_settings(&self.base, &merged(&self.store.snapshot(), overrides)).map(|_| ()).map_err(|e| e.to_string())
    }
}

/// One goal's run: feedback until it ends, then the result with its end status.
async fn watch(server: Arc<Server>, goal: Goal, mut end: oneshot::Receiver<RunEnd>, progress: Progress, flags: Flags) {
    let mut tick = tokio::time::interval(FEEDBACK_PERIOD);
    let end = loop {
        tokio::select! {
            e = &mut end => break e.ok(),
            _ = tick.tick() => {
                let p = *progress.lock().unwrap();
                if let Some(p) = p {
                    let f = RunFeedback { sim_time: p.sim_time, stroke: p.stroke, peak_seat_deceleration: p.peak_seat_deceleration.max(0.0) };
                    let _ = server.publish_feedback(goal.clone(), f).await;
                }
            }
        }
    };
    let (status, result) = outcome(end, flags.cancelled.load(Ordering::SeqCst));
    let _ = server.send_result_response(goal, status, result).await;
}

/// The goal's end status and result: cancelled when a cancel stopped it, aborted when it failed
/// or never ran (the node stopping first).
fn outcome(end: Option<RunEnd>, cancelled: bool) -> (GoalEndStatus, RunResult) {
    let Some(end) = end else {
        return (GoalEndStatus::Aborted, RunResult { message: "the node stopped before the run ended".into(), ..Default::default() });
    };
    let assessment = end.assessment.unwrap_or_default();
    let at = assessment.header.stamp.to_nanos() as f64 * 1e-9;
    match (cancelled, end.error) {
        (true, _) => (GoalEndStatus::Canceled, RunResult { assessment, message: format!("cancelled at sim time {at} s") }),
        (false, Some(e)) => (GoalEndStatus::Aborted, RunResult { assessment, message: format!("run failed: {e}") }),
        (false, None) => (GoalEndStatus::Succeeded, RunResult { assessment, message: String::new() }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_strings_and_zeros_keep_the_parameters_and_the_rest_override() {
        let goal = RunGoal { suspension: "passive-mr".into(), sink_rate: 8.0, run_duration: -0.0, ..Default::default() };
        let o = overrides(&goal);
        assert_eq!(
            o,
            vec![("suspension".into(), ParameterValue::String("passive-mr".into())), ("sink_rate".into(), ParameterValue::Double(8.0))]
        );
        let nan = overrides(&RunGoal { shock_duration: f64::NAN, ..Default::default() });
        assert!(matches!(nan.as_slice(), [(n, ParameterValue::Double(v))] if n == "shock_duration" && v.is_nan()), "{nan:?}");
    }

    #[test]
    fn overrides_replace_their_namesakes_only() {
        let p =
            vec![("sink_rate".to_string(), ParameterValue::Double(6.71)), ("mode".to_string(), ParameterValue::String("lockstep".into()))];
        let m = merged(&p, &[("sink_rate".into(), ParameterValue::Double(5.0))]);
        assert_eq!(
            m,
            vec![("sink_rate".to_string(), ParameterValue::Double(5.0)), ("mode".to_string(), ParameterValue::String("lockstep".into()))]
        );
    }

    #[test]
    fn the_end_status_says_cancelled_failed_or_succeeded() {
        let ok = || Some(RunEnd { assessment: Some(InjuryAssessment { sink_rate: 6.71, ..Default::default() }), error: None });
        let (s, r) = outcome(ok(), false);
        assert_eq!((s, r.assessment.sink_rate, r.message.as_str()), (GoalEndStatus::Succeeded, 6.71, ""));
        assert_eq!(outcome(ok(), true).0, GoalEndStatus::Canceled);
        let failed = outcome(Some(RunEnd { assessment: None, error: Some("disk full".into()) }), false);
        assert_eq!(failed.0, GoalEndStatus::Aborted);
        assert!(failed.1.message.contains("disk full"), "{}", failed.1.message);
        assert_eq!(outcome(None, false).0, GoalEndStatus::Aborted);
    }
}
