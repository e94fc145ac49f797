//! No allocation per step: a run's allocations do not grow with its length (counted by a global
//! allocator). The sweep's and the comparison's runs (`Recording::Measures`: HIC stream, DRI,
//! peaks, the closed loop's force changes) and the vibration study's (`Recording::Rms`). One test
//! in this binary, so no other test allocates while it counts.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use seat_config::Config;
use seat_sim::{Recording, RunSpec, Suspension};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded to the system allocator unchanged; only a counter is added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract for `alloc`, passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract for `dealloc`, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract for `realloc`, passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    f();
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

#[test]
fn a_longer_run_allocates_no_more() {
    for s in Suspension::ALL {
        // Crash runs of 0.3 s and 0.9 s (3000 and 9000 steps), measures only.
        let crash = |run_duration: f64| {
            let mut cfg = Config::default();
            cfg.scenario.crash.run_duration = run_duration;
            allocations(|| {
                let mut spec = RunSpec::crash(&cfg, s, 8.0, 0.03);
                spec.recording = Recording::Measures;
                let r = seat_studies::offline_run(&cfg, spec).unwrap();
                assert!(r.measures.is_finite());
            })
        };
        let (short, long) = (crash(0.3), crash(0.9));
        eprintln!("{s:?} crash: {short} allocations for 3000 steps, {long} for 9000");
        assert!(long <= short + 4, "{s:?}: {short} allocations at 0.3 s, {long} at 0.9 s");
        // Vibration at 5 Hz over 4 and 40 measured cycles (36,000 more steps).
        let vibration = |cycles: u32| {
            let mut cfg = Config::default();
            cfg.scenario.vibration.measure_cycles = cycles;
            allocations(|| {
                seat_studies::studies::vibration_point(&cfg, s, 5.0).unwrap();
            })
        };
        let (short, long) = (vibration(4), vibration(40));
        eprintln!("{s:?} vibration: {short} allocations for 4 cycles, {long} for 40");
        assert!(long <= short + 4, "{s:?}: {short} allocations over 4 cycles, {long} over 40");
    }
}
