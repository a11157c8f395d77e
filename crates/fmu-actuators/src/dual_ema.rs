//! A control surface driven by two EMAs on one flexible surface (the right
//! aileron of the A320-class model), with the lane-2 force-fight modifiers.
//!
//! Both lanes receive the same surface command δ_c (rad, clamped to the
//! command limits), converted to a nut command x_c = r·sin δ_c. Lane 2 goes
//! through [`crate::force_fight::Lane2Modifier`]. Per sub-step: rod forces
//! from the current state, both EMAs (controller + plant) and the surface are
//! advanced with the same forces, so the action and reaction match.
#![forbid(unsafe_code)]

use crate::ema::{Ema, EmaParams, EmaStepConsts};
use crate::flexible_aileron::{FlexibleAileron, HingeLoad, HingeParams, StructureParams};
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

/// Constants of the dual-EMA sub-steps of one communication step.
#[derive(Debug, Clone, Copy)]
struct SubstepConsts {
    ema: EmaStepConsts,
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

    /// Advance by one sub-step `h` at time `t` (start of the sub-step).
    pub fn step(&mut self, cmd: f64, qbar: f64, mach: f64, t: f64, ff: &ForceFightParams, h: f64) {
        let p = &self.params;
        let r = p.structure.arm;
        let xc = self.nut_command(cmd);
        let x_up = r * p.structure.stop_up.sin();
        let x_down = r * p.structure.stop_down.sin();
        let c2 = self
            .lane2
            .command(ff, t, xc, self.ema[1].position(), x_up, x_down);
        if c2.jam && !self.ema[1].is_jammed() {
            self.ema[1].jam();
        }
        for i in 0..2 {
            let (xa, va) = self.surface.attachment(i, r);
            self.force[i] = self.ema[i].rod_force(xa, va);
        }
        self.ema[0].step(xc, self.force[0], h);
        self.ema[1].step(c2.x_cmd, self.force[1], h);
        self.surface.step(
            &self.params.structure,
            &self.params.hinge,
            self.force,
            qbar,
            mach,
            h,
        );
    }

    /// Advance `n` sub-steps of `h` from the time `t0` (s), the command ramping
    /// linearly from `cmd0` to `cmd1` (rad; sub-step k uses
    /// cmd0 + (cmd1 − cmd0)·(k + 1)/n). Equivalent to `n` calls of
    /// [`DualEmaSurface::step`] (bit-identical) with everything that depends
    /// only on the parameters, h, q̄ and Mach computed once.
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
        let k = SubstepConsts {
            ema: EmaStepConsts::new(&p.ema, h),
            hinge: p.hinge.load(qbar, mach),
            x_up: p.structure.arm * p.structure.stop_up.sin(),
            x_down: p.structure.arm * p.structure.stop_down.sin(),
        };
        for j in 0..n {
            let t = t0 + j as f64 * h;
            let frac = (j + 1) as f64 / n as f64;
            let c = cmd0 + (cmd1 - cmd0) * frac;
            self.substep(c, t, ff, &k);
        }
    }

    #[inline]
    fn substep(&mut self, cmd: f64, t: f64, ff: &ForceFightParams, k: &SubstepConsts) {
        let r = self.params.structure.arm;
        let xc = self.nut_command(cmd);
        let c2 = self
            .lane2
            .command(ff, t, xc, self.ema[1].position(), k.x_up, k.x_down);
        if c2.jam && !self.ema[1].is_jammed() {
            self.ema[1].jam();
        }
        // Lever geometry: one sin/cos per station, the cosine reused for the
        // rod moment of the surface step (same δ: the surface moves after).
        let mut cos_delta = [0.0; 2];
        for (i, cos) in cos_delta.iter_mut().enumerate() {
            let (sd, cd) = self.surface.delta[i].sin_cos();
            *cos = cd;
            let (xa, va) = (r * sd, r * cd * self.surface.rate[i]);
            self.force[i] = self.ema[i].rod_force_with(xa, va, k.ema.rho);
        }
        self.ema[0].step_with(xc, self.force[0], &k.ema);
        self.ema[1].step_with(c2.x_cmd, self.force[1], &k.ema);
        self.surface.step_with(
            &self.params.structure,
            &self.params.hinge,
            &k.hinge,
            self.force,
            cos_delta,
            k.ema.h,
        );
    }

    /// Effective deflection: hinge-share weighted mean of the stations, rad.
    pub fn effective_deflection(&self) -> f64 {
        let s = self.params.hinge.share;
        (s[0] * self.surface.delta[0] + s[1] * self.surface.delta[1]) / (s[0] + s[1])
    }

    /// Outputs of EMA `i` (0 or 1).
    pub fn ema_outputs(&self, i: usize) -> EmaOutputs {
        let e = &self.ema[i];
        EmaOutputs {
            force: self.force[i],
            motor_torque: e.motor_torque(),
            hinge_torque: self.params.structure.arm * self.surface.delta[i].cos() * self.force[i],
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
