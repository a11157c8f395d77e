//! Shock strut (oleo-pneumatic or linear spring-damper) with end stops, and the unsprung-mass
//! (axle + wheels + brakes) vertical dynamics in series with the tyre.
//!
//! Stroke `s` is measured along the strut axis (body z, positive = compressed, 0 = fully extended,
//! `stroke` = fully compressed). The strut force `F_s` is positive in compression: it pushes the wheel
//! down and the airframe up.
//!
//! Models (physics.md §5.1):
//! - [`StrutModel::Linear`]: `F = k·s + c·ṡ` with separate compression and rebound damping
//!   (JSBSim FGLGear form, force clipped to ≥ 0 inside the stroke);
//! - [`StrutModel::Oleo`]: polytropic air spring `F_air = F_ext·(L/(L − s))^n` (L = V_a0/A_a, the
//!   equivalent air-column length; gauge pressure, the atmospheric term is folded into `F_ext`) plus
//!   orifice damping `F_h = K·ṡ|ṡ|` (K = ρ A_h³/(2 C_d² A_o²), separate rebound coefficient) plus a
//!   small linear term (laminar flow and seal drag).
//!
//! End stops at `s < 0` and `s > stroke`: stiff penalty spring and damper (physics.md §5.1: 1e8 N/m).

#![forbid(unsafe_code)]

use snapshot::impl_snapshot;

/// Strut force law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StrutModel {
    /// Linear spring with compression/rebound damping (JSBSim form).
    Linear {
        /// Spring rate (N/m).
        spring: f64,
        /// Damping in compression, ṡ > 0 (N·s/m).
        damping_compression: f64,
        /// Damping in rebound, ṡ < 0 (N·s/m).
        damping_rebound: f64,
    },
    /// Oleo-pneumatic: polytropic air spring and orifice damping.
    Oleo {
        /// Air-spring force at full extension (N).
        f_extended: f64,
        /// Equivalent air-column length L = V_a0 / A_a (m); must exceed the stroke.
        air_length: f64,
        /// Polytropic index n (1.0 isothermal … 1.35 fast compression).
        polytropic: f64,
        /// Orifice coefficient in compression (N·s²/m²).
        orifice_compression: f64,
        /// Orifice coefficient in rebound (N·s²/m²), normally larger.
        orifice_rebound: f64,
        /// Linear damping added to the orifice term (N·s/m).
        linear_damping: f64,
    },
}

impl StrutModel {
    /// Design an oleo air spring from a static load and static stroke: with the extended-to-static
    /// pressure ratio `r` (physics.md §5.1 design guidance 1 : 4 : 12 ⇒ r = 4),
    /// `F_ext = F_static / r` and `L = s_static / (1 − r^(−1/n))`.
    pub fn oleo_from_static(
        static_load: f64,
        static_stroke: f64,
        ratio: f64,
        polytropic: f64,
        orifice_compression: f64,
        orifice_rebound: f64,
        linear_damping: f64,
    ) -> Self {
        StrutModel::Oleo {
            f_extended: static_load / ratio,
            air_length: static_stroke / (1.0 - ratio.powf(-1.0 / polytropic)),
            polytropic,
            orifice_compression,
            orifice_rebound,
            linear_damping,
        }
    }
}

/// Strut parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutParams {
    /// Force law.
    pub model: StrutModel,
    /// Maximum stroke (m).
    pub stroke: f64,
    /// End-stop spring rate (N/m).
    pub stop_stiffness: f64,
    /// End-stop damping (N·s/m).
    pub stop_damping: f64,
    /// Unsprung mass per leg: axle, wheels, tyres, brakes (kg).
    pub unsprung_mass: f64,
}

/// Strut force with its partial derivatives (for the linearly implicit integrator).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StrutForce {
    /// Force, positive in compression (N).
    pub force: f64,
    /// ∂F/∂s (N/m).
    pub dfds: f64,
    /// ∂F/∂ṡ (N·s/m).
    pub dfdv: f64,
}

impl StrutParams {
    /// Strut force at stroke `s` and stroke rate `v`.
    pub fn force(&self, s: f64, v: f64) -> StrutForce {
        let mut out = StrutForce::default();
        let si = s.clamp(0.0, self.stroke);
        match self.model {
            StrutModel::Linear {
                spring,
                damping_compression,
                damping_rebound,
            } => {
                let c = if v > 0.0 {
                    damping_compression
                } else {
                    damping_rebound
                };
                let f = spring * si + c * v;
                if f > 0.0 && s > 0.0 {
                    out.force = f;
                    out.dfds = if s < self.stroke { spring } else { 0.0 };
                    out.dfdv = c;
                }
            }
            StrutModel::Oleo {
                f_extended,
                air_length,
                polytropic,
                orifice_compression,
                orifice_rebound,
                linear_damping,
            } => {
                let gap = (air_length - si).max(1e-3 * air_length);
                let ratio = air_length / gap;
                let f_air = f_extended * ratio.powf(polytropic);
                let k_air = polytropic * f_air / gap;
                let k_or = if v > 0.0 {
                    orifice_compression
                } else {
                    orifice_rebound
                };
                let f_h = k_or * v * v.abs() + linear_damping * v;
                // The hydraulic force cannot pull the air spring below zero net force.
                let f = f_air + f_h;
                out.force = f.max(0.0);
                out.dfds = if s > 0.0 && s < self.stroke {
                    k_air
                } else {
                    0.0
                };
                out.dfdv = if f > 0.0 {
                    2.0 * k_or * v.abs() + linear_damping
                } else {
                    0.0
                };
            }
        }
        // End stops.
        if s < 0.0 {
            out.force += self.stop_stiffness * s + self.stop_damping * v;
            out.dfds += self.stop_stiffness;
            out.dfdv += self.stop_damping;
        } else if s > self.stroke {
            out.force += self.stop_stiffness * (s - self.stroke) + self.stop_damping * v;
            out.dfds += self.stop_stiffness;
            out.dfdv += self.stop_damping;
        }
        out
    }

    /// Stroke at which the strut carries `load` statically (bisection on the spring law; used to
    /// initialise a parked aircraft and in tests).
    pub fn static_stroke(&self, load: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, self.stroke);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.force(mid, 0.0).force < load {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// Run-time state of one strut and its unsprung mass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StrutState {
    /// Stroke s (m), 0 = fully extended.
    pub s: f64,
    /// Stroke rate ṡ (m/s), positive compressing.
    pub v: f64,
    /// Strut force (N) at the end of the last communication step (refreshed by
    /// [`StrutState::refresh_force`] once per step, not per sub-step: it is an output only).
    pub force: f64,
}

impl_snapshot!(StrutState { s, v, force });

/// The tyre seen by the unsprung mass during one sub-step: normal force as a function of stroke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreLoad {
    /// Height of the undeflected tyre bottom above the runway at zero stroke, at the end of the
    /// sub-step (m, positive above).
    pub h0: f64,
    /// Rate of `h0` (m/s).
    pub h0_dot: f64,
    /// Cosine between the strut axis and the runway normal (dh/ds).
    pub cos_axis: f64,
    /// Total tyre vertical stiffness of the leg (N/m).
    pub stiffness: f64,
    /// Total tyre vertical damping of the leg (N·s/m).
    pub damping: f64,
}

impl TyreLoad {
    /// Tyre deflection (m, ≥ 0), its rate, and the normal force (N, ≥ 0) at stroke `s`, rate `v`.
    pub fn eval(&self, s: f64, v: f64) -> (f64, f64, f64) {
        let d = -(self.h0 + self.cos_axis * s);
        if d <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let dd = -(self.h0_dot + self.cos_axis * v);
        let f = (self.stiffness * d + self.damping * dd).max(0.0);
        (d, dd, f)
    }
}

impl StrutState {
    /// Advance the unsprung mass over one sub-step `h` with a linearly implicit Euler step
    /// (A-stable, so the stiff tyre, orifice and end-stop terms need no tiny step):
    /// `m_u·s̈ = cos·F_tyre − F_strut`. Unsprung-mass gravity and the airframe acceleration are left
    /// out: the unsprung mass is part of the airframe mass, and the ground reaction is what the gear
    /// passes on (so statics are exact). Returns the tyre (deflection, rate, normal force) at the end.
    pub fn step(&mut self, p: &StrutParams, tyre: &TyreLoad, h: f64) -> (f64, f64, f64) {
        let m = p.unsprung_mass;
        let sf = p.force(self.s, self.v);
        let (d, _, ft) = tyre.eval(self.s, self.v);
        let (kt, ct) = if d > 0.0 && ft > 0.0 {
            (
                tyre.cos_axis * tyre.cos_axis * tyre.stiffness,
                tyre.cos_axis * tyre.cos_axis * tyre.damping,
            )
        } else {
            (0.0, 0.0)
        };
        let a = (tyre.cos_axis * ft - sf.force) / m;
        let js = -(kt + sf.dfds) / m;
        let jv = -(ct + sf.dfdv) / m;
        let dv = h * (a + h * js * self.v) / (1.0 - h * jv - h * h * js);
        self.v += dv;
        self.s += h * self.v;
        tyre.eval(self.s, self.v)
    }

    /// Evaluate the strut force at the current stroke and rate into `force`.
    pub fn refresh_force(&mut self, p: &StrutParams) -> f64 {
        self.force = p.force(self.s, self.v).force;
        self.force
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oleo() -> StrutParams {
        StrutParams {
            model: StrutModel::oleo_from_static(350e3, 0.385, 4.0, 1.1, 45e3, 180e3, 60e3),
            stroke: 0.47,
            stop_stiffness: 1e8,
            stop_damping: 1.5e5,
            unsprung_mass: 200.0,
        }
    }

    #[test]
    fn oleo_static_design_point() {
        let p = oleo();
        let f = p.force(0.385, 0.0).force;
        assert!((f - 350e3).abs() < 1.0, "{f}");
        assert!((p.force(0.0, 0.0).force - 87.5e3).abs() < 1.0);
        assert!((p.static_stroke(350e3) - 0.385).abs() < 1e-6);
        // rebound damps harder than compression
        assert!(p.force(0.2, -1.0).force < p.force(0.2, 0.0).force - 100e3);
    }

    #[test]
    fn unsprung_mass_settles_on_tyre() {
        let p = oleo();
        let mut st = StrutState::default();
        // airframe held so that the zero-stroke tyre bottom is 0.4 m below the runway
        let t = TyreLoad {
            h0: -0.4,
            h0_dot: 0.0,
            cos_axis: 1.0,
            stiffness: 4e6,
            damping: 3e3,
        };
        let mut ft = 0.0;
        for _ in 0..20000 {
            ft = st.step(&p, &t, 5e-4).2;
        }
        let fs = st.refresh_force(&p);
        assert!((ft - fs).abs() < 1.0, "{ft} vs {fs}");
        assert!(st.s > 0.3 && st.s < 0.4);
    }
}
