//! The `LandingGear` variable table (names as in docs/interfaces.md plus per-gear outputs).
//!
//! Value references are dense per type: Reals, Integers + Enumerations, Booleans, Strings.

#![forbid(unsafe_code)]

use build_fmu::{EnumItem, EnumType, VarSpec};

/// Value references.
pub mod vr {
    /// CG x in the runway frame.
    pub const KIN_RWY_X: u32 = 0;
    /// CG y in the runway frame.
    pub const KIN_RWY_Y: u32 = 1;
    /// CG z in the runway frame (down; negative above the runway).
    pub const KIN_RWY_Z: u32 = 2;
    /// Roll relative to the runway frame.
    pub const KIN_RWY_PHI: u32 = 3;
    /// Pitch relative to the runway frame.
    pub const KIN_RWY_THETA: u32 = 4;
    /// Yaw relative to the runway frame.
    pub const KIN_RWY_PSI: u32 = 5;
    /// CG velocity relative to the runway, body x.
    pub const KIN_RWY_U: u32 = 6;
    /// CG velocity relative to the runway, body y.
    pub const KIN_RWY_V: u32 = 7;
    /// CG velocity relative to the runway, body z.
    pub const KIN_RWY_W: u32 = 8;
    /// Body roll rate relative to the runway.
    pub const KIN_RWY_P: u32 = 9;
    /// Body pitch rate relative to the runway.
    pub const KIN_RWY_Q: u32 = 10;
    /// Body yaw rate relative to the runway.
    pub const KIN_RWY_R: u32 = 11;
    /// CG x relative to the structural reference R.
    pub const MASS_CG_X: u32 = 12;
    /// CG y relative to R.
    pub const MASS_CG_Y: u32 = 13;
    /// CG z relative to R.
    pub const MASS_CG_Z: u32 = 14;
    /// Left brake command.
    pub const BRAKE_LEFT: u32 = 15;
    /// Right brake command.
    pub const BRAKE_RIGHT: u32 = 16;
    /// Nose-wheel steering command.
    pub const STEER_CMD: u32 = 17;
    /// Contaminant depth.
    pub const WATER_DEPTH: u32 = 18;
    /// Total gear force at the CG, body x.
    pub const GEAR_FORCE_X: u32 = 19;
    /// Total gear force at the CG, body y.
    pub const GEAR_FORCE_Y: u32 = 20;
    /// Total gear force at the CG, body z.
    pub const GEAR_FORCE_Z: u32 = 21;
    /// Total gear moment about the CG, body x.
    pub const GEAR_MOMENT_L: u32 = 22;
    /// Total gear moment about the CG, body y.
    pub const GEAR_MOMENT_M: u32 = 23;
    /// Total gear moment about the CG, body z.
    pub const GEAR_MOMENT_N: u32 = 24;
    /// nose gear: Ground force on the aircraft, body x.
    pub const GEAR_NOSE_FORCE_X: u32 = 25;
    /// nose gear: Ground force, body y.
    pub const GEAR_NOSE_FORCE_Y: u32 = 26;
    /// nose gear: Ground force, body z.
    pub const GEAR_NOSE_FORCE_Z: u32 = 27;
    /// nose gear: Strut stroke, 0 = fully extended.
    pub const GEAR_NOSE_STRUT_DEFLECTION: u32 = 28;
    /// nose gear: Strut stroke rate, positive compressing.
    pub const GEAR_NOSE_STRUT_RATE: u32 = 29;
    /// nose gear: Strut force, positive in compression.
    pub const GEAR_NOSE_STRUT_FORCE: u32 = 30;
    /// nose gear: Tyre vertical deflection.
    pub const GEAR_NOSE_TYRE_DEFLECTION: u32 = 31;
    /// nose gear: Tyre-runway normal force.
    pub const GEAR_NOSE_NORMAL_FORCE: u32 = 32;
    /// nose gear: Wheel spin rate.
    pub const GEAR_NOSE_WHEEL_SPEED: u32 = 33;
    /// nose gear: Longitudinal slip ratio, positive braking.
    pub const GEAR_NOSE_SLIP: u32 = 34;
    /// nose gear: Tyre slip angle.
    pub const GEAR_NOSE_SLIP_ANGLE: u32 = 35;
    /// nose gear: Brake torque after anti-skid.
    pub const GEAR_NOSE_BRAKE_TORQUE: u32 = 36;
    /// left gear: Ground force on the aircraft, body x.
    pub const GEAR_LEFT_FORCE_X: u32 = 37;
    /// left gear: Ground force, body y.
    pub const GEAR_LEFT_FORCE_Y: u32 = 38;
    /// left gear: Ground force, body z.
    pub const GEAR_LEFT_FORCE_Z: u32 = 39;
    /// left gear: Strut stroke, 0 = fully extended.
    pub const GEAR_LEFT_STRUT_DEFLECTION: u32 = 40;
    /// left gear: Strut stroke rate, positive compressing.
    pub const GEAR_LEFT_STRUT_RATE: u32 = 41;
    /// left gear: Strut force, positive in compression.
    pub const GEAR_LEFT_STRUT_FORCE: u32 = 42;
    /// left gear: Tyre vertical deflection.
    pub const GEAR_LEFT_TYRE_DEFLECTION: u32 = 43;
    /// left gear: Tyre-runway normal force.
    pub const GEAR_LEFT_NORMAL_FORCE: u32 = 44;
    /// left gear: Wheel spin rate.
    pub const GEAR_LEFT_WHEEL_SPEED: u32 = 45;
    /// left gear: Longitudinal slip ratio, positive braking.
    pub const GEAR_LEFT_SLIP: u32 = 46;
    /// left gear: Tyre slip angle.
    pub const GEAR_LEFT_SLIP_ANGLE: u32 = 47;
    /// left gear: Brake torque after anti-skid.
    pub const GEAR_LEFT_BRAKE_TORQUE: u32 = 48;
    /// right gear: Ground force on the aircraft, body x.
    pub const GEAR_RIGHT_FORCE_X: u32 = 49;
    /// right gear: Ground force, body y.
    pub const GEAR_RIGHT_FORCE_Y: u32 = 50;
    /// right gear: Ground force, body z.
    pub const GEAR_RIGHT_FORCE_Z: u32 = 51;
    /// right gear: Strut stroke, 0 = fully extended.
    pub const GEAR_RIGHT_STRUT_DEFLECTION: u32 = 52;
    /// right gear: Strut stroke rate, positive compressing.
    pub const GEAR_RIGHT_STRUT_RATE: u32 = 53;
    /// right gear: Strut force, positive in compression.
    pub const GEAR_RIGHT_STRUT_FORCE: u32 = 54;
    /// right gear: Tyre vertical deflection.
    pub const GEAR_RIGHT_TYRE_DEFLECTION: u32 = 55;
    /// right gear: Tyre-runway normal force.
    pub const GEAR_RIGHT_NORMAL_FORCE: u32 = 56;
    /// right gear: Wheel spin rate.
    pub const GEAR_RIGHT_WHEEL_SPEED: u32 = 57;
    /// right gear: Longitudinal slip ratio, positive braking.
    pub const GEAR_RIGHT_SLIP: u32 = 58;
    /// right gear: Tyre slip angle.
    pub const GEAR_RIGHT_SLIP_ANGLE: u32 = 59;
    /// right gear: Brake torque after anti-skid.
    pub const GEAR_RIGHT_BRAKE_TORQUE: u32 = 60;
    /// Nose-wheel steering angle.
    pub const GEAR_NOSE_STEER_ANGLE: u32 = 61;
    /// First per-gear Real output (12 per gear: nose, left, right).
    pub const FIRST_LEG_OUTPUT: u32 = 25;
    /// Number of Real variables.
    pub const N_REAL: u32 = 62;
    /// Integer/Enumeration parameter.
    pub const RUNWAY_CONDITION: u32 = 0;
    /// Integer/Enumeration parameter.
    pub const RUNWAY_RCAM: u32 = 1;
    /// Integer/Enumeration parameter.
    pub const ANTISKID: u32 = 2;
    /// Boolean `gear.down`.
    pub const GEAR_DOWN: u32 = 0;
    /// Boolean `gear.wow`.
    pub const GEAR_WOW: u32 = 1;
    /// Boolean `gear.nose.wow`.
    pub const GEAR_NOSE_WOW: u32 = 2;
    /// Boolean `gear.left.wow`.
    pub const GEAR_LEFT_WOW: u32 = 3;
    /// Boolean `gear.right.wow`.
    pub const GEAR_RIGHT_WOW: u32 = 4;
    /// Boolean parameter `numerics.free_air_shortcut`.
    pub const FREE_AIR_SHORTCUT: u32 = 5;
    /// Boolean parameter `numerics.rest_shortcut`.
    pub const REST_SHORTCUT: u32 = 6;
    /// String parameter `aircraft`.
    pub const AIRCRAFT: u32 = 0;
}

/// Number of Real outputs per gear leg.
pub const PER_LEG: usize = 12;

/// The variable table.
pub const VARIABLES: &[VarSpec] = &[
    VarSpec::real("kin.rwy.x", vr::KIN_RWY_X)
        .input()
        .start_real(0.0)
        .range(-4.0e7, 4.0e7)
        .unit("m")
        .describe("CG x in the runway frame"),
    VarSpec::real("kin.rwy.y", vr::KIN_RWY_Y)
        .input()
        .start_real(0.0)
        .range(-4.0e7, 4.0e7)
        .unit("m")
        .describe("CG y in the runway frame"),
    VarSpec::real("kin.rwy.z", vr::KIN_RWY_Z)
        .input()
        .start_real(-2.591)
        .range(-4.0e7, 4.0e7)
        .unit("m")
        .describe("CG z in the runway frame (down; negative above the runway)"),
    VarSpec::real("kin.rwy.phi", vr::KIN_RWY_PHI)
        .input()
        .start_real(0.0)
        .range(-std::f64::consts::PI, std::f64::consts::PI)
        .unit("rad")
        .display("deg")
        .describe("Roll relative to the runway frame"),
    VarSpec::real("kin.rwy.theta", vr::KIN_RWY_THETA)
        .input()
        .start_real(0.0)
        .range(-std::f64::consts::PI, std::f64::consts::PI)
        .unit("rad")
        .display("deg")
        .describe("Pitch relative to the runway frame"),
    VarSpec::real("kin.rwy.psi", vr::KIN_RWY_PSI)
        .input()
        .start_real(0.0)
        .range(-2.0 * std::f64::consts::PI, 2.0 * std::f64::consts::PI)
        .unit("rad")
        .display("deg")
        .describe("Yaw relative to the runway frame"),
    VarSpec::real("kin.rwy.u", vr::KIN_RWY_U)
        .input()
        .start_real(0.0)
        .range(-3000.0, 3000.0)
        .unit("m/s")
        .display("kt")
        .describe("CG velocity relative to the runway, body x"),
    VarSpec::real("kin.rwy.v", vr::KIN_RWY_V)
        .input()
        .start_real(0.0)
        .range(-3000.0, 3000.0)
        .unit("m/s")
        .describe("CG velocity relative to the runway, body y"),
    VarSpec::real("kin.rwy.w", vr::KIN_RWY_W)
        .input()
        .start_real(0.0)
        .range(-3000.0, 3000.0)
        .unit("m/s")
        .describe("CG velocity relative to the runway, body z"),
    VarSpec::real("kin.rwy.p", vr::KIN_RWY_P)
        .input()
        .start_real(0.0)
        .range(-100.0, 100.0)
        .unit("rad/s")
        .display("deg/s")
        .describe("Body roll rate relative to the runway"),
    VarSpec::real("kin.rwy.q", vr::KIN_RWY_Q)
        .input()
        .start_real(0.0)
        .range(-100.0, 100.0)
        .unit("rad/s")
        .display("deg/s")
        .describe("Body pitch rate relative to the runway"),
    VarSpec::real("kin.rwy.r", vr::KIN_RWY_R)
        .input()
        .start_real(0.0)
        .range(-100.0, 100.0)
        .unit("rad/s")
        .display("deg/s")
        .describe("Body yaw rate relative to the runway"),
    VarSpec::real("mass.cg.x", vr::MASS_CG_X)
        .input()
        .start_real(-17.665)
        .range(-200.0, 200.0)
        .unit("m")
        .describe("CG x relative to the structural reference R"),
    VarSpec::real("mass.cg.y", vr::MASS_CG_Y)
        .input()
        .start_real(0.0)
        .range(-200.0, 200.0)
        .unit("m")
        .describe("CG y relative to R"),
    VarSpec::real("mass.cg.z", vr::MASS_CG_Z)
        .input()
        .start_real(1.648)
        .range(-200.0, 200.0)
        .unit("m")
        .describe("CG z relative to R"),
    VarSpec::real("brake.left", vr::BRAKE_LEFT)
        .input()
        .start_real(0.0)
        .range(0.0, 1.0)
        .unit("1")
        .describe("Left brake command, 0..1"),
    VarSpec::real("brake.right", vr::BRAKE_RIGHT)
        .input()
        .start_real(0.0)
        .range(0.0, 1.0)
        .unit("1")
        .describe("Right brake command, 0..1"),
    VarSpec::real("steer.cmd", vr::STEER_CMD)
        .input()
        .start_real(0.0)
        .range(-std::f64::consts::PI, std::f64::consts::PI)
        .unit("rad")
        .display("deg")
        .describe("Nose-wheel steering command, positive turns right"),
    VarSpec::real("runway.depth", vr::WATER_DEPTH)
        .parameter()
        .start_real(0.0)
        .range(0.0, 0.5)
        .unit("m")
        .display("mm")
        .describe("Contaminant depth (standing water, slush, loose snow)"),
    VarSpec::real("gear.force.x", vr::GEAR_FORCE_X)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("Total gear force at the CG, body x"),
    VarSpec::real("gear.force.y", vr::GEAR_FORCE_Y)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("Total gear force at the CG, body y"),
    VarSpec::real("gear.force.z", vr::GEAR_FORCE_Z)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("Total gear force at the CG, body z"),
    VarSpec::real("gear.moment.l", vr::GEAR_MOMENT_L)
        .output()
        .no_feedthrough()
        .unit("N.m")
        .display("kN.m")
        .describe("Total gear moment about the CG, body x"),
    VarSpec::real("gear.moment.m", vr::GEAR_MOMENT_M)
        .output()
        .no_feedthrough()
        .unit("N.m")
        .display("kN.m")
        .describe("Total gear moment about the CG, body y"),
    VarSpec::real("gear.moment.n", vr::GEAR_MOMENT_N)
        .output()
        .no_feedthrough()
        .unit("N.m")
        .display("kN.m")
        .describe("Total gear moment about the CG, body z"),
    VarSpec::real("gear.nose.force.x", vr::GEAR_NOSE_FORCE_X)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("nose gear: Ground force on the aircraft, body x"),
    VarSpec::real("gear.nose.force.y", vr::GEAR_NOSE_FORCE_Y)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("nose gear: Ground force, body y"),
    VarSpec::real("gear.nose.force.z", vr::GEAR_NOSE_FORCE_Z)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("nose gear: Ground force, body z"),
    VarSpec::real("gear.nose.strut.deflection", vr::GEAR_NOSE_STRUT_DEFLECTION)
        .output()
        .no_feedthrough()
        .unit("m")
        .describe("nose gear: Strut stroke, 0 = fully extended"),
    VarSpec::real("gear.nose.strut.rate", vr::GEAR_NOSE_STRUT_RATE)
        .output()
        .no_feedthrough()
        .unit("m/s")
        .describe("nose gear: Strut stroke rate, positive compressing"),
    VarSpec::real("gear.nose.strut.force", vr::GEAR_NOSE_STRUT_FORCE)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("nose gear: Strut force, positive in compression"),
    VarSpec::real("gear.nose.tyre.deflection", vr::GEAR_NOSE_TYRE_DEFLECTION)
        .output()
        .no_feedthrough()
        .unit("m")
        .describe("nose gear: Tyre vertical deflection"),
    VarSpec::real("gear.nose.normal_force", vr::GEAR_NOSE_NORMAL_FORCE)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("nose gear: Tyre-runway normal force"),
    VarSpec::real("gear.nose.wheel.speed", vr::GEAR_NOSE_WHEEL_SPEED)
        .output()
        .no_feedthrough()
        .unit("rad/s")
        .display("rpm")
        .describe("nose gear: Wheel spin rate"),
    VarSpec::real("gear.nose.slip", vr::GEAR_NOSE_SLIP)
        .output()
        .no_feedthrough()
        .unit("1")
        .describe("nose gear: Longitudinal slip ratio, positive braking"),
    VarSpec::real("gear.nose.slip_angle", vr::GEAR_NOSE_SLIP_ANGLE)
        .output()
        .no_feedthrough()
        .unit("rad")
        .display("deg")
        .describe("nose gear: Tyre slip angle"),
    VarSpec::real("gear.nose.brake.torque", vr::GEAR_NOSE_BRAKE_TORQUE)
        .output()
        .no_feedthrough()
        .unit("N.m")
        .display("kN.m")
        .describe("nose gear: Brake torque after anti-skid"),
    VarSpec::real("gear.left.force.x", vr::GEAR_LEFT_FORCE_X)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("left gear: Ground force on the aircraft, body x"),
    VarSpec::real("gear.left.force.y", vr::GEAR_LEFT_FORCE_Y)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("left gear: Ground force, body y"),
    VarSpec::real("gear.left.force.z", vr::GEAR_LEFT_FORCE_Z)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("left gear: Ground force, body z"),
    VarSpec::real("gear.left.strut.deflection", vr::GEAR_LEFT_STRUT_DEFLECTION)
        .output()
        .no_feedthrough()
        .unit("m")
        .describe("left gear: Strut stroke, 0 = fully extended"),
    VarSpec::real("gear.left.strut.rate", vr::GEAR_LEFT_STRUT_RATE)
        .output()
        .no_feedthrough()
        .unit("m/s")
        .describe("left gear: Strut stroke rate, positive compressing"),
    VarSpec::real("gear.left.strut.force", vr::GEAR_LEFT_STRUT_FORCE)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("left gear: Strut force, positive in compression"),
    VarSpec::real("gear.left.tyre.deflection", vr::GEAR_LEFT_TYRE_DEFLECTION)
        .output()
        .no_feedthrough()
        .unit("m")
        .describe("left gear: Tyre vertical deflection"),
    VarSpec::real("gear.left.normal_force", vr::GEAR_LEFT_NORMAL_FORCE)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("left gear: Tyre-runway normal force"),
    VarSpec::real("gear.left.wheel.speed", vr::GEAR_LEFT_WHEEL_SPEED)
        .output()
        .no_feedthrough()
        .unit("rad/s")
        .display("rpm")
        .describe("left gear: Wheel spin rate"),
    VarSpec::real("gear.left.slip", vr::GEAR_LEFT_SLIP)
        .output()
        .no_feedthrough()
        .unit("1")
        .describe("left gear: Longitudinal slip ratio, positive braking"),
    VarSpec::real("gear.left.slip_angle", vr::GEAR_LEFT_SLIP_ANGLE)
        .output()
        .no_feedthrough()
        .unit("rad")
        .display("deg")
        .describe("left gear: Tyre slip angle"),
    VarSpec::real("gear.left.brake.torque", vr::GEAR_LEFT_BRAKE_TORQUE)
        .output()
        .no_feedthrough()
        .unit("N.m")
        .display("kN.m")
        .describe("left gear: Brake torque after anti-skid"),
    VarSpec::real("gear.right.force.x", vr::GEAR_RIGHT_FORCE_X)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("right gear: Ground force on the aircraft, body x"),
    VarSpec::real("gear.right.force.y", vr::GEAR_RIGHT_FORCE_Y)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("right gear: Ground force, body y"),
    VarSpec::real("gear.right.force.z", vr::GEAR_RIGHT_FORCE_Z)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("right gear: Ground force, body z"),
    VarSpec::real(
        "gear.right.strut.deflection",
        vr::GEAR_RIGHT_STRUT_DEFLECTION,
    )
    .output()
    .no_feedthrough()
    .unit("m")
    .describe("right gear: Strut stroke, 0 = fully extended"),
    VarSpec::real("gear.right.strut.rate", vr::GEAR_RIGHT_STRUT_RATE)
        .output()
        .no_feedthrough()
        .unit("m/s")
        .describe("right gear: Strut stroke rate, positive compressing"),
    VarSpec::real("gear.right.strut.force", vr::GEAR_RIGHT_STRUT_FORCE)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("right gear: Strut force, positive in compression"),
    VarSpec::real("gear.right.tyre.deflection", vr::GEAR_RIGHT_TYRE_DEFLECTION)
        .output()
        .no_feedthrough()
        .unit("m")
        .describe("right gear: Tyre vertical deflection"),
    VarSpec::real("gear.right.normal_force", vr::GEAR_RIGHT_NORMAL_FORCE)
        .output()
        .no_feedthrough()
        .unit("N")
        .display("kN")
        .describe("right gear: Tyre-runway normal force"),
    VarSpec::real("gear.right.wheel.speed", vr::GEAR_RIGHT_WHEEL_SPEED)
        .output()
        .no_feedthrough()
        .unit("rad/s")
        .display("rpm")
        .describe("right gear: Wheel spin rate"),
    VarSpec::real("gear.right.slip", vr::GEAR_RIGHT_SLIP)
        .output()
        .no_feedthrough()
        .unit("1")
        .describe("right gear: Longitudinal slip ratio, positive braking"),
    VarSpec::real("gear.right.slip_angle", vr::GEAR_RIGHT_SLIP_ANGLE)
        .output()
        .no_feedthrough()
        .unit("rad")
        .display("deg")
        .describe("right gear: Tyre slip angle"),
    VarSpec::real("gear.right.brake.torque", vr::GEAR_RIGHT_BRAKE_TORQUE)
        .output()
        .no_feedthrough()
        .unit("N.m")
        .display("kN.m")
        .describe("right gear: Brake torque after anti-skid"),
    VarSpec::real("gear.nose.steer.angle", vr::GEAR_NOSE_STEER_ANGLE)
        .output()
        .no_feedthrough()
        .unit("rad")
        .display("deg")
        .describe("Nose-wheel steering angle"),
    VarSpec::enumeration("runway.condition", vr::RUNWAY_CONDITION, "RunwayCondition")
        .parameter()
        .start_int(0)
        .describe("Runway surface condition"),
    VarSpec::integer("runway.rcam", vr::RUNWAY_RCAM)
        .parameter()
        .start_int(-1)
        .range(-1.0, 6.0)
        .describe("RCAM runway condition code 0..6; -1 = use runway.condition"),
    VarSpec::enumeration("antiskid.type", vr::ANTISKID, "AntiSkid")
        .parameter()
        .start_int(3)
        .describe("Anti-skid model"),
    VarSpec::boolean("gear.down", vr::GEAR_DOWN)
        .input()
        .start_bool(true)
        .describe("Gear down and locked"),
    VarSpec::boolean("gear.wow", vr::GEAR_WOW)
        .output()
        .no_feedthrough()
        .describe("Weight on wheels, any gear, debounced"),
    VarSpec::boolean("gear.nose.wow", vr::GEAR_NOSE_WOW)
        .output()
        .no_feedthrough()
        .describe("Weight on wheels, nose gear, debounced"),
    VarSpec::boolean("gear.left.wow", vr::GEAR_LEFT_WOW)
        .output()
        .no_feedthrough()
        .describe("Weight on wheels, left gear, debounced"),
    VarSpec::boolean("gear.right.wow", vr::GEAR_RIGHT_WOW)
        .output()
        .no_feedthrough()
        .describe("Weight on wheels, right gear, debounced"),
    VarSpec::boolean("numerics.free_air_shortcut", vr::FREE_AIR_SHORTCUT)
        .parameter()
        .start_bool(true)
        .describe(
            "One step instead of the sub-steps while no tyre can reach the runway within the step \
             and every strut rests on its extension stop (false: always sub-step, to check it)",
        ),
    VarSpec::boolean("numerics.rest_shortcut", vr::REST_SHORTCUT)
        .parameter()
        .start_bool(true)
        .describe(
            "One step instead of the sub-steps while both brakes hold the aircraft at rest on \
             settled struts (false: always sub-step, to check it)",
        ),
    VarSpec::string("aircraft", vr::AIRCRAFT)
        .parameter()
        .start_str("a320")
        .describe("Aircraft data folder under resources/aircraft/ (reads <folder>/gear.toml)"),
];

/// Enumeration types.
pub const ENUMERATIONS: &[EnumType] = &[
    EnumType {
        name: "RunwayCondition",
        description: "Runway surface condition",
        items: &[
            EnumItem {
                name: "dry",
                value: 0,
                description: "Dry",
            },
            EnumItem {
                name: "wet",
                value: 1,
                description: "Wet (CS 25.109 curves)",
            },
            EnumItem {
                name: "flooded",
                value: 2,
                description: "Standing water (runway.depth)",
            },
            EnumItem {
                name: "snow",
                value: 3,
                description: "Compacted snow (loose depth: runway.depth)",
            },
            EnumItem {
                name: "slush",
                value: 4,
                description: "Slush (runway.depth)",
            },
            EnumItem {
                name: "ice",
                value: 5,
                description: "Ice",
            },
        ],
    },
    EnumType {
        name: "AntiSkid",
        description: "Anti-skid model",
        items: &[
            EnumItem {
                name: "none",
                value: 0,
                description: "No anti-skid",
            },
            EnumItem {
                name: "on_off",
                value: 1,
                description: "On-off, efficiency 0.3",
            },
            EnumItem {
                name: "quasi_modulating",
                value: 2,
                description: "Quasi-modulating, efficiency 0.5",
            },
            EnumItem {
                name: "fully_modulating",
                value: 3,
                description: "Fully modulating, efficiency 0.8",
            },
            EnumItem {
                name: "slip_controller",
                value: 4,
                description: "Slip-ratio controller",
            },
        ],
    },
];
