//! Airframe physics of the A320-class mission simulator, exported as the `Airframe`
//! FMI 2.0 co-simulation FMU.
//!
//! Physics (no FMI, `#![forbid(unsafe_code)]` in each module):
//! - [`table`]: N-dimensional interpolation tables (clamped, cached brackets).
//! - [`aero`]: data-driven coefficient build-up with ground effect.
//! - [`engine`]: turbofans (lapse, spool, reverser, fuel flow).
//! - [`mass`]: mass, CG and inertia with fuel tanks.
//! - [`eom`]: 6-DoF rigid body over the rotating Earth (ECEF, RK4).
//! - [`aircraft`]: loading a vehicle from `data/aircraft/<name>/`.
//!
//! FMU: [`variables`] (the variable table, names of docs/interfaces.md) and [`fmu`]
//! ([`fmu::AirframeFmu`], the `CoSimModel`). Every module forbids unsafe code; only the
//! `export_fmu!` expansion at the crate root contains the C ABI.

#[forbid(unsafe_code)]
pub mod aero;
#[forbid(unsafe_code)]
pub mod aircraft;
#[forbid(unsafe_code)]
pub mod engine;
#[forbid(unsafe_code)]
pub mod eom;
#[forbid(unsafe_code)]
pub mod fmu;
#[forbid(unsafe_code)]
pub mod mass;
#[forbid(unsafe_code)]
pub mod model;
#[forbid(unsafe_code)]
pub mod sensors;
#[forbid(unsafe_code)]
pub mod table;
#[forbid(unsafe_code)]
pub mod trim;
#[forbid(unsafe_code)]
pub mod variables;

pub use fmu::AirframeFmu;

build_fmu::export_fmu!(AirframeFmu);
