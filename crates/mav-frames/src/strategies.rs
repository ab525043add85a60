//! proptest strategies for the frames (feature `proptest`): shared by the property tests of
//! this crate and of the crates that use it.

use proptest::prelude::*;

use crate::Euler321;

/// 3-2-1 Euler angles over the whole attitude range, with the pitch drawn near and at gimbal
/// lock (±90 deg, and 1e-7 rad away from it) as often as anywhere else.
pub fn euler321() -> impl Strategy<Value = Euler321> {
    let near_lock = prop_oneof![
        -1.5..1.5f64,
        Just(core::f64::consts::FRAC_PI_2 - 1e-7),
        Just(-core::f64::consts::FRAC_PI_2 + 1e-7),
        Just(core::f64::consts::FRAC_PI_2),
        Just(-core::f64::consts::FRAC_PI_2),
    ];
    (-3.1..3.1f64, near_lock, -3.1..3.1f64).prop_map(|(r, p, y)| Euler321 {
        roll_rad: r,
        pitch_rad: p,
        yaw_rad: y,
    })
}
