//! Brushless DC motor of an EMA, treated as the equivalent DC machine, and the
//! exact sub-step transition of its closed current loop.
//!
//! Electrical equation (SI): L·di/dt = u − R·i − K_e·ω_m, torque T_m = K_t·i
//! (physics reference §8.1). The supply limits |u| ≤ U_dc; the drive limits the
//! current through its current command (see [`crate::ema`]).
//!
//! Numerics: the electrical time constant L/R (4 ms for the A320-class
//! numbers) and above all the closed current loop (1/ω_c ≈ 0.16 ms) are far
//! shorter than a communication step, and an explicit current loop would tie
//! the sub-step to ω_c·h ≪ 1. Both are linear, so they are advanced with their
//! exact solution over a sub-step h, which is unconditionally stable:
//! * open loop (terminal voltage u and speed ω held, also the voltage-saturated
//!   current loop): i(h) = i_ss + (i₀ − i_ss)·exp(−R·h/L), i_ss = (u − K_e·ω)/R;
//! * closed current loop (PI with back-EMF feed-forward,
//!   u = K_p·(i_c − i) + z + K_e·ω, ż = K_i·(i_c − i), current command i_c held):
//!   the feed-forward cancels the back-EMF exactly, and the deviations
//!   ε = i − i_c, ζ = z − R·i_c obey the homogeneous linear system
//!   d/dt (ε, ζ) = A·(ε, ζ), A = [[−(K_p + R)/L, 1/L], [−K_i, 0]], so
//!   (ε, ζ)(h) = Φ·(ε, ζ)(0) with Φ = exp(A·h) ([`CurrentLoopStep`]). Its
//!   eigenvalues are −ω_c and −R/L for the file's gains (K_p = L·ω_c,
//!   K_i = R·ω_c cancel the winding pole).
//!
//! The mean current over the sub-step, (1/h)∫i dt (exact as well, matrix
//! Ψ = (1/h)∫₀ʰ exp(A·s) ds), drives the rotor, so the torque impulse of the
//! sub-step is the exact one for the held speed.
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

/// Exact transition of the closed current loop and the winding over one
/// sub-step `h` (current command and rotor speed held), and of the open-loop
/// winding (terminal voltage held) for the voltage-saturated case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentLoopStep {
    /// Sub-step h, s.
    pub h: f64,
    /// Φ = exp(A·h) of the deviations (ε, ζ) = (i − i_c, z − R·i_c).
    pub phi: [[f64; 2]; 2],
    /// Ψ = (1/h)∫₀ʰ exp(A·s) ds: mean of (ε, ζ) over the sub-step.
    pub psi: [[f64; 2]; 2],
    /// Open-loop decay exp(−R·h/L).
    pub decay: f64,
    /// Mean of the open-loop decay over the sub-step, (1 − exp(−R·h/L))·L/(R·h).
    pub decay_mean: f64,
}

impl CurrentLoopStep {
    /// The transition for the motor `p`, the current-loop gains `kp` (V/A)
    /// and `ki` (V/(A·s)) and the sub-step `h` (s).
    pub fn new(p: &MotorParams, kp: f64, ki: f64, h: f64) -> Self {
        let (r, l) = (p.resistance, p.inductance);
        let a = [[-(kp + r) / l, 1.0 / l], [-ki, 0.0]];
        let (phi, int) = expm_with_integral(a, h);
        let x = r * h / l;
        let decay = (-x).exp();
        // (1 − e^{−x})/x, by its series where the subtraction would cancel.
        let decay_mean = if x < 1e-4 {
            1.0 - x / 2.0 + x * x / 6.0
        } else {
            -(-x).exp_m1() / x
        };
        Self {
            h,
            phi,
            psi: [
                [int[0][0] / h, int[0][1] / h],
                [int[1][0] / h, int[1][1] / h],
            ],
            decay,
            decay_mean,
        }
    }
}

fn mat_mul(a: &[[f64; 2]; 2], b: &[[f64; 2]; 2]) -> [[f64; 2]; 2] {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

/// exp(A·h) and ∫₀ʰ exp(A·s) ds of a 2×2 matrix: Taylor series on h/2^k
/// (‖A‖∞·h/2^k ≤ 1/4, 20 terms: truncation below 1e-30), then k doublings
/// Φ(2τ) = Φ(τ)², I(2τ) = I(τ) + Φ(τ)·I(τ). Valid for any A (also singular or
/// with complex eigenvalues, i.e. any PI gains).
pub fn expm_with_integral(a: [[f64; 2]; 2], h: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
    let norm = (a[0][0].abs() + a[0][1].abs()).max(a[1][0].abs() + a[1][1].abs()) * h;
    let mut k = 0;
    let mut tau = h;
    let mut n = norm;
    while n > 0.25 && k < 200 {
        n *= 0.5;
        tau *= 0.5;
        k += 1;
    }
    let at = [
        [a[0][0] * tau, a[0][1] * tau],
        [a[1][0] * tau, a[1][1] * tau],
    ];
    let eye = [[1.0, 0.0], [0.0, 1.0]];
    // Φ = Σ (Aτ)^j/j!, I = τ·Σ (Aτ)^j/(j+1)!.
    let mut phi = eye;
    let mut int = eye;
    let mut term = eye;
    for j in 1..=20 {
        term = mat_mul(&term, &at);
        let f = 1.0 / j as f64;
        term = [
            [term[0][0] * f, term[0][1] * f],
            [term[1][0] * f, term[1][1] * f],
        ];
        let g = 1.0 / (j + 1) as f64;
        for r in 0..2 {
            for c in 0..2 {
                phi[r][c] += term[r][c];
                int[r][c] += term[r][c] * g;
            }
        }
    }
    let mut int = [
        [int[0][0] * tau, int[0][1] * tau],
        [int[1][0] * tau, int[1][1] * tau],
    ];
    for _ in 0..k {
        let pi = mat_mul(&phi, &int);
        for r in 0..2 {
            for c in 0..2 {
                int[r][c] += pi[r][c];
            }
        }
        phi = mat_mul(&phi, &phi);
    }
    (phi, int)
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
    #[test]
    fn closed_current_loop_step_response_is_first_order_for_any_step() {
        // File gains K_p = L·ω_c, K_i = R·ω_c: from i = z = 0 a held command
        // i_c gives i(t) = i_c·(1 − e^{−ω_c t}) and z(t) = R·i(t) exactly, and
        // the sub-step mean (1/h)∫i = i_c·(1 − (1 − e^{−ω_c h})/(ω_c h)).
        let p = params();
        let wc = 2.0 * std::f64::consts::PI * 1000.0;
        let (kp, ki) = (p.inductance * wc, p.resistance * wc);
        let ic = 20.0;
        for h in [5e-6, 1e-4, 1e-3] {
            let t = CurrentLoopStep::new(&p, kp, ki, h);
            let (mut e, mut z) = (-ic, -p.resistance * ic);
            let mut time = 0.0;
            for _ in 0..20 {
                let mean = ic + t.psi[0][0] * e + t.psi[0][1] * z;
                let expect_mean =
                    ic * (1.0 - (-wc * time).exp() * (1.0 - (-wc * h).exp()) / (wc * h));
                assert!((mean - expect_mean).abs() < 1e-9 * ic, "h={h}: mean {mean}");
                (e, z) = (
                    t.phi[0][0] * e + t.phi[0][1] * z,
                    t.phi[1][0] * e + t.phi[1][1] * z,
                );
                time += h;
                let i = ic * (1.0 - (-wc * time).exp());
                assert!((ic + e - i).abs() < 1e-9 * ic, "h={h} t={time}");
                assert!((p.resistance * ic + z - p.resistance * i).abs() < 1e-9 * ic);
            }
        }
    }

    #[test]
    fn matrix_exponential_matches_a_fine_rk4_for_an_oscillatory_loop() {
        // Gains with complex eigenvalues (K_i large): Φ and ∫Φ against RK4
        // with 20 000 steps over h.
        let p = params();
        let (kp, ki) = (2.0, 4e4);
        let h = 2e-3;
        let t = CurrentLoopStep::new(&p, kp, ki, h);
        let a = [
            [-(kp + p.resistance) / p.inductance, 1.0 / p.inductance],
            [-ki, 0.0],
        ];
        for col in 0..2 {
            // State (ε, ζ, ∫ε, ∫ζ) from the unit vector `col`.
            let mut y = [0.0; 4];
            y[col] = 1.0;
            let f = |y: &[f64; 4]| {
                [
                    a[0][0] * y[0] + a[0][1] * y[1],
                    a[1][0] * y[0] + a[1][1] * y[1],
                    y[0],
                    y[1],
                ]
            };
            let n = 20_000;
            let dt = h / n as f64;
            for _ in 0..n {
                let k1 = f(&y);
                let k2 = f(&std::array::from_fn(|i| y[i] + 0.5 * dt * k1[i]));
                let k3 = f(&std::array::from_fn(|i| y[i] + 0.5 * dt * k2[i]));
                let k4 = f(&std::array::from_fn(|i| y[i] + dt * k3[i]));
                for i in 0..4 {
                    y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            for row in 0..2 {
                let scale = if row == col {
                    1.0
                } else {
                    a[row][col].abs() * h
                };
                assert!(
                    (t.phi[row][col] - y[row]).abs() < 1e-9 * scale,
                    "phi {row}{col}"
                );
                assert!(
                    (t.psi[row][col] - y[2 + row] / h).abs() < 1e-9 * scale,
                    "psi {row}{col}"
                );
            }
        }
    }
}
