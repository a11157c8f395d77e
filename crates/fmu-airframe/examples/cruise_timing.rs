//! Wall-clock cost of the Airframe FMU's `do_step` in trimmed cruise, without dlopen.
//!
//! `cargo run --release -p fmu-airframe --example cruise_timing [-- SECONDS [H]]`
//!
//! Drives the model through the export kit's [`Harness`] (the same instance, value store
//! and checks the C ABI uses) at its default parameters (trimmed cruise, FL390,
//! M 0.78), for `SECONDS` simulated seconds (default 3600) at a communication step
//! of `H` (default 20 ms), and prints the time per step and the real-time factor (best
//! of 5 repetitions, so a busy machine inflates the figure less). A profiler can be
//! run over it directly (`perf record`), which is what it is for; the benchmark of
//! record is `cargo xtask bench` through the packaged FMU.
use build_fmu::harness::Harness;
use fmu_airframe::AirframeFmu;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds: f64 = args.first().map_or(3600.0, |s| s.parse().expect("SECONDS"));
    let h: f64 = args.get(1).map_or(0.02, |s| s.parse().expect("H"));
    let steps = (seconds / h).round() as usize;
    let res = fmu_airframe::fmu::resources_dir_of_workspace();
    let mut best = f64::INFINITY;
    let mut check = 0.0;
    for _ in 0..5 {
        let mut fmu = Harness::<AirframeFmu>::new(Some(res.clone())).expect("instantiate");
        fmu.init(0.0, None).expect("initialise");
        let start = Instant::now();
        for _ in 0..steps {
            fmu.step(h).expect("step");
        }
        best = best.min(start.elapsed().as_secs_f64());
        check = fmu.real("nav.h");
    }
    println!(
        "{steps} steps of {h} s: {:.3} us per step, real-time factor {:.0} (h at the end {check:.9} m)",
        best / steps as f64 * 1e6,
        seconds / best
    );
}
