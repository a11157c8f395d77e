//! Runway frame: origin at the threshold on the centreline at threshold elevation, x along the
//! runway true heading, y to the right, z down, in the local tangent plane of the WGS-84
//! ellipsoid at the threshold (it is the NED frame at the threshold turned by the heading).
//!
//! Elevations are ellipsoidal heights (no geoid model); an airport's published MSL elevation
//! must be converted by the caller (add the geoid undulation) if absolute accuracy matters.

use crate::linalg::{Mat3, Vec3};
use crate::wgs84::{self, Ellipsoid, Geodetic};

/// A runway, described by its landing threshold.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Runway {
    /// Threshold latitude (rad, geodetic).
    pub lat: f64,
    /// Threshold longitude (rad, positive east).
    pub lon: f64,
    /// Threshold elevation (m, above the ellipsoid).
    pub elevation: f64,
    /// True heading of the runway centreline in the landing direction (rad from north, clockwise).
    pub heading: f64,
    /// Length from the threshold to the stop end (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
}

impl Runway {
    /// Build a runway from degrees (latitude, longitude, heading) and metres.
    pub fn from_deg(
        lat_deg: f64,
        lon_deg: f64,
        elevation: f64,
        heading_deg: f64,
        length: f64,
        width: f64,
    ) -> Self {
        Self {
            lat: lat_deg.to_radians(),
            lon: lon_deg.to_radians(),
            elevation,
            heading: heading_deg.to_radians(),
            length,
            width,
        }
    }

    /// Precompute the frame (do this once; the conversions are then a few multiply-adds).
    pub fn frame(&self) -> RunwayFrame {
        RunwayFrame::new(self)
    }

    /// Geodetic position of the threshold (rad, rad, m).
    pub fn threshold(&self) -> Geodetic {
        Geodetic::new(self.lat, self.lon, self.elevation)
    }
}

/// Precomputed transformation between ECEF/geodetic positions and a runway frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunwayFrame {
    /// The runway this frame belongs to.
    pub runway: Runway,
    /// ECEF position of the origin (threshold centreline) (m).
    pub origin_ecef: Vec3,
    /// Rotation `C_re` (ECEF → runway): `v_rwy = C_re v_e`.
    pub c_re: Mat3,
    /// Rotation `C_rn` (NED at the threshold → runway), a rotation by the heading about down.
    pub c_rn0: Mat3,
}

impl RunwayFrame {
    /// Frame for `runway` on the WGS-84 ellipsoid.
    pub fn new(runway: &Runway) -> Self {
        let origin_ecef = wgs84::geodetic_to_ecef(runway.threshold());
        let c_rn0 = Mat3::rot_z(runway.heading);
        let c_re = c_rn0 * wgs84::dcm_ecef_to_ned(runway.lat, runway.lon);
        Self {
            runway: *runway,
            origin_ecef,
            c_re,
            c_rn0,
        }
    }

    /// Runway-frame position (m) of an ECEF position (m).
    pub fn ecef_to_runway(&self, r_e: Vec3) -> Vec3 {
        self.c_re * (r_e - self.origin_ecef)
    }

    /// ECEF position (m) of a runway-frame position (m).
    pub fn runway_to_ecef(&self, r_rwy: Vec3) -> Vec3 {
        self.origin_ecef + self.c_re.tmul_vec(r_rwy)
    }

    /// Runway-frame position (m) of a WGS-84 geodetic position.
    pub fn geodetic_to_runway(&self, g: Geodetic) -> Vec3 {
        self.ecef_to_runway(wgs84::geodetic_to_ecef(g))
    }

    /// WGS-84 geodetic position of a runway-frame position (m).
    pub fn runway_to_geodetic(&self, r_rwy: Vec3) -> Geodetic {
        Ellipsoid::WGS84.ecef_to_geodetic(self.runway_to_ecef(r_rwy))
    }

    /// Rotation `C_rn` from the local NED frame at geodetic `lat`, `lon` (rad) to the runway frame
    /// (`v_rwy = C_rn v_n`). Use it to express velocities and attitudes relative to the runway:
    /// `C_b,rwy = C_bn · C_rnᵀ`.
    pub fn dcm_ned_to_runway(&self, lat: f64, lon: f64) -> Mat3 {
        self.c_re * wgs84::dcm_ned_to_ecef(lat, lon)
    }

    /// Runway-frame velocity (m/s) of an ECEF velocity (m/s).
    pub fn ecef_vector_to_runway(&self, v_e: Vec3) -> Vec3 {
        self.c_re * v_e
    }

    /// Height (m) of a runway-frame point above the runway plane (= −z).
    pub fn height_above_plane(r_rwy: Vec3) -> f64 {
        -r_rwy.z
    }

    /// Whether the ground projection of a runway-frame point lies on the paved surface
    /// (0 ≤ x ≤ length, |y| ≤ width/2).
    pub fn on_runway(&self, r_rwy: Vec3) -> bool {
        r_rwy.x >= 0.0 && r_rwy.x <= self.runway.length && r_rwy.y.abs() <= 0.5 * self.runway.width
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rwy() -> Runway {
        // A 4 000 m runway heading 082.5° true, roughly like EDDM 08R.
        Runway::from_deg(48.3398, 11.7508, 450.0, 82.5, 4000.0, 60.0)
    }

    #[test]
    fn round_trip_runway_geodetic() {
        let f = rwy().frame();
        for &p in &[
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(-10_000.0, 300.0, -520.0),
            Vec3::new(4000.0, -30.0, -2.5),
            Vec3::new(-50_000.0, 5000.0, -3000.0),
        ] {
            let g = f.runway_to_geodetic(p);
            let back = f.geodetic_to_runway(g);
            assert!((back - p).norm() < 1e-8, "{p:?} -> {back:?}");
        }
        let o = f.geodetic_to_runway(rwy().threshold());
        assert!(o.norm() < 1e-8);
    }

    #[test]
    fn axes_point_where_expected() {
        let r = rwy();
        let f = r.frame();
        // A point 1 km along the heading on the ellipsoid surface is at x ≈ 1000, y ≈ 0,
        // z slightly positive (the surface drops below the tangent plane: d²/(2R) ≈ 0.078 m).
        let (lat2, lon2, _) =
            crate::geodesy::vincenty_direct(&Ellipsoid::WGS84, r.lat, r.lon, r.heading, 1000.0);
        let p = f.geodetic_to_runway(Geodetic::new(lat2, lon2, r.elevation));
        // The geodesic is 1 km on the ellipsoid; at 450 m height the arc is longer by h/R.
        assert!(
            (p.x - 1000.0 * (1.0 + 450.0 / 6.38e6)).abs() < 1e-3,
            "{p:?}"
        );
        assert!(p.y.abs() < 1e-3);
        assert!((p.z - 1000.0f64.powi(2) / (2.0 * 6.37e6)).abs() < 3e-3);
        // A point 100 m above the threshold is at z = −100.
        let up = f.geodetic_to_runway(Geodetic::new(r.lat, r.lon, r.elevation + 100.0));
        assert!((up - Vec3::new(0.0, 0.0, -100.0)).norm() < 1e-8);
        // NED at the threshold → runway: north maps to x cosψ − y sinψ...
        let c = f.dcm_ned_to_runway(r.lat, r.lon);
        let east = c * Vec3::Y;
        // Heading 82.5°: east is 7.5° to the right of the runway axis.
        assert!((east.x - 82.5f64.to_radians().sin()).abs() < 1e-12);
        assert!((east.y - 82.5f64.to_radians().cos()).abs() < 1e-12);
        assert!(f.on_runway(Vec3::new(10.0, 29.0, 0.0)));
        assert!(!f.on_runway(Vec3::new(-1.0, 0.0, 0.0)));
    }
}
