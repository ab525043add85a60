//! The workspace's seeded generator and Gaussian sampler (the synthetic IMU and the air-data
//! and GNSS models use it here; `mav-dynamics` draws its Dryden noise and `mav-sim` its
//! Monte Carlo dispersions from the same generator).
//!
//! ```text
//! generator: rand's SmallRng = xoshiro256++ (Blackman & Vigna 2019) on 64-bit targets
//! seeding:   SeedableRng::seed_from_u64, SplitMix64 (Steele, Lea, Flood 2014) expanding one
//!            u64 into the 256-bit state
//! uniform:   rand's StandardUniform f64, (x >> 11) · 2⁻⁵³ ∈ [0, 1)
//! gaussian:  rand_distr's StandardNormal (ziggurat: one u64 per sample in ~99 % of draws,
//!            no logarithm or sine on that path)
//! ```
//!
//! Not cryptographic. Same seed, same stream, for a given `rand` / `rand_distr` (pinned by
//! `Cargo.lock`) on 64-bit targets: rand does not promise `SmallRng`'s algorithm across its
//! versions or on 32-bit targets (where it is xoshiro128++), so the tests below pin it to the
//! published xoshiro256++ outputs and fail if either changes. The normal sampler's rare tail
//! and wedge draws call `exp` and `ln` through `libm` with and without `std`, so the `std`
//! and `no_std` builds draw the same numbers.

pub use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

/// The workspace's generator from a seed (`SmallRng::seed_from_u64`).
#[must_use]
#[inline]
pub fn seeded(seed: u64) -> SmallRng {
    SmallRng::seed_from_u64(seed)
}

/// Standard normal samples (ziggurat) from a seeded [`SmallRng`].
#[derive(Debug, Clone, PartialEq)]
pub struct Gaussian {
    rng: SmallRng,
}

impl Gaussian {
    /// A sampler seeded with `seed`.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self { rng: seeded(seed) }
    }

    /// One sample of N(0, 1).
    #[inline]
    pub fn sample(&mut self) -> f64 {
        self.rng.sample(StandardNormal)
    }

    /// A vector of three independent N(0, 1) samples.
    #[inline]
    pub fn sample3(&mut self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.sample(), self.sample(), self.sample())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;

    #[test]
    fn val_vigna_xoshiro256plusplus_first_outputs() {
        // Reference: the xoshiro256++ C code of Blackman & Vigna with the state
        // s = [1, 2, 3, 4]: first outputs 41943041, 58720359, 3588806011781223. SmallRng's
        // 32-byte seed is that state, little-endian: this fails if rand swaps the algorithm.
        let mut seed = [0u8; 32];
        for (k, s) in [1u64, 2, 3, 4].iter().enumerate() {
            seed[8 * k..8 * k + 8].copy_from_slice(&s.to_le_bytes());
        }
        let mut g = SmallRng::from_seed(seed);
        assert_eq!(g.next_u64(), 41_943_041);
        assert_eq!(g.next_u64(), 58_720_359);
        assert_eq!(g.next_u64(), 3_588_806_011_781_223);
    }

    #[test]
    fn val_vigna_splitmix64_seeding() {
        // Reference: Vigna's splitmix64.c from seed 0 starts 0xE220A8397B1DCDAF (published);
        // the next three outputs of the same C code (its four lines run in Python's integers)
        // are 0x6E789E6AA1B965F4, 0x06C45D188009454F, 0xF88BB8A8724C81EC. seed_from_u64(0)
        // must be the xoshiro256++ state made of those four words (this fails if rand changes
        // its seeding).
        let words = [
            0xE220_A839_7B1D_CDAFu64,
            0x6E78_9E6A_A1B9_65F4,
            0x06C4_5D18_8009_454F,
            0xF88B_B8A8_724C_81EC,
        ];
        let mut seed = [0u8; 32];
        for (k, s) in words.iter().enumerate() {
            seed[8 * k..8 * k + 8].copy_from_slice(&s.to_le_bytes());
        }
        let (mut a, mut b) = (seeded(0), SmallRng::from_seed(seed));
        for _ in 0..8 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
    }

    #[test]
    fn analytic_gaussian_moments() {
        // mean ~ N(0, 1/n), variance ~ N(1, 2/n): 5 standard errors
        let n = 200_000;
        let mut g = Gaussian::new(7);
        let (mut s1, mut s2, mut s4) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let z = g.sample();
            s1 += z;
            s2 += z * z;
            s4 += z * z * z * z;
        }
        let nf = n as f64;
        let mean = s1 / nf;
        let var = s2 / nf - mean * mean;
        let kurt = s4 / nf;
        assert!(mean.abs() < 5.0 / nf.sqrt(), "{mean}");
        assert!((var - 1.0).abs() < 5.0 * (2.0 / nf).sqrt(), "{var}");
        // E z⁴ = 3, Var z⁴ = 96
        assert!((kurt - 3.0).abs() < 5.0 * (96.0 / nf).sqrt(), "{kurt}");
    }

    #[test]
    fn analytic_same_seed_same_stream() {
        let mut a = Gaussian::new(42);
        let mut b = Gaussian::new(42);
        let mut c = Gaussian::new(43);
        let mut differs = false;
        for _ in 0..100 {
            let (x, y, z) = (a.sample(), b.sample(), c.sample());
            assert_eq!(x.to_bits(), y.to_bits());
            differs |= x.to_bits() != z.to_bits();
        }
        assert!(differs);
    }
}
