//! The small pieces every block shares: the sample time, limits, the two traits.
//!
//! ```text
//! Controller:  u_k = C(dt, r_k, y_k)      (reference and measurement in, command out)
//! Siso:        y_k = G(dt, u_k)           (a discrete single-input single-output block)
//! ```
//! Both advance their state by one sample of length `dt`, held constant over the sample
//! (zero-order hold). The rate is fixed in practice; a block caches whatever it derives from
//! `dt` and recomputes it only when `dt` changes.
//!
//! The blocks of this crate skip a sample with a non-finite input (a failed sensor's NaN or
//! infinity): their state stays as it was and they hold their output (each type's docs say
//! exactly how), so no state ever becomes non-finite.

use crate::error::{ControlError, Result, finite};

/// A validated sample time: finite and strictly positive, in seconds.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct SampleTime(f64);

impl SampleTime {
    /// A sample time of `dt_s` seconds.
    ///
    /// # Errors
    /// [`ControlError::InvalidSampleTime`] if `dt_s` is not finite or not `> 0`.
    pub fn new(dt_s: f64) -> Result<Self> {
        if dt_s.is_finite() && dt_s > 0.0 {
            Ok(Self(dt_s))
        } else {
            Err(ControlError::InvalidSampleTime { dt_s })
        }
    }

    /// The sample time of a loop running at `rate_hz`.
    ///
    /// # Errors
    /// [`ControlError::InvalidSampleTime`] (carrying `1 / rate_hz`) if the rate is not finite
    /// and positive.
    pub fn from_hz(rate_hz: f64) -> Result<Self> {
        Self::new(1.0 / rate_hz)
    }

    /// The sample time, s.
    #[must_use]
    pub fn seconds(self) -> f64 {
        self.0
    }
}

/// A closed interval `[lo, hi]` (position limits, output limits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    lo: f64,
    hi: f64,
}

impl Limits {
    /// The interval `[lo, hi]`.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`] if either bound is not finite,
    /// [`ControlError::InvertedLimits`] if `lo > hi`.
    pub fn new(lo: f64, hi: f64) -> Result<Self> {
        Self::named("limits", lo, hi)
    }

    /// The symmetric interval `[-half_width, half_width]`.
    ///
    /// # Errors
    /// As [`Limits::new`] (a negative `half_width` is an inverted pair).
    pub fn symmetric(half_width: f64) -> Result<Self> {
        Self::new(-half_width, half_width)
    }

    pub(crate) fn named(name: &'static str, lo: f64, hi: f64) -> Result<Self> {
        finite(name, lo)?;
        finite(name, hi)?;
        if lo > hi {
            return Err(ControlError::InvertedLimits { name, lo, hi });
        }
        Ok(Self { lo, hi })
    }

    /// Lower bound.
    #[must_use]
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// Upper bound.
    #[must_use]
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// `x` clamped into `[lo, hi]` (NaN passes through).
    #[must_use]
    pub fn clamp(&self, x: f64) -> f64 {
        x.clamp(self.lo, self.hi)
    }

    /// The interval shifted by `offset` (`[lo + offset, hi + offset]`).
    #[must_use]
    pub fn shifted(&self, offset: f64) -> Self {
        Self {
            lo: self.lo + offset,
            hi: self.hi + offset,
        }
    }
}

/// A discrete-time controller: one sample of reference and measurement in, one command out.
///
/// The one required method advances the controller's state by one sample.
pub trait Controller {
    /// One update at sample time `dt`: the command for reference `reference` and measurement
    /// `measurement`.
    fn update(&mut self, dt: SampleTime, reference: f64, measurement: f64) -> f64;
}

impl<T: Controller + ?Sized> Controller for &mut T {
    fn update(&mut self, dt: SampleTime, reference: f64, measurement: f64) -> f64 {
        (**self).update(dt, reference, measurement)
    }
}

/// A discrete-time single-input single-output block (actuator, filter).
pub trait Siso {
    /// Advance one sample with input `input` held over it; returns the output at the end of
    /// the sample.
    fn step(&mut self, dt: SampleTime, input: f64) -> f64;
}

impl<T: Siso + ?Sized> Siso for &mut T {
    fn step(&mut self, dt: SampleTime, input: f64) -> f64 {
        (**self).step(dt, input)
    }
}

/// Blocks with state that can be cleared.
pub trait Reset {
    /// Return to the initial state (integrators and filters at zero, no memory of the past).
    fn reset(&mut self);
}

impl<T: Reset + ?Sized> Reset for &mut T {
    fn reset(&mut self) {
        (**self).reset();
    }
}

/// An angle wrapped to `(-pi, pi]` (NaN for a non-finite angle).
///
/// ```
/// use mav_control::wrap_angle;
/// use std::f64::consts::PI;
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
/// ```
#[must_use]
pub fn wrap_angle(angle_rad: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let w = crate::math::rem_euclid(angle_rad, TAU); // [0, 2 pi)
    if w > PI { w - TAU } else { w }
}

impl Limits {
    /// For constants known to be valid.
    pub(crate) const fn from_valid(lo: f64, hi: f64) -> Self {
        Self { lo, hi }
    }
}
