//! `cargo xtask bench [--runs N] [--no-criterion] [--no-package] [--memory SCENARIO] [--instructions]`.
//!
//! 1. `cargo bench -p tests`: the criterion benchmarks (ABI cost per step, master overhead);
//! 2. every use-case scenario that exists in `scenarios/` (cruise-turn, force-fight, rto,
//!    autoland, city-pair; else its `<name>-*.toml` variants, e.g. one per force-fight case),
//!    run `N` times (default 3) in this process with `--no-package` semantics, its real-time
//!    factor printed beside the paper's Dymola figure;
//! 3. the peak resident memory (`VmHWM`) of a child process that runs the mission
//!    (`xtask run city-pair --no-package --report-memory`);
//! 4. with `--instructions`, each use case once more in a child under Valgrind's callgrind
//!    (installed with apt when missing), counting the instructions of `Simulation::run_with`
//!    and all it calls, the four FMUs included: the setup, parameters and initialisation of
//!    the instances (the airframe's trim among them), the macro steps, and the metrics and
//!    summary; the scenario's loading and the FMUs' unpacking and instantiation are left
//!    out. Unlike the wall time, this count does not depend on the machine's load or clock,
//!    so it is the number to compare two versions by. The callgrind files stay in
//!    `out/bench/callgrind/` for `callgrind_annotate`, the runs' CSVs in
//!    `out/bench/callgrind/runs/`.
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
    let mut counted: Vec<String> = Vec::new();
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
            counted.push(name.to_string());
        }
    }
    if instructions {
        println!("\n== instructions of the co-simulation loop (callgrind, Simulation::run_with)");
        println!(
            "{:<14} {:>16} {:>14} {:>12} {:>16} {:>14}",
            "scenario",
            "instructions",
            "simulated [s]",
            "macro steps",
            "per macro step",
            "per sim. second"
        );
        let dir = out.join("callgrind");
        match crate::soak::ensure_valgrind() {
            Err(e) => failures.push(e),
            Ok(()) => {
                for name in &counted {
                    match count_instructions(name, &dir) {
                        Ok(c) => {
                            let per_step = c.instructions as f64 / c.macro_steps as f64;
                            let per_s = c.instructions as f64 / c.sim_time_s;
                            println!(
                                "{name:<14} {:>16} {:>14.1} {:>12} {per_step:>16.0} {per_s:>14.0}",
                                group_thousands(c.instructions),
                                c.sim_time_s,
                                c.macro_steps
                            );
                            if let Some(Json::Object(row)) = table.get_mut(name.as_str()) {
                                row.insert(
                                    "instructions".into(),
                                    json!({
                                        "count": c.instructions,
                                        "sim_time_s": c.sim_time_s,
                                        "macro_steps": c.macro_steps,
                                        "per_macro_step": per_step,
                                        "per_sim_s": per_s,
                                    }),
                                );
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

/// What one run under callgrind counted, and over how much simulation.
struct Count {
    /// Instructions inside `Simulation::run_with`.
    instructions: u64,
    /// Simulated time of the run (s; all cases of `force-fight`).
    sim_time_s: f64,
    /// Macro steps of the run (all cases of `force-fight`).
    macro_steps: u64,
}

/// Runs `xtask run <scenario> --no-package` as a child under callgrind, collecting only
/// inside `Simulation::run_with`: the instructions counted (the `totals:` line of the
/// callgrind file `dir/<scenario>.out`), with the simulated time and macro steps from the
/// summaries the run wrote to `dir/runs/` (for `force-fight`, the sum over its cases).
fn count_instructions(scenario: &str, dir: &std::path::Path) -> Result<Count, String> {
    let exe = std::env::current_exe().map_err(|e| format!("current_exe: {e}"))?;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let file = dir.join(format!("{scenario}.out"));
    let o = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", file.display()))
        .arg("-q")
        .arg("--toggle-collect=*Simulation::run_with")
        .arg(exe)
        .args(["run", scenario, "--no-package", "--out"])
        .arg(dir.join("runs"))
        .current_dir(root())
        .output()
        .map_err(|e| format!("cannot start valgrind: {e}"))?;
    if !o.status.success() {
        let stderr = String::from_utf8_lossy(&o.stderr);
        let last = stderr.trim().lines().last().unwrap_or("(no message)");
        return Err(format!("the run under callgrind failed: {last}"));
    }
    let text = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    match parse_totals(&text) {
        None => Err(format!("{}: no `totals:` line", file.display())),
        // Nothing counted: the toggle's function name matched no function (renamed, or
        // inlined into its caller).
        Some(0) => Err(format!(
            "{}: no instructions counted inside `Simulation::run_with`",
            file.display()
        )),
        Some(n) => {
            let (sim_time_s, macro_steps) = simulated(&dir.join("runs"), scenario)?;
            Ok(Count {
                instructions: n,
                sim_time_s,
                macro_steps,
            })
        }
    }
}

/// Simulated time (s) and macro steps of the run whose summary is
/// `runs/<scenario>.summary.json`; a summary that lists `case_summaries` (`force-fight`)
/// stands for the sum over those.
fn simulated(runs: &std::path::Path, scenario: &str) -> Result<(f64, u64), String> {
    let read = |name: &str| -> Result<Json, String> {
        let path = runs.join(name);
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    };
    let one = |j: &Json, name: &str| -> Result<(f64, u64), String> {
        match (j["sim_time_s"].as_f64(), j["macro_steps"].as_u64()) {
            (Some(t), Some(n)) => Ok((t, n)),
            _ => Err(format!("{name}: no sim_time_s or macro_steps")),
        }
    };
    let name = format!("{scenario}.summary.json");
    let top = read(&name)?;
    match top["case_summaries"].as_array() {
        None => one(&top, &name),
        Some(cases) => cases.iter().try_fold((0.0, 0), |(t, n), c| {
            let case = c
                .as_str()
                .ok_or_else(|| format!("{name}: a case summary is not a name"))?;
            let (dt, dn) = one(&read(case)?, case)?;
            Ok((t + dt, n + dn))
        }),
    }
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
    fn simulated_time_sums_the_cases() {
        let dir = std::env::temp_dir().join(format!("xtask-bench-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let w = |name: &str, text: &str| std::fs::write(dir.join(name), text).unwrap();
        w(
            "one.summary.json",
            r#"{"sim_time_s": 38.7, "macro_steps": 1934}"#,
        );
        w(
            "ff.summary.json",
            r#"{"case_summaries": ["ff-a.summary.json", "ff-b.summary.json"]}"#,
        );
        w(
            "ff-a.summary.json",
            r#"{"sim_time_s": 150.0, "macro_steps": 15000}"#,
        );
        w(
            "ff-b.summary.json",
            r#"{"sim_time_s": 120.5, "macro_steps": 12050}"#,
        );
        w("bad.summary.json", r#"{"sim_time_s": 1.0}"#);
        assert_eq!(super::simulated(&dir, "one"), Ok((38.7, 1934)));
        assert_eq!(super::simulated(&dir, "ff"), Ok((270.5, 27050)));
        assert!(super::simulated(&dir, "bad").is_err());
        assert!(super::simulated(&dir, "missing").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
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
