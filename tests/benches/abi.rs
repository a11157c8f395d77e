//! Cost of the FMI glue: one `fmi2DoStep` plus `fmi2SetReal`/`fmi2GetReal` of 20
//! reals on the trivial `Gain` FMU, called through its C ABI after `dlopen`
//! (aim: under 100 ns), and the master's overhead per macro step on two
//! connected `Gain` instances.

// criterion's macros generate undocumented items.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use master::Fmu;
use std::hint::black_box;

fn abi(c: &mut Criterion) {
    let Some(path) = tests::packaged("Gain") else {
        eprintln!("target/fmu/Gain.fmu missing: run `cargo xtask package` first");
        return;
    };
    let fmu = Fmu::load(&path).expect("load Gain.fmu");
    let mut inst = fmu.instantiate("bench").expect("instantiate");
    inst.setup_experiment(None, 0.0, None).expect("setup");
    inst.enter_initialization_mode().expect("enter");
    inst.exit_initialization_mode().expect("exit");
    let inputs: Vec<u32> = (0..20).collect();
    let outputs: Vec<u32> = (20..40).collect();
    let mut u = [0.0f64; 20];
    let mut y = [0.0f64; 20];
    let mut t = 0.0;
    let h = 1e-3;
    c.bench_function("abi: set 20 + doStep + get 20 (Gain)", |b| {
        b.iter(|| {
            for (i, x) in u.iter_mut().enumerate() {
                *x = t + i as f64;
            }
            inst.set_real(&inputs, &u).unwrap();
            inst.do_step(t, h, true).unwrap();
            inst.get_real(&outputs, &mut y).unwrap();
            t += h;
            black_box(y[19])
        })
    });
    c.bench_function("abi: doStep only (Gain)", |b| {
        b.iter(|| {
            inst.do_step(t, h, true).unwrap();
            t += h;
        })
    });
}

/// The master's own cost per macro step: the two-mass oscillator (two FMUs,
/// three connections, five recorded columns) for 1,000 macro steps, minus the
/// time spent inside `fmi2DoStep` (reported by the master itself).
fn master_overhead(c: &mut Criterion) {
    let scenario_path = tests::workspace_root()
        .join("scenarios")
        .join("oscillator.toml");
    let Ok(mut scenario) = master::Scenario::load(&scenario_path) else {
        eprintln!("scenarios/oscillator.toml missing");
        return;
    };
    for f in &mut scenario.fmus {
        let name = f.path.file_name().map(|n| n.to_owned()).unwrap_or_default();
        f.path = tests::fmu_dir().join(name);
    }
    let work = std::env::temp_dir().join(format!("bench-master-{}", std::process::id()));
    let Ok(mut sim) = master::Simulation::new(&scenario, &work) else {
        eprintln!("oscillator FMUs missing: run `cargo xtask package` first");
        return;
    };
    let out = work.join("out");
    let options = master::RunOptions {
        progress: Some(false),
        metrics: None,
    };
    let mut overhead = Vec::new();
    c.bench_function("master: oscillator, 1000 macro steps (2 FMUs)", |b| {
        b.iter(|| {
            let r = sim.run(&out, &options).expect("run");
            overhead.push(r.master_overhead_per_step_s);
            black_box(r.macro_steps)
        })
    });
    if !overhead.is_empty() {
        overhead.sort_by(f64::total_cmp);
        println!(
            "master overhead per macro step (median): {:.3} us",
            overhead[overhead.len() / 2] * 1e6
        );
    }
    let _ = std::fs::remove_dir_all(&work);
}

/// The airframe alone in trimmed cruise (its default parameters) at a 20 ms
/// communication step, through its C ABI: one simulated minute per iteration
/// (aim: one simulated hour under 0.1 s, i.e. a real-time factor ≥ 36,000).
fn airframe_cruise(c: &mut Criterion) {
    let Some(path) = tests::packaged("Airframe") else {
        eprintln!("target/fmu/Airframe.fmu missing: run `cargo xtask package` first");
        return;
    };
    let fmu = Fmu::load(&path).expect("load Airframe.fmu");
    let mut inst = fmu.instantiate("cruise").expect("instantiate");
    inst.setup_experiment(None, 0.0, None).expect("setup");
    inst.enter_initialization_mode().expect("enter");
    inst.exit_initialization_mode().expect("exit");
    let h = 0.02;
    let mut t = 0.0;
    let mut group = c.benchmark_group("airframe");
    group.sample_size(20);
    group.bench_function("cruise, 60 s simulated at 20 ms", |b| {
        b.iter(|| {
            for _ in 0..3000 {
                inst.do_step(t, h, true).expect("step");
                t += h;
            }
        })
    });
    group.finish();
}

criterion_group!(benches, abi, master_overhead, airframe_cruise);
criterion_main!(benches);
