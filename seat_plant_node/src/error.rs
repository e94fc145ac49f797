//! Why a run did not complete, or completed and still failed.

/// A run that failed (the node exits 1 after it with `exit_after_run`).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// `output_dir` could not be written (before the run started).
    #[error("{0}")]
    Outputs(String),
    #[error("loop thread: {0}")]
    Spawn(#[source] std::io::Error),
    /// The loop's thread panicked: the node cannot run again.
    #[error("the plant loop thread died")]
    LoopThreadDied,
    /// The loop stopped with an error (its placeholder report says the run did not complete).
    #[error("{0}")]
    Loop(String),
    /// The run completed, and these make it a failure.
    #[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
    Failed(Vec<Failure>),
}

impl RunError {
    /// After this the node cannot run again.
    pub fn is_fatal(&self) -> bool {
        matches!(self, RunError::LoopThreadDied | RunError::Spawn(_))
    }
}

/// One reason a completed run failed.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// A recording or the report could not be written (named by path).
    #[error("{0}")]
    Output(String),
    /// Judged from the counters: the controller never answered, or too many periods on the fail-safe.
    #[error("{0}")]
    Judged(String),
    #[error("the run diverged: a measure is not finite (see the report); its numbers mean nothing")]
    Diverged,
    #[error("publish injury assessment: {0}")]
    Publish(String),
}
