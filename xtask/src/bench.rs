//! `cargo xtask bench [--runs N] [--no-criterion] [--no-package] [--memory SCENARIO] [--instructions]`.
//!
//! 1. `cargo bench -p tests`: the criterion benchmarks (ABI cost per step, master overhead);
//! 2. every use-case scenario that exists in `scenarios/` (cruise-turn, force-fight, rto,
//!    autoland, city-pair; else its `<name>-*.toml` variants, e.g. one per force-fight case),
//!    run `N` times (default 3) in this process with `--no-package` semantics, its real-time
//!    factor printed beside the paper's Dymola figure;
//! 3. the peak resident memory (`VmHWM`) of a child process that runs the mission
//!    (`xtask run city-pair --no-package --report-memory`);
//! 4. with `--instructions`, each use case once more in a child under Valgrind's callgrind,
//!    counting the instructions of the co-simulation loop alone (`Simulation::run_with`
//!    and all it calls, the four FMUs included; loading, initialisation and the summary
//!    left out). Unlike the wall time, this count does not depend on the machine's load or
//!    clock, so it is the number to compare two versions by. The callgrind files stay in
//!    `out/bench/callgrind/` for `callgrind_annotate`.
//!
//! The numbers also go to `out/bench/bench.json`.

use crate::package::root;
use serde_json::{Map, Value as Json, json};
use std::process::Command;

/// Use cases and the paper's Dymola real-time factors (None: no figure in the paper).
const USE_CASES: &[(&str, Option<f64>)] = &[
    ("cruise-turn", None),
    ("force-fight", Some(328.9)),
    ("rto", Some(26.4)),
    ("autoland", None),
    ("city-pair", Some(213.5)),
];

/// Prints `peak memory (VmHWM): N kB` for this process (used by `run --report-memory`).
pub fn print_peak_memory() {
    match peak_memory_kib() {
        Some(k) => println!("peak memory (VmHWM): {k} kB"),
        None => println!("peak memory (VmHWM): unavailable (no /proc/self/status)"),
    }
}

/// `VmHWM` of this process in KiB, from `/proc/self/status`.
pub fn peak_memory_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    parse_vmhwm(&status)
}

fn parse_vmhwm(text: &str) -> Option<u64> {
    text.lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
}

/// The command.
pub fn bench_cli(args: &[String]) -> Result<(), String> {
    let mut runs = 3usize;
    let mut criterion = true;
    let mut package = true;
    let mut memory = "city-pair".to_string();
    let mut instructions = false;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--runs" => {
                runs = args
                    .get(i + 1)
                    .and_then(|v| v.parse().ok())
                    .filter(|&n| n > 0)
                    .ok_or("--runs needs a positive number")?;
                i += 1;
            }
            "--memory" => {
                memory = args.get(i + 1).ok_or("--memory needs a scenario")?.clone();
                i += 1;
            }
            "--no-criterion" => criterion = false,
            "--instructions" => instructions = true,
            "--no-package" => package = false,
            other => return Err(format!("unknown option `{other}`")),
        }
        i += 1;
    }
    let mut failures = Vec::new();
    if criterion {
        println!("== cargo bench -p tests (criterion)");
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let ok = Command::new(cargo)
            .args(["bench", "-p", "tests"])
            .current_dir(root())
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        if !ok {
            failures.push("cargo bench -p tests failed".to_string());
        }
    }
    if package {
        crate::package::package(None)?;
    }
    let out = root().join("out").join("bench");
    println!("\n== use cases ({runs} runs each, real-time factor = simulated / wall time)");
    println!(
        "{:<14} {:>10} {:>10} {:>10} {:>12} {:>12}",
        "scenario", "RTF median", "RTF min", "RTF max", "paper Dymola", "sim time [s]"
    );
    let mut table = Map::new();
    let mut counted: Vec<(String, f64)> = Vec::new();
    let cases: Vec<(String, Option<f64>)> = USE_CASES
        .iter()
        .flat_map(|&(name, paper)| {
            let found = variants(name);
            if found.is_empty() {
                println!("{name:<14} (no scenarios/{name}.toml yet: skipped)");
            }
            found.into_iter().map(move |n| (n, paper))
        })
        .collect();
    for (name, paper) in cases {
        let name = name.as_str();
        let paper_txt = paper.map_or("—".to_string(), |p| format!("{p:.1}"));
        let mut rtf = Vec::new();
        let mut sim = 0.0;
        let mut error = None;
        for _ in 0..runs {
            match crate::run::run(name, &out) {
                Ok(r) => {
                    rtf.push(r.real_time_factor);
                    sim = r.sim_time_s;
                }
                Err(e) => {
                    error = Some(e);
                    break;
                }
            }
        }
        if let Some(e) = error {
            println!("{name:<14} failed: {}", e.lines().next().unwrap_or(""));
            failures.push(format!("{name}: {e}"));
            table.insert(
                name.into(),
                json!({ "error": e, "paper_dymola_rtf": paper }),
            );
            continue;
        }
        rtf.sort_by(f64::total_cmp);
        let med = rtf[rtf.len() / 2];
        println!(
            "{name:<14} {med:>10.1} {:>10.1} {:>10.1} {paper_txt:>12} {sim:>12.1}",
            rtf[0],
            rtf[rtf.len() - 1]
        );
        table.insert(
            name.into(),
            json!({ "rtf": rtf, "rtf_median": med, "sim_time_s": sim, "paper_dymola_rtf": paper }),
        );
        if instructions {
            // `force-fight` runs each of its cases for `sim` seconds in one process.
            let runs_in = if name == "force-fight" {
                crate::run::FORCE_FIGHT_CASES.len()
            } else {
                1
            };
            counted.push((name.to_string(), sim * runs_in as f64));
        }
    }
    if instructions {
        println!("\n== instructions of the co-simulation loop (callgrind, Simulation::run_with)");
        println!(
            "{:<14} {:>16} {:>22} {:>14}",
            "scenario", "instructions", "per simulated second", "simulated [s]"
        );
        let dir = out.join("callgrind");
        match crate::soak::ensure_valgrind() {
            Err(e) => failures.push(e),
            Ok(()) => {
                for (name, sim) in &counted {
                    match count_instructions(name, &dir) {
                        Ok(n) => {
                            let per_s = n as f64 / sim;
                            println!(
                                "{name:<14} {:>16} {per_s:>22.0} {sim:>14.1}",
                                group_thousands(n)
                            );
                            if let Some(Json::Object(row)) = table.get_mut(name.as_str()) {
                                row.insert("instructions".into(), json!(n));
                                row.insert("instructions_per_sim_s".into(), json!(per_s));
                            }
                        }
                        Err(e) => {
                            println!("{name:<14} failed: {}", e.lines().next().unwrap_or(""));
                            failures.push(format!("instructions of {name}: {e}"));
                        }
                    }
                }
            }
        }
    }
    println!("\n== peak memory of `{memory}` (child process, VmHWM)");
    let memory_kib = if crate::run::scenario_path(&memory).exists() {
        match child_peak_memory(&memory) {
            Ok(k) => {
                println!("{memory}: {k} kB ({:.1} MiB)", k as f64 / 1024.0);
                Some(k)
            }
            Err(e) => {
                println!("{memory}: {e}");
                failures.push(format!("memory of {memory}: {e}"));
                None
            }
        }
    } else {
        println!(
            "(no scenarios/{memory}.toml yet: skipped; `--memory <scenario>` measures another)"
        );
        None
    };
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let summary = json!({
        "runs": runs,
        "use_cases": Json::Object(table),
        "peak_memory": { "scenario": memory, "vmhwm_kib": memory_kib },
    });
    let path = out.join("bench.json");
    std::fs::write(
        &path,
        serde_json::to_string_pretty(&summary).unwrap_or_default(),
    )
    .map_err(|e| format!("{}: {e}", path.display()))?;
    println!("\nwrote {}", path.display());
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n"))
    }
}

/// `scenarios/<name>.toml`, or else every `scenarios/<name>-*.toml` (e.g. one file per
/// force-fight case), sorted.
fn variants(name: &str) -> Vec<String> {
    if crate::run::scenario_path(name).exists() {
        return vec![name.to_string()];
    }
    let prefix = format!("{name}-");
    let mut found: Vec<String> = std::fs::read_dir(root().join("scenarios"))
        .map(|rd| {
            rd.flatten()
                .filter_map(|e| {
                    let p = e.path();
                    let stem = p.file_stem()?.to_str()?.to_string();
                    (p.extension()? == "toml" && stem.starts_with(&prefix)).then_some(stem)
                })
                .collect()
        })
        .unwrap_or_default();
    found.sort();
    found
}

/// Runs `xtask run <scenario> --no-package` as a child under callgrind, collecting only
/// inside `Simulation::run_with`, and returns the instructions counted (the `totals:` line
/// of the callgrind file `dir/<scenario>.out`).
fn count_instructions(scenario: &str, dir: &std::path::Path) -> Result<u64, String> {
    let exe = std::env::current_exe().map_err(|e| format!("current_exe: {e}"))?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let file = dir.join(format!("{scenario}.out"));
    let o = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", file.display()))
        .arg("--toggle-collect=*Simulation::run_with*")
        .arg(exe)
        .args(["run", scenario, "--no-package", "--out"])
        .arg(dir.join("runs"))
        .current_dir(root())
        .output()
        .map_err(|e| format!("cannot start valgrind: {e}"))?;
    if !o.status.success() {
        return Err(format!(
            "the run under callgrind failed: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        ));
    }
    let text = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    parse_totals(&text).ok_or_else(|| format!("{}: no `totals:` line", file.display()))
}

/// The instruction count of a callgrind file's `totals:` line (the first event is `Ir`).
fn parse_totals(text: &str) -> Option<u64> {
    text.lines()
        .find_map(|l| l.strip_prefix("totals:"))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
}

/// `n` with a comma every three digits (11,741,577,392).
fn group_thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Runs `xtask run <scenario> --no-package --report-memory` as a child and reads its VmHWM.
fn child_peak_memory(scenario: &str) -> Result<u64, String> {
    let exe = std::env::current_exe().map_err(|e| format!("current_exe: {e}"))?;
    let out_dir = root().join("out").join("bench").join("memory");
    let o = Command::new(exe)
        .args(["run", scenario, "--no-package", "--report-memory", "--out"])
        .arg(&out_dir)
        .current_dir(root())
        .output()
        .map_err(|e| format!("cannot start the child: {e}"))?;
    let stdout = String::from_utf8_lossy(&o.stdout);
    if !o.status.success() {
        return Err(format!(
            "the run failed: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        ));
    }
    stdout
        .lines()
        .find_map(|l| l.strip_prefix("peak memory (VmHWM):"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .ok_or_else(|| "the child printed no VmHWM line".to_string())
}

#[cfg(test)]
mod tests {
    #[test]
    fn callgrind_totals_parse() {
        let s = "events: Ir\nfn=(1) main\n0 5\nsummary: 164820820\ntotals: 164820820\n";
        assert_eq!(super::parse_totals(s), Some(164_820_820));
        assert_eq!(super::parse_totals("events: Ir\n"), None);
    }

    #[test]
    fn thousands_are_grouped() {
        assert_eq!(super::group_thousands(0), "0");
        assert_eq!(super::group_thousands(999), "999");
        assert_eq!(super::group_thousands(1000), "1,000");
        assert_eq!(super::group_thousands(11_741_577_392), "11,741,577,392");
    }

    #[test]
    fn vmhwm_parses() {
        let s = "Name:\txtask\nVmPeak:\t  100 kB\nVmHWM:\t   20480 kB\nVmRSS:\t 1 kB\n";
        assert_eq!(super::parse_vmhwm(s), Some(20480));
        assert!(super::peak_memory_kib().is_some_and(|k| k > 0));
    }
}
