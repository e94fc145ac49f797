//! The real-time loop thread's scheduling, as ros2_control's controller manager sets its own:
//! SCHED_FIFO at priority 50 and memory locked, where the OS allows it; where it does not
//! (no CAP_SYS_NICE, an RLIMIT_RTPRIO of 0, a container), the loop runs as it would have, and the
//! report says which it got.

/// ros2_control's controller manager default.
pub const PRIORITY: i32 = 50;

/// What the calling thread runs with, in words for the report.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct Scheduling {
    /// `SCHED_FIFO 50`, or `SCHED_OTHER` with the reason the real-time class was refused.
    pub class: String,
    /// `locked (on fault)`, or why not.
    pub memory: String,
}

/// Moves the calling thread to SCHED_FIFO at [`PRIORITY`] and locks the process's memory (pages
/// locked as they fault in, MCL_ONFAULT, so locking does not fault in every thread's whole stack);
/// each step falls back on its own. `wanted` false: asks for nothing.
pub fn enter(wanted: bool) -> Scheduling {
    if !wanted {
        return Scheduling {
            class: "SCHED_OTHER (realtime_scheduling false)".into(),
            memory: "not locked (realtime_scheduling false)".into(),
        };
    }
    enter_os()
}

#[cfg(target_os = "linux")]
fn enter_os() -> Scheduling {
    let param = libc::sched_param { sched_priority: PRIORITY };
    // SAFETY: plain syscalls on the calling thread with a valid, initialised argument.
    let r = unsafe { libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param) };
    let class = if r == 0 {
        format!("SCHED_FIFO {PRIORITY}")
    } else {
        format!("SCHED_OTHER (SCHED_FIFO {PRIORITY} refused: {})", std::io::Error::from_raw_os_error(r))
    };
    // SAFETY: no pointers; affects only how pages are kept resident.
    let m = unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE | libc::MCL_ONFAULT) };
    let memory = if m == 0 { "locked (on fault)".to_string() } else { format!("not locked: {}", std::io::Error::last_os_error()) };
    Scheduling { class, memory }
}

#[cfg(not(target_os = "linux"))]
fn enter_os() -> Scheduling {
    Scheduling { class: "SCHED_OTHER (real-time scheduling is implemented for Linux only)".into(), memory: "not locked".into() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn either_gets_the_class_or_says_why_not() {
        // Run on a thread of its own: the test harness's threads keep their class.
        let s = std::thread::spawn(|| enter(true)).join().unwrap();
        assert!(s.class == "SCHED_FIFO 50" || (s.class.starts_with("SCHED_OTHER (SCHED_FIFO 50 refused: ")), "{s:?}");
        assert!(s.memory == "locked (on fault)" || s.memory.starts_with("not locked: "), "{s:?}");
        assert_eq!(enter(false).class, "SCHED_OTHER (realtime_scheduling false)");
    }
}
