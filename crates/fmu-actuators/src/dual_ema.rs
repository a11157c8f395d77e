//! A control surface driven by two EMAs on one flexible surface (the right
//! aileron of the A320-class model), with the lane-2 force-fight modifiers.
//!
//! Both lanes receive the same surface command δ_c (rad, clamped to the
//! command limits), converted to a nut command x_c = r·sin δ_c. Lane 2 goes
//! through [`crate::force_fight::Lane2Modifier`]. Per sub-step: rod forces
//! from the current state, both EMAs (controller + plant) and the surface are
//! advanced with the same forces, so the action and reaction match.
//!
//! Per-sub-step work is kept to arithmetic: the constants of a sub-step size
//! (including the current-loop transition matrices of [`crate::motor`]) are
//! cached per sub-step size; sin δ and cos δ of the station deflections are
//! evaluated once per communication step and then rotated by each sub-step's
//! increment Δδ (|Δδ| ≤ |δ̇|·h ≈ 2e-4 rad; sin Δδ, cos Δδ by their series to
//! Δδ⁵, exact to rounding for |Δδ| ≤ 2e-3, `sin_cos` beyond); the nut command
//! r·sin δ_c of the linear command ramp is rotated by the constant ramp
//! increment the same way.
#![forbid(unsafe_code)]

use crate::ema::{Ema, EmaParams, EmaStepConsts};
use crate::flexible_aileron::{
    FlexibleAileron, HingeLoad, HingeParams, StructureParams, SurfaceStep,
};
use crate::force_fight::{ForceFightParams, Lane2Modifier};

/// Parameters of a dual-EMA surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DualEmaParams {
    /// Both EMAs (identical hardware).
    pub ema: EmaParams,
    /// Flexible surface.
    pub structure: StructureParams,
    /// Hinge moment.
    pub hinge: HingeParams,
    /// Lower command limit, rad.
    pub min: f64,
    /// Upper command limit, rad.
    pub max: f64,
}

/// Outputs of one EMA.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EmaOutputs {
    /// Rod force, N (compression positive: pushes the trailing edge down).
    pub force: f64,
    /// Motor torque K_t·i (τ_EMA), N·m.
    pub motor_torque: f64,
    /// Moment of the rod about the hinge r·cos δ·F, N·m.
    pub hinge_torque: f64,
    /// Motor current, A.
    pub current: f64,
    /// Motor terminal voltage, V.
    pub voltage: f64,
    /// Nut position, m (extension positive).
    pub position: f64,
    /// Nut speed, m/s.
    pub speed: f64,
}
snapshot::impl_snapshot!(EmaOutputs {
    force,
    motor_torque,
    hinge_torque,
    current,
    voltage,
    position,
    speed
});

/// Outputs of the flexible surface.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FlexOutputs {
    /// Twisting moment M_t,surface, N·m.
    pub twist_moment: f64,
    /// Deflection at the two attachment stations, rad.
    pub station_deflection: [f64; 2],
    /// Rate at the two attachment stations, rad/s.
    pub station_rate: [f64; 2],
    /// Effective (hinge-share weighted mean) deflection, rad.
    pub effective_deflection: f64,
}
snapshot::impl_snapshot!(FlexOutputs {
    twist_moment,
    station_deflection,
    station_rate,
    effective_deflection
});

/// sin δ and cos δ of an angle δ, carried along small increments.
#[derive(Debug, Clone, Copy)]
struct SinCos {
    sin: f64,
    cos: f64,
}

impl SinCos {
    fn new(angle: f64) -> Self {
        let (sin, cos) = angle.sin_cos();
        Self { sin, cos }
    }

    /// Rotate by the increment `d` (rad, |d| ≤ [`SinCos::SERIES_LIMIT`]):
    /// sin d = d − d³/6 + d⁵/120, cos d = 1 − d²/2 + d⁴/24 (remainders
    /// d⁷/5040 < 3e-23 and d⁶/720 < 9e-20).
    #[inline]
    fn rotate(&mut self, d: f64) {
        let d2 = d * d;
        let sd = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0)));
        let cd = 1.0 - d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0));
        (self.sin, self.cos) = (self.sin * cd + self.cos * sd, self.cos * cd - self.sin * sd);
    }

    /// Largest increment advanced by the series, rad (20 rad/s at h = 100 µs).
    const SERIES_LIMIT: f64 = 2e-3;

    /// Move from the angle `from` to `to` (rad): a rotation for a small
    /// increment, `sin_cos` otherwise.
    #[inline]
    fn advance(&mut self, from: f64, to: f64) {
        let d = to - from;
        if d.abs() <= Self::SERIES_LIMIT {
            self.rotate(d);
        } else {
            *self = Self::new(to);
        }
    }
}

/// The sub-step constants of the last sub-step size: derived data, not state
/// (not in the snapshot, and ignored by `==`).
#[derive(Debug, Clone, Default)]
struct StepCache(Option<(EmaParams, EmaStepConsts)>);

impl PartialEq for StepCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl StepCache {
    /// The constants of `p` for the sub-step `h`, computed on a change only.
    /// A master's communication step t_{k+1} − t_k carries the rounding of
    /// t_k (relative to a 10 ms step: ≈ 3e-12 at 150 s, 2e-10 after 3 h), so
    /// the constants are those of `h` with its last 22 mantissa bits cleared
    /// (relative 2⁻³⁰ ≈ 9.3e-10): jittered steps share them, the sub-steps are
    /// then up to 1e-9 relative longer or shorter than dt/n (far below any
    /// modelling error; time itself is kept from dt), and the constants stay a
    /// function of `h` alone, so a restored FMU state (whose cache starts
    /// empty) continues bit for bit.
    fn get(&mut self, p: &EmaParams, h: f64) -> EmaStepConsts {
        let hc = f64::from_bits(h.to_bits() & !((1u64 << 22) - 1));
        match &self.0 {
            Some((q, k)) if k.h.to_bits() == hc.to_bits() && q == p => *k,
            _ => {
                let k = EmaStepConsts::new(p, hc);
                self.0 = Some((*p, k));
                k
            }
        }
    }
}

/// Constants of the dual-EMA sub-steps of one communication step.
#[derive(Debug, Clone, Copy)]
struct SubstepConsts {
    ema: EmaStepConsts,
    surface: SurfaceStep,
    hinge: HingeLoad,
    /// Nut positions of the up and down stops r·sin δ_stop, m.
    x_up: f64,
    x_down: f64,
}

/// A dual-EMA flexible surface: parameters and state.
#[derive(Debug, Clone, PartialEq)]
pub struct DualEmaSurface {
    /// Parameters (not part of the snapshot).
    pub params: DualEmaParams,
    /// EMA 1 (healthy) and EMA 2 (the one with deviations/failures).
    pub ema: [Ema; 2],
    /// Flexible surface.
    pub surface: FlexibleAileron,
    /// Lane-2 modifier.
    pub lane2: Lane2Modifier,
    /// Rod forces of the last sub-step, N.
    force: [f64; 2],
    /// Sub-step constants of the last sub-step size.
    cache: StepCache,
}
snapshot::impl_snapshot!(DualEmaSurface {
    ema,
    surface,
    lane2,
    force
});

impl DualEmaSurface {
    /// A new surface whose delay line holds `max_delay` seconds, trimmed at zero.
    pub fn new(params: DualEmaParams, max_delay: f64) -> Self {
        let mut s = Self {
            params,
            ema: [Ema::new(params.ema, 0.0), Ema::new(params.ema, 0.0)],
            surface: FlexibleAileron::default(),
            lane2: Lane2Modifier::new(max_delay),
            force: [0.0; 2],
            cache: StepCache::default(),
        };
        s.trim(0.0, 0.0, 0.0, 0.0);
        s
    }

    /// Nut command for the surface command `delta` (rad).
    pub fn nut_command(&self, delta: f64) -> f64 {
        self.params.structure.arm * delta.clamp(self.params.min, self.params.max).sin()
    }

    /// Trim at time `t0` (s) at rest for the command `cmd` (rad), dynamic
    /// pressure `qbar` (Pa) and Mach `mach`: both nuts at the command and the
    /// station deflections solving the static equilibrium (Newton iteration).
    #[allow(clippy::needless_range_loop)] // 2×2 Jacobian written out by index
    pub fn trim(&mut self, t0: f64, cmd: f64, qbar: f64, mach: f64) {
        let p = self.params;
        let xc = self.nut_command(cmd);
        let k = p.ema.rod.stiffness;
        let r = p.structure.arm;
        let mut s = FlexibleAileron {
            delta: [cmd.clamp(p.min, p.max); 2],
            rate: [0.0; 2],
        };
        let residual = |s: &FlexibleAileron| -> [f64; 2] {
            let f = |i: usize| k * (xc - r * s.delta[i].sin());
            [
                s.moment(0, &p.structure, &p.hinge, f(0), qbar, mach),
                s.moment(1, &p.structure, &p.hinge, f(1), qbar, mach),
            ]
        };
        for _ in 0..30 {
            let r0 = residual(&s);
            let eps = 1e-7;
            let mut jac = [[0.0; 2]; 2];
            for j in 0..2 {
                let mut sp = s;
                sp.delta[j] += eps;
                let rp = residual(&sp);
                for i in 0..2 {
                    jac[i][j] = (rp[i] - r0[i]) / eps;
                }
            }
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            if det.abs() < 1e-30 {
                break;
            }
            let d0 = (jac[1][1] * r0[0] - jac[0][1] * r0[1]) / det;
            let d1 = (jac[0][0] * r0[1] - jac[1][0] * r0[0]) / det;
            s.delta[0] -= d0;
            s.delta[1] -= d1;
            if d0.abs() + d1.abs() < 1e-14 {
                break;
            }
        }
        self.surface = s;
        for i in 0..2 {
            let (xa, _) = s.attachment(i, r);
            let f = k * (xc - xa);
            self.ema[i].trim(xc, f);
            self.force[i] = f;
        }
        self.lane2.trim(t0, xc);
    }

    /// Advance by one sub-step `h` at time `t` (start of the sub-step), the
    /// command `cmd` (rad) held: [`DualEmaSurface::advance`] with `n` = 1.
    pub fn step(&mut self, cmd: f64, qbar: f64, mach: f64, t: f64, ff: &ForceFightParams, h: f64) {
        self.advance(cmd, cmd, qbar, mach, t, ff, h, 1);
    }

    /// Advance `n` sub-steps of `h` from the time `t0` (s), the command ramping
    /// linearly from `cmd0` to `cmd1` (rad; sub-step k uses
    /// cmd0 + (cmd1 − cmd0)·(k + 1)/n), with everything that depends only on
    /// the parameters, h, q̄ and Mach computed once and the lever and command
    /// sines carried by rotation (module docs).
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &mut self,
        cmd0: f64,
        cmd1: f64,
        qbar: f64,
        mach: f64,
        t0: f64,
        ff: &ForceFightParams,
        h: f64,
        n: u64,
    ) {
        let p = self.params;
        let ema = self.cache.get(&p.ema, h);
        let k = SubstepConsts {
            ema,
            surface: SurfaceStep::new(&p.structure, ema.h),
            hinge: p.hinge.load(qbar, mach),
            x_up: p.structure.arm * p.structure.stop_up.sin(),
            x_down: p.structure.arm * p.structure.stop_down.sin(),
        };
        let mut lever = [
            SinCos::new(self.surface.delta[0]),
            SinCos::new(self.surface.delta[1]),
        ];
        // Inside the command limits the whole ramp is (convexity), and
        // sin c_k follows from sin c_0 by rotating with the constant increment.
        let within = |c: f64| c >= p.min && c <= p.max;
        let mut ramp = (within(cmd0) && within(cmd1))
            .then(|| (SinCos::new(cmd0), SinCos::new((cmd1 - cmd0) / n as f64)));
        for j in 0..n {
            let t = t0 + j as f64 * h;
            let xc = match &mut ramp {
                Some((c, inc)) => {
                    (c.sin, c.cos) = (
                        c.sin * inc.cos + c.cos * inc.sin,
                        c.cos * inc.cos - c.sin * inc.sin,
                    );
                    p.structure.arm * c.sin
                }
                None => {
                    let frac = (j + 1) as f64 / n as f64;
                    self.nut_command(cmd0 + (cmd1 - cmd0) * frac)
                }
            };
            self.substep(xc, t, ff, &k, &mut lever);
        }
    }

    #[inline]
    fn substep(
        &mut self,
        xc: f64,
        t: f64,
        ff: &ForceFightParams,
        k: &SubstepConsts,
        lever: &mut [SinCos; 2],
    ) {
        let r = self.params.structure.arm;
        let c2 = self
            .lane2
            .command(ff, t, xc, self.ema[1].position(), k.x_up, k.x_down);
        if c2.jam && !self.ema[1].is_jammed() {
            self.ema[1].jam();
        }
        // Lever geometry x_att = r·sin δ, v_att = r·cos δ·δ̇; the cosine is
        // reused for the rod moment of the surface step (same δ: the surface
        // moves after).
        let cos_delta = [lever[0].cos, lever[1].cos];
        for (i, sc) in lever.iter().enumerate() {
            let (xa, va) = (r * sc.sin, r * sc.cos * self.surface.rate[i]);
            self.force[i] = self.ema[i].rod_force_with(xa, va, k.ema.rho);
        }
        self.ema[0].step_with(xc, self.force[0], &k.ema);
        self.ema[1].step_with(c2.x_cmd, self.force[1], &k.ema);
        let before = self.surface.delta;
        self.surface.step_with(
            &self.params.structure,
            &self.params.hinge,
            &k.hinge,
            self.force,
            cos_delta,
            &k.surface,
        );
        for (i, sc) in lever.iter_mut().enumerate() {
            sc.advance(before[i], self.surface.delta[i]);
        }
    }

    /// Effective deflection: hinge-share weighted mean of the stations, rad.
    pub fn effective_deflection(&self) -> f64 {
        let s = self.params.hinge.share;
        (s[0] * self.surface.delta[0] + s[1] * self.surface.delta[1]) / (s[0] + s[1])
    }

    /// Rod force of EMA `i` (N) from the present state (the end of the last
    /// sub-step; the sub-steps use the force at their start).
    pub fn rod_force(&self, i: usize) -> f64 {
        let (xa, va) = self.surface.attachment(i, self.params.structure.arm);
        self.ema[i].rod_force(xa, va)
    }

    /// Outputs of EMA `i` (0 or 1), at the present state.
    pub fn ema_outputs(&self, i: usize) -> EmaOutputs {
        let e = &self.ema[i];
        let force = self.rod_force(i);
        EmaOutputs {
            force,
            motor_torque: e.motor_torque(),
            hinge_torque: self.params.structure.arm * self.surface.delta[i].cos() * force,
            current: e.current(),
            voltage: e.voltage(),
            position: e.position(),
            speed: e.speed(),
        }
    }

    /// Outputs of the flexible surface.
    pub fn flex_outputs(&self) -> FlexOutputs {
        FlexOutputs {
            twist_moment: self.surface.twist_moment(&self.params.structure),
            station_deflection: self.surface.delta,
            station_rate: self.surface.rate,
            effective_deflection: self.effective_deflection(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ActuatorConfig;
    use crate::system::SurfaceConfig;

    #[test]
    fn step_constants_are_reused_when_the_step_jitters_in_its_last_bits() {
        let cfg = ActuatorConfig::load_default().unwrap();
        let SurfaceConfig::DualEma(p) = cfg.surfaces[3] else {
            panic!("right aileron is a dual EMA in the data file")
        };
        let mut s = DualEmaSurface::new(p, 0.2);
        let ff = ForceFightParams::default();
        let h: f64 = 1e-4;
        s.advance(0.0, 0.01, 4000.0, 0.3, 0.0, &ff, h, 100);
        let cached = s.cache.0.map(|(_, k)| k.h.to_bits());
        // A communication step off by the rounding of t after 3 h of a
        // master's clock (t_{k+1} − t_k: ≈ 2e-10 relative, 2e6 ulps of h).
        let jittered = h * (1.0 + 2e-10);
        s.advance(0.01, 0.02, 4000.0, 0.3, 0.01, &ff, jittered, 100);
        assert_eq!(s.cache.0.map(|(_, k)| k.h.to_bits()), cached);
        // A real change of the sub-step recomputes (the constants belong to h with
        // its last 22 mantissa bits cleared: 2.5e-10 relative for 5e-5).
        s.advance(0.02, 0.02, 4000.0, 0.3, 0.02, &ff, 5e-5, 200);
        let k = s.cache.0.map(|(_, k)| k.h).unwrap();
        assert!(((k - 5e-5) / 5e-5).abs() < 1e-9 && k != h);
        // A function of h alone: a fresh surface given the jittered step caches the
        // same constants as one that saw the exact step first (a restored state
        // starts with an empty cache).
        let mut fresh = DualEmaSurface::new(p, 0.2);
        fresh.advance(0.0, 0.01, 4000.0, 0.3, 0.0, &ff, jittered, 100);
        assert_eq!(fresh.cache.0.map(|(_, k)| k.h.to_bits()), cached);
    }
}
