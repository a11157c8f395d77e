//! System-level verification with the data file's numbers: filter surfaces,
//! the dual-EMA aileron, the force-fight cases, the failures and the
//! communication-step independence. Expected numbers come from closed forms or
//! from an independent static equilibrium solve, never from the simulation.
#![forbid(unsafe_code)]

use crate::config::ActuatorConfig;
use crate::dual_ema::DualEmaParams;
use crate::force_fight::ForceFightCase;
use crate::surface_actuator::FilterOrder;
use crate::system::{ActuatorSystem, Inputs, Outputs, Surface, SurfaceConfig};
use snapshot::{Reader, Snapshot};

const AIL: usize = 3; // Surface::AileronRight.index()

fn cfg() -> ActuatorConfig {
    ActuatorConfig::load_default().unwrap()
}

fn dual(cfg: &ActuatorConfig) -> DualEmaParams {
    match cfg.surfaces[AIL] {
        SurfaceConfig::DualEma(d) => d,
        SurfaceConfig::Filter(_) => panic!("right aileron must be a dual EMA"),
    }
}

/// Run with the aileron command `cmd(t)` at the dynamic pressure `qbar`,
/// communication step `dt`, until `t_end`; outputs after each step.
fn run(
    cfg: &ActuatorConfig,
    cmd: impl Fn(f64) -> f64,
    qbar: f64,
    dt: f64,
    t_end: f64,
) -> Vec<(f64, Outputs)> {
    let mut sys = ActuatorSystem::new(cfg);
    let mut u = Inputs {
        qbar,
        ..Default::default()
    };
    u.cmd[AIL] = cmd(0.0);
    sys.initialize(0.0, &u);
    let n = (t_end / dt).round() as usize;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        u.cmd[AIL] = cmd(k as f64 * dt);
        sys.step(&u, dt);
        out.push((sys.time(), *sys.outputs()));
    }
    out
}

fn with_case(case: ForceFightCase, start: f64) -> ActuatorConfig {
    let mut c = cfg();
    c.force_fight.case = case;
    c.force_fight.start_time = start;
    c
}

/// Doublet: 0 → +A (1–2 s), hold to 5 s, → −A (5–7 s), hold to 10 s, → 0 (10–11 s), hold.
/// The transitions are smoothstep (C¹) ramps, as a flight-control output is
/// smooth; A = 5°.
fn doublet(t: f64) -> f64 {
    let a = 5f64.to_radians();
    let ramp = |t0: f64, t1: f64, y0: f64, y1: f64| {
        let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        y0 + (y1 - y0) * s * s * (3.0 - 2.0 * s)
    };
    if t < 5.0 {
        ramp(1.0, 2.0, 0.0, a)
    } else if t < 10.0 {
        ramp(5.0, 7.0, a, -a)
    } else {
        ramp(10.0, 11.0, -a, 0.0)
    }
}

const QBAR: f64 = 4000.0; // Pa, ≈ 81 m/s at sea level (approach)

/// Independent static equilibrium of the two stations for nut positions
/// `x` (m): r cos δ_i k_a (x_i − r sin δ_i) + H_i(δ_i) ∓ k_θ(δ₁ − δ₂) = 0.
/// Returns (δ₁, δ₂, M_t, F₁, F₂).
fn static_solution(p: &DualEmaParams, x: [f64; 2], qbar: f64) -> (f64, f64, f64, f64, f64) {
    let r = p.structure.arm;
    let k = p.ema.rod.stiffness;
    let kt = p.structure.torsion_stiffness;
    let hq = qbar * p.hinge.area * p.hinge.chord;
    let res = |d: [f64; 2]| {
        let f = |i: usize| k * (x[i] - r * d[i].sin());
        let h = |i: usize| p.hinge.share[i] * hq * (p.hinge.ch0 + p.hinge.ch_delta * d[i]);
        [
            r * d[0].cos() * f(0) + h(0) - kt * (d[0] - d[1]),
            r * d[1].cos() * f(1) + h(1) + kt * (d[0] - d[1]),
        ]
    };
    let mut d = [(x[0] / r).asin(), (x[1] / r).asin()];
    for _ in 0..50 {
        let r0 = res(d);
        let e = 1e-8;
        let mut j = [[0.0; 2]; 2];
        for c in 0..2 {
            let mut dp = d;
            dp[c] += e;
            let rp = res(dp);
            j[0][c] = (rp[0] - r0[0]) / e;
            j[1][c] = (rp[1] - r0[1]) / e;
        }
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        d[0] -= (j[1][1] * r0[0] - j[0][1] * r0[1]) / det;
        d[1] -= (j[0][0] * r0[1] - j[1][0] * r0[0]) / det;
    }
    let f = |i: usize| k * (x[i] - r * d[i].sin());
    (d[0], d[1], kt * (d[0] - d[1]), f(0), f(1))
}

fn mean_over(tr: &[(f64, Outputs)], t0: f64, t1: f64, g: impl Fn(&Outputs) -> f64) -> f64 {
    let v: Vec<f64> = tr
        .iter()
        .filter(|(t, _)| *t >= t0 && *t <= t1)
        .map(|(_, o)| g(o))
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

fn max_abs_over(tr: &[(f64, Outputs)], t0: f64, t1: f64, g: impl Fn(&Outputs) -> f64) -> f64 {
    tr.iter()
        .filter(|(t, _)| *t >= t0 && *t <= t1)
        .map(|(_, o)| g(o).abs())
        .fold(0.0, f64::max)
}

fn at(tr: &[(f64, Outputs)], t: f64) -> Outputs {
    tr.iter()
        .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
        .unwrap()
        .1
}

#[test]
fn filter_surfaces_match_their_parameters() {
    // Every filter surface of the data file through the system at dt = 10 ms:
    // first order — small step = c(1 − e^{−t/τ}) within 1e-9 rad, large step
    // moves at the rate limit (slope within 0.1 %); second order — small step
    // = closed form within 1e-6 rad (input held per sub-step, exact transition).
    let c = cfg();
    let (mut firsts, mut seconds) = (0, 0);
    for s in Surface::ALL {
        let SurfaceConfig::Filter(p) = c.surfaces[s.index()] else {
            continue;
        };
        let i = s.index();
        let span = p.max - p.min;
        let base = p.min + 0.5 * span;
        let small = 0.01 * span;
        let mut sys = ActuatorSystem::new(&c);
        let mut u = Inputs::default();
        u.cmd[i] = base;
        sys.initialize(0.0, &u);
        u.cmd[i] = base + small;
        let dt = 0.01;
        for k in 1..=300 {
            sys.step(&u, dt);
            let t = k as f64 * dt;
            let y = sys.outputs().surface[i] - base;
            let expect = match p.order {
                FilterOrder::First { time_constant: tau } => {
                    // Small enough not to be rate limited?
                    assert!(
                        small / tau < p.rate_limit,
                        "{s:?}: small step is rate limited"
                    );
                    small * (1.0 - (-t / tau).exp())
                }
                FilterOrder::Second {
                    natural_frequency: w,
                    damping: z,
                } => {
                    assert!(z < 1.0);
                    let wd = w * (1.0 - z * z).sqrt();
                    small
                        * (1.0
                            - (-z * w * t).exp()
                                * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin()))
                }
            };
            let tol = match p.order {
                FilterOrder::First { .. } => 1e-9,
                FilterOrder::Second { .. } => 1e-6,
            };
            assert!((y - expect).abs() < tol, "{s:?} t={t}: {y} vs {expect}");
        }
        match p.order {
            FilterOrder::First { .. } => firsts += 1,
            FilterOrder::Second { .. } => seconds += 1,
        }
        // Large step from min to max: slope between 20 % and 60 % of the travel.
        let mut sys = ActuatorSystem::new(&c);
        u.cmd[i] = p.min;
        sys.initialize(0.0, &u);
        u.cmd[i] = p.max;
        let (mut t20, mut t60, mut t) = (f64::NAN, f64::NAN, 0.0);
        let dt = 1e-3;
        while t < 2.0 * span / p.rate_limit + 1.0 {
            sys.step(&u, dt);
            t += dt;
            let y = sys.outputs().surface[i];
            if t20.is_nan() && y >= p.min + 0.2 * span {
                t20 = t;
            }
            if t60.is_nan() && y >= p.min + 0.6 * span {
                t60 = t;
            }
        }
        let rate = 0.4 * span / (t60 - t20);
        eprintln!(
            "{s:?}: measured rate {rate:.5} rad/s, limit {:.5}",
            p.rate_limit
        );
        assert!(
            (rate - p.rate_limit).abs()
                < 0.01 * p.rate_limit + 0.4 * span / (t60 - t20).powi(2) * dt
        );
    }
    // The A320 data has filter surfaces of both orders (elevator, stabiliser, rudder, spoiler
    // and flap first order; the left aileron second order).
    assert!(
        firsts >= 1 && seconds >= 1,
        "{firsts} first- and {seconds} second-order filter surfaces"
    );
}

#[test]
fn dual_ema_aileron_rate_and_bandwidth() {
    // Effective deflection of the right aileron at q̄ = 0:
    // rate limit = v_max/(r·cos δ) = 0.1/0.0525 = 1.905 rad/s near δ = 0 (±3 %),
    // small-signal gain at K_x = 31.4 rad/s ≈ 1/√2 (±12 %).
    let c = cfg();
    let p = dual(&c);
    let tr = run(&c, |t| if t < 0.1 { -0.1 } else { 0.1 }, 0.0, 1e-3, 1.0);
    let t_of = |y: f64| tr.iter().find(|(_, o)| o.surface[AIL] >= y).unwrap().0;
    let rate = 0.1 / (t_of(0.05) - t_of(-0.05));
    let expect = p.ema.controller.max_speed / p.structure.arm;
    eprintln!("aileron rate {rate:.4} rad/s, expected {expect:.4}");
    assert!((rate - expect).abs() < 0.03 * expect);
    let w = p.ema.controller.position_gain;
    let amp = 0.2f64.to_radians();
    let dt = 1e-3;
    let tr = run(
        &c,
        |t| amp * (w * t).sin(),
        0.0,
        dt,
        4.0 + 20.0 * std::f64::consts::PI / w,
    );
    let (mut a, mut b, mut n) = (0.0, 0.0, 0);
    for (t, o) in tr.iter().filter(|(t, _)| *t > 4.0) {
        // Output at t responds to the input held from t − dt: correlate with t − dt/2.
        let tc = t - 0.5 * dt;
        a += o.surface[AIL] * (w * tc).sin();
        b += o.surface[AIL] * (w * tc).cos();
        n += 1;
    }
    let g = 2.0 * (a * a + b * b).sqrt() / n as f64 / amp;
    eprintln!(
        "aileron gain at K_x: {g:.4}, phase {:.2} deg",
        b.atan2(a).to_degrees()
    );
    assert!((g - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.12 * std::f64::consts::FRAC_1_SQRT_2);
}

#[test]
fn gain_difference_gives_a_twist_that_persists_with_the_command() {
    let c = with_case(ForceFightCase::GainDifference, 0.5);
    let p = dual(&c);
    let tr = run(&c, doublet, QBAR, 0.01, 13.0);
    let r = p.structure.arm;
    for (a, t0, t1) in [
        (5f64.to_radians(), 4.0, 5.0),
        (-5f64.to_radians(), 9.0, 10.0),
    ] {
        let x1 = r * a.sin();
        let (_, _, mt, _, _) = static_solution(&p, [x1, 1.25 * x1], QBAR);
        let m = mean_over(&tr, t0, t1, |o| o.aileron.twist_moment);
        eprintln!(
            "gain case hold {:.0} deg: M_t {m:.2} N·m, static {mt:.2}",
            a.to_degrees()
        );
        assert!((m - mt).abs() < 0.05 * mt.abs(), "{m} vs {mt}");
        assert!(m.abs() > 30.0);
    }
    // After the doublet (command back at 0) the twist vanishes.
    assert!(max_abs_over(&tr, 12.5, 13.0, |o| o.aileron.twist_moment) < 2.0);
}

#[test]
fn time_delay_twist_vanishes_when_the_command_is_constant() {
    let c = with_case(ForceFightCase::TimeDelay, 0.5);
    let p = dual(&c);
    let tr = run(&c, doublet, QBAR, 0.01, 13.0);
    let r = p.structure.arm;
    // Quasi-static estimate: the largest static twist over the first
    // transition with lane 1 at cmd(t) and lane 2 at cmd(t − 0.2 s).
    let mt = (0..=150)
        .map(|k| {
            let t = 1.0 + 0.01 * k as f64;
            static_solution(&p, [r * doublet(t).sin(), r * doublet(t - 0.2).sin()], QBAR).2
        })
        .fold(0.0, |m: f64, v| m.max(v.abs()));
    let peak = max_abs_over(&tr, 1.0, 2.5, |o| o.aileron.twist_moment);
    let hold = max_abs_over(&tr, 3.0, 5.0, |o| o.aileron.twist_moment);
    let hold2 = max_abs_over(&tr, 8.0, 10.0, |o| o.aileron.twist_moment);
    eprintln!(
        "delay case: ramp peak {peak:.2} N·m (quasi-static {mt:.2}), hold max {hold:.3} / {hold2:.3}"
    );
    assert!((peak - mt.abs()).abs() < 0.25 * mt.abs());
    assert!(hold < 0.05 * peak && hold2 < 0.05 * peak);
}

#[test]
fn position_offset_gives_a_large_steady_twist_countered_by_the_healthy_ema() {
    let c = with_case(ForceFightCase::PositionOffset, 0.5);
    let p = dual(&c);
    let tr = run(&c, |_| 0.0, QBAR, 0.01, 3.0);
    let dx = c.force_fight.offset;
    let (d1, d2, mt, f1, f2) = static_solution(&p, [0.0, dx], QBAR);
    let o = at(&tr, 3.0);
    eprintln!(
        "offset case: M_t {:.2} N·m (static {mt:.2}), F1 {:.0} N, F2 {:.0} N (static {f1:.0}, {f2:.0}), δ {:.3}/{:.3} deg (static {:.3}/{:.3})",
        o.aileron.twist_moment,
        o.ema[0].force,
        o.ema[1].force,
        o.aileron.station_deflection[0].to_degrees(),
        o.aileron.station_deflection[1].to_degrees(),
        d1.to_degrees(),
        d2.to_degrees()
    );
    assert!((o.aileron.twist_moment - mt).abs() < 0.03 * mt.abs());
    assert!(
        o.ema[0].force * o.ema[1].force < 0.0,
        "EMA 1 counters EMA 2"
    );
    assert!((o.ema[0].force - f1).abs() < 0.05 * f1.abs());
    assert!((o.ema[1].force - f2).abs() < 0.05 * f2.abs());
    // "Large": several times the gain case's twist at 5° of command.
    assert!(o.aileron.twist_moment.abs() > 100.0);
}

/// Effective deflection reachable by the healthy EMA after a failure at 0.5 s:
/// (station 2 after settling, δ_eff at the lowest command, δ_eff at the highest).
fn authority(case: ForceFightCase) -> (f64, f64, f64) {
    let c = with_case(case, 0.5);
    let p = dual(&c);
    let tr = run(
        &c,
        |t| {
            if t < 3.0 {
                0.0
            } else if t < 6.0 {
                p.min
            } else {
                p.max
            }
        },
        QBAR,
        0.01,
        9.0,
    );
    let s2 = at(&tr, 2.9).aileron.station_deflection[1];
    (s2, at(&tr, 5.9).surface[AIL], at(&tr, 8.9).surface[AIL])
}

#[test]
fn failures_downward_runaway_and_stuck_leave_authority_upward_runaway_does_not() {
    let c = cfg();
    let p = dual(&c);
    let margin = 2f64.to_radians();
    // Downward runaway: station 2 on the down stop; EMA 1 can still cancel the
    // roll (δ_eff < −2°) and move the surface both ways.
    let (s2, lo, hi) = authority(ForceFightCase::RunawayDown);
    eprintln!(
        "runaway down: station 2 {:.2} deg, δ_eff range [{:.2}, {:.2}] deg",
        s2.to_degrees(),
        lo.to_degrees(),
        hi.to_degrees()
    );
    assert!((s2 - p.structure.stop_down).abs() < 1f64.to_radians());
    assert!(lo < -margin && hi > lo + 2.0 * margin);
    // Stuck at ≈ 0: full authority both ways.
    let (s2, lo, hi) = authority(ForceFightCase::Stuck);
    eprintln!(
        "stuck: station 2 {:.2} deg, δ_eff range [{:.2}, {:.2}] deg",
        s2.to_degrees(),
        lo.to_degrees(),
        hi.to_degrees()
    );
    assert!(s2.abs() < 0.5f64.to_radians());
    assert!(lo < -margin && hi > margin);
    // Upward runaway: station 2 on the up stop; even with EMA 1 at full down
    // command the effective deflection stays up (< −2°): the runaway cannot be
    // cancelled.
    let (s2, lo, hi) = authority(ForceFightCase::RunawayUp);
    eprintln!(
        "runaway up: station 2 {:.2} deg, δ_eff range [{:.2}, {:.2}] deg",
        s2.to_degrees(),
        lo.to_degrees(),
        hi.to_degrees()
    );
    assert!((s2 - p.structure.stop_up).abs() < 1f64.to_radians());
    assert!(hi < -margin, "no authority to cancel: {}", hi.to_degrees());
    assert!(lo < hi);
}

#[test]
fn results_change_by_less_than_one_percent_when_the_communication_step_halves() {
    for case in [
        ForceFightCase::GainDifference,
        ForceFightCase::TimeDelay,
        ForceFightCase::PositionOffset,
        ForceFightCase::RunawayDown,
    ] {
        let c = with_case(case, 0.5);
        let a = run(&c, doublet, QBAR, 0.01, 13.0);
        let b = run(&c, doublet, QBAR, 0.005, 13.0);
        type Get = fn(&Outputs) -> f64;
        let signals: [(&str, Get); 5] = [
            ("twist", |o| o.aileron.twist_moment),
            ("delta_eff", |o| o.surface[AIL]),
            ("station2", |o| o.aileron.station_deflection[1]),
            ("force1", |o| o.ema[0].force),
            ("torque2", |o| o.ema[1].motor_torque),
        ];
        for (name, g) in signals {
            // Normalised by the signal's range (max − min) over the run.
            let hi = a.iter().map(|(_, o)| g(o)).fold(f64::MIN, f64::max);
            let lo = a.iter().map(|(_, o)| g(o)).fold(f64::MAX, f64::min);
            let peak = hi - lo;
            let mut worst: f64 = 0.0;
            let mut t_worst = 0.0;
            for (k, (t, o)) in a.iter().enumerate() {
                let (tb, ob) = &b[2 * k + 1];
                assert!((t - tb).abs() < 1e-9);
                if (g(o) - g(ob)).abs() > worst {
                    worst = (g(o) - g(ob)).abs();
                    t_worst = *t;
                }
            }
            eprintln!(
                "{case:?} {name}: max difference {worst:.4} = {:.3} % of range {peak:.4} (at t = {t_worst:.2} s)",
                100.0 * worst / peak
            );
            // The motor torque inside the screw's stick band (±18 % of the load
            // torque) depends on when the friction sticks; it is held to 1 % of
            // its range or 1 % of the stall torque K_t·I_max, the larger.
            let floor = if name == "torque2" {
                0.01 * 0.5 * 35.0
            } else {
                0.0
            };
            assert!(
                worst < (0.01 * peak).max(floor),
                "{case:?} {name}: {worst} vs range {peak}"
            );
        }
    }
}

#[test]
fn snapshot_restores_a_run_bit_for_bit() {
    let c = with_case(ForceFightCase::TimeDelay, 0.5);
    let mut sys = ActuatorSystem::new(&c);
    let mut u = Inputs {
        qbar: QBAR,
        ..Default::default()
    };
    for k in 0..150 {
        u.cmd[AIL] = doublet(k as f64 * 0.01);
        u.cmd[0] = 0.01 * (k as f64 * 0.05).sin();
        sys.step(&u, 0.01);
    }
    let mut bytes = Vec::new();
    sys.save(&mut bytes);
    let mut other = ActuatorSystem::new(&c);
    other.load(&mut Reader::new(&bytes)).unwrap();
    for _ in 0..50 {
        sys.step(&u, 0.01);
        other.step(&u, 0.01);
    }
    assert_eq!(sys.outputs(), other.outputs());
    assert_eq!(sys.time().to_bits(), other.time().to_bits());
}

/// Largest difference of `g` between two traces sampled at the same times,
/// as a fraction of the signal's range (max − min) in the reference `r`, and
/// the relative difference of the peak |g|.
fn compare(a: &[(f64, Outputs)], r: &[(f64, Outputs)], g: impl Fn(&Outputs) -> f64) -> (f64, f64) {
    assert_eq!(a.len(), r.len());
    let hi = r.iter().map(|(_, o)| g(o)).fold(f64::MIN, f64::max);
    let lo = r.iter().map(|(_, o)| g(o)).fold(f64::MAX, f64::min);
    let mut worst: f64 = 0.0;
    for ((ta, oa), (tr, or)) in a.iter().zip(r) {
        assert!((ta - tr).abs() < 1e-9);
        worst = worst.max((g(oa) - g(or)).abs());
    }
    let peak = |t: &[(f64, Outputs)]| t.iter().map(|(_, o)| g(o).abs()).fold(0.0, f64::max);
    (worst / (hi - lo), (peak(a) - peak(r)).abs() / peak(r))
}

type Signal = (&'static str, fn(&Outputs) -> f64);

const FF_SIGNALS: [Signal; 6] = [
    ("twist", |o| o.aileron.twist_moment),
    ("force1", |o| o.ema[0].force),
    ("force2", |o| o.ema[1].force),
    ("delta_eff", |o| o.surface[AIL]),
    ("station2", |o| o.aileron.station_deflection[1]),
    ("torque2", |o| o.ema[1].motor_torque),
];

const FF_CASES: [ForceFightCase; 6] = [
    ForceFightCase::GainDifference,
    ForceFightCase::TimeDelay,
    ForceFightCase::PositionOffset,
    ForceFightCase::Stuck,
    ForceFightCase::RunawayUp,
    ForceFightCase::RunawayDown,
];

#[test]
fn data_file_substep_agrees_with_a_5_us_reference_over_the_force_fight_cases() {
    // Every force-fight case from 0.5 s, then the ±5° doublet at q̄ = 4 kPa,
    // dt = 10 ms, 13 s: the data file's sub-step (100 µs, current loop exact)
    // against the same model at h = 5 µs (2 000 sub-steps per 10 ms). The
    // integration error is first order in h (measured: halves with h);
    // tolerance 1 % of each signal's range for the largest difference and 1 %
    // for the peak |value| (measured worst: the 5 mm offset step, rod force 2
    // 0.71 % of range, peak 0.42 %; all others ≤ 0.41 %).
    let h = cfg().max_substep;
    assert!(
        h >= 1e-4,
        "the test is meant for the coarse production sub-step"
    );
    for case in FF_CASES {
        let mut c = with_case(case, 0.5);
        let a = run(&c, doublet, QBAR, 0.01, 13.0);
        c.max_substep = 5e-6;
        let r = run(&c, doublet, QBAR, 0.01, 13.0);
        for (name, g) in FF_SIGNALS {
            let (worst, peak) = compare(&a, &r, g);
            eprintln!(
                "{case:?} {name}: h = {h:e} vs 5 us: max difference {:.3} % of range, peak {:.3} %",
                100.0 * worst,
                100.0 * peak
            );
            assert!(worst < 0.01, "{case:?} {name}: {worst}");
            assert!(peak < 0.01, "{case:?} {name}: peak {peak}");
        }
    }
}

/// The doublet sampled every 20 ms and interpolated linearly: a command that
/// the first-order hold at 5, 10 and 20 ms reproduces exactly.
fn doublet_20ms(t: f64) -> f64 {
    let k = (t / 0.02).floor();
    let a = t / 0.02 - k;
    (1.0 - a) * doublet(k * 0.02) + a * doublet((k + 1.0) * 0.02)
}

#[test]
fn results_do_not_depend_on_the_communication_step_5_10_20_ms() {
    // The same force-fight runs at dt = 5, 10 and 20 ms, compared every 20 ms.
    // The input is made identical for the three: the doublet interpolated
    // linearly between 20 ms knots (which the first-order hold reproduces at
    // any of the three dt), sampled at t + dt to take out the hold's latency of
    // one step (the FMU ramps to cmd(t_k) over [t_k, t_k + dt]). So only the
    // FMU's numerics can differ: the sub-step is 100 µs in all three, the lever
    // sines are re-evaluated at each communication point. Measured ≤ 1e-11 of
    // each signal's range (rounding), tolerance 1e-9. The effect of the input hold itself
    // (a dt-dependent piecewise-linear command) is bounded by
    // `results_change_by_less_than_one_percent_when_the_communication_step_halves`.
    for case in FF_CASES {
        let c = with_case(case, 0.5);
        let traces: Vec<Vec<(f64, Outputs)>> = [0.005, 0.01, 0.02]
            .iter()
            .map(|&dt| {
                let tr = run(&c, |t| doublet_20ms(t + dt), QBAR, dt, 13.0);
                let every = (0.02 / dt).round() as usize;
                tr.into_iter().skip(every - 1).step_by(every).collect()
            })
            .collect();
        for (name, g) in FF_SIGNALS {
            let mut worst: f64 = 0.0;
            for other in [&traces[0], &traces[2]] {
                worst = worst.max(compare(other, &traces[1], g).0);
            }
            eprintln!(
                "{case:?} {name}: dt 5/20 ms vs 10 ms: max difference {:.2e} of range",
                worst
            );
            assert!(worst < 1e-9, "{case:?} {name}: {worst}");
        }
    }
}
