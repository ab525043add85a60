//! `atan2` in straight-line arithmetic for the flow angles of the hot path.
//!
//! The 6-DOF model needs alpha = atan2(w, u) and beta = atan2(v, sqrt(u^2 + w^2)) at every
//! stage of every step, on the critical path of the integrator, and the platform `atan2` /
//! `asin` (correctly rounded, with several branches and table look-ups) were an eighth of a
//! derivative. This is the Cephes `atan` (S. L. Moshier, Cephes Math Library 2.8, `atan.c`: a
//! rational function of degree 4/5 on `|t| <= 0.66`, with the reduction `(t - 1) / (t + 1)`
//! above it; peak relative error 1.9e-16 on [-10, 10]), arranged for two arguments whose
//! squares the caller may already have:
//!
//! ```text
//! lo = min(|x|, |y|), hi = max(|x|, |y|)
//! r  = atan(lo / hi)                        lo <= 0.66 hi
//!    = pi/4 + atan((lo - hi) / (lo + hi))   otherwise
//! r -> pi/2 - r  if |y| > |x|;   r -> pi - r  if x < 0;   sign of y
//! ```
//!
//! Agreement with the platform `atan2` is tested to `2 eps |atan2|` (two units in the last
//! place; the worst seen is 1.07). Non-finite arguments, `(0, 0)` (whose signed-zero rules the
//! platform encodes) and `max(|x|, |y|)` outside `(1e-25, 1e25)` go to the platform `atan2`.

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// The part of pi/2 below the last bit of `FRAC_PI_2` (Cephes `MOREBITS`).
const PI_2_TAIL: f64 = 6.123_233_995_736_766e-17;

/// Numerator of the Cephes rational approximation, highest power first.
const P: [f64; 5] = [
    -8.750_608_600_031_904e-1,
    -1.615_753_718_733_365e1,
    -7.500_855_792_314_705e1,
    -1.228_866_684_490_136e2,
    -6.485_021_904_942_025e1,
];

/// Denominator (monic), highest power first after the leading 1.
const Q: [f64; 5] = [
    2.485_846_490_142_306e1,
    1.650_270_098_316_988e2,
    4.328_810_604_912_903e2,
    4.853_903_996_359_137e2,
    1.945_506_571_482_614e2,
];

/// `atan(t)` for `0 <= t = sqrt(a / b) <= 0.66`, given the squares `a = num^2`, `b = den^2` of
/// the ratio's terms and the ratio `t = num / den` itself (computed as the caller likes).
///
/// Cephes's `t + t z P(z) / Q(z)` (z = t^2 = a / b) with P and Q made homogeneous in `(a, b)`:
/// `z P(z) / Q(z) = a Ph(a, b) / Qh(a, b)` (`Ph = b^4 P(a/b)`, `Qh = b^5 Q(a/b)`). The correction
/// does not wait for `t` nor for a square root the caller already squared. All coefficients of
/// P are negative and all of Q positive, so neither sum cancels; `sqrt(b)` inside [`RANGE`]
/// keeps `Qh` finite and normal.
#[inline(always)]
fn atan_small(t: f64, a: f64, b: f64) -> f64 {
    let (a2, b2, ab) = (a * a, b * b, a * b);
    let ph = a2 * (P[0] * a2 + P[1] * ab + P[2] * b2) + b2 * (P[3] * ab + P[4] * b2);
    let qh =
        (a2 * a) * (a2 + Q[0] * ab + Q[1] * b2) + (b2 * b) * (Q[2] * a2 + Q[3] * ab + Q[4] * b2);
    t + t * (a * ph / qh)
}

/// `atan(num / den)` for `|num| <= 0.66 den` (see [`atan_small`]): the two divisions are
/// independent.
#[inline(always)]
fn atan_ratio(num: f64, den: f64, a: f64, b: f64) -> f64 {
    atan_small(num / den, a, b)
}

/// The largest ratio `lo / hi` the rational approximation takes directly (Cephes's 0.66).
const DIRECT: f64 = 0.66;

/// The magnitudes `max(|x|, |y|)` evaluated here; others go to the platform.
const RANGE: (f64, f64) = (1e-25, 1e25);

/// [`atan2_squared`] for `x > 0` with `1 / x` supplied: where `|y| <= 0.66 x` the ratio is
/// `|y| (1 / x)`, so no division waits for the caller's `x` (a square root, for sideslip).
/// The multiplication adds a rounding: within 3 ulp of the platform instead of 2.
#[inline(always)]
pub(crate) fn atan2_squared_inv(y: f64, x: f64, y2: f64, x2: f64, inv_x: f64) -> f64 {
    if y.abs() <= DIRECT * x && x > RANGE.0 && x < RANGE.1 {
        atan_small(y.abs() * inv_x, y2, x2).copysign(y)
    } else {
        atan2_squared(y, x, y2, x2)
    }
}

/// The four-quadrant arc tangent of `y / x`, as [`f64::atan2`] (see the module docs), with
/// `y2 = y^2` and `x2 = x^2` supplied (the flow angles have them).
#[inline(always)]
pub(crate) fn atan2_squared(y: f64, x: f64, y2: f64, x2: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (lo, hi, lo2, hi2) = if swap {
        (ax, ay, x2, y2)
    } else {
        (ay, ax, y2, x2)
    };
    // NaN in `hi`, an infinity, (0, 0) and extreme magnitudes go to the platform; NaN in
    // `lo` propagates.
    if !(hi > RANGE.0 && hi < RANGE.1) {
        return y.atan2(x);
    }
    let mut r = if lo <= DIRECT * hi {
        atan_ratio(lo, hi, lo2, hi2)
    } else {
        let (num, den) = (lo - hi, lo + hi);
        FRAC_PI_4 + (atan_ratio(num, den, num * num, den * den) + 0.5 * PI_2_TAIL)
    };
    if swap {
        r = FRAC_PI_2 - r + PI_2_TAIL;
    }
    if x < 0.0 {
        r = PI - r + 2.0 * PI_2_TAIL;
    }
    r.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atan2(y: f64, x: f64) -> f64 {
        atan2_squared(y, x, y * y, x * x)
    }

    /// Difference from the platform in units of `eps |platform|` (two units in the last place
    /// is the tolerance).
    fn ulps(y: f64, x: f64) -> f64 {
        let (got, want) = (atan2(y, x), y.atan2(x));
        if got == want {
            0.0
        } else {
            (got - want).abs() / (f64::EPSILON * want.abs())
        }
    }

    fn check(y: f64, x: f64) {
        let e = ulps(y, x);
        assert!(
            e <= 2.0,
            "atan2({y}, {x}) = {}, {e} ulp from the platform",
            atan2(y, x)
        );
    }

    #[test]
    fn analytic_atan2_matches_the_platform_on_quadrant_and_branch_boundaries() {
        let s3 = 3f64.sqrt();
        for (y, x) in [
            (1.0, 1.0),
            (-1.0, 1.0),
            (1.0, -1.0),
            (-1.0, -1.0),
            (0.66, 1.0),
            (0.660_000_000_000_1, 1.0),
            (1.0, 0.66),
            (1.0, s3),
            (s3, 1.0),
            (1e-300, 1.0),
            (1.0, 1e-300),
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1e300, 1e300),
            (1.7e308, 1.7e308),
            (1e25, 1.0),
            (1e-25, 1e-26),
            (887.266_449_809_745_2, -599.475_381_354_087_3),
        ] {
            check(y, x);
        }
        assert_eq!(atan2(-0.0, 1.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(atan2(0.0, -0.0), PI);
        assert_eq!(atan2(-0.0, -0.0), -PI);
        assert_eq!(atan2(0.0, 0.0), 0.0);
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
        assert_eq!(atan2(f64::INFINITY, f64::INFINITY), FRAC_PI_4);
        assert_eq!(atan2(1.0, f64::NEG_INFINITY), PI);
    }

    #[test]
    fn analytic_atan2_matches_the_platform_on_a_dense_sweep() {
        // Every direction of the unit circle at 1e-4 rad, and radii over 12 decades.
        let mut worst = 0.0f64;
        for k in 0..62_832 {
            let a = -PI + 1e-4 * f64::from(k);
            for r in [1e-6, 1.0, 1e6] {
                worst = worst.max(ulps(r * a.sin(), r * a.cos()));
            }
        }
        assert!(worst <= 2.0, "worst difference {worst} ulp");
    }

    proptest::proptest! {
        #[test]
        fn prop_atan2_matches_the_platform(y in -1e3f64..1e3, x in -1e3f64..1e3) {
            let e = ulps(y, x);
            proptest::prop_assert!(e <= 2.0, "atan2({}, {}): {} ulp", y, x, e);
        }
    }
}
