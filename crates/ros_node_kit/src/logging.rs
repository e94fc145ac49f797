//! Console logging from `--log-level`, and a rosout helper.
//!
//! Console logs go to stderr through tracing-subscriber (stdout stays free for a program's
//! data). `--log-level LEVEL` sets the default; `--log-level LOGGER:=LEVEL` sets one logger,
//! where the ROS logger name `rig2.talker` becomes the tracing target `rig2::talker`. Without
//! `--log-level`, `RUST_LOG` is honoured, else `info` (RustDDS and ros2-client at `warn`: their
//! INFO is every topic created and every match, rcl's default console shows neither). Lines are
//! formatted as rcl's console output: `[INFO] [1702345678.123456789] [seat_plant_node]: text`. `--disable-stdout-logs` installs no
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
        // The node's own rosout lines reach the console through ros2-client's `rosout` module.
        _ if args.external_lib_logs => {
            vec!["info".to_owned(), "rustdds=warn".to_owned(), "ros2_client=warn".to_owned(), "ros2_client::rosout=info".to_owned()]
        }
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
        .with_ansi(false)
        .event_format(RclFormat { node: logger_name(args) })
        .try_init()
        .map_err(|e| LoggingError::AlreadySet(e.to_string()))
}

/// The logger name rcl prints for this process: the node name (`-r __node:=`) or the program's.
fn logger_name(args: &RosArgs) -> String {
    let renamed = args.remaps.iter().rev().find_map(|r| match &r.kind {
        crate::args::RemapKind::NodeName(n) if r.node.is_none() => Some(n.clone()),
        _ => None,
    });
    renamed.unwrap_or_else(|| {
        std::env::args()
            .next()
            .and_then(|a| std::path::Path::new(&a).file_name().map(|f| f.to_string_lossy().into_owned()))
            .unwrap_or_default()
    })
}

/// rcl's console format: `[LEVEL] [seconds.nanoseconds] [logger]: message`, the logger being the
/// node for its own lines and the library (`rustdds`, `ros2_client`) for a library's.
struct RclFormat {
    node: String,
}

impl<S, N> tracing_subscriber::fmt::FormatEvent<S, N> for RclFormat
where
    S: tracing::Subscriber + for<'a> tracing_subscriber::registry::LookupSpan<'a>,
    N: for<'a> tracing_subscriber::fmt::FormatFields<'a> + 'static,
{
    fn format_event(
        &self,
        ctx: &tracing_subscriber::fmt::FmtContext<'_, S, N>,
        mut w: tracing_subscriber::fmt::format::Writer<'_>,
        event: &tracing::Event<'_>,
    ) -> std::fmt::Result {
        let m = event.metadata();
        let level = match *m.level() {
            tracing::Level::ERROR => "ERROR",
            tracing::Level::WARN => "WARN",
            tracing::Level::INFO => "INFO",
            tracing::Level::DEBUG | tracing::Level::TRACE => "DEBUG",
        };
        let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
        let mut text = String::new();
        ctx.field_format().format_fields(tracing_subscriber::fmt::format::Writer::new(&mut text), event)?;
        let crate_name = m.target().split("::").next().unwrap_or("");
        // A rosout line as ros2-client echoes it, `[rosout] (name) text`: the node's own line.
        let rosout = m
            .target()
            .starts_with("ros2_client::rosout")
            .then(|| text.strip_prefix("[rosout] ("))
            .flatten()
            .and_then(|r| r.split_once(") "));
        let (logger, text) = match rosout {
            Some((name, msg)) => (name, msg),
            None if matches!(crate_name, "rustdds" | "ros2_client" | "mio" | "tokio") => (crate_name, text.as_str()),
            None => (self.node.as_str(), text.as_str()),
        };
        writeln!(w, "[{level}] [{}.{:09}] [{logger}]: {text}", now.as_secs(), now.subsec_nanos())
    }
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
        assert_eq!(d(&["p"], None), "info,rustdds=warn,ros2_client=warn,ros2_client::rosout=info");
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
