//! Scalar maths: `std` when available, `libm` otherwise (same functions,
//! the numbers may differ in the last ulp).

#[cfg(feature = "std")]
mod imp {
    #[inline]
    pub(crate) fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    #[inline]
    pub(crate) fn sin(x: f64) -> f64 {
        x.sin()
    }
    #[inline]
    pub(crate) fn cos(x: f64) -> f64 {
        x.cos()
    }
    #[inline]
    pub(crate) fn asin(x: f64) -> f64 {
        x.asin()
    }
    #[inline]
    pub(crate) fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    #[inline]
    pub(crate) fn hypot(x: f64, y: f64) -> f64 {
        x.hypot(y)
    }
    #[inline]
    pub(crate) fn rem_euclid(x: f64, m: f64) -> f64 {
        x.rem_euclid(m)
    }
    #[inline]
    pub(crate) fn floor(x: f64) -> f64 {
        x.floor()
    }
    #[inline]
    pub(crate) fn ceil(x: f64) -> f64 {
        x.ceil()
    }
    #[inline]
    pub(crate) fn round(x: f64) -> f64 {
        x.round()
    }
}

#[cfg(not(feature = "std"))]
mod imp {
    #[inline]
    pub(crate) fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    #[inline]
    pub(crate) fn sin(x: f64) -> f64 {
        libm::sin(x)
    }
    #[inline]
    pub(crate) fn cos(x: f64) -> f64 {
        libm::cos(x)
    }
    #[inline]
    pub(crate) fn asin(x: f64) -> f64 {
        libm::asin(x)
    }
    #[inline]
    pub(crate) fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
    #[inline]
    pub(crate) fn hypot(x: f64, y: f64) -> f64 {
        libm::hypot(x, y)
    }
    #[inline]
    pub(crate) fn rem_euclid(x: f64, m: f64) -> f64 {
        let r = libm::fmod(x, m);
        if r < 0.0 { r + m } else { r }
    }
    #[inline]
    pub(crate) fn floor(x: f64) -> f64 {
        libm::floor(x)
    }
    #[inline]
    pub(crate) fn ceil(x: f64) -> f64 {
        libm::ceil(x)
    }
    #[inline]
    pub(crate) fn round(x: f64) -> f64 {
        // half away from zero, as f64::round
        libm::round(x)
    }
}

pub(crate) use imp::*;

/// `|x|` without relying on `f64::abs` being in `core`.
#[inline]
pub(crate) fn abs(x: f64) -> f64 {
    if x < 0.0 { -x } else { x }
}

/// Wraps an angle into `(-π, π]`.
#[inline]
pub(crate) fn wrap_pi(x: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    // rem_euclid returns [0, 2π), so the result is in (-π, π]
    PI - rem_euclid(PI - x, TAU)
}

/// `Err(NonFinite)` unless `value` is finite.
#[inline]
pub(crate) fn finite(name: &'static str, value: f64) -> crate::Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(crate::EstimationError::NonFinite { name, value })
    }
}

/// `Err(NotPositive)` unless `value` is finite and `> 0`.
#[inline]
pub(crate) fn positive(name: &'static str, value: f64) -> crate::Result<f64> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(crate::EstimationError::NotPositive { name, value })
    }
}

/// `Err(Negative)` unless `value` is finite and `>= 0`.
#[inline]
pub(crate) fn non_negative(name: &'static str, value: f64) -> crate::Result<f64> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(crate::EstimationError::Negative { name, value })
    }
}
