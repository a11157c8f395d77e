//! The variable table of the `FlightControl` FMU (names of docs/interfaces.md).
//!
//! Value references are dense per type (build-fmu rule). Inputs are the sensor
//! signals of the airframe and the landing gear; outputs are the surface, engine
//! and gear commands, the flight state and the guidance signals. The FCS is
//! discrete-time, so no output has direct feed-through.
#![forbid(unsafe_code)]

use build_fmu::{EnumItem, EnumType, VarSpec};
use std::f64::consts::{FRAC_PI_2, PI};

/// Start value of `nav.lat`: the departure point of the city-pair mission (rad).
pub const DEPARTURE_LAT: f64 = 52.4339 * PI / 180.0;
/// Start value of `nav.lon` (rad).
pub const DEPARTURE_LON: f64 = 22.9744 * PI / 180.0;
/// Start value of `att.psi` and `nav.track`: departure course (rad).
pub const DEPARTURE_COURSE: f64 = 260.84 * PI / 180.0;
/// Start value of `nav.h`: the threshold elevation of EDDF 25C, 364 ft (m).
pub const DEPARTURE_H: f64 = 364.0 * 0.3048;

/// Value references.
pub mod vr {
    // ---- Real: outputs --------------------------------------------------------------
    /// `cmd.elevator`.
    pub const ELEVATOR: u32 = 0;
    /// `cmd.stabilizer`.
    pub const STABILIZER: u32 = 1;
    /// `cmd.aileron.left`.
    pub const AILERON_LEFT: u32 = 2;
    /// `cmd.aileron.right`.
    pub const AILERON_RIGHT: u32 = 3;
    /// `cmd.rudder`.
    pub const RUDDER: u32 = 4;
    /// `cmd.spoiler`.
    pub const SPOILER: u32 = 5;
    /// `cmd.flap`.
    pub const FLAP: u32 = 6;
    /// `eng[1].throttle`.
    pub const THROTTLE1: u32 = 7;
    /// `eng[2].throttle`.
    pub const THROTTLE2: u32 = 8;
    /// `eng[1].reverse`.
    pub const REVERSE1: u32 = 9;
    /// `eng[2].reverse`.
    pub const REVERSE2: u32 = 10;
    /// `brake.left`.
    pub const BRAKE_LEFT: u32 = 11;
    /// `brake.right`.
    pub const BRAKE_RIGHT: u32 = 12;
    /// `steer.cmd`.
    pub const STEER: u32 = 13;
    /// `fms.h_cmd`.
    pub const H_CMD: u32 = 14;
    /// `fms.gamma_cmd`.
    pub const GAMMA_CMD: u32 = 15;
    /// `fms.v_cmd`.
    pub const V_CMD: u32 = 16;
    /// `fms.chi_cmd`.
    pub const CHI_CMD: u32 = 17;
    /// `fms.beta_cmd`.
    pub const BETA_CMD: u32 = 18;
    /// `fms.theta_cmd`.
    pub const THETA_CMD: u32 = 19;
    /// `fms.phi_cmd`.
    pub const PHI_CMD: u32 = 20;
    /// `fms.t_ref`.
    pub const T_REF: u32 = 21;
    /// `fms.dist_to_go`.
    pub const DIST_TO_GO: u32 = 22;
    /// `fms.along_track`.
    pub const ALONG_TRACK: u32 = 23;
    /// `fms.cross_track`.
    pub const CROSS_TRACK: u32 = 24;
    // ---- Real: inputs ---------------------------------------------------------------
    /// `air.tas`.
    pub const TAS: u32 = 25;
    /// `air.cas`.
    pub const CAS: u32 = 26;
    /// `air.mach`.
    pub const MACH: u32 = 27;
    /// `air.alpha`.
    pub const ALPHA: u32 = 28;
    /// `air.beta`.
    pub const BETA: u32 = 29;
    /// `air.h_pressure`.
    pub const H_PRESSURE: u32 = 30;
    /// `imu.p`.
    pub const P: u32 = 31;
    /// `imu.q`.
    pub const Q: u32 = 32;
    /// `imu.r`.
    pub const R: u32 = 33;
    /// `imu.ax`.
    pub const AX: u32 = 34;
    /// `imu.ay`.
    pub const AY: u32 = 35;
    /// `imu.az`.
    pub const AZ: u32 = 36;
    /// `att.phi`.
    pub const PHI: u32 = 37;
    /// `att.theta`.
    pub const THETA: u32 = 38;
    /// `att.psi`.
    pub const PSI: u32 = 39;
    /// `nav.lat`.
    pub const LAT: u32 = 40;
    /// `nav.lon`.
    pub const LON: u32 = 41;
    /// `nav.h`.
    pub const H: u32 = 42;
    /// `nav.vn`.
    pub const VN: u32 = 43;
    /// `nav.ve`.
    pub const VE: u32 = 44;
    /// `nav.vd`.
    pub const VD: u32 = 45;
    /// `nav.gs`.
    pub const GS: u32 = 46;
    /// `nav.track`.
    pub const TRACK: u32 = 47;
    /// `radio.alt`.
    pub const RADIO_ALT: u32 = 48;
    /// `ils.loc_dev`.
    pub const LOC_DEV: u32 = 49;
    /// `ils.gs_dev`.
    pub const GS_DEV: u32 = 50;
    // ---- Real: parameters -----------------------------------------------------------
    /// `decision_speed`.
    pub const DECISION_SPEED: u32 = 51;
    /// `vr`.
    pub const VR: u32 = 52;
    /// `v2`.
    pub const V2: u32 = 53;
    /// `v_app`.
    pub const V_APP: u32 = 54;
    /// `fcs.rate`.
    pub const RATE: u32 = 55;
    /// `phi_max`.
    pub const PHI_MAX: u32 = 56;
    /// `trim.elevator` (input).
    pub const TRIM_ELEVATOR: u32 = 57;
    /// `trim.throttle` (input).
    pub const TRIM_THROTTLE: u32 = 58;
    /// `turn.time` (parameter).
    pub const TURN_TIME: u32 = 59;
    /// `turn.angle` (parameter).
    pub const TURN_ANGLE: u32 = 60;

    // ---- Integer / Enumeration ------------------------------------------------------
    /// `fms.state` (FlightState).
    pub const STATE: u32 = 0;
    /// `mode` (FcsMode).
    pub const MODE: u32 = 1;

    // ---- Boolean --------------------------------------------------------------------
    /// `gear.down`.
    pub const GEAR_DOWN: u32 = 0;
    /// `fms.finished`.
    pub const FINISHED: u32 = 1;
    /// `ils.valid`.
    pub const ILS_VALID: u32 = 2;
    /// `gear.wow`.
    pub const WOW: u32 = 3;
    /// `stop_when_finished`.
    pub const STOP_WHEN_FINISHED: u32 = 4;
    /// `taxi_in`.
    pub const TAXI_IN: u32 = 5;

    // ---- String ---------------------------------------------------------------------
    /// `mission`.
    pub const MISSION: u32 = 0;
}

/// Enumeration types: the flight state and the operating mode.
pub const ENUMERATIONS: &[EnumType] = &[
    EnumType {
        name: "FlightState",
        description: "Flight state of the flight management (paper §4.1)",
        items: &[
            EnumItem {
                name: "UN",
                value: 1,
                description: "Undefined (initial state)",
            },
            EnumItem {
                name: "RU",
                value: 2,
                description: "Aircraft ramp up",
            },
            EnumItem {
                name: "TA",
                value: 3,
                description: "Taxi",
            },
            EnumItem {
                name: "TO",
                value: 4,
                description: "Take-off (and rejected take-off)",
            },
            EnumItem {
                name: "CL",
                value: 5,
                description: "Climb",
            },
            EnumItem {
                name: "CR",
                value: 6,
                description: "Cruise",
            },
            EnumItem {
                name: "DE",
                value: 7,
                description: "Descent",
            },
            EnumItem {
                name: "AP",
                value: 8,
                description: "Approach, glide slope and flare",
            },
            EnumItem {
                name: "LD",
                value: 9,
                description: "Landing and rollout",
            },
        ],
    },
    EnumType {
        name: "FcsMode",
        description: "Operating mode of the flight control",
        items: &[
            EnumItem {
                name: "Mission",
                value: 1,
                description: "Fly the mission",
            },
            EnumItem {
                name: "RejectedTakeoff",
                value: 2,
                description: "Reject the take-off when the ground speed passes decision_speed",
            },
            EnumItem {
                name: "CourseChange",
                value: 3,
                description: "Cruise test: hold altitude, speed and course, change the course by turn.angle at turn.time",
            },
        ],
    },
];

const fn cmd(name: &'static str, vr: u32, unit: &'static str, d: &'static str) -> VarSpec {
    VarSpec::real(name, vr)
        .output()
        .no_feedthrough()
        .unit(unit)
        .describe(d)
}

const fn input(
    name: &'static str,
    vr: u32,
    start: f64,
    unit: &'static str,
    d: &'static str,
) -> VarSpec {
    VarSpec::real(name, vr)
        .input()
        .start_real(start)
        .unit(unit)
        .describe(d)
}

/// The variable table.
pub const VARIABLES: &[VarSpec] = &[
    // Surface commands (FlightControl → Actuators).
    cmd(
        "cmd.elevator",
        vr::ELEVATOR,
        "rad",
        "Elevator command, trailing edge down positive",
    )
    .display("deg"),
    cmd(
        "cmd.stabilizer",
        vr::STABILIZER,
        "rad",
        "Stabiliser command, trailing edge down (leading edge up, nose-down trim) positive",
    )
    .display("deg"),
    cmd(
        "cmd.aileron.left",
        vr::AILERON_LEFT,
        "rad",
        "Left aileron command, trailing edge down positive",
    )
    .display("deg"),
    cmd(
        "cmd.aileron.right",
        vr::AILERON_RIGHT,
        "rad",
        "Right aileron command, trailing edge down positive",
    )
    .display("deg"),
    cmd(
        "cmd.rudder",
        vr::RUDDER,
        "rad",
        "Rudder command, trailing edge left positive",
    )
    .display("deg"),
    cmd(
        "cmd.spoiler",
        vr::SPOILER,
        "rad",
        "Spoiler command, up positive",
    )
    .display("deg"),
    cmd(
        "cmd.flap",
        vr::FLAP,
        "rad",
        "Flap command, trailing edge down positive",
    )
    .display("deg"),
    // Engine commands (FlightControl → Airframe).
    cmd(
        "eng[1].throttle",
        vr::THROTTLE1,
        "1",
        "Throttle of engine 1, 0 idle .. 1 take-off thrust",
    ),
    cmd(
        "eng[2].throttle",
        vr::THROTTLE2,
        "1",
        "Throttle of engine 2, 0 idle .. 1 take-off thrust",
    ),
    cmd(
        "eng[1].reverse",
        vr::REVERSE1,
        "1",
        "Thrust-reverser deployment of engine 1, 0..1",
    ),
    cmd(
        "eng[2].reverse",
        vr::REVERSE2,
        "1",
        "Thrust-reverser deployment of engine 2, 0..1",
    ),
    // Gear commands (FlightControl → LandingGear).
    cmd(
        "brake.left",
        vr::BRAKE_LEFT,
        "1",
        "Left main-gear brake command, 0..1",
    ),
    cmd(
        "brake.right",
        vr::BRAKE_RIGHT,
        "1",
        "Right main-gear brake command, 0..1",
    ),
    cmd(
        "steer.cmd",
        vr::STEER,
        "rad",
        "Nose-wheel steering angle command, positive turns right",
    )
    .display("deg"),
    VarSpec::boolean("gear.down", vr::GEAR_DOWN)
        .output()
        .no_feedthrough()
        .describe("Landing gear down command"),
    // Flight management.
    VarSpec::enumeration("fms.state", vr::STATE, "FlightState")
        .output()
        .no_feedthrough()
        .describe("Flight state"),
    VarSpec::boolean("fms.finished", vr::FINISHED)
        .output()
        .no_feedthrough()
        .describe("Mission finished: landed and stopped, or rejected take-off stopped"),
    cmd(
        "fms.h_cmd",
        vr::H_CMD,
        "m",
        "Altitude command of the trajectory, above the ellipsoid",
    )
    .display("ft"),
    cmd(
        "fms.gamma_cmd",
        vr::GAMMA_CMD,
        "rad",
        "Flight-path-angle command",
    )
    .display("deg"),
    cmd(
        "fms.v_cmd",
        vr::V_CMD,
        "m/s",
        "Speed command (TAS in flight, ground speed on ground)",
    )
    .display("kt"),
    cmd("fms.chi_cmd", vr::CHI_CMD, "rad", "Course command, true").display("deg"),
    cmd("fms.beta_cmd", vr::BETA_CMD, "rad", "Sideslip command").display("deg"),
    cmd(
        "fms.theta_cmd",
        vr::THETA_CMD,
        "rad",
        "Pitch-attitude demand of the inner loop",
    )
    .display("deg"),
    cmd(
        "fms.phi_cmd",
        vr::PHI_CMD,
        "rad",
        "Bank demand of the inner loop",
    )
    .display("deg"),
    cmd(
        "fms.t_ref",
        vr::T_REF,
        "s",
        "Reference time on the planned trajectory",
    )
    .display("min"),
    cmd(
        "fms.dist_to_go",
        vr::DIST_TO_GO,
        "m",
        "Distance to the destination threshold along the track",
    )
    .display("NM"),
    cmd(
        "fms.along_track",
        vr::ALONG_TRACK,
        "m",
        "Along-track distance from the departure point",
    )
    .display("NM"),
    cmd(
        "fms.cross_track",
        vr::CROSS_TRACK,
        "m",
        "Cross-track distance from the planned track, right positive",
    ),
    // Air data.
    input("air.tas", vr::TAS, 0.0, "m/s", "True airspeed")
        .range(0.0, 1000.0)
        .display("kt"),
    input("air.cas", vr::CAS, 0.0, "m/s", "Calibrated airspeed")
        .range(0.0, 1000.0)
        .display("kt"),
    input("air.mach", vr::MACH, 0.0, "1", "Mach number").range(0.0, 1.0),
    input("air.alpha", vr::ALPHA, 0.0, "rad", "Angle of attack")
        .range(-PI, PI)
        .display("deg"),
    input("air.beta", vr::BETA, 0.0, "rad", "Angle of sideslip")
        .range(-PI, PI)
        .display("deg"),
    input(
        "air.h_pressure",
        vr::H_PRESSURE,
        DEPARTURE_H,
        "m",
        "Pressure altitude (ISA)",
    )
    .range(-2000.0, 30000.0)
    .display("ft"),
    // Inertial.
    input("imu.p", vr::P, 0.0, "rad/s", "Roll rate, body axes")
        .range(-100.0, 100.0)
        .display("deg/s"),
    input("imu.q", vr::Q, 0.0, "rad/s", "Pitch rate, body axes")
        .range(-100.0, 100.0)
        .display("deg/s"),
    input("imu.r", vr::R, 0.0, "rad/s", "Yaw rate, body axes")
        .range(-100.0, 100.0)
        .display("deg/s"),
    input("imu.ax", vr::AX, 0.0, "m/s2", "Specific force, body x")
        .range(-1000.0, 1000.0)
        .display("g"),
    input("imu.ay", vr::AY, 0.0, "m/s2", "Specific force, body y")
        .range(-1000.0, 1000.0)
        .display("g"),
    input(
        "imu.az",
        vr::AZ,
        -9.80665,
        "m/s2",
        "Specific force, body z (−g in level flight)",
    )
    .range(-1000.0, 1000.0)
    .display("g"),
    // Attitude.
    input("att.phi", vr::PHI, 0.0, "rad", "Bank angle (3-2-1 Euler)")
        .range(-PI, PI)
        .display("deg"),
    input(
        "att.theta",
        vr::THETA,
        0.0,
        "rad",
        "Pitch angle (3-2-1 Euler)",
    )
    .range(-FRAC_PI_2, FRAC_PI_2)
    .display("deg"),
    input(
        "att.psi",
        vr::PSI,
        DEPARTURE_COURSE,
        "rad",
        "True heading (3-2-1 Euler)",
    )
    .range(-2.0 * PI, 2.0 * PI)
    .display("deg"),
    // Navigation.
    input(
        "nav.lat",
        vr::LAT,
        DEPARTURE_LAT,
        "rad",
        "Geodetic latitude (WGS-84)",
    )
    .range(-FRAC_PI_2, FRAC_PI_2)
    .display("deg"),
    input(
        "nav.lon",
        vr::LON,
        DEPARTURE_LON,
        "rad",
        "Longitude (WGS-84)",
    )
    .range(-2.0 * PI, 2.0 * PI)
    .display("deg"),
    input(
        "nav.h",
        vr::H,
        DEPARTURE_H,
        "m",
        "Altitude above the WGS-84 ellipsoid",
    )
    .range(-2000.0, 30000.0)
    .display("ft"),
    input("nav.vn", vr::VN, 0.0, "m/s", "North velocity")
        .range(-2000.0, 2000.0)
        .display("kt"),
    input("nav.ve", vr::VE, 0.0, "m/s", "East velocity")
        .range(-2000.0, 2000.0)
        .display("kt"),
    input("nav.vd", vr::VD, 0.0, "m/s", "Down velocity")
        .range(-2000.0, 2000.0)
        .display("ft/min"),
    input("nav.gs", vr::GS, 0.0, "m/s", "Ground speed")
        .range(0.0, 1000.0)
        .display("kt"),
    input(
        "nav.track",
        vr::TRACK,
        DEPARTURE_COURSE,
        "rad",
        "Track over ground, true",
    )
    .range(-2.0 * PI, 2.0 * PI)
    .display("deg"),
    input(
        "radio.alt",
        vr::RADIO_ALT,
        0.0,
        "m",
        "Radio height above the runway",
    )
    // The airframe's radio altitude is the height above the runway plane, which far from
    // the runway includes the Earth's curvature (90 km at 1 000 km): a wide range that
    // still refuses absurd values.
    .range(-1000.0, 1.0e7)
    .display("ft"),
    // ILS and gear.
    input(
        "ils.loc_dev",
        vr::LOC_DEV,
        0.0,
        "rad",
        "Localizer deviation, positive aircraft right of the course",
    )
    .range(-PI, PI)
    .display("deg"),
    input(
        "ils.gs_dev",
        vr::GS_DEV,
        0.0,
        "rad",
        "Glide-slope deviation, positive aircraft above the path",
    )
    .range(-PI, PI)
    .display("deg"),
    VarSpec::boolean("ils.valid", vr::ILS_VALID)
        .input()
        .start_bool(false)
        .describe("Localizer and glide-slope signals valid"),
    VarSpec::boolean("gear.wow", vr::WOW)
        .input()
        .start_bool(true)
        .describe("Weight on wheels, any gear, debounced"),
    // Initial trim of the airframe.
    input(
        "trim.elevator",
        vr::TRIM_ELEVATOR,
        0.0,
        "rad",
        "Elevator of the airframe's initial trim, added to the elevator command (connect from the airframe's trim.elevator with absolute inputs)",
    )
    .range(-1.0, 1.0)
    .display("deg"),
    input(
        "trim.throttle",
        vr::TRIM_THROTTLE,
        0.0,
        "1",
        "Throttle of the airframe's initial trim: initial autothrust throttle when the FCS starts in flight",
    )
    .range(0.0, 1.0),
    // Parameters.
    VarSpec::string("mission", vr::MISSION)
        .parameter()
        .start_str("city-pair")
        .describe("Mission name: the file missions/<name>.toml in the FMU resources"),
    VarSpec::enumeration("mode", vr::MODE, "FcsMode")
        .parameter()
        .start_int(1)
        .describe("Operating mode"),
    VarSpec::real("decision_speed", vr::DECISION_SPEED)
        .parameter()
        .start_real(100.0 * 1852.0 / 3600.0)
        .range(0.0, 150.0)
        .unit("m/s")
        .display("kt")
        .describe("Ground speed above which the take-off is rejected in mode RejectedTakeoff"),
    VarSpec::real("vr", vr::VR)
        .parameter()
        .start_real(142.0 * 1852.0 / 3600.0)
        .range(30.0, 150.0)
        .unit("m/s")
        .display("kt")
        .describe("Rotation speed VR (CAS)"),
    VarSpec::real("v2", vr::V2)
        .parameter()
        .start_real(147.0 * 1852.0 / 3600.0)
        .range(30.0, 150.0)
        .unit("m/s")
        .display("kt")
        .describe("Take-off safety speed V2 (CAS)"),
    VarSpec::real("v_app", vr::V_APP)
        .parameter()
        .start_real(137.0 * 1852.0 / 3600.0)
        .range(30.0, 150.0)
        .unit("m/s")
        .display("kt")
        .describe("Final approach speed (CAS)"),
    VarSpec::real("phi_max", vr::PHI_MAX)
        .parameter()
        .start_real(45.0 * PI / 180.0)
        .range(0.0, 45.0 * PI / 180.0)
        .unit("rad")
        .display("deg")
        .describe("Bank limit of the lateral autopilot"),
    VarSpec::real("fcs.rate", vr::RATE)
        .parameter()
        .start_real(50.0)
        .range(10.0, 1000.0)
        .unit("1/s")
        .describe("Rate of the discrete-time FCS (Hz); the gains were checked at 50 Hz"),
    VarSpec::real("turn.time", vr::TURN_TIME)
        .parameter()
        .start_real(50.0)
        .range(0.0, 1.0e6)
        .unit("s")
        .describe("Mode CourseChange: time of the course change after the start"),
    VarSpec::real("turn.angle", vr::TURN_ANGLE)
        .parameter()
        .start_real(45.0 * PI / 180.0)
        .range(-PI, PI)
        .unit("rad")
        .display("deg")
        .describe("Mode CourseChange: course change, positive to the right"),
    VarSpec::boolean("stop_when_finished", vr::STOP_WHEN_FINISHED)
        .parameter()
        .start_bool(true)
        .describe("End the simulation (fmi2Terminated) when fms.finished becomes true"),
    VarSpec::boolean("taxi_in", vr::TAXI_IN)
        .parameter()
        .start_bool(true)
        .describe("Taxi in after the landing as planned; false: stop on the runway after the landing roll"),
];
