//! Filter approximations of a control-surface actuator: first- or second-order
//! dynamics with a rate limit and position limits.
//!
//! Units: the position `x` is the surface deflection in rad (sign conventions of
//! `docs/interfaces.md`), the rate in rad/s.
//!
//! * First order: ẋ = sat_R((c − x)/τ), c = clamp(command, min, max). The step is
//!   the exact solution for a command held over the step: a constant-rate
//!   segment while |c − x| > R·τ, then the exponential tail. It is therefore
//!   independent of the step size.
//! * Second order: ẍ = ω_n²(c − x) − 2ζω_n ẋ with |ẋ| ≤ R. The linear part is
//!   advanced with its exact transition matrix (computed once per step size and
//!   cached); the rate limit is applied after each step, which is accurate for
//!   the sub-steps of [`SurfaceActuator::advance`] (≤ [`SECOND_ORDER_MAX_SUBSTEP`]
//!   = 1 ms ≪ 1/ω_n). A step that provably reaches neither the rate limit nor
//!   a position limit is taken whole (see [`SurfaceActuator::advance`]).
#![forbid(unsafe_code)]

/// Largest sub-step of a second-order filter in [`SurfaceActuator::advance`], s.
pub const SECOND_ORDER_MAX_SUBSTEP: f64 = 1e-3;

/// Dynamics of a filter actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FilterOrder {
    /// First-order lag.
    First {
        /// Time constant τ, s (bandwidth 1/τ rad/s).
        time_constant: f64,
    },
    /// Second-order system.
    Second {
        /// Natural frequency ω_n, rad/s.
        natural_frequency: f64,
        /// Damping ratio ζ, –.
        damping: f64,
    },
}

/// Parameters of a filter actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterParams {
    /// First- or second-order dynamics.
    pub order: FilterOrder,
    /// Rate limit R, rad/s (use `f64::INFINITY` for none).
    pub rate_limit: f64,
    /// Lower position limit, rad.
    pub min: f64,
    /// Upper position limit, rad.
    pub max: f64,
}

/// A filter actuator: parameters plus its run-time state.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceActuator {
    /// Parameters (not part of the snapshot).
    pub params: FilterParams,
    /// Position, rad.
    x: f64,
    /// Rate, rad/s.
    v: f64,
    /// Step sizes the two cached transition matrices belong to (cache, not
    /// state): the sub-step and the whole communication step.
    cache_h: [f64; 2],
    /// Cached transition matrices of the second-order linear part (row-major).
    phi: [[f64; 4]; 2],
    /// Step size the cached first-order decay belongs to (cache, not state).
    decay_h: f64,
    /// Cached first-order decay e^(−h/τ) for `decay_h`.
    decay: f64,
}
snapshot::impl_snapshot!(SurfaceActuator { x, v });

impl SurfaceActuator {
    /// A new actuator at rest at the position `x0` (clamped to the limits).
    pub fn new(params: FilterParams, x0: f64) -> Self {
        Self {
            params,
            x: x0.clamp(params.min, params.max),
            v: 0.0,
            cache_h: [f64::NAN; 2],
            phi: [[1.0, 0.0, 0.0, 1.0]; 2],
            decay_h: f64::NAN,
            decay: 1.0,
        }
    }

    /// Put the actuator at rest at `x0` (trim).
    pub fn trim(&mut self, x0: f64) {
        self.x = x0.clamp(self.params.min, self.params.max);
        self.v = 0.0;
    }

    /// Position, rad.
    pub fn position(&self) -> f64 {
        self.x
    }

    /// Rate, rad/s.
    pub fn rate(&self) -> f64 {
        self.v
    }

    /// Advance by a whole communication step `dt` (s) with the command `cmd`
    /// (rad) held, with the coarsest sub-division that keeps the model's
    /// accuracy (the [`crate::ActuatorSystem`] calls this once per
    /// communication step, not at the EMA sub-step):
    ///
    /// * first order: one [`SurfaceActuator::step`] of `dt` — the piecewise
    ///   solution (constant-rate segment, exponential tail) is exact for a held
    ///   command over any interval, so sub-dividing would only add rounding
    ///   (and one `exp` per sub-step);
    /// * second order: sub-steps h = dt/⌈dt/h_f⌉ ≤ h_f = 1 ms. The linear part
    ///   is exact for any h (transition matrix cached per h, so `exp` and
    ///   `sin`/`cos` run only when h changes); h only sets how promptly the rate
    ///   limit is engaged and released (checked at the end of each sub-step).
    ///   Inside the limit the step is exact (v = ±R, x moves at R); an entry or
    ///   exit between sub-step ends is caught at most h late, an error of the
    ///   order ½·|ẍ|·h² per event (ω_n·h = 0.025 for the data file's
    ///   25 rad/s, ≈ 1e-6 rad for a rate-limited step), far inside the
    ///   verification tolerances (rate within 1 %, small step 1e-6 of travel:
    ///   linear, hence exact).
    ///
    ///   The sub-steps are skipped when no limit can engage over `dt`: the
    ///   energy E = ẋ² + ω_n²·(x − c)² of the held-command motion obeys
    ///   Ė = −4ζω_n·ẋ² ≤ 0, so |ẋ| ≤ √E and |x − c| ≤ √E/ω_n throughout the
    ///   step. If √E ≤ R and c ± √E/ω_n lies inside [min, max], the linear
    ///   solution is the whole answer and one exact step of `dt` gives it (the
    ///   sub-steps would differ only by rounding). This is the usual case in
    ///   cruise, where the aileron moves slowly.
    pub fn advance(&mut self, cmd: f64, dt: f64) {
        match self.params.order {
            FilterOrder::First { .. } => self.step(cmd, dt),
            FilterOrder::Second {
                natural_frequency, ..
            } => {
                if self.stays_linear(cmd, natural_frequency) {
                    self.step(cmd, dt);
                    return;
                }
                let n = ((dt / SECOND_ORDER_MAX_SUBSTEP) * (1.0 - 1e-12))
                    .ceil()
                    .max(1.0);
                let h = dt / n;
                for _ in 0..n as u64 {
                    self.step(cmd, h);
                }
            }
        }
    }

    /// True when a second-order motion towards the held `cmd` can reach neither
    /// the rate limit nor a position limit (energy bound of [`Self::advance`]).
    fn stays_linear(&self, cmd: f64, w: f64) -> bool {
        let p = &self.params;
        let c = cmd.clamp(p.min, p.max);
        let z = self.x - c;
        let e = (self.v * self.v + w * w * z * z).sqrt();
        let reach = e / w;
        e <= p.rate_limit && c - reach >= p.min && c + reach <= p.max
    }

    /// The cached transition matrix for `h`, computed on a miss into the slot
    /// not used last (one slot serves the sub-step, the other the whole step).
    fn transition(&mut self, w: f64, zeta: f64, h: f64) -> [f64; 4] {
        let bits = h.to_bits();
        if let Some(i) = self.cache_h.iter().position(|c| c.to_bits() == bits) {
            if i == 1 {
                self.cache_h.swap(0, 1);
                self.phi.swap(0, 1);
            }
        } else {
            self.cache_h[1] = self.cache_h[0];
            self.phi[1] = self.phi[0];
            self.cache_h[0] = h;
            self.phi[0] = second_order_transition(w, zeta, h);
        }
        self.phi[0]
    }

    /// Advance by `h` seconds with the command `cmd` (rad) held over the step. A
    /// non-positive or non-finite `h` does nothing (it would also match the caches'
    /// empty markers).
    pub fn step(&mut self, cmd: f64, h: f64) {
        if !(h > 0.0 && h.is_finite()) {
            return;
        }
        let p = self.params;
        let c = cmd.clamp(p.min, p.max);
        match p.order {
            FilterOrder::First { time_constant } => {
                if self.decay_h.to_bits() != h.to_bits() {
                    self.decay = (-h / time_constant).exp();
                    self.decay_h = h;
                }
                let decay = self.decay;
                let (x, v) = first_order_with(self.x, c, time_constant, p.rate_limit, h, || decay);
                self.x = x;
                self.v = v;
            }
            FilterOrder::Second {
                natural_frequency,
                damping,
            } => {
                let phi = self.transition(natural_frequency, damping, h);
                let z = self.x - c;
                let v0 = self.v;
                let mut z1 = phi[0] * z + phi[1] * v0;
                let mut v1 = phi[2] * z + phi[3] * v0;
                if v1.abs() > p.rate_limit {
                    // Rate-limited: move at the limit (trapezoidal position update).
                    v1 = v1.clamp(-p.rate_limit, p.rate_limit);
                    z1 = z + 0.5 * (v0.clamp(-p.rate_limit, p.rate_limit) + v1) * h;
                }
                self.x = c + z1;
                self.v = v1;
            }
        }
        if self.x <= p.min {
            self.x = p.min;
            self.v = self.v.max(0.0);
        } else if self.x >= p.max {
            self.x = p.max;
            self.v = self.v.min(0.0);
        }
    }
}

/// Exact solution of ẋ = sat_R((c − x)/τ) over `h` for constant `c`.
/// Returns the position and the rate at the end of the step.
pub fn first_order_exact(x: f64, c: f64, tau: f64, rate: f64, h: f64) -> (f64, f64) {
    first_order_with(x, c, tau, rate, h, || (-h / tau).exp())
}

/// [`first_order_exact`] with the whole step's decay e^(−h/τ) from `decay_h` (cached
/// by the caller), asked for only by a step without a rate-limited segment.
fn first_order_with(
    x: f64,
    c: f64,
    tau: f64,
    rate: f64,
    h: f64,
    decay_h: impl FnOnce() -> f64,
) -> (f64, f64) {
    let e = c - x;
    let band = rate * tau;
    if e.abs() > band {
        // Rate-limited until the error has shrunk to the band R·τ, then the tail.
        let s = e.signum();
        let t_sat = (e.abs() - band) / rate;
        if h <= t_sat {
            return (x + s * rate * h, s * rate);
        }
        let e1 = s * band * (-(h - t_sat) / tau).exp();
        return (c - e1, e1 / tau);
    }
    let e1 = e * decay_h();
    (c - e1, e1 / tau)
}

/// Transition matrix exp(A·h) of A = [[0, 1], [−ω², −2ζω]] (row-major),
/// from exp(Ah) = e^{sh}[(C − sS)I + S·A] with s = −ζω, q² = ω²(ζ² − 1),
/// C = cosh(qh) (cos for q² < 0), S = sinh(qh)/q (sin/q; h for q = 0).
pub fn second_order_transition(w: f64, zeta: f64, h: f64) -> [f64; 4] {
    let s = -zeta * w;
    let q2 = w * w * (zeta * zeta - 1.0);
    let (c, sn) = if q2 > 1e-12 * w * w {
        let q = q2.sqrt();
        ((q * h).cosh(), (q * h).sinh() / q)
    } else if q2 < -1e-12 * w * w {
        let q = (-q2).sqrt();
        ((q * h).cos(), (q * h).sin() / q)
    } else {
        (1.0, h)
    };
    let e = (s * h).exp();
    let d = c - s * sn;
    [
        e * d,
        e * sn,
        e * sn * (-w * w),
        e * (d + sn * (-2.0 * zeta * w)),
    ]
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn first(tau: f64, rate: f64) -> FilterParams {
        FilterParams {
            order: FilterOrder::First { time_constant: tau },
            rate_limit: rate,
            min: -0.5,
            max: 0.5,
        }
    }

    /// Second-order parameters: natural frequency `w` (rad/s), damping `zeta`, rate limit
    /// `rate` (rad/s) and travel [`min`, `max`] (rad).
    fn second(w: f64, zeta: f64, rate: f64, min: f64, max: f64) -> FilterParams {
        FilterParams {
            order: FilterOrder::Second {
                natural_frequency: w,
                damping: zeta,
            },
            rate_limit: rate,
            min,
            max,
        }
    }

    /// Gain and phase (rad) of the response to a unit-amplitude sine at `w`,
    /// by correlation over whole periods after a settling time.
    pub(crate) fn freq_response(
        mut sys: impl FnMut(f64, f64) -> f64,
        w: f64,
        amp: f64,
        h: f64,
    ) -> (f64, f64) {
        let period = 2.0 * PI / w;
        let settle = (10.0 * period).max(2.0);
        let n_per = 10.0;
        let mut t = 0.0;
        while t < settle {
            sys(amp * (w * t).sin(), h);
            t += h;
        }
        let (mut a, mut b) = (0.0, 0.0);
        let n = (n_per * period / h).round() as usize;
        for _ in 0..n {
            let y = sys(amp * (w * t).sin(), h);
            t += h;
            a += y * (w * t).sin();
            b += y * (w * t).cos();
        }
        let scale = 2.0 / n as f64;
        let (a, b) = (a * scale, b * scale);
        ((a * a + b * b).sqrt() / amp, b.atan2(a))
    }

    #[test]
    fn first_order_small_step_is_the_closed_form() {
        // τ = 0.05 s, step 0.01 rad, rate limit 1 rad/s (not reached: 0.01/0.05 = 0.2 rad/s).
        let mut a = SurfaceActuator::new(first(0.05, 1.0), 0.0);
        let h = 0.001;
        for k in 1..=300 {
            a.step(0.01, h);
            let t = k as f64 * h;
            let expect = 0.01 * (1.0 - (-t / 0.05).exp());
            assert!((a.position() - expect).abs() < 1e-12, "t={t}");
        }
    }

    #[test]
    fn first_order_large_step_moves_at_the_rate_limit_then_exponentially() {
        // Step 0.4 rad, τ = 0.05 s, R = 1 rad/s: constant rate until |e| = Rτ = 0.05 rad,
        // i.e. for t_s = 0.35 s, then e = 0.05·exp(−(t − t_s)/τ).
        let mut a = SurfaceActuator::new(first(0.05, 1.0), 0.0);
        let h = 0.003; // deliberately not a divisor of t_s
        let mut t = 0.0;
        let mut max_rate: f64 = 0.0;
        while t < 0.6 {
            let x0 = a.position();
            a.step(0.4, h);
            t += h;
            max_rate = max_rate.max((a.position() - x0) / h);
            let expect = if t <= 0.35 {
                t
            } else {
                0.4 - 0.05 * (-(t - 0.35) / 0.05).exp()
            };
            assert!((a.position() - expect).abs() < 1e-12, "t={t}");
        }
        assert!((max_rate - 1.0).abs() < 1e-9, "rate {max_rate}");
    }

    #[test]
    fn first_order_bandwidth_is_one_over_tau() {
        let tau = 0.05;
        let mut a = SurfaceActuator::new(first(tau, 10.0), 0.0);
        let (g, ph) = freq_response(
            |u, h| {
                a.step(u, h);
                a.position()
            },
            1.0 / tau,
            0.01,
            1e-4,
        );
        // Exact: |G| = 1/√2, phase −45°; tolerance covers the sampled-input hold (h/τ = 0.2 %).
        assert!(
            (g - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.005,
            "gain {g}"
        );
        assert!(
            (ph.to_degrees() + 45.0).abs() < 0.5,
            "phase {}",
            ph.to_degrees()
        );
    }

    #[test]
    fn second_order_step_and_resonance_match_the_closed_form() {
        let (w, z) = (30.0, 0.6);
        let p = second(w, z, 100.0, -1.0, 1.0);
        let mut a = SurfaceActuator::new(p, 0.0);
        let h = 1e-3;
        let wd = w * (1.0 - z * z).sqrt();
        for k in 1..=1000 {
            a.step(0.02, h);
            let t = k as f64 * h;
            let expect = 0.02
                * (1.0
                    - (-z * w * t).exp()
                        * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin()));
            assert!((a.position() - expect).abs() < 1e-12, "t={t}");
        }
        let mut a = SurfaceActuator::new(p, 0.0);
        let (g, ph) = freq_response(
            |u, h| {
                a.step(u, h);
                a.position()
            },
            w,
            0.01,
            1e-4,
        );
        // |G(jω_n)| = 1/(2ζ), phase −90°.
        assert!((g - 1.0 / (2.0 * z)).abs() < 0.01 / (2.0 * z), "gain {g}");
        assert!(
            (ph.to_degrees() + 90.0).abs() < 1.0,
            "phase {}",
            ph.to_degrees()
        );
    }

    #[test]
    fn second_order_respects_rate_and_position_limits() {
        let p = second(40.0, 0.4, 0.5, -0.2, 0.3);
        let mut a = SurfaceActuator::new(p, 0.0);
        let mut max_rate: f64 = 0.0;
        for k in 0..8000 {
            let cmd = if k < 2000 { 1.0 } else { -1.0 };
            a.step(cmd, 5e-4);
            max_rate = max_rate.max(a.rate().abs());
            assert!(a.position() >= -0.2 && a.position() <= 0.3);
        }
        assert!(max_rate <= 0.5 + 1e-12);
        assert!(
            (max_rate - 0.5).abs() < 1e-9,
            "the limit is reached: {max_rate}"
        );
        assert!((a.position() + 0.2).abs() < 1e-9);
    }

    /// `advance` takes a whole step only where the energy bound holds, and there the
    /// 1 µs sub-stepped path reaches no limit and ends at the same state; elsewhere it
    /// sub-steps as before (a rate-limited case is bit-identical to 1 ms steps).
    #[test]
    fn second_order_whole_step_only_where_no_limit_can_engage() {
        let (w, zeta) = (25.0, 0.8);
        let p = second(w, zeta, 1.0, -0.436, 0.262);
        let dt = 0.05;
        let mut whole = 0;
        for &x0 in &[-0.43, -0.1, 0.0, 0.05, 0.25] {
            for &v0 in &[-1.0, -0.3, 0.0, 0.2, 0.9] {
                for &cmd in &[-0.5, -0.05, 0.0, 0.01, 0.2, 0.3] {
                    let mut a = SurfaceActuator::new(p, x0);
                    a.v = v0;
                    let linear = a.stays_linear(cmd, w);
                    let mut fine = a.clone();
                    let mut max_rate: f64 = 0.0;
                    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                    for _ in 0..50_000 {
                        fine.step(cmd, 1e-6);
                        max_rate = max_rate.max(fine.rate().abs());
                        lo = lo.min(fine.position());
                        hi = hi.max(fine.position());
                    }
                    let mut sub = a.clone();
                    for _ in 0..50 {
                        sub.step(cmd, 1e-3);
                    }
                    a.advance(cmd, dt);
                    if linear {
                        whole += 1;
                        assert!(max_rate < p.rate_limit, "{x0} {v0} {cmd}: rate {max_rate}");
                        assert!(lo > p.min && hi < p.max, "{x0} {v0} {cmd}: {lo}..{hi}");
                        assert!((a.position() - fine.position()).abs() < 1e-12);
                        assert!((a.rate() - fine.rate()).abs() < 1e-10);
                    } else {
                        assert_eq!(a.position().to_bits(), sub.position().to_bits());
                        assert_eq!(a.rate().to_bits(), sub.rate().to_bits());
                    }
                }
            }
        }
        assert!(whole >= 10, "the shortcut is exercised: {whole} cases");
    }

    /// The cached first-order decay gives the same numbers as the closed form,
    /// whatever sequence of step sizes it sees.
    #[test]
    fn first_order_cached_decay_is_the_closed_form() {
        let p = first(0.06, 0.7);
        let mut a = SurfaceActuator::new(p, 0.0);
        let mut x = 0.0;
        for (k, h) in [0.01, 0.05, 0.01, 0.01, 0.05, 0.003]
            .iter()
            .cycle()
            .take(60)
            .enumerate()
        {
            let cmd = if k % 20 < 10 { 0.02 } else { -0.3 };
            a.step(cmd, *h);
            let (x1, v) = first_order_exact(x, cmd, 0.06, 0.7, *h);
            x = x1;
            assert_eq!(a.position().to_bits(), x.to_bits(), "step {k}");
            assert_eq!(a.rate().to_bits(), v.to_bits(), "step {k}");
        }
    }
}
