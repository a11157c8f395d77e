//! Flight management and flight control of the A320-class mission simulator
//! (the `FlightControl` FMU), re-creating the controller package of DLR's
//! FlightDynamics/OPERATOR library (paper §4).
//!
//! * [`mission`] — mission input file (paper Table 1 + runway + limits).
//! * [`trajectory`] — trajectory manager: back-propagation along great circles,
//!   smooth transitions, continuous commands with state feedback.
//! * [`flight_state`] — flight-phase state machine UN/RU/TA/TO/CL/CR/DE/AP/LD.
//! * [`filters`], [`control_laws`] — discrete blocks, inner loops, TECS, lateral modes.
//! * [`modes`] — taxi, take-off, rejected take-off, ILS approach, flare, landing.
//! * [`fcs`] — the [`Fcs`] that ties them together: [`Sensors`] in, [`Commands`] out.
//! * [`variables`], [`fmu`] — the FMI 2.0 co-simulation interface (`FlightControl`).
//!
//! Everything runs at [`FCS_RATE_HZ`]; SI units inside (see the README). Every
//! module forbids unsafe code; only the `export_fmu!` expansion below uses it.
pub mod control_laws;
pub mod fcs;
pub mod filters;
pub mod flight_state;
pub mod fmu;
pub mod mission;
pub mod modes;
pub mod nav;
pub mod trajectory;
pub mod units;
pub mod variables;

pub use fcs::{Commands, Fcs, FcsMode, FcsParams, Guidance, Sensors};
pub use flight_state::FlightState;
pub use fmu::FlightControl;

/// Rate (Hz) at which the FCS is designed to run (step 0.02 s).
pub const FCS_RATE_HZ: f64 = 50.0;

build_fmu::export_fmu!(FlightControl);
