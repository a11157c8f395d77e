//! The flight control system: sensors in, commands out, one call per step.
#![forbid(unsafe_code)]

use crate::control_laws::{
    CourseHold, GainSchedule, PitchLoop, RollLoop, Tecs, TecsInput, YawDamper,
};
use crate::filters::{FirstOrder, RateLimiter, clamp, wrap_pi};
use crate::flight_state::{FlightState, StateInputs, StateMachine, Thresholds};
use crate::mission::Mission;
use crate::modes::{
    Approach, GroundTrack, LOC_INTEGRAL_BAND, LOC_INTEGRAL_MAX, LOC_INTEGRAL_TIME, Landing,
    Takeoff, TakeoffPhase, TaxiSpeed,
};
use crate::nav::{self, LatLon};
use crate::trajectory::{Reference, Tracker, Trajectory};
use crate::units::{DEG, FT, G0, KT, RHO0};
use snapshot::{Reader, Snapshot, SnapshotError, impl_snapshot, impl_snapshot_enum};
use std::sync::Arc;

/// Sensor inputs (docs/interfaces.md "Airframe and LandingGear → FlightControl"), SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sensors {
    /// `air.tas` true airspeed (m/s).
    pub tas: f64,
    /// `air.cas` calibrated airspeed (m/s).
    pub cas: f64,
    /// `air.mach` Mach number.
    pub mach: f64,
    /// `air.alpha` angle of attack (rad).
    pub alpha: f64,
    /// `air.beta` sideslip (rad).
    pub beta: f64,
    /// `air.h_pressure` pressure altitude (m).
    pub h_pressure: f64,
    /// `imu.p` roll rate (rad/s).
    pub p: f64,
    /// `imu.q` pitch rate (rad/s).
    pub q: f64,
    /// `imu.r` yaw rate (rad/s).
    pub r: f64,
    /// `imu.ax` specific force, body x (m/s²).
    pub ax: f64,
    /// `imu.ay` specific force, body y (m/s²).
    pub ay: f64,
    /// `imu.az` specific force, body z (m/s²).
    pub az: f64,
    /// `att.phi` bank (rad).
    pub phi: f64,
    /// `att.theta` pitch (rad).
    pub theta: f64,
    /// `att.psi` true heading (rad).
    pub psi: f64,
    /// `nav.lat` geodetic latitude (rad).
    pub lat: f64,
    /// `nav.lon` longitude (rad).
    pub lon: f64,
    /// `nav.h` altitude above the ellipsoid (m).
    pub h: f64,
    /// `nav.vn` north velocity (m/s).
    pub vn: f64,
    /// `nav.ve` east velocity (m/s).
    pub ve: f64,
    /// `nav.vd` down velocity (m/s).
    pub vd: f64,
    /// `nav.gs` ground speed (m/s).
    pub gs: f64,
    /// `nav.track` track over ground (rad).
    pub track: f64,
    /// `radio.alt` height above the runway (m).
    pub radio_alt: f64,
    /// `ils.loc_dev` localizer deviation (rad, + aircraft right of the course).
    pub loc_dev: f64,
    /// `ils.gs_dev` glide-slope deviation (rad, + aircraft above the path).
    pub gs_dev: f64,
    /// `ils.valid` both ILS signals valid.
    pub ils_valid: bool,
    /// `gear.wow` weight on wheels.
    pub wow: bool,
    /// `trim.elevator`: elevator of the airframe's initial trim (rad), added to every
    /// elevator command (0 when the airframe starts on the ground or takes relative inputs).
    pub trim_elevator: f64,
    /// `trim.throttle`: throttle of the airframe's initial trim (0..1), the initial
    /// autothrust throttle when the FCS starts in flight.
    pub trim_throttle: f64,
}

/// Commands (docs/interfaces.md: FlightControl → Actuators, Airframe, LandingGear).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Commands {
    /// `cmd.elevator` (rad, TE down +).
    pub elevator: f64,
    /// `cmd.stabilizer` (rad, TE down + = nose-down trim).
    pub stabilizer: f64,
    /// `cmd.aileron.left` (rad, TE down +).
    pub aileron_left: f64,
    /// `cmd.aileron.right` (rad, TE down +).
    pub aileron_right: f64,
    /// `cmd.rudder` (rad, TE left +).
    pub rudder: f64,
    /// `cmd.spoiler` (rad, up +).
    pub spoiler: f64,
    /// `cmd.flap` (rad).
    pub flap: f64,
    /// `eng[1].throttle`, `eng[2].throttle` (0..1).
    pub throttle: [f64; 2],
    /// `eng[1].reverse`, `eng[2].reverse` (0..1).
    pub reverse: [f64; 2],
    /// `brake.left` (0..1).
    pub brake_left: f64,
    /// `brake.right` (0..1).
    pub brake_right: f64,
    /// `steer.cmd` nose-wheel angle (rad, + turns right).
    pub steer: f64,
    /// `gear.down`.
    pub gear_down: bool,
}
impl_snapshot!(Commands {
    elevator,
    stabilizer,
    aileron_left,
    aileron_right,
    rudder,
    spoiler,
    flap,
    throttle,
    reverse,
    brake_left,
    brake_right,
    steer,
    gear_down
});

/// Guidance outputs for monitoring (the FMS commands of paper §4.2 and the attitude demands).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Guidance {
    /// Altitude command above mean sea level (m).
    pub h_cmd: f64,
    /// Flight-path-angle command (rad).
    pub gamma_cmd: f64,
    /// Speed command (m/s).
    pub v_cmd: f64,
    /// Course command (rad).
    pub chi_cmd: f64,
    /// Sideslip command (rad).
    pub beta_cmd: f64,
    /// Pitch-attitude demand (rad).
    pub theta_cmd: f64,
    /// Bank demand (rad).
    pub phi_cmd: f64,
    /// Reference time on the plan (s).
    pub t_ref: f64,
    /// Along-track distance from the departure point (m).
    pub along_track: f64,
    /// Cross-track distance, right positive (m).
    pub cross_track: f64,
    /// Distance to the destination threshold along the track (m).
    pub dist_to_threshold: f64,
}
impl_snapshot!(Guidance {
    h_cmd,
    gamma_cmd,
    v_cmd,
    chi_cmd,
    beta_cmd,
    theta_cmd,
    phi_cmd,
    t_ref,
    along_track,
    cross_track,
    dist_to_threshold
});

/// Operating mode of the FCS (FMI parameter `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FcsMode {
    /// Fly the mission.
    #[default]
    Mission = 1,
    /// Reject the take-off when the ground speed passes the decision speed.
    RejectedTakeoff = 2,
    /// Cruise test manoeuvre: hold the initial altitude, speed and course (state CR), and
    /// change the course by `turn_angle` at `turn_time` (use cases cruise-turn, force-fight).
    CourseChange = 3,
}
impl_snapshot_enum!(FcsMode {
    FcsMode::Mission,
    FcsMode::RejectedTakeoff,
    FcsMode::CourseChange
});

/// Parameters of the FCS (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FcsParams {
    /// Operating mode.
    pub mode: FcsMode,
    /// Decision speed of the rejected take-off, ground speed (m/s).
    pub decision_speed: f64,
    /// Rotation speed VR (m/s CAS).
    pub vr: f64,
    /// V2 (m/s CAS).
    pub v2: f64,
    /// Final approach speed (m/s CAS).
    pub v_app: f64,
    /// Weight-to-maximum-thrust ratio at sea level (throttle gain of the TECS).
    pub weight_to_thrust: f64,
    /// Bank limit of the lateral autopilot (rad).
    pub phi_max: f64,
    /// Take-off flap (rad).
    pub flap_takeoff: f64,
    /// Landing flap (rad).
    pub flap_landing: f64,
    /// Mode CourseChange: time of the course change after the start (s).
    pub turn_time: f64,
    /// Mode CourseChange: course change (rad, positive to the right).
    pub turn_angle: f64,
    /// Taxi in after the landing as planned (the mission's last Taxi segment); false: stop
    /// on the runway after the landing roll and finish there.
    pub taxi_in: bool,
}

impl Default for FcsParams {
    fn default() -> Self {
        Self {
            mode: FcsMode::Mission,
            // The paper's RTO matches an abort at ≈ 95–100 kt (aircraft-data.md §6).
            decision_speed: 100.0 * KT,
            vr: 142.0 * KT,
            v2: 147.0 * KT,
            v_app: 137.0 * KT,
            weight_to_thrust: 2.7,
            phi_max: 45.0 * DEG,
            flap_takeoff: 10.0 * DEG,
            // CeRAS CSR-01 mission: landing flap 30° (aircraft-data.md, CeRAS); also the
            // last flap breakpoint of the A320 aero tables, which held 35° at 30° anyway.
            flap_landing: 30.0 * DEG,
            turn_time: 50.0,
            turn_angle: 45.0 * DEG,
            taxi_in: true,
        }
    }
}

/// Highest calibrated airspeed the reference asks for: VMO 350 kt (aircraft-data.md,
/// OpenAP A320 envelope) less a 10 kt margin (m/s).
const V_MAX_CAS: f64 = 340.0 * KT;
/// Calibrated airspeed limit below FL100, 250 kt (physics.md §10.3; 14 CFR 91.117 and the
/// ICAO Annex 11 airspace classes D–G) (m/s).
const V_FL100_CAS: f64 = 250.0 * KT;
/// FL100 as a pressure altitude (m), and the band above it over which the limit blends
/// from 250 kt to [`V_MAX_CAS`] so that the aircraft slows down before it reaches FL100.
const H_FL100: f64 = 10_000.0 * FT;
const H_FL100_BAND: f64 = 4_000.0 * FT;
/// Deceleration the approach speed schedule plans with (m/s²): about half of what an
/// A320-class aircraft achieves at idle in level flight, so that it is flyable on a
/// descending path with the speed brakes.
const APP_DECEL: f64 = 0.25;
/// Distance before the threshold by which the schedule reaches V_app (m): stabilised by
/// 1 000 ft AAL (physics.md §10.3), 5.8 km on a 3° path, plus margin.
const APP_STAB_DIST: f64 = 8_000.0;
/// Largest in-flight speed-brake deflection (rad), and the specific-energy excess over
/// the reference (m) at which it starts to open and the band over which it opens fully
/// once the thrust is at idle.
const SPEEDBRAKE_MAX: f64 = 20.0 * DEG;
const SPEEDBRAKE_START: f64 = 20.0;
const SPEEDBRAKE_BAND: f64 = 100.0;

/// Calibrated-airspeed limit of the reference (m/s) at pressure altitude `h_p` (m) and
/// along-track distance `dist_thr` (m) to the threshold: the smallest of VMO less a margin,
/// 250 kt below FL100 (blended over the band above it), and the approach deceleration
/// schedule `√(V_app² + 2·a·(d − d_stab))` that reaches `v_app` at [`APP_STAB_DIST`].
pub fn cas_limit(h_p: f64, dist_thr: f64, v_app: f64) -> f64 {
    let w = ((h_p - H_FL100) / H_FL100_BAND).clamp(0.0, 1.0);
    let en_route = V_FL100_CAS + w * (V_MAX_CAS - V_FL100_CAS);
    let d = (dist_thr - APP_STAB_DIST).max(0.0);
    en_route.min((v_app * v_app + 2.0 * APP_DECEL * d).sqrt())
}

/// Decrab before touchdown (physics.md §10.2 "Decrab before touchdown: rudder to align
/// heading with runway, roll into wind to hold centre line (≈ from 30 ft)", §10.3 FLARE):
/// radio height (m) below which it acts once the glide slope has been captured, the time
/// (s) over which it fades in, the bank (rad) the ailerons may hold into the wind
/// (wings about level: a few degrees hold the centreline against the side force of the
/// sideslip), the rudder gains on the heading error (rad/rad, rad/(rad·s)) and the yaw
/// rate (rad per rad/s) at the schedule's reference q̄ (the integral takes up the
/// weathercock moment of the sideslip, ≈ the crab angle), the limit of that integral
/// (rad), and the natural frequency (rad/s, critically damped) of the lateral-position
/// loop that sets the bank.
pub const DECRAB_HEIGHT: f64 = 30.0 * FT;
/// Band (m) above [`DECRAB_HEIGHT`] in which an engaged decrab stays engaged: 20 ft [E].
pub const DECRAB_HYSTERESIS: f64 = 20.0 * FT;
const DECRAB_FADE: f64 = 1.0;
const DECRAB_BANK: f64 = 5.0 * DEG;
const DECRAB_K_PSI: f64 = 2.0;
const DECRAB_K_I: f64 = 0.4;
const DECRAB_K_R: f64 = 3.0;
const DECRAB_I_MAX: f64 = 20.0 * DEG;
const DECRAB_OMEGA_Y: f64 = 0.35;
/// Decrab: gain (1/s) and limit (rad) of the integral of the bank error added to the roll
/// loop's demand. The roll loop's own integral (±2° of error) cannot hold a bank against
/// the dihedral rolling moment of the sideslip the decrab sets up (8–9° at 10 m/s).
const DECRAB_K_PHI_I: f64 = 0.5;
const DECRAB_PHI_I_MAX: f64 = 3.0 * DEG;

/// Taxi-in: distance before the runway end at which the aircraft stops (m), and the
/// deceleration the approach to that point plans with (m/s²).
const TAXI_END_MARGIN: f64 = 150.0;
const TAXI_DECEL: f64 = 0.5;

/// Run-time state of the FCS (everything that a snapshot must restore).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FcsState {
    /// Time since start (s).
    pub time: f64,
    /// Whether the first step has run.
    pub started: bool,
    /// Trajectory follower.
    pub tracker: Tracker,
    /// Flight-phase machine.
    pub sm: StateMachine,
    /// Pitch loop.
    pub pitch: PitchLoop,
    /// Roll loop.
    pub roll: RollLoop,
    /// Course hold.
    pub course: CourseHold,
    /// Yaw damper.
    pub yd: YawDamper,
    /// TECS.
    pub tecs: Tecs,
    /// Taxi speed.
    pub taxi: TaxiSpeed,
    /// Take-off.
    pub takeoff: Takeoff,
    /// Approach.
    pub approach: Approach,
    /// Landing.
    pub landing: Landing,
    /// Pitch-command smoothing (mode transitions).
    pub theta_smooth: RateLimiter,
    /// Flap command rate limit.
    pub flap: RateLimiter,
    /// Speed derivative filter.
    pub vdot: FirstOrder,
    /// Previous TAS (m/s).
    pub tas_prev: f64,
    /// Rejected take-off active.
    pub rto: bool,
    /// Previous state (for entry actions).
    pub prev_state: FlightState,
    /// Last commands.
    pub cmd: Commands,
    /// Last guidance outputs.
    pub guidance: Guidance,
    /// Mode CourseChange: altitude (m), speed (m/s) and course (rad) held, taken at the
    /// first tick.
    pub hold: [f64; 3],
    /// Approach: the true airspeed at the entry into AP (m/s, at least the TAS of V_app); the approach speed
    /// command never exceeds it, so an approach entered slow does not accelerate.
    pub ap_v_max: f64,
    /// Approach: the altitude at the entry into AP (m above the ellipsoid), held until the
    /// glide slope comes down to the aircraft (see [`approach_altitude_target`]).
    pub ap_h_hold: f64,
    /// Time since the decrab began (s; 0 while it is not active).
    pub decrab_t: f64,
    /// Integral part of the decrab rudder (rad).
    pub decrab_i: f64,
    /// Integral of the bank error during the decrab (rad), added to the bank demand of
    /// the roll loop.
    pub decrab_phi_i: f64,
}
impl_snapshot!(FcsState {
    time,
    started,
    tracker,
    sm,
    pitch,
    roll,
    course,
    yd,
    tecs,
    taxi,
    takeoff,
    approach,
    landing,
    theta_smooth,
    flap,
    vdot,
    tas_prev,
    rto,
    prev_state,
    cmd,
    guidance,
    hold,
    ap_v_max,
    ap_h_hold,
    decrab_t,
    decrab_i,
    decrab_phi_i
});

/// The flight control system.
#[derive(Debug, Clone)]
pub struct Fcs {
    /// Trajectory (read-only after construction, shared).
    pub traj: Arc<Trajectory>,
    /// Parameters.
    pub params: FcsParams,
    /// Inner-loop gain schedule.
    pub sched: GainSchedule,
    /// Ground path tracking gains.
    pub ground: GroundTrack,
    /// Run-time state.
    pub st: FcsState,
}

impl Snapshot for Fcs {
    fn save(&self, out: &mut Vec<u8>) {
        self.st.save(out);
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.st.load(input)
    }
}

impl Fcs {
    /// Build the FCS for `mission` (computes the trajectory; allocates once).
    pub fn new(mission: &Mission, params: FcsParams) -> Self {
        let traj = Arc::new(Trajectory::new(mission));
        let mut st = FcsState {
            sm: StateMachine::new(Thresholds::default()),
            theta_smooth: RateLimiter::new(3.0 * DEG),
            flap: RateLimiter::new(1.0 * DEG),
            vdot: FirstOrder::new(0.5),
            ..Default::default()
        };
        st.course.phi_max = params.phi_max;
        st.roll.phi_max = params.phi_max;
        st.takeoff.vr = params.vr;
        st.takeoff.v2 = params.v2;
        st.tracker = Tracker::new(0.0);
        Self {
            traj,
            params,
            sched: GainSchedule::default(),
            ground: GroundTrack::default(),
            st,
        }
    }

    /// Current flight state.
    pub fn state(&self) -> FlightState {
        self.st.sm.state
    }
    /// Last commands.
    pub fn commands(&self) -> &Commands {
        &self.st.cmd
    }
    /// Last guidance outputs.
    pub fn guidance(&self) -> &Guidance {
        &self.st.guidance
    }
    /// End condition: landed (or take-off rejected) and stopped.
    pub fn finished(&self) -> bool {
        self.st.sm.finished
    }

    /// Initialise the reference time from the initial conditions (call before the
    /// first step if the simulation does not start at the gate).
    pub fn initialise(&mut self, s: &Sensors) {
        let (s_ac, _) = self.traj.along_cross(
            LatLon {
                lat: s.lat,
                lon: s.lon,
            },
            s.h,
        );
        let t = if s.wow && s.gs < 1.0 && s_ac.abs() < 50.0 {
            0.0
        } else {
            self.traj.t_of_s(s_ac)
        };
        self.st.tracker = Tracker::new(t);
        self.st.tas_prev = s.tas;
        self.st.started = false;
    }

    /// Advance the FCS by `dt` (s) with sensor values `s`; updates [`Fcs::commands`].
    pub fn step(&mut self, s: &Sensors, dt: f64) {
        let dt = dt.max(1e-6);
        let traj = Arc::clone(&self.traj);
        let rw = &traj.runway;
        let st = &mut self.st;
        st.time += dt;
        // Derived signals.
        let pos = LatLon {
            lat: s.lat,
            lon: s.lon,
        };
        let (s_ac, xtk) = traj.along_cross(pos, s.h);
        let dist_thr = traj.threshold_s - s_ac;
        let h_aal = s.h - rw.elevation;
        let height = if s.radio_alt.is_finite() && s.radio_alt < 1500.0 {
            s.radio_alt
        } else {
            h_aal
        };
        let qbar = 0.5 * RHO0 * s.cas * s.cas;
        let k = self.sched.factor(qbar);
        let h_dot = -s.vd;
        let v = s.tas.max(1.0);
        let raw_vdot = if st.started {
            (s.tas - st.tas_prev) / dt
        } else {
            0.0
        };
        let v_dot = st.vdot.step(raw_vdot, dt);
        st.tas_prev = s.tas;
        let gamma = if s.gs > 10.0 {
            (h_dot / v).clamp(-1.0, 1.0).asin()
        } else {
            0.0
        };

        // Trajectory reference with state feedback.
        st.tracker.clock_only = matches!(st.sm.state, FlightState::UN | FlightState::RU);
        let t_ref = st.tracker.update(&traj, s_ac, s.gs, dt);
        let mut rf: Reference = traj.reference(t_ref, s_ac);
        let plan_finished = t_ref >= traj.touchdown_time;
        let first = !st.started;
        let course_change = self.params.mode == FcsMode::CourseChange;
        // Cross-track offset the lateral guidance corrects (none in the course-change test).
        let xtk_guidance = if course_change { 0.0 } else { xtk };
        if course_change {
            if first {
                st.hold = [s.h, s.tas, s.track];
            }
            let turn = if st.time >= self.params.turn_time {
                self.params.turn_angle
            } else {
                0.0
            };
            rf.alt = st.hold[0];
            rf.h = st.hold[0] - rw.elevation;
            rf.h_dot = 0.0;
            rf.gamma = 0.0;
            rf.v = st.hold[1];
            rf.v_dot = 0.0;
            rf.chi = wrap_pi(st.hold[2] + turn);
            rf.beta = 0.0;
        }

        // Flight-phase state machine.
        let inputs = StateInputs {
            wow: s.wow,
            gs: s.gs,
            cas: s.cas,
            height,
            h_dot,
            phi: s.phi,
            q: s.q,
            dist_to_threshold: dist_thr,
            planned: rf.kind,
            h_err: rf.alt - s.h,
            h_dot_ref: rf.h_dot,
            plan_finished,
            rto: st.rto,
        };
        let state = if course_change {
            st.sm.state = FlightState::CR;
            st.sm.airborne = true;
            FlightState::CR
        } else {
            st.sm.update(&inputs, dt)
        };
        let entered = state != st.prev_state || !st.started;
        st.started = true;

        // Rejected take-off trigger.
        if self.params.mode == FcsMode::RejectedTakeoff
            && state == FlightState::TO
            && s.wow
            && !st.sm.airborne
            && s.gs > self.params.decision_speed
            && !st.rto
        {
            st.rto = true;
            st.takeoff.reject(s.gs);
        }

        let mut cmd = Commands {
            gear_down: true,
            stabilizer: st.cmd.stabilizer,
            ..Default::default()
        };
        let mut g = Guidance {
            h_cmd: rf.alt,
            gamma_cmd: rf.gamma,
            v_cmd: rf.v,
            chi_cmd: rf.chi,
            beta_cmd: rf.beta,
            t_ref,
            along_track: s_ac,
            cross_track: xtk,
            dist_to_threshold: dist_thr,
            ..Default::default()
        };
        // Outer-loop demands of this step.
        let mut theta_c: Option<f64> = None;
        let mut throttle = 0.0;
        let mut in_air_lateral = false;
        let mut ground_lateral = false;
        let mut flap_c = 0.0;
        let mut trim_active = false;

        match state {
            FlightState::UN | FlightState::RU => {
                cmd.brake_left = 1.0;
                cmd.brake_right = 1.0;
                st.taxi.thr.reset(0.0);
                st.taxi.brk.reset(0.0);
            }
            FlightState::TA => {
                let v_c = if st.sm.landed && (t_ref >= traj.end_time - 1e-6 || !self.params.taxi_in)
                {
                    0.0
                } else if st.sm.landed {
                    // Taxi in along the runway (there is no taxiway network): the speed
                    // is limited so that the aircraft stops TAXI_END_MARGIN before the
                    // runway end, where the mission then finishes. The reference time
                    // lags behind the aircraft after the landing roll (the plan may still
                    // be decelerating from the approach speed), so the plan's speed is
                    // also capped by the commanded (end) speed of the ground phase at the
                    // reference time, Landing or later: the aircraft never speeds up
                    // beyond what the landing and taxi-in rows ask, and a row's Mach 0
                    // stops it (TaxiSpeed stops below 0.2 m/s).
                    let landing = traj.segment_at(traj.touchdown_time);
                    let v_phase = traj
                        .segments
                        .get(rf.segment.max(landing))
                        .map_or(0.0, |seg| seg.v.1);
                    let remaining = rw.length + dist_thr - TAXI_END_MARGIN;
                    rf.v.min(v_phase)
                        .min(15.0)
                        .min((2.0 * TAXI_DECEL * remaining.max(0.0)).sqrt())
                } else {
                    rf.v.min(15.0)
                };
                let (thr, brk) = st.taxi.step(v_c, s.gs, dt);
                throttle = thr;
                cmd.brake_left = brk;
                cmd.brake_right = brk;
                g.v_cmd = v_c;
                ground_lateral = true;
                flap_c = if st.sm.landed {
                    0.0
                } else {
                    self.params.flap_takeoff
                };
            }
            FlightState::TO => {
                if entered {
                    st.takeoff.phase = if st.rto {
                        TakeoffPhase::Rejected
                    } else {
                        TakeoffPhase::Roll
                    };
                    st.takeoff.thr.reset(st.cmd.throttle[0]);
                }
                let d = st.takeoff.step(s.cas, s.gs, s.theta, st.sm.wow.out, dt);
                throttle = d.throttle;
                cmd.reverse = [d.reverse; 2];
                cmd.brake_left = d.brake;
                cmd.brake_right = d.brake;
                cmd.spoiler = d.spoiler;
                theta_c = d.theta_c;
                g.v_cmd = d.v_c;
                flap_c = self.params.flap_takeoff;
                if st.takeoff.phase == TakeoffPhase::ClimbOut {
                    in_air_lateral = true;
                    cmd.gear_down = !(height > 50.0 * FT && h_dot > 1.0) && st.cmd.gear_down;
                } else {
                    ground_lateral = true;
                }
            }
            FlightState::CL | FlightState::CR | FlightState::DE => {
                if entered {
                    let thr0 = if first {
                        s.trim_throttle
                    } else {
                        st.cmd.throttle[0]
                    };
                    st.tecs.reset(thr0, s.theta);
                }
                st.tecs.idle = 0.0;
                st.tecs.max = 1.0;
                // The plan's speed within the airspeed limits (as TAS at the current
                // TAS/CAS ratio); the limited speed drops the plan's speed rate.
                // The approach deceleration schedule applies in the descent only.
                let d_sched = if state == FlightState::DE {
                    dist_thr
                } else {
                    f64::INFINITY
                };
                let v_lim = tas_limit(s, d_sched, self.params.v_app);
                let (v_c, v_dot_ff) = if rf.v > v_lim {
                    (v_lim, 0.0)
                } else {
                    (rf.v, rf.v_dot)
                };
                g.v_cmd = v_c;
                let out = st.tecs.step(
                    &TecsInput {
                        h_c: rf.alt,
                        h: s.h,
                        h_dot_ff: rf.h_dot,
                        h_dot,
                        v_c,
                        v: s.tas,
                        v_dot_ff,
                        v_dot,
                        gamma_override: None,
                        k_throttle: self.params.weight_to_thrust
                            / nav::density_ratio(s.h.max(0.0)).powf(0.75),
                    },
                    dt,
                );
                throttle = out.throttle;
                theta_c = Some(out.theta_c);
                g.gamma_cmd = st.tecs.gamma_c;
                if state == FlightState::DE {
                    cmd.spoiler = speedbrake(throttle, energy_excess(s, rf.alt, v_c), height);
                }
                in_air_lateral = true;
                cmd.gear_down = false;
                flap_c = if s.cas < 190.0 * KT && height < 3000.0 {
                    self.params.flap_takeoff
                } else {
                    0.0
                };
                trim_active = true;
            }
            FlightState::AP => {
                if entered {
                    let thr0 = if first {
                        s.trim_throttle
                    } else {
                        st.cmd.throttle[0]
                    };
                    st.tecs.reset(thr0, s.theta);
                    // A new approach (also after leaving AP for CL or DE): captures,
                    // flare, retard and the localizer integral start afresh.
                    st.approach.restart();
                    st.ap_v_max = s.tas.max(self.params.v_app * tas_per_cas(s));
                    st.ap_h_hold = s.h;
                }
                // Speed: the plan's speed within the airspeed limits and the deceleration
                // schedule to V_app (`cas_limit`), never faster than at the approach entry.
                let v_cap = tas_limit(s, dist_thr, self.params.v_app);
                // V_app is a calibrated airspeed: floor the TAS command with its TAS.
                let v_app_tas = self.params.v_app * tas_per_cas(s);
                let v_c = rf.v.min(v_cap).min(st.ap_v_max).max(v_app_tas);
                g.v_cmd = v_c;
                // Vertical deviation from the glide path (ILS, else runway geometry).
                let gp_x = 15.24 / rw.glide_slope.tan(); // GP antenna for a 50 ft RDH
                let d_gpi = (dist_thr + gp_x).max(1.0);
                let gp_height = glide_path_height(d_gpi, rw.glide_slope);
                let d_v = if s.ils_valid {
                    d_gpi * s.gs_dev.tan()
                } else {
                    h_aal - gp_height
                };
                let gp_alt = rw.elevation + gp_height;
                // The glide path descends at the ground speed times its slope over the
                // curved Earth, about tan θ_gs + d/R.
                let gp_rate = -s.gs * (rw.glide_slope.tan() + d_gpi / environment::wgs84::R_MEAN);
                let (h_c, h_dot_ff) = approach_altitude_target(gp_alt, gp_rate, st.ap_h_hold);
                g.h_cmd = h_c;
                if !st.approach.gs_captured
                    && d_v.abs() < (0.004 * d_gpi).max(15.0)
                    && dist_thr < 30_000.0
                {
                    st.approach.gs_captured = true;
                }
                if !st.approach.loc_captured
                    && (s.ils_valid && s.loc_dev.abs() < 2.0 * DEG || xtk.abs() < 200.0)
                {
                    st.approach.loc_captured = true;
                }
                // Flare.
                if !st.approach.flare
                    && st.approach.gs_captured
                    && height < st.approach.flare_height
                {
                    st.approach
                        .engage_flare(height, (-h_dot).max(0.0), s.gs, gamma, s.theta);
                }
                if st.approach.flare && height < st.approach.retard_height && !st.approach.retard {
                    st.approach.retard = true;
                    st.approach.retard_ramp.reset(st.cmd.throttle[0]);
                }
                let gamma_override = if st.approach.flare {
                    None
                } else if st.approach.gs_captured {
                    Some(Approach::glide_gamma(rw.glide_slope, d_v, v))
                } else {
                    None
                };
                st.tecs.idle = 0.0;
                st.tecs.max = 1.0;
                let out = st.tecs.step(
                    &TecsInput {
                        h_c,
                        h: s.h,
                        h_dot_ff,
                        h_dot,
                        v_c,
                        v: s.tas,
                        v_dot_ff: 0.0,
                        v_dot,
                        gamma_override,
                        k_throttle: self.params.weight_to_thrust
                            / nav::density_ratio(s.h.max(0.0)).powf(0.75),
                    },
                    dt,
                );
                throttle = out.throttle;
                theta_c = Some(out.theta_c);
                g.gamma_cmd = st.tecs.gamma_c;
                if !st.approach.flare {
                    let e = energy_excess(s, h_c, v_c);
                    cmd.spoiler = speedbrake(throttle, e, height);
                }
                if st.approach.flare {
                    let a = &mut st.approach;
                    a.t_flare += dt;
                    let hdot_c = a.flare_hdot(height, s.gs);
                    let gamma_flare = (hdot_c / v).clamp(-0.2, 0.1);
                    // Fade from the glide path to the flare law over 1.5 s.
                    let w = (a.t_flare / 1.5).min(1.0);
                    let gamma_c = (1.0 - w) * a.gamma_engage + w * gamma_flare;
                    let corr = a.flare_pi.step(gamma_c - gamma, 0.0, dt);
                    theta_c = Some(clamp(
                        a.theta_engage + (gamma_c - a.gamma_engage) + corr,
                        -2.0 * DEG,
                        10.0 * DEG,
                    ));
                    g.gamma_cmd = gamma_c;
                    if a.retard {
                        throttle = a.retard_ramp.step(0.0, dt);
                    }
                }
                // Lateral: localizer (or runway centreline from navigation).
                in_air_lateral = true;
                let y = if st.approach.loc_captured && s.ils_valid {
                    (dist_thr + rw.length + 300.0).max(100.0) * s.loc_dev.tan()
                } else {
                    xtk
                };
                if st.approach.loc_captured && y.abs() < LOC_INTEGRAL_BAND {
                    st.approach.loc_integral = clamp(
                        st.approach.loc_integral + y / LOC_INTEGRAL_TIME * dt,
                        -LOC_INTEGRAL_MAX,
                        LOC_INTEGRAL_MAX,
                    );
                }
                let l = (v * 15.0).clamp(300.0, 3000.0);
                g.chi_cmd = rf.chi
                    - ((y + st.approach.loc_integral) / l)
                        .atan()
                        .clamp(-30.0 * DEG, 30.0 * DEG);
                cmd.gear_down = height < 2000.0 * FT || dist_thr < 15_000.0;
                flap_c = if v_c < 150.0 * KT {
                    self.params.flap_landing
                } else if v_c < 175.0 * KT {
                    20.0 * DEG
                } else if v_c < 205.0 * KT {
                    self.params.flap_takeoff
                } else {
                    0.0
                };
                trim_active = !st.approach.flare;
            }
            FlightState::LD => {
                if entered {
                    st.landing.touchdown(s.theta);
                    // The taxi-in starts from zero, not from the taxi-out's integrators.
                    st.taxi.thr.reset(0.0);
                    st.taxi.brk.reset(0.0);
                }
                let d = st.landing.step(s.gs, s.theta, -s.ax, dt);
                throttle = d.throttle;
                cmd.reverse = [d.reverse; 2];
                cmd.brake_left = d.brake;
                cmd.brake_right = d.brake;
                cmd.spoiler = d.spoiler;
                theta_c = d.theta_c;
                g.v_cmd = 0.0;
                ground_lateral = true;
                flap_c = self.params.flap_landing;
            }
        }

        // Pitch: attitude loop when a pitch demand exists, else elevator neutral.
        match theta_c {
            Some(th) => {
                if st.theta_smooth.y == 0.0 && entered {
                    st.theta_smooth.reset(s.theta);
                }
                let th = st.theta_smooth.step(th, dt);
                cmd.elevator = s.trim_elevator + st.pitch.step(th, s.theta, s.q, k, dt);
                g.theta_cmd = th;
            }
            None => {
                st.theta_smooth.reset(s.theta);
                st.pitch.reset(0.0, k);
                cmd.elevator = s.trim_elevator;
                g.theta_cmd = s.theta;
            }
        }
        // Stabiliser auto-trim offloads the elevator loop in flight (≤ 0.3 °/s; the initial
        // trim elevator stays); on ground 0. Travel: 13.5° nose-up (negative, trailing edge
        // up) to 4° nose-down, the A320's trimmable-stabiliser range (FCOM flight controls).
        if trim_active {
            let rate = clamp(
                0.2 * (cmd.elevator - s.trim_elevator),
                -0.3 * DEG,
                0.3 * DEG,
            );
            cmd.stabilizer = clamp(st.cmd.stabilizer + rate * dt, -13.5 * DEG, 4.0 * DEG);
        } else if state.on_ground() || state == FlightState::TO && !st.sm.airborne {
            cmd.stabilizer = RateLimiter {
                rise: 0.5 * DEG,
                fall: 0.5 * DEG,
                y: st.cmd.stabilizer,
            }
            .step(0.0, dt);
        }

        // Lateral.
        let r_turn = if v > 30.0 {
            G0 * s.phi.sin() * s.theta.cos() / v
        } else {
            0.0
        };
        if in_air_lateral {
            if state != FlightState::AP {
                let l = (v * 20.0).max(1000.0);
                g.chi_cmd = rf.chi - (xtk_guidance / l).atan().clamp(-30.0 * DEG, 30.0 * DEG);
            }
            let (mut phi_c, mut p_c) = st.course.step(g.chi_cmd, s.track, v, dt);
            // Engaged below DECRAB_HEIGHT; once engaged it holds up to DECRAB_HEIGHT + 20 ft,
            // so a float or a bounce around 30 ft does not switch it off and on.
            let decrab = state == FlightState::AP
                && st.approach.gs_captured
                && (height < DECRAB_HEIGHT
                    || st.decrab_t > 0.0 && height < DECRAB_HEIGHT + DECRAB_HYSTERESIS);
            if st.approach.flare || (state == FlightState::TO) {
                // Wings level near the ground.
                phi_c = clamp(phi_c, -10.0 * DEG, 10.0 * DEG);
                p_c = 0.0;
            }
            let w_decrab = if decrab {
                st.decrab_t += dt;
                (st.decrab_t / DECRAB_FADE).min(1.0)
            } else {
                st.decrab_t = 0.0;
                st.decrab_i = 0.0;
                st.decrab_phi_i = 0.0;
                0.0
            };
            if decrab {
                // Centreline held by a small bank into the wind: the bank that cancels
                // the measured side force of the sideslip (body specific force f_y:
                // g·sin φ = −f_y), plus a lateral acceleration a_y = −(2ω·ẏ + ω²·y) on
                // the runway-frame offset y and its rate ẏ = V_g·sin(χ − χ_rwy), as
                // atan(a_y/g); within ±DECRAB_BANK.
                let w0 = DECRAB_OMEGA_Y;
                let y_dot = s.gs * wrap_pi(s.track - rf.chi).sin();
                let a_y = -(2.0 * w0 * y_dot + w0 * w0 * xtk);
                let phi_side = clamp(-s.ay / G0, -0.5, 0.5).asin();
                let phi_y = clamp(phi_side + (a_y / G0).atan(), -DECRAB_BANK, DECRAB_BANK);
                phi_c = clamp(phi_c, -DECRAB_BANK, DECRAB_BANK);
                phi_c += w_decrab * (phi_y - phi_c);
                p_c = 0.0;
            }
            let phi_demand = if decrab {
                st.decrab_phi_i = clamp(
                    st.decrab_phi_i + DECRAB_K_PHI_I * (phi_c - s.phi) * dt,
                    -DECRAB_PHI_I_MAX,
                    DECRAB_PHI_I_MAX,
                );
                phi_c + st.decrab_phi_i
            } else {
                phi_c
            };
            let da = st.roll.step(phi_demand, p_c, s.phi, s.p, k, dt);
            cmd.aileron_left = da;
            cmd.aileron_right = -da;
            let yd = st.yd.step(s.r, r_turn, s.beta, rf.beta, k, dt);
            cmd.rudder = if decrab {
                // Heading onto the runway course with the rudder (TE left + yaws left):
                // δr = k(−Kψ·e − Ki∫e + Kr·r), e = wrap(χ_rwy − ψ), faded in from the yaw
                // damper.
                let e = wrap_pi(rf.chi - s.psi);
                st.decrab_i = clamp(
                    st.decrab_i + DECRAB_K_I * e * dt,
                    -DECRAB_I_MAX,
                    DECRAB_I_MAX,
                );
                let rud = clamp(
                    k * (-DECRAB_K_PSI * e - st.decrab_i + DECRAB_K_R * s.r),
                    -30.0 * DEG,
                    30.0 * DEG,
                );
                yd + w_decrab * (rud - yd)
            } else {
                yd
            };
            g.phi_cmd = phi_c;
        } else {
            st.course.rate.reset(s.phi);
            st.roll.pi.reset(0.0);
        }
        if ground_lateral {
            let y = if state == FlightState::LD && s.ils_valid {
                (dist_thr + rw.length + 300.0).max(100.0) * s.loc_dev.tan()
            } else {
                xtk
            };
            let (steer, rud) = self.ground.step(y, rf.chi, s.psi, s.r, s.gs, k);
            cmd.steer = steer;
            cmd.rudder = rud;
            if state == FlightState::LD {
                // The rudder the decrab needed against the weathercock moment of a
                // crosswind (its integral) is still needed on the rollout: the integral goes
                // on, on the ground law's heading error, so the nose does not swing into the
                // wind when the rudder law changes at touchdown.
                let e = wrap_pi(GroundTrack::desired_heading(rf.chi, y, s.gs) - s.psi);
                st.decrab_i = clamp(
                    st.decrab_i + DECRAB_K_I * e * dt,
                    -DECRAB_I_MAX,
                    DECRAB_I_MAX,
                );
                cmd.rudder = clamp(rud - k * st.decrab_i, -30.0 * DEG, 30.0 * DEG);
            }
            // Ailerons hold wings level on the ground (roll loop, no course).
            let da = st.roll.step(0.0, 0.0, s.phi, s.p, k, dt);
            cmd.aileron_left = da;
            cmd.aileron_right = -da;
            g.chi_cmd = wrap_pi(GroundTrack::desired_heading(rf.chi, y, s.gs));
        }
        cmd.flap = st.flap.step(flap_c, dt);
        cmd.throttle = [clamp(throttle, 0.0, 1.0); 2];
        cmd.brake_left = clamp(cmd.brake_left, 0.0, 1.0);
        cmd.brake_right = clamp(cmd.brake_right, 0.0, 1.0);
        st.prev_state = state;
        st.cmd = cmd;
        st.guidance = g;
    }
}

/// Height (m) of the glide path over the curved Earth at ground distance `d` (m) from its
/// antenna, for a glide slope of `slope` (rad). The beam is a straight line (the cone the
/// receiver measures `gs_dev` against), so over a sphere of radius R, at the central angle
/// φ = d/R, it stands R·(1/(cos φ − tan θ sin φ) − 1) high: about d²/2R more than d·tan θ,
/// 27 m at 18.5 km and 49 m at 25 km (R = the mean Earth radius, within 0.3 % of the radius
/// of curvature in any azimuth at mid latitudes). Used before the beam is received, so the
/// deviation does not step when it is.
pub fn glide_path_height(d: f64, slope: f64) -> f64 {
    let r = environment::wgs84::R_MEAN;
    let (sin_phi, cos_phi) = (d / r).sin_cos();
    r * (1.0 / (cos_phi - slope.tan() * sin_phi) - 1.0)
}

/// Altitude target (m) and its rate (m/s, up positive) of the approach before the glide
/// slope is captured: the lower of the glide path's altitude `gp_alt` at the aircraft's
/// distance (descending at `gp_rate`) and the altitude `hold` at the approach entry.
///
/// This is how an autopilot intercepts the glide slope: from below it holds altitude
/// (ALT with G/S armed) until the beam comes down to the aircraft; from above it descends
/// towards the beam. It never climbs to meet the glide path: the beam comes down towards
/// an aircraft flying level below it, so a climb would only be followed by a descent
/// (ICAO PANS-OPS, Doc 8168, lays out the intermediate approach segment level so that the
/// glide path is intercepted from below; physics.md §10.3: LOC then G/S capture, stabilised
/// by 1 000 ft AAL). The plan's altitude is no target in the approach: the glide path is
/// the vertical reference.
pub fn approach_altitude_target(gp_alt: f64, gp_rate: f64, hold: f64) -> (f64, f64) {
    if gp_alt < hold {
        (gp_alt, gp_rate)
    } else {
        (hold, 0.0)
    }
}

/// The measured ratio TAS/CAS (1 below 10 m/s CAS): turns calibrated airspeeds (limits,
/// V_app) into true airspeeds at the aircraft's current condition.
fn tas_per_cas(s: &Sensors) -> f64 {
    if s.cas > 10.0 { s.tas / s.cas } else { 1.0 }
}

/// [`cas_limit`] as a true airspeed (m/s), at the measured TAS/CAS ratio.
fn tas_limit(s: &Sensors, dist_thr: f64, v_app: f64) -> f64 {
    cas_limit(s.h_pressure, dist_thr, v_app) * tas_per_cas(s)
}

/// Specific total energy above the reference (m): `(h − h_c) + (V² − V_c²)/(2g)`.
fn energy_excess(s: &Sensors, h_c: f64, v_c: f64) -> f64 {
    (s.h - h_c) + (s.tas * s.tas - v_c * v_c) / (2.0 * G0)
}

/// In-flight speed-brake command (rad): with the thrust at idle, opens with the
/// specific-energy excess `e` (m) above the reference between [`SPEEDBRAKE_START`] and
/// [`SPEEDBRAKE_START`] + [`SPEEDBRAKE_BAND`]; retracted below 1 000 ft above the runway
/// (`height`, m).
fn speedbrake(throttle: f64, e: f64, height: f64) -> f64 {
    if throttle > 0.02 || height < 1000.0 * FT {
        return 0.0;
    }
    SPEEDBRAKE_MAX * ((e - SPEEDBRAKE_START) / SPEEDBRAKE_BAND).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const V_APP: f64 = 137.0 * KT;

    /// The glide path's height over the curved Earth against the exact geometry of a
    /// straight beam leaving a sphere of the mean radius at 3°: the point at slant range L is
    /// (L cos θ, R + L sin θ) from the centre, at ground distance R·atan2(L cos θ, R + L sin θ)
    /// and height |·| − R. The old flat-Earth line d·tan θ was 27 m low at 18.5 km.
    #[test]
    fn glide_path_height_is_that_of_a_straight_beam() {
        let r = environment::wgs84::R_MEAN;
        let theta = 3.0 * DEG;
        for slant in [1_000.0, 5_000.0, 18_520.0, 25_000.0, 35_000.0] {
            let (x, y) = (slant * theta.cos(), r + slant * theta.sin());
            let d = r * x.atan2(y);
            let exact = x.hypot(y) - r;
            let got = glide_path_height(d, theta);
            assert!((got - exact).abs() < 1e-6, "{slant}: {got} vs {exact}");
        }
        let d = 18_520.0;
        assert!((glide_path_height(d, theta) - d * theta.tan() - 27.0).abs() < 0.1);
    }

    #[test]
    fn cas_limit_en_route_bands() {
        let far = 1e7;
        // High up: VMO less the margin.
        assert!((cas_limit(11_000.0, far, V_APP) - 340.0 * KT).abs() < 1e-9);
        // Below FL100: 250 kt.
        assert!((cas_limit(2_000.0, far, V_APP) - 250.0 * KT).abs() < 1e-9);
        // Halfway through the blend band above FL100: the mean of the two.
        let mid = cas_limit(12_000.0 * FT, far, V_APP);
        assert!((mid - 295.0 * KT).abs() < 1e-9, "{}", mid / KT);
    }

    #[test]
    fn cas_limit_approach_schedule_is_a_constant_deceleration() {
        // Reaches V_app at the stabilisation distance and stays there inside it.
        assert!((cas_limit(500.0, APP_STAB_DIST, V_APP) - V_APP).abs() < 1e-9);
        assert!((cas_limit(500.0, 1000.0, V_APP) - V_APP).abs() < 1e-9);
        // v² − V_app² = 2 a (d − d_stab): 200 kt at the closed-form distance.
        let v = 200.0 * KT;
        let d = APP_STAB_DIST + (v * v - V_APP * V_APP) / (2.0 * APP_DECEL);
        assert!((cas_limit(500.0, d, V_APP) - v).abs() < 1e-9);
        // Never increases as the aircraft gets closer.
        let mut prev = f64::INFINITY;
        for i in 0..400 {
            let lim = cas_limit(500.0, 60_000.0 - 150.0 * i as f64, V_APP);
            assert!(lim <= prev + 1e-12);
            prev = lim;
        }
    }

    #[test]
    fn speedbrake_opens_with_energy_excess_at_idle_only() {
        let h = 2000.0;
        assert_eq!(speedbrake(0.0, SPEEDBRAKE_START, h), 0.0);
        let half = speedbrake(0.0, SPEEDBRAKE_START + 0.5 * SPEEDBRAKE_BAND, h);
        assert!((half - 0.5 * SPEEDBRAKE_MAX).abs() < 1e-12);
        assert_eq!(speedbrake(0.0, 1e4, h), SPEEDBRAKE_MAX);
        // Thrust above idle, or below 1 000 ft: retracted.
        assert_eq!(speedbrake(0.1, 1e4, h), 0.0);
        assert_eq!(speedbrake(0.0, 1e4, 900.0 * FT), 0.0);
    }
}
