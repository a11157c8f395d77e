//! The Actuators FMU through the kit's pure-Rust harness: the right-aileron model switch.

use build_fmu::harness::Harness;
use fmu_actuators::Actuators;
use std::path::PathBuf;

fn harness() -> Harness<Actuators> {
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data");
    Harness::new(Some(data)).unwrap()
}

/// Right aileron command steps of 2 deg at t = 0.1 s, 10 ms steps for 1 s: the right
/// surface deflection history, the twist moment and EMA 1's rod force.
fn run(dual_ema: bool) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut h = harness();
    h.set_bool("aileron_right.dual_ema", dual_ema).unwrap();
    h.set_real("air.qbar", 12_000.0).unwrap();
    h.set_real("air.mach", 0.7).unwrap();
    h.init(0.0, None).unwrap();
    let (mut right, mut twist, mut force) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..100 {
        let cmd = if k >= 10 { 2f64.to_radians() } else { 0.0 };
        h.set_real("cmd.aileron.right", cmd).unwrap();
        h.set_real("cmd.aileron.left", cmd).unwrap();
        h.step(0.01).unwrap();
        right.push(h.real("surface.aileron.right"));
        twist.push(h.real("aileron.twist_moment"));
        force.push(h.real("ema1.force"));
    }
    (right, twist, force)
}

#[test]
fn filter_right_aileron_follows_the_left_one() {
    let mut h = harness();
    h.set_bool("aileron_right.dual_ema", false).unwrap();
    h.init(0.0, None).unwrap();
    for k in 0..100 {
        let cmd = if k >= 10 { 2f64.to_radians() } else { 0.0 };
        h.set_real("cmd.aileron.right", cmd).unwrap();
        h.set_real("cmd.aileron.left", cmd).unwrap();
        h.step(0.01).unwrap();
        // Same filter, same command: identical surfaces, no EMA outputs.
        assert_eq!(
            h.real("surface.aileron.right").to_bits(),
            h.real("surface.aileron.left").to_bits(),
            "step {k}"
        );
        assert_eq!(h.real("ema1.force"), 0.0);
        assert_eq!(h.real("aileron.twist_moment"), 0.0);
    }
    assert!((h.real("surface.aileron.right") - 2f64.to_radians()).abs() < 1e-3);
}

#[test]
fn dual_ema_and_filter_reach_the_same_deflection() {
    let (ema, _, force) = run(true);
    let (filter, twist_f, force_f) = run(false);
    // Both settle on the command (the EMAs with their hinge-moment compliance).
    let target = 2f64.to_radians();
    assert!((ema[99] - target).abs() < 0.05 * target, "{}", ema[99]);
    assert!(
        (filter[99] - target).abs() < 1e-3 * target,
        "{}",
        filter[99]
    );
    // The EMAs carry the hinge moment; the filter has no rods.
    assert!(force[99].abs() > 10.0, "rod force {}", force[99]);
    assert!(force_f.iter().all(|f| *f == 0.0) && twist_f.iter().all(|t| *t == 0.0));
}

#[test]
fn force_fight_needs_the_dual_ema() {
    let mut h = harness();
    h.set_bool("aileron_right.dual_ema", false).unwrap();
    h.set_int("ff.case", 3).unwrap();
    let e = h.init(0.0, None).unwrap_err();
    assert!(e.contains("ff.case = 3") && e.contains("dual_ema"), "{e}");
}
