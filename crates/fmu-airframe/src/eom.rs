//! Rigid-body equations of motion over a rotating Earth (physics.md §3.5 option A).
//!
//! # State (choice)
//!
//! | symbol | meaning |
//! |---|---|
//! | `p_e` | CG position, ECEF (m) |
//! | `v_b` | CG velocity **relative to the Earth** (ECEF), body axes (m/s) |
//! | `q_eb` | attitude quaternion body → ECEF (`q_eb.to_dcm() = C_eb`) |
//! | `ω_bi` | body angular velocity relative to inertial space, body axes (rad/s) |
//!
//! Earth-relative velocity is the natural input to air data, the runway frame and
//! the gear, and it is what the NESC cases initialise; inertial rates are what the
//! moment equation and the IMU use.
//!
//! # Equations (Stevens, Lewis & Johnson ch. 1.7; physics.md §3.5)
//!
//! - `ṗ_e = C_eb v_b`
//! - `v̇_b = F_b/m + C_be g_e(p_e) − (ω_bi + C_be ω_ie) × v_b`, with `g_e` the
//!   gravitation of the [`EarthModel`] plus the centrifugal term −ω×(ω×p)
//!   ([`EarthModel::gravity_ecef`]); the `2ω×v` Coriolis term is the `C_be ω_ie × v_b`
//!   part added to the transport term `ω_be × v_b`.
//! - `q̇_eb = ½ q_eb ⊗ [0, ω_be]`, `ω_be = ω_bi − C_be ω_ie`
//! - `J ω̇_bi = M − ω_bi × (J ω_bi + h)` (general inertia tensor incl. Ixz;
//!   `h` = angular momentum of spinning rotors, body axes).
//!
//! The same equations serve every [`EarthModel`]: the round models change the
//! reference surface and drop J2, the non-rotating ones set ω_ie = 0, and `Flat`
//! uses constant-magnitude gravity along the local vertical with no rotation.
//!
//! # Integrator
//!
//! Classical fixed-step Runge–Kutta 4 ([`Eom::rk4_step`]) with the quaternion
//! renormalised after each step. Fixed steps make the FMU deterministic and
//! bit-reproducible across save/restore (no step-size history), RK4's fourth-order
//! error is far below the NESC tool spread at 10 ms steps (see the convergence test
//! `rk4_converges_at_fourth_order`), and an aircraft's fastest rigid-body mode
//! (roll subsidence, τ ≈ 0.3 s) is ≥ 30 steps. Stiff gear dynamics belong to the
//! gear FMU. Loads are re-evaluated at all four stages; nothing allocates.

use environment::wgs84::{self, EarthModel, Geodetic};
use environment::{Mat3, Quat, Vec3};

use crate::mass::MassProps;

/// Rigid-body state (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyState {
    /// CG position, ECEF (m).
    pub pos_ecef: Vec3,
    /// CG velocity relative to the Earth, body axes (m/s).
    pub vel_body: Vec3,
    /// Attitude body → ECEF.
    pub q_eb: Quat,
    /// Angular velocity relative to inertial space, body axes (rad/s).
    pub omega_bi: Vec3,
}

impl Default for RigidBodyState {
    fn default() -> Self {
        Self {
            pos_ecef: Vec3::new(wgs84::A, 0.0, 0.0),
            vel_body: Vec3::ZERO,
            q_eb: Quat::IDENTITY,
            omega_bi: Vec3::ZERO,
        }
    }
}

impl snapshot::Snapshot for RigidBodyState {
    fn save(&self, out: &mut Vec<u8>) {
        for v in [self.pos_ecef, self.vel_body, self.omega_bi] {
            v.to_array().save(out);
        }
        self.q_eb.to_array().save(out);
    }
    fn load(&mut self, input: &mut snapshot::Reader<'_>) -> Result<(), snapshot::SnapshotError> {
        let mut a = [0.0; 3];
        a.load(input)?;
        self.pos_ecef = Vec3::from_array(a);
        a.load(input)?;
        self.vel_body = Vec3::from_array(a);
        a.load(input)?;
        self.omega_bi = Vec3::from_array(a);
        let mut q = [0.0; 4];
        q.load(input)?;
        self.q_eb = Quat::from_array(q);
        Ok(())
    }
}

/// Time derivative of a [`RigidBodyState`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivative {
    /// ṗ_e (m/s).
    pub pos: Vec3,
    /// v̇_b (m/s²).
    pub vel: Vec3,
    /// q̇_eb (1/s).
    pub q: Quat,
    /// ω̇_bi (rad/s²).
    pub omega: Vec3,
}

/// External loads at the CG, body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Force (N), excluding gravity.
    pub force: Vec3,
    /// Moment about the CG (N·m).
    pub moment: Vec3,
    /// Rotor angular momentum (kg·m²/s), body axes (gyroscopic term).
    pub rotor_momentum: Vec3,
}

/// The equations of motion for one Earth model.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Eom {
    /// Earth model (reference surface, gravitation, rotation).
    pub earth: EarthModel,
}

impl Eom {
    /// Equations of motion over `earth`.
    pub fn new(earth: EarthModel) -> Self {
        Self { earth }
    }

    /// Earth rotation vector, ECEF (rad/s).
    pub fn omega_ie(&self) -> Vec3 {
        wgs84::earth_rate_ecef(self.earth.rotation_rate())
    }

    /// Body angular velocity relative to the Earth, body axes (rad/s).
    pub fn omega_be(&self, s: &RigidBodyState) -> Vec3 {
        s.omega_bi - s.q_eb.rotate_inv(self.omega_ie())
    }

    /// State derivative for the given loads and mass properties.
    pub fn derivative(&self, s: &RigidBodyState, loads: &Loads, m: &MassProps) -> Derivative {
        let w_ie_b = s.q_eb.rotate_inv(self.omega_ie());
        let g_b = s.q_eb.rotate_inv(self.earth.gravity_ecef(s.pos_ecef));
        let pos = s.q_eb.rotate(s.vel_body);
        let vel = loads.force / m.mass + g_b - (s.omega_bi + w_ie_b).cross(s.vel_body);
        let w_be = s.omega_bi - w_ie_b;
        let q = s.q_eb.mul_quat(Quat::pure(w_be)).scale(0.5);
        let h = m.inertia.mul_vec(s.omega_bi) + loads.rotor_momentum;
        let omega = m.inertia_inv.mul_vec(loads.moment - s.omega_bi.cross(h));
        Derivative { pos, vel, q, omega }
    }

    fn add(s: &RigidBodyState, d: &Derivative, h: f64) -> RigidBodyState {
        RigidBodyState {
            pos_ecef: s.pos_ecef + d.pos * h,
            vel_body: s.vel_body + d.vel * h,
            q_eb: s.q_eb.add(d.q.scale(h)),
            omega_bi: s.omega_bi + d.omega * h,
        }
    }

    /// One classical RK4 step of length `dt`. `loads(state)` is evaluated at the four
    /// stages; the mass properties are held over the step. The quaternion is
    /// renormalised at the end.
    pub fn rk4_step<F>(&self, s: &mut RigidBodyState, dt: f64, m: &MassProps, mut loads: F)
    where
        F: FnMut(&RigidBodyState) -> Loads,
    {
        let k1 = self.derivative(s, &loads(s), m);
        let s2 = Self::add(s, &k1, 0.5 * dt);
        let k2 = self.derivative(&s2, &loads(&s2), m);
        let s3 = Self::add(s, &k2, 0.5 * dt);
        let k3 = self.derivative(&s3, &loads(&s3), m);
        let s4 = Self::add(s, &k3, dt);
        let k4 = self.derivative(&s4, &loads(&s4), m);
        let w = dt / 6.0;
        s.pos_ecef += (k1.pos + k2.pos * 2.0 + k3.pos * 2.0 + k4.pos) * w;
        s.vel_body += (k1.vel + k2.vel * 2.0 + k3.vel * 2.0 + k4.vel) * w;
        s.omega_bi += (k1.omega + k2.omega * 2.0 + k3.omega * 2.0 + k4.omega) * w;
        let dq = k1.q.add(k2.q.scale(2.0)).add(k3.q.scale(2.0)).add(k4.q);
        s.q_eb = s.q_eb.add(dq.scale(w)).normalized_keep_sign();
    }

    /// Geodetic position of the CG.
    pub fn geodetic(&self, s: &RigidBodyState) -> Geodetic {
        self.earth.ellipsoid().ecef_to_geodetic(s.pos_ecef)
    }

    /// `C_ne` (ECEF → NED) at the CG.
    pub fn c_ne(&self, s: &RigidBodyState) -> Mat3 {
        let g = self.geodetic(s);
        wgs84::dcm_ecef_to_ned(g.lat, g.lon)
    }

    /// `C_bn` (NED → body).
    pub fn c_bn(&self, s: &RigidBodyState) -> Mat3 {
        let c_eb = s.q_eb.to_dcm();
        self.c_ne(s).mul_mat(&c_eb).transpose()
    }

    /// Earth-relative velocity in NED (m/s).
    pub fn vel_ned(&self, s: &RigidBodyState) -> Vec3 {
        self.c_ne(s).mul_vec(s.q_eb.rotate(s.vel_body))
    }

    /// Euler angles (φ, θ, ψ) of the body relative to local NED (rad).
    pub fn euler(&self, s: &RigidBodyState) -> (f64, f64, f64) {
        self.c_bn(s).to_euler_321()
    }

    /// Inertial velocity in ECEF components (m/s): v_e + ω_ie × p_e.
    pub fn vel_inertial_ecef(&self, s: &RigidBodyState) -> Vec3 {
        s.q_eb.rotate(s.vel_body) + self.omega_ie().cross(s.pos_ecef)
    }

    /// State from a geodetic position, Earth-relative NED velocity, Euler angles
    /// relative to NED and body rates relative to inertial space.
    pub fn state_from(
        &self,
        pos: Geodetic,
        vel_ned: Vec3,
        euler: (f64, f64, f64),
        omega_bi: Vec3,
    ) -> RigidBodyState {
        let pos_ecef = self.earth.ellipsoid().geodetic_to_ecef(pos);
        let c_en = wgs84::dcm_ned_to_ecef(pos.lat, pos.lon);
        let c_bn = Mat3::from_euler_321(euler.0, euler.1, euler.2);
        let c_eb = c_en.mul_mat(&c_bn.transpose());
        RigidBodyState {
            pos_ecef,
            vel_body: c_bn.mul_vec(vel_ned),
            q_eb: Quat::from_dcm(&c_eb),
            omega_bi,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mass::inertia_tensor;

    fn props(m: f64, j: Mat3) -> MassProps {
        MassProps {
            mass: m,
            cg: Vec3::ZERO,
            inertia: j,
            inertia_inv: j.inverse().unwrap(),
        }
    }

    fn tumble(dt: f64, t_end: f64) -> RigidBodyState {
        let eom = Eom::new(EarthModel::RoundNonRotating);
        let p = props(2.0, inertia_tensor(1.0, 2.0, 3.5, 0.3));
        let mut s = eom.state_from(
            Geodetic::new(0.2, 0.3, 1000.0),
            Vec3::new(50.0, -20.0, 5.0),
            (0.1, 0.2, 0.3),
            Vec3::new(0.5, 1.0, 1.5),
        );
        let n = (t_end / dt).round() as usize;
        for _ in 0..n {
            eom.rk4_step(&mut s, dt, &p, |_| Loads::default());
        }
        s
    }

    #[test]
    fn torque_free_body_conserves_energy_momentum_and_unit_quaternion() {
        let eom = Eom::new(EarthModel::RoundNonRotating);
        let j = inertia_tensor(1.0, 2.0, 3.5, 0.3);
        let p = props(2.0, j);
        let mut s = eom.state_from(
            Geodetic::new(0.0, 0.0, 1000.0),
            Vec3::ZERO,
            (0.0, 0.0, 0.0),
            Vec3::new(0.5, 1.0, 1.5),
        );
        let energy = |s: &RigidBodyState| 0.5 * s.omega_bi.dot(j.mul_vec(s.omega_bi));
        // Angular momentum in inertial (= ECEF, non-rotating) axes.
        let h_i = |s: &RigidBodyState| s.q_eb.rotate(j.mul_vec(s.omega_bi));
        let (e0, h0) = (energy(&s), h_i(&s));
        let mut worst_q: f64 = 0.0;
        for _ in 0..20_000 {
            eom.rk4_step(&mut s, 0.005, &p, |_| Loads::default());
            worst_q = worst_q.max((s.q_eb.norm() - 1.0).abs());
        }
        assert!(((energy(&s) - e0) / e0).abs() < 1e-9, "energy drift");
        assert!((h_i(&s) - h0).norm() / h0.norm() < 1e-8, "momentum drift");
        assert!(worst_q < 1e-14, "quaternion norm {worst_q}");
    }

    #[test]
    fn rk4_converges_at_fourth_order() {
        let reference = tumble(0.000_625, 10.0);
        let err = |dt: f64| {
            let s = tumble(dt, 10.0);
            (s.omega_bi - reference.omega_bi).norm()
                + (s.pos_ecef - reference.pos_ecef).norm() * 1e-3
        };
        let (e1, e2) = (err(0.02), err(0.01));
        let order = (e1 / e2).log2();
        assert!(
            order > 3.5 && order < 4.6,
            "observed order {order} ({e1:e} → {e2:e})"
        );
    }
}
