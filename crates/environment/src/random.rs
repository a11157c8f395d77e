//! Small deterministic pseudo-random generator for reproducible turbulence and sensor noise.
//!
//! - Uniform: xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number generators",
//!   ACM TOMS 47(4), 2021), 256-bit state, period 2²⁵⁶ − 1.
//! - Seeding: the 64-bit seed is expanded into the state with SplitMix64 (Steele, Lea & Flood,
//!   OOPSLA 2014), as the xoshiro authors recommend, so that every seed (also 0) is usable.
//! - Normal deviates: Box–Muller transform (Box & Muller, Ann. Math. Stat. 29, 1958); the second
//!   deviate of each pair is cached.
//!
//! The whole state (including the cached deviate) implements [`snapshot::Snapshot`], so a
//! restored generator continues bit for bit. Nothing allocates.

use snapshot::{Reader, Snapshot, SnapshotError};

/// SplitMix64 step: advances `state` and returns the next output.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// xoshiro256** generator with a Box–Muller normal sampler.
#[derive(Debug, Clone, PartialEq)]
pub struct Rng {
    s: [u64; 4],
    spare: f64,
    has_spare: bool,
}

impl Default for Rng {
    fn default() -> Self {
        Rng::new(0)
    }
}

impl Rng {
    /// Generator seeded from a 64-bit seed (SplitMix64 expansion).
    pub fn new(seed: u64) -> Self {
        let mut sm = seed;
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Self {
            s,
            spare: 0.0,
            has_spare: false,
        }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform deviate in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal deviate (mean 0, variance 1), Box–Muller.
    pub fn normal(&mut self) -> f64 {
        if self.has_spare {
            self.has_spare = false;
            return self.spare;
        }
        // u1 in (0, 1] so that ln(u1) is finite.
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (core::f64::consts::TAU * u2).sin_cos();
        self.spare = r * s;
        self.has_spare = true;
        r * c
    }
}

impl Snapshot for Rng {
    fn save(&self, out: &mut Vec<u8>) {
        self.s.save(out);
        self.spare.save(out);
        self.has_spare.save(out);
    }
    fn load(&mut self, input: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.s.load(input)?;
        self.spare.load(input)?;
        self.has_spare.load(input)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_output() {
        // First outputs of SplitMix64 seeded with 0 (published reference values).
        let mut s = 0u64;
        assert_eq!(splitmix64(&mut s), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix64(&mut s), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn same_seed_same_stream_and_snapshot_continues() {
        let mut a = Rng::new(42);
        let mut b = Rng::new(42);
        for _ in 0..1001 {
            assert_eq!(a.normal().to_bits(), b.normal().to_bits());
        }
        let mut c = Rng::new(43);
        assert_ne!(a.next_u64(), c.next_u64());
        let mut bytes = Vec::new();
        a.save(&mut bytes);
        let mut r = Rng::new(7);
        r.load(&mut Reader::new(&bytes)).unwrap();
        for _ in 0..100 {
            assert_eq!(a.normal().to_bits(), r.normal().to_bits());
        }
    }

    #[test]
    fn moments() {
        let mut r = Rng::new(1);
        let n = 400_000;
        let (mut s1, mut s2, mut u) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let x = r.normal();
            s1 += x;
            s2 += x * x;
            u += r.uniform();
        }
        let n = n as f64;
        assert!((s1 / n).abs() < 0.01);
        assert!((s2 / n - 1.0).abs() < 0.01);
        assert!((u / n - 0.5).abs() < 0.005);
    }
}
