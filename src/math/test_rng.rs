//! Deterministic pseudo-random numbers for the unit tests (splitmix64, Steele, Lea & Flood
//! 2014): the same sequence on every machine, so a failing random case can be replayed.

/// A splitmix64 generator.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    /// A number in `[0, 1)` (53 random bits).
    pub(crate) fn f(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// An index in `0..n` (`n > 0`).
    pub(crate) fn below(&mut self, n: usize) -> usize {
        ((self.f() * n as f64) as usize).min(n - 1)
    }
}
