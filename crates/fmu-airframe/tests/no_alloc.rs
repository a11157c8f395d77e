//! `AirframeFmu::do_step` does not allocate: counted with a wrapping global allocator (the
//! only unsafe code of the crate's tests, needed to implement `GlobalAlloc`; it forwards to the
//! system allocator and counts only on the thread that switched counting on).
#![allow(unsafe_code)]

use build_fmu::{CoSimModel, InstantiateContext, Log, Values, check_table};
use fmu_airframe::AirframeFmu;
use fmu_airframe::fmu::resources_dir_of_workspace;
use fmu_airframe::variables::{VARIABLES, ivr, vr};

/// A freshly instantiated FMU and its value store at the start values.
fn fresh() -> (AirframeFmu, Values) {
    let ctx = InstantiateContext {
        instance_name: "t".into(),
        resources: Some(resources_dir_of_workspace()),
    };
    let sizes = check_table(VARIABLES).unwrap();
    let values = Values::from_table(VARIABLES, sizes);
    (AirframeFmu::instantiate(&ctx).unwrap(), values)
}

/// Counts allocations made on threads that switched counting on.
struct Counting;
thread_local! {
    static COUNT: std::cell::Cell<Option<usize>> = const { std::cell::Cell::new(None) };
}
// SAFETY: forwards every call unchanged to `System`, only counting allocations.
unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: std::alloc::Layout) -> *mut u8 {
        let _ = COUNT.try_with(|c| c.set(c.get().map(|n| n + 1)));
        // SAFETY: same contract as the caller's.
        unsafe { std::alloc::System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: std::alloc::Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { std::alloc::System.dealloc(p, l) }
    }
}
#[global_allocator]
static ALLOC: Counting = Counting;

#[test]
fn do_step_does_not_allocate() {
    for mode in [1, 2, 3] {
        let (mut m, mut v) = fresh();
        v.int[ivr::INIT_MODE as usize] = mode;
        let mut log = Log::default();
        m.exit_initialization(&mut v, 0.0, &mut log).unwrap();
        v.real[vr::GEAR_FZ as usize] = -1000.0;
        v.real[vr::WIND_E as usize] = 5.0;
        let mut t = 0.0;
        for k in 0..100 {
            let logged = log.len();
            COUNT.with(|c| c.set(Some(0)));
            m.do_step(&mut v, t, 0.02, &mut log).unwrap();
            let n = COUNT.with(|c| c.replace(None)).unwrap();
            t += 0.02;
            // The one exception: a step that writes a notice (a table clamped for the
            // first time in the run) formats it.
            if log.len() == logged {
                assert_eq!(n, 0, "init.mode {mode}: {n} allocations in step {k}");
            }
        }
    }
}

/// The exception above is rare: a run that clamps its tables on every step (the aircraft
/// at rest on the runway with no gear to hold it falls, and its angle of attack leaves the
/// tables) allocates only on the steps that report a term for the first time, and reports
/// each term once.
#[test]
fn clamping_notices_are_the_only_allocations_and_come_once_per_term() {
    let (mut m, mut v) = fresh();
    v.int[ivr::INIT_MODE as usize] = 2;
    let mut log = Log::default();
    m.exit_initialization(&mut v, 0.0, &mut log).unwrap();
    let before = log.len();
    let (mut t, mut notices, mut silent_clamping_steps) = (0.0, 0, 0);
    for _ in 0..300 {
        let logged = log.len();
        let clamps = fmu_airframe::table::clamp_count();
        COUNT.with(|c| c.set(Some(0)));
        m.do_step(&mut v, t, 0.02, &mut log).unwrap();
        let n = COUNT.with(|c| c.replace(None)).unwrap();
        t += 0.02;
        if n > 0 {
            assert!(log.len() > logged, "{n} allocations without a notice");
        }
        if log.len() == logged && fmu_airframe::table::clamp_count() != clamps {
            silent_clamping_steps += 1;
        }
        notices += log.len() - logged;
    }
    let texts: Vec<&str> = log.messages().skip(before).map(|(_, m)| m).collect();
    assert!(notices > 0, "nothing clamped: {texts:?}");
    // The tables went on clamping after their terms were reported, without a notice or
    // an allocation.
    assert!(silent_clamping_steps > 100, "{silent_clamping_steps}");
    assert!(
        log.messages()
            .skip(before)
            .all(|(level, _)| level == build_fmu::LogLevel::Warning)
    );
    let mut terms: Vec<&str> = texts
        .iter()
        .filter_map(|m| m.strip_prefix("aerodynamic table "))
        .map(|m| m.split(' ').next().unwrap_or(""))
        .collect();
    assert_eq!(terms.len(), notices, "{texts:?}");
    terms.sort();
    terms.dedup();
    assert_eq!(terms.len(), notices, "a term reported twice: {texts:?}");
}
