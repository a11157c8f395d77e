//! The `FlightControl` FMU through the build-fmu harness (the same instance code the C ABI uses).

use build_fmu::harness::Harness;
use fmu_fcs::{FlightControl, FlightState};
use std::path::{Path, PathBuf};

/// The workspace root holds `missions/`, exactly like the FMU's resources folder.
fn resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn harness() -> Harness<FlightControl> {
    Harness::new(Some(resources())).unwrap()
}

/// Steady cruise at FL350, M 0.78, on the planned track near the middle of the flight.
fn set_cruise(h: &mut Harness<FlightControl>) {
    let m = fmu_fcs::mission::load(&resources().join("missions/city-pair.toml")).unwrap();
    let f = fmu_fcs::Fcs::new(&m, Default::default());
    let t_cr = f.traj.start_of(fmu_fcs::mission::PhaseKind::Descent) - 1200.0;
    let s = f.traj.s_at(t_cr);
    let p = f.traj.position_at(s);
    let chi = f.traj.course_at(s);
    let alt = f.traj.reference(t_cr, s).alt;
    let tas = 230.0;
    for (n, x) in [
        ("air.tas", tas),
        ("air.cas", 130.0),
        ("air.mach", 0.78),
        ("air.alpha", 0.04),
        ("air.h_pressure", alt),
        ("imu.az", -9.80665),
        ("att.theta", 0.04),
        ("att.psi", chi),
        ("nav.lat", p.lat),
        ("nav.lon", p.lon),
        ("nav.h", alt),
        ("nav.vn", tas * chi.cos()),
        ("nav.ve", tas * chi.sin()),
        ("nav.gs", tas),
        ("nav.track", chi),
        ("radio.alt", alt - 100.0),
    ] {
        h.set_real(n, x).unwrap();
    }
    h.set_bool("gear.wow", false).unwrap();
}

#[test]
fn table_is_valid() {
    build_fmu::check_model::<FlightControl>().unwrap();
}

#[test]
fn a_mode_that_is_no_item_is_refused_with_the_items_named() {
    // `mode` is an enumeration declared as Integer: the refusal names the allowed items, the
    // only list of them a tool showing an Integer has besides the description.
    let mut h = Harness::<FlightControl>::new(Some(resources())).unwrap();
    let e = h.set_int("mode", 4).unwrap_err();
    assert!(
        e.contains("value 4 is not allowed for `mode` (allowed: 1 = Mission, 2 = RejectedTakeoff, 3 = CourseChange)"),
        "{e}"
    );
    let mut h = Harness::<FlightControl>::new(Some(resources())).unwrap();
    h.set_int("mode", 3).unwrap();
}

#[test]
fn model_description_is_ok() {
    let xml = build_fmu_pack::model_description::<FlightControl>().unwrap();
    assert!(xml.contains("modelIdentifier=\"FlightControl\""));
    // The FlightState enumeration, declared as Integer with its items (libcosim drops
    // Enumeration variables).
    assert!(xml.contains(
        "description=\"Flight state (1 = UN, 2 = RU, 3 = TA, 4 = TO, 5 = CL, 6 = CR, 7 = DE, 8 = AP, 9 = LD)\""
    ));
    assert!(!xml.contains("<Enumeration"));
    for n in [
        "cmd.elevator",
        "eng[1].throttle",
        "steer.cmd",
        "gear.down",
        "fms.state",
        "gear.wow",
    ] {
        assert!(xml.contains(&format!("name=\"{n}\"")), "{n}");
    }
}

#[test]
fn default_inputs_start_parked_at_the_gate() {
    let mut h = harness();
    h.init(0.0, None).unwrap();
    assert_eq!(h.int("fms.state"), FlightState::RU as i32);
    assert_eq!(h.real("brake.left"), 1.0);
    assert!(h.boolean("gear.down"));
    for _ in 0..100 {
        assert!(!h.step(0.1).unwrap());
    }
    assert_eq!(h.int("fms.state"), FlightState::RU as i32);
    assert!(!h.boolean("fms.finished"));
}

#[test]
fn cruise_inputs_start_in_cruise_and_commands_stay_bounded() {
    let mut h = harness();
    set_cruise(&mut h);
    h.init(0.0, None).unwrap();
    assert_eq!(h.int("fms.state"), FlightState::CR as i32);
    assert!(!h.boolean("gear.down"));
    let outs = [
        "cmd.elevator",
        "cmd.stabilizer",
        "cmd.aileron.left",
        "cmd.aileron.right",
        "cmd.rudder",
        "cmd.spoiler",
        "cmd.flap",
        "eng[1].throttle",
        "eng[2].throttle",
        "eng[1].reverse",
        "eng[2].reverse",
        "brake.left",
        "brake.right",
        "steer.cmd",
        "fms.h_cmd",
        "fms.v_cmd",
        "fms.chi_cmd",
        "fms.t_ref",
        "fms.dist_to_go",
    ];
    // 60 s with a communication step that is not a multiple of the FCS period.
    for _ in 0..2000 {
        h.step(0.03).unwrap();
        for n in outs {
            assert!(h.real(n).is_finite(), "{n}");
        }
        for n in [
            "cmd.elevator",
            "cmd.aileron.left",
            "cmd.aileron.right",
            "cmd.rudder",
        ] {
            assert!(h.real(n).abs() <= 30f64.to_radians(), "{n} = {}", h.real(n));
        }
        for n in [
            "eng[1].throttle",
            "eng[2].throttle",
            "brake.left",
            "brake.right",
        ] {
            assert!((0.0..=1.0).contains(&h.real(n)), "{n}");
        }
        assert_eq!(h.real("eng[1].reverse"), 0.0);
        assert_eq!(h.real("cmd.spoiler"), 0.0);
        assert_eq!(h.int("fms.state"), FlightState::CR as i32);
        assert!(h.real("fms.phi_cmd").abs() <= 45f64.to_radians());
    }
    assert!(h.real("fms.dist_to_go") > 100_000.0);
}

#[test]
fn ticks_do_not_depend_on_the_communication_step() {
    // 0.1 s steps and 0.02 s steps run the same FCS ticks with the same held inputs.
    let run = |h_step: f64, n: usize| {
        let mut h = harness();
        set_cruise(&mut h);
        h.init(0.0, None).unwrap();
        for _ in 0..n {
            h.step(h_step).unwrap();
        }
        (
            h.real("cmd.elevator"),
            h.real("eng[1].throttle"),
            h.real("fms.t_ref"),
        )
    };
    assert_eq!(run(0.1, 50), run(0.02, 250));
}

#[test]
fn serialized_state_restores_bit_for_bit() {
    use snapshot::{Reader, Snapshot};
    let mut h = harness();
    set_cruise(&mut h);
    h.init(0.0, None).unwrap();
    for _ in 0..50 {
        h.step(0.1).unwrap();
    }
    let mut bytes = Vec::new();
    h.model().save(&mut bytes);
    let mut copy = h.model().clone();
    // Diverge the copy, then load the snapshot back.
    let mut other = harness();
    set_cruise(&mut other);
    other.init(0.0, None).unwrap();
    for _ in 0..7 {
        other.step(0.1).unwrap();
    }
    copy.clone_from(other.model());
    copy.load(&mut Reader::new(&bytes)).unwrap();
    let mut again = Vec::new();
    copy.save(&mut again);
    assert_eq!(bytes, again);
    // And the restored copy continues exactly like the original.
    let mut a = h.model().clone();
    let mut b = copy;
    let s = fmu_fcs::Sensors {
        tas: 230.0,
        ..Default::default()
    };
    let (fa, fb) = (a.fcs_mut().unwrap(), b.fcs_mut().unwrap());
    for _ in 0..500 {
        fa.step(&s, 0.02);
        fb.step(&s, 0.02);
    }
    assert_eq!(fa.commands(), fb.commands());
    assert_eq!(fa.guidance().t_ref.to_bits(), fb.guidance().t_ref.to_bits());
}

#[test]
fn reset_reproduces_bit_for_bit() {
    let mut h = harness();
    let run = |h: &mut Harness<FlightControl>| {
        set_cruise(h);
        h.init(0.0, None).unwrap();
        let mut v = Vec::new();
        for _ in 0..100 {
            h.step(0.05).unwrap();
            v.push(h.real("cmd.elevator").to_bits());
            v.push(h.real("cmd.aileron.left").to_bits());
            v.push(h.real("eng[1].throttle").to_bits());
        }
        v
    };
    let a = run(&mut h);
    h.reset();
    let b = run(&mut h);
    assert_eq!(a, b);
}

#[test]
fn malformed_mission_names_file_and_line() {
    let dir = std::env::temp_dir().join(format!("fcs-bad-mission-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("missions")).unwrap();
    let good = std::fs::read_to_string(resources().join("missions/city-pair.toml")).unwrap();
    // Break the Mach number of the 6th segment (a string instead of a number).
    let mut n = 0;
    let mut bad_line = 0;
    let lines: Vec<String> = good
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if l.trim_start().starts_with("mach") {
                n += 1;
                if n == 6 {
                    bad_line = i + 1;
                    return "mach = \"fast\"".to_string();
                }
            }
            l.to_string()
        })
        .collect();
    assert!(bad_line > 0);
    std::fs::write(dir.join("missions/bad.toml"), lines.join("\n")).unwrap();
    let mut h = Harness::<FlightControl>::new(Some(dir.clone())).unwrap();
    h.set_string("mission", "bad").unwrap();
    let err = h.init(0.0, None).unwrap_err();
    assert!(err.contains("bad.toml"), "{err}");
    assert!(err.contains(&format!(":{bad_line}:")), "{err}");
    assert!(err.contains("mach"), "{err}");
    // A missing file and a path-like name are refused with the name.
    let mut h = Harness::<FlightControl>::new(Some(dir.clone())).unwrap();
    h.set_string("mission", "nowhere").unwrap();
    let err = h.init(0.0, None).unwrap_err();
    assert!(err.contains("nowhere.toml"), "{err}");
    let mut h = Harness::<FlightControl>::new(Some(dir.clone())).unwrap();
    h.set_string("mission", "../etc/passwd").unwrap();
    assert!(h.init(0.0, None).is_err());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn out_of_range_inputs_are_refused() {
    let mut h = harness();
    assert!(h.set_real("air.mach", 1.5).is_err());
    let mut h = harness();
    assert!(h.set_real("att.theta", 2.0).is_err());
}

/// A copy of the city-pair mission with a 5 s ramp-up and a 60 s taxi, in a temporary
/// resources folder.
fn short_ground_mission(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fcs-short-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("missions")).unwrap();
    let text = std::fs::read_to_string(resources().join("missions/city-pair.toml")).unwrap();
    let mut n = 0;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("duration_s") {
                n += 1;
                match n {
                    1 => return "duration_s = 5.0".into(),
                    2 => return "duration_s = 60.0".into(),
                    _ => {}
                }
            }
            l.to_string()
        })
        .collect();
    std::fs::write(dir.join("missions/short.toml"), out.join("\n")).unwrap();
    dir
}

/// Drive a ground run along the planned track: the aircraft follows the speed command
/// until `v_stop` (then brakes to a stop at 3 m/s²). Returns (terminated, finished, t).
fn ground_run(stop_when_finished: bool, tag: &str) -> (bool, bool, f64, Vec<i32>) {
    let dir = short_ground_mission(tag);
    let m = fmu_fcs::mission::load(&dir.join("missions/short.toml")).unwrap();
    let traj = fmu_fcs::Fcs::new(&m, Default::default()).traj;
    let mut h = Harness::<FlightControl>::new(Some(dir.clone())).unwrap();
    h.set_string("mission", "short").unwrap();
    h.set_int("mode", 2).unwrap();
    h.set_bool("stop_when_finished", stop_when_finished)
        .unwrap();
    h.init(0.0, None).unwrap();
    let (mut s, mut gs) = (0.0f64, 0.0f64);
    let dt = 0.1;
    let mut states = vec![h.int("fms.state")];
    let mut rejected = false;
    for _ in 0..20_000 {
        // Point-mass ground run: accelerate at 2 m/s² with throttle, brake at 3 m/s².
        let thr = h.real("eng[1].throttle");
        let brk = h.real("brake.left");
        let a = if brk > 0.5 || rejected {
            -3.0
        } else {
            2.0 * thr - 0.2
        };
        gs = (gs + a * dt).max(0.0);
        if h.int("fms.state") == FlightState::TO as i32 && gs > 60.0 {
            rejected = true;
        }
        s += gs * dt;
        let p = traj.position_at(s);
        let chi = traj.course_at(s);
        for (n, x) in [
            ("nav.lat", p.lat),
            ("nav.lon", p.lon),
            ("nav.gs", gs),
            ("air.tas", gs),
            ("air.cas", gs),
            ("att.psi", chi),
            ("nav.track", chi),
            ("nav.vn", gs * chi.cos()),
            ("nav.ve", gs * chi.sin()),
        ] {
            h.set_real(n, x).unwrap();
        }
        let terminated = h.step(dt).unwrap();
        let st = h.int("fms.state");
        if *states.last().unwrap() != st {
            states.push(st);
        }
        if terminated || (h.boolean("fms.finished") && !stop_when_finished && h.time() > 400.0) {
            std::fs::remove_dir_all(&dir).ok();
            return (terminated, h.boolean("fms.finished"), h.time(), states);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    (false, h.boolean("fms.finished"), h.time(), states)
}

#[test]
fn rejected_takeoff_finishes_and_terminates_when_asked() {
    let (terminated, finished, t, states) = ground_run(true, "stop");
    println!("RTO run: states {states:?}, finished at {t:.1} s");
    assert_eq!(
        &states[..3],
        &[
            FlightState::RU as i32,
            FlightState::TA as i32,
            FlightState::TO as i32
        ]
    );
    assert!(finished && terminated, "t = {t}");
    let (terminated, finished, _, _) = ground_run(false, "go-on");
    assert!(finished && !terminated);
}
