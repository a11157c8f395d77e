//! NASA NESC atmospheric check cases 1–6 and 9 (NASA/TM-2015-218675) at the physics level.
//!
//! Each case is flown with our EOM, the vehicle loaded from `data/aircraft/nesc-*`, and
//! compared every 0.1 s with the ensemble of NASA tools in `shared/nesc/Atmos_NN_*/`:
//! |ours − ensemble mean| must stay within the column's largest tool spread over the run
//! plus a small stated floor (`FLOORS`). Tools the README names as outliers for a column
//! group are left out of the ensemble for that group (sim_02 attitude in cases 2–3, sim_02
//! entirely in cases 4–5). The measured errors are printed (`cargo test -- --nocapture`).

use std::collections::BTreeMap;
use std::path::PathBuf;

use environment::Vec3;
use environment::wgs84::{EarthModel, Geodetic};
use fmu_airframe::aircraft::Aircraft;
use fmu_airframe::model::Airframe;

const FT: f64 = 0.3048; // exact
const D2R: f64 = std::f64::consts::PI / 180.0;

/// (column, group, floor). Floors: a few times the integrator/format noise of our side.
const COLUMNS: &[(&str, &str, f64)] = &[
    ("altitudeMsl_ft", "pos", 0.01),
    ("latitude_deg", "pos", 1e-8),
    ("longitude_deg", "pos", 1e-8),
    ("feVelocity_ft_s_X", "vel", 0.002),
    ("feVelocity_ft_s_Y", "vel", 0.002),
    ("feVelocity_ft_s_Z", "vel", 0.002),
    ("eulerAngle_deg_Yaw", "att", 0.01),
    ("eulerAngle_deg_Pitch", "att", 0.01),
    ("eulerAngle_deg_Roll", "att", 0.01),
    ("bodyAngularRateWrtEi_deg_s_Roll", "rate", 1e-4),
    ("bodyAngularRateWrtEi_deg_s_Pitch", "rate", 1e-4),
    ("bodyAngularRateWrtEi_deg_s_Yaw", "rate", 1e-4),
];

fn nesc_dir() -> PathBuf {
    tests::nesc_dir()
}

/// time (in 0.1 s ticks) → column → value, for one tool file.
type Run = BTreeMap<i64, BTreeMap<String, f64>>;

fn read_csv(path: &std::path::Path) -> Run {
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

struct Case {
    folder: &'static str,
    num: u32,
    vehicle: &'static str,
    earth: EarthModel,
    h0_ft: f64,
    v_ned_ft: [f64; 3],
    euler_deg: [f64; 3],
    pqr_deg: [f64; 3],
    clear_aero: bool,
    /// (tool, group or "all") left out of the ensemble.
    exclude: &'static [(&'static str, &'static str)],
}

fn wrap180(x: f64) -> f64 {
    (x + 180.0).rem_euclid(360.0) - 180.0
}

fn run_case(c: &Case) {
    let dir = nesc_dir().join(c.folder);
    let mut tools: Vec<(String, Run)> = Vec::new();
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    names.sort();
    for p in names {
        let stem = p.file_stem().unwrap().to_string_lossy().to_string();
        let tool = stem.rsplit('_').next().unwrap().to_string();
        tools.push((format!("sim_{tool}"), read_csv(&p)));
    }
    assert!(tools.len() >= 3, "{}: NASA data missing", c.folder);

    // Our simulation.
    let mut ac = Aircraft::builtin(c.vehicle).unwrap();
    if c.clear_aero {
        let a = &mut ac.aero;
        for l in [
            &mut a.cl,
            &mut a.cd,
            &mut a.cy,
            &mut a.c_roll,
            &mut a.cm,
            &mut a.cn,
        ] {
            l.clear();
        }
    }
    let mut af = Airframe::new(ac, c.earth);
    af.state.body = af.eom.state_from(
        Geodetic::new(0.0, 0.0, c.h0_ft * FT),
        Vec3::from_array(c.v_ned_ft) * FT,
        (
            c.euler_deg[2] * D2R,
            c.euler_deg[1] * D2R,
            c.euler_deg[0] * D2R,
        ),
        Vec3::from_array(c.pqr_deg) * D2R,
    );
    af.reset_alpha_memory();
    let mut ours: BTreeMap<i64, [f64; 12]> = BTreeMap::new();
    let sample = |af: &Airframe| {
        let g = af.eom.geodetic(&af.state.body);
        let v = af.eom.vel_ned(&af.state.body);
        let (phi, th, psi) = af.eom.euler(&af.state.body);
        let w = af.state.body.omega_bi;
        [
            g.h / FT,
            g.lat / D2R,
            g.lon / D2R,
            v.x / FT,
            v.y / FT,
            v.z / FT,
            psi / D2R,
            th / D2R,
            phi / D2R,
            w.x / D2R,
            w.y / D2R,
            w.z / D2R,
        ]
    };
    ours.insert(0, sample(&af));
    for tick in 1..=300 {
        af.step(0.1, 20); // 5 ms RK4 substeps
        ours.insert(tick, sample(&af));
    }

    println!("NESC case {:02} ({}):", c.num, c.folder);
    // Columns with data of at least two NASA tools, compared below.
    let mut compared = 0;
    for (k, (col, group, floor)) in COLUMNS.iter().enumerate() {
        let is_angle = *group == "att";
        let mut spread_max: f64 = 0.0;
        let mut err_max: f64 = 0.0;
        let mut err_t = 0;
        let mut used_any = false;
        for (tick, mine) in &ours {
            let mut vals = Vec::new();
            for (tool, run) in &tools {
                if c.exclude
                    .iter()
                    .any(|(t, g)| t == tool && (*g == "all" || g == group))
                {
                    continue;
                }
                if let Some(v) = run
                    .get(tick)
                    .and_then(|r| r.get(*col))
                    .filter(|v| v.is_finite())
                {
                    vals.push(*v);
                }
            }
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
            let d = mine[k] - r0;
            let e = (if is_angle { wrap180(d) } else { d } - mean).abs();
            if e > err_max {
                err_max = e;
                err_t = *tick;
            }
        }
        if !used_any {
            continue;
        }
        compared += 1;
        let tol = spread_max + floor;
        println!(
            "  {col:34} max |ours-mean| {err_max:10.3e} at t={:4.1}  spread {spread_max:9.2e}  tol {tol:9.2e}",
            err_t as f64 / 10.0
        );
        assert!(
            err_max <= tol,
            "case {:02} {col}: error {err_max:e} > tolerance {tol:e} at t = {}",
            c.num,
            err_t as f64 / 10.0
        );
    }
    // Every column has NASA data (a column left without any would pass unchecked).
    assert_eq!(
        compared,
        COLUMNS.len(),
        "case {:02}: columns compared",
        c.num
    );
}

#[test]
fn nesc_01_dropped_sphere() {
    run_case(&Case {
        folder: "Atmos_01_DroppedSphere",
        num: 1,
        vehicle: "nesc-sphere",
        earth: EarthModel::Wgs84Rotating,
        h0_ft: 30_000.0,
        v_ned_ft: [0.0; 3],
        euler_deg: [0.0; 3],
        pqr_deg: [0.0; 3],
        clear_aero: false,
        exclude: &[],
    });
}

#[test]
fn nesc_02_tumbling_brick_no_damping() {
    run_case(&Case {
        folder: "Atmos_02_TumblingBrickNoDamping",
        num: 2,
        vehicle: "nesc-brick",
        earth: EarthModel::Wgs84Rotating,
        h0_ft: 30_000.0,
        v_ned_ft: [0.0; 3],
        euler_deg: [0.0; 3],
        pqr_deg: [10.0, 20.0, 30.0],
        clear_aero: true,
        exclude: &[("sim_02", "att")],
    });
}

#[test]
fn nesc_03_tumbling_brick_damping() {
    run_case(&Case {
        folder: "Atmos_03_TumblingBrickDamping",
        num: 3,
        vehicle: "nesc-brick",
        earth: EarthModel::Wgs84Rotating,
        h0_ft: 30_000.0,
        v_ned_ft: [0.0; 3],
        euler_deg: [0.0; 3],
        pqr_deg: [10.0, 20.0, 30.0],
        clear_aero: false,
        exclude: &[("sim_02", "att")],
    });
}

#[test]
fn nesc_04_sphere_round_nonrotating() {
    run_case(&Case {
        folder: "Atmos_04_DroppedSphereRoundNonRotation",
        num: 4,
        vehicle: "nesc-cannonball",
        earth: EarthModel::RoundNonRotating,
        h0_ft: 30_000.0,
        v_ned_ft: [0.0; 3],
        euler_deg: [0.0; 3],
        pqr_deg: [10.0, 20.0, 30.0],
        clear_aero: false,
        exclude: &[("sim_02", "all")],
    });
}

#[test]
fn nesc_05_sphere_round_rotating() {
    run_case(&Case {
        folder: "Atmos_05_DroppedSphereRoundRotation",
        num: 5,
        vehicle: "nesc-cannonball",
        earth: EarthModel::RoundRotating,
        h0_ft: 30_000.0,
        v_ned_ft: [0.0; 3],
        euler_deg: [0.0; 3],
        pqr_deg: [10.0, 20.0, 30.0],
        clear_aero: false,
        exclude: &[("sim_02", "all")],
    });
}

#[test]
fn nesc_06_sphere_ellipsoid() {
    run_case(&Case {
        folder: "Atmos_06_DroppedSphereEllipsoidalNoWind",
        num: 6,
        vehicle: "nesc-cannonball",
        earth: EarthModel::Wgs84Rotating,
        h0_ft: 30_000.0,
        v_ned_ft: [0.0; 3],
        euler_deg: [0.0; 3],
        pqr_deg: [0.0; 3],
        clear_aero: false,
        exclude: &[],
    });
}

#[test]
fn nesc_09_eastward_cannonball() {
    run_case(&Case {
        folder: "Atmos_09_EastwardCannonball",
        num: 9,
        vehicle: "nesc-cannonball",
        earth: EarthModel::Wgs84Rotating,
        h0_ft: 0.0,
        v_ned_ft: [0.0, 1000.0, -1000.0],
        euler_deg: [90.0, 0.0, 0.0],
        pqr_deg: [0.0, -0.004_178_074_2, 0.0],
        clear_aero: false,
        exclude: &[],
    });
}
