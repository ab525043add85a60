//! `atan2` in straight-line arithmetic for the flow angles of the hot path.
//!
//! The 6-DOF model needs alpha = atan2(w, u) and beta = atan2(v, sqrt(u^2 + w^2)) at every
//! stage of every step, and the platform `atan2` / `asin` (correctly rounded, with several
//! branches and table look-ups) were an eighth of a derivative. This is the Cephes `atan`
//! (S. L. Moshier, Cephes Math Library 2.8, `atan.c`: a rational function of degree 4/5 on
//! `|t| <= 0.66`, with the reduction `(t - 1) / (t + 1)` above it; peak relative error 1.9e-16
//! on [-10, 10]), arranged for two arguments:
//!
//! ```text
//! lo = min(|x|, |y|), hi = max(|x|, |y|)
//! r  = atan(lo / hi)                        lo <= 0.66 hi
//!    = pi/4 + atan((lo - hi) / (lo + hi))   otherwise           (one division either way)
//! r -> pi/2 - r  if |y| > |x|;   r -> pi - r  if x < 0;   sign of y
//! ```
//!
//! Agreement with the platform `atan2` is tested to `2 eps |atan2|` (two units in the last
//! place). Non-finite arguments and `(0, 0)` (whose signed-zero rules the
//! platform encodes) go to the platform `atan2`.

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

/// `atan(t)` for `|t| <= 0.66` (Cephes: t + t z P(z) / Q(z), z = t^2). P and Q in Estrin's
/// scheme (pairs, then powers z^2, z^4): the model's derivative waits on this, so latency
/// counts more than operations.
#[inline(always)]
fn atan_kernel(t: f64) -> f64 {
    let z = t * t;
    let (z2, tz) = (z * z, t * z);
    let z4 = z2 * z2;
    let p = (P[4] + P[3] * z) + z2 * (P[2] + P[1] * z) + z4 * P[0];
    let q = (Q[4] + Q[3] * z) + z2 * (Q[2] + Q[1] * z) + z4 * (Q[0] + z);
    t + tz * p / q
}

/// The four-quadrant arc tangent of `y / x`, as [`f64::atan2`] (see the module docs).
#[inline(always)]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (lo, hi) = if swap { (ax, ay) } else { (ay, ax) };
    // NaN or an infinity makes the sum fail the comparison; (0, 0) fails `hi > 0`.
    if !((ax + ay) < f64::INFINITY && hi > 0.0) {
        return y.atan2(x);
    }
    let mut r = if lo <= 0.66 * hi {
        atan_kernel(lo / hi)
    } else {
        FRAC_PI_4 + (atan_kernel((lo - hi) / (lo + hi)) + 0.5 * PI_2_TAIL)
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
        fn atan2_matches_the_platform(y in -1e3f64..1e3, x in -1e3f64..1e3) {
            let e = ulps(y, x);
            proptest::prop_assert!(e <= 2.0, "atan2({}, {}): {} ulp", y, x, e);
        }
    }
}
