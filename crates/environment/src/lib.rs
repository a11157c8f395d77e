//! Physics of the flight environment shared by the airframe, flight-control and landing-gear FMUs.
//!
//! Pure Rust, SI units inside, no allocation in per-step functions. See the crate `README.md`
//! for the frames, sign conventions and sources.
//!
//! - [`linalg`]: `Vec3`, `Mat3`, `Quat` (Hamilton, scalar first) and 3-2-1 Euler angles.
//! - [`atmosphere`]: US Standard Atmosphere 1976 to 86 km, ISA+ΔT, viscosity, airspeeds.
//! - [`wgs84`]: WGS-84 constants, geodetic ↔ ECEF, NED frames, Earth rate, gravity, [`wgs84::EarthModel`].
//! - [`geodesy`]: great-circle navigation on the mean sphere and Vincenty geodesics on the ellipsoid.
//! - [`wind`]: steady wind, wind shear profiles and Dryden turbulence with a reproducible PRNG.
//! - [`random`]: xoshiro256** generator and Box–Muller normal deviates.
//! - [`magnetic`]: IGRF-13 tilted-dipole field, declination and inclination.
//! - [`runway`]: runway frame (x along the runway, y right, z down) ↔ geodetic / ECEF.
//! - [`ils`]: localizer and glide-path emitters and a receiver model (DDM, deviations, validity).
#![forbid(unsafe_code)]

pub mod atmosphere;
pub mod geodesy;
pub mod ils;
pub mod linalg;
pub mod magnetic;
pub mod random;
pub mod runway;
pub mod wgs84;
pub mod wind;

pub use linalg::{Mat3, Quat, Vec3};
