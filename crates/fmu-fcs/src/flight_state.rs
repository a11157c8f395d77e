//! Flight-phase state machine (paper §4.1, Fig. 5; physics.md §10.3).
//!
//! States: `UN` undefined (initial), `RU` ramp up, `TA` taxi, `TO` take-off (roll,
//! rotation, initial climb; also the rejected take-off), `CL` climb, `CR` cruise, `DE`
//! descent, `AP` approach (incl. flare), `LD` landing (touchdown, de-rotation, rollout).
//! From `UN` the machine goes to a ground or an in-flight state according to the
//! initial conditions. Transitions use weight on wheels (debounced), distance to the
//! runway, height, attitude, rates, airspeed and their limits, with hysteresis bands so
//! that a state is not left by the noise that entered it. The mission ends when the
//! aircraft has landed (or rejected the take-off) and stopped.
#![forbid(unsafe_code)]

use crate::filters::{Debounce, Hysteresis};
use crate::mission::PhaseKind;
use crate::units::FT;
use snapshot::{impl_snapshot, impl_snapshot_enum};

/// Flight state (FMI Enumeration `FlightState`; the discriminant is the FMI value).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(i32)]
pub enum FlightState {
    /// Undefined: the initial state.
    #[default]
    UN = 1,
    /// Aircraft ramp up (parked, systems start).
    RU = 2,
    /// Taxi (out or in).
    TA = 3,
    /// Take-off: roll, rotation, lift-off and initial climb; rejected take-off.
    TO = 4,
    /// Climb.
    CL = 5,
    /// Cruise.
    CR = 6,
    /// Descent.
    DE = 7,
    /// Approach, glide slope and flare.
    AP = 8,
    /// Landing: touchdown, de-rotation, rollout and braking.
    LD = 9,
}
impl_snapshot_enum!(FlightState {
    FlightState::UN,
    FlightState::RU,
    FlightState::TA,
    FlightState::TO,
    FlightState::CL,
    FlightState::CR,
    FlightState::DE,
    FlightState::AP,
    FlightState::LD
});

impl FlightState {
    /// All states in FMI order.
    pub const ALL: [FlightState; 9] = [
        Self::UN,
        Self::RU,
        Self::TA,
        Self::TO,
        Self::CL,
        Self::CR,
        Self::DE,
        Self::AP,
        Self::LD,
    ];
    /// Two-letter name.
    pub fn name(self) -> &'static str {
        match self {
            Self::UN => "UN",
            Self::RU => "RU",
            Self::TA => "TA",
            Self::TO => "TO",
            Self::CL => "CL",
            Self::CR => "CR",
            Self::DE => "DE",
            Self::AP => "AP",
            Self::LD => "LD",
        }
    }
    /// Whether the state is an on-ground state.
    pub fn on_ground(self) -> bool {
        matches!(self, Self::RU | Self::TA | Self::LD)
    }
}

/// Thresholds of the state machine (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// Weight-on-wheels confirmation time (s).
    pub wow_debounce: f64,
    /// Height above the runway at which `TO` hands over to `CL` (m).
    pub to_cl_height: f64,
    /// Altitude error entering `CR` from `CL`/`DE` (m).
    pub level_capture: f64,
    /// Altitude error leaving `CR` (m); larger than `level_capture` (hysteresis).
    pub level_release: f64,
    /// Distance to the threshold below which `AP` is entered (m).
    pub approach_on: f64,
    /// Distance to the threshold above which `AP` is left again (m).
    pub approach_off: f64,
    /// Height above the runway below which `AP` may be entered by distance (m).
    pub approach_height: f64,
    /// Ground speed below which the landing roll becomes taxi-in (m/s).
    pub taxi_in_speed: f64,
    /// Ground speed counted as stopped (m/s).
    pub stopped_speed: f64,
    /// Time the aircraft must be stopped to end the mission (s).
    pub stopped_time: f64,
    /// Largest bank angle magnitude for an automatic state change in flight (rad).
    pub max_bank_for_change: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Self {
            wow_debounce: 0.3,
            to_cl_height: 400.0 * FT,
            level_capture: 60.0,
            level_release: 150.0,
            approach_on: 25_000.0,
            approach_off: 35_000.0,
            approach_height: 1200.0,
            taxi_in_speed: 12.0,
            stopped_speed: 0.1,
            stopped_time: 1.0,
            max_bank_for_change: 50f64.to_radians(),
        }
    }
}

/// Inputs of one state-machine update.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StateInputs {
    /// Raw weight on wheels.
    pub wow: bool,
    /// Ground speed (m/s).
    pub gs: f64,
    /// Calibrated airspeed (m/s).
    pub cas: f64,
    /// Height above the runway (radio altitude, m).
    pub height: f64,
    /// Vertical speed, up positive (m/s).
    pub h_dot: f64,
    /// Bank angle (rad).
    pub phi: f64,
    /// Pitch rate (rad/s).
    pub q: f64,
    /// Distance to the destination threshold along the track (m; negative past it).
    pub dist_to_threshold: f64,
    /// Planned segment kind at the reference time.
    pub planned: PhaseKind,
    /// Reference altitude minus aircraft altitude (m).
    pub h_err: f64,
    /// Reference vertical speed (m/s).
    pub h_dot_ref: f64,
    /// Whether the plan has passed the landing (touchdown happened in the plan).
    pub plan_finished: bool,
    /// Whether the take-off is being rejected.
    pub rto: bool,
}

/// The state machine.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StateMachine {
    /// Thresholds (parameters, not state).
    pub thr: Thresholds,
    /// Current state.
    pub state: FlightState,
    /// Time spent in the current state (s).
    pub time_in_state: f64,
    /// Debounced weight on wheels.
    pub wow: Debounce,
    /// Approach-distance comparator (on when close to the threshold).
    pub near: Hysteresis,
    /// The aircraft has touched down at the destination.
    pub landed: bool,
    /// The aircraft has been airborne.
    pub airborne: bool,
    /// Time stopped (s).
    pub stopped_timer: f64,
    /// End condition reached: landed (or rejected take-off) and stopped.
    pub finished: bool,
}
impl_snapshot!(StateMachine {
    state,
    time_in_state,
    wow,
    near,
    landed,
    airborne,
    stopped_timer,
    finished
});

impl StateMachine {
    /// A machine in `UN` with the given thresholds.
    pub fn new(thr: Thresholds) -> Self {
        Self {
            thr,
            state: FlightState::UN,
            time_in_state: 0.0,
            wow: Debounce::new(thr.wow_debounce),
            // Comparator on the negated distance: on when −d > −d_on.
            near: Hysteresis::new(-thr.approach_on, -thr.approach_off),
            landed: false,
            airborne: false,
            stopped_timer: 0.0,
            finished: false,
        }
    }

    fn initial(&mut self, i: &StateInputs) -> FlightState {
        use FlightState::*;
        self.wow.reset(i.wow);
        self.near.state = i.dist_to_threshold < self.thr.approach_on;
        if i.wow {
            self.airborne = false;
            if i.plan_finished {
                self.landed = true;
                return if i.gs > self.thr.taxi_in_speed {
                    LD
                } else {
                    TA
                };
            }
            return match i.planned {
                PhaseKind::RampUp if i.gs < 1.0 => RU,
                PhaseKind::RampUp | PhaseKind::Taxi => TA,
                PhaseKind::Landing => {
                    self.landed = true;
                    LD
                }
                _ => {
                    if i.gs > 20.0 || i.planned == PhaseKind::Takeoff {
                        TO
                    } else {
                        TA
                    }
                }
            };
        }
        self.airborne = true;
        let near = self.near.state && i.height < self.thr.approach_height;
        if i.planned == PhaseKind::Approach || near {
            return AP;
        }
        match i.planned {
            PhaseKind::Takeoff if i.height < self.thr.to_cl_height => TO,
            PhaseKind::Takeoff | PhaseKind::Climb => CL,
            PhaseKind::Descent => DE,
            _ => {
                if i.h_err > self.thr.level_release {
                    CL
                } else if i.h_err < -self.thr.level_release {
                    DE
                } else {
                    CR
                }
            }
        }
    }

    /// Advance by `dt` (s); returns the (possibly new) state.
    pub fn update(&mut self, i: &StateInputs, dt: f64) -> FlightState {
        use FlightState::*;
        let wow = self.wow.step(i.wow, dt);
        let near = self.near.update(-i.dist_to_threshold);
        let level_ok = i.phi.abs() < self.thr.max_bank_for_change;
        let next = match self.state {
            UN => self.initial(i),
            RU => {
                if i.planned != PhaseKind::RampUp {
                    TA
                } else {
                    RU
                }
            }
            TA => {
                if !self.landed
                    && !self.airborne
                    && matches!(i.planned, PhaseKind::Takeoff | PhaseKind::Climb)
                {
                    TO
                } else {
                    TA
                }
            }
            TO => {
                if !wow {
                    self.airborne = true;
                }
                if i.rto {
                    TO
                } else if self.airborne && !wow && i.height > self.thr.to_cl_height {
                    CL
                } else {
                    TO
                }
            }
            CL | CR | DE
                if near && i.height < self.thr.approach_height
                    || i.planned == PhaseKind::Approach =>
            {
                AP
            }
            CL => {
                if !level_ok {
                    CL
                } else if i.planned == PhaseKind::Descent && i.h_dot_ref < -1.0 {
                    // The planned descent has begun (a level segment the aircraft could not
                    // quite hold, e.g. at its ceiling, leaves it in CL).
                    DE
                } else if i.h_err.abs() < self.thr.level_capture && i.h_dot_ref.abs() < 1.0 {
                    CR
                } else if i.h_err < -self.thr.level_release && i.h_dot_ref < -1.0 {
                    DE
                } else {
                    CL
                }
            }
            CR => {
                if !level_ok {
                    CR
                } else if i.planned == PhaseKind::Descent && i.h_dot_ref < -1.0 {
                    DE
                } else if i.h_err > self.thr.level_release {
                    CL
                } else if i.h_err < -self.thr.level_release {
                    DE
                } else {
                    CR
                }
            }
            DE => {
                if !level_ok {
                    DE
                } else if i.h_err.abs() < self.thr.level_capture && i.h_dot_ref.abs() < 1.0 {
                    CR
                } else if i.h_err > self.thr.level_release && i.h_dot_ref > 1.0 {
                    CL
                } else {
                    DE
                }
            }
            AP => {
                if wow {
                    self.landed = true;
                    LD
                } else if !near && i.planned != PhaseKind::Approach {
                    // Moved away from the runway again (hysteresis band passed).
                    if i.h_err > 0.0 { CL } else { DE }
                } else {
                    AP
                }
            }
            LD => {
                if i.gs < self.thr.taxi_in_speed && i.q.abs() < 0.05 {
                    TA
                } else {
                    LD
                }
            }
        };
        if next != self.state {
            self.state = next;
            self.time_in_state = 0.0;
        } else {
            self.time_in_state += dt;
        }
        // End condition.
        let ending = (self.landed && (i.plan_finished || self.state == LD)) || i.rto;
        if ending && wow && i.gs < self.thr.stopped_speed {
            self.stopped_timer += dt;
        } else {
            self.stopped_timer = 0.0;
        }
        if self.stopped_timer >= self.thr.stopped_time {
            self.finished = true;
        }
        let _ = i.cas;
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use FlightState::*;

    fn ground(planned: PhaseKind, gs: f64) -> StateInputs {
        StateInputs {
            wow: true,
            gs,
            planned,
            dist_to_threshold: 900e3,
            ..Default::default()
        }
    }

    #[test]
    fn initial_state_from_conditions() {
        let mut m = StateMachine::new(Thresholds::default());
        assert_eq!(m.update(&ground(PhaseKind::RampUp, 0.0), 0.02), RU);
        let mut m = StateMachine::new(Thresholds::default());
        assert_eq!(m.update(&ground(PhaseKind::Taxi, 5.0), 0.02), TA);
        let mut m = StateMachine::new(Thresholds::default());
        assert_eq!(m.update(&ground(PhaseKind::Takeoff, 30.0), 0.02), TO);
        let air = |planned, h_err, d| StateInputs {
            wow: false,
            height: 10_000.0,
            planned,
            h_err,
            dist_to_threshold: d,
            ..Default::default()
        };
        for (inp, want) in [
            (air(PhaseKind::Level, 0.0, 500e3), CR),
            (air(PhaseKind::Level, 2000.0, 500e3), CL),
            (air(PhaseKind::Descent, -2000.0, 200e3), DE),
            (air(PhaseKind::Climb, 500.0, 800e3), CL),
        ] {
            let mut m = StateMachine::new(Thresholds::default());
            assert_eq!(m.update(&inp, 0.02), want, "{inp:?}");
        }
        let mut m = StateMachine::new(Thresholds::default());
        let mut a = air(PhaseKind::Descent, 0.0, 15e3);
        a.height = 600.0;
        assert_eq!(m.update(&a, 0.02), AP);
    }

    #[test]
    fn mission_sequence_and_end_condition() {
        let dt = 0.02;
        let mut m = StateMachine::new(Thresholds::default());
        assert_eq!(m.update(&ground(PhaseKind::RampUp, 0.0), dt), RU);
        assert_eq!(m.update(&ground(PhaseKind::Taxi, 0.0), dt), TA);
        assert_eq!(m.update(&ground(PhaseKind::Takeoff, 5.0), dt), TO);
        // Lift-off: WOW must stay false for the debounce time, and height must exceed 400 ft.
        let mut i = StateInputs {
            wow: false,
            gs: 80.0,
            height: 50.0,
            planned: PhaseKind::Takeoff,
            ..Default::default()
        };
        i.dist_to_threshold = 900e3;
        for _ in 0..100 {
            assert_eq!(m.update(&i, dt), TO);
        }
        i.height = 130.0;
        assert_eq!(m.update(&i, dt), CL);
        // Level-off with hysteresis: capture inside 60 m, release only beyond 150 m.
        i.planned = PhaseKind::Level;
        i.height = 11_000.0;
        i.h_err = 100.0;
        assert_eq!(m.update(&i, dt), CL);
        i.h_err = 50.0;
        assert_eq!(m.update(&i, dt), CR);
        i.h_err = 120.0; // inside the band: stays in CR
        assert_eq!(m.update(&i, dt), CR);
        i.h_err = -120.0;
        assert_eq!(m.update(&i, dt), CR);
        i.h_err = -200.0;
        assert_eq!(m.update(&i, dt), DE);
        // Approach by distance with hysteresis 25 km on / 35 km off.
        i.planned = PhaseKind::Descent;
        i.height = 900.0;
        i.dist_to_threshold = 30e3;
        assert_eq!(m.update(&i, dt), DE);
        i.dist_to_threshold = 24e3;
        assert_eq!(m.update(&i, dt), AP);
        i.dist_to_threshold = 30e3; // inside the band: stays AP
        assert_eq!(m.update(&i, dt), AP);
        i.dist_to_threshold = 3e3;
        // Touchdown: WOW debounced 0.3 s.
        i.wow = true;
        for _ in 0..14 {
            assert_eq!(m.update(&i, dt), AP);
        }
        for _ in 0..5 {
            m.update(&i, dt);
        }
        assert_eq!(m.state, LD);
        assert!(m.landed);
        // Rollout slows down to taxi, then stops after the plan ended.
        i.gs = 10.0;
        assert_eq!(m.update(&i, dt), TA);
        i.plan_finished = true;
        i.gs = 0.05;
        for _ in 0..49 {
            m.update(&i, dt);
        }
        assert!(!m.finished);
        m.update(&i, dt);
        m.update(&i, dt);
        assert!(m.finished);
    }

    #[test]
    fn wow_glitch_does_not_trigger_landing() {
        let mut m = StateMachine::new(Thresholds::default());
        let mut i = StateInputs {
            wow: false,
            height: 5.0,
            planned: PhaseKind::Approach,
            dist_to_threshold: 0.0,
            ..Default::default()
        };
        m.update(&i, 0.02);
        assert_eq!(m.state, AP);
        i.wow = true;
        for _ in 0..10 {
            m.update(&i, 0.02);
        }
        i.wow = false;
        for _ in 0..10 {
            m.update(&i, 0.02);
        }
        assert_eq!(m.state, AP);
    }
}
