//! Gearbox and ball screw of an EMA: kinematics, reflected load and the
//! efficiency model with back-driving.
//!
//! Kinematics: nut speed v = ρ·ω_m with ρ = l/(2π·N) (lead l in m/rev, gear
//! ratio N motor/screw). A rod force F (positive when the rod is compressed,
//! i.e. it pushes back on an extending nut) gives the ideal load torque at the
//! motor T_L = ρ·F, opposing positive ω_m.
//!
//! Efficiency (physics reference §8.1): when the motor drives the load (the
//! load opposes the motion) the motor must supply T_L/η_d; when the load
//! back-drives the motor it delivers only η_b·T_L. Both are realised as a
//! load-proportional Coulomb friction torque T_f ≤ μ·|T_L| + T_c opposing the
//! motion, with μ_d = 1/η_d − 1 (driving) and μ_b = 1 − η_b (back-driving). At
//! rest the friction sticks (holds) while |T_m − T_L| ≤ μ·|T_L| + T_c, which
//! reproduces the holding ability of the screw and, for η_b ≤ 0, an
//! irreversible (self-locking) screw.
#![forbid(unsafe_code)]

use std::f64::consts::PI;

/// Gear and ball-screw parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallScrewParams {
    /// Screw lead l, m per revolution.
    pub lead: f64,
    /// Gear ratio N (motor revolutions per screw revolution), –.
    pub gear_ratio: f64,
    /// Gear inertia referred to the motor shaft J_g, kg·m².
    pub gear_inertia: f64,
    /// Forward (driving) efficiency η_d of gear and screw, –.
    pub efficiency: f64,
    /// Back-driving efficiency η_b, – (≤ 0: irreversible).
    pub backdrive_efficiency: f64,
    /// Load-independent Coulomb friction torque at the motor T_c, N·m.
    pub coulomb_torque: f64,
}

impl BallScrewParams {
    /// Transmission ratio ρ = l/(2π·N), metres of nut travel per radian of motor.
    pub fn ratio(&self) -> f64 {
        self.lead / (2.0 * PI * self.gear_ratio)
    }

    /// Largest friction torque (N·m) for a motion in the direction `dir`
    /// (sign) under the ideal load torque `t_load` (N·m, opposing +ω).
    pub fn friction_capacity(&self, t_load: f64, dir: f64) -> f64 {
        let mu = if dir * t_load > 0.0 {
            1.0 / self.efficiency - 1.0
        } else {
            1.0 - self.backdrive_efficiency
        };
        mu * t_load.abs() + self.coulomb_torque
    }

    /// Largest rod force (N) the drive can push against with the motor
    /// torque `t_motor` (N·m) while moving: η_d·T_m/ρ, minus the Coulomb part.
    pub fn driving_force(&self, t_motor: f64) -> f64 {
        self.efficiency * (t_motor - self.coulomb_torque) / self.ratio()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn screw() -> BallScrewParams {
        BallScrewParams {
            lead: 0.005,
            gear_ratio: 3.0,
            gear_inertia: 5e-5,
            efficiency: 0.85,
            backdrive_efficiency: 0.8,
            coulomb_torque: 0.0,
        }
    }

    #[test]
    fn ratio_and_efficiencies() {
        let s = screw();
        // ρ = 0.005/(6π) = 2.6526e-4 m/rad.
        assert!((s.ratio() - 2.652_582e-4).abs() < 1e-9);
        // Driving: motor supplies T_L/η_d = T_L + (1/η_d − 1)·T_L.
        let tl = 10.0;
        assert!((tl + s.friction_capacity(tl, 1.0) - tl / 0.85).abs() < 1e-12);
        // Back-driving: load delivers T_L − (1 − η_b)·T_L = η_b·T_L.
        assert!((tl - s.friction_capacity(tl, -1.0) - 0.8 * tl).abs() < 1e-12);
        // Stall force of 17.5 N·m: 0.85·17.5/ρ = 56.08 kN.
        assert!((s.driving_force(17.5) - 56_077.0).abs() < 5.0);
    }
}
