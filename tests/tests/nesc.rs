//! NASA NESC atmospheric check cases 1–6 and 9 (NASA/TM-2015-218675) through the packaged
//! `Airframe.fmu` and the co-simulation master: `scenarios/nesc-NN.toml` is run with
//! `master::Simulation` and every 0.1 s row is compared with the ensemble of NASA tools in
//! `../shared/nesc/Atmos_NN_*/` with the rule of the physics-level test
//! (`crates/fmu-airframe/tests/nesc.rs`): |ours − ensemble mean| ≤ the column's largest tool
//! spread over the run + a stated floor; documented outlier tools are left out per column group.
//!
//! Needs `target/fmu/Airframe.fmu` (`cargo xtask package Airframe`; `cargo xtask test` packages
//! before it runs the cargo tests) and fails with that advice when it is missing. Run with
//! `-- --nocapture` to see the errors.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use master::{RunOptions, Scenario, Simulation};

const FT: f64 = 0.3048;
const D2R: f64 = std::f64::consts::PI / 180.0;
const SLUG_FT3: f64 = 515.378_818_6; // kg/m³ per slug/ft³
const PSF: f64 = 47.880_258_98; // Pa per lbf/ft²

/// (NASA column, group, floor, our column, factor from our SI value to the NASA unit).
type Col = (&'static str, &'static str, f64, &'static str, f64);
const COLUMNS: &[Col] = &[
    ("altitudeMsl_ft", "pos", 0.01, "nesc.nav.h", 1.0 / FT),
    ("latitude_deg", "pos", 1e-8, "nesc.nav.lat", 1.0 / D2R),
    ("longitude_deg", "pos", 1e-8, "nesc.nav.lon", 1.0 / D2R),
    ("feVelocity_ft_s_X", "vel", 0.002, "nesc.nav.vn", 1.0 / FT),
    ("feVelocity_ft_s_Y", "vel", 0.002, "nesc.nav.ve", 1.0 / FT),
    ("feVelocity_ft_s_Z", "vel", 0.002, "nesc.nav.vd", 1.0 / FT),
    ("eulerAngle_deg_Yaw", "att", 0.01, "nesc.att.psi", 1.0 / D2R),
    (
        "eulerAngle_deg_Pitch",
        "att",
        0.01,
        "nesc.att.theta",
        1.0 / D2R,
    ),
    (
        "eulerAngle_deg_Roll",
        "att",
        0.01,
        "nesc.att.phi",
        1.0 / D2R,
    ),
    (
        "bodyAngularRateWrtEi_deg_s_Roll",
        "rate",
        1e-4,
        "nesc.imu.p",
        1.0 / D2R,
    ),
    (
        "bodyAngularRateWrtEi_deg_s_Pitch",
        "rate",
        1e-4,
        "nesc.imu.q",
        1.0 / D2R,
    ),
    (
        "bodyAngularRateWrtEi_deg_s_Yaw",
        "rate",
        1e-4,
        "nesc.imu.r",
        1.0 / D2R,
    ),
    // Atmosphere at the vehicle (US 1976): floors of 0.01 % of a typical value.
    (
        "speedOfSound_ft_s",
        "atm",
        0.1,
        "nesc.air.sound_speed",
        1.0 / FT,
    ),
    (
        "airDensity_slug_ft3",
        "atm",
        1e-7,
        "nesc.air.rho",
        1.0 / SLUG_FT3,
    ),
    (
        "ambientPressure_lbf_ft2",
        "atm",
        0.2,
        "nesc.air.p_static",
        1.0 / PSF,
    ),
    (
        "ambientTemperature_dgR",
        "atm",
        0.05,
        "nesc.air.t_static",
        1.8,
    ),
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn fmu_present() -> bool {
    let mut dirs = vec![root().join("target")];
    if let Ok(t) = std::env::var("CARGO_TARGET_DIR") {
        dirs.push(PathBuf::from(t));
    }
    dirs.iter().any(|d| d.join("fmu/Airframe.fmu").is_file())
}

/// time (in 0.1 s ticks) → column → value, for one tool file.
type Run = BTreeMap<i64, BTreeMap<String, f64>>;

fn read_csv(path: &Path) -> Run {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').map(str::trim).collect();
    let mut out = Run::new();
    for l in lines {
        let v: Vec<f64> = l
            .split(',')
            .map(|s| s.trim().parse().unwrap_or(f64::NAN))
            .collect();
        let t = v[0];
        let tick = (t * 10.0).round() as i64;
        if ((t * 10.0) - tick as f64).abs() > 1e-3 {
            continue; // sim_05's 100 Hz rows between the 0.1 s rows
        }
        let row = head
            .iter()
            .zip(&v)
            .map(|(h, x)| (h.to_string(), *x))
            .collect();
        out.insert(tick, row);
    }
    out
}

fn wrap180(x: f64) -> f64 {
    (x + 180.0).rem_euclid(360.0) - 180.0
}

/// Run `scenarios/nesc-NN.toml` and compare. `exclude`: (tool, group or "all").
fn run_case(num: &str, folder: &str, exclude: &[(&str, &str)]) {
    assert!(
        fmu_present(),
        "nesc-{num}: target/fmu/Airframe.fmu is missing; run `cargo xtask package Airframe` \
         (`cargo xtask test` packages every FMU before the cargo tests)"
    );
    let dir = tests::nesc_dir().join(folder);
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    names.sort();
    let tools: Vec<(String, Run)> = names
        .iter()
        .map(|p| {
            let stem = p.file_stem().unwrap().to_string_lossy().to_string();
            let tool = stem.rsplit('_').next().unwrap().to_string();
            (format!("sim_{tool}"), read_csv(p))
        })
        .collect();
    assert!(tools.len() >= 3, "{folder}: NASA data missing");

    let scenario = Scenario::load(root().join(format!("scenarios/nesc-{num}.toml"))).unwrap();
    let work = root().join("target/master-work/test-nesc").join(num);
    let out = root().join("target/test-results/nesc");
    let mut sim = Simulation::new(&scenario, &work).unwrap_or_else(|e| panic!("{e}"));
    let report = sim
        .run(&out, &RunOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let s = &report.series;
    assert_eq!(s.len(), 301, "rows");

    println!("NESC case {num} ({folder}) through Airframe.fmu:");
    // Columns with data of at least two NASA tools, compared below.
    let mut compared = 0;
    for (col, group, floor, ours_col, factor) in COLUMNS {
        let is_angle = *group == "att";
        let ours = s
            .column(ours_col)
            .unwrap_or_else(|| panic!("column {ours_col} not recorded"));
        let mut spread_max: f64 = 0.0;
        let mut err_max: f64 = 0.0;
        let mut err_t = 0.0;
        let mut used_any = false;
        for (row, t) in s.time.iter().enumerate() {
            let tick = (t * 10.0).round() as i64;
            let vals: Vec<f64> = tools
                .iter()
                .filter(|(tool, _)| {
                    !exclude
                        .iter()
                        .any(|(t, g)| t == tool && (*g == "all" || g == group))
                })
                .filter_map(|(_, run)| run.get(&tick).and_then(|r| r.get(*col)).copied())
                .filter(|v| v.is_finite())
                .collect();
            if vals.len() < 2 {
                continue;
            }
            used_any = true;
            let r0 = vals[0];
            let rel: Vec<f64> = vals
                .iter()
                .map(|v| if is_angle { wrap180(v - r0) } else { v - r0 })
                .collect();
            let mean = rel.iter().sum::<f64>() / rel.len() as f64;
            let lo = rel.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = rel.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            spread_max = spread_max.max(hi - lo);
            let d = ours[row] * factor - r0;
            let e = (if is_angle { wrap180(d) } else { d } - mean).abs();
            if e > err_max {
                err_max = e;
                err_t = *t;
            }
        }
        if !used_any {
            continue;
        }
        compared += 1;
        let tol = spread_max + floor;
        println!(
            "  {col:34} max |ours-mean| {err_max:10.3e} at t={err_t:4.1}  spread {spread_max:9.2e}  tol {tol:9.2e}"
        );
        assert!(
            err_max <= tol,
            "case {num} {col}: error {err_max:e} > tolerance {tol:e} at t = {err_t}"
        );
    }
    // Every column has NASA data (a column left without any would pass unchecked).
    assert_eq!(compared, COLUMNS.len(), "case {num}: columns compared");
}

#[test]
fn nesc_01_dropped_sphere() {
    run_case("01", "Atmos_01_DroppedSphere", &[]);
}

#[test]
fn nesc_02_tumbling_brick_no_damping() {
    run_case(
        "02",
        "Atmos_02_TumblingBrickNoDamping",
        &[("sim_02", "att")],
    );
}

#[test]
fn nesc_03_tumbling_brick_damping() {
    run_case("03", "Atmos_03_TumblingBrickDamping", &[("sim_02", "att")]);
}

#[test]
fn nesc_04_sphere_round_nonrotating() {
    run_case(
        "04",
        "Atmos_04_DroppedSphereRoundNonRotation",
        &[("sim_02", "all")],
    );
}

#[test]
fn nesc_05_sphere_round_rotating() {
    run_case(
        "05",
        "Atmos_05_DroppedSphereRoundRotation",
        &[("sim_02", "all")],
    );
}

#[test]
fn nesc_06_sphere_ellipsoid() {
    run_case("06", "Atmos_06_DroppedSphereEllipsoidalNoWind", &[]);
}

#[test]
fn nesc_09_eastward_cannonball() {
    run_case("09", "Atmos_09_EastwardCannonball", &[]);
}
