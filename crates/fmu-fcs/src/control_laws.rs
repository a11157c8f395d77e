//! Control laws: stabilisation inner loops and autopilot/autothrust outer loops.
//!
//! All blocks are discrete, advanced with the step `dt` (the FCS runs at
//! [`crate::FCS_RATE_HZ`]). Signs follow docs/interfaces.md: elevator, ailerons and
//! stabiliser positive trailing edge down, rudder positive trailing edge left (nose-left
//! yawing moment), bank positive right wing down, pitch positive nose up.
//!
//! Inner-loop gains are designed at a reference dynamic pressure
//! [`GainSchedule::q_ref`] (approach, 70 m/s at sea level) and scaled by
//! `q_ref / q̄`, clamped, so that the loop gain `M_δe·K` stays roughly constant over the
//! envelope ("gain scheduling by dynamic pressure"). Gains and how they were chosen
//! are listed in the crate README.
#![forbid(unsafe_code)]

use crate::filters::{Pi, RateLimiter, Washout, clamp, wrap_pi};
use crate::units::{DEG, G0};
use snapshot::impl_snapshot;

/// Dynamic-pressure gain schedule `k(q̄) = clamp(q_ref/q̄, min, max)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainSchedule {
    /// Design dynamic pressure (Pa).
    pub q_ref: f64,
    /// Smallest factor (high q̄).
    pub min: f64,
    /// Largest factor (low q̄).
    pub max: f64,
}

impl Default for GainSchedule {
    fn default() -> Self {
        // ½·1.225·70² ≈ 3000 Pa (approach); factor from 0.15 (q̄ = 20 kPa) to 3 (q̄ = 1 kPa).
        Self {
            q_ref: 3000.0,
            min: 0.15,
            max: 3.0,
        }
    }
}

impl GainSchedule {
    /// Gain factor at dynamic pressure `qbar` (Pa).
    pub fn factor(&self, qbar: f64) -> f64 {
        clamp(self.q_ref / qbar.max(1.0), self.min, self.max)
    }
}

/// Pitch-attitude hold: `δe = −k(q̄)·[Kθ(θc−θ) + Ki∫(θc−θ) − Kq q]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchLoop {
    /// Attitude gain (rad/rad) at `q_ref`.
    pub k_theta: f64,
    /// Rate gain (rad per rad/s) at `q_ref`.
    pub k_q: f64,
    /// PI on the attitude error (the integral trims the elevator).
    pub pi: Pi,
    /// Elevator travel, trailing edge up (negative) limit (rad).
    pub min: f64,
    /// Elevator travel, trailing edge down limit (rad).
    pub max: f64,
    /// Last elevator command (rad).
    pub out: f64,
}
impl_snapshot!(PitchLoop { pi, out });

impl Default for PitchLoop {
    fn default() -> Self {
        let mut pi = Pi::new(4.0, 0.8, -1.0, 1.0);
        pi.band = 1.0 * DEG;
        Self {
            k_theta: 4.0,
            // 4 rather than 2: with the TECS path loop around it, 2 left a ±3° pitch
            // limit cycle (period 4 s) on the approach of the four-FMU system.
            k_q: 4.0,
            pi,
            min: -30.0 * DEG,
            max: 17.0 * DEG,
            out: 0.0,
        }
    }
}

impl PitchLoop {
    /// Engage bumplessly with the current elevator `elev` at gain factor `k`.
    pub fn reset(&mut self, elev: f64, k: f64) {
        self.pi.min = -self.max / k;
        self.pi.max = -self.min / k;
        self.pi.reset(-elev / k);
        self.out = elev;
    }
    /// One step; `k` is the schedule factor. Returns the elevator command (rad).
    pub fn step(&mut self, theta_c: f64, theta: f64, q: f64, k: f64, dt: f64) -> f64 {
        self.pi.kp = self.k_theta;
        // Limits expressed in the un-scaled command u (δe = −k·u).
        self.pi.min = -self.max / k;
        self.pi.max = -self.min / k;
        let u = self.pi.step(theta_c - theta, -self.k_q * q, dt);
        self.out = clamp(-k * u, self.min, self.max);
        self.out
    }
}

/// Margin of the bank demand inside the bank limit (rad): the residual settling of the
/// roll loop stays below the limit.
pub const BANK_MARGIN: f64 = 0.5 * DEG;

/// Bank-command rate above which the roll integrator holds (rad/s). The bank ramps of a
/// course change run at 5 °/s; the slow bank corrections of the course loop (a few tenths
/// of a degree per second) keep the integrator trimming, so a steady roll asymmetry (an
/// aileron actuator runaway, force-fight use case) leaves no steady bank error.
pub const HOLD_RATE: f64 = 1.0 * DEG;

/// Roll-attitude hold: `δa = k(q̄)·[Kφ(φc−φ) + Ki∫(φc−φ) − Kp p]` (positive rolls right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollLoop {
    /// Roll-rate gain (rad per rad/s) at `q_ref`.
    pub k_p: f64,
    /// PI on the bank error.
    pub pi: Pi,
    /// Differential aileron limit (rad).
    pub limit: f64,
    /// Last differential aileron command (rad, positive: left TE down, right TE up).
    pub out: f64,
    /// Bank limit (rad): the bank demand is kept inside ±`phi_max` − `t_lead`·p while
    /// the aircraft rolls towards the limit (roll-rate-aware limiting, no overshoot of
    /// the limit by the stored roll rate).
    pub phi_max: f64,
    /// Lead time of the rate-aware bank limit (s).
    pub t_lead: f64,
}
impl_snapshot!(RollLoop { pi, out });

impl Default for RollLoop {
    fn default() -> Self {
        let mut pi = Pi::new(3.0, 0.6, -1.0, 1.0);
        pi.band = 2.0 * DEG;
        Self {
            k_p: 2.0,
            pi,
            limit: 25.0 * DEG,
            out: 0.0,
            phi_max: 45.0 * DEG,
            t_lead: 1.0,
        }
    }
}

impl RollLoop {
    /// One step at schedule factor `k`; `p_c` is the bank-rate feed-forward (rad/s,
    /// the slope of the rate-limited bank command). Returns the differential aileron (rad).
    pub fn step(&mut self, phi_c: f64, p_c: f64, phi: f64, p: f64, k: f64, dt: f64) -> f64 {
        self.pi.min = -self.limit / k;
        self.pi.max = self.limit / k;
        // The bank command is rate-limited upstream (course hold, modes). Near the bank
        // limit the demand is reduced by the roll rate towards it.
        let edge = self.phi_max - BANK_MARGIN;
        let hi = edge - self.t_lead * p.max(0.0);
        let lo = -edge - self.t_lead * p.min(0.0);
        let phi_c = if phi_c > hi {
            hi
        } else if phi_c < lo {
            lo
        } else {
            phi_c
        };
        // The integrator only trims steady bank errors (spiral mode, asymmetry): while the
        // bank command moves it holds, so the aileron that sustains the roll rate does
        // not wind it up and the bank does not overshoot the end of a bank ramp.
        let band = self.pi.band;
        if p_c.abs() > HOLD_RATE {
            self.pi.band = 0.0;
        }
        let u = self.pi.step(phi_c - phi, -self.k_p * (p - p_c), dt);
        self.pi.band = band;
        self.out = clamp(k * u, -self.limit, self.limit);
        self.out
    }
}

/// Course (track) hold: `φc = sat(Kχ(V)·wrap(χc − χ), ±φmax)`, rate-limited.
///
/// `Kχ = V/(g·τχ)` so that the linearised course loop `χ̇ = (g/V)φ` has the time
/// constant `τχ` at every speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CourseHold {
    /// Course-loop time constant (s).
    pub tau: f64,
    /// Bank limit (rad).
    pub phi_max: f64,
    /// Bank-command rate limiter (rad/s).
    pub rate: RateLimiter,
    /// Deceleration of the bank command towards the bank limit (rad/s²): the command
    /// rate towards ±φmax is at most √(2·a·(φmax − |φc|)), so the command arrives at
    /// the limit with zero rate and the roll loop does not overshoot it.
    pub decel: f64,
}
impl_snapshot!(CourseHold { rate });

impl Default for CourseHold {
    fn default() -> Self {
        Self {
            tau: 10.0,
            phi_max: 45.0 * DEG,
            rate: RateLimiter::new(5.0 * DEG),
            decel: 2.0 * DEG,
        }
    }
}

impl CourseHold {
    /// Bank command (rad) and its rate (rad/s) for course command `chi_c`, course
    /// `chi`, speed `v` (m/s).
    pub fn step(&mut self, chi_c: f64, chi: f64, v: f64, dt: f64) -> (f64, f64) {
        let k = clamp(v.max(20.0) / (G0 * self.tau), 0.3, 3.0);
        let phi_c = clamp(k * wrap_pi(chi_c - chi), -self.phi_max, self.phi_max);
        let prev = self.rate.y;
        // Soft arrival at the bank limit (roll-rate-aware limiting).
        let room = (self.phi_max - prev.abs()).max(0.0);
        let soft = (2.0 * self.decel * room).sqrt();
        let mut lim = RateLimiter {
            rise: self.rate.rise,
            fall: self.rate.fall,
            y: prev,
        };
        if prev >= 0.0 {
            lim.rise = lim.rise.min(soft);
        }
        if prev <= 0.0 {
            lim.fall = lim.fall.min(soft);
        }
        let y = lim.step(phi_c, dt);
        self.rate.y = y;
        (y, if dt > 0.0 { (y - prev) / dt } else { 0.0 })
    }
}

/// Yaw damper and turn coordination: `δr = k(q̄)·[Kr·washout(r − r_turn) − Kβ β]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YawDamper {
    /// Yaw-rate gain (rad rudder per rad/s) at `q_ref`.
    pub k_r: f64,
    /// Sideslip gain (rad rudder per rad) at `q_ref`.
    pub k_beta: f64,
    /// Washout on the yaw rate (τ = 2 s).
    pub washout: Washout,
    /// Rudder authority for the damper (rad).
    pub limit: f64,
    /// Last rudder command (rad).
    pub out: f64,
}
impl_snapshot!(YawDamper { washout, out });

impl Default for YawDamper {
    fn default() -> Self {
        Self {
            k_r: 1.5,
            k_beta: 1.0,
            washout: Washout::new(2.0),
            limit: 25.0 * DEG,
            out: 0.0,
        }
    }
}

impl YawDamper {
    /// One step. `r_turn = g·sinφ·cosθ/V` is the coordinated-turn yaw rate fed forward.
    pub fn step(&mut self, r: f64, r_turn: f64, beta: f64, beta_c: f64, k: f64, dt: f64) -> f64 {
        let r_hp = self.washout.step(r - r_turn, dt);
        self.out = clamp(
            k * (self.k_r * r_hp - self.k_beta * (beta - beta_c)),
            -self.limit,
            self.limit,
        );
        self.out
    }
}

/// Inputs of the Total Energy Control System.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TecsInput {
    /// Altitude command (m).
    pub h_c: f64,
    /// Altitude (m).
    pub h: f64,
    /// Vertical-speed feed-forward of the trajectory (m/s).
    pub h_dot_ff: f64,
    /// Vertical speed (m/s, up positive).
    pub h_dot: f64,
    /// Speed command (m/s).
    pub v_c: f64,
    /// Speed (m/s).
    pub v: f64,
    /// Acceleration feed-forward of the trajectory (m/s²).
    pub v_dot_ff: f64,
    /// Measured acceleration along the path (m/s²).
    pub v_dot: f64,
    /// Flight-path-angle override: if `Some`, the path command is this angle (rad)
    /// instead of the altitude loop (glide slope, flare).
    pub gamma_override: Option<f64>,
    /// Throttle-per-specific-energy-rate gain at this condition (≈ W/T_max(h)).
    pub k_throttle: f64,
}

/// Total Energy Control System (physics.md §10.1, Lambregts 1983).
///
/// Throttle controls the total specific energy rate `γ + V̇/g`; pitch controls its
/// distribution `γ − V̇/g`. When the throttle saturates in the direction the energy
/// error asks for (mission too demanding: idle in a steep descent, full thrust in a
/// steep climb), the pitch channel switches to speed priority and the path command is
/// left free, so the aircraft flies the best rate the engines allow at the commanded
/// speed (the graceful saturation of the paper's §5.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tecs {
    /// Altitude-error gain (1/s).
    pub k_h: f64,
    /// Speed-error gain (1/s).
    pub k_v: f64,
    /// Largest climb angle commanded (rad).
    pub gamma_max: f64,
    /// Largest descent angle magnitude commanded (rad).
    pub gamma_min: f64,
    /// Largest descent rate (m/s, positive).
    pub max_sink: f64,
    /// Largest climb rate (m/s).
    pub max_climb: f64,
    /// Largest commanded acceleration magnitude (m/s²).
    pub a_max: f64,
    /// Throttle PI on the total-energy-rate error (gains multiplied by `k_throttle`).
    pub thr: Pi,
    /// Throttle proportional gain K_TP (per rad).
    pub k_tp: f64,
    /// Throttle integral gain K_TI (1/s).
    pub k_ti: f64,
    /// Pitch PI on the energy-distribution error: output θ_c (rad).
    pub pitch: Pi,
    /// Idle throttle.
    pub idle: f64,
    /// Maximum throttle in this phase.
    pub max: f64,
    /// Speed priority active (throttle saturated).
    pub speed_priority: bool,
    /// Path command of the last step (rad).
    pub gamma_c: f64,
    /// Acceleration command of the last step (m/s²).
    pub v_dot_c: f64,
}
impl_snapshot!(Tecs {
    thr,
    pitch,
    speed_priority,
    gamma_c,
    v_dot_c
});

impl Default for Tecs {
    fn default() -> Self {
        Self {
            k_h: 0.15,
            k_v: 0.2,
            gamma_max: 12.0 * DEG,
            gamma_min: 8.0 * DEG,
            max_sink: 20.0,
            max_climb: 20.0,
            a_max: 0.08 * G0,
            thr: Pi::new(1.0, 0.4, 0.0, 1.0),
            k_tp: 1.0,
            k_ti: 0.4,
            // Energy-distribution gains: 1.0/0.4 coupled with the path lag (T_θ2 ≈ 1.5 s
            // at approach) into a pitch oscillation; 0.5/0.2 is well damped.
            pitch: Pi::new(0.5, 0.2, -10.0 * DEG, 20.0 * DEG),
            idle: 0.0,
            max: 1.0,
            speed_priority: false,
            gamma_c: 0.0,
            v_dot_c: 0.0,
        }
    }
}

/// Outputs of the TECS.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TecsOutput {
    /// Throttle 0..1.
    pub throttle: f64,
    /// Pitch-attitude command (rad).
    pub theta_c: f64,
}

impl Tecs {
    /// Engage with the current throttle and pitch (bumpless transfer).
    pub fn reset(&mut self, throttle: f64, theta: f64) {
        self.thr.min = self.idle;
        self.thr.max = self.max;
        self.thr.reset(throttle);
        self.pitch.reset(theta);
        self.speed_priority = false;
    }

    /// One step.
    pub fn step(&mut self, i: &TecsInput, dt: f64) -> TecsOutput {
        let v = i.v.max(30.0);
        // Outer loops.
        let gmax = self.gamma_max.min((self.max_climb / v).min(1.0).asin());
        let gmin = self.gamma_min.min((self.max_sink / v).min(1.0).asin());
        let gamma_c = match i.gamma_override {
            Some(g) => g,
            None => clamp((i.h_dot_ff + self.k_h * (i.h_c - i.h)) / v, -gmin, gmax),
        };
        let v_dot_c = clamp(
            i.v_dot_ff + self.k_v * (i.v_c - i.v),
            -self.a_max,
            self.a_max,
        );
        let gamma = clamp(i.h_dot / v, -1.0, 1.0).asin();
        let eg = gamma_c - gamma;
        let ev = (v_dot_c - i.v_dot) / G0;
        let e_total = eg + ev;
        // Throttle channel.
        self.thr.kp = self.k_tp * i.k_throttle;
        self.thr.ki = self.k_ti * i.k_throttle;
        self.thr.min = self.idle;
        self.thr.max = self.max;
        let throttle = self.thr.step(e_total, 0.0, dt);
        // Speed priority when the throttle is saturated in the demanded direction
        // (with a small hysteresis on the energy error).
        let at_idle = throttle <= self.idle + 1e-6;
        let at_max = throttle >= self.max - 1e-6;
        if (at_idle && e_total < -0.005) || (at_max && e_total > 0.005) {
            self.speed_priority = true;
        } else if (!at_idle && !at_max) || e_total.abs() < 0.001 {
            self.speed_priority = false;
        }
        let l_err = if self.speed_priority && i.gamma_override.is_none() {
            // Path free: all of the pitch channel holds speed.
            -2.0 * ev
        } else {
            eg - ev
        };
        let theta_c = self.pitch.step(l_err, 0.0, dt);
        self.gamma_c = gamma_c;
        self.v_dot_c = v_dot_c;
        TecsOutput { throttle, theta_c }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filters::FirstOrder;

    const DT: f64 = 0.02;

    /// A320-like longitudinal linear model at approach (V0 = 70 m/s, sea level, body axes):
    /// states u, w (m/s), q (rad/s), θ (rad). Derivatives are our own estimates with
    /// A320-like magnitudes (short period ≈ 1.2 rad/s, ζ ≈ 0.5; phugoid ≈ 0.2 rad/s).
    struct Longitudinal {
        x: [f64; 4],
    }
    impl Longitudinal {
        const V0: f64 = 70.0;
        fn step(&mut self, de: f64, dt: f64) {
            let [u, w, q, th] = self.x;
            let (xu, xw, zu, zw, mw, mq, zde, mde) =
                (-0.02, 0.1, -0.3, -0.7, -0.015, -0.6, -4.0, -1.5);
            let du = xu * u + xw * w - G0 * th;
            let dw = zu * u + zw * w + Self::V0 * q + zde * de;
            let dq = mw * w + mq * q + mde * de;
            let dth = q;
            // Explicit Euler with four substeps per FCS step is adequate here.
            let d = [du, dw, dq, dth];
            for (x, dx) in self.x.iter_mut().zip(d) {
                *x += dx * dt;
            }
        }
    }

    #[test]
    fn pitch_loop_on_short_period_phugoid() {
        let mut plant = Longitudinal { x: [0.0; 4] };
        let mut pl = PitchLoop::default();
        let k = GainSchedule::default().factor(3000.0);
        let cmd = 2.0 * DEG;
        let mut peak: f64 = 0.0;
        let mut t_settle = 0.0;
        let n = (120.0 / DT) as usize;
        for i in 0..n {
            let t = i as f64 * DT;
            let de = pl.step(cmd, plant.x[3], plant.x[2], k, DT);
            for _ in 0..4 {
                plant.step(de, DT / 4.0);
            }
            peak = peak.max(plant.x[3]);
            if (plant.x[3] - cmd).abs() > 0.05 * cmd {
                t_settle = t;
            }
        }
        let overshoot = (peak - cmd) / cmd;
        let ss = (plant.x[3] - cmd).abs();
        println!(
            "pitch: overshoot {:.1} %, 5 % settling {:.2} s, ss error {:.2e} deg",
            overshoot * 100.0,
            t_settle,
            ss / DEG
        );
        assert!(overshoot < 0.15, "overshoot {overshoot}");
        // 8.3 s with k_q = 4 (the rate damping the four-FMU approach needs); the tail is
        // the integrator trimming out the phugoid, not an oscillation (overshoot < 15 %).
        assert!(t_settle < 10.0, "settling {t_settle}");
        assert!(ss < 1e-3 * DEG, "steady-state error {ss}");
    }

    /// Roll subsidence + spiral: ṗ = Lp p + Lφ φ + Lδa δa, φ̇ = p, χ̇ = g tanφ / V.
    struct Lateral {
        p: f64,
        phi: f64,
        chi: f64,
        v: f64,
        lda: f64,
    }
    impl Lateral {
        fn step(&mut self, da: f64, dt: f64) {
            let (lp, lphi) = (-1.3, 0.013);
            self.p += (lp * self.p + lphi * self.phi + self.lda * da) * dt;
            self.phi += self.p * dt;
            self.chi += G0 * self.phi.tan() / self.v * dt;
        }
    }

    #[test]
    fn roll_loop_holds_bank_with_zero_error() {
        let mut plant = Lateral {
            p: 0.0,
            phi: 0.0,
            chi: 0.0,
            v: 70.0,
            lda: 1.0,
        };
        let mut rl = RollLoop::default();
        let cmd = 30.0 * DEG;
        let mut peak: f64 = 0.0;
        let mut t_settle = 0.0;
        for i in 0..(40.0 / DT) as usize {
            let da = rl.step(cmd, 0.0, plant.phi, plant.p, 1.0, DT);
            plant.step(da, DT);
            peak = peak.max(plant.phi);
            if (plant.phi - cmd).abs() > 0.05 * cmd {
                t_settle = i as f64 * DT;
            }
        }
        let ss = (plant.phi - cmd).abs();
        println!(
            "roll: overshoot {:.2} %, settling {:.2} s, ss {:.2e} deg",
            (peak - cmd) / cmd * 100.0,
            t_settle,
            ss / DEG
        );
        assert!((peak - cmd) / cmd < 0.05);
        assert!(t_settle < 8.0, "{t_settle}");
        assert!(ss < 1e-3 * DEG);
    }

    #[test]
    fn course_change_45_deg_with_bank_limit() {
        let v = 200.0;
        let qbar = 0.5 * 0.38 * v * v;
        // Aileron effectiveness grows with dynamic pressure.
        let mut plant = Lateral {
            p: 0.0,
            phi: 0.0,
            chi: 0.0,
            v,
            lda: qbar / 3000.0,
        };
        let mut ch = CourseHold::default();
        let mut rl = RollLoop::default();
        let cmd = 45.0 * DEG;
        let mut max_phi: f64 = 0.0;
        let mut max_chi: f64 = 0.0;
        let mut t_settle = 0.0;
        let k = GainSchedule::default().factor(qbar);
        for i in 0..(150.0 / DT) as usize {
            let (phi_c, p_c) = ch.step(cmd, plant.chi, v, DT);
            let da = rl.step(phi_c, p_c, plant.phi, plant.p, k, DT);
            plant.step(da, DT);
            max_phi = max_phi.max(plant.phi.abs());
            max_chi = max_chi.max(plant.chi);
            if (plant.chi - cmd).abs() > 1.0 * DEG {
                t_settle = i as f64 * DT;
            }
        }
        println!(
            "course 45°: max bank {:.3}°, course overshoot {:.2}°, settle(1°) {:.1} s, final err {:.3}°",
            max_phi / DEG,
            (max_chi - cmd) / DEG,
            t_settle,
            (plant.chi - cmd) / DEG
        );
        // The command is limited to ±45° and arrives there with zero rate: the bank stays inside.
        assert!(max_phi <= 45.0 * DEG, "max bank {}", max_phi / DEG);
        assert!(max_chi - cmd < 3.0 * DEG);
        assert!(t_settle < 90.0);
        assert!((plant.chi - cmd).abs() < 0.05 * DEG);
    }

    /// Point-mass energy model: V̇ = (T − D)/m − g sinγ, γ̇ = (θ − α0 − γ)/τγ, ḣ = V sinγ,
    /// thrust with a first-order spool lag. A320-like: 65 t, 2 × 118 kN × lapse 0.45 (≈ FL100).
    struct PointMass {
        v: f64,
        gamma: f64,
        h: f64,
        spool: FirstOrder,
        theta_lag: FirstOrder,
        v_dot: f64,
    }
    impl PointMass {
        const M: f64 = 65_000.0;
        const TMAX: f64 = 2.0 * 118_000.0 * 0.45;
        fn drag(v: f64) -> f64 {
            // D = q S (CD0 + k CL²) at ρ = 0.9 kg/m³, S = 122.6 m².
            let q = 0.5 * 0.9 * v * v;
            let cl = Self::M * G0 / (q * 122.6);
            q * 122.6 * (0.018 + 0.039 * cl * cl)
        }
        fn step(&mut self, throttle: f64, theta_c: f64, dt: f64) {
            let t = self.spool.step(throttle, dt) * Self::TMAX;
            let theta = self.theta_lag.step(theta_c, dt); // closed pitch loop ≈ 0.5 s lag
            let alpha0 = 3.0 * DEG;
            self.v_dot = (t - Self::drag(self.v)) / Self::M - G0 * self.gamma.sin();
            self.v += self.v_dot * dt;
            self.gamma += (theta - alpha0 - self.gamma) / 1.5 * dt;
            self.h += self.v * self.gamma.sin() * dt;
        }
    }

    fn trim_point_mass(v: f64) -> (PointMass, f64) {
        let thr = PointMass::drag(v) / PointMass::TMAX;
        let mut spool = FirstOrder::new(1.5);
        spool.reset(thr);
        let mut lag = FirstOrder::new(0.5);
        lag.reset(3.0 * DEG);
        (
            PointMass {
                v,
                gamma: 0.0,
                h: 3000.0,
                spool,
                theta_lag: lag,
                v_dot: 0.0,
            },
            thr,
        )
    }

    fn run_tecs(dh: f64, seconds: f64) -> (Vec<(f64, f64, f64, f64)>, Tecs) {
        let v0 = 130.0;
        let (mut pm, thr0) = trim_point_mass(v0);
        let mut tecs = Tecs::default();
        tecs.reset(thr0, 3.0 * DEG);
        let mut log = Vec::new();
        for i in 0..(seconds / DT) as usize {
            let inp = TecsInput {
                h_c: 3000.0 + dh,
                h: pm.h,
                h_dot: pm.v * pm.gamma.sin(),
                v_c: v0,
                v: pm.v,
                v_dot: pm.v_dot,
                k_throttle: PointMass::M * G0 / PointMass::TMAX,
                ..Default::default()
            };
            let out = tecs.step(&inp, DT);
            pm.step(out.throttle, out.theta_c, DT);
            log.push((i as f64 * DT, pm.h, pm.v, out.throttle));
        }
        (log, tecs)
    }

    #[test]
    fn tecs_altitude_step_settles_without_speed_error() {
        let dh = 100.0;
        let (log, _) = run_tecs(dh, 150.0);
        let peak = log.iter().map(|x| x.1).fold(f64::MIN, f64::max) - 3000.0;
        let dv = log.iter().map(|x| (x.2 - 130.0).abs()).fold(0.0, f64::max);
        let t_settle = log
            .iter()
            .filter(|x| (x.1 - 3000.0 - dh).abs() > 0.05 * dh)
            .map(|x| x.0)
            .fold(0.0, f64::max);
        let last = log.last().unwrap();
        println!(
            "TECS +100 m: overshoot {:.1} %, 5 % settling {:.1} s, peak speed error {:.2} m/s, final errors {:.3} m / {:.4} m/s",
            (peak - dh) / dh * 100.0,
            t_settle,
            dv,
            last.1 - 3000.0 - dh,
            last.2 - 130.0
        );
        assert!((peak - dh) / dh < 0.10);
        assert!(t_settle < 40.0);
        assert!(dv < 2.0);
        assert!((last.1 - 3000.0 - dh).abs() < 0.1);
        assert!((last.2 - 130.0).abs() < 0.02);
    }

    #[test]
    fn tecs_saturates_gracefully_and_recovers() {
        // 1500 m climb: full thrust, speed priority; then recovery without wind-up.
        let dh = 1500.0;
        let (log, tecs) = run_tecs(dh, 400.0);
        let sat_time = log.iter().filter(|x| x.3 >= 0.999).count() as f64 * DT;
        let dv = log.iter().map(|x| (x.2 - 130.0).abs()).fold(0.0, f64::max);
        let peak = log.iter().map(|x| x.1).fold(f64::MIN, f64::max) - 3000.0;
        let t_unsat = log
            .iter()
            .filter(|x| x.3 >= 0.999)
            .map(|x| x.0)
            .fold(0.0, f64::max);
        let last = log.last().unwrap();
        println!(
            "TECS +1500 m: throttle saturated {:.1} s (until {:.1} s), peak speed error {:.2} m/s, overshoot {:.1} m, final {:.3} m / {:.4} m/s",
            sat_time,
            t_unsat,
            dv,
            peak - dh,
            last.1 - 3000.0 - dh,
            last.2 - 130.0
        );
        assert!(sat_time > 10.0, "the test must saturate the throttle");
        assert!(dv < 3.0, "speed held while saturated: {dv}");
        assert!(peak - dh < 0.05 * dh, "wind-up overshoot {peak}");
        assert!((last.1 - 3000.0 - dh).abs() < 0.5);
        assert!((last.2 - 130.0).abs() < 0.05);
        assert!(!tecs.speed_priority);
    }

    #[test]
    fn yaw_damper_passes_steady_turn() {
        let mut yd = YawDamper::default();
        let mut out = 0.0;
        for _ in 0..1000 {
            out = yd.step(0.05, 0.0, 0.0, 0.0, 1.0, DT);
        }
        assert!(out.abs() < 1e-4, "washout removes the steady yaw rate");
        let mut yd = YawDamper::default();
        let first = yd.step(0.05, 0.0, 0.0, 0.0, 1.0, DT);
        assert!(
            first > 0.0,
            "positive r gives TE-left rudder (nose-left moment)"
        );
    }
}
