//! `cargo xtask fuzz [seconds-per-target] [target...]`: run every cargo-fuzz target of
//! `fuzz/` (its own workspace, nightly toolchain) for a bounded time, one after the
//! other, and print the executions of each.
//!
//! Corpora live in `fuzz/corpus/<target>` and are seeded on the first run from the
//! shipped data files (aircraft, gear, actuators, missions, scenarios, packaged
//! `modelDescription.xml`s). Crashes are written by libFuzzer to
//! `fuzz/artifacts/<target>/`; minimise them with `cargo +nightly fuzz tmin`.

use crate::package::{root, target_dir};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Every target of `fuzz/Cargo.toml`.
pub const TARGETS: &[&str] = &[
    "aircraft",
    "gear_data",
    "actuator_config",
    "mission",
    "scenario",
    "model_description",
    "fmi_bouncing_ball",
    "fmi_gain",
    "fmi_oscillator_mass",
    "fmi_oscillator_spring",
    "fmi_gear",
    "fmi_actuators",
    "fmi_airframe",
    "fmi_fcs",
];

/// Result of one target's run.
struct Outcome {
    target: &'static str,
    seconds: u64,
    executions: u64,
    corpus: usize,
    crash: Option<String>,
}

fn files_in(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|r| r.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    v.retain(|p| p.extension().is_some_and(|x| x == ext));
    v.sort();
    v
}

/// Seed inputs for `target`: (file name, bytes).
fn seeds(target: &str) -> Vec<(String, Vec<u8>)> {
    let r = root();
    let data = r.join("data/aircraft");
    let read = |p: &Path| std::fs::read(p).ok();
    let mut out = Vec::new();
    let mut add_files = |paths: Vec<PathBuf>| {
        for p in paths {
            if let Some(b) = read(&p) {
                let name = p
                    .file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned();
                out.push((format!("seed-{name}"), b));
            }
        }
    };
    match target {
        "gear_data" => add_files(vec![data.join("a320/gear.toml")]),
        "actuator_config" => add_files(vec![data.join("a320/actuators.toml")]),
        "mission" => add_files(files_in(&r.join("missions"), "toml")),
        "scenario" => add_files(files_in(&r.join("scenarios"), "toml")),
        "aircraft" => {
            // Selector byte (see fuzz_targets/aircraft.rs): file index, 0x80 = NESC sphere.
            for (dir, flag) in [("a320", 0u8), ("nesc-sphere", 0x80)] {
                for (i, f) in ["geometry.toml", "mass.toml", "engines.toml", "aero.toml"]
                    .iter()
                    .enumerate()
                {
                    if let Some(b) = read(&data.join(dir).join(f)) {
                        let mut v = vec![flag | i as u8];
                        v.extend(b);
                        out.push((format!("seed-{dir}-{f}"), v));
                    }
                }
            }
        }
        "model_description" => {
            for fmu in files_in(&target_dir().join("fmu"), "fmu") {
                let o = Command::new("unzip")
                    .arg("-p")
                    .arg(&fmu)
                    .arg("modelDescription.xml")
                    .output();
                if let Some(o) = o
                    .ok()
                    .filter(|o| o.status.success() && !o.stdout.is_empty())
                {
                    let name = fmu
                        .file_stem()
                        .unwrap_or_default()
                        .to_string_lossy()
                        .into_owned();
                    out.push((format!("seed-{name}.xml"), o.stdout));
                }
            }
        }
        _ if target.starts_with("fmi_") => {
            // instantiate, setup, enter, exit, then twenty 10 ms steps
            let mut v = vec![0u8, 0, 0, 5, 5, 0, 5, 1, 2];
            for _ in 0..20 {
                v.extend([14u8, 1]);
            }
            out.push(("seed-run".into(), v));
        }
        _ => {}
    }
    out
}

fn last_number(text: &str, key: &str) -> Option<u64> {
    text.lines().rev().find_map(|l| {
        l.split_once(key)
            .and_then(|(_, r)| r.split_whitespace().next()?.parse().ok())
    })
}

fn run_target(target: &'static str, seconds: u64) -> Result<Outcome, String> {
    let fuzz = root().join("fuzz");
    let corpus = fuzz.join("corpus").join(target);
    std::fs::create_dir_all(&corpus).map_err(|e| format!("{}: {e}", corpus.display()))?;
    if std::fs::read_dir(&corpus)
        .map(|mut d| d.next().is_none())
        .unwrap_or(true)
    {
        for (name, bytes) in seeds(target) {
            std::fs::write(corpus.join(name), bytes).map_err(|e| e.to_string())?;
        }
    }
    // Inputs that once crashed (committed under fuzz/regressions/<target>/) run first, once
    // each: a regression fails the command before any new fuzzing.
    let reg = fuzz.join("regressions").join(target);
    if let Ok(rd) = std::fs::read_dir(&reg) {
        let mut files: Vec<_> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
        files.sort();
        if !files.is_empty() {
            println!("fuzz: {target}: {} regression input(s)", files.len());
            let ok = Command::new("cargo")
                .current_dir(root())
                .env_remove("CARGO_TARGET_DIR")
                .args(["+nightly", "fuzz", "run", target])
                .args(&files)
                .status()
                .is_ok_and(|s| s.success());
            if !ok {
                return Err(format!(
                    "fuzz: {target}: a regression input in {} crashes again",
                    reg.display()
                ));
            }
        }
    }
    println!("fuzz: {target} for {seconds} s");
    let out = Command::new("cargo")
        .current_dir(root())
        .env_remove("CARGO_TARGET_DIR")
        .args(["+nightly", "fuzz", "run", target])
        .arg(&corpus)
        .args([
            "--",
            &format!("-max_total_time={seconds}"),
            "-print_final_stats=1",
            "-rss_limit_mb=4096",
            "-timeout=20",
        ])
        .output()
        .map_err(|e| {
            format!("cargo +nightly fuzz: {e} (install with `cargo install cargo-fuzz`)")
        })?;
    let text =
        String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout);
    let executions = last_number(&text, "stat::number_of_executed_units:")
        .or_else(|| last_number(&text, "Done "))
        .unwrap_or(0);
    let crash = if out.status.success() {
        None
    } else {
        let artifact = text.lines().find_map(|l| {
            l.split_once("Test unit written to ")
                .map(|(_, p)| p.trim().to_owned())
        });
        let why = text
            .lines()
            .find(|l| {
                l.contains("panicked at")
                    || l.contains("ERROR: AddressSanitizer")
                    || l.contains("ERROR: libFuzzer")
                    || l.contains("ERROR: LeakSanitizer")
                    || l.contains("ALARM: working on the last Unit")
                    || l.contains("out-of-memory")
            })
            .unwrap_or("")
            .trim()
            .to_owned();
        if artifact.is_none() && why.is_empty() {
            let tail: Vec<&str> = text.lines().rev().take(30).collect();
            let tail: Vec<&str> = tail.into_iter().rev().collect();
            return Err(format!(
                "fuzz target {target} failed to run:\n{}",
                tail.join("\n")
            ));
        }
        Some(format!(
            "{why} [{}]",
            artifact.unwrap_or_else(|| "no artifact".into())
        ))
    };
    let corpus_n = std::fs::read_dir(&corpus).map(|d| d.count()).unwrap_or(0);
    Ok(Outcome {
        target,
        seconds,
        executions,
        corpus: corpus_n,
        crash,
    })
}

/// `cargo xtask fuzz [seconds-per-target] [target...]`.
/// Make sure `cargo fuzz` is there for the nightly toolchain (installed from crates.io
/// with `cargo install cargo-fuzz --locked` when missing).
fn ensure_cargo_fuzz() -> Result<(), String> {
    let have = Command::new("cargo")
        .args(["+nightly", "fuzz", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if have {
        return Ok(());
    }
    println!("cargo-fuzz missing: installing it (cargo install cargo-fuzz --locked)");
    let ok = Command::new("cargo")
        .args(["install", "cargo-fuzz", "--locked"])
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        Ok(())
    } else {
        Err("cargo-fuzz is not installed and `cargo install cargo-fuzz --locked` failed".into())
    }
}

pub fn run(args: &[String]) -> Result<(), String> {
    let mut seconds = 60u64;
    let mut chosen: Vec<&'static str> = Vec::new();
    for a in args {
        if let Ok(n) = a.parse::<u64>() {
            seconds = n.max(1);
        } else if let Some(t) = TARGETS.iter().find(|t| **t == a.as_str()) {
            chosen.push(t);
        } else {
            return Err(format!(
                "unknown fuzz target `{a}` (targets: {})",
                TARGETS.join(", ")
            ));
        }
    }
    if chosen.is_empty() {
        chosen = TARGETS.to_vec();
    }
    ensure_cargo_fuzz()?;
    let mut results = Vec::new();
    for t in chosen {
        let o = run_target(t, seconds)?;
        println!(
            "  {:<20} {:>12} executions  corpus {:>5}  {}",
            o.target,
            o.executions,
            o.corpus,
            o.crash.as_deref().unwrap_or("no crash")
        );
        results.push(o);
    }
    println!(
        "\n| target | seconds | executions | exec/s | corpus | result |\n|---|---:|---:|---:|---:|---|"
    );
    let mut total = 0;
    for o in &results {
        total += o.executions;
        println!(
            "| {} | {} | {} | {} | {} | {} |",
            o.target,
            o.seconds,
            o.executions,
            o.executions / o.seconds.max(1),
            o.corpus,
            o.crash.as_deref().unwrap_or("no crash")
        );
    }
    println!("total executions: {total}");
    let crashed: Vec<&str> = results
        .iter()
        .filter(|o| o.crash.is_some())
        .map(|o| o.target)
        .collect();
    if crashed.is_empty() {
        Ok(())
    } else {
        Err(format!("fuzz targets crashed: {}", crashed.join(", ")))
    }
}
