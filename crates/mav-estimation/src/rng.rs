//! A small deterministic PRNG and Gaussian sampler for the synthetic IMU.
//!
//! ```text
//! seeding:   SplitMix64 (Steele, Lea, Flood 2014) expands one u64 into the state
//! generator: xoshiro256++ (Blackman & Vigna 2019)
//! uniform:   (x >> 11) · 2⁻⁵³ ∈ [0, 1)
//! gaussian:  Box–Muller, r = √(−2 ln(1 − u₁)), pairs (r cos 2πu₂, r sin 2πu₂)
//! ```
//!
//! Not cryptographic. Same seed, same stream, on every platform (with the
//! same float maths backend: `std` and `libm` may differ in the last ulp).

use core::f64::consts::TAU;

use crate::math::{cos, ln, sin, sqrt};

/// SplitMix64 step: returns the next output and advances `state`.
#[inline]
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The xoshiro256++ generator.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Xoshiro256PlusPlus {
    s: [u64; 4],
}

impl Xoshiro256PlusPlus {
    /// A generator whose state is expanded from `seed` by SplitMix64.
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = seed;
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Self { s }
    }

    /// Next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Standard normal samples by the Box–Muller transform.
#[derive(Debug, Clone, PartialEq)]
pub struct Gaussian {
    rng: Xoshiro256PlusPlus,
    spare: Option<f64>,
}

impl Gaussian {
    /// A sampler seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            spare: None,
        }
    }

    /// One sample of N(0, 1).
    #[inline]
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // 1 − u₁ ∈ (0, 1]: the logarithm is finite
        let u1 = 1.0 - self.rng.next_f64();
        let u2 = self.rng.next_f64();
        let r = sqrt(-2.0 * ln(u1));
        let (s, c) = (sin(TAU * u2), cos(TAU * u2));
        self.spare = Some(r * s);
        r * c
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

    #[test]
    fn val_vigna_xoshiro256plusplus_first_outputs() {
        // Reference: the xoshiro256++ C code of Blackman & Vigna with the
        // state s = [1, 2, 3, 4]: first outputs 41943041, 58720359,
        // 3588806011781223 (the rand_xoshiro crate tests the same values).
        let mut g = Xoshiro256PlusPlus { s: [1, 2, 3, 4] };
        assert_eq!(g.next_u64(), 41_943_041);
        assert_eq!(g.next_u64(), 58_720_359);
        assert_eq!(g.next_u64(), 3_588_806_011_781_223);
    }

    #[test]
    fn val_vigna_splitmix64_first_output() {
        // Reference: Vigna's splitmix64.c with seed 0 starts 0xE220A8397B1DCDAF.
        let mut s = 0;
        assert_eq!(splitmix64(&mut s), 0xE220_A839_7B1D_CDAF);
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
