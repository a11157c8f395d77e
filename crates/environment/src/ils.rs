//! Instrument landing system: localizer and glide-path emitters with a simple receiver model.
//!
//! Geometry in the runway frame ([`crate::runway`]): x along the landing direction, y right,
//! z down, origin at the threshold centreline. An aircraft on final approach has x < 0.
//!
//! Sign conventions (ICAO Annex 10 Vol. I §3.1.3 / §3.1.5, `physics.md` §6):
//! - DDM = m(90 Hz) − m(150 Hz). 90 Hz predominates to the *left* of the localizer course (seen
//!   from an approaching aircraft) and *above* the glide path. Hence a positive localizer DDM
//!   means "aircraft left of course, fly right" and a positive glide-path DDM means "aircraft
//!   above the path, fly down".
//! - Angular deviations: `loc_dev` is the azimuth of the aircraft seen from the localizer antenna,
//!   positive to the right of the course line; `gs_dev` is the elevation of the aircraft seen from
//!   the glide-path antenna minus the path angle, positive above the path. Both in rad.
//!
//! Numbers (Annex 10, as summarised in `physics.md` §6): localizer displacement sensitivity 0.155
//! DDM at ±105 m from the centreline at the threshold (0.00145 DDM/m), course sector ≤ 6° full
//! angle; glide-path sensitivity 0.0875 DDM at ±0.12θ; coverage sectors: localizer ±10° to 25 NM
//! and ±35° to 17 NM, up to 7° elevation; glide path ±8° azimuth, 10 NM, 0.45θ to 1.75θ.
//! Outside the linear region the DDM rises smoothly (C¹, exponential approach) to a ceiling of
//! 0.20 (LOC, ≥ 0.18 out to 10° as recommended) or 0.25 (GS).

use crate::linalg::Vec3;
use crate::runway::RunwayFrame;

/// Localizer DDM at the course-sector edge (–). Source: Annex 10 §3.1.3.7.
pub const LOC_DDM_SECTOR_EDGE: f64 = 0.155;
/// Half-width of the course sector at the threshold (m). Source: Annex 10 §3.1.3.7.1.
pub const LOC_HALF_SECTOR_WIDTH: f64 = 105.0;
/// Localizer DDM per dot on the indicator (–): 0.155 full scale = 2 dots. Source: physics.md §6.3.
pub const LOC_DDM_PER_DOT: f64 = 0.0775;
/// Glide-path DDM at 0.12θ (–). Source: Annex 10 §3.1.5.6.
pub const GS_DDM_REF: f64 = 0.0875;
/// Angular displacement giving [`GS_DDM_REF`], as a fraction of the path angle. Source: Annex 10.
pub const GS_REF_FRACTION: f64 = 0.12;
/// Glide-path DDM per dot (–). Source: physics.md §6.3.
pub const GS_DDM_PER_DOT: f64 = 0.0875;
/// Glide-path DDM up to which the response is linear (–). Source: Annex 10 §3.1.5.6.
pub const GS_DDM_LINEAR: f64 = 0.175;
/// One nautical mile (m). Source: international definition.
pub const NM: f64 = 1852.0;

/// Localizer installation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Localizer {
    /// Distance of the antenna beyond the stop end of the runway (m), default 300.
    pub setback_beyond_stop_end: f64,
    /// Lateral offset of the antenna and course line from the centreline (m, + right), default 0.
    pub lateral_offset: f64,
    /// Alignment (bias) error of the course at the threshold (m, + moves the course right).
    pub alignment_error: f64,
    /// Ceiling of the DDM outside the course sector (–), default 0.20.
    pub ddm_max: f64,
    /// Coverage: range within ±10° (m), default 25 NM.
    pub range_10deg: f64,
    /// Coverage: range within ±35° (m), default 17 NM.
    pub range_35deg: f64,
    /// Coverage: maximum elevation angle seen from the antenna (rad), default 7°.
    pub max_elevation: f64,
}

impl Default for Localizer {
    fn default() -> Self {
        Self {
            setback_beyond_stop_end: 300.0,
            lateral_offset: 0.0,
            alignment_error: 0.0,
            ddm_max: 0.20,
            range_10deg: 25.0 * NM,
            range_35deg: 17.0 * NM,
            max_elevation: 7f64.to_radians(),
        }
    }
}

/// Glide-path installation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlideSlope {
    /// Path angle θ (rad), default 3°.
    pub angle: f64,
    /// ILS reference datum height over the threshold on the centreline (m), default 15 m (50 ft).
    pub reference_datum_height: f64,
    /// Lateral offset of the antenna from the centreline (m, + right), default 150 m.
    pub lateral_offset: f64,
    /// Ceiling of the DDM outside the linear region (–), default 0.25.
    pub ddm_max: f64,
    /// Coverage: half-angle in azimuth (rad), default 8°.
    pub azimuth_half_angle: f64,
    /// Coverage: range (m), default 10 NM.
    pub range: f64,
    /// Coverage: lowest elevation as a fraction of θ, default 0.45.
    pub min_elevation_fraction: f64,
    /// Coverage: highest elevation as a fraction of θ, default 1.75.
    pub max_elevation_fraction: f64,
}

impl Default for GlideSlope {
    fn default() -> Self {
        Self {
            angle: 3f64.to_radians(),
            reference_datum_height: 15.0,
            lateral_offset: 150.0,
            ddm_max: 0.25,
            azimuth_half_angle: 8f64.to_radians(),
            range: 10.0 * NM,
            min_elevation_fraction: 0.45,
            max_elevation_fraction: 1.75,
        }
    }
}

impl GlideSlope {
    /// Along-runway distance (m) of the glide-path antenna past the threshold. The path is a cone
    /// about the antenna mast, so the antenna is placed such that the cone passes at the
    /// reference datum height over the threshold centreline:
    /// √(x² + y_off²)·tanθ = RDH.
    pub fn antenna_x(&self) -> f64 {
        let d = self.reference_datum_height / self.angle.tan();
        (d * d - self.lateral_offset * self.lateral_offset)
            .max(0.0)
            .sqrt()
    }
}

/// An ILS installed on a runway.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ils {
    /// Runway frame.
    pub frame: RunwayFrame,
    /// Localizer.
    pub loc: Localizer,
    /// Glide path.
    pub gs: GlideSlope,
}

/// The angular part of [`IlsSignal`] ([`Ils::deviations`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IlsDeviations {
    /// Localizer angular deviation (rad), positive = aircraft right of the course line.
    pub loc_dev: f64,
    /// Distance to the localizer antenna along the runway axis (m).
    pub loc_distance: f64,
    /// Localizer inside its coverage volume.
    pub loc_valid: bool,
    /// Glide-path angular deviation (rad), positive = above the path.
    pub gs_dev: f64,
    /// Horizontal distance to the glide-path antenna (m).
    pub gs_distance: f64,
    /// Glide path inside its coverage volume.
    pub gs_valid: bool,
}

/// What an ILS receiver outputs for one antenna position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IlsSignal {
    /// Localizer DDM (–), positive = aircraft left of course (fly right).
    pub loc_ddm: f64,
    /// Localizer angular deviation (rad), positive = aircraft right of the course line.
    pub loc_dev: f64,
    /// Localizer deviation in dots (–), same sign as `loc_ddm`.
    pub loc_dots: f64,
    /// Lateral distance from the course line (m, + right), `d·tan(loc_dev)`.
    pub loc_lateral: f64,
    /// Horizontal distance to the localizer antenna along the course (m).
    pub loc_distance: f64,
    /// Localizer inside its coverage volume.
    pub loc_valid: bool,
    /// Glide-path DDM (–), positive = aircraft above the path (fly down).
    pub gs_ddm: f64,
    /// Glide-path angular deviation (rad), positive = above the path.
    pub gs_dev: f64,
    /// Glide-path deviation in dots (–), same sign as `gs_ddm`.
    pub gs_dots: f64,
    /// Vertical distance from the path (m, + above), `d·tan(gs_dev)`.
    pub gs_vertical: f64,
    /// Horizontal distance to the glide-path antenna (m).
    pub gs_distance: f64,
    /// Glide path inside its coverage volume.
    pub gs_valid: bool,
}

/// Linear response up to `edge_angle` with DDM `edge_ddm`, then a C¹ exponential approach to
/// `ddm_max`. Odd in `angle`.
fn ddm_shape(angle: f64, edge_angle: f64, edge_ddm: f64, ddm_max: f64) -> f64 {
    let x = angle.abs();
    let slope = edge_ddm / edge_angle;
    let d = if x <= edge_angle || ddm_max <= edge_ddm {
        slope * x
    } else {
        let span = ddm_max - edge_ddm;
        let k = slope / span;
        ddm_max - span * (-k * (x - edge_angle)).exp()
    };
    d.copysign(angle)
}

impl Ils {
    /// ILS with default installations on the given runway frame.
    pub fn new(frame: RunwayFrame) -> Self {
        Self {
            frame,
            loc: Localizer::default(),
            gs: GlideSlope::default(),
        }
    }

    /// Localizer antenna position in the runway frame (m).
    pub fn loc_antenna(&self) -> Vec3 {
        Vec3::new(
            self.frame.runway.length + self.loc.setback_beyond_stop_end,
            self.loc.lateral_offset,
            0.0,
        )
    }

    /// Glide-path antenna position (base of the mast) in the runway frame (m).
    pub fn gs_antenna(&self) -> Vec3 {
        Vec3::new(self.gs.antenna_x(), self.gs.lateral_offset, 0.0)
    }

    /// Half course-sector angle θ_h = atan(105 m / distance from the antenna to the threshold)
    /// (rad).
    pub fn loc_half_sector(&self) -> f64 {
        (LOC_HALF_SECTOR_WIDTH / self.loc_antenna().x).atan()
    }

    /// The angular deviations and validity flags of [`Ils::receive`] alone, without the DDMs,
    /// dots and distances (which cost two `exp` and two `tan`): what an ideal receiver's
    /// deviation outputs need, e.g. once per communication step.
    pub fn deviations(&self, p: Vec3) -> IlsDeviations {
        // Localizer.
        let la = self.loc_antenna();
        let d_loc = la.x - p.x;
        let y_rel = p.y - la.y - self.loc.alignment_error * (la.x - p.x) / la.x;
        let loc_dev = y_rel.atan2(d_loc);
        let horiz_loc = d_loc.hypot(p.y - la.y);
        let slant_loc = horiz_loc.hypot(p.z - la.z);
        let elev_loc = (la.z - p.z).atan2(horiz_loc);
        let az = loc_dev.abs();
        let in_sector = (az <= 10f64.to_radians() && slant_loc <= self.loc.range_10deg)
            || (az <= 35f64.to_radians() && slant_loc <= self.loc.range_35deg);
        let loc_valid = d_loc > 0.0 && in_sector && elev_loc <= self.loc.max_elevation;

        // Glide path.
        let ga = self.gs_antenna();
        let dx = ga.x - p.x;
        let dy = p.y - ga.y;
        let d_gs = dx.hypot(dy);
        let elev = (ga.z - p.z).atan2(d_gs);
        let theta = self.gs.angle;
        // Azimuth about the runway axis as seen from the glide-path antenna.
        let gs_az = (p.y - self.loc.lateral_offset).atan2(dx);
        let gs_valid = dx > 0.0
            && gs_az.abs() <= self.gs.azimuth_half_angle
            && d_gs.hypot(p.z - ga.z) <= self.gs.range
            && elev >= self.gs.min_elevation_fraction * theta
            && elev <= self.gs.max_elevation_fraction * theta;
        IlsDeviations {
            loc_dev,
            loc_distance: d_loc,
            loc_valid,
            gs_dev: elev - theta,
            gs_distance: d_gs,
            gs_valid,
        }
    }

    /// Receiver outputs for an antenna at runway-frame position `p` (m). Pure function; noise,
    /// filtering and failure modes belong to the sensor model of the caller.
    pub fn receive(&self, p: Vec3) -> IlsSignal {
        let d = self.deviations(p);
        let loc_ddm = -ddm_shape(
            d.loc_dev,
            self.loc_half_sector(),
            LOC_DDM_SECTOR_EDGE,
            self.loc.ddm_max,
        );
        let theta = self.gs.angle;
        let gs_ddm = ddm_shape(
            d.gs_dev,
            GS_REF_FRACTION * theta * GS_DDM_LINEAR / GS_DDM_REF,
            GS_DDM_LINEAR,
            self.gs.ddm_max,
        );
        IlsSignal {
            loc_ddm,
            loc_dev: d.loc_dev,
            loc_dots: loc_ddm / LOC_DDM_PER_DOT,
            loc_lateral: d.loc_distance * d.loc_dev.tan(),
            loc_distance: d.loc_distance,
            loc_valid: d.loc_valid,
            gs_ddm,
            gs_dev: d.gs_dev,
            gs_dots: gs_ddm / GS_DDM_PER_DOT,
            gs_vertical: d.gs_distance * d.gs_dev.tan(),
            gs_distance: d.gs_distance,
            gs_valid: d.gs_valid,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runway::Runway;

    fn ils() -> Ils {
        Ils::new(Runway::from_deg(48.3398, 11.7508, 450.0, 82.5, 3000.0, 45.0).frame())
    }

    #[test]
    fn localizer_annex10_reference_points() {
        let i = ils();
        // Half sector for a 3 000 m runway, antenna 300 m beyond: atan(105/3300) ≈ 1.82°.
        assert!((i.loc_half_sector().to_degrees() - 1.822).abs() < 1e-3);
        // 0.155 DDM at ±105 m at the threshold; left = positive (fly right).
        let left = i.receive(Vec3::new(0.0, -105.0, -15.0));
        let right = i.receive(Vec3::new(0.0, 105.0, -15.0));
        assert!((left.loc_ddm - 0.155).abs() < 1e-12, "{}", left.loc_ddm);
        assert!((right.loc_ddm + 0.155).abs() < 1e-12);
        assert!((left.loc_dots - 2.0).abs() < 1e-10);
        assert!(left.loc_valid && right.loc_valid);
        // 0.00145 DDM/m near the centreline at the threshold.
        let s = i.receive(Vec3::new(0.0, -1.0, -15.0)).loc_ddm;
        assert!(
            (s - 0.155 / 105.0).abs() < 1e-6 && (s - 0.00145).abs() < 3e-5,
            "{s}"
        );
        // On the centreline: zero.
        let c = i.receive(Vec3::new(-5000.0, 0.0, -300.0));
        assert!(c.loc_ddm.abs() < 1e-15 && c.loc_dev.abs() < 1e-15);
        // Outside the sector: ≥ 0.155, ≥ 0.18 by 10°, monotonic, ≤ ddm_max, valid to 35°.
        let mut last = 0.0;
        for k in 1..=35 {
            let a = (k as f64).to_radians();
            let d = 10_000.0;
            let p = Vec3::new(i.loc_antenna().x - d * a.cos(), -d * a.sin(), -500.0);
            let sig = i.receive(p);
            assert!(sig.loc_ddm >= last - 1e-15);
            assert!(sig.loc_ddm <= 0.2 + 1e-12);
            if a >= i.loc_half_sector() {
                assert!(sig.loc_ddm >= 0.155 - 1e-12);
            }
            if k == 10 {
                assert!(sig.loc_ddm >= 0.18);
            }
            assert!(sig.loc_valid, "{k} deg");
            last = sig.loc_ddm;
        }
    }

    #[test]
    fn localizer_coverage() {
        let i = ils();
        let x_ant = i.loc_antenna().x;
        // 24 NM on the centreline at 3 000 ft: valid; 26 NM: not.
        assert!(
            i.receive(Vec3::new(x_ant - 24.0 * NM, 0.0, -900.0))
                .loc_valid
        );
        assert!(
            !i.receive(Vec3::new(x_ant - 26.0 * NM, 0.0, -900.0))
                .loc_valid
        );
        // 20° off at 20 NM: beyond the 17 NM of the ±35° sector.
        let a = 20f64.to_radians();
        assert!(
            !i.receive(Vec3::new(
                x_ant - 20.0 * NM * a.cos(),
                20.0 * NM * a.sin(),
                -900.0
            ))
            .loc_valid
        );
        // Behind the antenna: invalid.
        assert!(!i.receive(Vec3::new(x_ant + 100.0, 0.0, -10.0)).loc_valid);
        // Above 7°: invalid.
        assert!(!i.receive(Vec3::new(0.0, 0.0, -x_ant * 0.2)).loc_valid);
    }

    #[test]
    fn glide_path_reference_points() {
        let i = ils();
        let gs = i.gs;
        let theta = gs.angle;
        let ga = i.gs_antenna();
        // The cone passes 15 m over the threshold centreline.
        let thr = i.receive(Vec3::new(0.0, 0.0, -15.0));
        assert!(thr.gs_dev.abs() < 1e-12 && thr.gs_ddm.abs() < 1e-12);
        // Put the aircraft on a ray from the antenna at elevation θ + δ.
        let at = |delta: f64, d: f64| {
            let e = theta + delta;
            let dx = (d * d - ga.y * ga.y).sqrt();
            Vec3::new(ga.x - dx, 0.0, -d * e.tan())
        };
        let up = i.receive(at(0.12 * theta, 10_000.0));
        assert!((up.gs_ddm - 0.0875).abs() < 1e-12, "{}", up.gs_ddm);
        assert!((up.gs_dots - 1.0).abs() < 1e-10);
        assert!(up.gs_valid);
        let down = i.receive(at(-0.12 * theta, 10_000.0));
        assert!((down.gs_ddm + 0.0875).abs() < 1e-12);
        let lin = i.receive(at(0.24 * theta, 10_000.0));
        assert!((lin.gs_ddm - 0.175).abs() < 1e-12);
        // Beyond: keeps rising, about 0.21 at 0.30θ (physics.md: ≈ 0.22).
        let far = i.receive(at(-0.30 * theta, 10_000.0));
        assert!(far.gs_ddm < -0.19 && far.gs_ddm > -0.25, "{}", far.gs_ddm);
        // Vertical deviation ≈ d·tan(dev).
        assert!((up.gs_vertical - 10_000.0 * (0.12 * theta).tan()).abs() < 1e-6);
        // Coverage: below 0.45θ, above 1.75θ, past the antenna, beyond 10 NM: invalid.
        assert!(!i.receive(at(-0.6 * theta, 10_000.0)).gs_valid);
        assert!(!i.receive(at(0.8 * theta, 10_000.0)).gs_valid);
        assert!(!i.receive(at(0.0, 11.0 * NM)).gs_valid);
        assert!(!i.receive(Vec3::new(ga.x + 10.0, 0.0, -1.0)).gs_valid);
        assert!(i.receive(at(0.0, 9.0 * NM)).gs_valid);
    }

    #[test]
    fn alignment_error_shifts_the_course_at_the_threshold() {
        let mut i = ils();
        i.loc.alignment_error = 7.5;
        let s = i.receive(Vec3::new(0.0, 7.5, -15.0));
        assert!(s.loc_ddm.abs() < 1e-12);
    }

    /// The deviations alone are exactly the corresponding fields of the full signal, inside
    /// and outside the coverage volumes.
    #[test]
    fn deviations_are_the_signals_angles() {
        let mut i = ils();
        i.loc.alignment_error = 3.0;
        for &(x, y, z) in &[
            (-5000.0, 30.0, -280.0),
            (-20_000.0, -900.0, -1200.0),
            (-60_000.0, 40.0, -3000.0),
            (500.0, 2.0, -3.0),
            (4000.0, 0.0, -10.0),
            (-3000.0, 8000.0, -500.0),
        ] {
            let p = Vec3::new(x, y, z);
            let (s, d) = (i.receive(p), i.deviations(p));
            assert_eq!(d.loc_dev.to_bits(), s.loc_dev.to_bits());
            assert_eq!(d.gs_dev.to_bits(), s.gs_dev.to_bits());
            assert_eq!((d.loc_valid, d.gs_valid), (s.loc_valid, s.gs_valid));
            assert_eq!(d.loc_distance, s.loc_distance);
            assert_eq!(d.gs_distance, s.gs_distance);
        }
    }
}
