//! Wind: a steady wind with an altitude profile (wind shear) plus Dryden turbulence.
//!
//! - Wind vectors are NED velocities of the air mass relative to the Earth (m/s): a wind *from*
//!   the west has a positive east component.
//! - Shear profiles ([`ShearLaw`]) scale the reference wind with height above ground level:
//!   power law u(h) = u_ref (h/h_ref)^α (Hellmann; α ≈ 1/7 over open terrain) or logarithmic law
//!   u(h) = u_ref ln(h/z0)/ln(h_ref/z0) (neutral surface layer; MIL-F-8785C §3.7.2.1 uses it with
//!   h_ref = 20 ft, z0 = 0.15 ft for flight phase C and 2 ft otherwise). Below the roughness
//!   length (log law) or at h ≤ 0 (power law) the wind is zero; above `h_cap` it is held.
//! - Turbulence ([`Dryden`]): MIL-F-8785C §3.7.2.2 / MIL-HDBK-1797 Dryden spectra
//!   Φ_u(Ω) = σ_u² (2L_u/π) / (1 + (L_uΩ)²),
//!   Φ_v(Ω) = σ_v² (L_v/π) (1 + 3(L_vΩ)²)/(1 + (L_vΩ)²)², Φ_w likewise with L_w, σ_w,
//!   converted to time with Taylor's frozen-field hypothesis (ω = VΩ, τ = L/V).
//!   The shaping filters are discretised *exactly* for white-noise input (zero-order-hold of the
//!   parameters over a step): the state transition is e^{AΔt} and the driving noise is drawn
//!   from the exact discrete covariance Q_d = ∫₀^Δt e^{As} B Bᵀ e^{Aᵀs} ds, so the sampled
//!   process has exactly the Dryden variance and autocorrelation for any step size.
//!   The filter states are normalised (unit variance scale) and multiplied by σ at the output,
//!   so σ may change with altitude without transients.
//!   Gust components are returned along the turbulence axes chosen by the caller (8785C: body
//!   axes at medium/high altitude, mean-wind axes at low altitude). Rotational gusts are not
//!   modelled.

use crate::linalg::Vec3;
use crate::random::Rng;
use snapshot::{Reader, Snapshot, SnapshotError};

/// One foot (m). Source: international yard and pound agreement (1959).
pub const FT: f64 = 0.3048;
/// One knot (m/s). Source: 1 NM = 1852 m.
pub const KT: f64 = 1852.0 / 3600.0;
/// MIL-F-8785C wind speed at 20 ft for light turbulence (m/s): 15 kt. Source: MIL-F-8785C §3.7.2.2.
pub const W20_LIGHT: f64 = 15.0 * KT;
/// MIL-F-8785C wind speed at 20 ft for moderate turbulence (m/s): 30 kt. Source: MIL-F-8785C.
pub const W20_MODERATE: f64 = 30.0 * KT;
/// MIL-F-8785C wind speed at 20 ft for severe turbulence (m/s): 45 kt. Source: MIL-F-8785C.
pub const W20_SEVERE: f64 = 45.0 * KT;
/// Scale length above 2000 ft (m): 1750 ft. Source: MIL-F-8785C §3.7.2.3 (Dryden form).
pub const L_HIGH: f64 = 1750.0 * FT;

/// How the steady wind varies with height above ground.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ShearLaw {
    /// No variation with height.
    #[default]
    Constant,
    /// u = u_ref (h/h_ref)^exponent for h > 0, 0 at and below the ground.
    PowerLaw {
        /// Hellmann exponent α (–), ≈ 1/7 for open terrain.
        exponent: f64,
    },
    /// u = u_ref ln(h/z0)/ln(h_ref/z0) for h > z0, 0 below.
    LogLaw {
        /// Roughness length z0 (m); MIL-F-8785C: 0.15 ft (phase C), 2 ft (other phases).
        z0: f64,
    },
}

/// A steady wind with an altitude profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindProfile {
    /// Horizontal wind speed at `h_ref` (m/s).
    pub speed_ref: f64,
    /// Direction the wind blows *from* (rad from true north, clockwise; meteorological).
    pub from_direction: f64,
    /// Vertical wind (m/s, positive down), not shaped by the profile.
    pub down: f64,
    /// Reference height above ground (m), e.g. 10 m (WMO) or 20 ft (MIL-F-8785C).
    pub h_ref: f64,
    /// Height above ground (m) above which the wind is held constant.
    pub h_cap: f64,
    /// Shape of the profile.
    pub law: ShearLaw,
}

impl Default for WindProfile {
    fn default() -> Self {
        Self {
            speed_ref: 0.0,
            from_direction: 0.0,
            down: 0.0,
            h_ref: 10.0,
            h_cap: 1.0e5,
            law: ShearLaw::Constant,
        }
    }
}

impl WindProfile {
    /// A uniform wind of `speed` (m/s) from `from_direction` (rad).
    pub fn steady(speed: f64, from_direction: f64) -> Self {
        Self {
            speed_ref: speed,
            from_direction,
            ..Self::default()
        }
    }

    /// Horizontal speed factor u(h)/u_ref (–) at height `h_agl` (m above ground).
    pub fn shear_factor(&self, h_agl: f64) -> f64 {
        let h = h_agl.min(self.h_cap);
        match self.law {
            ShearLaw::Constant => 1.0,
            ShearLaw::PowerLaw { exponent } => {
                if h <= 0.0 {
                    0.0
                } else {
                    (h / self.h_ref).powf(exponent)
                }
            }
            ShearLaw::LogLaw { z0 } => {
                if h <= z0 {
                    0.0
                } else {
                    (h / z0).ln() / (self.h_ref / z0).ln()
                }
            }
        }
    }

    /// Wind velocity in NED (m/s) at height `h_agl` (m above ground).
    pub fn wind_ned(&self, h_agl: f64) -> Vec3 {
        let u = self.speed_ref * self.shear_factor(h_agl);
        let (s, c) = self.from_direction.sin_cos();
        Vec3::new(-u * c, -u * s, self.down)
    }
}

/// Dryden intensities and scale lengths along the three turbulence axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenParams {
    /// RMS gust velocities σ_u, σ_v, σ_w (m/s).
    pub sigma: Vec3,
    /// Scale lengths L_u, L_v, L_w (m).
    pub length: Vec3,
}

impl Default for DrydenParams {
    fn default() -> Self {
        Self {
            sigma: Vec3::ZERO,
            length: Vec3::new(L_HIGH, L_HIGH, L_HIGH),
        }
    }
}

impl DrydenParams {
    /// Same σ (m/s) and L (m) on every axis.
    pub fn isotropic(sigma: f64, length: f64) -> Self {
        Self {
            sigma: Vec3::new(sigma, sigma, sigma),
            length: Vec3::new(length, length, length),
        }
    }

    /// MIL-F-8785C low-altitude model (valid 10 ft < h < 1000 ft; `h_agl` is clamped to that band),
    /// `w20` the wind speed at 20 ft (m/s):
    /// L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2, σ_w = 0.1 W20,
    /// σ_u = σ_v = σ_w/(0.177 + 0.000823 h)^0.4 (h and L in ft inside the formulas).
    pub fn low_altitude(h_agl: f64, w20: f64) -> Self {
        let h = (h_agl / FT).clamp(10.0, 1000.0);
        let k = 0.177 + 0.000823 * h;
        let l_uv = h / k.powf(1.2) * FT;
        let sw = 0.1 * w20;
        let suv = sw / k.powf(0.4);
        Self {
            sigma: Vec3::new(suv, suv, sw),
            length: Vec3::new(l_uv, l_uv, h * FT),
        }
    }

    /// MIL-F-8785C / MIL-HDBK-1797 over the whole altitude range: the low-altitude model up to
    /// 1000 ft, L = 1750 ft and σ = `sigma_high` (m/s, e.g. from the probability-of-exceedance
    /// chart) on all axes from 2000 ft, linear interpolation of σ and L in between.
    pub fn mil_f_8785c(h_agl: f64, w20: f64, sigma_high: f64) -> Self {
        let h_ft = h_agl / FT;
        if h_ft <= 1000.0 {
            return Self::low_altitude(h_agl, w20);
        }
        let high = Self::isotropic(sigma_high, L_HIGH);
        if h_ft >= 2000.0 {
            return high;
        }
        let low = Self::low_altitude(1000.0 * FT, w20);
        let s = (h_ft - 1000.0) / 1000.0;
        Self {
            sigma: low.sigma + (high.sigma - low.sigma) * s,
            length: low.length + (high.length - low.length) * s,
        }
    }
}

/// Discrete covariance integrals for the double-pole Dryden filter, U = Δt/τ:
/// I0 = ∫₀^U e^{−2u} du, I1 = ∫₀^U u e^{−2u} du, I2 = ∫₀^U u² e^{−2u} du.
fn dryden_integrals(u: f64) -> (f64, f64, f64) {
    let i0 = -0.5 * (-2.0 * u).exp_m1();
    if u < 0.1 {
        // Series avoid cancellation: Σ (−2)^n U^{n+k+1} / (n! (n+k+1)), k = 1, 2.
        let (mut i1, mut i2) = (0.0, 0.0);
        let mut term = 1.0; // (−2U)^n / n!
        for n in 0..20 {
            let nf = n as f64;
            i1 += term * u * u / (nf + 2.0);
            i2 += term * u * u * u / (nf + 3.0);
            term *= -2.0 * u / (nf + 1.0);
        }
        (i0, i1, i2)
    } else {
        let e = (-2.0 * u).exp();
        (
            i0,
            0.25 - 0.25 * e * (2.0 * u + 1.0),
            0.25 - 0.25 * e * (2.0 * u * u + 2.0 * u + 1.0),
        )
    }
}

/// Dryden turbulence generator (run-time state: normalised filter states and the PRNG).
///
/// Filters (τ = L/V): u: H(s) = σ_u √2 · 1/(1 + τs) on unit-intensity noise (1st order);
/// v, w: H(s) = σ (1 + √3 τs)/(1 + τs)², realised as y = σ(√3 x₁ + (1 − √3) x₂) with
/// ẋ₁ = (η − x₁)/τ, ẋ₂ = (x₁ − x₂)/τ, whose stationary covariance is [[½, ¼], [¼, ¼]] and output
/// variance exactly σ². The states start at zero (no gust at t = 0) unless
/// [`Dryden::start_stationary`] is called.
#[derive(Debug, Clone, PartialEq)]
pub struct Dryden {
    rng: Rng,
    xu: f64,
    xv: [f64; 2],
    xw: [f64; 2],
}

impl Default for Dryden {
    fn default() -> Self {
        Self::new(0)
    }
}

const SQRT3: f64 = 1.732_050_807_568_877_2;
/// Lowest airspeed used to form τ = L/V (m/s); avoids the frozen-field singularity at V → 0.
pub const DRYDEN_MIN_AIRSPEED: f64 = 1.0;

impl Dryden {
    /// A generator with all states zero, seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: Rng::new(seed),
            xu: 0.0,
            xv: [0.0; 2],
            xw: [0.0; 2],
        }
    }

    /// Reset the states to zero and re-seed.
    pub fn reset(&mut self, seed: u64) {
        *self = Self::new(seed);
    }

    /// Draw the filter states from their stationary distribution (the gust is then statistically
    /// stationary from the first sample).
    pub fn start_stationary(&mut self) {
        self.xu = self.rng.normal();
        // Cholesky of [[1/2, 1/4], [1/4, 1/4]]: l11 = √½, l21 = ¼/√½, l22 = √(¼ − ⅛) = √⅛.
        let (l11, l21, l22) = (0.5f64.sqrt(), 0.25 / 0.5f64.sqrt(), 0.125f64.sqrt());
        for x in [&mut self.xv, &mut self.xw] {
            let (n1, n2) = (self.rng.normal(), self.rng.normal());
            *x = [l11 * n1, l21 * n1 + l22 * n2];
        }
    }

    fn step_first_order(x: &mut f64, u: f64, rng: &mut Rng) {
        let a = (-u).exp();
        // Exact: variance of the state stays 1 → noise variance 1 − a².
        *x = a * *x + (-(-2.0 * u).exp_m1()).sqrt() * rng.normal();
    }

    fn step_second_order(x: &mut [f64; 2], u: f64, rng: &mut Rng) {
        let e = (-u).exp();
        let (x1, x2) = (x[0], x[1]);
        let (i0, i1, i2) = dryden_integrals(u);
        let l11 = i0.sqrt();
        let l21 = if l11 > 0.0 { i1 / l11 } else { 0.0 };
        let l22 = (i2 - l21 * l21).max(0.0).sqrt();
        let (n1, n2) = (rng.normal(), rng.normal());
        x[0] = e * x1 + l11 * n1;
        x[1] = e * (u * x1 + x2) + l21 * n1 + l22 * n2;
    }

    /// Advance by `dt` (s) at true airspeed `airspeed` (m/s, clamped to ≥ 1 m/s) and return the
    /// gust velocity `[u_g, v_g, w_g]` (m/s) along the turbulence axes. No allocation.
    pub fn step(&mut self, dt: f64, airspeed: f64, params: &DrydenParams) -> Vec3 {
        let v = airspeed.max(DRYDEN_MIN_AIRSPEED);
        if dt > 0.0 {
            let uu = dt * v / params.length.x.max(1e-3);
            let uv = dt * v / params.length.y.max(1e-3);
            let uw = dt * v / params.length.z.max(1e-3);
            Self::step_first_order(&mut self.xu, uu, &mut self.rng);
            Self::step_second_order(&mut self.xv, uv, &mut self.rng);
            Self::step_second_order(&mut self.xw, uw, &mut self.rng);
        }
        self.gust(params)
    }

    /// Current gust velocity (m/s) for the given intensities, without advancing.
    pub fn gust(&self, params: &DrydenParams) -> Vec3 {
        let y = |x: &[f64; 2]| SQRT3 * x[0] + (1.0 - SQRT3) * x[1];
        Vec3::new(
            params.sigma.x * self.xu,
            params.sigma.y * y(&self.xv),
            params.sigma.z * y(&self.xw),
        )
    }
}

impl Snapshot for Dryden {
    fn save(&self, out: &mut Vec<u8>) {
        self.rng.save(out);
        self.xu.save(out);
        self.xv.save(out);
        self.xw.save(out);
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.rng.load(input)?;
        self.xu.load(input)?;
        self.xv.load(input)?;
        self.xw.load(input)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_wind_direction_convention() {
        let w = WindProfile::steady(10.0, 270f64.to_radians()).wind_ned(100.0);
        assert!(w.x.abs() < 1e-12 && (w.y - 10.0).abs() < 1e-12, "{w:?}");
        let n = WindProfile::steady(5.0, 0.0).wind_ned(0.0);
        assert!((n.x + 5.0).abs() < 1e-12);
    }

    #[test]
    fn shear_profiles() {
        let mut p = WindProfile {
            speed_ref: 10.0,
            h_ref: 10.0,
            law: ShearLaw::PowerLaw {
                exponent: 1.0 / 7.0,
            },
            ..Default::default()
        };
        assert!((p.shear_factor(10.0) - 1.0).abs() < 1e-15);
        assert!((p.shear_factor(1280.0) - 2.0).abs() < 1e-12);
        assert_eq!(p.shear_factor(0.0), 0.0);
        p.law = ShearLaw::LogLaw { z0: 0.15 * FT };
        p.h_ref = 20.0 * FT;
        assert!((p.shear_factor(20.0 * FT) - 1.0).abs() < 1e-15);
        assert_eq!(p.shear_factor(0.01), 0.0);
        // Monotonic increase and held above the cap.
        p.h_cap = 300.0;
        assert!(p.shear_factor(100.0) < p.shear_factor(200.0));
        assert_eq!(p.shear_factor(300.0), p.shear_factor(3000.0));
    }

    #[test]
    fn mil_f_8785c_parameters() {
        // At 1000 ft: k = 1, so L_u = L_v = L_w = 1000 ft and σ_u = σ_v = σ_w = 0.1 W20.
        let p = DrydenParams::low_altitude(1000.0 * FT, W20_MODERATE);
        assert!((p.length.x - 1000.0 * FT).abs() < 1e-9 && (p.length.z - 1000.0 * FT).abs() < 1e-9);
        assert!((p.sigma.x - 0.1 * W20_MODERATE).abs() < 1e-12);
        // At 100 ft: L_w = 100 ft, σ_u/σ_w = 1/(0.177+0.0823)^0.4.
        let q = DrydenParams::low_altitude(100.0 * FT, W20_LIGHT);
        assert!((q.length.z - 100.0 * FT).abs() < 1e-9);
        assert!((q.sigma.x / q.sigma.z - 1.0 / 0.2593f64.powf(0.4)).abs() < 1e-9);
        let m = DrydenParams::mil_f_8785c(1500.0 * FT, W20_LIGHT, 2.0);
        assert!((m.length.x - 0.5 * (1000.0 + 1750.0) * FT).abs() < 1e-9);
        assert_eq!(
            DrydenParams::mil_f_8785c(5000.0, W20_LIGHT, 2.0),
            DrydenParams::isotropic(2.0, L_HIGH)
        );
    }

    #[test]
    fn discrete_covariance_series_matches_closed_form() {
        for &u in &[0.05, 0.0999] {
            let (a0, a1, a2) = dryden_integrals(u);
            let e = (-2.0 * u).exp();
            let b1 = 0.25 - 0.25 * e * (2.0 * u + 1.0);
            let b2 = 0.25 - 0.25 * e * (2.0 * u * u + 2.0 * u + 1.0);
            assert!((a0 - 0.5 * (1.0 - e)).abs() < 1e-15);
            assert!(((a1 - b1) / b1).abs() < 1e-9, "{a1} {b1}");
            assert!(((a2 - b2) / b2).abs() < 1e-7, "{a2} {b2}");
        }
    }

    fn run(seed: u64, n: usize, dt: f64, v: f64, p: &DrydenParams) -> (Vec3, f64) {
        let mut d = Dryden::new(seed);
        d.start_stationary();
        let mut s2 = Vec3::ZERO;
        let lag = (p.length.x / v / dt).round() as usize; // one correlation time of u
        let mut hist = vec![0.0; lag];
        let (mut acc, mut cnt) = (0.0, 0usize);
        for k in 0..n {
            let g = d.step(dt, v, p);
            s2 += g.hadamard(g);
            let slot = k % lag;
            if k >= lag {
                acc += g.x * hist[slot];
                cnt += 1;
            }
            hist[slot] = g.x;
        }
        (s2 / n as f64, acc / cnt as f64)
    }

    #[test]
    fn dryden_variances_and_correlation() {
        // τ = 1 s for every axis; 400 000 samples at 0.25 s = 1e5 s ≈ 5e4 independent samples.
        let p = DrydenParams {
            sigma: Vec3::new(1.5, 2.0, 1.0),
            length: Vec3::new(100.0, 100.0, 100.0),
        };
        let (var, r_tau) = run(7, 400_000, 0.25, 100.0, &p);
        assert!((var.x / 2.25 - 1.0).abs() < 0.03, "{var:?}");
        assert!((var.y / 4.0 - 1.0).abs() < 0.03, "{var:?}");
        assert!((var.z / 1.0 - 1.0).abs() < 0.03, "{var:?}");
        // Autocorrelation of u at one τ: σ² e^{−1}.
        assert!(
            (r_tau / (2.25 * (-1.0f64).exp()) - 1.0).abs() < 0.05,
            "{r_tau}"
        );
    }

    #[test]
    fn dryden_variance_does_not_depend_on_step() {
        let p = DrydenParams::isotropic(1.0, 30.0);
        // The same 3,000 s (about 6,000 correlation times of L/V = 0.5 s: standard error
        // ≈ 2 %, allow 8 %) at a 10 ms step (U = V·dt/L = 0.02, series branch) and at a 250 ms
        // step (U = 0.5, closed form): σ² = 1 at both.
        for (seed, n, dt) in [(3, 300_000, 0.01), (4, 12_000, 0.25)] {
            let (var, _) = run(seed, n, dt, 60.0, &p);
            assert!(
                (var.x - 1.0).abs() < 0.08
                    && (var.y - 1.0).abs() < 0.08
                    && (var.z - 1.0).abs() < 0.08,
                "dt {dt}: {var:?}"
            );
        }
    }

    #[test]
    fn dryden_reproducible_and_snapshot_bit_exact() {
        let p = DrydenParams::low_altitude(200.0, W20_MODERATE);
        let mut a = Dryden::new(99);
        let mut b = Dryden::new(99);
        for _ in 0..500 {
            assert_eq!(a.step(0.02, 70.0, &p), b.step(0.02, 70.0, &p));
        }
        let mut bytes = Vec::new();
        a.save(&mut bytes);
        let reference: Vec<Vec3> = (0..200).map(|_| a.step(0.02, 70.0, &p)).collect();
        let mut c = Dryden::new(1);
        let mut r = Reader::new(&bytes);
        c.load(&mut r).unwrap();
        assert_eq!(r.remaining(), 0);
        for g in reference {
            let h = c.step(0.02, 70.0, &p);
            assert_eq!(g.x.to_bits(), h.x.to_bits());
            assert_eq!(g.y.to_bits(), h.y.to_bits());
            assert_eq!(g.z.to_bits(), h.z.to_bits());
        }
        let mut d = Dryden::new(100);
        assert_ne!(d.step(0.02, 70.0, &p), Dryden::new(99).step(0.02, 70.0, &p));
    }
}
