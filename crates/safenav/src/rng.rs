//! The portable seeded generator shared by the stochastic planners (DESIGN.md: a named generator,
//! never OS entropy), and the one conversion they need.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};

/// A Xoshiro256++ generator seeded from `seed` (through `seed_from_u64`'s SplitMix64 expansion,
/// so neighbouring seeds give unrelated streams).
pub(crate) fn seeded(seed: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(seed)
}

/// Uniform in `[0, 1)` from the top 53 bits of one raw output (portable: no float rounding mode
/// or library version can change it).
#[inline]
pub(crate) fn unit_f64(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}
