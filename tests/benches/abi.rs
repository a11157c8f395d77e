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

criterion_group!(benches, abi);
criterion_main!(benches);
