//! Flight management and flight control of the A320-class mission simulator.
#![forbid(unsafe_code)]

pub mod control_laws;
pub mod filters;
pub mod flight_state;
pub mod mission;
pub mod nav;
pub mod trajectory;
pub mod units;

/// Rate (Hz) at which the FCS is designed to run.
pub const FCS_RATE_HZ: f64 = 50.0;
