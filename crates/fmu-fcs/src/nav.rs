//! Navigation helpers of the FCS, on top of the workspace crate `environment`.
//!
//! Distances, initial courses, the direct problem and the atmosphere come from
//! `environment::geodesy` (great circles on the mean sphere, physics.md §2.5) and
//! `environment::atmosphere` (US76/ISA). Added here: a position type, the arrival course
//! of the direct problem and along-/cross-track distances relative to a great circle
//! given by a point and a course. Angles in rad, distances in m, courses from true
//! north, clockwise.
#![forbid(unsafe_code)]

/// Mean Earth radius (m) used by the great-circle formulas (`environment::wgs84::R_MEAN`).
pub const EARTH_RADIUS: f64 = environment::wgs84::R_MEAN;

/// A geographic position on the sphere (rad).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LatLon {
    /// Latitude (rad, north positive).
    pub lat: f64,
    /// Longitude (rad, east positive).
    pub lon: f64,
}

impl LatLon {
    /// A position from latitude and longitude in degrees.
    pub fn from_deg(lat_deg: f64, lon_deg: f64) -> Self {
        Self {
            lat: lat_deg.to_radians(),
            lon: lon_deg.to_radians(),
        }
    }
}

/// Great-circle distance (m) between two points (haversine).
pub fn distance(a: LatLon, b: LatLon) -> f64 {
    environment::geodesy::gc_distance(a.lat, a.lon, b.lat, b.lon)
}

/// Initial great-circle course (rad, `(-π, π]`) from `a` to `b`.
pub fn course(a: LatLon, b: LatLon) -> f64 {
    environment::geodesy::gc_initial_course(a.lat, a.lon, b.lat, b.lon)
}

/// Direct problem: the point reached from `a` on initial course `crs` after `dist` m,
/// and the course (rad) on arrival there.
pub fn direct(a: LatLon, crs: f64, dist: f64) -> (LatLon, f64) {
    let (lat2, lon2) = environment::geodesy::gc_direct(a.lat, a.lon, crs, dist);
    let b = LatLon {
        lat: lat2,
        lon: lon2,
    };
    (b, arrival_course(a, crs, dist))
}

/// The course (rad) on arrival after `dist` m from `a` on initial course `crs`: the second
/// half of [`direct`], without the point. From Clairaut's relation (cosφ2·sinθ2 =
/// cosφ1·sinθ1), well conditioned at any distance.
pub fn arrival_course(a: LatLon, crs: f64, dist: f64) -> f64 {
    let d = dist / EARTH_RADIUS;
    (crs.sin() * a.lat.cos()).atan2(d.cos() * a.lat.cos() * crs.cos() - a.lat.sin() * d.sin())
}

/// Along-track and cross-track distance (m) of `p` relative to the great circle that
/// leaves `origin` on course `crs`. Cross-track is positive right of the track.
pub fn along_cross(origin: LatLon, crs: f64, p: LatLon) -> (f64, f64) {
    let d13 = distance(origin, p) / EARTH_RADIUS;
    if d13 < 1e-12 {
        return (0.0, 0.0);
    }
    let dcrs = course(origin, p) - crs;
    let xt = (d13.sin() * dcrs.sin()).clamp(-1.0, 1.0).asin();
    // Right spherical triangle: sin(at) = sin(d13)cos(dcrs)/cos(xt), cos(at) = cos(d13)/cos(xt).
    let at = (d13.sin() * dcrs.cos()).atan2(d13.cos());
    (at * EARTH_RADIUS, xt * EARTH_RADIUS)
}

/// ISA speed of sound (m/s) at geometric altitude `h` (m).
pub fn speed_of_sound(h: f64) -> f64 {
    environment::atmosphere::isa(h).a
}

/// ISA density ratio σ = ρ/ρ0 at geometric altitude `h` (m).
pub fn density_ratio(h: f64) -> f64 {
    environment::atmosphere::isa(h).rho / environment::atmosphere::RHO0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn muc_cdg_sphere_matches_reference() {
        // physics.md §2.5: 681.707 km, course −80.403°.
        let muc = LatLon::from_deg(48.3538, 11.7861);
        let cdg = LatLon::from_deg(49.0097, 2.5479);
        assert!((distance(muc, cdg) - 681_707.0).abs() < 50.0);
        assert!((course(muc, cdg).to_degrees() + 80.403).abs() < 0.01);
        let (b, _) = direct(muc, course(muc, cdg), distance(muc, cdg));
        assert!(distance(b, cdg) < 0.01);
    }

    /// The arrival course is the reverse of the course from the arrival point back to the
    /// start, from 1 km to a third of the way round the Earth.
    #[test]
    fn arrival_course_is_the_reverse_of_the_way_back() {
        let start = LatLon::from_deg(52.43, 22.97);
        for crs_deg in [-170.0, -80.4, 0.0, 35.0, 100.0, 260.8] {
            let crs = f64::to_radians(crs_deg);
            for dist in [1e3, 1e5, 1.1e6, 6.7e6] {
                let (b, arr) = direct(start, crs, dist);
                assert_eq!(arr.to_bits(), arrival_course(start, crs, dist).to_bits());
                let back = course(b, start) + std::f64::consts::PI;
                let diff = crate::filters::wrap_pi(arr - back);
                assert!(
                    diff.abs() < 1e-9,
                    "{crs_deg} deg, {dist} m: {arr} vs {back}"
                );
            }
        }
    }

    #[test]
    fn along_cross_track() {
        let o = LatLon::from_deg(50.0, 8.0);
        let (p, c2) = direct(o, 1.0, 100_000.0);
        let (q, _) = direct(p, c2 + std::f64::consts::FRAC_PI_2, 500.0);
        let (at, xt) = along_cross(o, 1.0, q);
        assert!((at - 100_000.0).abs() < 0.5, "{at}");
        assert!((xt - 500.0).abs() < 0.01, "{xt}");
    }

    #[test]
    fn isa_values() {
        // aircraft-data.md §8: 9 144 m → a = 303.23 m/s, ρ = 0.459041 kg/m³.
        assert!((speed_of_sound(9144.0) - 303.23).abs() < 0.02);
        assert!((density_ratio(9144.0) * 1.225 - 0.459041).abs() < 2e-4);
    }
}
