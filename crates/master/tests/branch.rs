//! Branch points (issue 7): a run paused at T with `Simulation::run_until` and continued with
//! `Simulation::run_from` reproduces the uninterrupted run bit for bit; overrides at T change
//! the run after T only; variables that cannot be set after initialization are refused.

mod common;

use common::{exact, load_scenario, parse_scenario, scratch, workspace};
use master::{
    Branch, Error, Override, RunOptions, RunReport, RunStatus, Scenario, Simulation, TimeSeries,
};
use std::path::Path;

fn quiet() -> RunOptions {
    RunOptions {
        progress: Some(false),
        ..RunOptions::default()
    }
}

/// Every time and value equal bit for bit.
fn assert_bit_identical(a: &TimeSeries, b: &TimeSeries, what: &str) {
    assert_eq!(a.columns, b.columns, "{what}: columns");
    assert_eq!(a.len(), b.len(), "{what}: rows");
    for (i, (x, y)) in a.time.iter().zip(&b.time).enumerate() {
        assert_eq!(x.to_bits(), y.to_bits(), "{what}: time of row {i}");
    }
    for (i, (x, y)) in a.data.iter().zip(&b.data).enumerate() {
        let (row, col) = (i / a.columns.len(), i % a.columns.len());
        assert_eq!(
            x.to_bits(),
            y.to_bits(),
            "{what}: {} at t = {} ({x} vs {y})",
            a.columns[col],
            a.time[row]
        );
    }
}

fn oscillator(file: &str) -> Scenario {
    load_scenario(&workspace().join("scenarios").join(file))
}

/// The bouncing ball with the variable step and a gated stop condition.
fn ball(dir: &Path) -> Scenario {
    parse_scenario(common::BALL_SCENARIO, dir, "ball")
}

fn pause(sim: &mut Simulation, out: &Path, t: f64) -> (RunReport, Branch) {
    let mut r = sim.run_until(out, &quiet(), t).unwrap();
    let RunStatus::Paused { time } = r.status else {
        panic!("not paused: {:?}", r.status)
    };
    assert!(
        time >= t - 1e-9 && time < t + 0.06,
        "paused at {time} for {t}"
    );
    let b = r.branch.take().expect("a branch");
    assert_eq!(b.time(), time);
    assert_eq!(b.series(), &r.series);
    (r, b)
}

/// Full run, then paused at `t` and continued (on the simulation that paused, which resets
/// its instances, and on a fresh one): identical times, values, statuses, step counts and CSV.
fn check_round_trip(s: &Scenario, t: f64, tag: &str) -> (RunReport, Branch) {
    let dir = scratch(tag);
    let full = Simulation::new(s, dir.join("w0"))
        .unwrap()
        .run(dir.join("full"), &quiet())
        .unwrap();
    let mut sim = Simulation::new(s, dir.join("w1")).unwrap();
    let (paused, branch) = pause(&mut sim, &dir.join("paused"), t);
    assert!(paused.series.len() < full.series.len());
    assert!(branch.state_bytes() > 0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&paused.summary_path).unwrap()).unwrap();
    assert_eq!(summary["status"], "paused");
    assert_eq!(summary["branch"]["time_s"].as_f64(), Some(branch.time()));

    let same = sim
        .run_from(&branch, dir.join("same"), &quiet(), &[])
        .unwrap();
    let mut fresh_sim = Simulation::new(s, dir.join("w2")).unwrap();
    let fresh = fresh_sim
        .run_from(&branch, dir.join("fresh"), &quiet(), &[])
        .unwrap();
    // The branch can be used again; instances initialised before the state is set.
    let again = fresh_sim
        .run_from(&branch, dir.join("again"), &quiet(), &[])
        .unwrap();
    let initialized = fresh_sim
        .run_from_initialized(&branch, dir.join("initialized"), &quiet(), &[])
        .unwrap();
    let mut other = Simulation::new(s, dir.join("w3")).unwrap();
    let initialized_fresh = other
        .run_from_initialized(&branch, dir.join("initialized-fresh"), &quiet(), &[])
        .unwrap();
    // In place, on a simulation paused at its own branch.
    let (_, own) = pause(&mut other, &dir.join("paused-again"), t);
    assert_eq!(own, branch, "the same branch state from a second run");
    let in_place = other
        .resume(&own, dir.join("resumed"), &quiet(), &[])
        .unwrap();
    let msg = other
        .resume(&own, dir.join("resumed-twice"), &quiet(), &[])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("not paused at the branch"), "{msg}");
    let csv = std::fs::read(&full.csv_path).unwrap();
    for (name, r) in [
        ("same", &same),
        ("fresh", &fresh),
        ("again", &again),
        ("initialized", &initialized),
        ("initialized-fresh", &initialized_fresh),
        ("in place", &in_place),
    ] {
        let what = format!("{tag} {name}");
        assert_bit_identical(&full.series, &r.series, &what);
        assert_eq!(r.status, full.status, "{what}");
        assert_eq!(r.macro_steps, full.macro_steps, "{what}");
        assert_eq!(r.min_step_s.to_bits(), full.min_step_s.to_bits(), "{what}");
        assert_eq!(r.max_step_s.to_bits(), full.max_step_s.to_bits(), "{what}");
        assert_eq!(r.end_time.to_bits(), full.end_time.to_bits(), "{what}");
        assert_eq!(r.branched_at, Some(branch.time()), "{what}");
        assert_eq!(
            std::fs::read(&r.csv_path).unwrap(),
            csv,
            "{what}: CSV bytes"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&fresh.summary_path).unwrap()).unwrap();
    assert_eq!(
        summary["branched_from"]["time_s"].as_f64(),
        Some(branch.time())
    );
    assert_eq!(summary["status"], full.status.as_str());
    (full, branch)
}

#[test]
fn a_branch_continued_without_overrides_is_bit_identical_gauss_seidel_and_jacobi() {
    for file in ["oscillator.toml", "oscillator-jacobi.toml"] {
        let s = oscillator(file);
        // On the output grid, and between two output times with a coarser interval.
        check_round_trip(&s, 4.0, &format!("branch-{file}"));
        let mut coarse = s.clone();
        coarse.output.interval = Some(0.25);
        let (full, _) = check_round_trip(&coarse, 3.333, &format!("branch-coarse-{file}"));
        assert_eq!(full.series.len(), 41);
        // Still the oscillator: close to the exact solution at the last row.
        let (x1, _) = exact(10.0);
        assert!((full.series.last("mass.x").unwrap() - x1).abs() < 0.05);
    }
}

#[test]
fn a_branch_continued_without_overrides_is_bit_identical_variable_step() {
    let dir = scratch("branch-ball-src");
    let s = ball(&dir);
    // Before the first bounce (stop gate closed) and after it (gate open, crossing prediction
    // of the stop condition under way).
    for t in [0.3, 0.6, 0.9] {
        let (full, branch) = check_round_trip(&s, t, &format!("branch-ball-{t}"));
        assert!(matches!(full.status, RunStatus::Stopped { .. }));
        assert!(branch.macro_steps() > 0);
    }
}

#[test]
fn an_input_override_changes_the_run_after_the_branch_only() {
    let dir = scratch("branch-override");
    // The coupling force is left unconnected: mass.F is a free input.
    let mut s = oscillator("oscillator.toml");
    s.connections.retain(|c| c.to.to_string() != "mass.F");
    let full = Simulation::new(&s, dir.join("w0"))
        .unwrap()
        .run(dir.join("full"), &quiet())
        .unwrap();
    let mut sim = Simulation::new(&s, dir.join("w1")).unwrap();
    let (_, branch) = pause(&mut sim, &dir.join("paused"), 5.0);
    let pushed = sim
        .run_from(
            &branch,
            dir.join("pushed"),
            &quiet(),
            &[Override::new("mass", "F", 0.5)],
        )
        .unwrap();
    assert_eq!(pushed.series.len(), full.series.len());
    let n = full.series.columns.len();
    for (i, &t) in full.series.time.iter().enumerate() {
        assert_eq!(t.to_bits(), pushed.series.time[i].to_bits());
        let (a, b) = (full.series.row(i), pushed.series.row(i));
        if t <= branch.time() {
            assert!(
                (0..n).all(|c| a[c].to_bits() == b[c].to_bits()),
                "row at t = {t} differs before the branch"
            );
        } else {
            assert!(a != b, "row at t = {t} unchanged after the override");
        }
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&pushed.summary_path).unwrap()).unwrap();
    assert_eq!(summary["branched_from"]["overrides"]["mass.F"], 0.5);

    // A tunable parameter on the variable-step ball: the restitution after the branch.
    let s = ball(&dir);
    let mut sim = Simulation::new(&s, dir.join("w2")).unwrap();
    let full = sim.run(dir.join("ball-full"), &quiet()).unwrap();
    let (_, branch) = pause(&mut sim, &dir.join("ball-paused"), 0.3);
    let bouncier = sim
        .run_from(
            &branch,
            dir.join("ball-e"),
            &quiet(),
            &[Override::new("ball", "e", 0.9)],
        )
        .unwrap();
    let k = branch.series().len();
    assert_bit_identical(
        branch.series(),
        &TimeSeries {
            columns: bouncier.series.columns.clone(),
            time: bouncier.series.time[..k].to_vec(),
            data: bouncier.series.data[..k * 3].to_vec(),
        },
        "ball prefix",
    );
    let (RunStatus::Stopped { time: t_full, .. }, RunStatus::Stopped { time: t_e, .. }) =
        (&full.status, &bouncier.status)
    else {
        panic!("{:?} / {:?}", full.status, bouncier.status)
    };
    // A higher bounce comes back through 0.3 m later.
    assert!(t_e > t_full, "{t_e} vs {t_full}");
}

#[test]
fn overrides_that_cannot_be_set_after_initialization_are_refused_by_name() {
    let dir = scratch("branch-refused");
    let s = oscillator("oscillator.toml");
    let mut sim = Simulation::new(&s, dir.join("w")).unwrap();
    let (_, branch) = pause(&mut sim, &dir.join("paused"), 2.0);
    let refuse = |sim: &mut Simulation, o: Override| {
        let e = sim
            .run_from(&branch, dir.join("refused"), &quiet(), &[o])
            .unwrap_err();
        assert_eq!(e.report.status, RunStatus::Error);
        e.error
    };
    // A fixed parameter.
    let e = refuse(&mut sim, Override::new("mass", "k", 2.0));
    let msg = e.to_string();
    assert!(
        msg.contains("mass.k") && msg.contains("fixed") && msg.contains("tunable"),
        "{msg}"
    );
    // An output.
    let msg = refuse(&mut sim, Override::new("spring", "F", 1.0)).to_string();
    assert!(msg.contains("spring.F") && msg.contains("output"), "{msg}");
    // A connected input.
    let msg = refuse(&mut sim, Override::new("spring", "x1", 1.0)).to_string();
    assert!(
        msg.contains("spring.x1") && msg.contains("connected"),
        "{msg}"
    );
    // Unknown names and wrong types.
    assert!(matches!(
        refuse(&mut sim, Override::new("mass", "kk", 1.0)),
        Error::UnknownVariable { .. }
    ));
    assert!(matches!(
        refuse(&mut sim, Override::new("wall", "k", 1.0)),
        Error::UnknownInstance { .. }
    ));
    assert!(matches!(
        refuse(&mut sim, Override::new("mass", "F", true)),
        Error::TypeMismatch { .. }
    ));
    // The summary of a refused continuation has the error.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("refused/oscillator.summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["status"], "error");

    // After the refusals the branch still continues, bit-identical to a full run.
    let cont = sim
        .run_from(&branch, dir.join("ok"), &quiet(), &[])
        .unwrap();
    let full = sim.run(dir.join("full"), &quiet()).unwrap();
    assert_bit_identical(&full.series, &cont.series, "after refusals");
}

#[test]
fn a_branch_is_refused_by_a_differently_built_scenario() {
    let dir = scratch("branch-structure");
    let gs = oscillator("oscillator.toml");
    let mut sim = Simulation::new(&gs, dir.join("w0")).unwrap();
    let (_, branch) = pause(&mut sim, &dir.join("paused"), 2.0);

    // Other coupling (the Jacobi file has another name too; rename it to get to the coupling).
    let mut jacobi = oscillator("oscillator-jacobi.toml");
    jacobi.name = gs.name.clone();
    let mut other = Simulation::new(&jacobi, dir.join("w1")).unwrap();
    let msg = other
        .run_from(&branch, dir.join("jacobi"), &quiet(), &[])
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("coupling") && msg.contains(&format!("{:016x}", branch.fingerprint())),
        "{msg}"
    );

    // Other stop time and parameters are allowed; a stop time before the branch is not.
    let mut longer = gs.clone();
    longer.stop_time = 12.0;
    let mut sim2 = Simulation::new(&longer, dir.join("w2")).unwrap();
    let msg = sim2
        .run_from(&branch, dir.join("longer"), &quiet(), &[])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("stop time 10 s"), "{msg}");
    let mut shorter = gs.clone();
    shorter.stop_time = 6.0;
    let mut sim3 = Simulation::new(&shorter, dir.join("w3")).unwrap();
    let r = sim3
        .run_from(&branch, dir.join("shorter"), &quiet(), &[])
        .unwrap();
    assert_eq!(r.end_time, 6.0);
    shorter.stop_time = 1.0;
    let mut sim4 = Simulation::new(&shorter, dir.join("w4")).unwrap();
    let msg = sim4
        .run_from(&branch, dir.join("before"), &quiet(), &[])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("not before stop_time"), "{msg}");

    // A pause after the stop time completes the run without a branch.
    let r = sim.run_until(dir.join("late"), &quiet(), 20.0).unwrap();
    assert_eq!(r.status, RunStatus::Completed);
    assert!(r.branch.is_none());
}
