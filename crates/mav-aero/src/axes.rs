//! Body-axis wrenches and the axis changes of the build-up.
//!
//! ```text
//! body axes: x forward along the duct (thrust) axis, y right, z down
//! stability axes: body axes rotated by -alpha about y   x_b = x_s cos a - z_s sin a
//!                                                       z_b = x_s sin a + z_s cos a
//! wind axes: x along the air-relative velocity          v_b = V [cos a cos b, sin b, sin a cos b]
//! ```
//! The vectors are `mav_frames`'s typed ones: [`Vec3<Body>`], [`Vec3<Stability>`],
//! [`Vec3<Wind>`]. The rotations here take the sines and cosines of alpha and beta (the
//! build-up has them without trigonometry) and are written out component by component; the
//! quaternion rotations of `mav_frames::Rot` are the same maps.

use core::ops::{Add, AddAssign};

use mav_frames::{Body, Stability, Vec3, Wind};
use serde::{Deserialize, Serialize};

/// A force and a moment about the centre of gravity, both in body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wrench {
    /// Force, N.
    pub force_n: Vec3<Body>,
    /// Moment about the centre of gravity, N m (x roll, y pitch, z yaw; right-hand rule).
    pub moment_nm: Vec3<Body>,
}

impl Wrench {
    /// No force, no moment.
    pub const ZERO: Wrench = Wrench {
        force_n: Vec3::ZERO,
        moment_nm: Vec3::ZERO,
    };
}

impl Add for Wrench {
    type Output = Wrench;
    // `#[inline]`: dependents inline `evaluate` and with it `Breakdown::total`; a `Vec3` sum is
    // no longer the leaf that rustc makes cross-crate inlinable on its own.
    #[inline]
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force_n: self.force_n + o.force_n,
            moment_nm: self.moment_nm + o.moment_nm,
        }
    }
}

impl AddAssign for Wrench {
    #[inline]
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
/// The arguments are the wind-axis vector and the sines and cosines of alpha and beta.
#[inline]
pub fn wind_to_body(w: Vec3<Wind>, (sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> Vec3<Body> {
    let (x, y, z) = (w.x(), w.y(), w.z());
    Vec3::new(
        ca * cb * x - ca * sb * y - sa * z,
        sb * x + cb * y,
        sa * cb * x - sa * sb * y + ca * z,
    )
}

/// Body axes to wind axes, the transpose of [`wind_to_body`].
#[inline]
pub fn body_to_wind(b: Vec3<Body>, (sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> Vec3<Wind> {
    let (x, y, z) = (b.x(), b.y(), b.z());
    Vec3::new(
        ca * cb * x + sb * y + sa * cb * z,
        -ca * sb * x + cb * y - sa * sb * z,
        -sa * x + ca * z,
    )
}

/// Stability axes to body axes (rotation by alpha about y, thesis eqs 4.7-4.8):
/// `x_b = x_s cos a - z_s sin a`, `z_b = x_s sin a + z_s cos a`.
#[inline]
pub fn stability_to_body(s: Vec3<Stability>, (sa, ca): (f64, f64)) -> Vec3<Body> {
    let (x, y, z) = (s.x(), s.y(), s.z());
    Vec3::new(x * ca - z * sa, y, x * sa + z * ca)
}

/// Body axes to stability axes, the inverse of [`stability_to_body`].
#[inline]
pub fn body_to_stability(b: Vec3<Body>, (sa, ca): (f64, f64)) -> Vec3<Stability> {
    let (x, y, z) = (b.x(), b.y(), b.z());
    Vec3::new(x * ca + z * sa, y, -x * sa + z * ca)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wrench serialises as it did when its vectors were `BodyVector { x, y, z }`: tables
    /// of `x`, `y`, `z` (the frame is the type's, not the data's), and reads back the same.
    #[test]
    fn regress_wrench_serialises_as_xyz_tables() {
        let w = Wrench {
            force_n: Vec3::new(1.5, -2.0, 0.25),
            moment_nm: Vec3::new(0.0, 0.125, -3.0),
        };
        let text = toml::to_string(&w).unwrap();
        assert_eq!(
            text,
            "[force_n]\nx = 1.5\ny = -2.0\nz = 0.25\n\n[moment_nm]\nx = 0.0\ny = 0.125\nz = -3.0\n"
        );
        assert_eq!(toml::from_str::<Wrench>(&text).unwrap(), w);
    }
}
