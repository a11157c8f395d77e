//! Long runs and determinism of the four-FMU aircraft system (issue 8, docs/robustness.md):
//! - the same scenario run back to back in one process (each run resets the instances with
//!   `fmi2Reset`) gives bit-identical series, and the process memory stays flat;
//! - two simulations of the same scenario on two threads at once (each with its own FMU
//!   instances loaded from the same shared libraries) give the series of a run alone, bit for
//!   bit.
//!
//! Needs the packaged FMUs (`cargo xtask package`; `cargo xtask test` packages first). The full
//! figure of the issue, 20 gate-to-gate city-pair missions in one process, is `cargo xtask soak`'s
//! job; here the rejected take-off (38.6 s of flight, all four FMUs active, ground contact) runs
//! 20 times and the autoland on two threads.

use std::path::{Path, PathBuf};

use master::{RunOptions, Scenario, Simulation, TimeSeries};

/// The tests of this file run one at a time: the memory test reads the process RSS, which
/// the other test's simulations would inflate.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn root() -> PathBuf {
    tests::workspace_root()
}

fn scenario(name: &str) -> Scenario {
    for fmu in ["Airframe", "FlightControl", "Actuators", "LandingGear"] {
        assert!(
            tests::packaged(fmu).is_some(),
            "{fmu}.fmu is not packaged: run `cargo xtask package` first"
        );
    }
    Scenario::load(root().join(format!("scenarios/{name}.toml"))).unwrap_or_else(|e| panic!("{e}"))
}

fn quiet() -> RunOptions {
    RunOptions {
        progress: Some(false),
        ..Default::default()
    }
}

/// Every time and value of `a` and `b` equal bit for bit (NaN patterns included).
fn assert_bit_identical(a: &TimeSeries, b: &TimeSeries, what: &str) {
    assert_eq!(a.columns, b.columns, "{what}: columns");
    assert_eq!(a.time.len(), b.time.len(), "{what}: rows");
    for (i, (x, y)) in a.time.iter().zip(&b.time).enumerate() {
        assert_eq!(x.to_bits(), y.to_bits(), "{what}: time of row {i}");
    }
    let n = a.columns.len();
    for (k, (x, y)) in a.data.iter().zip(&b.data).enumerate() {
        assert_eq!(
            x.to_bits(),
            y.to_bits(),
            "{what}: row {} column {} ({x} vs {y})",
            k / n,
            a.columns[k % n]
        );
    }
}

/// Resident set size of this process (kB), from /proc/self/status.
/// Resident memory of this process (kB). Panics where it cannot be read: a 0 would make the
/// "memory stays flat" check pass whatever happens.
fn rss_kb() -> u64 {
    let s = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    s.lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .expect("VmRSS in /proc/self/status")
}

fn work(tag: &str) -> (PathBuf, PathBuf) {
    let base = root().join("target/master-work/test-determinism").join(tag);
    (base.join("work"), base.join("out"))
}

#[test]
fn back_to_back_runs_are_bit_identical_and_memory_stays_flat() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    // With the two EMAs, so that every FMU's largest state is reset and re-run.
    let sc = rto_with_emas();
    let (w, out) = work("rto-20");
    let mut sim = Simulation::new(&sc, &w).unwrap_or_else(|e| panic!("{e}"));
    let first = sim.run(&out, &quiet()).unwrap_or_else(|e| panic!("{e}"));
    assert!(first.series.time.len() > 100, "the RTO recorded too little");
    let mut rss_after_second = 0;
    for k in 2..=20 {
        let r = sim
            .run(&out, &quiet())
            .unwrap_or_else(|e| panic!("run {k}: {e}"));
        assert_eq!(r.status, first.status, "run {k}: status");
        assert_bit_identical(&first.series, &r.series, &format!("run {k}"));
        if k == 2 {
            rss_after_second = rss_kb();
        }
        if std::env::var_os("DETERMINISM_RSS").is_some() {
            println!("run {k}: RSS {} kB", rss_kb());
        }
    }
    let rss_end = rss_kb();
    println!("RSS after run 2: {rss_after_second} kB, after run 20: {rss_end} kB");
    // 18 more runs of 1,934 macro steps: any per-run leak of the FMUs or the master would
    // show; allow 2 MB for allocator noise.
    assert!(
        rss_end <= rss_after_second + 2048,
        "memory grew from {rss_after_second} kB to {rss_end} kB over 18 runs"
    );
}

fn run_alone(sc: &Scenario, tag: &str) -> TimeSeries {
    let (w, out) = work(tag);
    let mut sim = Simulation::new(sc, Path::new(&w)).unwrap_or_else(|e| panic!("{e}"));
    sim.run(&out, &quiet())
        .unwrap_or_else(|e| panic!("{tag}: {e}"))
        .series
}

#[test]
fn two_threads_give_the_series_of_a_run_alone() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let sc = scenario("autoland");
    let alone = run_alone(&sc, "autoland-alone");
    let (a, b) = std::thread::scope(|s| {
        let ta = s.spawn(|| run_alone(&sc, "autoland-thread-a"));
        let tb = s.spawn(|| run_alone(&sc, "autoland-thread-b"));
        (ta.join().unwrap(), tb.join().unwrap())
    });
    assert_bit_identical(&alone, &a, "thread a");
    assert_bit_identical(&alone, &b, "thread b");
}

/// The rejected take-off with the two EMAs on the flexible right aileron (the scenario itself
/// flies the filter actuator there).
fn rto_with_emas() -> Scenario {
    let mut sc = scenario("rto");
    set_param(
        &mut sc,
        "actuators",
        "aileron_right.dual_ema",
        master::scenario::ParamValue::Boolean(true),
    );
    sc
}

/// Set (or replace) a parameter of instance `inst` in the scenario.
fn set_param(sc: &mut Scenario, inst: &str, name: &str, value: master::scenario::ParamValue) {
    use master::scenario::Located;
    let i = sc.instance_index(inst).expect("instance");
    let f = &mut sc.fmus[i];
    f.parameters.retain(|p| p.value.0 != name);
    f.parameters.push(Located {
        value: (name.into(), value),
        location: f.location.clone(),
    });
}

/// FMU states serialized at a branch point and deserialized into freshly instantiated
/// instances (never initialised): every FMU rebuilds what its initialisation derives from
/// the parameters (FlightControl its mission and trajectory, LandingGear its runway
/// condition, Actuators its force-fight case), so the continued run equals the
/// uninterrupted one bit for bit, with non-default parameters that a default rebuild
/// would get wrong: a runaway of EMA 2 and a wet runway (RCAM 2).
#[test]
fn states_restored_into_fresh_instances_continue_bit_identically() {
    use master::scenario::ParamValue;
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    // A runaway of EMA 2 needs the dual-EMA right aileron.
    let mut sc = rto_with_emas();
    set_param(&mut sc, "actuators", "ff.case", ParamValue::Integer(5));
    set_param(&mut sc, "actuators", "ff.start_time", ParamValue::Real(5.0));
    set_param(&mut sc, "gear", "runway.rcam", ParamValue::Integer(2));
    let full = run_alone(&sc, "restore-full");
    let (w, out) = work("restore-prefix");
    let mut prefix = Simulation::new(&sc, &w).unwrap_or_else(|e| panic!("{e}"));
    let paused = prefix
        .run_until(&out, &quiet(), 20.0)
        .unwrap_or_else(|e| panic!("{e}"));
    let branch = paused.branch.as_ref().expect("a branch at 20 s");
    let (w2, out2) = work("restore-continued");
    let mut fresh = Simulation::new(&sc, &w2).unwrap_or_else(|e| panic!("{e}"));
    let cont = fresh
        .run_from(branch, &out2, &quiet(), &[])
        .unwrap_or_else(|e| panic!("{e}"));
    assert_bit_identical(&full, &cont.series, "restored into fresh instances");
}
