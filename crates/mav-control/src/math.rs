//! Scalar maths: `std` when available, `libm` otherwise (same functions, the numbers may
//! differ in the last ulp). `abs`, `signum`, `min`, `max` and `clamp` are in `core`.

#[cfg(feature = "std")]
mod imp {
    #[inline]
    pub(crate) fn exp(x: f64) -> f64 {
        x.exp()
    }
    #[inline]
    pub(crate) fn exp_m1(x: f64) -> f64 {
        x.exp_m1()
    }
    #[inline]
    pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
    #[inline]
    pub(crate) fn atan(x: f64) -> f64 {
        x.atan()
    }
    #[inline]
    pub(crate) fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    #[inline]
    pub(crate) fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    #[inline]
    pub(crate) fn rem_euclid(x: f64, m: f64) -> f64 {
        x.rem_euclid(m)
    }
}

#[cfg(not(feature = "std"))]
mod imp {
    #[inline]
    pub(crate) fn exp(x: f64) -> f64 {
        libm::exp(x)
    }
    #[inline]
    pub(crate) fn exp_m1(x: f64) -> f64 {
        libm::expm1(x)
    }
    #[inline]
    pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
        libm::sincos(x)
    }
    #[inline]
    pub(crate) fn atan(x: f64) -> f64 {
        libm::atan(x)
    }
    #[inline]
    pub(crate) fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
    #[inline]
    pub(crate) fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    /// `x mod m` in `[0, m)` for `m > 0`, as `f64::rem_euclid` computes it.
    #[inline]
    pub(crate) fn rem_euclid(x: f64, m: f64) -> f64 {
        let r = libm::fmod(x, m);
        if r < 0.0 { r + m } else { r }
    }
}

pub(crate) use imp::*;
