//! Scalar maths: `std` when available, `libm` otherwise (same functions; the numbers may
//! differ in the last ulp).

#[cfg(feature = "std")]
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    x.sqrt()
}
#[cfg(not(feature = "std"))]
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

#[cfg(feature = "std")]
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    y.atan2(x)
}
#[cfg(not(feature = "std"))]
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

#[cfg(feature = "std")]
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}
#[cfg(not(feature = "std"))]
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// Wraps an angle into `(-π, π]`.
#[inline]
pub(crate) fn wrap_pi(x: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let r = (PI - x) % TAU;
    let r = if r < 0.0 { r + TAU } else { r };
    PI - r
}
