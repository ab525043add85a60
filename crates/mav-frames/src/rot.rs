//! Rotations that only compose when the frames agree.

use core::fmt;
use core::marker::PhantomData;
use core::ops::Mul;

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::error::FrameError;
use crate::euler::Euler321;
use crate::frame::{Body, Frame, Ned, Stability, Wind};
use crate::math;
use crate::vec3::Vec3;

/// A rotation taking vectors in frame `From` to frame `To` (a unit quaternion inside,
/// `repr(transparent)`): `Rot<A, B> * Vec3<A> -> Vec3<B>`, `Rot<B, C> * Rot<A, B> -> Rot<A, C>`.
#[repr(transparent)]
pub struct Rot<From, To> {
    q: UnitQuaternion<f64>,
    frames: PhantomData<(From, To)>,
}

// By hand: a derive would ask `Clone + Copy + PartialEq` of the markers.
impl<A, B> Clone for Rot<A, B> {
    #[inline]
    fn clone(&self) -> Self {
        *self
    }
}
impl<A, B> Copy for Rot<A, B> {}
impl<A, B> PartialEq for Rot<A, B> {
    #[inline]
    fn eq(&self, o: &Self) -> bool {
        self.q == o.q
    }
}

impl<A: Frame, B: Frame> fmt::Debug for Rot<A, B> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let q = self.q.quaternion();
        write!(
            f,
            "Rot<{}, {}>(w {}, x {}, y {}, z {})",
            A::NAME,
            B::NAME,
            q.w,
            q.i,
            q.j,
            q.k
        )
    }
}

impl<A, B> Rot<A, B> {
    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        Self::from_quaternion(UnitQuaternion::identity())
    }
    /// From a unit quaternion that maps `A` components to `B` components.
    #[inline]
    pub const fn from_quaternion(q: UnitQuaternion<f64>) -> Self {
        Rot {
            q,
            frames: PhantomData,
        }
    }
    /// From a quaternion `[w, x, y, z]` (scalar first), normalised here.
    #[inline]
    pub fn from_wxyz(w: f64, x: f64, y: f64, z: f64) -> Self {
        Self::from_quaternion(UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)))
    }
    /// The unit quaternion.
    #[inline]
    pub const fn quaternion(&self) -> &UnitQuaternion<f64> {
        &self.q
    }
    /// The direction-cosine matrix (`v_B = C v_A`).
    #[inline]
    pub fn dcm(&self) -> Matrix3<f64> {
        self.q.to_rotation_matrix().into_inner()
    }
    /// The inverse rotation.
    #[inline]
    pub fn inverse(&self) -> Rot<B, A> {
        Rot::from_quaternion(self.q.inverse())
    }
    /// Angle of the rotation, rad, in [0, pi].
    #[inline]
    pub fn angle(&self) -> f64 {
        self.q.angle()
    }
}

/// Largest `max |C^T C - I|` that [`Rot::from_dcm`] accepts (rounding of a DCM computed in
/// `f64` is ~1e-15; a DCM printed to 9 figures is ~1e-9).
pub const DCM_ORTHONORMALITY_TOL: f64 = 1e-6;

impl<A, B> Rot<A, B> {
    /// The rotation of a direction-cosine matrix (`v_B = C v_A`), by Shepperd's method: of
    /// `4w^2 = 1 + tr C`, `4x^2 = 1 + 2C_00 - tr C`, `4y^2 = 1 + 2C_11 - tr C`,
    /// `4z^2 = 1 + 2C_22 - tr C` the largest is taken from the diagonal, and the other three
    /// components from the off-diagonal sums and differences divided by it, so no component
    /// is found by a square root of a small, cancelling number. Robust at every attitude,
    /// including 180 deg rotations and +-90 deg pitch. The result is normalised (scalar part
    /// made non-negative).
    ///
    /// ```text
    /// w = (C_21 - C_12)/(4x)   and the like, from the largest of |w|, |x|, |y|, |z|
    /// ```
    ///
    /// # Errors
    /// [`FrameError::NonFiniteMatrix`] for a NaN or infinite entry,
    /// [`FrameError::NotARotation`] when `max |C^T C - I|` exceeds
    /// [`DCM_ORTHONORMALITY_TOL`] or `det C < 0` (a reflection).
    pub fn from_dcm(c: &Matrix3<f64>) -> Result<Self, FrameError> {
        for col in 0..3 {
            for row in 0..3 {
                let value = c[(row, col)];
                if !value.is_finite() {
                    return Err(FrameError::NonFiniteMatrix { row, col, value });
                }
            }
        }
        let orthonormality_error = (c.transpose() * c - Matrix3::identity()).abs().max();
        let determinant = c.determinant();
        if orthonormality_error > DCM_ORTHONORMALITY_TOL || determinant < 0.0 {
            return Err(FrameError::NotARotation {
                orthonormality_error,
                tolerance: DCM_ORTHONORMALITY_TOL,
                determinant,
            });
        }
        let tr = c.trace();
        let d = [tr, c[(0, 0)], c[(1, 1)], c[(2, 2)]];
        let mut k = 0;
        for i in 1..4 {
            if d[i] > d[k] {
                k = i;
            }
        }
        // The largest of 4w^2 (= 1 + tr) and 4x^2, 4y^2, 4z^2 (= 1 + 2 C_ii - tr).
        let (w, x, y, z) = if k == 0 {
            let s = 2.0 * math::sqrt(1.0 + tr); // 4w
            (
                0.25 * s,
                (c[(2, 1)] - c[(1, 2)]) / s,
                (c[(0, 2)] - c[(2, 0)]) / s,
                (c[(1, 0)] - c[(0, 1)]) / s,
            )
        } else if k == 1 {
            let s = 2.0 * math::sqrt(1.0 + 2.0 * c[(0, 0)] - tr); // 4x
            (
                (c[(2, 1)] - c[(1, 2)]) / s,
                0.25 * s,
                (c[(0, 1)] + c[(1, 0)]) / s,
                (c[(0, 2)] + c[(2, 0)]) / s,
            )
        } else if k == 2 {
            let s = 2.0 * math::sqrt(1.0 + 2.0 * c[(1, 1)] - tr); // 4y
            (
                (c[(0, 2)] - c[(2, 0)]) / s,
                (c[(0, 1)] + c[(1, 0)]) / s,
                0.25 * s,
                (c[(1, 2)] + c[(2, 1)]) / s,
            )
        } else {
            let s = 2.0 * math::sqrt(1.0 + 2.0 * c[(2, 2)] - tr); // 4z
            (
                (c[(1, 0)] - c[(0, 1)]) / s,
                (c[(0, 2)] + c[(2, 0)]) / s,
                (c[(1, 2)] + c[(2, 1)]) / s,
                0.25 * s,
            )
        };
        let sign = if w < 0.0 { -1.0 } else { 1.0 };
        Ok(Self::from_wxyz(sign * w, sign * x, sign * y, sign * z))
    }
}

impl Rot<Body, Ned> {
    /// The attitude of 3-2-1 Euler angles.
    #[inline]
    pub fn from_euler(e: Euler321) -> Self {
        Self::from_quaternion(UnitQuaternion::from_euler_angles(
            e.roll_rad,
            e.pitch_rad,
            e.yaw_rad,
        ))
    }
    /// The 3-2-1 Euler angles of this attitude (see [`Euler321::from_dcm`] for gimbal lock).
    #[inline]
    pub fn to_euler(&self) -> Euler321 {
        Euler321::from_dcm(&self.dcm())
    }
}

impl Rot<Stability, Body> {
    /// Stability to body: rotation by alpha about y (thesis eqs 4.7-4.8).
    #[inline]
    pub fn from_alpha(alpha_rad: f64) -> Self {
        // x_b = x_s cos a - z_s sin a, z_b = x_s sin a + z_s cos a: a rotation by -alpha about y.
        Self::from_quaternion(UnitQuaternion::from_axis_angle(
            &Vector3::y_axis(),
            -alpha_rad,
        ))
    }
}

impl Rot<Wind, Body> {
    /// Wind to body for angle of attack and sideslip.
    #[inline]
    pub fn from_alpha_beta(alpha_rad: f64, beta_rad: f64) -> Self {
        let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -alpha_rad);
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), beta_rad);
        Self::from_quaternion(ry * rz)
    }
}

impl<A, B> Mul<Vec3<A>> for Rot<A, B> {
    type Output = Vec3<B>;
    #[inline]
    fn mul(self, v: Vec3<A>) -> Vec3<B> {
        Vec3::from_vector(self.q.transform_vector(v.vector()))
    }
}

impl<A, B, C> Mul<Rot<A, B>> for Rot<B, C> {
    type Output = Rot<A, C>;
    #[inline]
    fn mul(self, r: Rot<A, B>) -> Rot<A, C> {
        Rot::from_quaternion(self.q * r.q)
    }
}
