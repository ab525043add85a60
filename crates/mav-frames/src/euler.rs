//! Euler angles of the 3-2-1 sequence.

use nalgebra::Matrix3;

use crate::math;

/// Euler angles of the 3-2-1 (yaw, pitch, roll) sequence, rad:
/// `C_nb = Rz(psi) Ry(theta) Rx(phi)` (body -> NED).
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
        if 1.0 - math::abs(s) < GIMBAL_LOCK_EPS {
            // C = Rz(psi) Ry(+-90) Rx(0): C[0][1] = -sin(psi), C[1][1] = cos(psi)
            let yaw = math::atan2(-c[(0, 1)], c[(1, 1)]);
            Euler321 {
                roll_rad: 0.0,
                pitch_rad: math::asin(s),
                yaw_rad: yaw,
            }
        } else {
            Euler321 {
                roll_rad: math::atan2(c[(2, 1)], c[(2, 2)]),
                pitch_rad: math::asin(s),
                yaw_rad: math::atan2(c[(1, 0)], c[(0, 0)]),
            }
        }
    }

    /// The direction-cosine matrix `C_nb = Rz(psi) Ry(theta) Rx(phi)`.
    pub fn to_dcm(&self) -> Matrix3<f64> {
        let (sf, cf) = math::sin_cos(self.roll_rad);
        let (st, ct) = math::sin_cos(self.pitch_rad);
        let (sp, cp) = math::sin_cos(self.yaw_rad);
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
