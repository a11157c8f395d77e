//! Force-fight deviations and failures of the second EMA of a dual-EMA
//! surface, selected by an integer as in the paper (§3.2, §5.1).
//!
//! All modifiers act on lane 2 only and start at `start_time` (after the
//! initialisation/trim, so the cases are comparable). With x_c the nut command
//! of lane 1 (m) and t_f = `start_time`:
//!
//! | index | case | lane-2 nut command / state from t_f |
//! |---|---|---|
//! | 0 | none | x_c |
//! | 1 | gain difference | (1 + ε)·x_c, ε = `gain` (default +0.25) |
//! | 2 | time delay | x_c(t − Δt), Δt = `delay` (default 0.2 s) |
//! | 3 | position offset | x_c + Δx, Δx = `offset` (m; equivalently a lane-2 sensor bias of −Δx) |
//! | 4 | stuck | nut jammed where it is (x frozen, ω_m = 0) |
//! | 5 | runaway up | x(t_f) − ṙ·(t − t_f), limited at the up stop |
//! | 6 | runaway down | x(t_f) + ṙ·(t − t_f), limited at the down stop |
//!
//! ṙ = `runaway_rate` (default 0.25 m/s); the nut itself cannot move faster
//! than the EMA's speed limit. The delay line samples x_c at 1 kHz into a
//! ring buffer sized at construction and interpolates linearly.
#![forbid(unsafe_code)]

use std::fmt;

/// Sample period of the delay line, s.
pub const DELAY_SAMPLE: f64 = 1e-3;

/// Which deviation or failure lane 2 has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ForceFightCase {
    /// Healthy (0).
    #[default]
    None,
    /// Gain difference (1).
    GainDifference,
    /// Time delay (2).
    TimeDelay,
    /// Position offset (3).
    PositionOffset,
    /// Stuck / jammed nut (4).
    Stuck,
    /// Runaway upwards, trailing edge up (5).
    RunawayUp,
    /// Runaway downwards, trailing edge down (6).
    RunawayDown,
}
snapshot::impl_snapshot_enum!(ForceFightCase {
    ForceFightCase::None,
    ForceFightCase::GainDifference,
    ForceFightCase::TimeDelay,
    ForceFightCase::PositionOffset,
    ForceFightCase::Stuck,
    ForceFightCase::RunawayUp,
    ForceFightCase::RunawayDown,
});

/// An integer that names no force-fight case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownCase(pub i64);

impl fmt::Display for UnknownCase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "force-fight case {} is not one of 0..=6", self.0)
    }
}

impl std::error::Error for UnknownCase {}

impl ForceFightCase {
    /// The case for the integer `i` (0..=6, see the module table).
    pub fn from_index(i: i64) -> Result<Self, UnknownCase> {
        Ok(match i {
            0 => Self::None,
            1 => Self::GainDifference,
            2 => Self::TimeDelay,
            3 => Self::PositionOffset,
            4 => Self::Stuck,
            5 => Self::RunawayUp,
            6 => Self::RunawayDown,
            _ => return Err(UnknownCase(i)),
        })
    }

    /// The integer of this case.
    pub fn index(self) -> i64 {
        self as i64
    }
}

/// Force-fight parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceFightParams {
    /// Selected case.
    pub case: ForceFightCase,
    /// Time the deviation or failure starts, s.
    pub start_time: f64,
    /// Relative gain difference ε, –.
    pub gain: f64,
    /// Time delay Δt, s.
    pub delay: f64,
    /// Nut position offset Δx, m.
    pub offset: f64,
    /// Runaway rate ṙ, m/s.
    pub runaway_rate: f64,
}

impl Default for ForceFightParams {
    fn default() -> Self {
        Self {
            case: ForceFightCase::None,
            start_time: 0.0,
            gain: 0.25,
            delay: 0.2,
            offset: 0.005,
            runaway_rate: 0.25,
        }
    }
}

/// What lane 2 does during one sub-step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lane2Command {
    /// Nut command of lane 2, m.
    pub x_cmd: f64,
    /// Jam the nut (stuck failure).
    pub jam: bool,
}

/// Run-time state of the lane-2 modifier (delay line, runaway origin).
#[derive(Debug, Clone, PartialEq)]
pub struct Lane2Modifier {
    /// Whether the deviation has started.
    active: bool,
    /// Nut position at the start of a runaway, m.
    runaway_x0: f64,
    /// Delay line samples (length fixed at construction).
    buf: Vec<f64>,
    /// Number of samples written so far (the last is at (count − 1)·T_s).
    count: u64,
}
snapshot::impl_snapshot!(Lane2Modifier {
    active,
    runaway_x0,
    buf,
    count
});

/// Largest delay-line sample index (2⁵², exact in f64): beyond it time no longer advances the
/// line (at 1 ms samples that is 142,000 years).
const MAX_INDEX: f64 = 4_503_599_627_370_496.0;

impl Lane2Modifier {
    /// A modifier whose delay line holds `max_delay` seconds.
    pub fn new(max_delay: f64) -> Self {
        let n = (max_delay.max(0.0) / DELAY_SAMPLE).ceil() as usize + 3;
        Self {
            active: false,
            runaway_x0: 0.0,
            buf: vec![0.0; n],
            count: 0,
        }
    }

    /// Reset for a run starting at `t0` with the command `x0` (fills the delay line).
    pub fn trim(&mut self, t0: f64, x0: f64) {
        self.active = false;
        self.runaway_x0 = 0.0;
        self.buf.iter_mut().for_each(|v| *v = x0);
        self.count = (t0 / DELAY_SAMPLE).floor().clamp(0.0, MAX_INDEX) as u64 + 1;
    }

    /// Whether the deviation has started.
    pub fn is_active(&self) -> bool {
        self.active
    }

    #[inline]
    fn record(&mut self, t: f64, x: f64) {
        let n = self.buf.len() as u64;
        // A jump far beyond the line (a huge step, or a start time of millennia): skip to the
        // last n samples, which the loop below then writes; bounded work, no overflow.
        let ahead = (t + 1e-12) / DELAY_SAMPLE - self.count as f64;
        if ahead > (n + 2) as f64 {
            let k = ((t + 1e-12) / DELAY_SAMPLE - n as f64)
                .floor()
                .min(MAX_INDEX);
            if k > self.count as f64 {
                self.count = k as u64;
            }
        }
        while (self.count as f64) * DELAY_SAMPLE <= t + 1e-12 && self.count < MAX_INDEX as u64 {
            self.buf[(self.count % n) as usize] = x;
            self.count += 1;
        }
    }

    fn delayed(&self, t: f64) -> f64 {
        let n = self.buf.len() as u64;
        let last = self.count - 1;
        let first = self.count.saturating_sub(n);
        let kf = (t / DELAY_SAMPLE).max(first as f64).min(last as f64);
        // kf ≥ 0: truncation is the floor.
        let k0 = kf as u64;
        let a = kf - k0 as f64;
        let i0 = (k0 % n) as usize;
        let v0 = self.buf[i0];
        if k0 >= last {
            return v0;
        }
        let i1 = if i0 + 1 == self.buf.len() { 0 } else { i0 + 1 };
        v0 + a * (self.buf[i1] - v0)
    }

    /// Lane-2 command at time `t` (s) for the lane-1 nut command `x_c` (m),
    /// the lane-2 nut position `x2` (m) and the nut positions that put the
    /// surface on its up and down stops `x_up`, `x_down` (m).
    #[inline]
    pub fn command(
        &mut self,
        p: &ForceFightParams,
        t: f64,
        x_c: f64,
        x2: f64,
        x_up: f64,
        x_down: f64,
    ) -> Lane2Command {
        self.record(t, x_c);
        if !self.active && t >= p.start_time && p.case != ForceFightCase::None {
            self.active = true;
            self.runaway_x0 = x2;
        }
        if !self.active {
            return Lane2Command {
                x_cmd: x_c,
                jam: false,
            };
        }
        let dt = t - p.start_time;
        let x_cmd = match p.case {
            ForceFightCase::None | ForceFightCase::Stuck => x_c,
            ForceFightCase::GainDifference => (1.0 + p.gain) * x_c,
            ForceFightCase::TimeDelay => self.delayed(t - p.delay),
            ForceFightCase::PositionOffset => x_c + p.offset,
            ForceFightCase::RunawayUp => (self.runaway_x0 - p.runaway_rate * dt).max(x_up),
            ForceFightCase::RunawayDown => (self.runaway_x0 + p.runaway_rate * dt).min(x_down),
        };
        Lane2Command {
            x_cmd,
            jam: p.case == ForceFightCase::Stuck,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (fuzz target `fmi_actuators`, 2026-12-16): a start time of 1e300 overflowed
    /// the sample counter, and a huge step would have looped over every 1 ms sample.
    #[test]
    fn huge_times_and_steps_stay_bounded() {
        let p = ForceFightParams {
            case: ForceFightCase::TimeDelay,
            start_time: 0.0,
            ..Default::default()
        };
        for t0 in [1e300, 1e15, 0.0] {
            let mut m = Lane2Modifier::new(0.2);
            m.trim(t0, 0.01);
            for t in [t0, t0 + 1e6, t0 * 2.0 + 1e9, f64::MAX] {
                let c = m.command(&p, t, 0.02, 0.0, -0.1, 0.1);
                assert!(c.x_cmd.is_finite(), "t0 {t0}, t {t}: {}", c.x_cmd);
            }
        }
        // Normal use is unchanged: the delayed command after 0.2 s of a step at 1 s.
        let mut m = Lane2Modifier::new(0.2);
        m.trim(0.0, 0.0);
        let mut t = 0.0;
        let mut out = 0.0;
        while t < 1.3 {
            t += 0.001;
            out = m
                .command(&p, t, if t >= 1.0 { 1.0 } else { 0.0 }, 0.0, -1.0, 1.0)
                .x_cmd;
        }
        assert!((out - 1.0).abs() < 1e-12, "{out}");
    }

    #[test]
    fn integer_selects_the_case() {
        for i in 0..=6 {
            assert_eq!(ForceFightCase::from_index(i).unwrap().index(), i);
        }
        assert_eq!(ForceFightCase::from_index(7), Err(UnknownCase(7)));
        assert_eq!(ForceFightCase::from_index(-1), Err(UnknownCase(-1)));
    }

    #[test]
    fn delay_line_reproduces_a_delayed_ramp() {
        let p = ForceFightParams {
            case: ForceFightCase::TimeDelay,
            start_time: 0.5,
            ..Default::default()
        };
        let mut m = Lane2Modifier::new(p.delay);
        m.trim(0.0, 0.0);
        let h = 2.5e-5;
        let mut t = 0.0;
        while t < 2.0 {
            let c = m.command(&p, t, 0.01 * t, 0.0, -1.0, 1.0);
            if t > 0.5 {
                // A ramp sampled at 1 kHz and interpolated linearly is exact up to the hold.
                assert!(
                    (c.x_cmd - 0.01 * (t - 0.2)).abs() < 0.01 * DELAY_SAMPLE + 1e-12,
                    "t={t}"
                );
            } else {
                assert_eq!(c.x_cmd, 0.01 * t);
            }
            t += h;
        }
    }

    #[test]
    fn runaway_ramps_to_the_stop() {
        let p = ForceFightParams {
            case: ForceFightCase::RunawayUp,
            start_time: 1.0,
            ..Default::default()
        };
        let mut m = Lane2Modifier::new(p.delay);
        m.trim(0.0, 0.0);
        assert_eq!(m.command(&p, 0.5, 0.0, 0.001, -0.02, 0.015).x_cmd, 0.0);
        assert_eq!(m.command(&p, 1.0, 0.0, 0.001, -0.02, 0.015).x_cmd, 0.001);
        let c = m.command(&p, 1.02, 0.0, 0.0, -0.02, 0.015).x_cmd;
        assert!((c - (0.001 - 0.25 * 0.02)).abs() < 1e-12);
        assert_eq!(m.command(&p, 2.0, 0.0, 0.0, -0.02, 0.015).x_cmd, -0.02);
    }
}
