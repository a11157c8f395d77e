//! Autopilot modes: taxi, automatic take-off, rejected take-off, ILS approach, flare,
//! retard, touchdown, de-rotation, rollout and braking.
//!
//! Each mode turns the trajectory reference and sensors into outer-loop demands
//! (pitch attitude, bank, throttle, brakes, steering); the inner loops of
//! [`crate::control_laws`] turn those into surface commands. Numbers default to the
//! A320-class figures of aircraft-data.md §6 and physics.md §7, §10.
#![forbid(unsafe_code)]

use crate::filters::{FirstOrder, Pi, RateLimiter, clamp, wrap_pi};
use crate::units::{DEG, FT, KT};
use snapshot::impl_snapshot;

/// Ground path tracking with nose-wheel steering and rudder (taxi, take-off roll,
/// rejected take-off, rollout), with speed-variable gains.
///
/// Guidance: desired heading `ψd = χpath − atan(y/L)`, look-ahead `L = max(30 m, 3 s·V)`.
/// Nose-wheel steering `δn = Kn(V)·wrap(ψd − ψ) − Kr·r`, with an authority that falls
/// from 70° at walking pace to 6° above 60 kt (tiller → pedal steering). Rudder
/// `δr = k(q̄)·(−Kψ·wrap(ψd − ψ) + Kr·r)`, effective as dynamic pressure builds up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundTrack {
    /// Nose-wheel heading gain at low speed (rad/rad).
    pub k_nws: f64,
    /// Rudder heading gain at the schedule's reference q̄ (rad/rad).
    pub k_rud: f64,
    /// Yaw-rate damping gain (rad per rad/s).
    pub k_r: f64,
}

impl Default for GroundTrack {
    fn default() -> Self {
        Self {
            k_nws: 2.0,
            k_rud: 2.0,
            k_r: 1.0,
        }
    }
}

impl GroundTrack {
    /// Heading (rad) the ground law steers for: the path course `chi` (rad) turned back
    /// towards the path by atan(y/L) for a cross-track `y` (m, right positive), with the
    /// look-ahead L = max(3·v, 30 m) at ground speed `v` (m/s).
    pub fn desired_heading(chi: f64, y: f64, v: f64) -> f64 {
        chi - (y / (3.0 * v).max(30.0)).atan()
    }

    /// `(steer, rudder)` in rad for cross-track `y` (m, right positive), path course
    /// `chi` (rad), heading `psi`, yaw rate `r`, ground speed `v` and schedule factor `k`.
    pub fn step(&self, y: f64, chi: f64, psi: f64, r: f64, v: f64, k: f64) -> (f64, f64) {
        let e = wrap_pi(Self::desired_heading(chi, y, v) - psi);
        // Speed-variable authority and gain of the nose wheel.
        let max_nws = if v < 5.0 {
            70.0 * DEG
        } else {
            (70.0 * DEG * 5.0 / v).max(6.0 * DEG)
        };
        let k_nws = self.k_nws * clamp(15.0 / v.max(15.0), 0.25, 1.0);
        let steer = clamp(k_nws * e - self.k_r * r, -max_nws, max_nws);
        let rudder = clamp(
            k * (-self.k_rud * e + self.k_r * r),
            -30.0 * DEG,
            30.0 * DEG,
        );
        (steer, rudder)
    }
}

/// Speed excess (m/s) over the taxi command that the brakes tolerate before they act: the
/// steady taxi speed error when idle thrust alone would accelerate the aircraft.
pub const TAXI_BRAKE_DEADBAND: f64 = 0.1;

/// Taxi speed control: throttle PI below the command, brake PI above it.
///
/// At taxi weights idle thrust exceeds the rolling resistance, so at idle the aircraft
/// speeds up; the brakes then hold the speed at `v_c + TAXI_BRAKE_DEADBAND` (m/s) with a PI
/// (its integrator finds the brake pressure that balances the idle-thrust excess). The
/// brakes act only while the throttle is at idle; they are released (and their integrator
/// cleared) as soon as the throttle PI asks for thrust, so the two never fight. Beyond the
/// deadband the throttle integrator is cleared (idle at once).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaxiSpeed {
    /// Throttle PI on the speed error (per m/s).
    pub thr: Pi,
    /// Brake PI on the speed excess beyond the deadband (brake fraction per m/s).
    pub brk: Pi,
}
impl_snapshot!(TaxiSpeed { thr, brk });

impl Default for TaxiSpeed {
    fn default() -> Self {
        Self {
            thr: Pi::new(0.04, 0.01, 0.0, 0.35),
            // With a brake authority of ≈ 3 m/s² per unit (65 t, 0.3·g of braking friction)
            // the loop s² + 3·(kp s + ki) has ωn ≈ 0.4 rad/s, ζ ≈ 0.6; at a third of that
            // authority still ζ ≈ 0.4.
            brk: Pi::new(0.15, 0.05, 0.0, 1.0),
        }
    }
}

impl TaxiSpeed {
    /// `(throttle, brake)` for speed command `v_c` and ground speed `v` (m/s). A command
    /// below 0.2 m/s stops the aircraft and holds it with the brakes.
    pub fn step(&mut self, v_c: f64, v: f64, dt: f64) -> (f64, f64) {
        let e = v_c - v;
        if v_c < 0.2 {
            self.thr.reset(0.0);
            self.brk.reset(0.0);
            return (
                0.0,
                if v < 0.5 {
                    1.0
                } else {
                    clamp(0.3 + 0.2 * v, 0.0, 1.0)
                },
            );
        }
        if e < -TAXI_BRAKE_DEADBAND {
            // Beyond the deadband thrust is not wanted: idle at once (a wound-up throttle
            // integrator would otherwise keep the brakes off for tens of seconds).
            self.thr.reset(0.0);
        }
        let thr = self.thr.step(e, 0.0, dt);
        let brake = if thr > 0.0 {
            self.brk.reset(0.0);
            0.0
        } else {
            self.brk.step(-e - TAXI_BRAKE_DEADBAND, 0.0, dt)
        };
        (thr, brake)
    }
}

/// Phase of the automatic take-off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TakeoffPhase {
    /// Accelerating on the runway.
    #[default]
    Roll,
    /// Rotating at VR towards the rotation attitude.
    Rotate,
    /// Airborne: speed-reference (SRS) climb-out at V2 + 10 kt.
    ClimbOut,
    /// Rejected take-off: idle, maximum braking, reverse, centreline kept.
    Rejected,
}
snapshot::impl_snapshot_enum!(TakeoffPhase {
    TakeoffPhase::Roll,
    TakeoffPhase::Rotate,
    TakeoffPhase::ClimbOut,
    TakeoffPhase::Rejected
});

/// Automatic take-off and rejected take-off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Takeoff {
    /// Rotation speed VR (m/s, CAS).
    pub vr: f64,
    /// Take-off safety speed V2 (m/s, CAS).
    pub v2: f64,
    /// Rotation attitude (rad).
    pub theta_rot: f64,
    /// Pitch rate during rotation (rad/s).
    pub rot_rate: f64,
    /// Current phase.
    pub phase: TakeoffPhase,
    /// Pitch command during rotation (rad).
    pub theta_cmd: RateLimiter,
    /// Throttle ramp to TOGA.
    pub thr: RateLimiter,
    /// SRS speed-on-pitch PI (rad per m/s).
    pub srs: Pi,
    /// Filtered brake command of the rejected take-off.
    pub rto_brake: FirstOrder,
    /// Filtered speed command of the rejected take-off (m/s).
    pub rto_speed: FirstOrder,
    /// Filtered reverser command.
    pub rto_reverse: FirstOrder,
}
impl_snapshot!(Takeoff {
    phase,
    theta_cmd,
    thr,
    srs,
    rto_brake,
    rto_speed,
    rto_reverse
});

impl Default for Takeoff {
    fn default() -> Self {
        // 70 t, CONF 1+F: VR ≈ 142 kt, V2 ≈ 147 kt (aircraft-data.md §6, [E]).
        let mut srs = Pi::new(-0.6 * DEG, -0.06 * DEG, 5.0 * DEG, 18.0 * DEG);
        srs.band = 5.0;
        Self {
            vr: 142.0 * KT,
            v2: 147.0 * KT,
            theta_rot: 15.0 * DEG,
            rot_rate: 3.0 * DEG,
            phase: TakeoffPhase::Roll,
            theta_cmd: RateLimiter::new(3.0 * DEG),
            thr: RateLimiter::new(0.25),
            srs,
            rto_brake: FirstOrder::new(0.5),
            rto_speed: FirstOrder::new(1.0),
            rto_reverse: FirstOrder::new(1.0),
        }
    }
}

/// Demands of the longitudinal take-off logic.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TakeoffDemand {
    /// Throttle 0..1.
    pub throttle: f64,
    /// Reverser deployment 0..1.
    pub reverse: f64,
    /// Brakes 0..1.
    pub brake: f64,
    /// Pitch-attitude command (rad); `None`: elevator neutral (nose wheel on ground).
    pub theta_c: Option<f64>,
    /// Spoiler (rad).
    pub spoiler: f64,
    /// Speed command reported as `V_cmd` (m/s).
    pub v_c: f64,
}

impl Takeoff {
    /// Reject the take-off (latched).
    pub fn reject(&mut self, gs: f64) {
        if self.phase != TakeoffPhase::Rejected {
            self.phase = TakeoffPhase::Rejected;
            self.rto_speed.reset(gs);
            self.rto_brake.reset(0.0);
            self.rto_reverse.reset(0.0);
        }
    }

    /// One step: `cas`, `gs` (m/s), `theta` (rad), `wow`.
    pub fn step(&mut self, cas: f64, gs: f64, theta: f64, wow: bool, dt: f64) -> TakeoffDemand {
        match self.phase {
            TakeoffPhase::Rejected => {
                let v_c = self.rto_speed.step(0.0, dt);
                let brake = self.rto_brake.step(1.0, dt);
                let rev = self.rto_reverse.step(if gs > 10.0 { 1.0 } else { 0.0 }, dt);
                self.thr.reset(0.0);
                TakeoffDemand {
                    throttle: 0.0,
                    reverse: rev,
                    brake,
                    theta_c: None,
                    spoiler: 40.0 * DEG,
                    v_c,
                }
            }
            TakeoffPhase::Roll => {
                let thr = self.thr.step(1.0, dt);
                self.theta_cmd.reset(theta);
                if cas >= self.vr {
                    self.phase = TakeoffPhase::Rotate;
                }
                TakeoffDemand {
                    throttle: thr,
                    brake: 0.0,
                    theta_c: None,
                    v_c: self.v2 + 10.0 * KT,
                    ..Default::default()
                }
            }
            TakeoffPhase::Rotate | TakeoffPhase::ClimbOut => {
                let thr = self.thr.step(1.0, dt);
                if self.phase == TakeoffPhase::Rotate && !wow {
                    self.phase = TakeoffPhase::ClimbOut;
                    self.srs.reset(self.theta_cmd.y.max(self.srs.min));
                }
                let v_c = self.v2 + 10.0 * KT;
                let theta_c = if self.phase == TakeoffPhase::Rotate {
                    // Tail-strike margin on the ground: at most 11.5° until lift-off.
                    self.theta_cmd.step(self.theta_rot.min(11.5 * DEG), dt)
                } else {
                    // SRS: too fast → pitch up (negative gains on v_c − cas).
                    let t = self.srs.step(v_c - cas, 0.0, dt);
                    self.theta_cmd.step(t, dt)
                };
                TakeoffDemand {
                    throttle: thr,
                    brake: 0.0,
                    theta_c: Some(theta_c),
                    v_c,
                    ..Default::default()
                }
            }
        }
    }
}

/// ILS approach: localizer and glide-slope capture and tracking, flare, retard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// Localizer captured (latched).
    pub loc_captured: bool,
    /// Glide slope captured (latched).
    pub gs_captured: bool,
    /// Flare engaged (latched).
    pub flare: bool,
    /// Retard engaged (latched).
    pub retard: bool,
    /// Flare engagement height (m).
    pub flare_height: f64,
    /// Retard height (m).
    pub retard_height: f64,
    /// Target touchdown sink rate (m/s, positive).
    pub td_sink: f64,
    /// Flare distance constant X_f (m), set at engagement.
    pub x_f: f64,
    /// Flare bias h_b (m, ≤ 0), set at engagement.
    pub h_b: f64,
    /// Flight-path angle at flare engagement (rad).
    pub gamma_engage: f64,
    /// Pitch attitude at flare engagement (rad).
    pub theta_engage: f64,
    /// Time since flare engagement (s).
    pub t_flare: f64,
    /// Flare path PI (γ error → θ correction).
    pub flare_pi: Pi,
    /// Retard throttle ramp.
    pub retard_ramp: RateLimiter,
    /// Localizer integral (m): the lateral offset integrated over
    /// [`LOC_INTEGRAL_TIME`], added to the offset the course command steers out.
    pub loc_integral: f64,
}
impl_snapshot!(Approach {
    loc_captured,
    gs_captured,
    flare,
    retard,
    x_f,
    h_b,
    gamma_engage,
    theta_engage,
    t_flare,
    flare_pi,
    retard_ramp,
    loc_integral
});

/// Integral time of the localizer loop (s). The loop steers the course onto the line
/// with χ_c = χ_rwy − atan((y + I)/L), L = 15·V, so ẏ ≈ −(V/L)(y + I) with İ = y/T_i:
/// s² + s/15 + 1/(15·T_i) = 0, critically damped at T_i = 60 s. Without it a steady
/// side force leaves a steady offset: the 0.05° bank that balances the lateral Coriolis
/// acceleration on a final at 50° N needs a 0.06° course error, 1.2 m at 70 m/s.
pub const LOC_INTEGRAL_TIME: f64 = 60.0;
/// The localizer integral runs only within this offset of the line (m), so a capture
/// from far out does not wind it up.
pub const LOC_INTEGRAL_BAND: f64 = 30.0;
/// Bound of the localizer integral (m of equivalent offset).
pub const LOC_INTEGRAL_MAX: f64 = 10.0;

impl Default for Approach {
    fn default() -> Self {
        Self {
            loc_captured: false,
            gs_captured: false,
            flare: false,
            retard: false,
            flare_height: 50.0 * FT,
            retard_height: 20.0 * FT,
            td_sink: 2.0 * FT,
            x_f: 300.0,
            h_b: -0.3,
            gamma_engage: -3.0 * DEG,
            theta_engage: 0.0,
            t_flare: 0.0,
            // Gains from a sweep of the autoland scenario (kp 0.3–2, ki 0.1–0.5): 0.5/0.2
            // lands at 0.4–0.8 m/s over kp 0.4–0.7 and ki 0.1–0.3; kp 1 floats and then
            // sinks at over 1 m/s.
            flare_pi: Pi::new(0.5, 0.2, -5.0 * DEG, 5.0 * DEG),
            retard_ramp: RateLimiter::new(1.0 / 3.0),
            loc_integral: 0.0,
        }
    }
}

impl Approach {
    /// Start a new approach: the run-time state as at the default, the configuration
    /// (flare and retard heights, touchdown sink rate) kept.
    pub fn restart(&mut self) {
        *self = Self {
            flare_height: self.flare_height,
            retard_height: self.retard_height,
            td_sink: self.td_sink,
            ..Self::default()
        };
    }

    /// Engage the variable-τ flare (physics.md §7.1–7.2) at height `h` (m) with sink
    /// rate `sink` (m/s, positive down) and ground speed `vg`.
    pub fn engage_flare(&mut self, h: f64, sink: f64, vg: f64, gamma: f64, theta: f64) {
        let tau = clamp(h / (sink - self.td_sink).max(0.5), 2.0, 8.0);
        self.h_b = -self.td_sink * tau;
        self.x_f = tau * vg.max(30.0);
        self.gamma_engage = gamma;
        self.theta_engage = theta;
        self.t_flare = 0.0;
        self.flare = true;
        self.flare_pi.reset(0.0);
    }

    /// Flare vertical-speed command (m/s, up positive): `ḣc = −(Vg/X_f)(h − h_b)`.
    pub fn flare_hdot(&self, h: f64, vg: f64) -> f64 {
        -(vg.max(30.0) / self.x_f) * (h - self.h_b)
    }

    /// Glide-slope path command (rad): `γc = −θgs − d_v/(V·T)`, T = 8 s, limited.
    pub fn glide_gamma(glide: f64, d_v: f64, v: f64) -> f64 {
        clamp(
            -glide - d_v / (v.max(30.0) * 8.0),
            -glide - 3.0 * DEG,
            -glide + 3.0 * DEG,
        )
    }
}

/// Landing: touchdown, de-rotation, rollout and braking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landing {
    /// Time since touchdown (s).
    pub t_td: f64,
    /// De-rotation pitch command.
    pub theta_cmd: RateLimiter,
    /// Nose wheel down.
    pub nose_down: bool,
    /// Autobrake PI on the deceleration error (brake 0..1 per m/s²).
    pub brake: Pi,
    /// Target deceleration (m/s², positive).
    pub decel: f64,
    /// Reversers deployed.
    pub reverse: bool,
    /// Throttle used in reverse.
    pub reverse_throttle: f64,
}
impl_snapshot!(Landing {
    t_td,
    theta_cmd,
    nose_down,
    brake,
    reverse
});

impl Default for Landing {
    fn default() -> Self {
        Self {
            t_td: 0.0,
            theta_cmd: RateLimiter::new(1.5 * DEG),
            nose_down: false,
            brake: Pi::new(0.15, 0.3, 0.0, 1.0),
            // Between A320 autobrake LO (1.7 m/s²) and MED (3.0 m/s²).
            decel: 2.0,
            reverse: false,
            reverse_throttle: 0.5,
        }
    }
}

/// Demands of the landing logic.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LandingDemand {
    /// Throttle 0..1.
    pub throttle: f64,
    /// Reverser deployment 0..1.
    pub reverse: f64,
    /// Brakes 0..1.
    pub brake: f64,
    /// Pitch command while de-rotating (rad); `None` once the nose wheel is down.
    pub theta_c: Option<f64>,
    /// Ground spoilers (rad).
    pub spoiler: f64,
}

impl Landing {
    /// Touchdown: start de-rotation from the current attitude.
    pub fn touchdown(&mut self, theta: f64) {
        self.t_td = 0.0;
        self.theta_cmd.reset(theta);
        self.nose_down = false;
        self.brake.reset(0.0);
        self.reverse = false;
    }

    /// One step: `gs` (m/s), `theta` (rad), measured deceleration `decel` (m/s², positive).
    pub fn step(&mut self, gs: f64, theta: f64, decel: f64, dt: f64) -> LandingDemand {
        self.t_td += dt;
        let theta_c = self.theta_cmd.step(-0.5 * DEG, dt);
        if theta < 0.5 * DEG || self.t_td > 10.0 {
            self.nose_down = true;
        }
        // Reversers: deploy after touchdown above 70 kt, stow below 70 kt.
        if self.t_td < 1.0 && gs > 70.0 * KT {
            self.reverse = true;
        }
        if gs < 70.0 * KT {
            self.reverse = false;
        }
        let brake = if self.nose_down && self.t_td > 2.0 {
            self.brake.step(self.decel - decel, 0.0, dt)
        } else {
            0.0
        };
        LandingDemand {
            throttle: if self.reverse {
                self.reverse_throttle
            } else {
                0.0
            },
            reverse: if self.reverse { 1.0 } else { 0.0 },
            brake,
            theta_c: if self.nose_down { None } else { Some(theta_c) },
            spoiler: 40.0 * DEG,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Taxi speed on a point mass: 65 t, idle thrust 3 kN above the rolling resistance
    /// (the city-pair taxi, where the throttle sat at idle), thrust 2 × 117.9 kN per unit
    /// throttle (CFM56-5B4, aircraft-data.md), brakes 0.3 g per unit. After the 60 s
    /// acceleration the speed stays within 0.15 m/s of the command, never more than
    /// 0.05 m/s below the deadband's `v_c + 0.1`, and does so for several commands.
    #[test]
    fn a_new_approach_starts_afresh_and_keeps_its_configuration() {
        let mut a = Approach {
            flare_height: 40.0 * FT,
            ..Approach::default()
        };
        a.loc_captured = true;
        a.gs_captured = true;
        a.flare = true;
        a.retard = true;
        a.t_flare = 3.0;
        a.loc_integral = 2.5;
        a.restart();
        let fresh = Approach {
            flare_height: 40.0 * FT,
            ..Approach::default()
        };
        assert_eq!(a, fresh);
    }

    #[test]
    fn taxi_speed_tracks_the_command_with_idle_thrust_excess() {
        let m = 65_000.0;
        let dt = 0.02;
        for v_c in [3.0, 8.5, 15.0] {
            for idle_excess in [1_000.0, 3_000.0, 6_000.0] {
                let mut c = TaxiSpeed::default();
                let mut v: f64 = 0.0;
                let mut sum = 0.0;
                let mut n = 0.0;
                let mut worst: f64 = 0.0;
                for k in 0..(240.0 / dt) as usize {
                    let (thr, brk) = c.step(v_c, v, dt);
                    let f = idle_excess + 235_800.0 * thr - 0.3 * m * 9.81 * brk;
                    v = (v + f / m * dt).max(0.0);
                    if k as f64 * dt > 120.0 {
                        let err = v - v_c;
                        worst = worst.max(err.abs());
                        sum += err;
                        n += 1.0;
                    }
                }
                let mean = sum / n;
                assert!(
                    worst < 0.15,
                    "v_c {v_c}, excess {idle_excess} N: worst {worst}"
                );
                assert!(
                    (mean - TAXI_BRAKE_DEADBAND).abs() < 0.05,
                    "v_c {v_c}, excess {idle_excess} N: mean {mean}"
                );
            }
        }
    }

    /// Without the idle-thrust excess (drag above idle thrust) the throttle PI holds the
    /// command without braking.
    #[test]
    fn taxi_speed_uses_thrust_not_brakes_when_idle_is_too_little() {
        let m = 65_000.0;
        let dt = 0.02;
        let mut c = TaxiSpeed::default();
        let mut v: f64 = 0.0;
        let mut brake_max: f64 = 0.0;
        for k in 0..(300.0 / dt) as usize {
            let (thr, brk) = c.step(8.0, v, dt);
            if k as f64 * dt > 150.0 {
                brake_max = brake_max.max(brk);
            }
            let f = -4_000.0 + 235_800.0 * thr - 0.3 * m * 9.81 * brk;
            v = (v + f / m * dt).max(0.0);
        }
        assert!((v - 8.0).abs() < 0.05, "{v}");
        assert_eq!(brake_max, 0.0);
    }

    #[test]
    fn flare_law_matches_reference_numbers() {
        // physics.md §7.1 example: h_f = 50 ft, 12.4 ft/s, 2 ft/s → τ = 4.8 s, h_b = −9.6 ft.
        let mut a = Approach::default();
        let vg = 140.0 * KT;
        a.engage_flare(50.0 * FT, 12.4 * FT, vg, -3.0 * DEG, 2.0 * DEG);
        assert!((a.x_f / vg - 4.81).abs() < 0.02, "{}", a.x_f / vg);
        assert!((a.h_b / FT + 9.6).abs() < 0.05);
        // Matching sink at engagement, touchdown sink at h = 0.
        assert!((a.flare_hdot(50.0 * FT, vg) + 12.4 * FT).abs() < 1e-6);
        assert!((a.flare_hdot(0.0, vg) + 2.0 * FT).abs() < 1e-6);
        // Variable τ: at lower ground speed the same height asks for less sink.
        assert!(a.flare_hdot(20.0 * FT, 0.8 * vg).abs() < a.flare_hdot(20.0 * FT, vg).abs());
    }

    #[test]
    fn rejected_takeoff_filters_commands() {
        let mut t = Takeoff::default();
        t.step(50.0, 50.0, 0.0, true, 0.02);
        t.reject(60.0);
        let d = t.step(60.0, 60.0, 0.0, true, 0.02);
        assert_eq!(d.throttle, 0.0);
        assert!(
            d.brake > 0.0 && d.brake < 0.1,
            "brakes are filtered: {}",
            d.brake
        );
        let mut last = d;
        for _ in 0..250 {
            last = t.step(40.0, 40.0, 0.0, true, 0.02);
        }
        assert!(last.brake > 0.99 && last.reverse > 0.99 && last.v_c < 1.0);
    }

    #[test]
    fn ground_track_steers_back_to_centreline() {
        let g = GroundTrack::default();
        // 5 m right of the centreline, heading along it: steer left; a left turn needs a
        // negative yawing moment, i.e. positive (trailing edge left) rudder.
        let (steer, rud) = g.step(5.0, 0.0, 0.0, 0.0, 10.0, 1.0);
        assert!(steer < 0.0);
        assert!(rud > 0.0);
        // Authority shrinks with speed.
        let (s_fast, _) = g.step(50.0, 0.0, 0.0, 0.0, 70.0, 1.0);
        assert!(s_fast.abs() <= 6.0 * DEG + 1e-12);
    }
}
