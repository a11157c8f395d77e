//! Turbofan engines for mission simulation (physics.md §9).
//!
//! Per engine:
//! - **Thrust lapse** with Mach and altitude: either Mattingly's high-bypass
//!   lapse (physics.md §9.1 "Alternative"; smooth over the whole envelope, the
//!   default) or the Bartel & Young (2008) fit as implemented by OpenAP
//!   (take-off branch for M ≤ 0.3 blended into the climb/cruise branch, ROC = 0).
//! - **Spool**: N1 (fraction of maximum) follows its command with a first-order
//!   lag whose time constant depends on N1 (≈ 4 s near idle, 1.5 s at 60 %,
//!   0.8 s above 85 %, physics.md §9.3) and acceleration/deceleration rate limits.
//!   Thrust fraction = idle + (1 − idle)·((N1 − N1_idle)/(N1_max − N1_idle))^n.
//! - **Reverser**: deployment 0…1 moves at its deploy/stow rates; net thrust
//!   `T·(1 − (1 + k_rev)·r)`, so full reverse at maximum N1 gives −k_rev·T
//!   (k_rev ≈ 0.3, physics.md §9.3).
//! - **Fuel flow**: scaled Mattingly TSFC with an idle floor, or the ICAO-point
//!   cubic fit with OpenAP's linear altitude correction (physics.md §9.2).

use environment::Vec3;

/// Thrust lapse model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lapse {
    /// Mattingly high-bypass turbofan: T/T0 = δ0(1 − 0.49√M) for θ0 ≤ TR, else
    /// δ0[1 − 0.49√M − 3(θ0 − TR)/(1.5 + M)] (physics.md §9.1).
    Mattingly {
        /// Throttle ratio TR (≈ 1.0–1.05).
        throttle_ratio: f64,
    },
    /// Bartel & Young / OpenAP (physics.md §9.1), level flight (ROC = 0).
    BartelYoung {
        /// Cruise reference Mach M_cr.
        cruise_mach: f64,
        /// Cruise reference thrust T_cr (N).
        cruise_thrust: f64,
        /// Static pressure at the cruise reference altitude P_cr (Pa).
        p_cruise: f64,
        /// Static pressure at 10 000 ft (Pa).
        p_10k: f64,
        /// CAS of M_cr at the cruise altitude, V_ref (m/s).
        v_ref_cas: f64,
    },
}

/// Fuel-flow model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FuelModel {
    /// ff = max(TSFC·T, ff_idle·δ·√θ) with TSFC = scale·(0.4 + 0.45 M)·√θ lb/(lbf·h)
    /// (Mattingly, physics.md §9.2 option 3).
    Tsfc {
        /// Scale on Mattingly's TSFC.
        scale: f64,
        /// Sea-level idle fuel flow (kg/s), the floor (corrected with δ√θ).
        idle_flow: f64,
    },
    /// ICAO LTO points fitted with a least-squares cubic in x = T/T0, plus
    /// `alt_coeff·h·T[kN]` (physics.md §9.2 option 1).
    Icao {
        /// Cubic coefficients c0…c3 (kg/s).
        coeffs: [f64; 4],
        /// Altitude correction (kg/(s·kN·m)).
        alt_coeff: f64,
    },
}

impl FuelModel {
    /// Least-squares cubic through the ICAO LTO points at 7, 30, 85 and 100 % thrust
    /// (with four points the cubic interpolates them).
    pub fn icao_from_points(
        ff_idle: f64,
        ff_app: f64,
        ff_climb: f64,
        ff_to: f64,
        alt_coeff: f64,
    ) -> Self {
        let xs: [f64; 4] = [0.07, 0.30, 0.85, 1.00];
        let ys = [ff_idle, ff_app, ff_climb, ff_to];
        // Solve the 4×4 Vandermonde system by Gaussian elimination.
        let mut a = [[0.0f64; 5]; 4];
        for (row, (x, y)) in a.iter_mut().zip(xs.iter().zip(ys)) {
            for (j, v) in row.iter_mut().take(4).enumerate() {
                *v = x.powi(j as i32);
            }
            row[4] = y;
        }
        for c in 0..4 {
            let p = (c..4)
                .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
                .unwrap_or(c);
            a.swap(c, p);
            let pivot = a[c];
            for (r, row) in a.iter_mut().enumerate() {
                if r != c {
                    let f = row[c] / pivot[c];
                    for (v, p) in row.iter_mut().zip(pivot).skip(c) {
                        *v -= f * p;
                    }
                }
            }
        }
        let coeffs = [
            a[0][4] / a[0][0],
            a[1][4] / a[1][1],
            a[2][4] / a[2][2],
            a[3][4] / a[3][3],
        ];
        FuelModel::Icao { coeffs, alt_coeff }
    }
}

/// Conversion 1 lb/(lbf·h) = 0.45359237 kg / (4.4482216152605 N · 3600 s) (exact definitions).
pub const LB_PER_LBF_H: f64 = 0.453_592_37 / (4.448_221_615_260_5 * 3600.0);

/// Fixed data of one engine.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineData {
    /// Name for messages.
    pub name: String,
    /// Thrust application point in the structural frame R (m).
    pub position: Vec3,
    /// Unit thrust direction in body axes.
    pub direction: Vec3,
    /// Maximum (take-off) static sea-level thrust T0 (N).
    pub max_thrust: f64,
    /// Bypass ratio λ.
    pub bypass_ratio: f64,
    /// Thrust lapse model.
    pub lapse: Lapse,
    /// Idle thrust as a fraction of the available maximum thrust.
    pub idle_fraction: f64,
    /// N1 at idle (fraction of maximum).
    pub n1_idle: f64,
    /// Exponent n of the N1 → thrust map.
    pub thrust_exponent: f64,
    /// N1 breakpoints of the spool time constant (fraction).
    pub tau_n1: Vec<f64>,
    /// Spool time constants at `tau_n1` (s).
    pub tau: Vec<f64>,
    /// Acceleration rate limit (N1 fraction per s).
    pub accel_rate: f64,
    /// Deceleration rate limit (N1 fraction per s).
    pub decel_rate: f64,
    /// Reverse-thrust effectiveness k_rev.
    pub reverse_k: f64,
    /// Reverser deploy time 0 → 1 (s).
    pub reverse_deploy_time: f64,
    /// Reverser stow time 1 → 0 (s).
    pub reverse_stow_time: f64,
    /// Fuel model.
    pub fuel: FuelModel,
}

/// Run-time state of one engine.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EngineState {
    /// N1 (fraction of maximum).
    pub n1: f64,
    /// Reverser deployment (0 stowed … 1 deployed).
    pub reverser: f64,
}
snapshot::impl_snapshot!(EngineState { n1, reverser });

/// Ambient conditions the engine needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineAmbient {
    /// Static pressure (Pa).
    pub pressure: f64,
    /// Static temperature (K).
    pub temperature: f64,
    /// Mach number.
    pub mach: f64,
    /// Calibrated airspeed (m/s), for the Bartel & Young climb branch.
    pub cas: f64,
    /// Geometric altitude (m), for the ICAO altitude correction.
    pub altitude: f64,
}

/// Outputs of one engine.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EngineOutput {
    /// Net thrust along the thrust direction (N; negative in reverse).
    pub thrust: f64,
    /// Forward (gross-level) thrust before the reverser (N).
    pub forward_thrust: f64,
    /// Maximum available thrust at these conditions (N).
    pub max_available: f64,
    /// Fuel flow (kg/s).
    pub fuel_flow: f64,
    /// N1 (fraction).
    pub n1: f64,
}

/// Sea-level standard pressure and temperature (US76: 101 325 Pa, 288.15 K).
const P0: f64 = 101_325.0;
const T0_SL: f64 = 288.15;

impl EngineData {
    /// Maximum available thrust (N) at the ambient conditions.
    pub fn max_available(&self, amb: &EngineAmbient) -> f64 {
        let m = amb.mach.max(0.0);
        let ratio = match self.lapse {
            Lapse::Mattingly { throttle_ratio } => {
                let f = 1.0 + 0.2 * m * m;
                let theta0 = amb.temperature / T0_SL * f;
                // f^3.5 = f³·√f (f ≥ 1), without `powf`.
                let delta0 = amb.pressure / P0 * (f * f * f * f.sqrt());
                let mut r = 1.0 - 0.49 * m.sqrt();
                if theta0 > throttle_ratio {
                    r -= 3.0 * (theta0 - throttle_ratio) / (1.5 + m);
                }
                delta0 * r
            }
            Lapse::BartelYoung { .. } => self.bartel_young_ratio(amb),
        };
        self.max_thrust * ratio.max(0.0)
    }

    fn bartel_young_ratio(&self, amb: &EngineAmbient) -> f64 {
        let Lapse::BartelYoung {
            cruise_mach,
            cruise_thrust,
            p_cruise,
            p_10k,
            v_ref_cas,
        } = self.lapse
        else {
            return 1.0;
        };
        let lam = self.bypass_ratio;
        let pi = amb.pressure / P0;
        let m = amb.mach.max(0.0);
        let takeoff = |m: f64| {
            let g0 = 0.0606 * lam + 0.6337;
            let a = -0.4327 * pi * pi + 1.3855 * pi + 0.0472;
            let z = 0.9106 * pi.powi(3) - 1.7736 * pi * pi + 1.8697 * pi;
            let x = 0.1377 * pi.powi(3) - 0.4374 * pi * pi + 1.3003 * pi;
            a - 0.377 * (1.0 + lam) / ((1.0 + 0.82 * lam) * g0).sqrt() * z * m
                + (0.23 + 0.19 * lam.sqrt()) * x * m * m
        };
        let roc = 0.0;
        let tcr = cruise_thrust / self.max_thrust;
        let vr = (amb.cas / v_ref_cas).max(1e-3);
        let mid = |p: f64| {
            let a = vr.powf(-0.1);
            let n = 2.667e-5 * roc + 0.8633;
            a * (p / p_cruise).powf(-0.355 * vr + n)
        };
        let p = amb.pressure;
        // US76 p(30 000 ft) = 30 148.6 Pa (aircraft-data.md §8 check value).
        let climb = if p < 30_148.6 {
            let d = -0.4204 * (m / cruise_mach) + 1.0824;
            let b = (m / cruise_mach).max(1e-3).powf(-0.11);
            d * (p / p_cruise).ln() + b
        } else if p < p_10k {
            mid(p)
        } else {
            let mm = -0.12043 * vr - 8.8889e-9 * roc * roc + 2.4444e-5 * roc + 0.47379;
            mm * (p / p_cruise) + (mid(p_10k) - mm * p_10k / p_cruise)
        } * tcr;
        // Blend take-off → climb between M 0.25 and 0.35 (E: avoids a thrust jump).
        let w = ((m - 0.25) / 0.1).clamp(0.0, 1.0);
        (1.0 - w) * takeoff(m) + w * climb
    }

    /// Spool time constant (s) at N1 (linear in the table, clamped).
    fn tau_at(&self, n1: f64) -> f64 {
        let (xs, ys) = (&self.tau_n1, &self.tau);
        if xs.is_empty() {
            return 1.0;
        }
        if n1 <= xs[0] {
            return ys[0];
        }
        for i in 1..xs.len() {
            if n1 <= xs[i] {
                let f = (n1 - xs[i - 1]) / (xs[i] - xs[i - 1]);
                return ys[i - 1] + f * (ys[i] - ys[i - 1]);
            }
        }
        ys[ys.len() - 1]
    }

    /// N1 commanded by a throttle position 0 (idle) … 1 (take-off).
    pub fn n1_command(&self, throttle: f64) -> f64 {
        self.n1_idle + throttle.clamp(0.0, 1.0) * (1.0 - self.n1_idle)
    }

    /// Thrust fraction of the available maximum at N1.
    pub fn thrust_fraction(&self, n1: f64) -> f64 {
        let x = ((n1 - self.n1_idle) / (1.0 - self.n1_idle)).clamp(0.0, 1.0);
        self.idle_fraction + (1.0 - self.idle_fraction) * x.powf(self.thrust_exponent)
    }

    /// Throttle (0…1) whose steady N1 gives thrust fraction `f` (inverse of the map).
    pub fn throttle_for_fraction(&self, f: f64) -> f64 {
        let x = ((f - self.idle_fraction) / (1.0 - self.idle_fraction)).clamp(0.0, 1.0);
        x.powf(1.0 / self.thrust_exponent)
    }

    /// Advance the spool and reverser by `dt` towards the commands.
    pub fn advance(&self, s: &mut EngineState, throttle: f64, reverse_cmd: f64, dt: f64) {
        let cmd = self.n1_command(throttle);
        let tau = self.tau_at(s.n1).max(1e-3);
        // Exact step of the first-order lag, then the rate limits.
        let target = cmd + (s.n1 - cmd) * (-dt / tau).exp();
        let dn = (target - s.n1).clamp(-self.decel_rate * dt, self.accel_rate * dt);
        s.n1 = (s.n1 + dn).clamp(0.0, 1.0);
        let rc = reverse_cmd.clamp(0.0, 1.0);
        let dr = rc - s.reverser;
        let up = dt / self.reverse_deploy_time.max(1e-6);
        let down = dt / self.reverse_stow_time.max(1e-6);
        s.reverser = (s.reverser + dr.clamp(-down, up)).clamp(0.0, 1.0);
    }

    /// Thrust and fuel flow at the state and ambient conditions.
    pub fn output(&self, s: &EngineState, amb: &EngineAmbient) -> EngineOutput {
        self.output_at_max(s, amb, self.max_available(amb))
    }

    /// [`EngineData::output`] given `tmax` = [`EngineData::max_available`]`(amb)`.
    #[inline]
    pub(crate) fn output_at_max(
        &self,
        s: &EngineState,
        amb: &EngineAmbient,
        tmax: f64,
    ) -> EngineOutput {
        let fwd = tmax * self.thrust_fraction(s.n1);
        let net = fwd * self.reverse_factor(s);
        EngineOutput {
            thrust: net,
            forward_thrust: fwd,
            max_available: tmax,
            fuel_flow: self.fuel_flow(fwd, amb),
            n1: s.n1,
        }
    }

    /// Net over forward thrust for the reverser deployment of `s`.
    #[inline]
    pub fn reverse_factor(&self, s: &EngineState) -> f64 {
        1.0 - (1.0 + self.reverse_k) * s.reverser
    }

    /// [`EngineData::max_available`] at `amb`, taken from `prev` (an engine and its maximum
    /// at the same `amb`) when that engine has the same thrust model: the engines of a
    /// twin share one lapse evaluation (up to four `powf` and a `ln` for Bartel & Young).
    #[inline]
    pub(crate) fn max_available_after(
        &self,
        prev: Option<(&EngineData, f64)>,
        amb: &EngineAmbient,
    ) -> f64 {
        match prev {
            Some((p, tmax)) if p.same_thrust_model(self) => tmax,
            _ => self.max_available(amb),
        }
    }

    /// Whether [`EngineData::max_available`] is the same function of the ambient for both.
    fn same_thrust_model(&self, other: &EngineData) -> bool {
        self.lapse == other.lapse
            && self.max_thrust.to_bits() == other.max_thrust.to_bits()
            && self.bypass_ratio.to_bits() == other.bypass_ratio.to_bits()
    }

    /// Net thrust (N), what [`EngineData::output`] returns as `thrust`, given the
    /// state's thrust fraction `fraction` = [`EngineData::thrust_fraction`]`(s.n1)`
    /// (constant while N1 is held, e.g. over an RK4 step).
    #[inline]
    pub fn net_thrust(&self, s: &EngineState, fraction: f64, amb: &EngineAmbient) -> f64 {
        self.net_thrust_at_max(s, fraction, self.max_available(amb))
    }

    /// [`EngineData::net_thrust`] given `tmax` = [`EngineData::max_available`]`(amb)`.
    #[inline]
    pub(crate) fn net_thrust_at_max(&self, s: &EngineState, fraction: f64, tmax: f64) -> f64 {
        tmax * fraction * self.reverse_factor(s)
    }

    /// Fuel flow (kg/s) at forward thrust `t` (N).
    pub fn fuel_flow(&self, t: f64, amb: &EngineAmbient) -> f64 {
        let theta = amb.temperature / T0_SL;
        let delta = amb.pressure / P0;
        match self.fuel {
            FuelModel::Tsfc { scale, idle_flow } => {
                let tsfc = scale * (0.4 + 0.45 * amb.mach.max(0.0)) * theta.sqrt() * LB_PER_LBF_H;
                (tsfc * t).max(idle_flow * delta * theta.sqrt())
            }
            FuelModel::Icao { coeffs, alt_coeff } => {
                let x = (t / self.max_thrust).max(0.0);
                let ff = coeffs[0] + x * (coeffs[1] + x * (coeffs[2] + x * coeffs[3]));
                (ff + alt_coeff * amb.altitude.max(0.0) * t / 1000.0).max(0.0)
            }
        }
    }

    /// Steady state at a throttle (for initialisation).
    pub fn steady(&self, throttle: f64) -> EngineState {
        EngineState {
            n1: self.n1_command(throttle),
            reverser: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn cfm56() -> EngineData {
        EngineData {
            name: "e".into(),
            position: Vec3::ZERO,
            direction: Vec3::X,
            max_thrust: 117_900.0,
            bypass_ratio: 5.9,
            lapse: Lapse::Mattingly {
                throttle_ratio: 1.0,
            },
            idle_fraction: 0.07,
            n1_idle: 0.2,
            thrust_exponent: 1.7,
            tau_n1: vec![0.2, 0.6, 0.85],
            tau: vec![4.0, 1.5, 0.8],
            accel_rate: 0.12,
            decel_rate: 0.15,
            reverse_k: 0.3,
            reverse_deploy_time: 1.8,
            reverse_stow_time: 2.5,
            fuel: FuelModel::icao_from_points(0.107, 0.326, 0.961, 1.166, 5.2e-7),
        }
    }

    /// A twin's second engine reuses the first one's maximum thrust only when the thrust
    /// model is the same; otherwise it evaluates its own.
    #[test]
    fn max_available_is_shared_only_between_equal_thrust_models() {
        let amb = EngineAmbient {
            pressure: 22_632.0,
            temperature: 216.65,
            mach: 0.78,
            cas: 130.0,
            altitude: 11_000.0,
        };
        let a = cfm56();
        let mut b = cfm56();
        b.name = "right".into();
        b.position = Vec3::new(0.0, 5.7, 0.0);
        let ta = a.max_available(&amb);
        assert_eq!(b.max_available_after(Some((&a, ta)), &amb), ta);
        // A sentinel shows the shared value is taken, not recomputed.
        assert_eq!(b.max_available_after(Some((&a, -1.0)), &amb), -1.0);
        for change in [
            |e: &mut EngineData| e.max_thrust *= 1.1,
            |e: &mut EngineData| e.bypass_ratio += 1.0,
            |e: &mut EngineData| {
                e.lapse = Lapse::Mattingly {
                    throttle_ratio: 1.07,
                }
            },
        ] {
            let mut c = cfm56();
            change(&mut c);
            assert_eq!(
                c.max_available_after(Some((&a, -1.0)), &amb),
                c.max_available(&amb)
            );
        }
        assert_eq!(a.max_available_after(None, &amb), ta);
    }

    #[test]
    fn mattingly_cruise_check_value() {
        // physics.md §9.1: M 0.78 at 11 km gives 0.189·T0 (US76 p = 22 632 Pa, T = 216.65 K).
        let e = cfm56();
        let amb = EngineAmbient {
            pressure: 22_632.06,
            temperature: 216.65,
            mach: 0.78,
            cas: 0.0,
            altitude: 11_000.0,
        };
        let r = e.max_available(&amb) / e.max_thrust;
        assert!((r - 0.189).abs() < 0.002, "{r}");
    }

    #[test]
    fn icao_fit_passes_through_points_and_spool_is_rate_limited() {
        let e = cfm56();
        let amb = EngineAmbient {
            pressure: P0,
            temperature: T0_SL,
            mach: 0.0,
            cas: 0.0,
            altitude: 0.0,
        };
        assert!((e.fuel_flow(0.3 * e.max_thrust, &amb) - 0.326).abs() < 1e-9);
        assert!((e.fuel_flow(e.max_thrust, &amb) - 1.166).abs() < 1e-9);
        let mut s = e.steady(0.0);
        let mut t = 0.0;
        while e.output(&s, &amb).thrust < 0.95 * e.max_thrust {
            e.advance(&mut s, 1.0, 0.0, 0.01);
            t += 0.01;
        }
        // CS-E: ≈ 5 s from idle to 95 % (physics.md §9.3); the rate limit sets the floor.
        assert!(t > 4.0 && t < 8.0, "spool-up {t} s");
        for _ in 0..500 {
            e.advance(&mut s, 1.0, 1.0, 0.01);
        }
        let o = e.output(&s, &amb);
        assert!((o.thrust / o.forward_thrust + 0.3).abs() < 1e-9);
    }
}
