//! Closed-loop verification of the gear set with a small 6-DoF flat-Earth rigid-body rig (this file
//! only; the real airframe is another FMU). The rig and the gear exchange signals at the communication
//! step `H` like a Jacobi co-simulation master: over [t, t+H] the rig holds the gear force computed at
//! the previous exchange, and the gear steps with the rig's kinematics at t.
//!
//! Run with `cargo test -p fmu-gear --test rig -- --nocapture` to see the measured numbers.

use fmu_gear::gear_set::{GearInputs, GearSet, Kinematics, LEFT, NOSE, RIGHT};
use fmu_gear::math::{Dcm, V3, add, cross, euler_rates, scale};
use fmu_gear::runway_condition::KT;
use fmu_gear::{AntiSkid, GearData, RunwayCondition, Surface};

/// Standard gravity (m/s²).
const G: f64 = 9.80665;
/// Mass of the paper's rejected take-off case (seed paper §5.2): 72.69 t.
const MASS: f64 = 72_690.0;
/// Inertias (kg·m²), legacy JSBSim A320 (physics.md §11), Ixz neglected.
const INERTIA: V3 = [1.28e6, 3.78e6, 4.88e6];
/// CG in R for the tests [E]: 1.01 m ahead of the main gear (about 25 % MAC, nose share ≈ 8 %), at the
/// JSBSim A320 CG height (z = +1.016 m, aircraft-data.md §1), both shifted by (-1.185, 0, +0.632) m
/// like the main gear in gear.toml (moved into the airframe's R frame; the nose leg moved 0.087 m less).
const CG: V3 = [-17.665, 0.0, 1.648];
/// Idle thrust for the parking test: 2 × 1.5 kN (brief), forward along body x at the CG.
const IDLE: f64 = 3.0e3;
/// Aerodynamic pitch damping for the drop test, M = −K·(V/69 m/s)·q with
/// K = ¼ ρ V S c̄² |Cmq| = ¼·1.225·69·122.6·4.19²·28.9 ≈ 1.3e7 N·m·s (Cmq −28.9, S 122.6 m², FlightGear
/// A320 values, aircraft-data.md §5; c̄ 4.19 m, physics.md §11). Zero at standstill.
const PITCH_DAMPING: f64 = 1.3e7;

#[derive(Clone, Copy, Debug)]
struct Body {
    pos: V3,
    vel: V3,
    euler: V3,
    rates: V3,
}

fn deriv(b: &Body, f: V3, m: V3) -> Body {
    let c = Dcm::from_euler(b.euler[0], b.euler[1], b.euler[2]);
    let acc = add(scale(f, 1.0 / MASS), scale(cross(b.rates, b.vel), -1.0));
    let iw = [
        INERTIA[0] * b.rates[0],
        INERTIA[1] * b.rates[1],
        INERTIA[2] * b.rates[2],
    ];
    let tq = add(m, scale(cross(b.rates, iw), -1.0));
    Body {
        pos: c.to_runway(b.vel),
        vel: acc,
        euler: euler_rates(b.euler, b.rates),
        rates: [tq[0] / INERTIA[0], tq[1] / INERTIA[1], tq[2] / INERTIA[2]],
    }
}

fn axpy(b: &Body, k: f64, d: &Body) -> Body {
    Body {
        pos: add(b.pos, scale(d.pos, k)),
        vel: add(b.vel, scale(d.vel, k)),
        euler: add(b.euler, scale(d.euler, k)),
        rates: add(b.rates, scale(d.rates, k)),
    }
}

struct Rig {
    body: Body,
    gear: GearSet,
    h: f64,
    t: f64,
    f_gear: V3,
    m_gear: V3,
    thrust: f64,
    lift: f64,
    aero_damping: bool,
    inputs: GearInputs,
}

thread_local! {
    /// The gear's internal sub-step for the rigs built on this thread (None: the data file's),
    /// set by [`with_substep`] for the sub-step study.
    static SUBSTEP: std::cell::Cell<Option<f64>> = const { std::cell::Cell::new(None) };
}

/// Run `f` with every rig it builds using the gear sub-step `substep` (s).
fn with_substep<T>(substep: f64, f: impl FnOnce() -> T) -> T {
    SUBSTEP.with(|c| c.set(Some(substep)));
    let out = f();
    SUBSTEP.with(|c| c.set(None));
    out
}

impl Rig {
    fn new(h: f64) -> Self {
        let mut data = GearData::a320();
        if let Some(s) = SUBSTEP.with(|c| c.get()) {
            data.common.substep = s;
        }
        let mut gear = GearSet::new(data);
        // The sub-step study studies the sub-steps, also for the parked aircraft.
        gear.rest_shortcut = SUBSTEP.with(|c| c.get()).is_none();
        // mains just touching, struts extended
        let z_main = gear.data().legs[LEFT].position[2] - CG[2];
        Rig {
            body: Body {
                pos: [0.0, 0.0, -z_main],
                vel: [0.0; 3],
                euler: [0.0; 3],
                rates: [0.0; 3],
            },
            gear,
            h,
            t: 0.0,
            f_gear: [0.0; 3],
            m_gear: [0.0; 3],
            thrust: 0.0,
            lift: 0.0,
            aero_damping: false,
            inputs: GearInputs::default(),
        }
    }

    fn kin(&self) -> Kinematics {
        Kinematics {
            pos: self.body.pos,
            euler: self.body.euler,
            vel: self.body.vel,
            rates: self.body.rates,
            cg: CG,
        }
    }

    fn loads(&self, b: &Body) -> (V3, V3) {
        let c = Dcm::from_euler(b.euler[0], b.euler[1], b.euler[2]);
        let grav = c.to_body([0.0, 0.0, MASS * G - self.lift]);
        let f = add(add(grav, [self.thrust, 0.0, 0.0]), self.f_gear);
        let mut m = self.m_gear;
        if self.aero_damping {
            m[1] -= PITCH_DAMPING * (b.vel[0] / 69.0) * b.rates[1];
        }
        (f, m)
    }

    /// One communication step: gear steps with the kinematics at t (its output is used over the *next*
    /// interval), the rig integrates [t, t+H] with the force from the previous exchange (RK4, 4 steps).
    fn step(&mut self) {
        self.inputs.kin = self.kin();
        let out = *self.gear.step(&self.inputs, self.h);
        let n = 4;
        let dt = self.h / n as f64;
        for _ in 0..n {
            let b = self.body;
            let (f, m) = self.loads(&b);
            let k1 = deriv(&b, f, m);
            let b2 = axpy(&b, dt / 2.0, &k1);
            let k2 = deriv(&b2, f, m);
            let b3 = axpy(&b, dt / 2.0, &k2);
            let k3 = deriv(&b3, f, m);
            let b4 = axpy(&b, dt, &k3);
            let k4 = deriv(&b4, f, m);
            let mut nb = b;
            for (k, w) in [(k1, 1.0), (k2, 2.0), (k3, 2.0), (k4, 1.0)] {
                nb = axpy(&nb, dt * w / 6.0, &k);
            }
            self.body = nb;
        }
        self.f_gear = out.force;
        self.m_gear = out.moment;
        self.t += self.h;
    }

    fn run(&mut self, seconds: f64) {
        let n = (seconds / self.h).round() as usize;
        for _ in 0..n {
            self.step();
        }
    }

    /// Total gear force resolved in the runway frame.
    fn gear_force_runway(&self) -> V3 {
        let b = &self.body;
        Dcm::from_euler(b.euler[0], b.euler[1], b.euler[2]).to_runway(self.gear.outputs().force)
    }

    /// Runway-frame x of a leg's contact point relative to the CG.
    fn contact_dx(&self, i: usize) -> f64 {
        let b = &self.body;
        let c = Dcm::from_euler(b.euler[0], b.euler[1], b.euler[2]);
        let d = &self.gear.data().legs[i];
        let s = self.gear.outputs().legs[i].strut_deflection;
        let r = [
            d.position[0] - CG[0],
            d.position[1] - CG[1],
            d.position[2] - CG[2] - s,
        ];
        c.to_runway(r)[0]
    }

    fn speed(&self) -> f64 {
        (self.body.vel[0].powi(2) + self.body.vel[1].powi(2)).sqrt()
    }

    fn settled(h: f64) -> Self {
        let mut rig = Rig::new(h);
        rig.run(30.0);
        rig
    }
}

struct Static {
    fz_error: f64,
    nose_share: f64,
    nose_share_statics: f64,
    pitch: f64,
    strokes: [f64; 3],
}

fn static_settle(h: f64) -> Static {
    let rig = Rig::settled(h);
    let f = rig.gear_force_runway();
    let w = MASS * G;
    let o = rig.gear.outputs();
    let dn = rig.contact_dx(NOSE);
    let dm = 0.5 * (rig.contact_dx(LEFT) + rig.contact_dx(RIGHT));
    Static {
        fz_error: (-f[2] - w) / w,
        nose_share: o.legs[NOSE].normal_force / (-f[2]),
        nose_share_statics: dm / (dm - dn),
        pitch: rig.body.euler[1],
        strokes: [
            o.legs[0].strut_deflection,
            o.legs[1].strut_deflection,
            o.legs[2].strut_deflection,
        ],
    }
}

#[test]
fn static_settle_weight_and_nose_share() {
    let s = static_settle(0.01);
    let d = GearData::a320();
    let xn = d.legs[NOSE].position[0];
    let xm = d.legs[LEFT].position[0];
    let design = (CG[0] - xm) / (xn - xm);
    println!(
        "static settle 72.69 t, H=10 ms: sum Fz error {:.4} %, nose share {:.3} % (statics at settled attitude {:.3} %, level geometry {:.3} %), pitch {:.3} deg, strokes nose/left/right {:.3}/{:.3}/{:.3} m",
        s.fz_error * 100.0,
        s.nose_share * 100.0,
        s.nose_share_statics * 100.0,
        design * 100.0,
        s.pitch.to_degrees(),
        s.strokes[0],
        s.strokes[1],
        s.strokes[2]
    );
    assert!(
        s.fz_error.abs() < 1e-3,
        "sum of vertical forces off by {}",
        s.fz_error
    );
    assert!((s.nose_share - s.nose_share_statics).abs() < 0.002);
    assert!((s.nose_share - design).abs() < 0.01);
    assert!((s.strokes[1] - s.strokes[2]).abs() < 1e-6);
    assert!(s.strokes.iter().all(|&x| x > 0.05 && x < 0.45));
}

fn parked_creep(h: f64, thrust: f64) -> (f64, f64) {
    parked_rig(h, thrust, true).1
}

/// A rig parked with both brakes, settled for 30 s, then 5 s at `thrust` and 60 s more, with
/// or without the gear's rest shortcut; with the creep over the last minute (m) and the CG's x
/// after the 35 s (m).
fn parked_rig(h: f64, thrust: f64, shortcut: bool) -> (Rig, (f64, f64)) {
    let mut rig = Rig::new(h);
    rig.gear.rest_shortcut = shortcut;
    rig.inputs.brake_left = 1.0;
    rig.inputs.brake_right = 1.0;
    rig.run(30.0);
    rig.thrust = thrust;
    rig.run(5.0);
    let x0 = rig.body.pos[0];
    rig.run(60.0);
    let creep = (rig.body.pos[0] - x0).abs();
    (rig, (creep, x0))
}

/// The rest shortcut (one step instead of the sub-steps while the brakes hold the aircraft
/// still) engages when parked and changes the parked aircraft by less than the settling the
/// sub-steps resolve: creep, settled position, strut forces and strokes as with the sub-steps.
/// It does not engage once a brake is released, nor while rolling or pitching.
#[test]
fn rest_shortcut_leaves_the_parked_aircraft_unchanged() {
    for h in [0.01, 0.02] {
        let (a, (creep_a, x_a)) = parked_rig(h, IDLE, true);
        let (b, (creep_b, x_b)) = parked_rig(h, IDLE, false);
        assert_eq!(
            a.gear.last_substeps(),
            1,
            "H {h}: the shortcut did not engage"
        );
        assert!(b.gear.last_substeps() > 1);
        let (oa, ob) = (a.gear.outputs(), b.gear.outputs());
        let mut worst_force = 0.0f64;
        let mut worst_stroke = 0.0f64;
        for i in 0..3 {
            let (la, lb) = (&oa.legs[i], &ob.legs[i]);
            worst_force =
                worst_force.max((la.normal_force - lb.normal_force).abs() / lb.normal_force);
            worst_stroke = worst_stroke.max((la.strut_deflection - lb.strut_deflection).abs());
        }
        println!(
            "parked, H={} ms, rest shortcut on/off: creep {:.4e}/{:.4e} mm/min, x {:.4}/{:.4} mm, tyre loads within {:.1e}, strokes within {:.1e} m",
            h * 1e3,
            creep_a * 1e3,
            creep_b * 1e3,
            x_a * 1e3,
            x_b * 1e3,
            worst_force,
            worst_stroke
        );
        assert!(
            (creep_a - creep_b).abs() < 0.05 * creep_b,
            "creep {creep_a} vs {creep_b}"
        );
        assert!((x_a - x_b).abs() < 1e-6, "x {x_a} vs {x_b}");
        assert!(worst_force < 1e-13, "tyre load {worst_force}");
        assert!(worst_stroke < 1e-13, "stroke {worst_stroke}");
    }
    // Released brakes or a rolling aircraft take the sub-steps.
    let (mut rig, _) = parked_rig(0.02, IDLE, true);
    rig.inputs.brake_left = 0.5;
    rig.step();
    assert!(
        rig.gear.last_substeps() > 1,
        "a released brake still took the shortcut"
    );
    let mut rig = Rig::settled(0.02);
    rig.inputs.brake_left = 1.0;
    rig.inputs.brake_right = 1.0;
    rig.body.vel[0] = 1.0;
    rig.step();
    assert!(
        rig.gear.last_substeps() > 1,
        "a rolling aircraft took the shortcut"
    );
    let (mut rig, _) = parked_rig(0.02, IDLE, true);
    rig.body.rates[1] = 0.01;
    rig.step();
    assert!(
        rig.gear.last_substeps() > 1,
        "a pitching aircraft took the shortcut"
    );
}

#[test]
fn parked_with_brakes_and_idle_thrust_does_not_creep() {
    for h in [0.005, 0.01, 0.02] {
        let (creep, offset) = parked_creep(h, IDLE);
        println!(
            "parked, brakes on, thrust {:.1} kN, H={} ms: creep {:.2e} mm/min (x after settling {:.2} mm)",
            IDLE / 1e3,
            h * 1e3,
            creep * 1e3,
            offset * 1e3
        );
        assert!(creep < 1e-3, "creep {creep} m/min");
    }
    // margin: 2 x 10 kN still held (brake torque and friction limits far away)
    let (creep, _) = parked_creep(0.01, 20e3);
    println!(
        "parked, brakes on, thrust 20 kN: creep {:.2e} mm/min",
        creep * 1e3
    );
    assert!(creep < 1e-3);
}

#[test]
fn ground_roll_matches_point_mass() {
    let mut rig = Rig::settled(0.01);
    let thrust = 200e3;
    let x0 = rig.body.pos[0];
    rig.thrust = thrust;
    let t_run = 25.0;
    rig.run(t_run);
    let dist = rig.body.pos[0] - x0;
    let mu_r = RunwayCondition::dry().rolling_resistance();
    let a = thrust / MASS - mu_r * G;
    let pm = 0.5 * a * t_run * t_run;
    let err = (dist - pm) / pm;
    println!(
        "ground roll 25 s, T = 200 kN, dry: {:.1} m vs point mass {:.1} m ({:+.2} %), speed {:.1} m/s",
        dist,
        pm,
        err * 100.0,
        rig.speed()
    );
    assert!(err.abs() < 0.02);
}

#[derive(Clone, Copy, Debug)]
struct Stop {
    distance: f64,
    time: f64,
    mean_decel: f64,
    peak_utilisation: f64,
    mu_at_start: f64,
    /// Largest main-wheel slip ratio while the anti-skid is active (ground speed above its
    /// minimum), and whether a main wheel was held locked (wheel mode Stuck) then.
    max_slip: f64,
    locked: bool,
}

fn max_braking(h: f64, runway: RunwayCondition, anti_skid: AntiSkid) -> Stop {
    let mut rig = Rig::new(h);
    rig.gear.runway = runway;
    rig.gear.anti_skid = anti_skid;
    rig.run(30.0);
    let v0 = 100.0 * KT;
    rig.body.vel[0] = v0;
    let kin = rig.kin();
    rig.gear.spin_wheels_to(&kin);
    rig.inputs.brake_left = 1.0;
    rig.inputs.brake_right = 1.0;
    let x0 = rig.body.pos[0];
    let t0 = rig.t;
    let mut peak_util: f64 = 0.0;
    let p = rig.gear.data().legs[LEFT].tyre.pressure;
    let mu_at_start = runway.mu_max(v0, p);
    let v_as = rig.gear.data().legs[LEFT].brake.unwrap().antiskid_min_speed;
    let (mut max_slip, mut locked) = (0.0f64, false);
    while rig.body.vel[0] > 0.5 && rig.t - t0 < 300.0 {
        rig.step();
        let b = rig.body;
        let c = Dcm::from_euler(b.euler[0], b.euler[1], b.euler[2]);
        if rig.speed() > v_as + 1.0 {
            for i in [LEFT, RIGHT] {
                let lo = rig.gear.outputs().legs[i];
                max_slip = max_slip.max(lo.slip);
                locked |= lo.wheel_mode == fmu_gear::friction::Mode::Stuck;
            }
        }
        for lo in &rig.gear.outputs().legs {
            if lo.normal_force > 1e3 {
                // horizontal (runway-plane) ground force against the friction limit
                let f = c.to_runway(lo.force);
                let fh = (f[0].powi(2) + f[1].powi(2)).sqrt();
                peak_util = peak_util.max(fh / (lo.mu_max * lo.normal_force));
            }
        }
    }
    let distance = rig.body.pos[0] - x0;
    Stop {
        distance,
        time: rig.t - t0,
        mean_decel: (v0 * v0 - rig.body.vel[0].powi(2)) / (2.0 * distance),
        peak_utilisation: peak_util,
        mu_at_start,
        max_slip,
        locked,
    }
}

#[test]
fn max_braking_ordered_by_runway_condition() {
    let cases = [
        ("dry", RunwayCondition::dry()),
        ("wet", RunwayCondition::new(Surface::Wet, 0.0)),
        ("snow", RunwayCondition::new(Surface::Snow, 0.0)),
        ("ice", RunwayCondition::new(Surface::Ice, 0.0)),
    ];
    let mut prev = f64::INFINITY;
    let mut ice_stop = None;
    for (name, rc) in cases {
        let s = max_braking(0.01, rc, AntiSkid::FullyModulating);
        if name == "ice" {
            ice_stop = Some(s);
        }
        println!(
            "max braking from 100 kt, {name:>4}, fully modulating: {:.0} m in {:.1} s, mean decel {:.2} m/s² ({:.3} g), mu_max(100 kt) {:.3}, peak |F|/(mu_max Fz) {:.9}",
            s.distance,
            s.time,
            s.mean_decel,
            s.mean_decel / G,
            s.mu_at_start,
            s.peak_utilisation
        );
        assert!(
            s.mean_decel < prev,
            "{name} not below the previous condition"
        );
        // 1e-4: the rig resolves the forces with its end-of-step attitude, the gear with its extrapolated one
        assert!(s.peak_utilisation <= 1.0 + 1e-4, "friction limit exceeded");
        let mu_ceiling = rc.mu_max(0.0, 1.4e6) + rc.rolling_resistance();
        assert!(
            s.mean_decel <= mu_ceiling * G,
            "{name}: {} > {}",
            s.mean_decel,
            mu_ceiling * G
        );
        prev = s.mean_decel;
    }
    // anti-skid variants on wet: efficiency ordering on-off < quasi < fully modulating; the slip
    // controller holds the slip at the friction peak, so it beats the quasi-modulating one
    // (2.91 against 2.38 m/s² of the fully modulating, 2026-12-17 night); no anti-skid locks the wheels,
    // which slide at the below-peak friction: worse than fully modulating.
    let wet = RunwayCondition::new(Surface::Wet, 0.0);
    let mut line = String::from("wet, anti-skid:");
    let mut decels = Vec::new();
    for a in [
        AntiSkid::OnOff,
        AntiSkid::QuasiModulating,
        AntiSkid::FullyModulating,
        AntiSkid::SlipController,
        AntiSkid::None,
    ] {
        let s = max_braking(0.01, wet, a);
        line += &format!(" {a:?} {:.2} m/s² ({:.0} m);", s.mean_decel, s.distance);
        assert!(s.peak_utilisation <= 1.0 + 1e-4);
        decels.push(s.mean_decel);
    }
    println!("{line}");
    assert!(decels[0] < decels[1] && decels[1] < decels[2]);
    assert!(decels[3] > decels[1]);
    assert!(decels[4] < decels[2]);
    // RCAM code 3 (medium) sits between wet and snow-like poor codes
    let r3 = max_braking(
        0.01,
        RunwayCondition::from_rcam(3),
        AntiSkid::FullyModulating,
    );
    let r1 = max_braking(
        0.01,
        RunwayCondition::from_rcam(1),
        AntiSkid::FullyModulating,
    );
    println!(
        "RCAM 3: {:.2} m/s², RCAM 1: {:.2} m/s²",
        r3.mean_decel, r1.mean_decel
    );
    assert!(r3.mean_decel > r1.mean_decel);
    // With the anti-skid on, the wheels keep rolling on the low-μ runways where the brake's cap
    // plus the rolling resistance used to exceed μ_max·F_z (μ_max < μ_R/(1 − η) = 0.1): ice 0.05,
    // RCAM 1 0.08, RCAM 0 0.02. No main wheel is held locked, the slip stays small (a locked
    // wheel has 1), and the stop still achieves the fully modulating η·μ_max of the braked mains
    // (brake plus rolling resistance; on RCAM 0, where η·μ_max < μ_R, the rolling resistance
    // alone) to 10 %: the unbraked nose wheel, 8 % of the weight and more under braking, only
    // rolls (the stops give 0.96, 0.94 and 1.0 of it).
    let r0 = max_braking(
        0.01,
        RunwayCondition::from_rcam(0),
        AntiSkid::FullyModulating,
    );
    for (name, rc, s) in [
        ("ice", RunwayCondition::new(Surface::Ice, 0.0), ice_stop),
        ("RCAM 1", RunwayCondition::from_rcam(1), Some(r1)),
        ("RCAM 0", RunwayCondition::from_rcam(0), Some(r0)),
    ] {
        let s = s.as_ref().unwrap_or_else(|| panic!("{name}"));
        let mu = rc.mu_max(0.0, 1.4e6);
        let target = (0.8 * mu).max(rc.rolling_resistance());
        println!(
            "{name}: max slip {:.4}, locked {}, mean decel {:.3} m/s² (target {:.3})",
            s.max_slip,
            s.locked,
            s.mean_decel,
            target * G
        );
        assert!(!s.locked, "{name}: a main wheel locked");
        assert!(s.max_slip < 0.1, "{name}: slip {}", s.max_slip);
        assert!(s.mean_decel > 0.9 * target * G, "{name}: {}", s.mean_decel);
    }
    // flooded 12.7 mm: displacement drag adds retardation at high speed but friction is lower
    let fl = max_braking(
        0.01,
        RunwayCondition::new(Surface::Flooded, 0.0127),
        AntiSkid::FullyModulating,
    );
    println!(
        "flooded 12.7 mm: {:.2} m/s² ({:.0} m)",
        fl.mean_decel, fl.distance
    );
    // ... and net of both it stops worse than on the wet runway, but it does stop.
    assert!(
        fl.mean_decel < decels[2] && fl.mean_decel > 0.3,
        "flooded {}",
        fl.mean_decel
    );
}

struct Drop {
    peak_strut: [f64; 3],
    max_stroke: [f64; 3],
    main_lift_off: bool,
    peak_nz: f64,
    /// Time from the first main-gear contact until the left main wheel rolls (R_e·ω ≥ 99 % of the
    /// ground speed) (s).
    spin_up: f64,
    /// Peak spin-up drag of the left main leg (runway-plane force against the motion) (N), and the
    /// largest ratio of that drag to μ_max·F_z over the landing.
    peak_drag: f64,
    peak_drag_utilisation: f64,
}

/// CS 25.473-style level landing: 3 m/s sink, 69 m/s forward (WRAP touchdown, aircraft-data.md §3),
/// pitch 4° nose up so the mains touch first, lift = weight until touchdown, then the lift decays to
/// zero over 1 s (ground spoilers) [E].
fn drop_test(h: f64, sink: f64) -> Drop {
    drop_from(h, sink, 0.05, true)
}

/// [`drop_test`] from `gap` (m) above the first main-gear contact, with or without the gear's
/// free-air shortcut.
fn drop_from(h: f64, sink: f64, gap: f64, shortcut: bool) -> Drop {
    let mut rig = Rig::new(h);
    rig.gear.free_air_shortcut = shortcut;
    let theta = 4f64.to_radians();
    let u = 69.0;
    rig.body.euler = [0.0, theta, 0.0];
    // body velocity giving 69 m/s horizontal and `sink` m/s down in the runway frame
    let c = Dcm::from_euler(0.0, theta, 0.0);
    rig.body.vel = c.to_body([u, 0.0, sink]);
    let d = rig.gear.data().legs[LEFT];
    let r = [d.position[0] - CG[0], 0.0, d.position[2] - CG[2]];
    let zc = c.to_runway(r)[2];
    rig.body.pos = [0.0, 0.0, -zc - gap];
    rig.lift = MASS * G;
    rig.aero_damping = true;
    let mut touch: Option<f64> = None;
    let mut peak = [0.0f64; 3];
    let mut max_s = [0.0f64; 3];
    let mut lift_off = false;
    let mut peak_nz: f64 = 0.0;
    let mut first_contact: Option<f64> = None;
    let mut spin_up = f64::NAN;
    let mut peak_drag: f64 = 0.0;
    let mut peak_drag_util: f64 = 0.0;
    let t_end = 4.0 + gap / sink;
    while rig.t < t_end {
        rig.step();
        let o = *rig.gear.outputs();
        let mains = o.legs[LEFT].normal_force > 0.0 && o.legs[RIGHT].normal_force > 0.0;
        if touch.is_none() && mains {
            touch = Some(rig.t);
        }
        let l = o.legs[LEFT];
        if first_contact.is_none() && l.normal_force > 0.0 {
            first_contact = Some(rig.t - rig.h);
        }
        if let Some(t0) = first_contact {
            let b = rig.body;
            let c = Dcm::from_euler(b.euler[0], b.euler[1], b.euler[2]);
            let drag = -c.to_runway(l.force)[0];
            peak_drag = peak_drag.max(drag);
            if l.normal_force > 1e3 {
                peak_drag_util = peak_drag_util.max(drag / (l.mu_max * l.normal_force));
            }
            let re = rig.gear.data().legs[LEFT]
                .tyre
                .rolling_radius(l.tyre_deflection);
            if spin_up.is_nan() && l.wheel_speed * re >= 0.99 * c.to_runway(b.vel)[0] {
                spin_up = rig.t - t0;
            }
        }
        if let Some(t0) = touch {
            rig.lift = MASS * G * (1.0 - (rig.t - t0)).clamp(0.0, 1.0);
            if !mains {
                lift_off = true;
            }
        }
        for i in 0..3 {
            peak[i] = peak[i].max(o.legs[i].strut_force);
            max_s[i] = max_s[i].max(o.legs[i].strut_deflection);
        }
        peak_nz = peak_nz.max(-o.force[2] / (MASS * G));
    }
    Drop {
        peak_strut: peak,
        max_stroke: max_s,
        main_lift_off: lift_off,
        peak_nz,
        spin_up,
        peak_drag,
        peak_drag_utilisation: peak_drag_util,
    }
}

/// Touchdown from the air with still wheels (the wheels of an aircraft started in flight do not
/// turn): the main wheels spin up on the runway in about the closed-form time of a wheel driven by
/// μ·F_z at the rim, I·v/(R_e²·μ·F_z) — 30 kg·m² × 69 m/s / (0.56² m² × 0.7 × F_z) = 0.09 s at the
/// ≈ 100 kN the leg carries a few hundredths of a second into a 3 m/s landing, longer while the load
/// builds up — and the spin-up drag (CS 25.479) never exceeds the friction limit.
#[test]
fn touchdown_spins_the_wheels_up_within_friction() {
    let d = drop_test(0.01, 3.0);
    println!(
        "touchdown 3 m/s, 69 m/s: left main spin-up {:.3} s, peak spin-up drag {:.0} kN, peak drag/(mu Fz) {:.6}",
        d.spin_up,
        d.peak_drag / 1e3,
        d.peak_drag_utilisation
    );
    assert!(
        d.spin_up > 0.05 && d.spin_up < 0.3,
        "spin-up {} s",
        d.spin_up
    );
    assert!(d.peak_drag > 50e3, "spin-up drag {} N", d.peak_drag);
    assert!(d.peak_drag_utilisation <= 1.0 + 1e-4);
}

/// Initialisation spins only the wheels on the ground, at v/R_e; wheels in the air stay still, run
/// down under bearing friction once turning, and stop when the gear is retracted.
#[test]
fn wheels_spin_on_the_ground_only_and_stop_when_retracted() {
    let mut rig = Rig::settled(0.01);
    rig.body.vel[0] = 70.0;
    let kin = rig.kin();
    rig.gear.spin_wheels_to(&kin);
    let b = rig.body;
    let vx = Dcm::from_euler(b.euler[0], b.euler[1], b.euler[2]).to_runway(b.vel)[0];
    for (i, l) in rig.gear.legs().iter().enumerate() {
        let o = rig.gear.outputs().legs[i];
        let re = rig.gear.data().legs[i]
            .tyre
            .rolling_radius(o.tyre_deflection);
        assert!(o.normal_force > 0.0 && o.steer_angle == 0.0);
        assert!((l.wheel.omega * re - vx).abs() < 1e-9, "leg {i}");
    }
    // in the air, 1 km up
    let mut air = Rig::new(0.01);
    air.body.pos[2] -= 1000.0;
    air.body.vel[0] = 70.0;
    air.run(1.0);
    let kin = air.kin();
    air.gear.spin_wheels_to(&kin);
    assert!(air.gear.legs().iter().all(|l| l.wheel.omega == 0.0));
    // lift-off at speed: the spinning wheels run down at n·30 N·m / (n·I)
    let mut rig = Rig::settled(0.01);
    rig.body.vel[0] = 70.0;
    let kin = rig.kin();
    rig.gear.spin_wheels_to(&kin);
    let w0 = rig.gear.legs()[LEFT].wheel.omega;
    rig.body.pos[2] -= 1000.0;
    rig.run(10.0);
    let inertia = rig.gear.data().legs[LEFT].tyre.wheel_inertia;
    let expect = w0 - 10.0 * fmu_gear::tyre::BEARING_TORQUE_PER_WHEEL / inertia;
    let w = rig.gear.legs()[LEFT].wheel.omega;
    assert!((w - expect).abs() < 0.05, "{w} against {expect}");
    rig.inputs.gear_down = false;
    rig.run(2.0);
    assert!(rig.gear.legs().iter().all(|l| l.wheel.omega == 0.0));
}

#[test]
fn three_metre_per_second_drop_without_bounce() {
    let d = drop_test(0.01, 3.0);
    let stroke = GearData::a320().legs[LEFT].strut.stroke;
    println!(
        "drop 3.0 m/s, H=10 ms: peak strut load nose/left/right {:.0}/{:.0}/{:.0} kN, max stroke {:.3}/{:.3}/{:.3} m (of {:.2}), peak gear load factor {:.2} g, mains lifted off: {}",
        d.peak_strut[0] / 1e3,
        d.peak_strut[1] / 1e3,
        d.peak_strut[2] / 1e3,
        d.max_stroke[0],
        d.max_stroke[1],
        d.max_stroke[2],
        stroke,
        d.peak_nz,
        d.main_lift_off
    );
    assert!(!d.main_lift_off, "main gear bounced");
    assert!(d.max_stroke[1] < stroke, "main strut bottomed");
    assert!(
        d.max_stroke[0] < GearData::a320().legs[NOSE].strut.stroke,
        "nose strut bottomed"
    );
    assert!((d.peak_strut[1] - d.peak_strut[2]).abs() < 1e-6 * d.peak_strut[1]);
}

/// The free-air shortcut (one step instead of the sub-steps while no tyre can reach the runway)
/// changes nothing that matters: a 3 m/s landing from 3 m above the contact gives the same peak
/// loads and strokes as the sub-stepped gear.
#[test]
fn free_air_shortcut_leaves_the_landing_unchanged() {
    let a = drop_from(0.01, 3.0, 3.0, true);
    let b = drop_from(0.01, 3.0, 3.0, false);
    for i in 0..3 {
        let dp = (a.peak_strut[i] - b.peak_strut[i]).abs() / b.peak_strut[i];
        let ds = (a.max_stroke[i] - b.max_stroke[i]).abs();
        println!("leg {i}: peak strut load {dp:.2e} relative, max stroke {ds:.2e} m apart");
        assert!(
            dp < 1e-3,
            "leg {i}: peak load {} vs {}",
            a.peak_strut[i],
            b.peak_strut[i]
        );
        assert!(
            ds < 1e-3,
            "leg {i}: stroke {} vs {}",
            a.max_stroke[i],
            b.max_stroke[i]
        );
    }
    assert!((a.peak_nz - b.peak_nz).abs() < 1e-3 * b.peak_nz);
}

#[test]
fn steering_step_gives_kinematic_turn_radius() {
    let mut rig = Rig::settled(0.01);
    let v_taxi = 5.0;
    rig.body.vel[0] = v_taxi;
    let kin = rig.kin();
    rig.gear.spin_wheels_to(&kin);
    let angle = 20f64.to_radians();
    rig.inputs.steer_cmd = angle;
    let mu_r = RunwayCondition::dry().rolling_resistance();
    let n = (40.0 / rig.h) as usize;
    for _ in 0..n {
        // speed hold: rolling resistance plus a proportional term
        rig.thrust = mu_r * MASS * G + 50e3 * (v_taxi - rig.speed());
        rig.step();
    }
    let d = rig.gear.data();
    let wheelbase = d.legs[NOSE].position[0] - d.legs[LEFT].position[0];
    let expected = wheelbase / angle.tan();
    // speed of the main-gear midpoint over the yaw rate
    let xm = d.legs[LEFT].position[0] - CG[0];
    let b = rig.body;
    let v_mid = add(b.vel, cross(b.rates, [xm, 0.0, 0.0]));
    let radius = (v_mid[0].powi(2) + v_mid[1].powi(2)).sqrt() / b.rates[2].abs();
    let err = (radius - expected) / expected;
    println!(
        "steering step 20 deg at {v_taxi} m/s: turn radius {:.2} m vs wheelbase/tan = {:.2} m ({:+.2} %), yaw rate {:.4} rad/s, nose slip angle {:.2} deg",
        radius,
        expected,
        err * 100.0,
        b.rates[2],
        rig.gear.outputs().legs[NOSE].slip_angle.to_degrees()
    );
    assert!(b.rates[2] > 0.0, "positive steering must turn right");
    assert!(err.abs() < 0.05);
}

/// The checks both step studies run at communication step `h`: static settle, 3 m/s drop,
/// maximum braking from 100 kt on a dry and an icy runway, parked creep (m per minute).
/// One row of the step studies: static settle, 3 m/s drop, the dry and icy fully modulating
/// stops, the wet stop with the slip controller (the anti-skid acting on the wheel-spin mode)
/// and the parked creep.
struct StudyRow {
    stat: Static,
    drop: Drop,
    dry: Stop,
    ice: Stop,
    wet_slip: Stop,
    creep: f64,
}

fn study_row(h: f64) -> StudyRow {
    StudyRow {
        stat: static_settle(h),
        drop: drop_test(h, 3.0),
        dry: max_braking(h, RunwayCondition::dry(), AntiSkid::FullyModulating),
        ice: max_braking(
            h,
            RunwayCondition::new(Surface::Ice, 0.0),
            AntiSkid::FullyModulating,
        ),
        wet_slip: max_braking(
            h,
            RunwayCondition::new(Surface::Wet, 0.0),
            AntiSkid::SlipController,
        ),
        creep: parked_creep(h, IDLE).0,
    }
}

#[test]
fn step_size_study() {
    println!(
        "step-size study (H in ms): static Fz error %, nose share %, drop peak main strut kN, max main stroke m, dry stop m, ice stop m, parked creep mm/min"
    );
    let mut rows = Vec::new();
    for h in [0.005, 0.01, 0.02] {
        let StudyRow {
            stat: s,
            drop: d,
            dry,
            ice,
            creep,
            ..
        } = study_row(h);
        println!(
            "H = {:>2.0} ms: {:+.4} | {:.3} | {:.1} | {:.4} | {:.1} | {:.1} | {:.1e} | lift-off {}",
            h * 1e3,
            s.fz_error * 100.0,
            s.nose_share * 100.0,
            d.peak_strut[LEFT] / 1e3,
            d.max_stroke[LEFT],
            dry.distance,
            ice.distance,
            creep * 1e3,
            d.main_lift_off
        );
        assert!(s.fz_error.abs() < 1e-3);
        assert!(!d.main_lift_off);
        assert!(creep < 1e-3);
        rows.push((d.peak_strut[LEFT], dry.distance, ice.distance));
    }
    let (p5, d5, i5) = rows[0];
    for &(p, d, i) in &rows[1..] {
        assert!((p - p5).abs() / p5 < 0.08, "peak strut load depends on H");
        assert!((d - d5).abs() / d5 < 0.02, "dry stop depends on H");
        assert!((i - i5).abs() / i5 < 0.02, "ice stop depends on H");
    }
}

/// The gear's internal sub-step (`common.substep` of gear.toml) against a 0.125 ms reference, at a
/// 10 ms communication step: the static load, a 3 m/s drop (peak main strut load and stroke), the
/// dry and icy maximum-braking stops, the wet stop with the slip controller and the parked creep
/// converge, each within a bound of its own per sub-step; the data file's 4 ms comes from this
/// study.
#[test]
fn substep_study() {
    let h = 0.01;
    println!(
        "sub-step study (H = 10 ms; sub-step in ms): static Fz error %, drop peak main strut kN, max main stroke m, peak nz, dry stop m, ice stop m, wet slip-controller stop m, parked creep mm/min"
    );
    let mut rows = Vec::new();
    let substeps = [0.000125, 0.0005, 0.001, 0.002, 0.004, 0.005];
    for substep in substeps {
        let r = with_substep(substep, || study_row(h));
        let (s, d) = (&r.stat, &r.drop);
        println!(
            "{:>5.3} ms: {:+.4} | {:.2} | {:.4} | {:.3} | {:.2} | {:.2} | {:.2} | {:.1e} | lift-off {}",
            substep * 1e3,
            s.fz_error * 100.0,
            d.peak_strut[LEFT] / 1e3,
            d.max_stroke[LEFT],
            d.peak_nz,
            r.dry.distance,
            r.ice.distance,
            r.wet_slip.distance,
            r.creep * 1e3,
            d.main_lift_off
        );
        assert!(s.fz_error.abs() < 1e-5, "static load error {}", s.fz_error);
        assert!(!d.main_lift_off);
        rows.push([
            d.peak_strut[LEFT],
            d.max_stroke[LEFT],
            r.dry.distance,
            r.ice.distance,
            r.wet_slip.distance,
            r.creep,
        ]);
    }
    // Relative change allowed per row for each figure (peak strut load, max stroke, dry stop,
    // ice stop, wet slip-controller stop, parked creep): 2 to 5 times the change measured on
    // 2026-12-17, and for the rows up to 2 ms never looser than the bounds of the earlier
    // study (peak 0.4 %, stroke 0.1 %, dry 8 cm, creep 10 %). Measured at the data file's
    // 4 ms: peak +0.26 %, stroke +0.04 %, dry +9 cm of 294 m, ice +0.74 m of 3,511 m (first
    // order, +0.15 m at 1 ms), wet slip-controller +0.04 m of 455 m (9e-5; +0.012 m at
    // 1 ms), creep +0.4 %. The slip controller samples the slip at every sub-step since
    // 2026-12-17 (night); sampled once per communication step it had stopped in 475 m at
    // 0.125 ms and 11.0 m (2.3 %) shorter at 4 ms, the wheel–patch mode being damped by the
    // relaxation alone once the wheel is driven by the friction-limited force and the patch
    // damper fades out at speed. The ice row moved with that wheel, and the icy stop with the anti-skid cap that leaves room for the
    // rolling resistance (η·μ = 0.04, was the full μ = 0.05 at the edge of locking). The dry
    // stop is +0.12 m at 5 ms (4.2e-4).
    let names = [
        "peak strut load",
        "max stroke",
        "dry stop",
        "ice stop",
        "wet slip-controller stop",
        "parked creep",
    ];
    let bounds: [[f64; 6]; 5] = [
        [1e-3, 2e-4, 1e-4, 4e-5, 5e-5, 1e-2],     // 0.5 ms
        [2e-3, 4e-4, 1.5e-4, 1e-4, 1e-4, 1.5e-2], // 1 ms
        [4e-3, 8e-4, 2.5e-4, 2e-4, 2e-4, 3e-2],   // 2 ms
        [6e-3, 1.2e-3, 4e-4, 4e-4, 3e-4, 5e-2],   // 4 ms
        [8e-3, 1.6e-3, 8e-4, 6e-4, 4e-4, 7e-2],   // 5 ms
    ];
    let r0 = rows[0];
    for ((substep, r), bound) in substeps.iter().zip(&rows).skip(1).zip(&bounds) {
        let rel: Vec<f64> = (0..6).map(|k| (r[k] - r0[k]) / r0[k]).collect();
        println!(
            "  {:.3} ms vs 0.125 ms: peak {:+.3} %, stroke {:+.3} %, dry {:+.3} m, ice {:+.3} m, wet slip {:+.3} m, creep {:+.1} %",
            substep * 1e3,
            rel[0] * 100.0,
            rel[1] * 100.0,
            r[2] - r0[2],
            r[3] - r0[3],
            r[4] - r0[4],
            rel[5] * 100.0
        );
        for k in 0..6 {
            assert!(
                rel[k].abs() < bound[k],
                "{} at {} ms: {:+.3e} relative, bound {:.1e}",
                names[k],
                substep * 1e3,
                rel[k],
                bound[k]
            );
        }
    }
    // The data file's sub-step is one this study covers.
    let file = GearData::a320().common.substep;
    assert!(
        file <= substeps[substeps.len() - 1] + 1e-12,
        "gear.toml sub-step {file} s is outside the study"
    );
}

#[test]
fn snapshot_restores_bit_exact() {
    use snapshot::{Reader, Snapshot};
    let mut rig = Rig::settled(0.01);
    rig.body.vel[0] = 30.0;
    rig.inputs.brake_left = 0.7;
    rig.inputs.steer_cmd = 0.1;
    rig.run(1.0);
    let mut bytes = Vec::new();
    rig.gear.save(&mut bytes);
    let inputs = GearInputs {
        kin: rig.kin(),
        ..rig.inputs
    };
    let mut a = rig.gear.clone();
    let mut b = GearSet::new(GearData::a320());
    b.load(&mut Reader::new(&bytes)).unwrap();
    for _ in 0..50 {
        let oa = *a.step(&inputs, 0.01);
        let ob = *b.step(&inputs, 0.01);
        assert_eq!(format!("{oa:?}"), format!("{ob:?}"));
    }
}

#[test]
fn linear_strut_variant_settles() {
    // JSBSim A320 strut (physics.md §5.1 [V]): mains k 2.19e6 N/m, c 1.75e5 N·s/m; nose 1.46e6 / 7.3e4.
    let text = fmu_gear::data::A320_GEAR_TOML.replacen(
        "model = \"oleo\"",
        "model = \"linear\"\nspring = 1.46e6\ndamping_compression = 7.3e4\ndamping_rebound = 7.3e4",
        1,
    );
    let text = text.replacen(
        "[left.strut]\nmodel = \"oleo\"",
        "[left.strut]\nmodel = \"linear\"\nspring = 2.19e6\ndamping_compression = 1.75e5\ndamping_rebound = 1.75e5",
        1,
    );
    // Both edits matched: the nose and the left main strut are linear now.
    assert_eq!(text.matches("model = \"linear\"").count(), 2);
    let data = GearData::from_toml_str(&text, "linear.toml").unwrap();
    let mut rig = Rig::new(0.02);
    rig.gear = GearSet::new(data);
    rig.run(30.0);
    let f = rig.gear_force_runway();
    let err = (-f[2] - MASS * G) / (MASS * G);
    println!(
        "linear struts (nose and left main), H=20 ms: Fz error {:.4} %, left stroke {:.3} m",
        err * 100.0,
        rig.gear.outputs().legs[LEFT].strut_deflection
    );
    assert!(err.abs() < 1e-3);
}
