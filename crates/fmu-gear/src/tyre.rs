//! Tyre: vertical stiffness, μ–slip and side-force curves, and the wheel + contact-patch dynamics.
//!
//! Each gear leg is lumped into one equivalent wheel (all tyres of the leg share load, brake torque and
//! inertia). The contact patch carries two elastic "bristle" deflections, longitudinal `x` and lateral
//! `y`, with first-order relaxation (physics.md §5.3, optional relaxation α̇ = (|v_x|/σ)(α − α_dyn), here
//! written for the deflection so that it stays defined at zero speed):
//!
//! `ẋ = (v_x − ω·R_e) − (|v_x|/σ_x)·x`,  `ẏ = v_y − (|v_x|/σ_y)·y`.
//!
//! In steady rolling `x/σ_x` is the slip ratio and `atan(y/σ_y)` the slip angle, and the forces follow the
//! Burckhardt μ(s) curve scaled to the runway μ_max and the JSBSim/Pacejka side-force curve. At zero
//! speed the same equations are a spring anchored to the runway: this is the *stuck* state of the patch
//! (Otter et al. locked mode realised with the tyre's own compliance), so a parked aircraft is held in
//! place by a constant deflection and does not creep. When a deflection reaches its slip limit the patch
//! slides (mode Forward/Backward) at the curve's sliding friction. Forces are limited to μ_max·F_z on
//! the friction circle.
//!
//! The wheel spin ω against brake and rolling-resistance torque is a [`CoulombLock`] (stuck = wheel
//! locked to the brake), advanced together with the longitudinal deflection by a linearly implicit step.

#![forbid(unsafe_code)]

use crate::friction::{CoulombLock, Mode, limit_circle};
use snapshot::impl_snapshot;

/// Standard gravity (m/s², ISO 80000-3 / CGPM 1901), used to turn a normal force into the supported mass
/// when sizing the patch damping.
pub const G0: f64 = 9.80665;

/// Burckhardt tyre–road curve μ(s) = c1(1 − e^(−c2 s)) − c3 s, used for its *shape* only (scaled so that
/// its peak equals the runway μ_max). Coefficients from physics.md §5.3 [K] (road-tyre values).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalShape {
    /// c1.
    pub c1: f64,
    /// c2.
    pub c2: f64,
    /// c3.
    pub c3: f64,
}

impl LongitudinalShape {
    /// Dry asphalt (1.2801, 23.99, 0.52).
    pub const DRY: Self = Self {
        c1: 1.2801,
        c2: 23.99,
        c3: 0.52,
    };
    /// Wet asphalt (0.857, 33.822, 0.347).
    pub const WET: Self = Self {
        c1: 0.857,
        c2: 33.822,
        c3: 0.347,
    };
    /// Snow (0.1946, 94.129, 0.0646).
    pub const SNOW: Self = Self {
        c1: 0.1946,
        c2: 94.129,
        c3: 0.0646,
    };
    /// Ice (0.05, 306.39, 0).
    pub const ICE: Self = Self {
        c1: 0.05,
        c2: 306.39,
        c3: 0.0,
    };

    fn raw(&self, s: f64) -> f64 {
        self.c1 * (1.0 - (-self.c2 * s).exp()) - self.c3 * s
    }

    /// Slip ratio of the peak (≤ 1).
    pub fn s_peak(&self) -> f64 {
        if self.c3 > 0.0 {
            ((self.c1 * self.c2 / self.c3).ln() / self.c2).clamp(1e-3, 1.0)
        } else {
            // monotonic curve: take the 99 % point as the adhesion limit
            (100.0f64.ln() / self.c2).min(1.0)
        }
    }

    /// (slip ratio of the peak, raw curve value there): the peak the curve is normalised by.
    fn peak_point(&self) -> (f64, f64) {
        let s = self.s_peak();
        (
            s,
            if self.c3 > 0.0 {
                self.raw(s)
            } else {
                self.raw(1.0)
            },
        )
    }

    /// Normalised curve μ(s)/μ_peak for |s| ≤ 1, odd in s.
    pub fn norm(&self, s: f64) -> f64 {
        self.norm_by(s, self.peak_point().1)
    }

    /// Slope d(norm)/ds at |s| (≥ 0 clipped, for the implicit Jacobian).
    pub fn dnorm(&self, s: f64) -> f64 {
        self.dnorm_by(s, self.peak_point().1)
    }

    /// [`LongitudinalShape::norm`] with the raw peak value `peak` evaluated once.
    #[inline]
    fn norm_by(&self, s: f64, peak: f64) -> f64 {
        let a = s.abs().min(1.0);
        (self.raw(a) / peak).copysign(s)
    }

    /// [`LongitudinalShape::dnorm`] with the raw peak value `peak` evaluated once.
    #[inline]
    fn dnorm_by(&self, s: f64, peak: f64) -> f64 {
        let a = s.abs().min(1.0);
        ((self.c1 * self.c2 * (-self.c2 * a).exp() - self.c3) / peak).max(0.0)
    }

    /// ([`LongitudinalShape::norm`], [`LongitudinalShape::dnorm`]) at `s` from one `exp`.
    #[inline]
    fn norm_and_slope_by(&self, s: f64, peak: f64) -> (f64, f64) {
        let a = s.abs().min(1.0);
        let e = (-self.c2 * a).exp();
        let raw = self.c1 * (1.0 - e) - self.c3 * a;
        (
            (raw / peak).copysign(s),
            ((self.c1 * self.c2 * e - self.c3) / peak).max(0.0),
        )
    }
}

/// A [`LongitudinalShape`] with its peak point and initial slope evaluated once (a `ln` and
/// two `exp`), for the wheel's sub-steps: the gear set builds it once per communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalCurve {
    /// The shape.
    pub shape: LongitudinalShape,
    /// Slip ratio of the peak.
    s_peak: f64,
    /// Raw curve value at the peak (the normalisation).
    peak: f64,
    /// Normalised slope at zero slip.
    slope0: f64,
}

impl LongitudinalCurve {
    /// Evaluate the peak and the initial slope of `shape`.
    pub fn new(shape: LongitudinalShape) -> Self {
        let (s_peak, peak) = shape.peak_point();
        Self {
            shape,
            s_peak,
            peak,
            slope0: shape.dnorm_by(0.0, peak),
        }
    }
}

/// JSBSim/Pacejka side-force coefficient μ_y(α) = D sin(C atan(Bα − E(Bα − atan Bα))), α in degrees,
/// B = 0.06 /deg, C = 2.8, E = 1.03 (physics.md §5.3 [V: JSBSim FGLGear.cpp]); D = μ_max. Odd in α (rad).
pub fn side_mu(alpha: f64, d: f64) -> f64 {
    const B: f64 = 0.06;
    const C: f64 = 2.8;
    const E: f64 = 1.03;
    let ba = B * alpha.to_degrees();
    d * (C * (ba - E * (ba - ba.atan())).atan()).sin()
}

/// Initial slope of [`side_mu`] per radian (D·B·C·180/π).
pub fn side_mu_slope(d: f64) -> f64 {
    d * 0.06 * 2.8 * 180.0 / std::f64::consts::PI
}

/// Tyre and wheel parameters of one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreParams {
    /// Number of wheels (tyres) on the leg.
    pub count: u32,
    /// Unloaded radius (m).
    pub radius: f64,
    /// Section width (m), for contaminant drag.
    pub width: f64,
    /// Inflation pressure (Pa).
    pub pressure: f64,
    /// Vertical stiffness per tyre (N/m).
    pub stiffness: f64,
    /// Vertical damping per tyre (N·s/m).
    pub damping: f64,
    /// Polar moment of inertia per wheel incl. brake (kg·m²).
    pub wheel_inertia: f64,
    /// Longitudinal relaxation length σ_x (m).
    pub relaxation_x: f64,
    /// Lateral relaxation length σ_y (m).
    pub relaxation_y: f64,
    /// Damping ratio of the patch deflections at standstill, relative to the supported mass F_z/g.
    pub patch_damping_ratio: f64,
}

impl TyreParams {
    /// Effective rolling radius R_e = R − δ/3 (physics.md §5.2).
    pub fn rolling_radius(&self, deflection: f64) -> f64 {
        self.radius - deflection / 3.0
    }
}

/// Inputs to one contact-patch sub-step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchInput {
    /// Contact-point velocity over the runway along the wheel's rolling direction (m/s).
    pub v_x: f64,
    /// Contact-point velocity across the wheel (m/s, positive to the wheel's right).
    pub v_y: f64,
    /// Normal force of the leg (N).
    pub f_z: f64,
    /// Tyre deflection (m).
    pub deflection: f64,
    /// Maximum friction coefficient.
    pub mu_max: f64,
    /// Curve shape, with its peak evaluated.
    pub curve: LongitudinalCurve,
    /// Rolling-resistance coefficient.
    pub mu_roll: f64,
    /// Brake torque available for the leg (N·m, ≥ 0).
    pub brake_torque: f64,
    /// Contaminant displacement drag of the leg (N, ≥ 0).
    pub drag: f64,
}

/// Result of a contact-patch sub-step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PatchOutput {
    /// Ground force on the aircraft along the wheel's rolling direction (N).
    pub f_x: f64,
    /// Ground force on the aircraft across the wheel (N).
    pub f_y: f64,
    /// Longitudinal slip ratio (positive braking).
    pub slip: f64,
    /// Dynamic slip angle (rad).
    pub slip_angle: f64,
    /// Brake + rolling-resistance torque reacted by the wheel (N·m).
    pub wheel_torque: f64,
}

/// Run-time state of the wheel and its contact patch.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wheel {
    /// Wheel spin rate (rad/s, positive rolling forward).
    pub omega: f64,
    /// Wheel-against-brake friction element.
    pub lock: CoulombLock,
    /// Longitudinal patch deflection (m).
    pub x: f64,
    /// Lateral patch deflection (m).
    pub y: f64,
    /// Longitudinal patch mode (Stuck = adhesion, Forward/Backward = sliding, Free = airborne).
    pub mode_x: Mode,
    /// Lateral patch mode.
    pub mode_y: Mode,
}

impl_snapshot!(Wheel {
    omega,
    lock,
    x,
    y,
    mode_x,
    mode_y
});

/// Relaxation update of a deflection over `h`, exact for frozen inputs.
fn relax(z: f64, rate_in: f64, lambda: f64, h: f64) -> f64 {
    if lambda * h > 1e-9 {
        let e = (-lambda * h).exp();
        z * e + rate_in * (1.0 - e) / lambda
    } else {
        z + rate_in * h
    }
}

impl Wheel {
    /// Mark the wheel airborne: patch free, deflections released; the wheel keeps spinning.
    pub fn lift_off(&mut self) {
        self.x = 0.0;
        self.y = 0.0;
        self.mode_x = Mode::Free;
        self.mode_y = Mode::Free;
        self.lock.mode = Mode::Free;
    }

    /// Advance wheel spin and patch deflections over the sub-step `h`.
    pub fn step(&mut self, p: &TyreParams, inp: &PatchInput, h: f64) -> PatchOutput {
        if inp.f_z <= 0.0 {
            self.lift_off();
            return PatchOutput::default();
        }
        let fz = inp.f_z;
        let mu = inp.mu_max.max(0.0);
        let re = p.rolling_radius(inp.deflection).max(0.1 * p.radius);
        let inertia = p.wheel_inertia * f64::from(p.count.max(1));
        let speed = inp.v_x.abs();
        let m_sup = fz / G0;
        let zeta = p.patch_damping_ratio;

        // Lateral deflection (explicit exact relaxation; no coupling to the wheel spin).
        let sy = p.relaxation_y;
        let y_max = sy * 60f64.to_radians().tan();
        let y1 = relax(self.y, inp.v_y, speed / sy, h).clamp(-y_max, y_max);
        let alpha = (y1 / sy).atan();
        let ky0 = fz * side_mu_slope(mu) / sy;
        let cy = 2.0 * zeta * (ky0 * m_sup).sqrt();
        let fy = (-fz * side_mu(alpha, mu) - cy * (y1 - self.y) / h).clamp(-mu * fz, mu * fz);
        self.mode_y = if alpha.abs() > 12f64.to_radians() {
            if alpha > 0.0 {
                Mode::Forward
            } else {
                Mode::Backward
            }
        } else {
            Mode::Stuck
        };
        self.y = y1;

        // Longitudinal: budget left on the friction circle.
        let r = (1.0 - (fy / (mu * fz).max(1e-9)).powi(2)).max(0.0).sqrt();
        let mux = mu * r;
        let sx = p.relaxation_x;
        let lam = speed / sx;
        let x0 = self.x;
        let LongitudinalCurve {
            shape,
            s_peak,
            peak,
            slope0,
        } = inp.curve;
        let curve = |x: f64| fz * mux * shape.norm_by(x / sx, peak);
        let (n0, slope) = shape.norm_and_slope_by(x0 / sx, peak);
        let k = fz * mux * slope / sx;
        let kx0 = fz * mux * slope0 / sx;
        let cx = 2.0 * zeta * (kx0 * m_sup).sqrt();
        let f0 = fz * mux * n0;
        let w0 = self.omega;
        let d1 = 1.0 + h * lam + (h * h * re * re * k + h * re * re * cx) / inertia;
        let dx_free = |t: f64| {
            (h * (inp.v_x - re * w0 - lam * x0) - h * h * re / inertia * (re * f0 - t)) / d1
        };
        let advance = |t: f64| {
            let dx = dx_free(t);
            w0 + h / inertia * (re * (f0 + k * dx + cx * dx / h) - t)
        };
        let dx_lock = h * (inp.v_x - lam * x0) / (1.0 + h * lam);
        let locked = || re * (f0 + k * dx_lock + cx * dx_lock / h) + inertia * w0 / h;
        let cap = inp.brake_torque.max(0.0) + inp.mu_roll * fz * re;
        let res = self.lock.step(w0, cap, cap, false, advance, locked);
        let dx = if res.mode == Mode::Stuck {
            dx_lock
        } else {
            dx_free(res.force)
        };
        self.omega = res.v;
        let x1 = (x0 + dx).clamp(-sx, sx);
        let fret = curve(x1) + cx * (x1 - x0) / h;
        self.x = x1;
        let s_d = x1 / sx;
        self.mode_x = if s_d.abs() >= s_peak {
            if s_d > 0.0 {
                Mode::Forward
            } else {
                Mode::Backward
            }
        } else {
            Mode::Stuck
        };
        let (fret, fy, _) = limit_circle(fret, fy, mu * fz);
        let drag = inp.drag * inp.v_x / speed.max(0.1);
        PatchOutput {
            f_x: -(fret + drag),
            f_y: fy,
            slip: (inp.v_x - self.omega * re) / speed.max(0.1),
            slip_angle: alpha,
            wheel_torque: res.force,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn main_tyre() -> TyreParams {
        TyreParams {
            count: 2,
            radius: 0.584,
            width: 0.43,
            pressure: 1.4e6,
            stiffness: 2e6,
            damping: 1.5e3,
            wheel_inertia: 15.0,
            relaxation_x: 0.5,
            relaxation_y: 0.8,
            patch_damping_ratio: 0.5,
        }
    }

    fn input(v: f64, brake: f64) -> PatchInput {
        PatchInput {
            v_x: v,
            v_y: 0.0,
            f_z: 300e3,
            deflection: 0.05,
            mu_max: 0.7,
            curve: LongitudinalCurve::new(LongitudinalShape::DRY),
            mu_roll: 0.02,
            brake_torque: brake,
            drag: 0.0,
        }
    }

    #[test]
    fn shape_peaks_at_one() {
        for s in [
            LongitudinalShape::DRY,
            LongitudinalShape::WET,
            LongitudinalShape::SNOW,
            LongitudinalShape::ICE,
        ] {
            let pk = s.norm(s.s_peak());
            assert!(pk <= 1.0 + 1e-12 && pk > 0.98, "{pk}");
        }
        assert!((side_mu(12f64.to_radians(), 0.8) - 0.8).abs() < 0.02);
    }

    #[test]
    fn free_rolling_spins_up_and_carries_rolling_resistance() {
        let p = main_tyre();
        let mut w = Wheel::default();
        let mut out = PatchOutput::default();
        for _ in 0..4000 {
            out = w.step(&p, &input(50.0, 0.0), 5e-4);
        }
        let re = p.rolling_radius(0.05);
        assert!((w.omega * re - 50.0).abs() < 0.1, "ω R = {}", w.omega * re);
        assert!((out.f_x + 0.02 * 300e3).abs() < 100.0, "f_x = {}", out.f_x);
    }

    #[test]
    fn huge_brake_locks_wheel_and_skids_at_sliding_friction() {
        let p = main_tyre();
        let mut w = Wheel {
            omega: 50.0 / 0.57,
            ..Default::default()
        };
        let mut out = PatchOutput::default();
        for _ in 0..4000 {
            out = w.step(&p, &input(50.0, 1e6), 5e-4);
        }
        assert_eq!(w.omega, 0.0);
        assert_eq!(w.lock.mode, Mode::Stuck);
        assert_eq!(w.mode_x, Mode::Forward);
        let mu_locked = 0.7 * LongitudinalShape::DRY.norm(1.0);
        assert!((-out.f_x - mu_locked * 300e3).abs() < 2e3, "{}", out.f_x);
    }
}
