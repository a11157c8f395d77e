//! Integration tests with the example FMUs (OscillatorMass, OscillatorSpring, BouncingBall).

mod common;

use common::{exact, fmu_dir, load_scenario, parse_scenario, scratch, workspace};
use master::{
    Coupling, Error, Fmu, InstanceOptions, RunOptions, RunStatus, Simulation, Status, StepPolicy,
    export_ssp,
};

fn quiet() -> RunOptions {
    RunOptions {
        progress: Some(false),
        ..RunOptions::default()
    }
}

/// Max |error| of x1 and x2 against the exact solution over all recorded rows.
fn max_error(series: &master::TimeSeries) -> f64 {
    let x1 = series.column("mass.x").unwrap();
    let x2 = series.column("spring.x").unwrap();
    series
        .time
        .iter()
        .zip(x1.iter().zip(&x2))
        .map(|(&t, (&a, &b))| {
            let (e1, e2) = exact(t);
            (a - e1).abs().max((b - e2).abs())
        })
        .fold(0.0, f64::max)
}

fn oscillator(coupling: Coupling, h: f64) -> master::Scenario {
    let file = match coupling {
        Coupling::GaussSeidel => "scenarios/oscillator.toml",
        Coupling::Jacobi => "scenarios/oscillator-jacobi.toml",
    };
    let mut s = load_scenario(&workspace().join(file));
    s.step.size = h;
    s.output.interval = None;
    s
}

fn run(s: &master::Scenario, tag: &str) -> master::RunReport {
    let dir = scratch(tag);
    let mut sim = Simulation::new(s, dir.join("work")).unwrap();
    sim.run(dir.join("out"), &quiet()).unwrap()
}

#[test]
fn gauss_seidel_oscillator_matches_the_exact_solution() {
    let s = load_scenario(&workspace().join("scenarios/oscillator.toml"));
    let dir = scratch("gs");
    let mut sim = Simulation::new(&s, dir.join("work")).unwrap();
    let report = sim.run(dir.join("out"), &quiet()).unwrap();
    assert_eq!(report.status, RunStatus::Completed);
    assert_eq!(report.macro_steps, 1000);
    assert!((report.end_time - 10.0).abs() < 1e-12);
    assert_eq!(report.series.len(), 1001);
    let err = max_error(&report.series);
    assert!(err < 0.02, "max error {err} with H = 0.01");

    // CSV: header and full-precision rows equal to the in-memory series.
    let csv = std::fs::read_to_string(dir.join("out/oscillator.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,mass.x,mass.v,spring.x,spring.v,spring.F"
    );
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|f| f.parse().unwrap())
        .collect();
    assert_eq!(last[0], 10.0);
    assert_eq!(&last[1..], report.series.row(report.series.len() - 1));

    // Summary.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("out/oscillator.summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["status"], "completed");
    assert_eq!(summary["macro_steps"], 1000);
    assert!((summary["sim_time_s"].as_f64().unwrap() - 10.0).abs() < 1e-12);
    for key in [
        "wall_time_s",
        "real_time_factor",
        "master_overhead_per_step_s",
    ] {
        assert!(summary[key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert!(summary.get("error").is_none());

    // A second run resets the instances and reproduces the first bit for bit.
    let again = sim.run(dir.join("out2"), &quiet()).unwrap();
    assert_eq!(again.series, report.series);
}

#[test]
fn convergence_order_is_one_for_both_schemes() {
    let steps = [0.04, 0.02, 0.01, 0.005];
    for coupling in [Coupling::GaussSeidel, Coupling::Jacobi] {
        let errors: Vec<f64> = steps
            .iter()
            .map(|&h| max_error(&run(&oscillator(coupling, h), &format!("conv-{h}")).series))
            .collect();
        eprintln!("{coupling:?}:");
        for (i, (h, e)) in steps.iter().zip(&errors).enumerate() {
            let order = if i > 0 {
                format!("{:.3}", (errors[i - 1] / e).log2())
            } else {
                "-".into()
            };
            eprintln!("  H = {h:<6} max error = {e:.3e}  observed order = {order}");
        }
        for w in errors.windows(2) {
            let p = (w[0] / w[1]).log2();
            assert!(
                (0.85..1.15).contains(&p),
                "{coupling:?}: observed order {p} (errors {errors:?})"
            );
        }
    }
    // Gauss-Seidel uses newer values than Jacobi, so it is more accurate at equal step.
    let gs = max_error(&run(&oscillator(Coupling::GaussSeidel, 0.01), "cmp-gs").series);
    let jac = max_error(&run(&oscillator(Coupling::Jacobi, 0.01), "cmp-jac").series);
    assert!(gs < jac, "Gauss-Seidel {gs} vs Jacobi {jac}");
}

#[test]
fn jacobi_scenario_file_runs() {
    let s = load_scenario(&workspace().join("scenarios/oscillator-jacobi.toml"));
    assert_eq!(s.coupling, Coupling::Jacobi);
    let dir = scratch("jacobi");
    let mut sim = Simulation::new(&s, dir.join("work")).unwrap();
    let report = sim.run(dir.join("out"), &quiet()).unwrap();
    assert_eq!(report.status, RunStatus::Completed);
    assert!(max_error(&report.series) < 0.05);
    assert!(dir.join("out/oscillator-jacobi.csv").is_file());
    assert!(dir.join("out/oscillator-jacobi.summary.json").is_file());
}

/// A stiff coupling spring with a large communication step makes the explicit coupling
/// unstable: the amplitude grows every macro step until values overflow, and the FMU rejects
/// the non-finite input. That is a genuine mid-run FMU error, independent of the FMUs' own
/// integrator.
const UNSTABLE: &str = r#"
stop_time = 100.0
[step]
size = 0.05
[output]
variables = ["mass.x", "spring.x"]
[[fmu]]
name = "mass"
path = "OscillatorMass.fmu"
[fmu.parameters]
x0 = 1.0
[[fmu]]
name = "spring"
path = "OscillatorSpring.fmu"
[fmu.parameters]
kc = 10000.0
[[connection]]
from = "mass.x"
to = "spring.x1"
[[connection]]
from = "mass.v"
to = "spring.v1"
[[connection]]
from = "spring.F"
to = "mass.F"
"#;

#[test]
fn failing_fmu_keeps_the_csv_and_reports_the_error() {
    let dir = scratch("fail");
    let s = parse_scenario(UNSTABLE, &dir, "unstable");
    let mut sim = Simulation::new(&s, dir.join("work")).unwrap();
    let metrics = RunOptions {
        progress: Some(false),
        metrics: Some(Box::new(|r: &master::RunReport| {
            let mut m = serde_json::Map::new();
            m.insert("rows_seen_by_hook".into(), r.series.len().into());
            m
        })),
    };
    let err = sim.run(dir.join("out"), &metrics).unwrap_err();
    eprintln!("{err}");
    let Error::Fmi(fmi) = &err.error else {
        panic!("expected an FMI error, got {}", err.error)
    };
    assert_eq!(fmi.status, Status::Error);
    let t_fail = fmi.time.unwrap();
    assert!(t_fail > 0.1 && t_fail < 100.0, "failure time {t_fail}");
    assert!(!fmi.messages.is_empty(), "the FMU's log text is attached");
    assert!(err.to_string().contains(&fmi.instance));
    assert_eq!(err.report.status, RunStatus::Error);

    // The rows up to the failure are on disk.
    let csv = std::fs::read_to_string(dir.join("out/unstable.csv")).unwrap();
    let rows = csv.lines().count() - 1;
    assert!(rows > 2, "{rows} rows");
    assert_eq!(rows, err.report.series.len());
    let last_t: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(last_t <= t_fail + 1e-9 && last_t > 0.0);

    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("out/unstable.summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["status"], "error");
    assert_eq!(summary["error"]["instance"], fmi.instance.as_str());
    assert_eq!(summary["error"]["status"], "fmi2Error");
    assert_eq!(summary["error"]["time"].as_f64(), Some(t_fail));
    assert!(!summary["error"]["messages"].as_array().unwrap().is_empty());
    assert_eq!(summary["metrics"]["rows_seen_by_hook"], rows);
}

#[test]
fn variable_step_refines_near_the_stop_condition() {
    let dir = scratch("ball");
    let text = common::BALL_SCENARIO;
    let s = parse_scenario(text, &dir, "ball");
    assert_eq!(s.step.policy, StepPolicy::Variable);
    let mut sim = Simulation::new(&s, dir.join("work")).unwrap();
    let report = sim.run(dir.join("out"), &quiet()).unwrap();
    let RunStatus::Stopped { time, condition } = &report.status else {
        panic!("{:?}", report.status)
    };
    assert!(condition.contains("ball.h < 0.3"));
    // After the first bounce (v = 0.7·sqrt(2 g h0)) the ball rises to 0.49 m and falls back
    // through 0.3 m: the stop must be after the apex and before the second impact.
    let g: f64 = 9.81;
    let t_impact = (2.0 / g).sqrt();
    let v1 = 0.7 * (2.0 * g).sqrt();
    let t_apex = t_impact + v1 / g;
    let t_03 = t_apex + (2.0 * (v1 * v1 / (2.0 * g) - 0.3) / g).sqrt();
    assert!(
        (time - t_03).abs() < 0.01,
        "stopped at {time}, expected {t_03}"
    );
    assert!(
        report.min_step_s < 0.05 && report.min_step_s >= 0.0005 * (1.0 - 1e-9),
        "{}",
        report.min_step_s
    );
    assert!(report.max_step_s <= 0.05 + 1e-12);
    let h = report.series.last("ball.h").unwrap();
    assert!(h < 0.3 && h > 0.29, "h at stop {h}");
}

#[test]
fn scenario_errors_name_variables_units_and_types() {
    let dir = scratch("errors");
    let base = "stop_time = 1.0\n[step]\nsize = 0.1\n\
        [[fmu]]\nname = \"mass\"\npath = \"OscillatorMass.fmu\"\n\
        [[fmu]]\nname = \"spring\"\npath = \"OscillatorSpring.fmu\"\n\
        [[fmu]]\nname = \"ball\"\npath = \"BouncingBall.fmu\"\n";
    let check = |conn: &str, tag: &str| -> String {
        let s = parse_scenario(&format!("{base}[[connection]]\n{conn}\n"), &dir, tag);
        Simulation::new(&s, dir.join(format!("work-{tag}")))
            .unwrap_err()
            .to_string()
    };
    let e = check("from = \"mass.x\"\nto = \"spring.v1\"", "unit");
    assert!(
        e.contains("unit mismatch")
            && e.contains("\"m\"")
            && e.contains("\"m/s\"")
            && e.contains("s^-1"),
        "{e}"
    );
    assert!(e.contains("unit.toml:13 (connection[0])"), "{e}");
    let e = check("from = \"ball.bounces\"\nto = \"mass.F\"", "type");
    assert!(
        e.contains("type mismatch") && e.contains("expected Real, found Integer"),
        "{e}"
    );
    let e = check("from = \"mass.xx\"\nto = \"spring.x1\"", "unknown");
    assert!(
        e.contains("no variable \"xx\"") && e.contains("did you mean: x"),
        "{e}"
    );
    let e = check("from = \"mass.x\"\nto = \"spring.x\"", "notinput");
    assert!(e.contains("only inputs can be connected"), "{e}");

    let s = parse_scenario(
        &format!("{base}[fmu.parameters]\nh0 = true\n"),
        &dir,
        "param",
    );
    let e = Simulation::new(&s, dir.join("work-param"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("parameter ball.h0") && e.contains("found boolean"),
        "{e}"
    );

    let mut s = parse_scenario(base, &dir, "missing");
    s.fmus[0].candidates = vec![dir.join("nope/OscillatorMass.fmu")];
    let e = Simulation::new(&s, dir.join("work-missing"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("FMU \"mass\"")
            && e.contains("not found")
            && e.contains("nope/OscillatorMass.fmu"),
        "{e}"
    );
}

#[test]
fn instance_api_lifecycle_state_and_errors() {
    let fmu = Fmu::load(fmu_dir().join("OscillatorMass.fmu")).unwrap();
    assert_eq!(fmu.version(), "2.0");
    assert_eq!(fmu.types_platform(), "default");
    assert!(
        fmu.library_path()
            .ends_with("binaries/linux64/OscillatorMass.so")
    );
    assert!(fmu.resource_uri().starts_with("file:///"));
    let md = fmu.model_description();
    assert_eq!(
        md.co_simulation.as_ref().unwrap().model_identifier,
        "OscillatorMass"
    );

    // Illegal sequence: the FMU's Error status and its log text come back.
    let mut bad = fmu.instantiate("early").unwrap();
    let e = bad.do_step(0.0, 0.1, true).unwrap_err();
    assert_eq!((e.function, e.status), ("fmi2DoStep", Status::Error));
    assert!(!e.messages.is_empty(), "{e}");
    drop(bad);

    // Wrong GUID: instantiation is refused.
    let opts = InstanceOptions {
        guid: Some("{not-the-guid}".into()),
        ..InstanceOptions::default()
    };
    let e = fmu.instantiate_with("wrong", &opts).unwrap_err();
    assert!(e.to_string().contains("fmi2Instantiate"), "{e}");

    let mut a = fmu.instantiate("a").unwrap();
    a.setup_experiment(None, 0.0, None).unwrap();
    a.enter_initialization_mode().unwrap();
    a.set_real_by_name("x0", 2.0).unwrap();
    a.set_real_by_name("k", 4.0).unwrap();
    a.exit_initialization_mode().unwrap();
    assert_eq!(a.get_real_by_name("x").unwrap(), 2.0);
    assert!(
        a.get_real_by_name("nope")
            .unwrap_err()
            .to_string()
            .contains("has no variable")
    );
    assert!(
        a.set_value("x0", true)
            .unwrap_err()
            .to_string()
            .contains("type mismatch")
    );

    let h = 0.01;
    let mut t = 0.0;
    for _ in 0..10 {
        a.do_step(t, h, true).unwrap();
        t += h;
    }
    let state = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&state).unwrap();
    let (x_saved, t_saved) = (a.get_real_by_name("x").unwrap(), t);
    let mut trajectory = Vec::new();
    for _ in 0..10 {
        a.do_step(t, h, true).unwrap();
        t += h;
        trajectory.push(a.get_real_by_name("x").unwrap());
    }
    // Exact solution x = 2 cos(2t) for k = 4, m = 1, x0 = 2.
    assert!((trajectory[9] - 2.0 * (2.0 * t).cos()).abs() < 1e-9);
    // Restore and replay: bit-identical.
    a.set_fmu_state(&state).unwrap();
    assert_eq!(a.get_real_by_name("x").unwrap(), x_saved);
    let mut t2 = t_saved;
    for &expected in &trajectory {
        a.do_step(t2, h, true).unwrap();
        t2 += h;
        assert_eq!(a.get_real_by_name("x").unwrap(), expected);
    }
    // Through serialization too.
    let restored = a.deserialize_fmu_state(&bytes).unwrap();
    a.set_fmu_state(&restored).unwrap();
    assert_eq!(a.get_real_by_name("x").unwrap(), x_saved);
    a.free_fmu_state(restored).unwrap();
    a.free_fmu_state(state).unwrap();
    assert_eq!(a.last_successful_time().unwrap(), t_saved);

    // Reset: back to Instantiated with start values.
    a.reset().unwrap();
    a.setup_experiment(None, 0.0, None).unwrap();
    a.enter_initialization_mode().unwrap();
    assert_eq!(a.get_real_by_name("k").unwrap(), 1.0, "start value of k");
    a.exit_initialization_mode().unwrap();
    assert_eq!(a.get_real_by_name("x").unwrap(), 1.0, "start value of x0");
    a.terminate().unwrap();

    // Two instances of one FMU stay independent.
    let mut b = fmu.instantiate("b").unwrap();
    let mut c = fmu.instantiate("c").unwrap();
    for (inst, x0) in [(&mut b, 1.0), (&mut c, 3.0)] {
        inst.setup_experiment(None, 0.0, Some(1.0)).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.set_real_by_name("x0", x0).unwrap();
        inst.exit_initialization_mode().unwrap();
    }
    b.do_step(0.0, 0.5, true).unwrap();
    c.do_step(0.0, 0.5, true).unwrap();
    let (xb, xc) = (
        b.get_real_by_name("x").unwrap(),
        c.get_real_by_name("x").unwrap(),
    );
    assert!((xc - 3.0 * xb).abs() < 1e-12, "{xb} {xc}");
    // Instances can move to another thread.
    std::thread::spawn(move || {
        b.do_step(0.5, 0.5, true).unwrap();
        assert!(b.do_step(1.0, 0.5, true).is_err(), "past the stop time");
    })
    .join()
    .unwrap();
}

#[test]
fn ssp_export_has_the_layout_importers_need() {
    let dir = scratch("ssp");
    let s = load_scenario(&workspace().join("scenarios/oscillator.toml"));
    let path = dir.join("oscillator.ssp");
    export_ssp(&s, &path).unwrap();
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let mut names: Vec<String> = zip.file_names().map(str::to_owned).collect();
    names.sort();
    assert_eq!(
        names,
        [
            "SystemStructure.ssd",
            "resources/OscillatorMass.fmu",
            "resources/OscillatorSpring.fmu"
        ]
    );
    let mut ssd = String::new();
    std::io::Read::read_to_string(&mut zip.by_name("SystemStructure.ssd").unwrap(), &mut ssd)
        .unwrap();
    let doc = roxmltree::Document::parse(&ssd).unwrap();
    let ns = "http://ssp-standard.org/SSP1/SystemStructureDescription";
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name((ns, "Connection")))
            .count(),
        3
    );
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name((ns, "Component")))
            .count(),
        2
    );
    let ssv = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name((ssv, "Parameter")))
            .count(),
        12
    );
    // Deterministic archive.
    let again = dir.join("again.ssp");
    export_ssp(&s, &again).unwrap();
    assert_eq!(
        std::fs::read(&path).unwrap(),
        std::fs::read(&again).unwrap()
    );

    // fmpy.ssp and libcosimpy run exported SSPs in `tests/python/test_importers.py` (in the
    // pinned venv of `cargo xtask test`), where they are compared with our master to 1e-9.
}

#[test]
fn master_overhead_per_macro_step() {
    let mut s = oscillator(Coupling::GaussSeidel, 1e-4);
    s.stop_time = 2.0;
    s.output.interval = Some(0.01);
    let report = run(&s, "overhead");
    assert_eq!(report.macro_steps, 20_000);
    let per_step_fmu = report.fmu_step_time_s / report.macro_steps as f64;
    eprintln!(
        "macro steps {}, loop {:.3} s, inside fmi2DoStep {:.3} s ({:.2} us/step), master overhead {:.3} us/step (2 FMUs, 3 connections, 5 recorded)",
        report.macro_steps,
        report.loop_wall_time_s,
        report.fmu_step_time_s,
        per_step_fmu * 1e6,
        report.master_overhead_per_step_s * 1e6
    );
    // Generous bound so that debug builds on a loaded machine pass too.
    assert!(
        report.master_overhead_per_step_s < 200e-6,
        "{}",
        report.master_overhead_per_step_s
    );
}

/// `Fmu::load_cached` unpacks once per archive: a second load from the same directory reuses
/// it (a file placed there survives); another FMU replaces it; a rebuilt archive (one byte
/// changed, same size: only the CRC differs) replaces what an earlier process unpacked, but
/// is refused where this process has loaded the old build's library; and an unpacking
/// without its stamp is redone.
#[test]
fn unpacked_fmus_are_reused_only_for_the_same_archive() {
    use master::fmu::{UNPACKED_STAMP, archive_stamp, extract_fmu};
    let work = scratch("unpack-cache");
    let dir = work.join("inst");
    let ball = fmu_dir().join("BouncingBall.fmu");
    let mass = fmu_dir().join("OscillatorMass.fmu");
    let marker = dir.join("marker");
    let name = |f: &Fmu| f.model_description().model_name.clone();

    let f = Fmu::load_cached(&ball, &dir).unwrap();
    assert_eq!(name(&f), "BouncingBall");
    drop(f);
    std::fs::write(&marker, "x").unwrap();
    let f = Fmu::load_cached(&ball, &dir).unwrap();
    assert_eq!(name(&f), "BouncingBall");
    assert!(marker.exists(), "the same archive was unpacked again");
    drop(f);

    // Another FMU (another library): unpacked afresh.
    let f = Fmu::load_cached(&mass, &dir).unwrap();
    assert_eq!(name(&f), "OscillatorMass");
    assert!(
        !marker.exists(),
        "a different archive reused the old directory"
    );
    drop(f);

    // A rebuild of BouncingBall: one letter of the model description changed.
    let rebuilt = work.join("BouncingBall.fmu");
    {
        use std::io::{Read, Write};
        let mut src = zip::ZipArchive::new(std::fs::File::open(&ball).unwrap()).unwrap();
        let mut out = zip::ZipWriter::new(std::fs::File::create(&rebuilt).unwrap());
        for i in 0..src.len() {
            let mut e = src.by_index(i).unwrap();
            let (n, is_dir) = (e.name().to_string(), e.is_dir());
            let opts = zip::write::SimpleFileOptions::default();
            if is_dir {
                out.add_directory(n, opts).unwrap();
                continue;
            }
            let mut bytes = Vec::new();
            e.read_to_end(&mut bytes).unwrap();
            if n == "modelDescription.xml" {
                let text = String::from_utf8(bytes).unwrap();
                assert!(text.contains("modelName=\"BouncingBall\""));
                bytes = text
                    .replace("modelName=\"BouncingBall\"", "modelName=\"BouncingBalk\"")
                    .into_bytes();
            }
            out.start_file(n, opts).unwrap();
            out.write_all(&bytes).unwrap();
        }
        out.finish().unwrap();
    }
    let (a, b) = (
        archive_stamp(&ball).unwrap(),
        archive_stamp(&rebuilt).unwrap(),
    );
    assert_ne!(a, b);
    assert_eq!(a.len(), b.len(), "the rebuild should differ in a CRC only");

    // This process has loaded the old BouncingBall library from `dir`: refused.
    drop(Fmu::load_cached(&ball, &dir).unwrap());
    let e = Fmu::load_cached(&rebuilt, &dir).unwrap_err().to_string();
    assert!(
        e.contains("stays loaded") && e.contains("BouncingBall.so"),
        "{e}"
    );

    // The old build unpacked by an earlier process: replaced.
    let dir2 = work.join("inst2");
    extract_fmu(&ball, &dir2).unwrap();
    std::fs::write(dir2.join(UNPACKED_STAMP), &a).unwrap();
    let marker2 = dir2.join("marker");
    std::fs::write(&marker2, "x").unwrap();
    let f = Fmu::load_cached(&rebuilt, &dir2).unwrap();
    assert_eq!(name(&f), "BouncingBalk");
    assert!(
        !marker2.exists(),
        "a rebuilt archive reused the old directory"
    );
    drop(f);

    // No stamp (an interrupted unpacking): unpacked again.
    std::fs::write(&marker2, "x").unwrap();
    std::fs::remove_file(dir2.join(UNPACKED_STAMP)).unwrap();
    drop(Fmu::load_cached(&rebuilt, &dir2).unwrap());
    assert!(!marker2.exists(), "a directory without a stamp was reused");
    // No unpacking directories left behind.
    let left: Vec<_> = std::fs::read_dir(&work)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".unpacking-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}
