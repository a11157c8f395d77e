//! Unit conversions used only at the file and interface edges (SI everywhere inside).
#![forbid(unsafe_code)]

/// One international foot in metres (exact; International Yard and Pound Agreement, 1959).
pub const FT: f64 = 0.3048;
/// One international nautical mile in metres (exact; International Hydrographic Conference, 1929).
pub const NM: f64 = 1852.0;
/// One knot in m/s (exact: 1852 m per 3600 s).
pub const KT: f64 = NM / 3600.0;
/// One degree in radians.
pub const DEG: f64 = std::f64::consts::PI / 180.0;
/// Standard gravity (m/s², exact by definition, CGPM 1901).
pub const G0: f64 = 9.80665;
/// Sea-level ISA density (kg/m³, US Standard Atmosphere 1976).
pub const RHO0: f64 = 1.225;
