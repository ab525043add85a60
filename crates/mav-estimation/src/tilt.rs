//! Attitude from the accelerometer (thesis eqs 5.1–5.4).
//!
//! Convention (the crate README's, and `mav-hal-landmark10`'s decoded
//! samples): the accelerometer measures the **specific force** `f`
//! (m/s², body axes x forward, y right, z down; −g on z at rest and level),
//! `f = D(a − g)` with `g = [0, 0, 9.81]` in NED and `D` the NED-to-body
//! direction-cosine matrix (the thesis's `D` of eq 5.1). At rest, with the 3-2-1
//! Euler angles (φ, θ, ψ):
//!
//! ```text
//! f = −D(φ, θ, ψ) [0, 0, g]ᵀ = [ g sinθ, −g sinφ cosθ, −g cosφ cosθ ]ᵀ
//! ```
//!
//! The thesis writes the reading with the opposite sign,
//! `[accX, accY, accZ] = D [0, 0, 9.81]ᵀ = [−g sinθ, g sinφ cosθ, g cosφ cosθ]`
//! (eqs 5.1–5.4), i.e. `acc = −f`; the formulas below are the thesis's with
//! that sign applied.
//!
//! * [`pitch_thesis_rad`]: `θ = asin(f_x / g)`, and `|f_x| > g → θ = ±90°`
//!   (the thesis assumes 90°; we keep the sign of `f_x`, so the rule is
//!   continuous). Valid only for `|θ| ≤ 90°`: a rotation `α` beyond 90°
//!   about the body y axis reads as `180° − α` (120° reads 60°). Near ±90°
//!   it is also biased: `asin` is flat there, so noise on `f_x` pulls the
//!   estimate towards smaller angles.
//! * [`pitch_full_range_rad`]: `θ = atan2(f_x, −f_z)`, the angle of a
//!   rotation about the body y axis over the full circle `(−180°, 180°]`,
//!   exact when the roll is zero and equally accurate at every angle.
//! * [`roll_pitch_rad`]: `φ = atan2(−f_y, −f_z)`,
//!   `θ = atan2(f_x, √(f_y² + f_z²))`, the Euler roll and pitch (pitch in ±90°).
//! * [`tilt_quaternion`]: the smallest rotation that takes the measured
//!   down direction `−f/|f|` to the NED down axis; defined at every attitude.
//!
//! All assume that the vehicle's own acceleration is small compared with `g`
//! (the thesis: at most 5 m/s² in cruise).

use nalgebra::{UnitQuaternion, Vector3};

use crate::math::{abs, asin, atan2, hypot, sqrt};
use crate::{EstimationError, GRAVITY_MPS2, Result};

/// Thesis pitch from the forward specific force, eqs 5.1–5.4: `asin(f_x/g)`
/// with `g = 9.81` and the rule `|f_x| > g → θ = ±90°`. NaN in, NaN out.
#[inline]
pub fn pitch_thesis_rad(f_x_mps2: f64) -> f64 {
    use core::f64::consts::FRAC_PI_2;
    if abs(f_x_mps2) > GRAVITY_MPS2 {
        if f_x_mps2 > 0.0 {
            FRAC_PI_2
        } else {
            -FRAC_PI_2
        }
    } else {
        asin(f_x_mps2 / GRAVITY_MPS2)
    }
}

/// Full-range pitch about the body y axis: `atan2(f_x, −f_z)` in
/// `(−π, π]`. NaN in, NaN out.
#[inline]
pub fn pitch_full_range_rad(specific_force_mps2: &Vector3<f64>) -> f64 {
    atan2(specific_force_mps2.x, -specific_force_mps2.z)
}

/// Euler roll and pitch `(φ, θ)` from the specific force, θ in `[−π/2, π/2]`.
/// NaN in, NaN out.
#[inline]
pub fn roll_pitch_rad(specific_force_mps2: &Vector3<f64>) -> (f64, f64) {
    let f = specific_force_mps2;
    (atan2(-f.y, -f.z), atan2(f.x, hypot(f.y, f.z)))
}

/// Smallest specific force accepted by [`tilt_quaternion`], m/s².
pub const MIN_TILT_FORCE_MPS2: f64 = 1e-3;

/// The body-to-NED attitude of smallest rotation angle whose down axis
/// matches the measured one: it takes `−f/|f|` (body) to `[0, 0, 1]` (NED).
/// Its heading is arbitrary but continuous; it is exact for rotations about
/// any horizontal axis from level (in particular pure pitch at any angle
/// except exactly 180°, where the axis is chosen as body y).
///
/// # Errors
/// [`EstimationError::NonFinite`] for a non-finite input,
/// [`EstimationError::NoGravity`] if `|f| < MIN_TILT_FORCE_MPS2`.
pub fn tilt_quaternion(specific_force_mps2: &Vector3<f64>) -> Result<UnitQuaternion<f64>> {
    crate::kalman::all_finite("specific force", specific_force_mps2.as_slice())?;
    let f = specific_force_mps2;
    let norm = sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
    if norm < MIN_TILT_FORCE_MPS2 {
        return Err(EstimationError::NoGravity {
            norm_mps2: norm,
            min_mps2: MIN_TILT_FORCE_MPS2,
        });
    }
    // down in body
    let v = -f / norm;
    // quaternion of the shortest arc v → e3: q = [1 + v·e3, v × e3] normalised
    let w = 1.0 + v.z;
    let axis = Vector3::new(v.y, -v.x, 0.0); // v × e3
    if w < 1e-12 {
        // upside down: half turn about body y
        return Ok(UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            0.0, 0.0, 1.0, 0.0,
        )));
    }
    Ok(UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        w, axis.x, axis.y, axis.z,
    )))
}
