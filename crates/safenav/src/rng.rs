//! The portable seeded generator shared by the stochastic planners and the simulator (a named
//! generator, never OS entropy), the one seed derivation, and the one conversion they need.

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

/// SplitMix64's output function (a bijective 64-bit mixer).
pub(crate) fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of run `run_index` of a sweep with `base_seed`: a SplitMix64 mix of both, so runs
/// are independent of each other and of how a parallel sweep schedules them, and every
/// algorithm of a comparison gets the same seed for the same run index (they meet the same
/// random moving obstacles).
pub fn run_seed(base_seed: u64, run_index: u64) -> u64 {
    splitmix64(splitmix64(base_seed) ^ run_index.wrapping_mul(0xA24B_AED4_963E_E407))
}

/// The seed of substream `index` under `seed` (one obstacle or one attempt of a run).
pub(crate) fn stream_seed(seed: u64, index: u64) -> u64 {
    splitmix64(splitmix64(seed) ^ splitmix64(index.wrapping_add(0x5EED)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_seeds_differ_by_base_and_index_and_repeat() {
        assert_ne!(run_seed(1, 0), run_seed(1, 1));
        assert_ne!(run_seed(1, 0), run_seed(2, 0));
        assert_eq!(run_seed(7, 3), run_seed(7, 3));
    }

    #[test]
    fn streams_differ_by_index_and_seed() {
        assert_ne!(stream_seed(1, 0), stream_seed(1, 1));
        assert_ne!(stream_seed(1, 0), stream_seed(2, 0));
        assert_eq!(stream_seed(7, 3), stream_seed(7, 3));
    }
}
