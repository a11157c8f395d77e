//! Control-surface actuators of the A320-class mission simulator (the
//! `Actuators` FMU), re-creating the actuation system of DLR's
//! FlightDynamics/OPERATOR library: filter actuators for every surface and a
//! physical dual-EMA model of the right aileron with force-fight and failure
//! cases. See `README.md` for equations, frames, parameters and the measured
//! verification results.
//!
//! ```
//! use fmu_actuators::{ActuatorConfig, ActuatorSystem, Inputs, Surface};
//! let cfg = ActuatorConfig::load_default().unwrap();
//! let mut sys = ActuatorSystem::new(&cfg);
//! let mut u = Inputs::default();
//! u.cmd[Surface::Elevator.index()] = 0.05;
//! for _ in 0..10 {
//!     sys.step(&u, 0.01);
//! }
//! assert!(sys.outputs().surface[Surface::Elevator.index()] > 0.0);
//! ```
// No crate-level `forbid(unsafe_code)`: the export macro's expansion needs an
// allow. Every module below forbids unsafe code itself.

pub mod ball_screw;
pub mod config;
pub mod dual_ema;
pub mod ema;
pub mod flexible_aileron;
pub mod fmu;
pub mod force_fight;
pub mod motor;
pub mod surface_actuator;
pub mod system;
pub mod variables;
#[cfg(test)]
mod verification;

pub use config::{ActuatorConfig, ConfigError};
pub use dual_ema::{DualEmaParams, DualEmaSurface, EmaOutputs, FlexOutputs};
pub use fmu::Actuators;
pub use force_fight::{ForceFightCase, ForceFightParams};
pub use system::{
    ActuatorSystem, Inputs, N_SURFACES, Outputs, Surface, SurfaceConfig, SurfaceModel,
};

build_fmu::export_fmu!(Actuators);
