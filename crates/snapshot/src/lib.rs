//! Bit-exact binary snapshots of simulation state.
//!
//! FMI 2.0 lets an importer save, restore and serialize the state of an FMU
//! (`fmi2GetFMUstate`, `fmi2SerializeFMUstate`, ...). Physics models implement
//! [`Snapshot`] for the fields that evolve during a run (integrator states,
//! filter memories, mode flags) and leave out what is loaded once (tables,
//! parameters read from files). Floating-point values are stored as their raw
//! IEEE-754 bits, so a restored state continues a run bit for bit.
//!
//! The crate knows nothing of FMI; it is plain Rust with no dependencies.
//!
//! ```
//! use snapshot::{Snapshot, Reader};
//!
//! #[derive(Default, PartialEq, Debug)]
//! struct Spring { x: f64, v: f64, contact: bool }
//! snapshot::impl_snapshot!(Spring { x, v, contact });
//!
//! let s = Spring { x: 0.1, v: -2.0, contact: true };
//! let mut bytes = Vec::new();
//! s.save(&mut bytes);
//! let mut back = Spring::default();
//! back.load(&mut Reader::new(&bytes)).unwrap();
//! assert_eq!(s, back);
//! ```

use std::fmt;

/// A value whose run-time state can be written to and read back from bytes.
pub trait Snapshot {
    /// Append the state to `out` (little-endian, fixed layout).
    fn save(&self, out: &mut Vec<u8>);
    /// Overwrite the state from `input`, consuming exactly what [`Snapshot::save`] wrote.
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError>;
}

/// Why a snapshot could not be read back.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SnapshotError {
    /// The byte stream ended before the state was complete.
    Truncated {
        /// Bytes needed by the next field.
        needed: usize,
        /// Bytes left in the stream.
        left: usize,
    },
    /// A stored value is not valid for its field (e.g. an unknown enum tag or a length change).
    Invalid(&'static str),
}

impl fmt::Display for SnapshotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SnapshotError::Truncated { needed, left } => {
                write!(f, "snapshot truncated: {needed} bytes needed, {left} left")
            }
            SnapshotError::Invalid(what) => write!(f, "invalid snapshot: {what}"),
        }
    }
}

impl std::error::Error for SnapshotError {}

/// Cursor over a serialized snapshot.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    /// Start reading at the beginning of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes }
    }

    /// Take the next `n` bytes.
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], SnapshotError> {
        if self.bytes.len() < n {
            return Err(SnapshotError::Truncated {
                needed: n,
                left: self.bytes.len(),
            });
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }

    /// Bytes not yet consumed.
    pub fn remaining(&self) -> usize {
        self.bytes.len()
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], SnapshotError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
}

macro_rules! snapshot_number {
    ($($t:ty),*) => {$(
        impl Snapshot for $t {
            fn save(&self, out: &mut Vec<u8>) {
                out.extend_from_slice(&self.to_le_bytes());
            }
            fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
                *self = <$t>::from_le_bytes(input.array()?);
                Ok(())
            }
        }
    )*};
}
snapshot_number!(f64, f32, i8, i16, i32, i64, u8, u16, u32, u64);

impl Snapshot for usize {
    fn save(&self, out: &mut Vec<u8>) {
        (*self as u64).save(out);
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        let mut v = 0u64;
        v.load(input)?;
        *self = usize::try_from(v).map_err(|_| SnapshotError::Invalid("usize out of range"))?;
        Ok(())
    }
}

impl Snapshot for bool {
    fn save(&self, out: &mut Vec<u8>) {
        out.push(u8::from(*self));
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        *self = match input.take(1)?[0] {
            0 => false,
            1 => true,
            _ => return Err(SnapshotError::Invalid("bool tag")),
        };
        Ok(())
    }
}

impl<T: Snapshot, const N: usize> Snapshot for [T; N] {
    fn save(&self, out: &mut Vec<u8>) {
        for x in self {
            x.save(out);
        }
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        for x in self.iter_mut() {
            x.load(input)?;
        }
        Ok(())
    }
}

/// Vectors keep their length: a snapshot may only be loaded into a vector of
/// the same length (state vectors are sized at instantiation, never in a step).
impl<T: Snapshot> Snapshot for Vec<T> {
    fn save(&self, out: &mut Vec<u8>) {
        self.len().save(out);
        for x in self {
            x.save(out);
        }
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        let mut n = 0usize;
        n.load(input)?;
        if n != self.len() {
            return Err(SnapshotError::Invalid("vector length differs"));
        }
        for x in self.iter_mut() {
            x.load(input)?;
        }
        Ok(())
    }
}

impl<T: Snapshot + Default> Snapshot for Option<T> {
    fn save(&self, out: &mut Vec<u8>) {
        match self {
            None => out.push(0),
            Some(x) => {
                out.push(1);
                x.save(out);
            }
        }
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        match input.take(1)?[0] {
            0 => *self = None,
            1 => {
                let mut x = T::default();
                x.load(input)?;
                *self = Some(x);
            }
            _ => return Err(SnapshotError::Invalid("option tag")),
        }
        Ok(())
    }
}

impl<A: Snapshot, B: Snapshot> Snapshot for (A, B) {
    fn save(&self, out: &mut Vec<u8>) {
        self.0.save(out);
        self.1.save(out);
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.0.load(input)?;
        self.1.load(input)
    }
}

/// Implement [`Snapshot`] for a struct by listing the fields that carry state.
///
/// Fields not listed keep their current value on load (use this for data
/// loaded from files and for parameters).
#[macro_export]
macro_rules! impl_snapshot {
    ($ty:ty { $($field:ident),* $(,)? }) => {
        impl $crate::Snapshot for $ty {
            fn save(&self, out: &mut ::std::vec::Vec<u8>) {
                $( $crate::Snapshot::save(&self.$field, out); )*
                let _ = out;
            }
            fn load(&mut self, input: &mut $crate::Reader<'_>) -> ::std::result::Result<(), $crate::SnapshotError> {
                $( $crate::Snapshot::load(&mut self.$field, input)?; )*
                let _ = input;
                Ok(())
            }
        }
    };
}

/// Implement [`Snapshot`] for a field-less enum that is `Copy` by storing its
/// position in the given list of variants.
#[macro_export]
macro_rules! impl_snapshot_enum {
    ($ty:ty { $($variant:path),+ $(,)? }) => {
        impl $crate::Snapshot for $ty {
            fn save(&self, out: &mut ::std::vec::Vec<u8>) {
                let all = [$($variant),+];
                let idx = all.iter().position(|v| v == self).unwrap_or(0) as u8;
                out.push(idx);
            }
            fn load(&mut self, input: &mut $crate::Reader<'_>) -> ::std::result::Result<(), $crate::SnapshotError> {
                let all = [$($variant),+];
                let idx = input.take(1)?[0] as usize;
                *self = *all.get(idx).ok_or($crate::SnapshotError::Invalid(stringify!($ty)))?;
                Ok(())
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default, Debug, PartialEq)]
    struct Inner {
        q: [f64; 4],
        n: u32,
    }
    impl_snapshot!(Inner { q, n });

    #[derive(Clone, Copy, Debug, PartialEq, Default)]
    enum Mode {
        #[default]
        Free,
        Stuck,
    }
    impl_snapshot_enum!(Mode { Mode::Free, Mode::Stuck });

    #[derive(Default, Debug, PartialEq)]
    struct Outer {
        inner: Inner,
        hist: Vec<f64>,
        mode: Mode,
        last: Option<f64>,
        table_not_state: u8,
    }
    impl_snapshot!(Outer {
        inner,
        hist,
        mode,
        last
    });

    #[test]
    fn round_trip_is_bit_exact() {
        let a = Outer {
            inner: Inner {
                q: [1.0, -0.0, f64::MIN_POSITIVE, 1e300],
                n: 7,
            },
            hist: vec![0.1, 0.2, f64::NAN],
            mode: Mode::Stuck,
            last: Some(3.5),
            table_not_state: 9,
        };
        let mut bytes = Vec::new();
        a.save(&mut bytes);
        let mut b = Outer {
            hist: vec![0.0; 3],
            ..Default::default()
        };
        let mut r = Reader::new(&bytes);
        b.load(&mut r).unwrap();
        assert_eq!(r.remaining(), 0);
        assert_eq!(a.inner, b.inner);
        assert_eq!(a.hist[2].to_bits(), b.hist[2].to_bits());
        assert_eq!(b.mode, Mode::Stuck);
        assert_eq!(b.last, Some(3.5));
        assert_eq!(b.inner.q[1].to_bits(), (-0.0f64).to_bits());
        assert_eq!(b.table_not_state, 0, "unlisted fields are not touched");
    }

    #[test]
    fn truncated_and_invalid_input_is_an_error() {
        let mut bytes = Vec::new();
        Inner::default().save(&mut bytes);
        let mut x = Inner::default();
        let err = x.load(&mut Reader::new(&bytes[..10])).unwrap_err();
        assert!(matches!(err, SnapshotError::Truncated { .. }));
        let mut v = vec![0.0f64; 2];
        let mut bytes = Vec::new();
        vec![1.0f64; 3].save(&mut bytes);
        assert_eq!(
            v.load(&mut Reader::new(&bytes)),
            Err(SnapshotError::Invalid("vector length differs"))
        );
        let mut m = Mode::Free;
        assert!(m.load(&mut Reader::new(&[5])).is_err());
    }
}
