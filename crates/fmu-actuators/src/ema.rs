//! One electro-mechanical actuator (EMA): motor, rotor and gear inertia, ball
//! screw, rod compliance and the cascaded position–speed–current controller.
//!
//! Frames and signs: the nut position `x` (m) is positive when the actuator
//! extends, which moves the surface trailing edge down (positive deflection).
//! The motor speed ω_m (rad/s) is positive when extending, v = ρ·ω_m. The rod
//! force F (N) is positive in compression:
//! F = k_a·(x − x_att) + c_a·(v − v_att), with x_att the attachment (horn)
//! displacement. The rod pushes the surface with +F and the nut with −F.
//!
//! Mechanics (physics reference §8.1): (J_m + J_g)·ω̇ = K_t·i − ρ·F − b_m·ω − T_f,
//! T_f the screw friction of [`crate::ball_screw`] (stick–slip).
//!
//! Controller (inner to outer, all saturated, integrators with conditional
//! integration as anti-windup):
//! * position P: ω_cmd = sat(K_x·(x_cmd − x)/ρ, ±v_max/ρ), the nut position
//!   measured by the motor resolver; K_x (1/s) is the small-signal position
//!   bandwidth, v_max the rate limit;
//! * speed PI: i_cmd = sat(K_ps·e_ω + ∫K_is·e_ω, ±I_max);
//! * current PI with back-EMF feed-forward: u = sat(K_pi·e_i + ∫K_ii·e_i + K_e·ω, ±U_dc).
#![forbid(unsafe_code)]

use crate::ball_screw::BallScrewParams;
use crate::motor::{Motor, MotorParams};

/// Rod (actuator + attachment) compliance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodParams {
    /// Series stiffness k_a of screw, bearings, rod and back-up structure, N/m.
    pub stiffness: f64,
    /// Damping c_a, N·s/m.
    pub damping: f64,
}

/// Cascaded controller parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerParams {
    /// Position-loop gain K_x, 1/s (small-signal bandwidth in rad/s).
    pub position_gain: f64,
    /// Nut speed limit v_max (rate limit of the speed command), m/s.
    pub max_speed: f64,
    /// Speed-loop proportional gain, A·s/rad.
    pub speed_kp: f64,
    /// Speed-loop integral gain, A/rad.
    pub speed_ki: f64,
    /// Current-loop proportional gain, V/A.
    pub current_kp: f64,
    /// Current-loop integral gain, V/(A·s).
    pub current_ki: f64,
}

/// All parameters of one EMA.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmaParams {
    /// Motor.
    pub motor: MotorParams,
    /// Gear and ball screw.
    pub screw: BallScrewParams,
    /// Rod compliance.
    pub rod: RodParams,
    /// Controller.
    pub controller: ControllerParams,
}

impl EmaParams {
    /// Rotor + gear inertia at the motor, kg·m².
    pub fn inertia(&self) -> f64 {
        self.motor.rotor_inertia + self.screw.gear_inertia
    }

    /// No-load nut speed at full voltage, m/s: ρ·K_t·U/(K_t·K_e + R·b).
    pub fn no_load_speed(&self) -> f64 {
        self.screw.ratio() * self.motor.no_load_speed(self.motor.voltage_limit)
    }

    /// Stall force at the current limit, N: η_d·K_t·I_max·2π·N/l (less Coulomb friction).
    pub fn stall_force(&self) -> f64 {
        self.screw
            .driving_force(self.motor.torque_constant * self.motor.current_limit)
    }
}

/// Controller memories.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EmaController {
    /// Speed-loop integrator (current command part), A.
    pub speed_int: f64,
    /// Current-loop integrator (voltage part), V.
    pub current_int: f64,
}
snapshot::impl_snapshot!(EmaController {
    speed_int,
    current_int
});

/// Quantities of an EMA sub-step that depend only on the parameters and the
/// sub-step `h` (computed once per communication step, not per sub-step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmaStepConsts {
    /// Sub-step h, s.
    pub h: f64,
    /// Transmission ratio ρ, m/rad.
    pub rho: f64,
    /// Motor speed limit v_max/ρ, rad/s.
    pub w_max: f64,
    /// Rotor + gear inertia, kg·m².
    pub inertia: f64,
    /// Load-proportional friction coefficient when driving, 1/η_d − 1.
    pub mu_drive: f64,
    /// Load-proportional friction coefficient when back-driven, 1 − η_b.
    pub mu_back: f64,
    /// Electrical decay factor exp(−R·h/L).
    pub decay: f64,
}

impl EmaStepConsts {
    /// The constants of `p` for the sub-step `h` (the same expressions as the
    /// per-call versions, so results are bit-identical).
    pub fn new(p: &EmaParams, h: f64) -> Self {
        let rho = p.screw.ratio();
        Self {
            h,
            rho,
            w_max: p.controller.max_speed / rho,
            inertia: p.inertia(),
            mu_drive: 1.0 / p.screw.efficiency - 1.0,
            mu_back: 1.0 - p.screw.backdrive_efficiency,
            decay: p.motor.decay(h),
        }
    }
}

/// One EMA: parameters and run-time state.
#[derive(Debug, Clone, PartialEq)]
pub struct Ema {
    /// Parameters (not part of the snapshot).
    pub params: EmaParams,
    /// Motor electrical state.
    pub motor: Motor,
    /// Motor speed ω_m, rad/s.
    omega: f64,
    /// Nut position x, m.
    x: f64,
    /// The screw friction sticks (ω_m = 0 held by friction).
    sticking: bool,
    /// The nut is jammed (failure): x frozen, ω_m = 0.
    jammed: bool,
    /// Controller memories.
    pub ctrl: EmaController,
    /// Last terminal voltage, V.
    voltage: f64,
}
snapshot::impl_snapshot!(Ema {
    motor,
    omega,
    x,
    sticking,
    jammed,
    ctrl,
    voltage
});

impl Ema {
    /// A new EMA at rest at the nut position `x0`, without load.
    pub fn new(params: EmaParams, x0: f64) -> Self {
        let mut e = Self {
            params,
            motor: Motor::default(),
            omega: 0.0,
            x: x0,
            sticking: true,
            jammed: false,
            ctrl: EmaController::default(),
            voltage: 0.0,
        };
        e.trim(x0, 0.0);
        e
    }

    /// Trim: at rest at `x0` holding the rod force `force` (N) with the
    /// current that balances it ideally; controller integrators set so the
    /// controller output equals that state.
    pub fn trim(&mut self, x0: f64, force: f64) {
        let p = &self.params;
        let i = p.screw.ratio() * force / p.motor.torque_constant;
        self.x = x0;
        self.omega = 0.0;
        self.motor.current = i;
        self.ctrl.speed_int = i.clamp(-p.motor.current_limit, p.motor.current_limit);
        self.ctrl.current_int = p.motor.resistance * i;
        self.voltage = p.motor.resistance * i;
        self.sticking = true;
        self.jammed = false;
    }

    /// Nut position, m.
    pub fn position(&self) -> f64 {
        self.x
    }

    /// Nut speed, m/s.
    pub fn speed(&self) -> f64 {
        self.params.screw.ratio() * self.omega
    }

    /// Motor speed, rad/s.
    pub fn motor_speed(&self) -> f64 {
        self.omega
    }

    /// Motor torque K_t·i, N·m.
    pub fn motor_torque(&self) -> f64 {
        self.motor.torque(&self.params.motor)
    }

    /// Winding current, A.
    pub fn current(&self) -> f64 {
        self.motor.current
    }

    /// Last terminal voltage, V.
    pub fn voltage(&self) -> f64 {
        self.voltage
    }

    /// Whether the nut is jammed.
    pub fn is_jammed(&self) -> bool {
        self.jammed
    }

    /// Jam the nut where it is (stuck failure).
    pub fn jam(&mut self) {
        self.jammed = true;
        self.omega = 0.0;
    }

    /// Rod force (N, compression positive) for the attachment displacement
    /// `x_att` (m) and speed `v_att` (m/s).
    pub fn rod_force(&self, x_att: f64, v_att: f64) -> f64 {
        self.rod_force_with(x_att, v_att, self.params.screw.ratio())
    }

    /// [`Ema::rod_force`] with the transmission ratio `rho` precomputed.
    #[inline]
    pub fn rod_force_with(&self, x_att: f64, v_att: f64, rho: f64) -> f64 {
        let r = &self.params.rod;
        r.stiffness * (self.x - x_att) + r.damping * (rho * self.omega - v_att)
    }

    /// Cascaded controller: terminal voltage (V) for the nut command `x_cmd`
    /// (m); updates the integrators over `h`.
    pub fn control(&mut self, x_cmd: f64, h: f64) -> f64 {
        let k = EmaStepConsts::new(&self.params, h);
        self.control_with(x_cmd, &k)
    }

    /// [`Ema::control`] with the sub-step constants precomputed.
    #[inline]
    pub fn control_with(&mut self, x_cmd: f64, k: &EmaStepConsts) -> f64 {
        let h = k.h;
        let p = &self.params;
        let c = &p.controller;
        let m = &p.motor;
        let rho = k.rho;
        // Position loop.
        let w_max = k.w_max;
        let w_cmd = (c.position_gain * (x_cmd - self.x) / rho).clamp(-w_max, w_max);
        // Speed loop with conditional integration.
        let e_w = w_cmd - self.omega;
        let i_un = c.speed_kp * e_w + self.ctrl.speed_int;
        let i_cmd = i_un.clamp(-m.current_limit, m.current_limit);
        if i_un == i_cmd || (i_un > i_cmd) != (e_w > 0.0) {
            self.ctrl.speed_int += c.speed_ki * e_w * h;
        }
        self.ctrl.speed_int = self.ctrl.speed_int.clamp(-m.current_limit, m.current_limit);
        // Current loop with back-EMF feed-forward and conditional integration.
        let e_i = i_cmd - self.motor.current;
        let u_un = c.current_kp * e_i + self.ctrl.current_int + m.back_emf_constant * self.omega;
        let u = u_un.clamp(-m.voltage_limit, m.voltage_limit);
        if u_un == u || (u_un > u) != (e_i > 0.0) {
            self.ctrl.current_int += c.current_ki * e_i * h;
        }
        self.ctrl.current_int = self
            .ctrl
            .current_int
            .clamp(-m.voltage_limit, m.voltage_limit);
        u
    }

    /// Advance the plant by `h` with the terminal voltage `u` (V, clamped to
    /// ±U_dc) against the rod force `force` (N, compression positive).
    ///
    /// Electrical part exact (see [`crate::motor`]), then the rotor with
    /// semi-implicit Euler and stick–slip friction: a velocity reversal within
    /// the step ends in sticking; a sticking rotor breaks away only when the
    /// net torque exceeds the friction capacity.
    pub fn plant_step(&mut self, u: f64, force: f64, h: f64) {
        let k = EmaStepConsts::new(&self.params, h);
        self.plant_step_with(u, force, &k);
    }

    /// [`Ema::plant_step`] with the sub-step constants precomputed
    /// (bit-identical: the same expressions, evaluated once per step size).
    #[inline]
    pub fn plant_step_with(&mut self, u: f64, force: f64, k: &EmaStepConsts) {
        let h = k.h;
        let p = &self.params;
        let u = u.clamp(-p.motor.voltage_limit, p.motor.voltage_limit);
        self.voltage = u;
        self.motor.step_with_decay(&p.motor, u, self.omega, k.decay);
        if self.jammed {
            self.omega = 0.0;
            return;
        }
        let rho = k.rho;
        let t_load = rho * force;
        let t_net = self.motor.torque(&p.motor) - t_load - p.motor.viscous_friction * self.omega;
        let j = k.inertia;
        // Friction capacity as `BallScrewParams::friction_capacity`, μ precomputed.
        let capacity = |dir: f64| {
            let mu = if dir * t_load > 0.0 {
                k.mu_drive
            } else {
                k.mu_back
            };
            mu * t_load.abs() + p.screw.coulomb_torque
        };
        if self.sticking || self.omega == 0.0 {
            let dir = t_net.signum();
            let cap = capacity(dir);
            if t_net.abs() <= cap {
                self.omega = 0.0;
                self.sticking = true;
                return;
            }
            self.sticking = false;
            self.omega = h * (t_net - dir * cap) / j;
        } else {
            let dir = self.omega.signum();
            let cap = capacity(dir);
            let w_new = self.omega + h * (t_net - dir * cap) / j;
            if w_new * self.omega <= 0.0 {
                self.omega = 0.0;
                self.sticking = true;
            } else {
                self.omega = w_new;
            }
        }
        self.x += rho * self.omega * h;
    }

    /// Controller and plant over `h`: nut command `x_cmd` (m), rod force `force` (N).
    pub fn step(&mut self, x_cmd: f64, force: f64, h: f64) {
        let k = EmaStepConsts::new(&self.params, h);
        self.step_with(x_cmd, force, &k);
    }

    /// [`Ema::step`] with the sub-step constants precomputed.
    #[inline]
    pub fn step_with(&mut self, x_cmd: f64, force: f64, k: &EmaStepConsts) {
        let u = self.control_with(x_cmd, k);
        self.plant_step_with(u, force, k);
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::config::ActuatorConfig;
    use crate::system::SurfaceConfig;

    /// The EMA parameters of the right aileron in the data file.
    pub(crate) fn a320_ema() -> EmaParams {
        let cfg = ActuatorConfig::load_default().expect("data file");
        match &cfg.surfaces[3] {
            SurfaceConfig::DualEma(d) => d.ema,
            SurfaceConfig::Filter(_) => panic!("right aileron is a dual EMA in the data file"),
        }
    }

    const H: f64 = 2.5e-5;

    #[test]
    fn no_load_speed_matches_voltage_over_back_emf() {
        // Full voltage, no rod load: v → ρ·K_t·U/(K_t·K_e + R·b_m)
        // = 2.6526e-4·539.89 = 0.14321 m/s for the file's numbers.
        let p = a320_ema();
        let mut e = Ema::new(p, 0.0);
        let mut t = 0.0;
        while t < 1.0 {
            e.plant_step(p.motor.voltage_limit, 0.0, H);
            t += H;
        }
        let expect = p.screw.ratio() * p.motor.torque_constant * p.motor.voltage_limit
            / (p.motor.torque_constant * p.motor.back_emf_constant
                + p.motor.resistance * p.motor.viscous_friction);
        assert!(
            (expect - 0.1432).abs() < 1e-3,
            "independent number {expect}"
        );
        assert!(
            (e.speed() - expect).abs() < 1e-4 * expect,
            "speed {} vs {expect}",
            e.speed()
        );
    }

    #[test]
    fn stall_force_matches_torque_constant_current_limit_and_efficiency() {
        // Rod end on a fixed anchor (x_att = 0); the command is ramped slowly
        // (0.5 mm/s, so the kinetic energy at stall adds < 0.5 %) beyond the
        // stall point (1.12 mm) so the drive saturates at I_max. Expected F = η_d·K_t·I_max·2π·N/l = 0.85·0.5·35·2π·3/0.005 = 56.08 kN.
        let p = a320_ema();
        let expect = 0.85 * 0.5 * 35.0 * 2.0 * std::f64::consts::PI * 3.0 / 0.005;
        assert!((p.stall_force() - expect).abs() < 1e-6 * expect);
        let mut e = Ema::new(p, 0.0);
        let mut t: f64 = 0.0;
        let mut f = 0.0;
        while t < 4.0 {
            let x_cmd = (5e-4 * t).min(4e-3);
            f = e.rod_force(0.0, 0.0);
            e.step(x_cmd, f, H);
            t += H;
        }
        assert!((e.current() - p.motor.current_limit).abs() < 1e-3 * p.motor.current_limit);
        assert!(
            (f - expect).abs() < 0.01 * expect,
            "stall force {f} vs {expect}"
        );
    }

    #[test]
    fn rate_limit_equals_max_speed_and_no_windup_overshoot() {
        // 20 mm step without load: the nut moves at v_max (slope between 20 %
        // and 80 % of the stroke), then settles with less than 1 % overshoot
        // (anti-windup of both integrators).
        let p = a320_ema();
        let mut e = Ema::new(p, 0.0);
        let mut t = 0.0;
        let (mut t20, mut t80) = (0.0, 0.0);
        let mut peak_x: f64 = 0.0;
        while t < 1.0 {
            e.step(0.02, 0.0, H);
            t += H;
            if t20 == 0.0 && e.position() >= 0.004 {
                t20 = t;
            }
            if t80 == 0.0 && e.position() >= 0.016 {
                t80 = t;
            }
            peak_x = peak_x.max(e.position());
        }
        let rate = 0.012 / (t80 - t20);
        let vmax = p.controller.max_speed;
        assert!((rate - vmax).abs() < 0.01 * vmax, "rate {rate} vs {vmax}");
        assert!(peak_x < 0.02 * 1.01, "overshoot {peak_x}");
        assert!((e.position() - 0.02).abs() < 1e-5);
    }

    #[test]
    fn position_bandwidth_matches_position_gain() {
        // Small-signal sine (0.2 mm, far below the rate limit) at f = K_x/2π:
        // the gain is 1/√2 and the phase −45° for the ideal first-order loop;
        // the inner loops shift this by a few per cent (tolerance 10 %, 10°).
        let p = a320_ema();
        let w = p.controller.position_gain;
        let mut e = Ema::new(p, 0.0);
        let (g, ph) = crate::surface_actuator::tests::freq_response(
            |u, h| {
                e.step(u, 0.0, h);
                e.position()
            },
            w,
            2e-4,
            H,
        );
        assert!(
            (g - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.1 * std::f64::consts::FRAC_1_SQRT_2,
            "gain {g}"
        );
        assert!(
            (ph.to_degrees() + 45.0).abs() < 10.0,
            "phase {}",
            ph.to_degrees()
        );
    }

    #[test]
    fn irreversible_screw_holds_a_load_without_current() {
        // η_b = 0: friction capacity under back-driving equals the load, so a
        // 20 kN rod load cannot back-drive an unpowered motor; with η_b = 0.8
        // it does.
        let mut p = a320_ema();
        p.screw.backdrive_efficiency = 0.0;
        let mut e = Ema::new(p, 0.0);
        for _ in 0..4000 {
            e.plant_step(0.0, 2e4, H);
        }
        assert_eq!(e.position(), 0.0);
        p.screw.backdrive_efficiency = 0.8;
        let mut e = Ema::new(p, 0.0);
        for _ in 0..4000 {
            e.plant_step(0.0, 2e4, H);
        }
        assert!(e.position() < -1e-4, "back-driven: {}", e.position());
    }
}
