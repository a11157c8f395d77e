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
/// `force-fight` runs its case loop ([`run_force_fight`]).
pub fn run(name: &str, out: &std::path::Path) -> Result<master::RunReport, String> {
    let path = scenario_path(name);
    let scenario = Scenario::load(&path).map_err(|e| e.to_string())?;
    if scenario.name == "force-fight" {
        return run_force_fight(&scenario, out);
    }
    run_scenario(&scenario, out)
}

/// The force-fight cases of the Actuators FMU (`ff.case` 0..6).
pub const FORCE_FIGHT_CASES: [&str; 7] = [
    "none",
    "gain",
    "delay",
    "offset",
    "stuck",
    "runaway-up",
    "runaway-down",
];

/// `force-fight`: the scenario once per actuator case (`actuators` parameter `ff.case`
/// 0..6), each written as `force-fight-<case>.csv/.summary.json`, then
/// `force-fight.summary.json` with every case's metrics under `metrics.cases` and the
/// largest roll and heading differences from the case without deviation. Returns the report
/// of the case without deviation (its series, CSV and plots), carrying the combined metrics
/// and the timing of all seven cases together: simulated and wall time, macro steps, time
/// in `fmi2DoStep`, and the real-time factor of the whole loop over the cases.
fn run_force_fight(base: &Scenario, out: &std::path::Path) -> Result<master::RunReport, String> {
    use master::scenario::{Located, ParamValue};
    use serde_json::{Map, Value as Json};
    let act = base
        .instance_index("actuators")
        .ok_or("force-fight: the scenario has no `actuators` instance")?;
    let mut cases = Map::new();
    let mut reports = Vec::new();
    let mut failed = Vec::new();
    for (k, case) in FORCE_FIGHT_CASES.iter().enumerate() {
        let mut sc = base.clone();
        sc.name = format!("force-fight-{case}");
        let f = &mut sc.fmus[act];
        f.parameters.retain(|p| p.value.0 != "ff.case");
        f.parameters.push(Located {
            value: ("ff.case".into(), ParamValue::Integer(k as i64)),
            location: f.location.clone(),
        });
        match run_scenario(&sc, out) {
            Ok(r) => {
                println!(
                    "{}: {} ({:.1} s simulated in {:.2} s wall)",
                    r.scenario,
                    r.status.as_str(),
                    r.sim_time_s,
                    r.wall_time_s
                );
                let mut m = r.metrics.clone();
                m.insert("ff.case".into(), Json::from(k));
                m.insert("status".into(), Json::from(r.status.as_str()));
                cases.insert((*case).into(), Json::Object(m));
                reports.push(r);
            }
            Err(e) => {
                failed.push(format!("case {case}: {e}"));
            }
        }
    }
    if !failed.is_empty() {
        return Err(format!("force-fight: {}", failed.join("\n")));
    }
    // Euler angles of each case against the case without deviation.
    let reference = &reports[0];
    let diff = |r: &master::RunReport, name: &str| -> f64 {
        let (Some(a), Some(b)) = (r.series.column(name), reference.series.column(name)) else {
            return f64::NAN;
        };
        a.iter().zip(&b).fold(0.0_f64, |m, (x, y)| {
            let d = (x - y + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            m.max(d.abs())
        })
    };
    let mut metrics = Map::new();
    let (mut max_dphi, mut max_dpsi) = (0.0_f64, 0.0_f64);
    for (r, case) in reports.iter().zip(FORCE_FIGHT_CASES) {
        let dphi = diff(r, "airframe.att.phi").to_degrees();
        let dpsi = diff(r, "airframe.att.psi").to_degrees();
        max_dphi = max_dphi.max(dphi);
        max_dpsi = max_dpsi.max(dpsi);
        if let Some(Json::Object(m)) = cases.get_mut(case) {
            m.insert("max_roll_difference_deg".into(), num(dphi));
            m.insert("max_heading_difference_deg".into(), num(dpsi));
        }
    }
    metrics.insert("cases".into(), Json::Object(cases));
    metrics.insert("max_roll_difference_deg".into(), num(max_dphi));
    metrics.insert("max_heading_difference_deg".into(), num(max_dpsi));
    let total = |f: fn(&master::RunReport) -> f64| reports.iter().map(f).sum::<f64>();
    let (sim_time, wall_time) = (total(|r| r.sim_time_s), total(|r| r.wall_time_s));
    let (loop_wall, fmu_step) = (total(|r| r.loop_wall_time_s), total(|r| r.fmu_step_time_s));
    let macro_steps: u64 = reports.iter().map(|r| r.macro_steps).sum();
    let overhead = (loop_wall - fmu_step).max(0.0) / macro_steps.max(1) as f64;
    let mut report = reports.swap_remove(0);
    report.scenario = base.name.clone();
    report.sim_time_s = sim_time;
    report.wall_time_s = wall_time;
    report.loop_wall_time_s = loop_wall;
    report.fmu_step_time_s = fmu_step;
    report.macro_steps = macro_steps;
    report.master_overhead_per_step_s = overhead;
    report.real_time_factor = if wall_time > 0.0 {
        sim_time / wall_time
    } else {
        f64::INFINITY
    };
    report.metrics = metrics.clone();
    report.summary_path = out.join(format!("{}.summary.json", base.name));
    let summary = serde_json::json!({
        "scenario": base.name,
        "status": "completed",
        "cases": FORCE_FIGHT_CASES,
        "case_summaries": FORCE_FIGHT_CASES
            .iter()
            .map(|c| format!("force-fight-{c}.summary.json"))
            .collect::<Vec<_>>(),
        "metrics": Json::Object(metrics),
    });
    std::fs::write(
        &report.summary_path,
        serde_json::to_string_pretty(&summary).unwrap_or_default(),
    )
    .map_err(|e| format!("{}: {e}", report.summary_path.display()))?;
    Ok(report)
}

fn num(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

/// Run a loaded scenario.
fn run_scenario(scenario: &Scenario, out: &std::path::Path) -> Result<master::RunReport, String> {
    let work = target_dir().join("master-work").join(&scenario.name);
    let mut sim = Simulation::new(scenario, &work).map_err(|e| e.to_string())?;
    let options = RunOptions {
        progress: None,
        metrics: crate::metrics::hook(&scenario.name),
    };
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let ssp = out.join(format!("{}.ssp", scenario.name));
    master::export_ssp(scenario, &ssp).map_err(|e| e.to_string())?;
    match sim.run(out, &options) {
        Ok(r) => Ok(r),
        Err(failed) => Err(format!(
            "{failed}\n(partial results kept in {} and {})",
            failed.report.csv_path.display(),
            failed.report.summary_path.display()
        )),
    }
}
