//! Clean exit: wait for SIGINT/SIGTERM, then tear down in the order RustDDS needs.
//!
//! The order (measured; see shared ROS2-NOTES): drop streams, publishers and subscriptions,
//! then the node, wait ~200 ms so RustDDS can send its "gone" messages, then drop the Context.
//! Otherwise RustDDS logs `Cannot remove Writer/Reader … Disconnected` and peers keep ghost
//! endpoints. [`close_node`] does exactly that:
//!
//! ```ignore
//! let mut stop = ShutdownSignal::install()?;          // before creating the node
//! let spinner = tokio::spawn(node.spinner()?.spin());
//! tokio::select! { _ = stop.recv() => {}, _ = work(&publisher) => {} }
//! close_node((publisher, subscription), node, Some(spinner), context).await;
//! ```

use std::time::Duration;

use tokio::signal::unix::{signal, Signal as UnixSignal, SignalKind};

/// Which signal ended the wait.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    Interrupt,
    Terminate,
}

/// SIGINT + SIGTERM handlers. Install early: until installed, SIGTERM kills the process
/// without any cleanup.
pub struct ShutdownSignal {
    int: UnixSignal,
    term: UnixSignal,
}

impl ShutdownSignal {
    /// Registers the handlers now (needs a running tokio runtime).
    pub fn install() -> std::io::Result<ShutdownSignal> {
        Ok(ShutdownSignal { int: signal(SignalKind::interrupt())?, term: signal(SignalKind::terminate())? })
    }

    /// Resolves on the next SIGINT or SIGTERM.
    pub async fn recv(&mut self) -> Signal {
        tokio::select! {
            _ = self.int.recv() => Signal::Interrupt,
            _ = self.term.recv() => Signal::Terminate,
        }
    }
}

/// Resolves on SIGINT or SIGTERM (installs the handlers on first poll; prefer
/// [`ShutdownSignal::install`] at start so an early SIGTERM is not lost).
pub async fn shutdown_signal() -> std::io::Result<Signal> {
    Ok(ShutdownSignal::install()?.recv().await)
}

/// How long RustDDS gets between dropping the node and dropping the Context.
pub const DRAIN: Duration = Duration::from_millis(200);

/// Tears a node down in the right order: `entities` (streams, publishers, subscriptions, in
/// a tuple if several) first, then the node (which stops its spinner), waits for the spinner
/// task (≤ 1 s), waits [`DRAIN`], and drops the Context last.
pub async fn close_node<E, R>(
    entities: E,
    node: ros2_client::Node,
    spinner: Option<tokio::task::JoinHandle<R>>,
    context: ros2_client::Context,
) {
    drop(entities);
    drop(node);
    if let Some(h) = spinner {
        // The spinner holds a Context clone; let it finish so the Context really goes away.
        if tokio::time::timeout(Duration::from_secs(1), h).await.is_err() {
            tracing::warn!("spinner did not stop within 1 s");
        }
    }
    tokio::time::sleep(DRAIN).await;
    drop(context);
}

/// Runs a node's spinner (parameter services, graph and /rosout bookkeeping) on a thread of
/// its own instead of on the caller's runtime: the spinner does blocking DDS work during
/// discovery, which otherwise stalls a current-thread control loop for tens of milliseconds
/// (measured: 30-60 ms stalls in a 1500-period lockstep run, every run). The handle works
/// with [`close_node`].
pub fn spawn_spinner(spinner: ros2_client::Spinner) -> tokio::task::JoinHandle<Result<(), String>> {
    tokio::task::spawn_blocking(move || {
        let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().map_err(|e| e.to_string())?;
        rt.block_on(spinner.spin()).map_err(|e| format!("{e:?}"))
    })
}
