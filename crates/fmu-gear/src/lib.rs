//! Landing-gear physics for the `LandingGear` FMU of the A320-class mission simulator.
//!
//! Three legs (steerable nose gear, braked left and right main gears), each with an oleo-pneumatic or
//! linear strut and end stops, an unsprung mass on the tyre's vertical stiffness, a wheel spinning
//! against brake and rolling-resistance torque (hybrid stick/slip, Otter, Elmqvist & Mattsson 1999),
//! an elastic tyre contact patch with relaxation, runway-condition friction (dry, wet per CS 25.109,
//! flooded, snow, slush, ice, or RCAM code), brakes with lag and anti-skid, and nose-wheel steering.
//!
//! The entry point is [`gear_set::GearSet`]: give it the aircraft kinematics relative to the runway and
//! the commands ([`gear_set::GearInputs`], names as in `docs/interfaces.md`), call
//! [`gear_set::GearSet::step`] once per communication step, and read the total force and moment at the
//! CG in body axes and the per-gear outputs. The gear integrates its stiff internal states with its own
//! sub-step and extrapolates the kinematics over the communication step (see the crate README).
//!
//! The physics modules know nothing of FMI; [`fmu`] and [`variables`] wrap them as the `LandingGear`
//! FMU (FMI 2.0 co-simulation). Every run-time state implements [`snapshot::Snapshot`].

// `#![forbid(unsafe_code)]` is set in every physics module; the crate root hosts the FFI macro
// expansion of `build_fmu::export_fmu!`, which needs an allow.

pub mod brake;
pub mod data;
pub mod fmu;
pub mod friction;
pub mod gear_set;
pub mod math;
pub mod runway_condition;
pub mod steering;
pub mod strut;
pub mod tyre;
pub mod variables;

pub use brake::AntiSkid;
pub use data::{GearData, GearDataError};
pub use gear_set::{GearInputs, GearOutputs, GearSet, Kinematics, LegOutputs};
pub use runway_condition::{RunwayCondition, Surface};

build_fmu::export_fmu!(fmu::LandingGear);
