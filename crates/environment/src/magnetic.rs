//! Earth magnetic field as a tilted (centred) dipole: the degree-1 part of the International
//! Geomagnetic Reference Field, for magnetic heading, declination and inclination.
//!
//! Potential V = a (a/r)² [g₁⁰ cosθ + (g₁¹ cosλ + h₁¹ sinλ) sinθ] (Schmidt semi-normalised,
//! θ geocentric colatitude, a = 6371.2 km), B = −∇V. The field is computed in geocentric
//! spherical components and rotated to the geodetic NED frame.
//!
//! Accuracy: the dipole carries ≈ 90 % of the main field; local declination errors of several
//! degrees (more at high latitude) are expected against the full IGRF. Good enough for a magnetic
//! heading display and compass model in a simulator; use a full IGRF/WMM for navigation studies.
//!
//! Source of coefficients: IGRF-13, Alken et al., "International Geomagnetic Reference Field: the
//! thirteenth generation", Earth, Planets and Space 73:49 (2021), main field 2020.0 and secular
//! variation 2020–2025.

use crate::linalg::{Vec3, wrap_pi};
use crate::wgs84::{self, Geodetic};

/// IGRF reference radius a (m). Source: IGRF-13.
pub const IGRF_RADIUS: f64 = 6_371_200.0;
/// IGRF-13 g₁⁰ at 2020.0 (nT).
pub const G10_2020: f64 = -29_404.8;
/// IGRF-13 g₁¹ at 2020.0 (nT).
pub const G11_2020: f64 = -1_450.9;
/// IGRF-13 h₁¹ at 2020.0 (nT).
pub const H11_2020: f64 = 4_652.5;
/// IGRF-13 secular variation of g₁⁰, 2020–2025 (nT/yr).
pub const G10_SV: f64 = 5.7;
/// IGRF-13 secular variation of g₁¹, 2020–2025 (nT/yr).
pub const G11_SV: f64 = 7.4;
/// IGRF-13 secular variation of h₁¹, 2020–2025 (nT/yr).
pub const H11_SV: f64 = -25.9;

/// Dipole coefficients (nT).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dipole {
    /// g₁⁰ (nT).
    pub g10: f64,
    /// g₁¹ (nT).
    pub g11: f64,
    /// h₁¹ (nT).
    pub h11: f64,
}

impl Default for Dipole {
    fn default() -> Self {
        Dipole::igrf13(2020.0)
    }
}

/// Magnetic field at a point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MagneticField {
    /// Field vector in geodetic NED (T).
    pub ned: Vec3,
    /// Declination D (rad): angle from true north to magnetic north, positive east.
    pub declination: f64,
    /// Inclination (dip) I (rad): positive when the field points below the horizon.
    pub inclination: f64,
    /// Horizontal intensity H (T).
    pub horizontal: f64,
    /// Total intensity F (T).
    pub total: f64,
}

impl Dipole {
    /// IGRF-13 dipole at decimal year `year` (e.g. 2024.5): 2020.0 coefficients plus linear
    /// secular variation (the SV model is meant for 2020–2025; other years are extrapolated).
    pub fn igrf13(year: f64) -> Self {
        let dt = year - 2020.0;
        Self {
            g10: G10_2020 + G10_SV * dt,
            g11: G11_2020 + G11_SV * dt,
            h11: H11_2020 + H11_SV * dt,
        }
    }

    /// Geographic position (geocentric latitude, longitude, rad) of the boreal geomagnetic pole
    /// (where the dipole axis leaves the northern hemisphere).
    pub fn north_pole(&self) -> (f64, f64) {
        let b0 = (self.g10 * self.g10 + self.g11 * self.g11 + self.h11 * self.h11).sqrt();
        let colat = (-self.g10 / b0).acos();
        let lon = (-self.h11).atan2(-self.g11);
        (core::f64::consts::FRAC_PI_2 - colat, lon)
    }

    /// Field at geodetic position `g` (WGS-84).
    pub fn field(&self, g: Geodetic) -> MagneticField {
        let r_e = wgs84::geodetic_to_ecef(g);
        let r = r_e.norm();
        let p = r_e.x.hypot(r_e.y);
        let lat_c = r_e.z.atan2(p);
        let (st, ct) = (lat_c.cos(), lat_c.sin()); // sin and cos of colatitude
        let (sl, cl) = g.lon.sin_cos();
        let k = (IGRF_RADIUS / r).powi(3) * 1e-9; // nT → T
        let e = self.g11 * cl + self.h11 * sl;
        let b_r = 2.0 * k * (self.g10 * ct + e * st);
        let b_t = k * (self.g10 * st - e * ct);
        let b_l = k * (self.g11 * sl - self.h11 * cl);
        // Geocentric NED: X = −B_θ, Y = B_λ, Z = −B_r; rotate by δ = φ − φ_c about east.
        let (xc, yc, zc) = (-b_t, b_l, -b_r);
        let (sd, cd) = (g.lat - lat_c).sin_cos();
        let ned = Vec3::new(xc * cd + zc * sd, yc, zc * cd - xc * sd);
        let horizontal = ned.x.hypot(ned.y);
        MagneticField {
            ned,
            declination: ned.y.atan2(ned.x),
            inclination: ned.z.atan2(horizontal),
            horizontal,
            total: ned.norm(),
        }
    }
}

/// Magnetic heading (rad, (−π, π]) from true heading `true_heading` (rad) and declination
/// `declination` (rad, positive east): ψ_mag = ψ_true − D.
pub fn magnetic_heading(true_heading: f64, declination: f64) -> f64 {
    wrap_pi(true_heading - declination)
}

/// True heading (rad, (−π, π]) from magnetic heading and declination (rad, positive east).
pub fn true_heading(magnetic_heading: f64, declination: f64) -> f64 {
    wrap_pi(magnetic_heading + declination)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pole_position_igrf13_2020() {
        // Published IGRF-13 2020 geomagnetic north pole: 80.59° N, 72.68° W (computed from the
        // coefficients; BGS/NOAA list 80.6° N, 72.7° W).
        let (lat, lon) = Dipole::igrf13(2020.0).north_pole();
        assert!(
            (lat.to_degrees() - 80.59).abs() < 0.01,
            "{}",
            lat.to_degrees()
        );
        assert!(
            (lon.to_degrees() + 72.68).abs() < 0.01,
            "{}",
            lon.to_degrees()
        );
    }

    #[test]
    fn dipole_geometry() {
        let d = Dipole::igrf13(2020.0);
        let b0 = (d.g10 * d.g10 + d.g11 * d.g11 + d.h11 * d.h11).sqrt() * 1e-9;
        // At the geomagnetic pole (on the sphere of radius a) the field is vertical, down, 2 B0.
        let (lat_c, lon) = d.north_pole();
        // Find a geodetic point whose geocentric direction is the pole, radius ≈ IGRF_RADIUS.
        let dir = Vec3::new(
            lat_c.cos() * lon.cos(),
            lat_c.cos() * lon.sin(),
            lat_c.sin(),
        );
        let g = wgs84::ecef_to_geodetic(dir * IGRF_RADIUS);
        let f = d.field(g);
        // Vertical relative to the geocentric radius: the field is anti-parallel to the position.
        let c_ne = wgs84::dcm_ecef_to_ned(g.lat, g.lon);
        let b_e = c_ne.tmul_vec(f.ned);
        assert!((b_e.normalized() + dir).norm() < 1e-9);
        // Relative to the geodetic vertical, off by the geodetic−geocentric latitude (≈ 0.06°).
        assert!((f.inclination.to_degrees() - 90.0).abs() < 0.1);
        assert!((f.total / (2.0 * b0) - 1.0).abs() < 1e-9);
        // On the geomagnetic equator (90° from the pole) the field is horizontal, magnitude B0,
        // pointing to the geomagnetic north pole.
        let e = Vec3::new(
            (lon + core::f64::consts::PI).cos(),
            (lon + core::f64::consts::PI).sin(),
            0.0,
        ) * lat_c.sin()
            + Vec3::Z * lat_c.cos();
        // e is perpendicular to the dipole axis.
        assert!(e.dot(dir).abs() < 1e-12);
        let ge = wgs84::ecef_to_geodetic(e * IGRF_RADIUS);
        let fe = d.field(ge);
        assert!((fe.total / b0 - 1.0).abs() < 1e-9);
        assert!(fe.inclination.abs().to_degrees() < 0.3); // geodetic vs geocentric vertical
    }

    #[test]
    fn plausible_values_over_europe() {
        // Munich: the real field has D ≈ +4°, I ≈ 64°, F ≈ 48 µT. The dipole gives the right sign
        // and magnitude for inclination and intensity, and a declination within ≈ 10°.
        let f = Dipole::igrf13(2024.0).field(Geodetic::from_deg(48.35, 11.79, 500.0));
        assert!(f.inclination.to_degrees() > 55.0 && f.inclination.to_degrees() < 70.0);
        assert!(f.total > 40e-6 && f.total < 55e-6);
        assert!(f.declination.to_degrees().abs() < 15.0);
        assert!(f.ned.x > 0.0 && f.ned.z > 0.0);
        // Southern hemisphere: field points up.
        let s = Dipole::igrf13(2024.0).field(Geodetic::from_deg(-35.0, 150.0, 0.0));
        assert!(s.inclination < 0.0);
        let mh = magnetic_heading(0.1, f.declination);
        assert!((true_heading(mh, f.declination) - 0.1).abs() < 1e-15);
    }
}
