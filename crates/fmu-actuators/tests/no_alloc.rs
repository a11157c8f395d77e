//! `ActuatorSystem::step` does not allocate: counted with a wrapping global
//! allocator (the only unsafe code of the crate's tests, needed to implement
//! `GlobalAlloc`; it forwards to the system allocator).
#![allow(unsafe_code)]

use fmu_actuators::{ActuatorConfig, ActuatorSystem, ForceFightCase, Inputs};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards every call unchanged to `System`, only counting allocations.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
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
        let before = ALLOCS.load(Ordering::SeqCst);
        for k in 0..200 {
            u.cmd[3] = 0.05 * (k as f64 * 0.05).sin();
            u.cmd[0] = 0.02;
            sys.step(&u, 0.01);
        }
        assert_eq!(ALLOCS.load(Ordering::SeqCst), before, "{case:?}");
    }
}
