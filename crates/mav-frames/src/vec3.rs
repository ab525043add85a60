//! Vectors that know their frame.

use core::fmt;
use core::marker::PhantomData;
use core::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::Vector3;

use crate::frame::{Body, Frame, Ned};

/// A 3-vector in frame `F`, in the unit of the field that holds it: the same layout as a
/// `nalgebra::Vector3<f64>` (`[x, y, z]`, `repr(transparent)`), with the frame as a
/// zero-sized type parameter.
///
/// Arithmetic is component by component (`a + b = [a.x + b.x, a.y + b.y, a.z + b.z]`), only
/// between vectors of the same frame; a rotation [`Rot<F, G>`](crate::Rot) takes it to
/// another frame.
#[repr(transparent)]
pub struct Vec3<F> {
    v: Vector3<f64>,
    frame: PhantomData<F>,
}

// By hand: a derive would ask `F: Clone + Copy + PartialEq` of the marker.
impl<F> Clone for Vec3<F> {
    #[inline]
    fn clone(&self) -> Self {
        *self
    }
}
impl<F> Copy for Vec3<F> {}
impl<F> PartialEq for Vec3<F> {
    #[inline]
    fn eq(&self, o: &Self) -> bool {
        self.v == o.v
    }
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
    #[inline]
    fn default() -> Self {
        Self::ZERO
    }
}

impl<F> Vec3<F> {
    /// The zero vector.
    pub const ZERO: Self = Self::new(0.0, 0.0, 0.0);

    /// A vector from its components.
    #[inline]
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3 {
            v: Vector3::new(x, y, z),
            frame: PhantomData,
        }
    }
    /// The zero vector.
    #[inline]
    pub const fn zeros() -> Self {
        Self::ZERO
    }
    /// Wraps a nalgebra vector whose components are in frame `F`.
    #[inline]
    pub const fn from_vector(v: Vector3<f64>) -> Self {
        Vec3 {
            v,
            frame: PhantomData,
        }
    }
    /// The components as a nalgebra vector.
    #[inline]
    pub const fn vector(&self) -> &Vector3<f64> {
        &self.v
    }
    /// The components as an array `[x, y, z]`.
    #[inline]
    pub fn to_array(&self) -> [f64; 3] {
        [self.v.x, self.v.y, self.v.z]
    }
    /// First component.
    #[inline]
    pub fn x(&self) -> f64 {
        self.v.x
    }
    /// Second component.
    #[inline]
    pub fn y(&self) -> f64 {
        self.v.y
    }
    /// Third component.
    #[inline]
    pub fn z(&self) -> f64 {
        self.v.z
    }
    /// Euclidean norm.
    #[inline]
    pub fn norm(&self) -> f64 {
        self.v.norm()
    }
    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.v.x.is_finite() && self.v.y.is_finite() && self.v.z.is_finite()
    }
    /// Dot product (same frame only).
    #[inline]
    pub fn dot(&self, o: &Self) -> f64 {
        self.v.dot(&o.v)
    }
    /// Cross product (same frame only).
    #[inline]
    pub fn cross(&self, o: &Self) -> Self {
        Self::from_vector(self.v.cross(&o.v))
    }
}

impl Vec3<Ned> {
    /// North component.
    #[inline]
    pub fn north(&self) -> f64 {
        self.v.x
    }
    /// East component.
    #[inline]
    pub fn east(&self) -> f64 {
        self.v.y
    }
    /// Down component.
    #[inline]
    pub fn down(&self) -> f64 {
        self.v.z
    }
}

impl Vec3<Body> {
    /// Forward component.
    #[inline]
    pub fn forward(&self) -> f64 {
        self.v.x
    }
    /// Right component.
    #[inline]
    pub fn right(&self) -> f64 {
        self.v.y
    }
    /// Down component.
    #[inline]
    pub fn down(&self) -> f64 {
        self.v.z
    }
}

impl<F> Add for Vec3<F> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.v.x + o.v.x, self.v.y + o.v.y, self.v.z + o.v.z)
    }
}
impl<F> AddAssign for Vec3<F> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<F> Sub for Vec3<F> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.v.x - o.v.x, self.v.y - o.v.y, self.v.z - o.v.z)
    }
}
impl<F> Neg for Vec3<F> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.v.x, -self.v.y, -self.v.z)
    }
}
impl<F> Mul<f64> for Vec3<F> {
    type Output = Self;
    #[inline]
    fn mul(self, k: f64) -> Self {
        Self::new(self.v.x * k, self.v.y * k, self.v.z * k)
    }
}

#[cfg(feature = "serde")]
mod serde_impl {
    //! `Vec3<F>` as `{ x, y, z }` (the frame is the type's, not the data's).

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::Vec3;

    #[derive(Serialize, Deserialize)]
    #[serde(rename = "Vec3")]
    struct Xyz {
        x: f64,
        y: f64,
        z: f64,
    }

    impl<F> Serialize for Vec3<F> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let [x, y, z] = self.to_array();
            Xyz { x, y, z }.serialize(s)
        }
    }

    impl<'de, F> Deserialize<'de> for Vec3<F> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            Xyz::deserialize(d).map(|Xyz { x, y, z }| Vec3::new(x, y, z))
        }
    }
}
