//! Soak driver for memory checks: instantiate → initialise → run → terminate →
//! free, `count` times, for one FMU, through its C ABI (dlopen once).
//!
//! `fmu-soak <path.fmu> <count> <sim-seconds>`; run under
//! `valgrind --leak-check=full --error-exitcode=1` by `cargo xtask test` (small
//! count) and `cargo xtask soak` (1,000 times). Also reports the resident set
//! size before and after, so a growth per instance shows.

use master::Fmu;
use std::process::ExitCode;

fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|v| v.parse().ok()))
        })
        .unwrap_or(0)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() != 3 {
        eprintln!("usage: fmu-soak <path.fmu> <count> <sim-seconds>");
        return ExitCode::from(2);
    }
    let (Ok(count), Ok(seconds)) = (args[1].parse::<usize>(), args[2].parse::<f64>()) else {
        eprintln!("count and sim-seconds must be numbers");
        return ExitCode::from(2);
    };
    let fmu = match Fmu::load(&args[0]) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let step = fmu
        .model_description()
        .default_experiment
        .as_ref()
        .and_then(|d| d.step_size)
        .unwrap_or(0.01);
    let n = (seconds / step).round() as usize;
    let mut rss_after_first = 0;
    let mut rss_at_half = 0;
    for i in 0..count {
        let r = (|| -> Result<(), String> {
            let mut inst = fmu
                .instantiate(&format!("soak{i}"))
                .map_err(|e| e.to_string())?;
            inst.setup_experiment(None, 0.0, None)
                .map_err(|e| e.to_string())?;
            inst.enter_initialization_mode()
                .map_err(|e| e.to_string())?;
            inst.exit_initialization_mode().map_err(|e| e.to_string())?;
            for k in 0..n {
                let st = inst
                    .do_step(k as f64 * step, step, true)
                    .map_err(|e| e.to_string())?;
                if st != master::Status::Ok {
                    break;
                }
            }
            let s = inst.get_fmu_state().map_err(|e| e.to_string())?;
            let bytes = inst.serialize_fmu_state(&s).map_err(|e| e.to_string())?;
            let s2 = inst
                .deserialize_fmu_state(&bytes)
                .map_err(|e| e.to_string())?;
            inst.set_fmu_state(&s2).map_err(|e| e.to_string())?;
            inst.free_fmu_state(s).map_err(|e| e.to_string())?;
            inst.free_fmu_state(s2).map_err(|e| e.to_string())?;
            inst.terminate().map_err(|e| e.to_string())?;
            Ok(())
        })();
        if let Err(e) = r {
            eprintln!("run {i}: {e}");
            return ExitCode::FAILURE;
        }
        if i == 0 {
            rss_after_first = rss_kib();
        }
        if i + 1 == count.div_ceil(2) {
            rss_at_half = rss_kib();
        }
    }
    println!(
        "{}: {count} runs of {seconds} s, RSS after first run {rss_after_first} KiB, after half {rss_at_half} KiB, after all {} KiB",
        args[0],
        rss_kib()
    );
    ExitCode::SUCCESS
}
