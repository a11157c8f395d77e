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
//!
//! Numerics per sub-step h ([`Ema::step_with`]): the position and speed loops
//! are sampled at the start of the sub-step (i_cmd held over it; the speed
//! loop at ω_s = 2π·60 rad/s has ω_s·h = 0.038 at h = 100 µs); the current
//! loop, the voltage limit and the winding are integrated exactly for the held
//! i_cmd and ω ([`crate::motor`]), so the 2π·1 kHz current loop no longer
//! limits h. A sub-step in which the voltage limit engages or releases is
//! re-run as [`SATURATION_PIECES`] exact pieces, each in the mode found at its
//! start (piecewise-exact; switching instant resolved to h/8). The rotor takes
//! the mean current of the sub-step and is advanced with semi-implicit Euler.
#![forbid(unsafe_code)]

use crate::ball_screw::BallScrewParams;
use crate::motor::{CurrentLoopStep, Motor, MotorParams};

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

/// Number of equal pieces into which a sub-step is split when the voltage
/// limit engages or releases within it (the switching instant is resolved to
/// h/8; see [`Ema::step_with`]).
pub const SATURATION_PIECES: u32 = 8;

/// Quantities of an EMA sub-step that depend only on the parameters and the
/// sub-step `h` (computed once per sub-step size, not per sub-step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmaStepConsts {
    /// Sub-step h, s.
    pub h: f64,
    /// Transmission ratio ρ, m/rad.
    pub rho: f64,
    /// Motor speed limit v_max/ρ, rad/s.
    pub w_max: f64,
    /// Position gain at the motor K_x/ρ, rad/(s·m).
    pub kx_over_rho: f64,
    /// h over the rotor + gear inertia, s/(kg·m²).
    pub h_over_inertia: f64,
    /// Load-proportional friction coefficient when driving, 1/η_d − 1.
    pub mu_drive: f64,
    /// Load-proportional friction coefficient when back-driven, 1 − η_b.
    pub mu_back: f64,
    /// Exact current-loop and winding transition over h.
    pub current: CurrentLoopStep,
    /// The same over h/[`SATURATION_PIECES`] (sub-steps in which the voltage
    /// limit engages or releases).
    pub piece: CurrentLoopStep,
}

impl EmaStepConsts {
    /// The constants of `p` for the sub-step `h`.
    pub fn new(p: &EmaParams, h: f64) -> Self {
        let rho = p.screw.ratio();
        let (kp, ki) = (p.controller.current_kp, p.controller.current_ki);
        Self {
            h,
            rho,
            w_max: p.controller.max_speed / rho,
            kx_over_rho: p.controller.position_gain / rho,
            h_over_inertia: h / p.inertia(),
            mu_drive: 1.0 / p.screw.efficiency - 1.0,
            mu_back: 1.0 - p.screw.backdrive_efficiency,
            current: CurrentLoopStep::new(&p.motor, kp, ki, h),
            piece: CurrentLoopStep::new(&p.motor, kp, ki, h / f64::from(SATURATION_PIECES)),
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

    /// Speed-loop output: the current command i_c (A) for the nut command
    /// `x_cmd` (m), sampled at the start of the sub-step; updates the speed
    /// integrator over `k.h` (conditional integration).
    #[inline(always)]
    fn current_command(&mut self, x_cmd: f64, k: &EmaStepConsts) -> f64 {
        let p = &self.params;
        let c = &p.controller;
        let i_max = p.motor.current_limit;
        // Position loop.
        let w_cmd = (k.kx_over_rho * (x_cmd - self.x)).clamp(-k.w_max, k.w_max);
        // Speed loop with conditional integration.
        let e_w = w_cmd - self.omega;
        let i_un = c.speed_kp * e_w + self.ctrl.speed_int;
        let i_cmd = i_un.clamp(-i_max, i_max);
        if i_un == i_cmd || (i_un > i_cmd) != (e_w > 0.0) {
            self.ctrl.speed_int += c.speed_ki * e_w * k.h;
        }
        self.ctrl.speed_int = self.ctrl.speed_int.clamp(-i_max, i_max);
        i_cmd
    }

    /// One exact piece of the current loop over `t.h` for the held current
    /// command `i_cmd` and rotor speed, in the voltage mode (linear or
    /// saturated) found at its start. Returns the mean current over the piece
    /// and whether the mode at its end differs from the mode at its start.
    #[inline(always)]
    fn current_piece(&mut self, i_cmd: f64, t: &CurrentLoopStep) -> (f64, bool) {
        let p = &self.params;
        let m = &p.motor;
        let (kp, ki) = (p.controller.current_kp, p.controller.current_ki);
        let (r, u_max) = (m.resistance, m.voltage_limit);
        let i0 = self.motor.current;
        let z0 = self.ctrl.current_int;
        let ff = m.back_emf_constant * self.omega;
        let e0 = i_cmd - i0;
        let u_un = kp * e0 + z0 + ff;
        let saturated = u_un.abs() > u_max;
        let (i1, z1, i_mean) = if !saturated {
            // Linear loop: (ε, ζ) = (i − i_c, z − R·i_c) through Φ, Ψ.
            let (e, zeta) = (-e0, z0 - r * i_cmd);
            (
                i_cmd + t.phi[0][0] * e + t.phi[0][1] * zeta,
                r * i_cmd + t.phi[1][0] * e + t.phi[1][1] * zeta,
                i_cmd + t.psi[0][0] * e + t.psi[0][1] * zeta,
            )
        } else {
            // Voltage held at ±U_dc: open-loop winding; the integrator only
            // unwinds (conditional integration, decided at the start).
            let u = u_max.copysign(u_un);
            let i_ss = (u - ff) / r;
            let i_mean = i_ss + (i0 - i_ss) * t.decay_mean;
            let z1 = if (u_un > u) != (e0 > 0.0) {
                z0 + ki * (i_cmd - i_mean) * t.h
            } else {
                z0
            };
            (i_ss + (i0 - i_ss) * t.decay, z1, i_mean)
        };
        let z1 = z1.clamp(-u_max, u_max);
        self.motor.current = i1;
        self.ctrl.current_int = z1;
        let u_end = kp * (i_cmd - i1) + z1 + ff;
        self.voltage = u_end.clamp(-u_max, u_max);
        (i_mean, (u_end.abs() > u_max) != saturated)
    }

    /// The current loop over the sub-step: one exact piece, or, when the
    /// voltage limit engages or releases within the sub-step,
    /// [`SATURATION_PIECES`] exact pieces each in the mode found at its start.
    /// Returns the mean current over the sub-step.
    #[inline(always)]
    fn current_loop(&mut self, i_cmd: f64, k: &EmaStepConsts) -> f64 {
        let (i0, z0) = (self.motor.current, self.ctrl.current_int);
        let (i_mean, switched) = self.current_piece(i_cmd, &k.current);
        if !switched {
            return i_mean;
        }
        self.motor.current = i0;
        self.ctrl.current_int = z0;
        let mut sum = 0.0;
        for _ in 0..SATURATION_PIECES {
            sum += self.current_piece(i_cmd, &k.piece).0;
        }
        sum / f64::from(SATURATION_PIECES)
    }

    /// Advance the plant by `h` with the terminal voltage `u` (V, clamped to
    /// ±U_dc) held, against the rod force `force` (N, compression positive):
    /// open-loop drive, without the controller.
    ///
    /// Electrical part exact (see [`crate::motor`]), then the rotor as in
    /// [`Ema::step_with`].
    pub fn plant_step(&mut self, u: f64, force: f64, h: f64) {
        let k = EmaStepConsts::new(&self.params, h);
        let p = &self.params;
        let u = u.clamp(-p.motor.voltage_limit, p.motor.voltage_limit);
        self.voltage = u;
        let i0 = self.motor.current;
        let i_ss = (u - p.motor.back_emf_constant * self.omega) / p.motor.resistance;
        let i_mean = i_ss + (i0 - i_ss) * k.current.decay_mean;
        self.motor.current = i_ss + (i0 - i_ss) * k.current.decay;
        self.rotor_step(i_mean, force, &k);
    }

    /// The rotor over `k.h` with the mean winding current `i_mean` (A):
    /// semi-implicit Euler with stick–slip friction: a velocity reversal
    /// within the step ends in sticking; a sticking rotor breaks away only
    /// when the net torque exceeds the friction capacity.
    #[inline]
    fn rotor_step(&mut self, i_mean: f64, force: f64, k: &EmaStepConsts) {
        if self.jammed {
            self.omega = 0.0;
            return;
        }
        let h = k.h;
        let p = &self.params;
        let rho = k.rho;
        let t_load = rho * force;
        let t_net =
            p.motor.torque_constant * i_mean - t_load - p.motor.viscous_friction * self.omega;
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
            self.omega = k.h_over_inertia * (t_net - dir * cap);
        } else {
            let dir = self.omega.signum();
            let cap = capacity(dir);
            let w_new = self.omega + k.h_over_inertia * (t_net - dir * cap);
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
    ///
    /// Position P and speed PI are sampled at the start of the sub-step (the
    /// current command i_c is held over it); the current PI, the voltage limit
    /// and the winding are advanced exactly with the rotor speed held
    /// ([`crate::motor`]); the rotor then takes the mean current of the
    /// sub-step (semi-implicit Euler with stick–slip friction). The reported
    /// voltage is the controller's at the end of the sub-step.
    #[inline]
    pub fn step_with(&mut self, x_cmd: f64, force: f64, k: &EmaStepConsts) {
        let i_cmd = self.current_command(x_cmd, k);
        let i_mean = self.current_loop(i_cmd, k);
        self.rotor_step(i_mean, force, k);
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

    /// The data file's sub-step.
    const H: f64 = 1e-4;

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
        for _ in 0..1000 {
            e.plant_step(0.0, 2e4, H);
        }
        assert_eq!(e.position(), 0.0);
        p.screw.backdrive_efficiency = 0.8;
        let mut e = Ema::new(p, 0.0);
        for _ in 0..1000 {
            e.plant_step(0.0, 2e4, H);
        }
        assert!(e.position() < -1e-4, "back-driven: {}", e.position());
    }
    #[test]
    fn voltage_saturation_is_resolved_at_the_coarse_step() {
        // A 5 mm step against a rod on a fixed anchor (k_a = 5e7 N/m): the
        // current command jumps to I_max, the voltage saturates at +U_dc while
        // the current rises (K_p·I_max = 440 V > 270 V), releases, and saturates
        // again in the deceleration. The 100 µs run (piecewise-exact current
        // loop) against the same model at 5 µs, sampled every 1 ms over 0.3 s:
        // current within 1 % of I_max, rod force within 1 % of the stall force.
        let p = a320_ema();
        let run = |h: f64| {
            let mut e = Ema::new(p, 0.0);
            let n = (1e-3 / h).round() as usize;
            let mut out = Vec::new();
            let mut saturated = 0;
            for _ in 0..300 {
                for _ in 0..n {
                    let f = e.rod_force(0.0, 0.0);
                    e.step(0.005, f, h);
                    if e.voltage().abs() >= p.motor.voltage_limit {
                        saturated += 1;
                    }
                }
                out.push((e.current(), e.rod_force(0.0, 0.0)));
            }
            (out, saturated)
        };
        let (coarse, sat_coarse) = run(H);
        let (fine, sat_fine) = run(5e-6);
        assert!(
            sat_coarse > 0 && sat_fine > 0,
            "the voltage limit must engage"
        );
        let (mut di, mut df): (f64, f64) = (0.0, 0.0);
        for ((ic, fc), (i_f, ff)) in coarse.iter().zip(&fine) {
            di = di.max((ic - i_f).abs());
            df = df.max((fc - ff).abs());
        }
        eprintln!(
            "saturation step: max |Δi| {di:.4} A, max |ΔF| {df:.1} N ({sat_coarse} / {sat_fine} saturated sub-steps)"
        );
        assert!(di < 0.01 * p.motor.current_limit, "current {di}");
        assert!(df < 0.01 * p.stall_force(), "force {df}");
    }
}
