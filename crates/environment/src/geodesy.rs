//! Navigation between two points: great circles on the mean sphere and Vincenty geodesics on
//! the WGS-84 ellipsoid.
//!
//! Latitudes, longitudes, courses and azimuths in rad; courses/azimuths are measured from true
//! north, clockwise, in (−π, π]; distances in m.
//!
//! Sources: `physics.md` §2.5 (spherical formulas, R = 6 371 008.8 m) and §2.6; T. Vincenty,
//! "Direct and inverse solutions of geodesics on the ellipsoid with application of nested
//! equations", Survey Review 23 (176), 1975.

use crate::linalg::wrap_pi;
use crate::wgs84::{Ellipsoid, R_MEAN};

/// Great-circle distance (m) between two points on a sphere of radius [`R_MEAN`] (haversine).
pub fn gc_distance(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
    gc_distance_r(lat1, lon1, lat2, lon2, R_MEAN)
}

/// Great-circle distance (m) on a sphere of radius `r` (m) (haversine).
pub fn gc_distance_r(lat1: f64, lon1: f64, lat2: f64, lon2: f64, r: f64) -> f64 {
    let s_dlat = (0.5 * (lat2 - lat1)).sin();
    let s_dlon = (0.5 * (lon2 - lon1)).sin();
    let hav = s_dlat * s_dlat + lat1.cos() * lat2.cos() * s_dlon * s_dlon;
    2.0 * r * hav.sqrt().min(1.0).asin()
}

/// Initial great-circle course (rad from north, clockwise, in (−π, π]) from point 1 to point 2.
pub fn gc_initial_course(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
    let dlon = lon2 - lon1;
    (dlon.sin() * lat2.cos()).atan2(lat1.cos() * lat2.sin() - lat1.sin() * lat2.cos() * dlon.cos())
}

/// Great-circle direct problem on the mean sphere: the point `(lat2, lon2)` (rad) reached from
/// `(lat1, lon1)` (rad) along initial course `course` (rad) after `distance` (m).
/// The longitude is wrapped to (−π, π].
pub fn gc_direct(lat1: f64, lon1: f64, course: f64, distance: f64) -> (f64, f64) {
    let d = distance / R_MEAN;
    let (sd, cd) = d.sin_cos();
    let (s1, c1) = lat1.sin_cos();
    let s2 = (s1 * cd + c1 * sd * course.cos()).clamp(-1.0, 1.0);
    let lat2 = s2.asin();
    let lon2 = lon1 + (course.sin() * sd * c1).atan2(cd - s1 * s2);
    (lat2, wrap_pi(lon2))
}

/// Signed cross-track distance (m) of point 3 from the great circle through 1 and 2 on the mean
/// sphere: positive when point 3 is to the right of the path 1 → 2.
pub fn gc_cross_track(lat1: f64, lon1: f64, lat2: f64, lon2: f64, lat3: f64, lon3: f64) -> f64 {
    let d13 = gc_distance(lat1, lon1, lat3, lon3) / R_MEAN;
    let t13 = gc_initial_course(lat1, lon1, lat3, lon3);
    let t12 = gc_initial_course(lat1, lon1, lat2, lon2);
    (d13.sin() * (t13 - t12).sin()).clamp(-1.0, 1.0).asin() * R_MEAN
}

/// Solution of the inverse geodesic problem.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GeodesicInverse {
    /// Geodesic distance (m).
    pub distance: f64,
    /// Forward azimuth at point 1 (rad from north, clockwise, (−π, π]).
    pub azimuth1: f64,
    /// Forward azimuth at point 2, i.e. direction of travel on arrival (rad, (−π, π]).
    pub azimuth2: f64,
}

fn vincenty_series(u2: f64) -> (f64, f64) {
    let a = 1.0 + u2 / 16384.0 * (4096.0 + u2 * (-768.0 + u2 * (320.0 - 175.0 * u2)));
    let b = u2 / 1024.0 * (256.0 + u2 * (-128.0 + u2 * (74.0 - 47.0 * u2)));
    (a, b)
}

fn delta_sigma(b: f64, sin_s: f64, cos_s: f64, cos2sm: f64) -> f64 {
    b * sin_s
        * (cos2sm
            + b / 4.0
                * (cos_s * (-1.0 + 2.0 * cos2sm * cos2sm)
                    - b / 6.0
                        * cos2sm
                        * (-3.0 + 4.0 * sin_s * sin_s)
                        * (-3.0 + 4.0 * cos2sm * cos2sm)))
}

/// Vincenty inverse problem on `ell`: distance and azimuths between two geodetic points (rad).
/// Iterates λ to |Δλ| < 1e-12 (at most 200 times). Returns `None` when it does not converge
/// (nearly antipodal points); the caller may fall back to [`gc_distance`]. Coincident points give
/// distance 0 and azimuths 0.
pub fn vincenty_inverse(
    ell: &Ellipsoid,
    lat1: f64,
    lon1: f64,
    lat2: f64,
    lon2: f64,
) -> Option<GeodesicInverse> {
    let f = ell.f;
    let a = ell.a;
    let b = ell.b();
    let l = wrap_pi(lon2 - lon1);
    let u1 = ((1.0 - f) * lat1.tan()).atan();
    let u2 = ((1.0 - f) * lat2.tan()).atan();
    let (su1, cu1) = u1.sin_cos();
    let (su2, cu2) = u2.sin_cos();
    let mut lambda = l;
    let mut converged = false;
    let (mut sin_s, mut cos_s, mut sigma, mut cos2a, mut cos2sm) = (0.0, 1.0, 0.0, 1.0, 0.0);
    let (mut sl, mut cl) = (0.0, 1.0);
    for _ in 0..200 {
        (sl, cl) = lambda.sin_cos();
        let t1 = cu2 * sl;
        let t2 = cu1 * su2 - su1 * cu2 * cl;
        sin_s = t1.hypot(t2);
        if sin_s == 0.0 {
            return Some(GeodesicInverse::default());
        }
        cos_s = su1 * su2 + cu1 * cu2 * cl;
        sigma = sin_s.atan2(cos_s);
        let sin_a = cu1 * cu2 * sl / sin_s;
        cos2a = 1.0 - sin_a * sin_a;
        cos2sm = if cos2a != 0.0 {
            cos_s - 2.0 * su1 * su2 / cos2a
        } else {
            0.0
        };
        let c = f / 16.0 * cos2a * (4.0 + f * (4.0 - 3.0 * cos2a));
        let prev = lambda;
        lambda = l
            + (1.0 - c)
                * f
                * sin_a
                * (sigma + c * sin_s * (cos2sm + c * cos_s * (-1.0 + 2.0 * cos2sm * cos2sm)));
        if (lambda - prev).abs() < 1e-12 {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    let usq = cos2a * (a * a - b * b) / (b * b);
    let (big_a, big_b) = vincenty_series(usq);
    let ds = delta_sigma(big_b, sin_s, cos_s, cos2sm);
    let distance = b * big_a * (sigma - ds);
    let azimuth1 = (cu2 * sl).atan2(cu1 * su2 - su1 * cu2 * cl);
    let azimuth2 = (cu1 * sl).atan2(-su1 * cu2 + cu1 * su2 * cl);
    Some(GeodesicInverse {
        distance,
        azimuth1,
        azimuth2,
    })
}

/// Vincenty direct problem on `ell`: from `(lat1, lon1)` (rad) along initial azimuth `az1` (rad)
/// for `distance` (m). Returns `(lat2, lon2, az2)` (rad), `az2` being the forward azimuth at the
/// end point; the longitude is wrapped to (−π, π].
pub fn vincenty_direct(
    ell: &Ellipsoid,
    lat1: f64,
    lon1: f64,
    az1: f64,
    distance: f64,
) -> (f64, f64, f64) {
    let f = ell.f;
    let a = ell.a;
    let b = ell.b();
    let (sa1, ca1) = az1.sin_cos();
    let tu1 = (1.0 - f) * lat1.tan();
    let cu1 = 1.0 / (1.0 + tu1 * tu1).sqrt();
    let su1 = tu1 * cu1;
    let sigma1 = tu1.atan2(ca1);
    let sin_a = cu1 * sa1;
    let cos2a = 1.0 - sin_a * sin_a;
    let usq = cos2a * (a * a - b * b) / (b * b);
    let (big_a, big_b) = vincenty_series(usq);
    let mut sigma = distance / (b * big_a);
    for _ in 0..200 {
        let (s, c) = sigma.sin_cos();
        let next = distance / (b * big_a) + delta_sigma(big_b, s, c, (2.0 * sigma1 + sigma).cos());
        let d = (next - sigma).abs();
        sigma = next;
        if d < 1e-13 {
            break;
        }
    }
    let (sin_s, cos_s) = sigma.sin_cos();
    let cos2sm = (2.0 * sigma1 + sigma).cos();
    let tmp = su1 * sin_s - cu1 * cos_s * ca1;
    let lat2 = (su1 * cos_s + cu1 * sin_s * ca1).atan2((1.0 - f) * sin_a.hypot(tmp));
    let lambda = (sin_s * sa1).atan2(cu1 * cos_s - su1 * sin_s * ca1);
    let c = f / 16.0 * cos2a * (4.0 + f * (4.0 - 3.0 * cos2a));
    let l = lambda
        - (1.0 - c)
            * f
            * sin_a
            * (sigma + c * sin_s * (cos2sm + c * cos_s * (-1.0 + 2.0 * cos2sm * cos2sm)));
    let az2 = sin_a.atan2(-tmp);
    (lat2, wrap_pi(lon1 + l), az2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dms(d: f64, m: f64, s: f64) -> f64 {
        let v = d.abs() + m / 60.0 + s / 3600.0;
        v.copysign(d).to_radians()
    }

    #[test]
    fn flinders_peak_to_buninyong() {
        // Vincenty (1975) / Geoscience Australia example.
        let lat1 = dms(-37.0, 57.0, 3.72030);
        let lon1 = dms(144.0, 25.0, 29.52440);
        let lat2 = dms(-37.0, 39.0, 10.15610);
        let lon2 = dms(143.0, 55.0, 35.38390);
        let inv = vincenty_inverse(&Ellipsoid::WGS84, lat1, lon1, lat2, lon2).unwrap();
        assert!((inv.distance - 54_972.271).abs() < 1e-3, "{}", inv.distance);
        let az1 = dms(306.0, 52.0, 5.37) - core::f64::consts::TAU;
        assert!(
            (inv.azimuth1 - az1).abs() < 1e-7,
            "{}",
            inv.azimuth1.to_degrees()
        );
        assert!((inv.azimuth1.to_degrees() - -53.1318).abs() < 1e-4);
        // Reverse azimuth 127°10′25.07″ = forward azimuth at 2 minus 180°.
        let rev = dms(127.0, 10.0, 25.07);
        assert!((wrap_pi(inv.azimuth2 + core::f64::consts::PI) - rev).abs() < 1e-7);

        let (la, lo, az2) = vincenty_direct(&Ellipsoid::WGS84, lat1, lon1, az1, 54_972.271);
        // The azimuth is published to 0.01″ (5e-8 rad, ≈ 3 mm at 55 km): 1e-9 rad ≈ 6 mm.
        assert!((la - lat2).abs() < 1e-9);
        assert!((lo - lon2).abs() < 1e-9);
        assert!((az2 - inv.azimuth2).abs() < 1e-7);
    }

    #[test]
    fn munich_to_paris() {
        // physics.md §2.5: MUC → CDG.
        let (lat1, lon1) = (48.3538f64.to_radians(), 11.7861f64.to_radians());
        let (lat2, lon2) = (49.0097f64.to_radians(), 2.5479f64.to_radians());
        let d = gc_distance(lat1, lon1, lat2, lon2);
        assert!((d - 681_707.0).abs() < 1.0, "{d}");
        let c = gc_initial_course(lat1, lon1, lat2, lon2).to_degrees();
        assert!((c - -80.403).abs() < 1e-3, "{c}");
        let inv = vincenty_inverse(&Ellipsoid::WGS84, lat1, lon1, lat2, lon2).unwrap();
        assert!((inv.distance - 683_739.0).abs() < 1.0, "{}", inv.distance);
        assert!((inv.azimuth1.to_degrees() - -80.421).abs() < 1e-3);
        // Direct problem on the sphere lands on CDG.
        let (la, lo) = gc_direct(lat1, lon1, gc_initial_course(lat1, lon1, lat2, lon2), d);
        assert!((la - lat2).abs() < 1e-12 && (lo - lon2).abs() < 1e-12);
    }

    #[test]
    fn great_circle_basics() {
        // Quarter meridian and quarter equator.
        let q = core::f64::consts::FRAC_PI_2 * R_MEAN;
        assert!((gc_distance(0.0, 0.0, core::f64::consts::FRAC_PI_2, 0.0) - q).abs() < 1e-6);
        assert!((gc_distance(0.0, 0.0, 0.0, core::f64::consts::FRAC_PI_2) - q).abs() < 1e-6);
        assert!(
            (gc_initial_course(0.0, 0.0, 0.0, 0.1) - core::f64::consts::FRAC_PI_2).abs() < 1e-15
        );
        assert!(gc_initial_course(0.0, 0.0, 0.1, 0.0).abs() < 1e-15);
        // One degree of arc = 111.195 km on the mean sphere.
        let d = gc_distance(0.0, 0.0, 1f64.to_radians(), 0.0);
        assert!((d - 111_195.08).abs() < 0.1);
        // Cross track: point north of an eastbound equator path is to the left (negative).
        let xt = gc_cross_track(0.0, 0.0, 0.0, 0.2, 0.01, 0.1);
        assert!((xt + 0.01 * R_MEAN).abs() < 1.0);
        // Direct across the antimeridian wraps the longitude.
        let (_, lo) = gc_direct(0.0, 3.1, core::f64::consts::FRAC_PI_2, 0.1 * R_MEAN);
        assert!((lo - (3.2 - core::f64::consts::TAU)).abs() < 1e-12);
    }

    #[test]
    fn vincenty_degenerate_and_round_trips() {
        let e = Ellipsoid::WGS84;
        let same = vincenty_inverse(&e, 0.5, 0.5, 0.5, 0.5).unwrap();
        assert_eq!(same.distance, 0.0);
        // Equatorial line: distance is a·Δλ.
        let eq = vincenty_inverse(&e, 0.0, 0.0, 0.0, 0.5).unwrap();
        assert!((eq.distance - e.a * 0.5).abs() < 1e-5);
        // Meridian quadrant: 10 001 965.729 m (WGS-84).
        let m = vincenty_inverse(&e, 0.0, 0.0, core::f64::consts::FRAC_PI_2, 0.0).unwrap();
        assert!((m.distance - 10_001_965.729).abs() < 1e-3, "{}", m.distance);
        // Direct/inverse consistency over long lines.
        for &(lat, az, s) in &[(0.3, 0.7, 3.0e6), (-1.0, -2.0, 8.0e6), (1.2, 3.0, 1.0e5)] {
            let (la, lo, _) = vincenty_direct(&e, lat, 0.2, az, s);
            let inv = vincenty_inverse(&e, lat, 0.2, la, lo).unwrap();
            assert!((inv.distance - s).abs() < 1e-4, "{}", inv.distance - s);
            assert!((inv.azimuth1 - az).abs() < 1e-9);
        }
        // Nearly antipodal points may fail to converge: must not panic.
        let _ = vincenty_inverse(&e, 0.0, 0.0, 0.5f64.to_radians(), 179.7f64.to_radians());
    }
}
