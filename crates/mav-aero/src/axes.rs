//! Body-axis vectors and wrenches.
//!
//! ```text
//! body axes: x forward along the duct (thrust) axis, y right, z down
//! stability axes: body axes rotated by -alpha about y   x_b = x_s cos a - z_s sin a
//!                                                       z_b = x_s sin a + z_s cos a
//! wind axes: x along the air-relative velocity          v_b = V [cos a cos b, sin b, sin a cos b]
//! ```
//! `mav-aero` works in these axes only; the typed frames (`Vec3<Body>`, `Rot<From, To>`) live in
//! `mav-dynamics`, which converts a [`BodyVector`] with `From`.

use core::ops::{Add, AddAssign, Mul, Neg, Sub};

use serde::{Deserialize, Serialize};

/// A vector in body axes (x forward, y right, z down), in the unit of the field that holds it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BodyVector {
    /// Forward component.
    pub x: f64,
    /// Right component.
    pub y: f64,
    /// Down component.
    pub z: f64,
}

impl BodyVector {
    /// The zero vector.
    pub const ZERO: BodyVector = BodyVector {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };

    /// A vector from its components.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        BodyVector { x, y, z }
    }

    /// Euclidean norm.
    pub fn norm(&self) -> f64 {
        (self.x * self.x + self.y * self.y + self.z * self.z).sqrt()
    }

    /// Components as an array `[x, y, z]`.
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }

    /// Whether all components are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

impl Add for BodyVector {
    type Output = BodyVector;
    fn add(self, o: BodyVector) -> BodyVector {
        BodyVector::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl AddAssign for BodyVector {
    fn add_assign(&mut self, o: BodyVector) {
        *self = *self + o;
    }
}

impl Sub for BodyVector {
    type Output = BodyVector;
    fn sub(self, o: BodyVector) -> BodyVector {
        BodyVector::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl Neg for BodyVector {
    type Output = BodyVector;
    fn neg(self) -> BodyVector {
        BodyVector::new(-self.x, -self.y, -self.z)
    }
}

impl Mul<f64> for BodyVector {
    type Output = BodyVector;
    fn mul(self, k: f64) -> BodyVector {
        BodyVector::new(self.x * k, self.y * k, self.z * k)
    }
}

/// A force and a moment about the centre of gravity, both in body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wrench {
    /// Force, N.
    pub force_n: BodyVector,
    /// Moment about the centre of gravity, N m (x roll, y pitch, z yaw; right-hand rule).
    pub moment_nm: BodyVector,
}

impl Wrench {
    /// No force, no moment.
    pub const ZERO: Wrench = Wrench {
        force_n: BodyVector::ZERO,
        moment_nm: BodyVector::ZERO,
    };
}

impl Add for Wrench {
    type Output = Wrench;
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force_n: self.force_n + o.force_n,
            moment_nm: self.moment_nm + o.moment_nm,
        }
    }
}

impl AddAssign for Wrench {
    fn add_assign(&mut self, o: Wrench) {
        *self = *self + o;
    }
}

/// Wind-axis (drag, side, lift) components to body axes:
/// `F_b = C_bw [-D, C, -L]^T` with `C_bw = R_y(alpha)^T R_z(-beta)^T`, i.e.
///
/// ```text
/// C_bw = [ ca cb   -ca sb   -sa ]
///        [ sb       cb       0  ]
///        [ sa cb   -sa sb    ca ]
/// ```
/// The argument is the wind-axis vector `[x_w, y_w, z_w]` and the sines/cosines of alpha and beta.
#[inline]
pub fn wind_to_body(w: BodyVector, (sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> BodyVector {
    BodyVector::new(
        ca * cb * w.x - ca * sb * w.y - sa * w.z,
        sb * w.x + cb * w.y,
        sa * cb * w.x - sa * sb * w.y + ca * w.z,
    )
}

/// Body axes to wind axes, the transpose of [`wind_to_body`].
#[inline]
pub fn body_to_wind(b: BodyVector, (sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> BodyVector {
    BodyVector::new(
        ca * cb * b.x + sb * b.y + sa * cb * b.z,
        -ca * sb * b.x + cb * b.y - sa * sb * b.z,
        -sa * b.x + ca * b.z,
    )
}

/// Stability axes to body axes (rotation by alpha about y, thesis eqs 4.7-4.8):
/// `x_b = x_s cos a - z_s sin a`, `z_b = x_s sin a + z_s cos a`.
#[inline]
pub fn stability_to_body(s: BodyVector, (sa, ca): (f64, f64)) -> BodyVector {
    BodyVector::new(s.x * ca - s.z * sa, s.y, s.x * sa + s.z * ca)
}

/// Body axes to stability axes, the inverse of [`stability_to_body`].
#[inline]
pub fn body_to_stability(b: BodyVector, (sa, ca): (f64, f64)) -> BodyVector {
    BodyVector::new(b.x * ca + b.z * sa, b.y, -b.x * sa + b.z * ca)
}
