//! Consistency of the shipped A320-class data files with each other.
//!
//! A surface's actuator may move it anywhere between its limits, so every aerodynamic
//! table over that surface's deflection must cover the whole travel: otherwise a
//! legitimate full deflection is looked up outside the table, held at its end
//! breakpoint, and the Airframe FMU warns of a clamped table.

use fmu_actuators::{ActuatorConfig, Surface, SurfaceConfig};
use fmu_airframe::aero::Var;
use fmu_airframe::aircraft::Aircraft;

/// The deflections (rad) a surface can reach: its command or position limits, widened
/// for the dual-EMA aileron to its structural stops (a runaway drives it there).
fn travel(config: &SurfaceConfig) -> (f64, f64) {
    match config {
        SurfaceConfig::Filter(p) => (p.min, p.max),
        SurfaceConfig::DualEma(p) => (
            p.min.min(p.structure.stop_up),
            p.max.max(p.structure.stop_down),
        ),
    }
}

#[test]
fn aero_tables_cover_the_travel_of_every_actuator() {
    let actuators = ActuatorConfig::load_default().expect("actuators.toml");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/aircraft/a320");
    let aircraft = Aircraft::load(&dir).expect("a320");
    let a = &aircraft.aero;
    let coefficients = [
        ("CL", &a.cl),
        ("CD", &a.cd),
        ("CY", &a.cy),
        ("Cl", &a.c_roll),
        ("Cm", &a.cm),
        ("Cn", &a.cn),
    ];
    let mut checked = 0;
    let mut gaps = Vec::new();
    for surface in Surface::ALL {
        let var = Var::from_name(surface.key()).expect("an aero variable of the surface's name");
        let (lo, hi) = travel(&actuators.surfaces[surface.index()]);
        assert!(lo < hi, "{}: travel {lo}..{hi}", surface.key());
        for (coefficient, terms) in coefficients {
            for term in terms.iter() {
                for (axis, _) in term.inputs().iter().enumerate().filter(|(_, v)| **v == var) {
                    let bp = term.table().axis(axis);
                    let (first, last) = (bp[0], bp[bp.len() - 1]);
                    checked += 1;
                    if lo < first || hi > last {
                        gaps.push(format!(
                            "{} ({coefficient}): {} axis {first}..{last} rad, actuator travel {lo}..{hi} rad",
                            term.name(),
                            surface.key()
                        ));
                    }
                }
            }
        }
    }
    // The A320 set has tables over the flap, elevator and spoiler deflections: a check
    // that found no axis at all would pass for the wrong reason.
    assert!(
        checked >= 5,
        "only {checked} table axes over a surface deflection"
    );
    assert!(
        gaps.is_empty(),
        "tables narrower than the actuator travel:\n{}",
        gaps.join("\n")
    );
}
