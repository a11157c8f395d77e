//! Wall-clock cost of `ActuatorSystem::step` with an active force-fight case.
//!
//! `cargo run --release -p fmu-actuators --example step_timing [-- CASE [STEPS [DT]]]`
//!
//! Runs `STEPS` (default 15 000) communication steps of `DT` (default 10 ms)
//! with the data file's system, force-fight case `CASE` (default 3, position
//! offset; 0..=6), q̄ = 4 kPa and a smooth ±5° aileron doublet repeated every
//! 12 s, and prints the time per step and the actuator-only real-time factor
//! (best of 5 repetitions, so a busy machine inflates the figure less).
use fmu_actuators::{ActuatorConfig, ActuatorSystem, ForceFightCase, Inputs, Surface};
use std::time::Instant;

fn doublet(t: f64) -> f64 {
    let t = t % 12.0;
    let a = 5f64.to_radians();
    let ramp = |t0: f64, t1: f64, y0: f64, y1: f64| {
        let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        y0 + (y1 - y0) * s * s * (3.0 - 2.0 * s)
    };
    if t < 5.0 {
        ramp(1.0, 2.0, 0.0, a)
    } else if t < 10.0 {
        ramp(5.0, 7.0, a, -a)
    } else {
        ramp(10.0, 11.0, -a, 0.0)
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let case: i64 = args.first().map_or(3, |s| s.parse().expect("CASE"));
    let steps: usize = args.get(1).map_or(15_000, |s| s.parse().expect("STEPS"));
    let dt: f64 = args.get(2).map_or(0.01, |s| s.parse().expect("DT"));
    let mut cfg = ActuatorConfig::load_default().expect("data file");
    cfg.force_fight.case = ForceFightCase::from_index(case).expect("case 0..=6");
    cfg.force_fight.start_time = 0.5;
    let ail = Surface::AileronRight.index();
    let mut best = f64::INFINITY;
    let mut check = 0.0;
    for _ in 0..5 {
        let mut sys = ActuatorSystem::new(&cfg);
        let mut u = Inputs {
            qbar: 4000.0,
            mach: 0.3,
            ..Default::default()
        };
        let t0 = Instant::now();
        for k in 0..steps {
            u.cmd[ail] = doublet(k as f64 * dt);
            u.cmd[Surface::Elevator.index()] = 0.02;
            sys.step(&u, dt);
        }
        best = best.min(t0.elapsed().as_secs_f64());
        check = sys.outputs().aileron.twist_moment;
    }
    let sim = steps as f64 * dt;
    println!(
        "case {case}: {steps} steps of {dt} s, sub-step h = {:.3e} s: best {:.1} ms, \
         {:.2} us/step, actuator-only real-time factor {:.0} (final twist {check:.3} N*m)",
        dt / (dt / cfg.max_substep * (1.0 - 1e-12)).ceil(),
        best * 1e3,
        best / steps as f64 * 1e6,
        sim / best
    );
}
