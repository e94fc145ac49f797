//! Console logging from `--log-level`, and a rosout helper.
//!
//! Console logs go to stderr through tracing-subscriber (stdout stays free for a program's
//! data). `--log-level LEVEL` sets the default; `--log-level LOGGER:=LEVEL` sets one logger,
//! where the ROS logger name `rig2.talker` becomes the tracing target `rig2::talker`. Without
//! `--log-level`, `RUST_LOG` is honoured, else `info` (RustDDS at `warn`). `--disable-stdout-logs` installs no
//! console output; `--disable-external-lib-logs` silences RustDDS (the "rmw" of this stack).
//! Rosout is the node's own: `NodeOptions::enable_rosout(args.rosout_logs)` (see
//! [`crate::node_options`]) and then [`rosout`] or ros2-client's `rosout!` macro.

use tracing_subscriber::EnvFilter;

use crate::args::{LogLevel, RosArgs};

#[derive(Debug, thiserror::Error)]
pub enum LoggingError {
    #[error("--log-level: bad logger filter `{directive}`: {why}")]
    Filter { directive: String, why: String },
    #[error("logging already initialised: {0}")]
    AlreadySet(String),
}

fn tracing_level(l: LogLevel) -> &'static str {
    match l {
        LogLevel::Debug => "debug",
        LogLevel::Info => "info",
        LogLevel::Warn => "warn",
        // tracing has no FATAL; ERROR is the closest.
        LogLevel::Error | LogLevel::Fatal => "error",
    }
}

/// The tracing filter directives `args` ask for (exposed for tests and for custom setups).
pub fn filter_directives(args: &RosArgs, rust_log: Option<&str>) -> String {
    let mut parts: Vec<String> = match (args.log_level, rust_log) {
        (Some(l), _) => vec![tracing_level(l).to_owned()],
        (None, Some(r)) if !r.trim().is_empty() => vec![r.trim().to_owned()],
        // RustDDS logs every match and locator change at INFO; keep the default console usable.
        _ if args.external_lib_logs => vec!["info".to_owned(), "rustdds=warn".to_owned()],
        _ => vec!["info".to_owned()],
    };
    if !args.external_lib_logs {
        parts.push("rustdds=off".to_owned());
    }
    for (logger, level) in &args.logger_levels {
        parts.push(format!("{}={}", logger.replace('.', "::"), tracing_level(*level)));
    }
    parts.join(",")
}

/// Installs the global tracing subscriber (stderr) for the levels in `args`.
pub fn init_logging(args: &RosArgs) -> Result<(), LoggingError> {
    if !args.stdout_logs {
        return Ok(());
    }
    let directives = filter_directives(args, std::env::var("RUST_LOG").ok().as_deref());
    let filter = EnvFilter::try_new(&directives).map_err(|e| LoggingError::Filter { directive: directives.clone(), why: e.to_string() })?;
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .try_init()
        .map_err(|e| LoggingError::AlreadySet(e.to_string()))
}

/// Publishes `msg` on /rosout (if the node has rosout enabled) and logs it to the console,
/// with the caller's file and line. Works with `&Node` and with `node.logging_handle()`.
#[track_caller]
pub fn rosout(node: &impl ros2_client::RosoutRaw, level: LogLevel, msg: &str) {
    use ros2_client::ros2::LogLevel as L;
    let lvl = match level {
        LogLevel::Debug => L::Debug,
        LogLevel::Info => L::Info,
        LogLevel::Warn => L::Warn,
        LogLevel::Error => L::Error,
        LogLevel::Fatal => L::Fatal,
    };
    let at = std::panic::Location::caller();
    node.rosout_raw(ros2_client::builtin_interfaces::Time::now(), lvl, node.base_name(), msg, at.file(), "<unknown>", at.line());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(argv: &[&str], rust_log: Option<&str>) -> String {
        let (a, _) = RosArgs::parse(argv.iter().copied()).unwrap();
        filter_directives(&a, rust_log)
    }

    #[test]
    fn directives() {
        assert_eq!(d(&["p"], None), "info,rustdds=warn");
        assert_eq!(d(&["p"], Some("debug,x=trace")), "debug,x=trace");
        assert_eq!(d(&["p", "--ros-args", "--log-level", "WARN"], Some("debug")), "warn");
        assert_eq!(d(&["p", "--ros-args", "--log-level", "fatal"], None), "error");
        assert_eq!(
            d(&["p", "--ros-args", "--log-level", "rig2.talker:=debug", "--disable-external-lib-logs"], None),
            "info,rustdds=off,rig2::talker=debug"
        );
        EnvFilter::try_new(d(&["p", "--ros-args", "--log-level", "a.b:=error"], None)).unwrap();
    }
}
