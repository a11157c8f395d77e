//! Nose-wheel steering actuator: commanded angle with angle and rate limits.
//!
//! Sign: positive angle turns the aircraft to the right (docs/interfaces.md). The actuator follows the
//! command at the rate limit (a first-order servo with a high bandwidth would change nothing at the
//! communication step; the rate limit dominates).

#![forbid(unsafe_code)]

use snapshot::impl_snapshot;

/// Steering parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringParams {
    /// Maximum wheel angle (rad).
    pub max_angle: f64,
    /// Maximum slew rate (rad/s).
    pub max_rate: f64,
}

/// Steering state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Steering {
    /// Current wheel angle (rad).
    pub angle: f64,
}

impl_snapshot!(Steering { angle });

impl Steering {
    /// Move towards `cmd` (rad) over `h` and return the new angle.
    pub fn step(&mut self, p: &SteeringParams, cmd: f64, h: f64) -> f64 {
        let target = if cmd.is_finite() {
            cmd.clamp(-p.max_angle, p.max_angle)
        } else {
            self.angle
        };
        let dmax = p.max_rate * h;
        self.angle += (target - self.angle).clamp(-dmax, dmax);
        self.angle
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_and_angle_limited() {
        let p = SteeringParams {
            max_angle: 1.0,
            max_rate: 0.5,
        };
        let mut s = Steering::default();
        for _ in 0..100 {
            s.step(&p, 2.0, 0.01);
        }
        assert!((s.angle - 0.5).abs() < 1e-12);
        for _ in 0..200 {
            s.step(&p, 2.0, 0.01);
        }
        assert_eq!(s.angle, 1.0);
    }
}
