//! N-dimensional lookup tables with multilinear interpolation.
//!
//! A [`Table`] holds up to [`MAX_DIMS`] strictly increasing axes (checked when the
//! table is built) and a row-major value array (the *last* axis varies fastest).
//! Look-ups interpolate linearly between breakpoints and clamp at the edges:
//! an input outside an axis is held at the end breakpoint, and the table raises a
//! sticky `clamped` flag the caller can read with [`Table::clamped`] and clear with
//! [`Table::take_clamped`], so a run can report "table X was clamped" once instead
//! of every step.
//!
//! The flags say *which* table clamped; [`clamp_count`] says in O(1) *whether* any did: a
//! per-thread count of clamped look-ups, which a caller reads before and after a call (an
//! airframe step, say) instead of visiting every table's flag after each one.
//!
//! Each axis keeps the bracket index of the previous look-up. Simulation inputs
//! change slowly from step to step, so the search starts from that bracket and
//! walks at most a few cells; only a jump falls back to a binary search. Nothing
//! is allocated in a look-up.

use std::cell::Cell;
use std::fmt;

thread_local! {
    /// Clamped look-ups of any table on this thread (wrapping).
    static CLAMPS: Cell<u64> = const { Cell::new(0) };
}

/// Number of look-ups on this thread so far that clamped an input at a table's edge (of any
/// table; wrapping). Two readings that differ bracket a call in which some table clamped;
/// which one, its [`Table::clamped`] flag tells. A count per thread, so readings around a
/// call made on one thread see that call's clamps and no other thread's.
pub fn clamp_count() -> u64 {
    CLAMPS.with(Cell::get)
}

/// Largest number of axes a table may have (2^6 = 64 corner values per look-up).
pub const MAX_DIMS: usize = 6;

/// Why a table could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum TableError {
    /// More than [`MAX_DIMS`] axes.
    TooManyAxes(usize),
    /// An axis with fewer than one breakpoint.
    EmptyAxis(usize),
    /// Breakpoints not strictly increasing (axis index, breakpoint index).
    NotIncreasing(usize, usize),
    /// A breakpoint or value that is NaN or infinite.
    NotFinite,
    /// The value count does not equal the product of the axis lengths.
    WrongSize {
        /// Product of the axis lengths.
        expected: usize,
        /// Number of values supplied.
        got: usize,
    },
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TableError::TooManyAxes(n) => write!(f, "{n} axes, at most {MAX_DIMS} allowed"),
            TableError::EmptyAxis(i) => write!(f, "axis {i} has no breakpoints"),
            TableError::NotIncreasing(a, i) => write!(
                f,
                "axis {a}: breakpoint {i} is not strictly greater than breakpoint {}",
                i - 1
            ),
            TableError::NotFinite => write!(f, "breakpoints and values must be finite"),
            TableError::WrongSize { expected, got } => write!(
                f,
                "expected {expected} values (product of the axis lengths), got {got}"
            ),
        }
    }
}

impl std::error::Error for TableError {}

/// An N-dimensional table (0 ≤ N ≤ [`MAX_DIMS`]); N = 0 is a constant.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    axes: Vec<Vec<f64>>,
    values: Vec<f64>,
    strides: [usize; MAX_DIMS],
    bracket: [usize; MAX_DIMS],
    clamped: bool,
    /// [`Table::take_first_clamp`] has returned true.
    clamp_taken: bool,
}

impl Table {
    /// Build a table from its axes and row-major values (last axis fastest).
    pub fn new(axes: Vec<Vec<f64>>, values: Vec<f64>) -> Result<Self, TableError> {
        if axes.len() > MAX_DIMS {
            return Err(TableError::TooManyAxes(axes.len()));
        }
        let mut expected = 1usize;
        for (a, axis) in axes.iter().enumerate() {
            if axis.is_empty() {
                return Err(TableError::EmptyAxis(a));
            }
            if axis.iter().any(|x| !x.is_finite()) {
                return Err(TableError::NotFinite);
            }
            for i in 1..axis.len() {
                if axis[i] <= axis[i - 1] {
                    return Err(TableError::NotIncreasing(a, i));
                }
            }
            expected *= axis.len();
        }
        if values.len() != expected {
            return Err(TableError::WrongSize {
                expected,
                got: values.len(),
            });
        }
        if values.iter().any(|x| !x.is_finite()) {
            return Err(TableError::NotFinite);
        }
        let mut strides = [0usize; MAX_DIMS];
        let mut s = 1usize;
        for a in (0..axes.len()).rev() {
            strides[a] = s;
            s *= axes[a].len();
        }
        Ok(Self {
            axes,
            values,
            strides,
            bracket: [0; MAX_DIMS],
            clamped: false,
            clamp_taken: false,
        })
    }

    /// A constant (zero-dimensional) table.
    pub fn constant(value: f64) -> Self {
        Self {
            axes: Vec::new(),
            values: vec![value],
            strides: [0; MAX_DIMS],
            bracket: [0; MAX_DIMS],
            clamped: false,
            clamp_taken: false,
        }
    }

    /// The value at the first breakpoint of every axis: a constant table's value.
    pub fn value_at_origin(&self) -> f64 {
        self.values[0]
    }

    /// Number of axes.
    pub fn dims(&self) -> usize {
        self.axes.len()
    }

    /// Breakpoints of axis `i`.
    pub fn axis(&self, i: usize) -> &[f64] {
        &self.axes[i]
    }

    /// True if any look-up since the last [`Table::take_clamped`] was outside the axes.
    pub fn clamped(&self) -> bool {
        self.clamped
    }

    /// Read and clear the clamping flag.
    pub fn take_clamped(&mut self) -> bool {
        std::mem::take(&mut self.clamped)
    }

    /// Read and clear the clamping flag like [`Table::take_clamped`], but true only the first
    /// time a clamp is taken in the table's life (to report each table once).
    pub fn take_first_clamp(&mut self) -> bool {
        let first = self.take_clamped() && !self.clamp_taken;
        self.clamp_taken |= first;
        first
    }

    /// Find the lower bracket index on axis `a` and the interpolation fraction.
    #[inline]
    fn locate(&mut self, a: usize, x: f64) -> (usize, f64) {
        let axis = self.axes[a].as_slice();
        // Hit path: `x` is still inside the cached bracket (the usual case from one
        // step to the next). Exactly what the search below returns for such an `x`;
        // NaN and the edges fail the test and take the full path.
        let i = self.bracket[a];
        if let (Some(&lo), Some(&hi)) = (axis.get(i), axis.get(i + 1))
            && lo <= x
            && x < hi
        {
            return (i, (x - lo) / (hi - lo));
        }
        self.locate_search(a, x)
    }

    /// Raise the sticky flag and count the clamp ([`clamp_count`]); off the hot path.
    fn mark_clamped(&mut self) {
        self.clamped = true;
        CLAMPS.with(|c| c.set(c.get().wrapping_add(1)));
    }

    /// [`Table::locate`] when the cached bracket misses.
    #[inline(never)]
    fn locate_search(&mut self, a: usize, x: f64) -> (usize, f64) {
        let axis = &self.axes[a];
        let n = axis.len();
        if n == 1 {
            if x != axis[0] {
                self.mark_clamped();
            }
            return (0, 0.0);
        }
        if x.is_nan() || x <= axis[0] {
            if x < axis[0] || x.is_nan() {
                self.mark_clamped();
            }
            self.bracket[a] = 0;
            return (0, 0.0);
        }
        if x >= axis[n - 1] {
            if x > axis[n - 1] {
                self.mark_clamped();
            }
            self.bracket[a] = n - 2;
            return (n - 2, 1.0);
        }
        let mut i = self.bracket[a].min(n - 2);
        // Walk a few cells from the cached bracket, else bisect.
        let mut steps = 0;
        while !(axis[i] <= x && x < axis[i + 1]) {
            if steps == 3 {
                let (mut lo, mut hi) = (0usize, n - 1);
                while hi - lo > 1 {
                    let mid = (lo + hi) / 2;
                    if axis[mid] <= x {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                i = lo;
                break;
            }
            if x < axis[i] {
                i -= 1;
            } else {
                i += 1;
            }
            steps += 1;
        }
        self.bracket[a] = i;
        (i, (x - axis[i]) / (axis[i + 1] - axis[i]))
    }

    /// Interpolate at `x` (one value per axis; extra entries are ignored).
    ///
    /// # Panics
    /// If `x` has fewer entries than the table has axes.
    #[inline(always)]
    pub fn eval(&mut self, x: &[f64]) -> f64 {
        if self.axes.is_empty() {
            return self.values[0];
        }
        self.eval_axes(x)
    }

    /// [`Table::eval`] for one or more axes.
    #[inline(never)]
    fn eval_axes(&mut self, x: &[f64]) -> f64 {
        let d = self.axes.len();
        assert!(
            x.len() >= d,
            "table with {d} axes evaluated at {} inputs",
            x.len()
        );
        match d {
            1 => self.eval_1d(x[0]),
            2 => self.eval_2d(x[0], x[1]),
            _ => self.eval_nd(x),
        }
    }

    /// Offset of the upper neighbour on axis `a` (0 on a single-breakpoint axis).
    #[inline]
    fn step(&self, a: usize) -> usize {
        if self.axes[a].len() > 1 {
            self.strides[a]
        } else {
            0
        }
    }

    /// [`Table::eval`] of a table with exactly one axis: the same corner weights, order and
    /// sums as the general form, without its dispatch.
    ///
    /// # Panics
    /// If the table has no axis (more axes than one are the caller's error: the first is
    /// used).
    #[inline]
    pub(crate) fn eval_1d(&mut self, x0: f64) -> f64 {
        let (i, f) = self.locate(0, x0);
        let s0 = self.step(0);
        let v = &self.values[i..];
        // Straight-line: a zero weight adds ±0 to the sum, which leaves it unchanged (the
        // values are finite), so this equals the general form that skips such corners.
        let sum = 0.0 + (1.0 - f) * v[0];
        sum + f * v[s0]
    }

    /// [`Table::eval`] of a table with exactly two axes, as [`Table::eval_1d`] for one.
    ///
    /// # Panics
    /// If the table has fewer than two axes.
    #[inline]
    pub(crate) fn eval_2d(&mut self, x0: f64, x1: f64) -> f64 {
        let (i0, f0) = self.locate(0, x0);
        let (i1, f1) = self.locate(1, x1);
        let base = i0 * self.strides[0] + i1 * self.strides[1];
        let (s0, s1) = (self.step(0), self.step(1));
        let v = &self.values[base..];
        let (g0, g1) = (1.0 - f0, 1.0 - f1);
        // Straight-line, as in `eval_1d`.
        let mut sum = 0.0 + g0 * g1 * v[0];
        sum += f0 * g1 * v[s0];
        sum += g0 * f1 * v[s1];
        sum + f0 * f1 * v[s0 + s1]
    }

    /// General multilinear interpolation over `d` ≥ 1 axes.
    fn eval_nd(&mut self, x: &[f64]) -> f64 {
        let d = self.axes.len();
        let mut base = 0usize;
        let mut frac = [0.0f64; MAX_DIMS];
        let mut step = [0usize; MAX_DIMS];
        for a in 0..d {
            let (i, f) = self.locate(a, x[a]);
            base += i * self.strides[a];
            frac[a] = f;
            step[a] = if self.axes[a].len() > 1 {
                self.strides[a]
            } else {
                0
            };
        }
        let mut sum = 0.0;
        for corner in 0..(1usize << d) {
            let mut w = 1.0;
            let mut idx = base;
            for a in 0..d {
                if corner & (1 << a) != 0 {
                    w *= frac[a];
                    idx += step[a];
                } else {
                    w *= 1.0 - frac[a];
                }
            }
            if w != 0.0 {
                sum += w * self.values[idx];
            }
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_d_interpolates_and_clamps() {
        let mut t = Table::new(vec![vec![0.0, 1.0, 3.0]], vec![0.0, 10.0, 30.0]).unwrap();
        assert_eq!(t.eval(&[0.5]), 5.0);
        assert_eq!(t.eval(&[2.0]), 20.0);
        assert!(!t.clamped());
        assert_eq!(t.eval(&[5.0]), 30.0);
        assert!(t.take_clamped());
        assert!(!t.clamped());
        assert_eq!(t.eval(&[-1.0]), 0.0);
        assert!(t.clamped());
        // The first clamp taken is the first; later ones clear the flag but are not.
        assert!(t.take_first_clamp());
        assert!(!t.clamped() && !t.take_first_clamp());
        t.eval(&[9.0]);
        assert!(!t.take_first_clamp() && !t.clamped());
    }

    /// The per-thread count moves exactly with the clamped look-ups: not for look-ups inside
    /// the axes or on their end breakpoints, once per clamped look-up (also a NaN, also a
    /// one-point axis), whatever the flags; and not for another thread's clamps.
    #[test]
    fn the_clamp_count_counts_clamped_look_ups_on_this_thread() {
        let mut t = Table::new(vec![vec![0.0, 1.0, 3.0]], vec![0.0, 10.0, 30.0]).unwrap();
        let mut single = Table::new(vec![vec![2.0]], vec![7.0]).unwrap();
        let c0 = clamp_count();
        for x in [0.0, 0.5, 2.9, 3.0, 1.0] {
            t.eval(&[x]);
        }
        single.eval(&[2.0]);
        assert_eq!(clamp_count(), c0);
        t.eval(&[3.5]);
        t.eval(&[-0.1]);
        t.eval(&[f64::NAN]);
        single.eval(&[2.5]);
        assert_eq!(clamp_count(), c0 + 4);
        assert!(t.take_clamped() && single.take_clamped());
        std::thread::spawn(|| {
            let mut u = Table::new(vec![vec![0.0, 1.0]], vec![0.0, 1.0]).unwrap();
            u.eval(&[9.0]);
            assert!(clamp_count() >= 1);
        })
        .join()
        .unwrap();
        assert_eq!(clamp_count(), c0 + 4);
    }

    #[test]
    fn two_d_is_bilinear_and_cache_agrees_with_search() {
        let xs: Vec<f64> = (0..20).map(|i| i as f64 * 0.5).collect();
        let ys = vec![-1.0, 0.0, 2.0];
        let f = |x: f64, y: f64| 2.0 * x - 3.0 * y + 0.5 * x * y;
        let mut v = Vec::new();
        for &x in &xs {
            for &y in &ys {
                v.push(f(x, y));
            }
        }
        let mut t = Table::new(vec![xs, ys], v).unwrap();
        // Bilinear reproduces a bilinear function exactly, in any visiting order.
        for k in [0.1, 7.3, 0.2, 9.4, 3.3, 3.31, 3.32, 8.0] {
            let y = 1.7 - k * 0.2;
            assert!((t.eval(&[k, y]) - f(k, y)).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_axes_are_rejected() {
        assert_eq!(
            Table::new(vec![vec![0.0, 0.0]], vec![1.0, 2.0]),
            Err(TableError::NotIncreasing(0, 1))
        );
        assert!(matches!(
            Table::new(vec![vec![0.0, 1.0]], vec![1.0]),
            Err(TableError::WrongSize { .. })
        ));
        assert_eq!(Table::constant(4.0).eval(&[]), 4.0);
    }
}
