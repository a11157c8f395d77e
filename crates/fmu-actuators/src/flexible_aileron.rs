//! Flexible aileron: two inertias at the two actuator attachment stations
//! joined by a torsion spring and damper, aerodynamic hinge moment, and
//! asymmetric mechanical stops.
//!
//! Signs: station deflections δ₁, δ₂ (rad) positive trailing edge down; moments
//! positive trailing edge down. The horn of arm r turns a rod force F
//! (compression positive) into the moment r·cos δ·F; the attachment moves
//! x_att = r·sin δ (exact lever kinematics, consistent by virtual work).
//!
//! Equations (physics reference §8.1):
//! J₁δ̈₁ = r cos δ₁ F₁ + H₁ − M_t − c_h δ̇₁ + M_stop,1
//! J₂δ̈₂ = r cos δ₂ F₂ + H₂ + M_t − c_h δ̇₂ + M_stop,2
//! with the twisting moment M_t = k_θ(δ₁ − δ₂) + c_θ(δ̇₁ − δ̇₂) (positive when
//! station 1 is further trailing edge down than station 2), the hinge moment
//! H_i = s_i·q̄·S·c·(C_h0 + C_hδ·δ_i)/√(1 − M²) (share s_i of the surface,
//! Prandtl–Glauert compressibility factor, M clamped to 0.95) and the stop
//! moment M_stop: a one-sided spring–damper beyond the up stop (δ < δ_up < 0)
//! or the down stop (δ > δ_down > 0) that only pushes back. Up travel |δ_up| is
//! larger than down travel δ_down.
//!
//! Numerics: semi-implicit Euler at the system sub-step (≤ 100 µs). The
//! fastest mode is the stop contact (≈ 900 rad/s with the rod: ω·h = 0.09,
//! stability needs ω·h < 2), then rod vs surface (≈ 325 rad/s, ω·h = 0.033).
#![forbid(unsafe_code)]

/// Structural parameters of the flexible surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructureParams {
    /// Horn (lever) arm r of each actuator attachment, m.
    pub arm: f64,
    /// Hinge inertia of the surface part at each station J₁, J₂, kg·m².
    pub station_inertia: [f64; 2],
    /// Torsional stiffness k_θ between the stations, N·m/rad.
    pub torsion_stiffness: f64,
    /// Torsional damping c_θ between the stations, N·m·s/rad.
    pub torsion_damping: f64,
    /// Hinge (bearing + air) damping c_h at each station, N·m·s/rad.
    pub hinge_damping: f64,
    /// Up stop δ_up (negative, trailing edge up), rad.
    pub stop_up: f64,
    /// Down stop δ_down (positive), rad.
    pub stop_down: f64,
    /// Stop contact stiffness, N·m/rad.
    pub stop_stiffness: f64,
    /// Stop contact damping, N·m·s/rad.
    pub stop_damping: f64,
}

/// Hinge-moment parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HingeParams {
    /// Surface area S, m².
    pub area: f64,
    /// Surface chord c (reference length), m.
    pub chord: f64,
    /// Hinge-moment coefficient at zero deflection C_h0, –.
    pub ch0: f64,
    /// Hinge-moment derivative C_hδ, 1/rad (negative: restoring).
    pub ch_delta: f64,
    /// Share of the hinge moment taken at each station, – (sum 1).
    pub share: [f64; 2],
}

impl HingeParams {
    /// Aerodynamic hinge moment on station `i` (N·m, TE down positive) at the
    /// dynamic pressure `qbar` (Pa), Mach `mach` and deflection `delta` (rad).
    pub fn moment(&self, i: usize, qbar: f64, mach: f64, delta: f64) -> f64 {
        let m = mach.abs().min(0.95);
        let pg = 1.0 / (1.0 - m * m).sqrt();
        self.share[i] * qbar * self.area * self.chord * (self.ch0 + self.ch_delta * delta) * pg
    }
}

/// The hinge-moment factors of one communication step (q̄ and Mach held):
/// s_i·q̄·S·c per station and the Prandtl–Glauert factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HingeLoad {
    /// s_i·q̄·S·c, N·m.
    pub scale: [f64; 2],
    /// 1/√(1 − M²), M clamped to 0.95.
    pub pg: f64,
}

impl HingeParams {
    /// The factors of [`HingeParams::moment`] at `qbar` (Pa) and `mach`.
    pub fn load(&self, qbar: f64, mach: f64) -> HingeLoad {
        let m = mach.abs().min(0.95);
        let pg = 1.0 / (1.0 - m * m).sqrt();
        HingeLoad {
            scale: [
                self.share[0] * qbar * self.area * self.chord,
                self.share[1] * qbar * self.area * self.chord,
            ],
            pg,
        }
    }

    /// [`HingeParams::moment`] from precomputed factors (bit-identical).
    #[inline]
    pub fn moment_with(&self, i: usize, load: &HingeLoad, delta: f64) -> f64 {
        load.scale[i] * (self.ch0 + self.ch_delta * delta) * load.pg
    }
}

impl StructureParams {
    /// Stop moment (N·m) at the deflection `d` and rate `r`.
    pub fn stop_moment(&self, d: f64, r: f64) -> f64 {
        if d > self.stop_down {
            (-(self.stop_stiffness * (d - self.stop_down)) - self.stop_damping * r).min(0.0)
        } else if d < self.stop_up {
            (self.stop_stiffness * (self.stop_up - d) - self.stop_damping * r).max(0.0)
        } else {
            0.0
        }
    }
}

/// Step factors of the surface for a sub-step h.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceStep {
    /// Sub-step h, s.
    pub h: f64,
    /// h/J_i per station, s/(kg·m²).
    pub h_over_inertia: [f64; 2],
}

impl SurfaceStep {
    /// The factors of `p` for the sub-step `h`.
    pub fn new(p: &StructureParams, h: f64) -> Self {
        Self {
            h,
            h_over_inertia: [h / p.station_inertia[0], h / p.station_inertia[1]],
        }
    }
}

/// State of the flexible surface.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FlexibleAileron {
    /// Deflections δ₁, δ₂ at the two stations, rad.
    pub delta: [f64; 2],
    /// Rates δ̇₁, δ̇₂, rad/s.
    pub rate: [f64; 2],
}
snapshot::impl_snapshot!(FlexibleAileron { delta, rate });

impl FlexibleAileron {
    /// Attachment displacement and speed at station `i` for the arm `arm` (m, m/s).
    pub fn attachment(&self, i: usize, arm: f64) -> (f64, f64) {
        let d = self.delta[i];
        (arm * d.sin(), arm * d.cos() * self.rate[i])
    }

    /// Twisting moment M_t, N·m.
    pub fn twist_moment(&self, p: &StructureParams) -> f64 {
        p.torsion_stiffness * (self.delta[0] - self.delta[1])
            + p.torsion_damping * (self.rate[0] - self.rate[1])
    }

    /// Net moment on station `i` except inertia (N·m), for the rod forces `force`.
    pub fn moment(
        &self,
        i: usize,
        p: &StructureParams,
        hinge: &HingeParams,
        force: f64,
        qbar: f64,
        mach: f64,
    ) -> f64 {
        let d = self.delta[i];
        let r = self.rate[i];
        let mt = self.twist_moment(p);
        let mt = if i == 0 { -mt } else { mt };
        p.arm * d.cos() * force + hinge.moment(i, qbar, mach, d) + mt - p.hinge_damping * r
            + p.stop_moment(d, r)
    }

    /// [`FlexibleAileron::step`] with the hinge factors `load`, the cosines
    /// of the station deflections `cos_delta` and the step factors `k`
    /// precomputed.
    #[inline]
    pub fn step_with(
        &mut self,
        p: &StructureParams,
        hinge: &HingeParams,
        load: &HingeLoad,
        force: [f64; 2],
        cos_delta: [f64; 2],
        k: &SurfaceStep,
    ) {
        let mt = self.twist_moment(p);
        let m = |i: usize, mt: f64| {
            let d = self.delta[i];
            let r = self.rate[i];
            p.arm * cos_delta[i] * force[i] + hinge.moment_with(i, load, d) + mt
                - p.hinge_damping * r
                + p.stop_moment(d, r)
        };
        let m0 = m(0, -mt);
        let m1 = m(1, mt);
        self.rate[0] += k.h_over_inertia[0] * m0;
        self.rate[1] += k.h_over_inertia[1] * m1;
        self.delta[0] += k.h * self.rate[0];
        self.delta[1] += k.h * self.rate[1];
    }

    /// Advance by `h` (semi-implicit Euler) under the rod forces `force` (N).
    pub fn step(
        &mut self,
        p: &StructureParams,
        hinge: &HingeParams,
        force: [f64; 2],
        qbar: f64,
        mach: f64,
        h: f64,
    ) {
        let m0 = self.moment(0, p, hinge, force[0], qbar, mach);
        let m1 = self.moment(1, p, hinge, force[1], qbar, mach);
        self.rate[0] += h * m0 / p.station_inertia[0];
        self.rate[1] += h * m1 / p.station_inertia[1];
        self.delta[0] += h * self.rate[0];
        self.delta[1] += h * self.rate[1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn structure() -> (StructureParams, HingeParams) {
        (
            StructureParams {
                arm: 0.0525,
                station_inertia: [1.4, 1.4],
                torsion_stiffness: 2000.0,
                torsion_damping: 20.0,
                hinge_damping: 5.0,
                stop_up: -26f64.to_radians(),
                stop_down: 16f64.to_radians(),
                stop_stiffness: 1e6,
                stop_damping: 1000.0,
            },
            HingeParams {
                area: 1.93,
                chord: 0.58,
                ch0: 0.0,
                ch_delta: -0.5,
                share: [0.5, 0.5],
            },
        )
    }

    #[test]
    fn static_twist_under_opposite_moments() {
        // Opposite horn forces ±F at q̄ = 0: M_t → r·F, δ₁ − δ₂ = r·F/k_θ.
        let (p, hg) = structure();
        let mut s = FlexibleAileron::default();
        let f = 2000.0;
        for _ in 0..100_000 {
            s.step(&p, &hg, [f, -f], 0.0, 0.0, 1e-4);
        }
        let expect = p.arm * f / p.torsion_stiffness;
        assert!((s.twist_moment(&p) - p.arm * f).abs() < 1e-3 * p.arm * f);
        assert!((s.delta[0] - s.delta[1] - expect).abs() < 1e-3 * expect);
    }

    #[test]
    fn hinge_moment_restores_and_stops_are_asymmetric() {
        let (p, hg) = structure();
        // q̄ = 5 kPa, δ = 0.1 rad: H₁ = 0.5·5000·1.93·0.58·(−0.5·0.1) = −139.9 N·m.
        assert!((hg.moment(0, 5000.0, 0.0, 0.1) + 139.925).abs() < 1e-3);
        assert!(p.stop_up.abs() > p.stop_down);
        // A 3 kN·m push at each station ends on the stop within 0.2°.
        for (sign, stop) in [(1.0, p.stop_down), (-1.0, p.stop_up)] {
            let mut s = FlexibleAileron::default();
            let f = sign * 3000.0 / p.arm;
            for _ in 0..50_000 {
                s.step(&p, &hg, [f, f], 0.0, 0.0, 1e-4);
            }
            for d in s.delta {
                assert!((d - stop).abs() < 0.2f64.to_radians(), "{d} vs {stop}");
            }
        }
    }
}
