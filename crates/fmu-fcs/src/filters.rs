//! Discrete-time signal blocks used by the control laws.
//!
//! Every block is advanced by an explicit time step `dt` (s); the FCS runs them at
//! [`crate::FCS_RATE_HZ`] but nothing here depends on a particular rate. Continuous
//! prototypes are discretised with the bilinear (Tustin) rule where a pole is
//! involved and with forward Euler for pure integrators, so that a block is exact
//! in steady state at any step. Blocks hold only plain `f64`/`bool` state and
//! implement [`snapshot::Snapshot`].
#![forbid(unsafe_code)]

use snapshot::impl_snapshot;

/// Clamp `x` to `[lo, hi]` without panicking when `lo > hi` (returns the midpoint then).
#[inline]
pub fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if lo > hi {
        0.5 * (lo + hi)
    } else {
        x.max(lo).min(hi)
    }
}

pub use environment::linalg::wrap_pi;

/// Linear interpolation of `y` over the breakpoints `xs` (clamped at both ends).
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    debug_assert_eq!(xs.len(), ys.len());
    if xs.is_empty() {
        return 0.0;
    }
    if x <= xs[0] {
        return ys[0];
    }
    for i in 1..xs.len() {
        if x <= xs[i] {
            let f = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
            return ys[i - 1] + f * (ys[i] - ys[i - 1]);
        }
    }
    ys[ys.len() - 1]
}

/// First-order low-pass `y/u = 1/(τ s + 1)`, Tustin-discretised.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FirstOrder {
    /// Time constant τ (s); `τ <= 0` makes the filter a pass-through.
    pub tau: f64,
    /// Output y.
    pub y: f64,
    /// Previous input (Tustin memory).
    pub u_prev: f64,
}
impl_snapshot!(FirstOrder { y, u_prev });

impl FirstOrder {
    /// A filter with time constant `tau` (s), output at zero.
    pub fn new(tau: f64) -> Self {
        Self {
            tau,
            y: 0.0,
            u_prev: 0.0,
        }
    }
    /// Set output and input memory to `v` (steady state at input `v`).
    pub fn reset(&mut self, v: f64) {
        self.y = v;
        self.u_prev = v;
    }
    /// Advance by `dt` (s) with input `u`; returns the new output.
    pub fn step(&mut self, u: f64, dt: f64) -> f64 {
        if self.tau <= 0.0 || dt <= 0.0 {
            self.y = u;
        } else {
            let a = dt / (2.0 * self.tau);
            self.y = ((1.0 - a) * self.y + a * (u + self.u_prev)) / (1.0 + a);
        }
        self.u_prev = u;
        self.y
    }
}

/// Washout (high-pass) `y/u = τ s/(τ s + 1)`; passes transients, removes steady values.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Washout {
    /// The low-pass whose output is subtracted from the input.
    pub lp: FirstOrder,
    /// Output y.
    pub y: f64,
}
impl_snapshot!(Washout { lp, y });

impl Washout {
    /// A washout with time constant `tau` (s).
    pub fn new(tau: f64) -> Self {
        Self {
            lp: FirstOrder::new(tau),
            y: 0.0,
        }
    }
    /// Steady state at input `v` (output 0).
    pub fn reset(&mut self, v: f64) {
        self.lp.reset(v);
        self.y = 0.0;
    }
    /// Advance by `dt` (s) with input `u`; returns the new output.
    pub fn step(&mut self, u: f64, dt: f64) -> f64 {
        self.y = u - self.lp.step(u, dt);
        self.y
    }
}

/// Rate limiter: the output follows the input with `|dy/dt|` at most `rate` (unit/s).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RateLimiter {
    /// Largest rising rate (unit/s, > 0).
    pub rise: f64,
    /// Largest falling rate magnitude (unit/s, > 0).
    pub fall: f64,
    /// Output y.
    pub y: f64,
}
impl_snapshot!(RateLimiter { y });

impl RateLimiter {
    /// A symmetric rate limiter.
    pub fn new(rate: f64) -> Self {
        Self {
            rise: rate,
            fall: rate,
            y: 0.0,
        }
    }
    /// Set the output.
    pub fn reset(&mut self, v: f64) {
        self.y = v;
    }
    /// Advance by `dt` (s) towards `u`; returns the new output.
    pub fn step(&mut self, u: f64, dt: f64) -> f64 {
        let d = clamp(u - self.y, -self.fall * dt, self.rise * dt);
        self.y += d;
        self.y
    }
}

/// Proportional–integral controller with output limits and anti-windup.
///
/// `y = kp·e + ki·∫e dt + ff`, clamped to `[min, max]`. Anti-windup: conditional
/// integration (the integrator stops while the output is saturated and ki·e pushes
/// further into the limit, for gains of either sign) and the integrator itself is kept inside the output
/// range, so the output leaves saturation as soon as the error changes sign.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Pi {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain (1/s).
    pub ki: f64,
    /// Lower output limit.
    pub min: f64,
    /// Upper output limit.
    pub max: f64,
    /// The integrator integrates the error clamped to `±band` (limits wind-up in
    /// large transients without leaving a steady error; `f64::INFINITY` disables).
    pub band: f64,
    /// Integrator state (in output units).
    pub integ: f64,
    /// Last (limited) output.
    pub y: f64,
}
impl_snapshot!(Pi { integ, y });

impl Pi {
    /// A PI controller with gains and limits.
    pub fn new(kp: f64, ki: f64, min: f64, max: f64) -> Self {
        Self {
            kp,
            ki,
            min,
            max,
            band: f64::INFINITY,
            integ: 0.0,
            y: 0.0,
        }
    }
    /// Initialise so that the output equals `y0` with zero error (bumpless engage).
    pub fn reset(&mut self, y0: f64) {
        self.integ = clamp(y0, self.min, self.max);
        self.y = self.integ;
    }
    /// Advance with error `e`, feed-forward `ff` and step `dt` (s); returns the limited output.
    pub fn step(&mut self, e: f64, ff: f64, dt: f64) -> f64 {
        let unsat = self.kp * e + self.integ + ff;
        let y = clamp(unsat, self.min, self.max);
        // Conditional integration: do not integrate further into a limit. The integrator
        // moves with ki·e, so the direction is that of ki·e (a negative gain reverses it).
        let push = self.ki * e;
        let pushing_up = unsat >= self.max && push > 0.0;
        let pushing_down = unsat <= self.min && push < 0.0;
        if !(pushing_up || pushing_down) {
            self.integ += self.ki * clamp(e, -self.band, self.band) * dt;
        }
        self.integ = clamp(self.integ, self.min, self.max);
        self.y = y;
        y
    }
}

/// Debounced boolean: the output takes the input's value once it has held for `time` s.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Debounce {
    /// Confirmation time (s).
    pub time: f64,
    /// Debounced output.
    pub out: bool,
    /// Time the input has differed from the output (s).
    pub timer: f64,
}
impl_snapshot!(Debounce { out, timer });

impl Debounce {
    /// A debouncer with confirmation time `time` (s).
    pub fn new(time: f64) -> Self {
        Self {
            time,
            out: false,
            timer: 0.0,
        }
    }
    /// Force the output.
    pub fn reset(&mut self, v: bool) {
        self.out = v;
        self.timer = 0.0;
    }
    /// Advance by `dt` with raw input `u`; returns the debounced value.
    pub fn step(&mut self, u: bool, dt: f64) -> bool {
        if u == self.out {
            self.timer = 0.0;
        } else {
            self.timer += dt;
            if self.timer >= self.time {
                self.out = u;
                self.timer = 0.0;
            }
        }
        self.out
    }
}

/// Comparator with hysteresis: turns on above `on`, off below `off` (`off < on`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Hysteresis {
    /// Switch-on threshold.
    pub on: f64,
    /// Switch-off threshold.
    pub off: f64,
    /// Current state.
    pub state: bool,
}
impl_snapshot!(Hysteresis { state });

impl Hysteresis {
    /// A comparator with thresholds `on` > `off`.
    pub fn new(on: f64, off: f64) -> Self {
        Self {
            on,
            off,
            state: false,
        }
    }
    /// Update with `x`; returns the state.
    pub fn update(&mut self, x: f64) -> bool {
        if self.state {
            if x < self.off {
                self.state = false;
            }
        } else if x > self.on {
            self.state = true;
        }
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_order_step_response_matches_exponential() {
        let mut f = FirstOrder::new(2.0);
        let dt = 0.02;
        let mut t = 0.0;
        while t < 2.0 - 1e-9 {
            f.step(1.0, dt);
            t += dt;
        }
        // Tustin with a step input: within 0.5 % of 1 − e^{-1}.
        assert!((f.y - (1.0 - (-1.0f64).exp())).abs() < 5e-3, "{}", f.y);
    }

    #[test]
    fn washout_removes_steady_value() {
        let mut w = Washout::new(1.0);
        for _ in 0..1000 {
            w.step(3.0, 0.02);
        }
        assert!(w.y.abs() < 1e-6);
    }

    #[test]
    fn rate_limiter_never_exceeds_rate() {
        let mut r = RateLimiter::new(0.5);
        let mut prev = 0.0;
        for i in 0..200 {
            let u = if i < 100 { 10.0 } else { -10.0 };
            let y = r.step(u, 0.02);
            assert!((y - prev).abs() <= 0.5 * 0.02 + 1e-12);
            prev = y;
        }
    }

    #[test]
    fn pi_anti_windup_leaves_saturation_quickly() {
        let mut pi = Pi::new(1.0, 1.0, -1.0, 1.0);
        // Long saturation with a large error.
        for _ in 0..5000 {
            pi.step(10.0, 0.0, 0.02);
        }
        assert!(pi.integ < 1.5, "integrator wound up: {}", pi.integ);
        // Error reverses: the output must leave the upper limit within a few steps.
        let mut n = 0;
        while pi.step(-0.5, 0.0, 0.02) >= 1.0 {
            n += 1;
            assert!(n < 50);
        }
    }

    #[test]
    fn pi_with_negative_gains_mirrors_the_positive_one() {
        // (kp, ki, e) and (−kp, −ki, −e) give the same output, saturated or not: the
        // anti-windup must follow the sign of ki·e, not of e. Range 5..18 as the SRS
        // pitch law; the error first drives the output into the upper limit for 10 s,
        // then reverses.
        let mut pos = Pi::new(0.6, 0.06, 5.0, 18.0);
        let mut neg = Pi::new(-0.6, -0.06, 5.0, 18.0);
        pos.reset(10.0);
        neg.reset(10.0);
        for i in 0..2000 {
            let e = if i < 500 { 20.0 } else { -3.0 };
            let a = pos.step(e, 0.0, 0.02);
            let b = neg.step(-e, 0.0, 0.02);
            assert_eq!(a.to_bits(), b.to_bits(), "step {i}: {a} vs {b}");
            assert_eq!(pos.integ.to_bits(), neg.integ.to_bits(), "step {i}");
        }
        // While saturated the integrator stays where it was (it did not wind to 18).
        let mut p = Pi::new(-0.6, -0.06, 5.0, 18.0);
        p.reset(10.0);
        for _ in 0..500 {
            p.step(-20.0, 0.0, 0.02);
        }
        assert!(
            p.y == 18.0 && p.integ == 10.0,
            "y {} integ {}",
            p.y,
            p.integ
        );
    }

    #[test]
    fn hysteresis_and_debounce() {
        let mut h = Hysteresis::new(10.0, 5.0);
        assert!(!h.update(9.0));
        assert!(h.update(11.0));
        assert!(h.update(6.0));
        assert!(!h.update(4.0));
        let mut d = Debounce::new(0.2);
        assert!(!d.step(true, 0.1));
        assert!(d.step(true, 0.1));
        assert!(d.step(false, 0.1));
    }

    #[test]
    fn wrap_and_interp() {
        assert!((wrap_pi(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(interp(&[0.0, 1.0], &[0.0, 10.0], 0.25), 2.5);
        assert_eq!(interp(&[0.0, 1.0], &[0.0, 10.0], 5.0), 10.0);
    }
}
