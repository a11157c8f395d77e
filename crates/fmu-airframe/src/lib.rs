//! Airframe physics of the A320-class mission simulator (no FMI here).
//!
//! - [`table`]: N-dimensional interpolation tables (clamped, cached brackets).
//! - [`aero`]: data-driven coefficient build-up with ground effect.
//! - [`engine`]: turbofans (lapse, spool, reverser, fuel flow).
//! - [`mass`]: mass, CG and inertia with fuel tanks.
//! - [`eom`]: 6-DoF rigid body over the rotating Earth (ECEF, RK4).
//! - [`aircraft`]: loading a vehicle from `data/aircraft/<name>/`.
#![forbid(unsafe_code)]

pub mod aero;
pub mod aircraft;
pub mod engine;
pub mod eom;
pub mod mass;
pub mod model;
pub mod sensors;
pub mod table;
pub mod trim;
