//! The three-leg gear set: kinematics in, total force and moment at the CG (body axes) out.
//!
//! # Geometry
//! Leg positions come from the data file in the structural frame R; with the CG position `mass.cg`
//! (also in R) the arm of a leg is `r = position − cg` in body axes. The strut strokes along body z.
//! The kinematics relative to the runway (`kin.rwy.*`) place the tyre over the runway plane; contact
//! forces act at the ground point below the wheel in the *ground-projected* wheel frame: x along the
//! wheel's heading (body heading plus steering) in the runway plane, y to its right, z the runway normal.
//!
//! # Co-simulation integration
//! [`GearSet::step`] advances the gear over one communication step `dt` in `n = ⌈dt / substep⌉` equal
//! sub-steps (4 ms by default, chosen by the sub-step study in tests/rig.rs). Over the step the
//! airframe motion is *extrapolated* from the inputs at the start of the step: body velocity and body
//! rates held constant, attitude integrated from the rates, position integrated from the velocity. The stiff internal states (unsprung mass on the tyre, orifice
//! and end stops, wheel spin against the elastic patch) use a linearly implicit (A-stable) sub-step, the
//! wheel lock uses the hybrid Otter mode logic. The outputs are the values at the end of the step, i.e.
//! the force predicted for the next communication point, which the airframe holds over its next step.
//! The airframe therefore only "sees" the soft modes of the aircraft on its gear (heave ≈ 1 Hz, pitch,
//! and the patch modes, which are damped relative to the supported mass); see the crate README for the
//! step-size study.

#![forbid(unsafe_code)]

use crate::brake::{AntiSkid, Brake};
use crate::data::GearData;
use crate::friction::Mode;
use crate::math::{Dcm, V3, add, cross, dot, euler_rates, scale, sub};
use crate::runway_condition::RunwayCondition;
use crate::steering::Steering;
use crate::strut::{StrutState, TyreLoad};
use crate::tyre::{LongitudinalCurve, PatchInput, Wheel};
use snapshot::impl_snapshot;

/// Number of legs.
pub const LEGS: usize = 3;
/// Index of the nose gear.
pub const NOSE: usize = 0;
/// Index of the left main gear.
pub const LEFT: usize = 1;
/// Index of the right main gear.
pub const RIGHT: usize = 2;

/// Torque stopping the nose wheels of a retracted nose gear (N·m, the leg) [E: stops two 3 kg·m²
/// wheels from 220 rad/s, 84 m/s, in 1.3 s].
pub const NOSE_WELL_BRAKE_TORQUE: f64 = 1.0e3;

/// Aircraft kinematics relative to the runway (docs/interfaces.md, `kin.rwy.*` and `mass.cg.*`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// CG position in the runway frame (m; z down, so z < 0 above the runway): `kin.rwy.x/y/z`.
    pub pos: V3,
    /// Attitude relative to the runway frame, 3-2-1 (φ, θ, ψ) (rad): `kin.rwy.phi/theta/psi`.
    pub euler: V3,
    /// CG velocity relative to the runway, body axes (u, v, w) (m/s): `kin.rwy.u/v/w`.
    pub vel: V3,
    /// Body angular velocity relative to the runway frame (p, q, r) (rad/s): `kin.rwy.p/q/r`.
    pub rates: V3,
    /// CG position relative to the structural reference R, body axes (m): `mass.cg.x/y/z`.
    pub cg: V3,
}

/// Inputs of one communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearInputs {
    /// Kinematics at the start of the step.
    pub kin: Kinematics,
    /// Left brake command 0..1 (`brake.left`).
    pub brake_left: f64,
    /// Right brake command 0..1 (`brake.right`).
    pub brake_right: f64,
    /// Nose-wheel steering command (rad, positive turns right) (`steer.cmd`).
    pub steer_cmd: f64,
    /// Gear down and locked (`gear.down`); when false the gear exerts no force.
    pub gear_down: bool,
}

impl Default for GearInputs {
    fn default() -> Self {
        Self {
            kin: Kinematics::default(),
            brake_left: 0.0,
            brake_right: 0.0,
            steer_cmd: 0.0,
            gear_down: true,
        }
    }
}

/// Outputs of one leg.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegOutputs {
    /// Ground force on the aircraft, body axes (N) (`gear.<leg>.force.x/y/z`).
    pub force: V3,
    /// Strut stroke, 0 = fully extended (m).
    pub strut_deflection: f64,
    /// Strut stroke rate (m/s, positive compressing).
    pub strut_rate: f64,
    /// Strut force (N, positive compression).
    pub strut_force: f64,
    /// Tyre vertical deflection (m).
    pub tyre_deflection: f64,
    /// Normal force between tyre and runway (N).
    pub normal_force: f64,
    /// Wheel spin rate (rad/s).
    pub wheel_speed: f64,
    /// Longitudinal slip ratio (positive braking).
    pub slip: f64,
    /// Slip angle (rad).
    pub slip_angle: f64,
    /// Brake torque applied after anti-skid (N·m).
    pub brake_torque: f64,
    /// Steering angle (rad).
    pub steer_angle: f64,
    /// Maximum friction coefficient at the current speed.
    pub mu_max: f64,
    /// Debounced weight on wheels.
    pub wow: bool,
    /// Wheel lock mode (Stuck = wheel held by brake / rolling resistance).
    pub wheel_mode: Mode,
    /// Longitudinal patch mode (Stuck = adhesion, Forward/Backward = sliding).
    pub patch_mode_x: Mode,
    /// Lateral patch mode.
    pub patch_mode_y: Mode,
}

impl_snapshot!(LegOutputs {
    force,
    strut_deflection,
    strut_rate,
    strut_force,
    tyre_deflection,
    normal_force,
    wheel_speed,
    slip,
    slip_angle,
    brake_torque,
    steer_angle,
    mu_max,
    wow,
    wheel_mode,
    patch_mode_x,
    patch_mode_y
});

/// Outputs of the gear set.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GearOutputs {
    /// Total gear force at the CG, body axes (N) (`gear.force.x/y/z`).
    pub force: V3,
    /// Total gear moment about the CG, body axes (N·m) (`gear.moment.l/m/n`).
    pub moment: V3,
    /// Weight on wheels, any gear, debounced (`gear.wow`).
    pub wow: bool,
    /// Per-leg outputs, nose, left, right.
    pub legs: [LegOutputs; LEGS],
}

impl_snapshot!(GearOutputs {
    force,
    moment,
    wow,
    legs
});

/// Debounced boolean.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Debounce {
    /// Debounced state.
    pub state: bool,
    /// Time the raw signal has disagreed with the state (s).
    pub timer: f64,
}

impl_snapshot!(Debounce { state, timer });

impl Debounce {
    /// Update with the raw signal over `h`.
    pub fn update(&mut self, raw: bool, on_delay: f64, off_delay: f64, h: f64) -> bool {
        if raw == self.state {
            self.timer = 0.0;
        } else {
            self.timer += h;
            let limit = if raw { on_delay } else { off_delay };
            if self.timer >= limit - 1e-12 {
                self.state = raw;
                self.timer = 0.0;
            }
        }
        self.state
    }
}

/// Run-time state of one leg.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Leg {
    /// Strut and unsprung mass.
    pub strut: StrutState,
    /// Wheel and contact patch.
    pub wheel: Wheel,
    /// Brake.
    pub brake: Brake,
    /// Steering.
    pub steering: Steering,
    /// Weight-on-wheels debounce.
    pub wow: Debounce,
}

impl_snapshot!(Leg {
    strut,
    wheel,
    brake,
    steering,
    wow
});

/// The gear set: data, parameters and run-time state. Stepping does not allocate.
#[derive(Debug, Clone, PartialEq)]
pub struct GearSet {
    data: GearData,
    /// Runway condition (parameter).
    pub runway: RunwayCondition,
    /// Anti-skid model (parameter).
    pub anti_skid: AntiSkid,
    /// Take one step instead of the sub-steps while the gear is free in the air (see
    /// [`GearSet::step`]); off only to check that the shortcut changes nothing (FMU
    /// parameter `numerics.free_air_shortcut`).
    pub free_air_shortcut: bool,
    /// Take one step instead of the sub-steps while the aircraft is held at rest by its
    /// brakes (see `GearSet::held_at_rest`); off only to check what the shortcut changes
    /// (FMU parameter `numerics.rest_shortcut`).
    pub rest_shortcut: bool,
    legs: [Leg; LEGS],
    out: GearOutputs,
    time: f64,
    /// Sub-steps the last step took.
    substeps: usize,
}

impl snapshot::Snapshot for GearSet {
    fn save(&self, out: &mut Vec<u8>) {
        self.legs.save(out);
        self.out.save(out);
        self.time.save(out);
    }
    fn load(&mut self, input: &mut snapshot::Reader<'_>) -> Result<(), snapshot::SnapshotError> {
        self.legs.load(input)?;
        self.out.load(input)?;
        self.time.load(input)
    }
}

/// Unit vectors along and across a wheel's rolling direction in the runway plane (runway
/// frame): the horizontal direction of the body x axis `xb` (runway frame), turned right by the
/// steering angle `steer` (rad). No trigonometry for an unsteered wheel; a vertical body x axis
/// (no horizontal direction) counts as heading along the runway.
fn wheel_axes(xb: V3, steer: f64) -> (V3, V3) {
    let n = (xb[0] * xb[0] + xb[1] * xb[1]).sqrt();
    let (c0, s0) = if n > 1e-12 {
        (xb[0] / n, xb[1] / n)
    } else {
        (1.0, 0.0)
    };
    let (c, s) = if steer == 0.0 {
        (c0, s0)
    } else {
        let (sd, cd) = steer.sin_cos();
        (c0 * cd - s0 * sd, s0 * cd + c0 * sd)
    };
    ([c, s, 0.0], [-s, c, 0.0])
}

impl GearSet {
    /// A gear set with the given data on a dry runway, fully modulating anti-skid, all states at rest
    /// (struts extended, wheels still).
    pub fn new(data: GearData) -> Self {
        Self {
            data,
            runway: RunwayCondition::dry(),
            anti_skid: AntiSkid::FullyModulating,
            free_air_shortcut: true,
            rest_shortcut: true,
            legs: [Leg::default(); LEGS],
            out: GearOutputs::default(),
            time: 0.0,
            substeps: 0,
        }
    }

    /// The data the set was built from.
    pub fn data(&self) -> &GearData {
        &self.data
    }

    /// Outputs of the last step.
    pub fn outputs(&self) -> &GearOutputs {
        &self.out
    }

    /// Number of sub-steps the last step took (1 in free air and held at rest).
    pub fn last_substeps(&self) -> usize {
        self.substeps
    }

    /// Per-leg run-time state (read only).
    pub fn legs(&self) -> &[Leg; LEGS] {
        &self.legs
    }

    /// Time advanced so far (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Set the time advanced so far back to 0 (after an initial settling).
    pub fn reset_time(&mut self) {
        self.time = 0.0;
    }

    /// Set every wheel whose tyre touches the runway (normal force of the last step > 0) to free
    /// rolling at the ground speed implied by `kin`, ω = v_x/R_e with the effective rolling radius
    /// R_e of its last tyre deflection (rad/s, positive rolling forward). Use at initialisation of a
    /// rolling aircraft, e.g. a take-off or rejected take-off started at speed, after the gear has
    /// settled. Wheels in the air keep their spin (still, at initialisation): an aircraft started in
    /// flight touches down with still wheels and spins them up on the runway.
    pub fn spin_wheels_to(&mut self, kin: &Kinematics) {
        let c = Dcm::from_euler(kin.euler[0], kin.euler[1], kin.euler[2]);
        let vr = c.to_runway(kin.vel);
        let xb = c.to_runway([1.0, 0.0, 0.0]);
        for ((leg, d), lo) in self
            .legs
            .iter_mut()
            .zip(self.data.legs.iter())
            .zip(self.out.legs.iter())
        {
            if lo.normal_force > 0.0 {
                let (ex, _) = wheel_axes(xb, leg.steering.angle);
                let vx = dot(vr, ex);
                leg.wheel.omega = vx / d.tyre.rolling_radius(lo.tyre_deflection);
            }
        }
    }

    /// Advance by the communication step `dt` (s) with the inputs at the start of the step; returns the
    /// outputs at the end of the step. No allocation.
    pub fn step(&mut self, inputs: &GearInputs, dt: f64) -> &GearOutputs {
        if !dt.is_finite() || dt <= 0.0 || dt.is_nan() {
            return &self.out;
        }
        let substep = self.data.common.substep;
        // Free in the air: the sub-steps would only repeat the free state (A-stable strut
        // step at rest on its extension stop, wheels off the ground), so one step does it.
        // Held at rest by the brakes: the sub-steps would only refine a state that does not
        // move (see `held_at_rest`), so one step does it too.
        let one_step = (self.free_air_shortcut && self.free_in_air(inputs, dt))
            || (self.rest_shortcut && self.held_at_rest(inputs));
        let n = if one_step {
            1
        } else {
            ((dt / substep).ceil() as usize).max(1)
        };
        let h = dt / n as f64;
        let kin = inputs.kin;
        let mut euler = kin.euler;
        let mut pos = kin.pos;
        let commands = [0.0, inputs.brake_left, inputs.brake_right];
        let mut legs_out = self.out.legs;
        let curve = LongitudinalCurve::new(self.runway.shape());
        for _ in 0..n {
            // Extrapolate the airframe over the sub-step (end-of-sub-step values).
            let er = euler_rates(euler, kin.rates);
            euler = add(euler, scale(er, h));
            let c = Dcm::from_euler(euler[0], euler[1], euler[2]);
            pos = add(pos, scale(c.to_runway(kin.vel), h));
            for i in 0..LEGS {
                let slip = legs_out[i].slip;
                legs_out[i] = self.step_leg(i, inputs, commands[i], &c, pos, h, &curve, slip);
            }
        }
        if inputs.gear_down {
            for (i, lo) in legs_out.iter_mut().enumerate() {
                lo.strut_force = self.legs[i].strut.refresh_force(&self.data.legs[i].strut);
            }
        }
        // Totals at the CG.
        let mut force = [0.0; 3];
        let mut moment = [0.0; 3];
        let mut any = false;
        let c = Dcm::from_euler(euler[0], euler[1], euler[2]);
        for (i, lo) in legs_out.iter_mut().enumerate() {
            let d = &self.data.legs[i];
            let r = sub(d.position, kin.cg);
            let r_s = sub(r, [0.0, 0.0, self.legs[i].strut.s]);
            // contact point: tyre bottom moved up by the tyre deflection along the runway normal
            let r_c = add(r_s, c.to_body([0.0, 0.0, -lo.tyre_deflection]));
            force = add(force, lo.force);
            moment = add(moment, cross(r_c, lo.force));
            any |= lo.wow;
        }
        // Each leg is debounced already; the overall flag is their OR.
        let wow = any;
        self.out = GearOutputs {
            force,
            moment,
            wow,
            legs: legs_out,
        };
        self.time += dt;
        self.substeps = n;
        &self.out
    }

    /// True when the aircraft stands still on its wheels with both main brakes applied, so
    /// that sub-steps would only refine a state that does not move: the gear is down, every
    /// leg has weight on wheels, both brake commands are at least 0.99 (the parking brake),
    /// the CG moves slower than 1 mm/s and the body turns slower than 1 mrad/s, every wheel
    /// turns slower than 0.01 rad/s (under 6 mm/s at the rim) and every strut strokes slower
    /// than 1 mm/s (settled).
    /// Then the tyre patches are stuck, their relaxation is exact for any step, and the strut
    /// step is A-stable, so one step of the communication step's length gives the state the
    /// sub-steps give to within the settling that is left (in the mission: 1 N of 293 kN strut
    /// force, 3e-8 m of position after 850 s at the gate; `tests/rig.rs`,
    /// `rest_shortcut_leaves_the_parked_aircraft_unchanged`). A brake release, a push or a
    /// strut still settling ends it in the same step.
    fn held_at_rest(&self, inputs: &GearInputs) -> bool {
        let (v, w) = (inputs.kin.vel, inputs.kin.rates);
        inputs.gear_down
            && inputs.brake_left >= 0.99
            && inputs.brake_right >= 0.99
            && dot(v, v).sqrt() < 1e-3
            && dot(w, w).sqrt() < 1e-3
            && self
                .legs
                .iter()
                .all(|l| l.wheel.omega.abs() < 1e-2 && l.strut.v.abs() < 1e-3)
            && self.out.legs.iter().all(|l| l.wow)
    }

    /// True when no tyre can reach the runway during a step of `dt` from `inputs` and every
    /// strut rests on its extension stop (stroke rate below 0.1 mm/s): the gear is up, or each
    /// tyre bottom at full extension is higher above the runway than the CG's descent plus the
    /// leg's rotation speed over the step allow, with 0.5 m to spare.
    fn free_in_air(&self, inputs: &GearInputs, dt: f64) -> bool {
        if !inputs.gear_down {
            return true;
        }
        let kin = &inputs.kin;
        let c = Dcm::from_euler(kin.euler[0], kin.euler[1], kin.euler[2]);
        let sink = c.to_runway(kin.vel)[2].max(0.0);
        (0..LEGS).all(|i| {
            let r = sub(self.data.legs[i].position, kin.cg);
            let h0 = -add(kin.pos, c.to_runway(r))[2];
            let w = cross(kin.rates, r);
            let swing = dot(w, w).sqrt();
            self.legs[i].strut.v.abs() < 1e-4 && h0 > (sink + swing) * dt + 0.5
        })
    }

    #[allow(clippy::too_many_arguments)]
    /// One sub-step `h` of leg `i` (its data borrowed in place, not copied: a `LegData` is
    /// large and this runs per leg and sub-step). `prev_slip` is the leg's slip ratio at the
    /// end of the previous sub-step, which the slip controller samples.
    fn step_leg(
        &mut self,
        i: usize,
        inputs: &GearInputs,
        brake_cmd: f64,
        c: &Dcm,
        pos: V3,
        h: f64,
        curve: &LongitudinalCurve,
        prev_slip: f64,
    ) -> LegOutputs {
        let kin = &inputs.kin;
        let d = &self.data.legs[i];
        let cm = self.data.common;
        let runway = self.runway;
        let anti_skid = self.anti_skid;
        let leg = &mut self.legs[i];
        let steer = match &d.steering {
            Some(sp) => leg.steering.step(sp, inputs.steer_cmd, h),
            None => 0.0,
        };
        if !inputs.gear_down {
            leg.wheel.lift_off();
            // Retracting, the main wheels are braked (A320: braked automatically on gear retraction
            // [R]) and the nose wheels stopped in their bay [R: friction pad in the nose-wheel
            // well]; both stop within a second or so.
            let stop = match &d.brake {
                Some(bp) => bp.max_torque,
                None => NOSE_WELL_BRAKE_TORQUE,
            };
            leg.wheel.spin_down(&d.tyre, stop, h);
            leg.wow.update(false, cm.wow_on_delay, cm.wow_off_delay, h);
            leg.strut = StrutState::default();
            return LegOutputs {
                steer_angle: steer,
                wheel_speed: leg.wheel.omega,
                wheel_mode: Mode::Free,
                patch_mode_x: Mode::Free,
                patch_mode_y: Mode::Free,
                ..Default::default()
            };
        }
        let t = &d.tyre;
        let r = sub(d.position, kin.cg);
        let p0 = add(pos, c.to_runway(r));
        let v0 = c.to_runway(add(kin.vel, cross(kin.rates, r)));
        let n_t = f64::from(t.count);
        let load = TyreLoad {
            h0: -p0[2],
            h0_dot: -v0[2],
            cos_axis: c.0[2][2],
            stiffness: n_t * t.stiffness,
            damping: n_t * t.damping,
        };
        let (defl, _, fz) = leg.strut.step(&d.strut, &load, h);
        // contact-point velocity over the runway (stroke rate neglected in the horizontal)
        let r_s = sub(r, [0.0, 0.0, leg.strut.s]);
        let vr = c.to_runway(add(kin.vel, cross(kin.rates, r_s)));
        let (ex, ey) = wheel_axes(c.to_runway([1.0, 0.0, 0.0]), steer);
        let v_x = dot(vr, ex);
        let v_y = dot(vr, ey);
        let speed = (vr[0] * vr[0] + vr[1] * vr[1]).sqrt();
        let mu_max = runway.mu_max(speed, t.pressure);
        let re = t.rolling_radius(defl);
        let mu_roll = runway.rolling_resistance();
        let brake_torque = match &d.brake {
            Some(bp) => leg.brake.step(
                bp, anti_skid, brake_cmd, speed, prev_slip, mu_max, mu_roll, fz, re, h,
            ),
            None => 0.0,
        };
        let drag = n_t * runway.displacement_drag(speed, t.width, t.pressure);
        let po = leg.wheel.step(
            t,
            &PatchInput {
                v_x,
                v_y,
                f_z: fz,
                deflection: defl,
                mu_max,
                curve: *curve,
                mu_roll,
                brake_torque,
                drag: if fz > 0.0 { drag } else { 0.0 },
            },
            h,
        );
        let f_r = add(add(scale(ex, po.f_x), scale(ey, po.f_y)), [0.0, 0.0, -fz]);
        let wow = leg
            .wow
            .update(fz > cm.wow_threshold, cm.wow_on_delay, cm.wow_off_delay, h);
        LegOutputs {
            force: c.to_body(f_r),
            strut_deflection: leg.strut.s,
            strut_rate: leg.strut.v,
            strut_force: 0.0, // evaluated once after the sub-steps (`StrutState::refresh_force`)
            tyre_deflection: defl,
            normal_force: fz,
            wheel_speed: leg.wheel.omega,
            slip: if fz > 0.0 { po.slip } else { 0.0 },
            slip_angle: po.slip_angle,
            brake_torque,
            steer_angle: steer,
            mu_max,
            wow,
            wheel_mode: leg.wheel.lock.mode,
            patch_mode_x: leg.wheel.mode_x,
            patch_mode_y: leg.wheel.mode_y,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wheel axes are those of the heading atan2(x_E, x_N) plus the steering angle, unit and
    /// orthogonal, for any pitch and bank of the body x axis.
    #[test]
    fn wheel_axes_are_the_heading_plus_steering() {
        let cases: [(f64, f64); 5] = [(0.0, 0.0), (0.3, 0.1), (-2.9, -0.4), (1.6, 1.2), (3.1, 0.0)];
        for (psi, theta) in cases {
            let xb = [
                theta.cos() * psi.cos(),
                theta.cos() * psi.sin(),
                -theta.sin(),
            ];
            for steer in [0.0, 0.2, -1.3] {
                let (ex, ey) = wheel_axes(xb, steer);
                let a = psi + steer;
                let expect = [a.cos(), a.sin(), 0.0];
                for k in 0..3 {
                    assert!((ex[k] - expect[k]).abs() < 1e-14, "{psi} {theta} {steer}");
                }
                assert!((dot(ex, ex) - 1.0).abs() < 1e-15 && dot(ex, ey).abs() < 1e-15);
                assert!((ey[0] + a.sin()).abs() < 1e-14 && (ey[1] - a.cos()).abs() < 1e-14);
            }
        }
        let (ex, _) = wheel_axes([0.0, 0.0, -1.0], 0.0);
        assert_eq!(ex, [1.0, 0.0, 0.0], "vertical body axis");
    }
}
