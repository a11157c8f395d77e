//! Brushless DC motor of an EMA, treated as the equivalent DC machine.
//!
//! Electrical equation (SI): L·di/dt = u − R·i − K_e·ω_m, torque T_m = K_t·i
//! (physics reference §8.1). The supply limits |u| ≤ U_dc; the drive limits the
//! current through its current command (see [`crate::ema`]).
//!
//! Numerics: the electrical time constant L/R (4 ms for the A320-class
//! numbers, and the closed current loop is ≈ 0.16 ms) is far shorter than a
//! communication step. Over a sub-step `h` the voltage and the speed are held,
//! and the linear current equation is advanced with its exact solution
//! i(h) = i_ss + (i₀ − i_ss)·exp(−R·h/L), i_ss = (u − K_e·ω)/R, which is
//! unconditionally stable.
#![forbid(unsafe_code)]

/// Motor parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorParams {
    /// Torque constant K_t, N·m/A.
    pub torque_constant: f64,
    /// Back-EMF constant K_e, V·s/rad.
    pub back_emf_constant: f64,
    /// Winding resistance R, Ω.
    pub resistance: f64,
    /// Winding inductance L, H.
    pub inductance: f64,
    /// Current limit I_max of the drive, A (sets the stall force).
    pub current_limit: f64,
    /// Supply voltage limit U_dc, V.
    pub voltage_limit: f64,
    /// Rotor inertia J_m, kg·m².
    pub rotor_inertia: f64,
    /// Viscous friction of the rotor b_m, N·m·s/rad.
    pub viscous_friction: f64,
}

impl MotorParams {
    /// Decay factor of the electrical step exp(−R·h/L) over `h` seconds.
    pub fn decay(&self, h: f64) -> f64 {
        (-self.resistance * h / self.inductance).exp()
    }

    /// Steady no-load speed at the voltage `u` (rad/s): from K_t·i = b·ω and
    /// u = R·i + K_e·ω, ω = K_t·u/(K_t·K_e + R·b).
    pub fn no_load_speed(&self, u: f64) -> f64 {
        self.torque_constant * u
            / (self.torque_constant * self.back_emf_constant
                + self.resistance * self.viscous_friction)
    }
}

/// Electrical state of the motor.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Motor {
    /// Winding current i, A.
    pub current: f64,
}
snapshot::impl_snapshot!(Motor { current });

impl Motor {
    /// Advance the current by `h` with the terminal voltage `u` (V) and the
    /// rotor speed `omega` (rad/s) held over the step (exact solution).
    pub fn step(&mut self, p: &MotorParams, u: f64, omega: f64, h: f64) {
        self.step_with_decay(p, u, omega, p.decay(h));
    }

    /// [`Motor::step`] with the decay factor `a` = exp(−R·h/L) of the step
    /// precomputed ([`MotorParams::decay`]); bit-identical to `step`.
    #[inline]
    pub fn step_with_decay(&mut self, p: &MotorParams, u: f64, omega: f64, a: f64) {
        let i_ss = (u - p.back_emf_constant * omega) / p.resistance;
        self.current = i_ss + (self.current - i_ss) * a;
    }

    /// Electromagnetic torque K_t·i, N·m.
    pub fn torque(&self, p: &MotorParams) -> f64 {
        p.torque_constant * self.current
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> MotorParams {
        MotorParams {
            torque_constant: 0.5,
            back_emf_constant: 0.5,
            resistance: 0.5,
            inductance: 2e-3,
            current_limit: 35.0,
            voltage_limit: 270.0,
            rotor_inertia: 2.5e-4,
            viscous_friction: 1e-4,
        }
    }

    #[test]
    fn locked_rotor_current_is_the_exact_exponential_for_any_step() {
        // i(t) = U/R·(1 − e^{−tR/L}); the step size does not matter.
        let p = params();
        for h in [1e-5, 1e-3, 7e-3] {
            let mut m = Motor::default();
            let mut t = 0.0;
            while t < 0.02 {
                m.step(&p, 10.0, 0.0, h);
                t += h;
                let expect = 10.0 / 0.5 * (1.0 - (-t * 0.5 / 2e-3).exp());
                assert!((m.current - expect).abs() < 1e-10, "h={h} t={t}");
            }
        }
    }

    #[test]
    fn no_load_speed_formula() {
        let p = params();
        // 270 V: ω = 0.5·270/(0.25 + 0.5e-4) = 539.89 rad/s.
        assert!((p.no_load_speed(270.0) - 539.892).abs() < 1e-2);
    }
}
