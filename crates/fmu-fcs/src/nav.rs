//! Navigation helpers local to the FCS: great circles on a sphere and ISA speed of sound.
//!
//! The workspace crate `environment` is meant to own geodesy and atmosphere. At the time
//! this crate was written it was still empty, so the few functions the flight
//! management needs live here (see the README); they follow physics.md §2.5 (sphere of
//! radius 6 371 008.8 m, the IUGG mean Earth radius) and §1 (ISA troposphere and lower
//! stratosphere). Angles in rad, distances in m, courses from true north, clockwise.
#![forbid(unsafe_code)]

use crate::filters::wrap_pi;

/// Mean Earth radius (m), IUGG R1 (physics.md §2.5).
pub const EARTH_RADIUS: f64 = 6_371_008.8;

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
    let dlat = b.lat - a.lat;
    let dlon = b.lon - a.lon;
    let h = (dlat / 2.0).sin().powi(2) + a.lat.cos() * b.lat.cos() * (dlon / 2.0).sin().powi(2);
    2.0 * EARTH_RADIUS * h.sqrt().min(1.0).asin()
}

/// Initial great-circle course (rad, `(-π, π]`) from `a` to `b`.
pub fn course(a: LatLon, b: LatLon) -> f64 {
    let dlon = b.lon - a.lon;
    let y = dlon.sin() * b.lat.cos();
    let x = a.lat.cos() * b.lat.sin() - a.lat.sin() * b.lat.cos() * dlon.cos();
    y.atan2(x)
}

/// Direct problem: the point reached from `a` on initial course `crs` after `dist` m,
/// and the course (rad) on arrival there.
pub fn direct(a: LatLon, crs: f64, dist: f64) -> (LatLon, f64) {
    let d = dist / EARTH_RADIUS;
    let lat2 = (a.lat.sin() * d.cos() + a.lat.cos() * d.sin() * crs.cos())
        .clamp(-1.0, 1.0)
        .asin();
    let lon2 =
        a.lon + (crs.sin() * d.sin() * a.lat.cos()).atan2(d.cos() - a.lat.sin() * lat2.sin());
    let b = LatLon {
        lat: lat2,
        lon: wrap_pi(lon2),
    };
    // Arrival course = reverse of the initial course from b back to a.
    let back = course(b, a);
    let arr = if dist.abs() < 1e-6 {
        crs
    } else {
        wrap_pi(back + std::f64::consts::PI)
    };
    (b, arr)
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

/// ISA speed of sound (m/s) at geometric altitude `h` (m), troposphere and the
/// isothermal layer up to 20 km (T0 = 288.15 K, lapse 6.5 K/km, γR = 1.4·287.05287).
pub fn speed_of_sound(h: f64) -> f64 {
    let r0 = 6_356_766.0;
    let hg = r0 * h / (r0 + h);
    let t = if hg < 11_000.0 {
        288.15 - 0.0065 * hg
    } else {
        216.65
    };
    (1.4 * 287.052_87 * t).sqrt()
}

/// ISA density ratio σ = ρ/ρ0 at geometric altitude `h` (m), up to 20 km.
pub fn density_ratio(h: f64) -> f64 {
    let r0 = 6_356_766.0;
    let hg = r0 * h / (r0 + h);
    let g0 = 9.80665;
    let r = 287.052_87;
    if hg < 11_000.0 {
        let th = 1.0 - 0.0065 * hg / 288.15;
        th.powf(g0 / (0.0065 * r) - 1.0)
    } else {
        let th11: f64 = 216.65 / 288.15;
        th11.powf(g0 / (0.0065 * r) - 1.0) * (-(g0 * (hg - 11_000.0)) / (r * 216.65)).exp()
    }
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
