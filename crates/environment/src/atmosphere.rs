//! US Standard Atmosphere 1976 (identical to the ICAO standard atmosphere below 32 km) from
//! −5 km to 86 km geometric altitude, off-standard days (ISA+ΔT), viscosity and airspeeds.
//!
//! Altitudes: `z` is geometric altitude above mean sea level (m); `h` is geopotential altitude
//! (m′, "geopotential metres"). The layer table is written in geopotential altitude. Above the
//! top of the table (84 852 m′ = 86 km) the values are held at the top values; below −5 km the
//! troposphere formula is extrapolated.
//!
//! Off-standard day: temperature is `T_ISA(h) + ΔT`, pressure keeps its standard relation to
//! altitude (so pressure altitude equals the standard altitude), density follows from the
//! ideal gas law. This is the convention assumed by aircraft altimetry and by OpenAP.
//!
//! Sources: US Standard Atmosphere 1976 (NOAA/NASA/USAF), defining constants and layer table;
//! base pressures recomputed by integrating the hydrostatic equation layer by layer
//! (`physics.md` §1.1–1.5).

/// Standard gravity (m/s²); also defines the geopotential metre. Source: US76 / CGPM 1901.
pub const G0: f64 = 9.80665;
/// Universal gas constant used by US76 (J/(kmol·K)). Source: US76 Table 2.
pub const R_STAR: f64 = 8314.32;
/// Sea-level molar mass of air (kg/kmol). Source: US76 Table 2.
pub const M0: f64 = 28.9644;
/// Specific gas constant of air R*/M0 (J/(kg·K)) = 287.053 07. Source: derived from US76.
pub const R_AIR: f64 = R_STAR / M0;
/// Ratio of specific heats γ (–). Source: US76.
pub const GAMMA: f64 = 1.4;
/// Sea-level standard temperature (K). Source: US76.
pub const T0: f64 = 288.15;
/// Sea-level standard pressure (Pa). Source: US76.
pub const P0: f64 = 101_325.0;
/// Sea-level standard density (kg/m³) = P0/(R T0) = 1.225 0. Source: derived from US76.
pub const RHO0: f64 = P0 / (R_AIR * T0);
/// Sea-level speed of sound (m/s), √(γ R T0) = 340.294. Source: derived from US76.
pub const A0: f64 = 340.294_107_786_935_3;
/// Earth radius for the geopotential conversion (m). Source: US76 (r0 = 6 356.766 km).
pub const R0_GEOPOTENTIAL: f64 = 6_356_766.0;
/// Sutherland constant β_s (kg/(m·s·K^½)). Source: US76 eq. 51.
pub const SUTHERLAND_BETA: f64 = 1.458e-6;
/// Sutherland temperature S (K). Source: US76 eq. 51.
pub const SUTHERLAND_S: f64 = 110.4;
/// Top of the layer table, geopotential (m′) = 86 km geometric. Source: US76.
pub const H_TOP: f64 = 84_852.0;
/// Bottom of the validity range of US76, geometric (m). Source: US76 (−5 km).
pub const Z_MIN: f64 = -5_000.0;

/// One layer of the table: base geopotential altitude (m′), lapse rate (K/m′), base
/// temperature (K), base pressure (Pa).
#[derive(Debug, Clone, Copy)]
struct Layer {
    h_b: f64,
    lapse: f64,
    t_b: f64,
    p_b: f64,
}

/// US76 layer table (geopotential). Base pressures recomputed by integration from
/// P0 with the US76 constants (agree with the US76 tables to the printed digits).
const LAYERS: [Layer; 7] = [
    Layer {
        h_b: 0.0,
        lapse: -0.0065,
        t_b: 288.15,
        p_b: 101_325.0,
    },
    Layer {
        h_b: 11_000.0,
        lapse: 0.0,
        t_b: 216.65,
        p_b: 22_632.063_973_462_91,
    },
    Layer {
        h_b: 20_000.0,
        lapse: 0.001,
        t_b: 216.65,
        p_b: 5_474.888_669_677_774,
    },
    Layer {
        h_b: 32_000.0,
        lapse: 0.0028,
        t_b: 228.65,
        p_b: 868.018_684_755_227_8,
    },
    Layer {
        h_b: 47_000.0,
        lapse: 0.0,
        t_b: 270.65,
        p_b: 110.906_305_554_965_9,
    },
    Layer {
        h_b: 51_000.0,
        lapse: -0.0028,
        t_b: 270.65,
        p_b: 66.938_873_118_687_27,
    },
    Layer {
        h_b: 71_000.0,
        lapse: -0.002,
        t_b: 214.65,
        p_b: 3.956_420_428_040_725,
    },
];

/// Atmospheric state at one point. All SI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AtmosphereState {
    /// Static temperature (K).
    pub t: f64,
    /// Static pressure (Pa).
    pub p: f64,
    /// Density (kg/m³).
    pub rho: f64,
    /// Speed of sound (m/s).
    pub a: f64,
    /// Dynamic viscosity (Pa·s).
    pub mu: f64,
}

impl AtmosphereState {
    /// Kinematic viscosity μ/ρ (m²/s).
    pub fn nu(&self) -> f64 {
        self.mu / self.rho
    }
}

/// Geopotential altitude h (m′) from geometric altitude z (m): h = r0 z/(r0 + z).
pub fn geometric_to_geopotential(z: f64) -> f64 {
    R0_GEOPOTENTIAL * z / (R0_GEOPOTENTIAL + z)
}

/// Geometric altitude z (m) from geopotential altitude h (m′): z = r0 h/(r0 − h).
pub fn geopotential_to_geometric(h: f64) -> f64 {
    R0_GEOPOTENTIAL * h / (R0_GEOPOTENTIAL - h)
}

fn layer_index(h: f64) -> usize {
    let mut i = 0;
    while i + 1 < LAYERS.len() && h >= LAYERS[i + 1].h_b {
        i += 1;
    }
    i
}

/// Standard-day temperature (K) and pressure (Pa) at geopotential altitude `h` (m′).
/// Held constant above [`H_TOP`]; extrapolated with the tropospheric lapse below 0.
pub fn standard_tp(h: f64) -> (f64, f64) {
    let h = h.min(H_TOP);
    let l = LAYERS[layer_index(h)];
    let dh = h - l.h_b;
    if l.lapse == 0.0 {
        (l.t_b, l.p_b * (-G0 * dh / (R_AIR * l.t_b)).exp())
    } else {
        let t = l.t_b + l.lapse * dh;
        (t, l.p_b * (l.t_b / t).powf(G0 / (R_AIR * l.lapse)))
    }
}

/// Speed of sound √(γ R T) (m/s) for static temperature `t` (K).
pub fn speed_of_sound(t: f64) -> f64 {
    (GAMMA * R_AIR * t).sqrt()
}

/// Dynamic viscosity (Pa·s) by Sutherland's law μ = β_s T^{3/2}/(T + S), `t` in K.
pub fn sutherland_viscosity(t: f64) -> f64 {
    SUTHERLAND_BETA * t * t.sqrt() / (t + SUTHERLAND_S)
}

/// Reynolds number ρ V l / μ (–) for density (kg/m³), speed (m/s), length (m), viscosity (Pa·s).
pub fn reynolds_number(rho: f64, v: f64, l: f64, mu: f64) -> f64 {
    rho * v * l / mu
}

/// Atmosphere at geopotential altitude `h` (m′) on a day `delta_t` (K) warmer than standard.
/// Pressure is the standard pressure at `h`; temperature is `T_ISA(h) + ΔT`.
pub fn at_geopotential(h: f64, delta_t: f64) -> AtmosphereState {
    let (t_std, p) = standard_tp(h);
    let t = t_std + delta_t;
    AtmosphereState {
        t,
        p,
        rho: p / (R_AIR * t),
        a: speed_of_sound(t),
        mu: sutherland_viscosity(t),
    }
}

/// Atmosphere at geometric altitude `z` (m above MSL), ISA+`delta_t` (K).
pub fn at_geometric(z: f64, delta_t: f64) -> AtmosphereState {
    at_geopotential(geometric_to_geopotential(z), delta_t)
}

/// Standard atmosphere (ΔT = 0) at geometric altitude `z` (m above MSL).
pub fn isa(z: f64) -> AtmosphereState {
    at_geometric(z, 0.0)
}

/// Pressure altitude (m′, geopotential, i.e. what a standard altimeter set to 1013.25 hPa reads)
/// for static pressure `p` (Pa). Inverse of [`standard_tp`]; pressures below the value at
/// [`H_TOP`] give [`H_TOP`].
pub fn pressure_altitude(p: f64) -> f64 {
    let mut i = LAYERS.len() - 1;
    while i > 0 && p > LAYERS[i].p_b {
        i -= 1;
    }
    let l = LAYERS[i];
    let h = if l.lapse == 0.0 {
        l.h_b - R_AIR * l.t_b / G0 * (p / l.p_b).ln()
    } else {
        l.h_b + l.t_b / l.lapse * ((p / l.p_b).powf(-R_AIR * l.lapse / G0) - 1.0)
    };
    h.min(H_TOP)
}

/// Mach number (–) from true airspeed (m/s) and speed of sound (m/s).
pub fn mach_from_tas(tas: f64, a: f64) -> f64 {
    tas / a
}

/// Dynamic pressure ½ρV² (Pa) from density (kg/m³) and true airspeed (m/s).
pub fn dynamic_pressure(rho: f64, tas: f64) -> f64 {
    0.5 * rho * tas * tas
}

/// Equivalent airspeed (m/s) from true airspeed (m/s) and density (kg/m³): EAS = TAS √(ρ/ρ0).
pub fn eas_from_tas(tas: f64, rho: f64) -> f64 {
    tas * (rho / RHO0).sqrt()
}

/// True airspeed (m/s) from equivalent airspeed (m/s) and density (kg/m³).
pub fn tas_from_eas(eas: f64, rho: f64) -> f64 {
    eas * (RHO0 / rho).sqrt()
}

/// Impact pressure q_c (Pa) for Mach `mach` (–) at static pressure `p` (Pa), subsonic
/// isentropic: q_c = p[(1 + (γ−1)/2 M²)^{γ/(γ−1)} − 1]. Valid for M ≤ 1 (no shock model);
/// the sign of `mach` is kept (negative airspeed gives negative q_c).
pub fn impact_pressure_from_mach(mach: f64, p: f64) -> f64 {
    let m2 = mach * mach;
    // γ/(γ−1) = 3.5: f^3.5 = f³·√f (f ≥ 1), without `powf`.
    let f = 1.0 + 0.5 * (GAMMA - 1.0) * m2;
    (p * (f * f * f * f.sqrt() - 1.0)).copysign(mach)
}

/// Mach number (–) from impact pressure `qc` (Pa) and static pressure `p` (Pa), subsonic
/// isentropic inverse of [`impact_pressure_from_mach`].
pub fn mach_from_impact_pressure(qc: f64, p: f64) -> f64 {
    let x = (qc.abs() / p + 1.0).powf((GAMMA - 1.0) / GAMMA) - 1.0;
    (2.0 / (GAMMA - 1.0) * x).sqrt().copysign(qc)
}

/// Calibrated airspeed (m/s) from impact pressure `qc` (Pa):
/// CAS = a0 √(2/(γ−1) [(q_c/p0 + 1)^{(γ−1)/γ} − 1]) (sea-level standard reference).
pub fn cas_from_impact_pressure(qc: f64) -> f64 {
    A0 * mach_from_impact_pressure(qc, P0)
}

/// Impact pressure (Pa) from calibrated airspeed (m/s); inverse of [`cas_from_impact_pressure`].
pub fn impact_pressure_from_cas(cas: f64) -> f64 {
    impact_pressure_from_mach(cas / A0, P0)
}

/// Calibrated airspeed (m/s) from Mach (–) at static pressure `p` (Pa).
pub fn cas_from_mach(mach: f64, p: f64) -> f64 {
    cas_from_impact_pressure(impact_pressure_from_mach(mach, p))
}

/// Mach (–) from calibrated airspeed (m/s) at static pressure `p` (Pa).
pub fn mach_from_cas(cas: f64, p: f64) -> f64 {
    mach_from_impact_pressure(impact_pressure_from_cas(cas), p)
}

/// Calibrated airspeed (m/s) from true airspeed (m/s) in the given atmosphere.
pub fn cas_from_tas(tas: f64, atm: &AtmosphereState) -> f64 {
    cas_from_mach(tas / atm.a, atm.p)
}

/// True airspeed (m/s) from calibrated airspeed (m/s) in the given atmosphere.
pub fn tas_from_cas(cas: f64, atm: &AtmosphereState) -> f64 {
    mach_from_cas(cas, atm.p) * atm.a
}

/// Geopotential altitude (m′) at which Mach `mach` equals calibrated airspeed `cas` (m/s) on the
/// standard pressure profile (the CAS/Mach crossover altitude), by bisection between 0 and 20 km.
/// Returns `None` if there is no crossover in that band.
pub fn crossover_altitude(cas: f64, mach: f64) -> Option<f64> {
    let f = |h: f64| cas_from_mach(mach, standard_tp(h).1) - cas;
    let (mut lo, mut hi) = (0.0, 20_000.0);
    if f(lo) * f(hi) > 0.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn derived_constants() {
        assert!(rel(R_AIR, 287.05307) < 1e-7);
        assert!(rel(RHO0, 1.2250) < 1e-4);
        assert!((speed_of_sound(T0) - A0).abs() < 1e-9);
        assert!(rel(sutherland_viscosity(T0), 1.7894e-5) < 1e-4);
        assert!(rel(sutherland_viscosity(T0) / RHO0, 1.4607e-5) < 1e-4);
    }

    #[test]
    fn physics_md_spot_values() {
        // physics.md §1.2, geopotential altitude.
        for &(h, t, p, rho) in &[
            (1000.0, 281.65, 89_874.6, 1.11164),
            (5000.0, 255.65, 54_019.9, 0.73612),
            (10_000.0, 223.15, 26_436.3, 0.41271),
            (15_000.0, 216.65, 12_044.6, 0.19367),
        ] {
            let s = at_geopotential(h, 0.0);
            assert!((s.t - t).abs() < 1e-9, "T at {h}");
            assert!(rel(s.p, p) < 5e-6, "p at {h}: {}", s.p);
            assert!(rel(s.rho, rho) < 2e-5, "rho at {h}: {}", s.rho);
        }
    }

    #[test]
    fn us76_table_values_at_geometric_altitudes() {
        // US Standard Atmosphere 1976, Table I (geometric altitude): T (K), p (Pa), ρ (kg/m³).
        // (At 86 km the table's 186.87 K is the kinetic temperature; the layered model gives the
        // molecular-scale temperature 186.946 K, which is what US76 uses for p and ρ.)
        for &(z, t, p, rho) in &[
            (0.0, 288.150, 1.01325e5, 1.2250),
            (11_000.0, 216.774, 2.2700e4, 3.6480e-1),
            (20_000.0, 216.650, 5.5293e3, 8.8910e-2),
            (32_000.0, 228.490, 8.8906e2, 1.3555e-2),
            (86_000.0, 186.946, 3.7338e-1, 6.958e-6),
        ] {
            let s = isa(z);
            assert!((s.t - t).abs() < 2e-3, "T at {z}: {}", s.t);
            assert!(rel(s.p, p) < 1e-4, "p at {z}: {}", s.p);
            assert!(rel(s.rho, rho) < 2e-4, "rho at {z}: {}", s.rho);
        }
    }

    #[test]
    fn us76_layer_bases_geopotential() {
        // US76 layer bases (geopotential), physics.md §1.2 / US76 Table 4.
        for &(h, t, p, rho) in &[
            (47_000.0, 270.65, 110.9063, 1.4275e-3),
            (51_000.0, 270.65, 66.93887, 8.6161e-4),
            (71_000.0, 214.65, 3.956420, 6.4211e-5),
        ] {
            let s = at_geopotential(h, 0.0);
            assert!((s.t - t).abs() < 1e-9);
            assert!(rel(s.p, p) < 1e-6, "p at {h}: {}", s.p);
            assert!(rel(s.rho, rho) < 1e-4, "rho at {h}: {}", s.rho);
        }
    }

    #[test]
    fn nesc_check_values_at_30000_ft() {
        // NESC check-case 1, sim_06 t = 0 row (30 000 ft geometric), converted to SI. Temperature
        // agrees to 1e-9; that tool's pressure (and so density) is 1.9e-5 higher than the US76
        // integration and its speed of sound 9e-7 lower (slightly different gas constant), so
        // p and ρ are checked to 3e-5 and a to 1e-6.
        let s = isa(30_000.0 * 0.3048);
        assert!(rel(s.t, 411.838_872_948_599_1 / 1.8) < 1e-9);
        assert!(rel(s.p, 629.679_929_502_009_6 * 47.880_258_980_335_8) < 3e-5);
        assert!(rel(s.rho, 8.907_042_526_446_323e-4 * 515.378_818_492_641) < 3e-5);
        assert!(rel(s.a, 994.849_028_771_755_9 * 0.3048) < 1e-6);
    }

    #[test]
    fn layers_are_continuous() {
        for w in LAYERS.windows(2) {
            let (l, n) = (w[0], w[1]);
            let dh = n.h_b - l.h_b;
            let t = l.t_b + l.lapse * dh;
            let p = if l.lapse == 0.0 {
                l.p_b * (-G0 * dh / (R_AIR * l.t_b)).exp()
            } else {
                l.p_b * (l.t_b / t).powf(G0 / (R_AIR * l.lapse))
            };
            assert!((t - n.t_b).abs() < 1e-9);
            assert!(rel(p, n.p_b) < 1e-12);
        }
    }

    #[test]
    fn geopotential_conversion() {
        assert!((geometric_to_geopotential(11_000.0) - 10_981.0).abs() < 0.05);
        assert!((geometric_to_geopotential(20_000.0) - 19_937.3).abs() < 0.05);
        assert!((geopotential_to_geometric(H_TOP) - 86_000.0).abs() < 1.0);
        for z in [-5000.0, 0.0, 1234.5, 50_000.0] {
            assert!((geopotential_to_geometric(geometric_to_geopotential(z)) - z).abs() < 1e-8);
        }
    }

    #[test]
    fn off_standard_day_keeps_pressure() {
        let s = at_geopotential(3000.0, 15.0);
        let std = at_geopotential(3000.0, 0.0);
        assert_eq!(s.p, std.p);
        assert!((s.t - std.t - 15.0).abs() < 1e-12);
        assert!(s.rho < std.rho);
        assert!((pressure_altitude(s.p) - 3000.0).abs() < 1e-6);
    }

    #[test]
    fn pressure_altitude_inverts_the_table() {
        let mut h = -4000.0;
        while h < H_TOP {
            let (_, p) = standard_tp(h);
            assert!((pressure_altitude(p) - h).abs() < 1e-6, "h = {h}");
            h += 997.0;
        }
        assert!((pressure_altitude(P0)).abs() < 1e-9);
    }

    #[test]
    fn reynolds_a320_approach() {
        let s = isa(0.0);
        let re = reynolds_number(s.rho, 70.0, 4.19, s.mu);
        assert!((re / 2.0e7 - 1.0).abs() < 0.02, "{re}");
    }

    #[test]
    fn airspeed_round_trips() {
        for &z in &[0.0, 3000.0, 10_000.0, 12_500.0] {
            let atm = isa(z);
            for &tas in &[30.0, 70.0, 150.0, 230.0, 300.0] {
                let m = tas / atm.a;
                if m >= 1.0 {
                    continue;
                }
                let cas = cas_from_tas(tas, &atm);
                assert!((tas_from_cas(cas, &atm) - tas).abs() < 1e-9);
                assert!((mach_from_cas(cas, atm.p) - m).abs() < 1e-12);
                let eas = eas_from_tas(tas, atm.rho);
                assert!((tas_from_eas(eas, atm.rho) - tas).abs() < 1e-10);
                // CAS ≥ EAS (compressibility) and EAS ≤ TAS above sea level.
                assert!(cas >= eas - 1e-9);
                assert!(eas <= tas + 1e-9);
            }
        }
        // At sea level, standard day: CAS = EAS = TAS.
        let sl = isa(0.0);
        assert!((cas_from_tas(120.0, &sl) - 120.0).abs() < 1e-9);
        assert!((eas_from_tas(120.0, sl.rho) - 120.0).abs() < 1e-3);
        // q̄ = ½ γ p M²
        let atm = isa(9000.0);
        let v = 200.0;
        let q1 = dynamic_pressure(atm.rho, v);
        let q2 = 0.5 * GAMMA * atm.p * (v / atm.a).powi(2);
        assert!(rel(q1, q2) < 1e-12);
    }

    #[test]
    fn known_cas_at_altitude() {
        // Independent numbers (recomputed with a separate script from the St Venant relations;
        // they match the usual flight-manual rule of thumb): M 0.78 at FL350 (h = 10 668 m′)
        // is CAS ≈ 264.5 kt, and the 300 kt / M 0.78 crossover is at ≈ 29 300 ft.
        let kt = 1852.0 / 3600.0;
        let (_, p350) = standard_tp(35_000.0 * 0.3048);
        let cas = cas_from_mach(0.78, p350) / kt;
        assert!(
            (cas - 264.45).abs() < 0.05,
            "CAS at FL350, M0.78 = {cas} kt"
        );
        let h = crossover_altitude(300.0 * kt, 0.78).unwrap() / 0.3048;
        assert!((h - 29_314.0).abs() < 2.0, "crossover {h} ft");
        // M 1 at sea level is CAS = a0.
        assert!((cas_from_mach(1.0, P0) - A0).abs() < 1e-9);
    }
}
