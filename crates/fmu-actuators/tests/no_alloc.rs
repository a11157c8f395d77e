//! `ActuatorSystem::step` does not allocate: counted with a wrapping global
//! allocator (the only unsafe code of the crate's tests, needed to implement
//! `GlobalAlloc`; it forwards to the system allocator). Only allocations of
//! the thread under test while it counts are counted: the test harness's own
//! threads allocate at any time (a process-wide count failed intermittently:
//! 4 allocations of the harness in a quarter to half of the runs).
#![allow(unsafe_code)]

use fmu_actuators::{ActuatorConfig, ActuatorSystem, ForceFightCase, Inputs};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// This thread's allocations are counted (const-initialised, no destructor:
    /// reading it never allocates).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    /// Allocations of this thread while counting.
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

/// Allocations of this thread while `f` runs.
fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCS.with(Cell::get);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCS.with(Cell::get) - before
}

// SAFETY: forwards every call unchanged to `System`, only counting allocations.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.try_with(Cell::get).unwrap_or(false) {
            let _ = ALLOCS.try_with(|n| n.set(n.get() + 1));
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn step_does_not_allocate() {
    for case in [ForceFightCase::TimeDelay, ForceFightCase::RunawayDown] {
        let mut cfg = ActuatorConfig::load_default().unwrap();
        cfg.force_fight.case = case;
        let mut sys = ActuatorSystem::new(&cfg);
        let mut u = Inputs {
            qbar: 4000.0,
            ..Default::default()
        };
        let n = allocations_in(|| {
            for k in 0..200 {
                u.cmd[3] = 0.05 * (k as f64 * 0.05).sin();
                u.cmd[0] = 0.02;
                sys.step(&u, 0.01);
            }
        });
        assert_eq!(n, 0, "{case:?}");
    }
}

#[test]
fn the_counter_sees_an_allocation() {
    // The counting allocator itself works: a Vec on the counting thread counts.
    let n = allocations_in(|| drop(std::hint::black_box(Vec::<u64>::with_capacity(16))));
    assert_eq!(n, 1);
}
