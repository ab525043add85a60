//! Typed frames: vectors that know their frame and rotations that only compose when the
//! frames agree.
//!
//! ```text
//! Ned:       x north, y east, z down (flat earth)
//! Body:      x forward along the duct axis, y right, z down
//! Stability: body rotated by -alpha about y   (thesis eqs 4.7-4.8)
//! Wind:      x along the air-relative velocity
//! Rot<From, To> * Vec3<From> -> Vec3<To>;   Rot<B, C> * Rot<A, B> -> Rot<A, C>
//! Euler 3-2-1 (yaw psi, pitch theta, roll phi):  C_nb = Rz(psi) Ry(theta) Rx(phi)
//! DCM -> quaternion: Rot::from_dcm (Shepperd, largest-diagonal branch; validated)
//! ```
//! Mixing frames does not compile:
//!
//! ```compile_fail
//! use mav_dynamics::frames::{Body, Ned, Vec3};
//! let a = Vec3::<Ned>::new(1.0, 0.0, 0.0);
//! let b = Vec3::<Body>::new(1.0, 0.0, 0.0);
//! let _ = a + b; // a NED vector plus a body vector: rejected
//! ```
//!
//! ```compile_fail
//! use mav_dynamics::frames::{Body, Ned, Rot, Vec3, Euler321};
//! let c_nb: Rot<Body, Ned> = Rot::from_euler(Euler321 { roll_rad: 0.1, pitch_rad: 0.2, yaw_rad: 0.3 });
//! let v = Vec3::<Ned>::new(1.0, 0.0, 0.0);
//! let _ = c_nb * v; // body->NED applied to a NED vector: rejected
//! ```

use core::fmt;
use core::marker::PhantomData;
use core::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::DynamicsError;

/// A coordinate frame (a zero-sized marker type).
pub trait Frame: Copy + Clone + fmt::Debug + PartialEq + 'static {
    /// The frame's name.
    const NAME: &'static str;
}

macro_rules! frame {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub struct $name;
        impl Frame for $name {
            const NAME: &'static str = stringify!($name);
        }
    };
}

frame!(
    /// North-east-down earth frame (flat earth).
    Ned
);
frame!(
    /// Body axes: x forward along the duct axis, y right, z down.
    Body
);
frame!(
    /// Stability axes: body axes rotated by alpha about y.
    Stability
);
frame!(
    /// Wind axes: x along the air-relative velocity.
    Wind
);

/// A 3-vector in frame `F`.
#[derive(Clone, Copy, PartialEq)]
pub struct Vec3<F> {
    v: Vector3<f64>,
    frame: PhantomData<F>,
}

impl<F: Frame> fmt::Debug for Vec3<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Vec3<{}>({}, {}, {})",
            F::NAME,
            self.v.x,
            self.v.y,
            self.v.z
        )
    }
}

impl<F> Default for Vec3<F> {
    fn default() -> Self {
        Self::zeros()
    }
}

impl<F> Vec3<F> {
    /// A vector from its components.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3 {
            v: Vector3::new(x, y, z),
            frame: PhantomData,
        }
    }
    /// The zero vector.
    pub const fn zeros() -> Self {
        Self::new(0.0, 0.0, 0.0)
    }
    /// Wraps a nalgebra vector whose components are in frame `F`.
    pub const fn from_vector(v: Vector3<f64>) -> Self {
        Vec3 {
            v,
            frame: PhantomData,
        }
    }
    /// The components as a nalgebra vector.
    pub const fn vector(&self) -> &Vector3<f64> {
        &self.v
    }
    /// First component.
    pub fn x(&self) -> f64 {
        self.v.x
    }
    /// Second component.
    pub fn y(&self) -> f64 {
        self.v.y
    }
    /// Third component.
    pub fn z(&self) -> f64 {
        self.v.z
    }
    /// Euclidean norm.
    pub fn norm(&self) -> f64 {
        self.v.norm()
    }
    /// Dot product (same frame only).
    pub fn dot(&self, o: &Self) -> f64 {
        self.v.dot(&o.v)
    }
    /// Cross product (same frame only).
    pub fn cross(&self, o: &Self) -> Self {
        Self::from_vector(self.v.cross(&o.v))
    }
}

impl Vec3<Ned> {
    /// North component.
    pub fn north(&self) -> f64 {
        self.v.x
    }
    /// East component.
    pub fn east(&self) -> f64 {
        self.v.y
    }
    /// Down component.
    pub fn down(&self) -> f64 {
        self.v.z
    }
}

impl Vec3<Body> {
    /// Forward component.
    pub fn forward(&self) -> f64 {
        self.v.x
    }
    /// Right component.
    pub fn right(&self) -> f64 {
        self.v.y
    }
    /// Down component.
    pub fn down(&self) -> f64 {
        self.v.z
    }
}

impl From<mav_aero::BodyVector> for Vec3<Body> {
    fn from(b: mav_aero::BodyVector) -> Self {
        Vec3::new(b.x, b.y, b.z)
    }
}

impl From<Vec3<Body>> for mav_aero::BodyVector {
    fn from(b: Vec3<Body>) -> Self {
        mav_aero::BodyVector::new(b.v.x, b.v.y, b.v.z)
    }
}

impl<F> Add for Vec3<F> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::from_vector(self.v + o.v)
    }
}
impl<F> AddAssign for Vec3<F> {
    fn add_assign(&mut self, o: Self) {
        self.v += o.v;
    }
}
impl<F> Sub for Vec3<F> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::from_vector(self.v - o.v)
    }
}
impl<F> Neg for Vec3<F> {
    type Output = Self;
    fn neg(self) -> Self {
        Self::from_vector(-self.v)
    }
}
impl<F> Mul<f64> for Vec3<F> {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Self::from_vector(self.v * k)
    }
}

/// Euler angles of the 3-2-1 (yaw, pitch, roll) sequence, rad.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Euler321 {
    /// Roll phi, rad.
    pub roll_rad: f64,
    /// Pitch theta, rad, in [-pi/2, pi/2].
    pub pitch_rad: f64,
    /// Yaw psi, rad, in (-pi, pi].
    pub yaw_rad: f64,
}

/// Below this distance of |sin(theta)| from 1 the attitude is treated as gimbal lock.
pub const GIMBAL_LOCK_EPS: f64 = 1e-9;

impl Euler321 {
    /// Euler angles of a direction-cosine matrix `C_nb` (body -> NED).
    ///
    /// At gimbal lock (pitch within [`GIMBAL_LOCK_EPS`] of +-90 deg) roll and yaw are not
    /// separable: roll is set to 0 and yaw carries their combination, so that the angles
    /// still give back the same rotation.
    pub fn from_dcm(c: &Matrix3<f64>) -> Self {
        let s = (-c[(2, 0)]).clamp(-1.0, 1.0);
        if 1.0 - s.abs() < GIMBAL_LOCK_EPS {
            // C = Rz(psi) Ry(+-90) Rx(0): C[0][1] = -sin(psi), C[1][1] = cos(psi)
            let yaw = (-c[(0, 1)]).atan2(c[(1, 1)]);
            Euler321 {
                roll_rad: 0.0,
                pitch_rad: s.asin(),
                yaw_rad: yaw,
            }
        } else {
            Euler321 {
                roll_rad: c[(2, 1)].atan2(c[(2, 2)]),
                pitch_rad: s.asin(),
                yaw_rad: c[(1, 0)].atan2(c[(0, 0)]),
            }
        }
    }

    /// The direction-cosine matrix `C_nb = Rz(psi) Ry(theta) Rx(phi)`.
    pub fn to_dcm(&self) -> Matrix3<f64> {
        let (sf, cf) = self.roll_rad.sin_cos();
        let (st, ct) = self.pitch_rad.sin_cos();
        let (sp, cp) = self.yaw_rad.sin_cos();
        Matrix3::new(
            ct * cp,
            sf * st * cp - cf * sp,
            cf * st * cp + sf * sp,
            ct * sp,
            sf * st * sp + cf * cp,
            cf * st * sp - sf * cp,
            -st,
            sf * ct,
            cf * ct,
        )
    }
}

/// A rotation taking vectors in frame `From` to frame `To` (a unit quaternion inside).
#[derive(Clone, Copy, PartialEq)]
pub struct Rot<From, To> {
    q: UnitQuaternion<f64>,
    frames: PhantomData<(From, To)>,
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
    pub fn identity() -> Self {
        Self::from_quaternion(UnitQuaternion::identity())
    }
    /// From a unit quaternion that maps `A` components to `B` components.
    pub const fn from_quaternion(q: UnitQuaternion<f64>) -> Self {
        Rot {
            q,
            frames: PhantomData,
        }
    }
    /// From a quaternion `[w, x, y, z]` (scalar first), normalised here.
    pub fn from_wxyz(w: f64, x: f64, y: f64, z: f64) -> Self {
        Self::from_quaternion(UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)))
    }
    /// The unit quaternion.
    pub const fn quaternion(&self) -> &UnitQuaternion<f64> {
        &self.q
    }
    /// The direction-cosine matrix (`v_B = C v_A`).
    pub fn dcm(&self) -> Matrix3<f64> {
        self.q.to_rotation_matrix().into_inner()
    }
    /// The inverse rotation.
    pub fn inverse(&self) -> Rot<B, A> {
        Rot::from_quaternion(self.q.inverse())
    }
    /// Angle of the rotation, rad, in [0, pi].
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
    /// [`DynamicsError::NonFiniteMatrix`] for a NaN or infinite entry,
    /// [`DynamicsError::NotARotation`] when `max |C^T C - I|` exceeds
    /// [`DCM_ORTHONORMALITY_TOL`] or `det C < 0` (a reflection).
    pub fn from_dcm(c: &Matrix3<f64>) -> Result<Self, DynamicsError> {
        for col in 0..3 {
            for row in 0..3 {
                let value = c[(row, col)];
                if !value.is_finite() {
                    return Err(DynamicsError::NonFiniteMatrix { row, col, value });
                }
            }
        }
        let orthonormality_error = (c.transpose() * c - Matrix3::identity()).abs().max();
        let determinant = c.determinant();
        if orthonormality_error > DCM_ORTHONORMALITY_TOL || determinant < 0.0 {
            return Err(DynamicsError::NotARotation {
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
            let s = 2.0 * (1.0 + tr).sqrt(); // 4w
            (
                0.25 * s,
                (c[(2, 1)] - c[(1, 2)]) / s,
                (c[(0, 2)] - c[(2, 0)]) / s,
                (c[(1, 0)] - c[(0, 1)]) / s,
            )
        } else if k == 1 {
            let s = 2.0 * (1.0 + 2.0 * c[(0, 0)] - tr).sqrt(); // 4x
            (
                (c[(2, 1)] - c[(1, 2)]) / s,
                0.25 * s,
                (c[(0, 1)] + c[(1, 0)]) / s,
                (c[(0, 2)] + c[(2, 0)]) / s,
            )
        } else if k == 2 {
            let s = 2.0 * (1.0 + 2.0 * c[(1, 1)] - tr).sqrt(); // 4y
            (
                (c[(0, 2)] - c[(2, 0)]) / s,
                (c[(0, 1)] + c[(1, 0)]) / s,
                0.25 * s,
                (c[(1, 2)] + c[(2, 1)]) / s,
            )
        } else {
            let s = 2.0 * (1.0 + 2.0 * c[(2, 2)] - tr).sqrt(); // 4z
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
    pub fn from_euler(e: Euler321) -> Self {
        Self::from_quaternion(UnitQuaternion::from_euler_angles(
            e.roll_rad,
            e.pitch_rad,
            e.yaw_rad,
        ))
    }
    /// The 3-2-1 Euler angles of this attitude (see [`Euler321::from_dcm`] for gimbal lock).
    pub fn to_euler(&self) -> Euler321 {
        Euler321::from_dcm(&self.dcm())
    }
}

impl Rot<Stability, Body> {
    /// Stability to body: rotation by alpha about y (thesis eqs 4.7-4.8).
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
    pub fn from_alpha_beta(alpha_rad: f64, beta_rad: f64) -> Self {
        let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -alpha_rad);
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), beta_rad);
        Self::from_quaternion(ry * rz)
    }
}

impl<A, B> Mul<Vec3<A>> for Rot<A, B> {
    type Output = Vec3<B>;
    fn mul(self, v: Vec3<A>) -> Vec3<B> {
        Vec3::from_vector(self.q.transform_vector(&v.v))
    }
}

impl<A, B, C> Mul<Rot<A, B>> for Rot<B, C> {
    type Output = Rot<A, C>;
    fn mul(self, r: Rot<A, B>) -> Rot<A, C> {
        Rot::from_quaternion(self.q * r.q)
    }
}
