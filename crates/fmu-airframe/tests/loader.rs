//! Data-folder loading: shipped vehicles load; malformed files name file, line and field;
//! run-time state snapshots round-trip bit for bit.

use environment::wgs84::EarthModel;
use fmu_airframe::aircraft::Aircraft;
use fmu_airframe::model::{Airframe, AirframeState};
use snapshot::{Reader, Snapshot};

fn scratch(name: &str, aero: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("fmu-airframe-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = Aircraft::data_root().join("nesc-cannonball");
    for f in ["geometry.toml", "mass.toml"] {
        std::fs::copy(src.join(f), dir.join(f)).unwrap();
    }
    std::fs::write(dir.join("aero.toml"), aero).unwrap();
    dir
}

#[test]
fn shipped_vehicles_load() {
    for v in ["a320", "nesc-sphere", "nesc-brick", "nesc-cannonball"] {
        let a = Aircraft::builtin(v).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(a.name, v);
    }
    assert_eq!(Aircraft::builtin("a320").unwrap().engines.len(), 2);
}

#[test]
fn malformed_files_name_file_line_and_field() {
    let dir = scratch(
        "bad-axis",
        "# comment\n[[CL]]\nname = \"x\"\ninputs = [\"alpha\"]\nbreakpoints = [[0.0, 0.0]]\nvalues = [1.0, 2.0]\n",
    );
    let e = Aircraft::load(&dir).unwrap_err();
    println!("{e}");
    assert!(
        e.file.ends_with("aero.toml") && e.line == 5 && e.field == "CL.x.breakpoints",
        "{e}"
    );
    let dir = scratch("bad-type", "[[CD]]\nname = \"x\"\nvalue = \"high\"\n");
    let e = Aircraft::load(&dir).unwrap_err();
    println!("{e}");
    assert!(e.line == 3 && e.field == "value", "{e}");
    let dir = scratch(
        "bad-var",
        "[[CD]]\nname = \"x\"\nvalue = 1.0\nmultiply = [\"alfa\"]\n",
    );
    let e = Aircraft::load(&dir).unwrap_err();
    println!("{e}");
    assert!(e.line == 4 && e.message.contains("alfa"), "{e}");
}

#[test]
fn csv_tables_load() {
    let dir = scratch(
        "csv",
        "[[CD]]\nname = \"m\"\ninputs = [\"alpha\", \"mach\"]\ncsv = \"cd.csv\"\n",
    );
    std::fs::write(
        dir.join("cd.csv"),
        "# alpha rows, mach columns\nalpha\\mach, 0.0, 1.0\n0.0, 0.1, 0.2\n1.0, 0.3, 0.4\n",
    )
    .unwrap();
    let mut a = Aircraft::load(&dir).unwrap();
    let x = fmu_airframe::aero::AeroInputs {
        alpha: 0.5,
        mach: 0.5,
        ..Default::default()
    };
    assert!((a.aero.coefficients(&x).cd - 0.25).abs() < 1e-12);
    std::fs::write(dir.join("cd.csv"), "alpha, 0.0, 1.0\n0.0, 0.1, x\n").unwrap();
    let e = Aircraft::load(&dir).unwrap_err();
    assert!(
        e.file.ends_with("cd.csv") && e.line == 2 && e.field == "column 3",
        "{e}"
    );
}

#[test]
fn state_snapshot_round_trips_bit_exact() {
    let mut af = Airframe::new(
        Aircraft::builtin("a320").unwrap(),
        EarthModel::Wgs84Rotating,
    );
    let t = fmu_airframe::trim::TrimTarget {
        lat: 0.5,
        lon: 0.2,
        altitude: 3000.0,
        tas: 140.0,
        heading: 0.3,
        gamma: 0.0,
        mass: 70_000.0,
    };
    af.trim_flight(&t).unwrap();
    af.controls.throttle[0] = 0.9;
    af.step(1.0, 10);
    let mut bytes = Vec::new();
    af.state.save(&mut bytes);
    let mut b = af.clone();
    af.step(2.0, 20);
    let mut restored = AirframeState {
        engines: b.state.engines.clone(),
        mass: b.state.mass.clone(),
        ..Default::default()
    };
    restored.load(&mut Reader::new(&bytes)).unwrap();
    b.state = restored;
    b.step(2.0, 20);
    assert_eq!(
        af.state.body.pos_ecef.x.to_bits(),
        b.state.body.pos_ecef.x.to_bits()
    );
    assert_eq!(af.state.mass.fuel, b.state.mass.fuel);
}
