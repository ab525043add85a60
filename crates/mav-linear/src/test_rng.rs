//! A deterministic generator for the unit tests' random matrices.

/// Knuth's MMIX linear congruential step; the top 53 bits as a uniform value in [-1, 1).
pub(crate) fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}
