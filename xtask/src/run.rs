//! `cargo xtask run <scenario>`: package what is missing, run
//! `scenarios/<scenario>.toml` through the co-simulation master and write
//! `out/<scenario>.csv`, `out/<scenario>.summary.json` (with the use case's
//! metrics) and `out/<scenario>.ssp`.

use crate::package::{root, target_dir};
use master::{RunOptions, Scenario, Simulation};
use std::path::PathBuf;

/// Resolve a scenario name or path.
pub fn scenario_path(name: &str) -> PathBuf {
    let p = PathBuf::from(name);
    if p.extension().is_some() && p.exists() {
        return p;
    }
    root().join("scenarios").join(format!("{name}.toml"))
}

/// Parse `run` arguments: `<scenario> [--out DIR] [--no-package]`.
pub fn run_cli(args: &[String]) -> Result<(), String> {
    let Some(name) = args.first() else {
        return Err("usage: cargo xtask run <scenario> [--out DIR] [--no-package] [--plot] [--report-memory]".into());
    };
    let mut out = root().join("out");
    let mut package = true;
    let (mut plot, mut report_memory) = (false, false);
    let mut i = 1;
    while i < args.len() {
        match args[i].as_str() {
            "--out" => {
                out = PathBuf::from(args.get(i + 1).ok_or("--out needs a directory")?);
                i += 1;
            }
            "--no-package" => package = false,
            "--plot" => plot = true,
            "--report-memory" => report_memory = true,
            other => return Err(format!("unknown option `{other}`")),
        }
        i += 1;
    }
    if package {
        crate::package::package(None)?;
    }
    let report = run(name, &out)?;
    if plot {
        crate::plot::plot_report(name, &report, &out)?;
    }
    if report_memory {
        crate::bench::print_peak_memory();
    }
    println!(
        "{}: {} after {:.1} s simulated in {:.3} s wall (real-time factor {:.0}, {} macro steps)",
        report.scenario,
        report.status.as_str(),
        report.sim_time_s,
        report.wall_time_s,
        report.real_time_factor,
        report.macro_steps
    );
    println!(
        "results: {} and {}",
        report.csv_path.display(),
        report.summary_path.display()
    );
    if !report.metrics.is_empty() {
        println!(
            "{}",
            serde_json::to_string_pretty(&report.metrics).unwrap_or_default()
        );
    }
    Ok(())
}

/// Run one scenario; returns the report (the CSV and summary are written even on failure).
pub fn run(name: &str, out: &std::path::Path) -> Result<master::RunReport, String> {
    let path = scenario_path(name);
    let scenario = Scenario::load(&path).map_err(|e| e.to_string())?;
    let work = target_dir().join("master-work").join(&scenario.name);
    let mut sim = Simulation::new(&scenario, &work).map_err(|e| e.to_string())?;
    let options = RunOptions {
        progress: None,
        metrics: crate::metrics::hook(&scenario.name),
    };
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let ssp = out.join(format!("{}.ssp", scenario.name));
    master::export_ssp(&scenario, &ssp).map_err(|e| e.to_string())?;
    match sim.run(out, &options) {
        Ok(r) => Ok(r),
        Err(failed) => Err(format!(
            "{failed}\n(partial results kept in {} and {})",
            failed.report.csv_path.display(),
            failed.report.summary_path.display()
        )),
    }
}
