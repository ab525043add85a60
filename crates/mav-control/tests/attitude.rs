//! The tilt-safe attitude controller (crate::attitude): its error against rotations worked
//! by hand, at the tail-sitter's 90 deg pitch where Euler angles fail, and a rigid body it
//! brings back from any attitude.

use mav_control::{AttitudeController, AttitudeGains, ControlError, Limits};
use mav_frames::{Body, Ned, Rot};
use nalgebra::{UnitQuaternion, Vector3};
use proptest::prelude::*;

fn rot(q: UnitQuaternion<f64>) -> Rot<Body, Ned> {
    Rot::from_quaternion(q)
}

/// Hover on the tail: nose up (body x up), belly north.
fn hover() -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0)
}

/// A reference rotated from the attitude by `phi` about a body axis gives the error
/// `2 sin(phi / 2)` along that axis, whatever the attitude, at 90 deg pitch too (where a roll
/// and a yaw of the Euler angles are the same motion and their errors undefined).
#[test]
fn analytic_error_of_a_rotation_about_a_body_axis() {
    for base in [
        UnitQuaternion::identity(),
        hover(),
        UnitQuaternion::from_euler_angles(0.3, 1.2, -2.0),
    ] {
        for (k, axis) in [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()]
            .into_iter()
            .enumerate()
        {
            for phi in [0.01, 0.5, -1.0, 3.0] {
                let reference = base * UnitQuaternion::from_axis_angle(&axis, phi);
                let e = AttitudeController::error(&rot(base), &rot(reference));
                let want = 2.0 * (phi / 2.0).sin();
                for (j, ej) in e.iter().enumerate() {
                    let w = if j == k { want } else { 0.0 };
                    // rounding of two quaternion products
                    assert!((ej - w).abs() < 1e-12, "axis {k}, phi {phi}: {e:?}");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The error is the shorter rotation: its norm is 2 sin(phi/2) with phi the angle
    /// between the attitudes (in [0, pi]), and the attitude turned by the rotation vector
    /// `e` scaled back to the angle lands on the reference.
    #[test]
    fn prop_error_is_the_shorter_rotation(
        a in prop::array::uniform4(-1.0..1.0f64), b in prop::array::uniform4(-1.0..1.0f64)
    ) {
        let qa = nalgebra::Quaternion::new(a[0], a[1], a[2], a[3]);
        let qb = nalgebra::Quaternion::new(b[0], b[1], b[2], b[3]);
        prop_assume!(qa.norm() > 0.1 && qb.norm() > 0.1);
        let (qa, qb) = (UnitQuaternion::from_quaternion(qa), UnitQuaternion::from_quaternion(qb));
        let e = AttitudeController::error(&rot(qa), &rot(qb));
        let phi = qa.angle_to(&qb);
        let n = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        prop_assert!((n - 2.0 * (phi / 2.0).sin()).abs() < 1e-12, "{n} {phi}");
        if n > 1e-6 {
            let axis = nalgebra::Unit::new_normalize(Vector3::new(e[0], e[1], e[2]));
            let turned = qa * UnitQuaternion::from_axis_angle(&axis, phi);
            prop_assert!(turned.angle_to(&qb) < 1e-9);
        }
    }
}

/// A rigid body with the thesis MAV's inertias (the preset's, inferred from thesis Table 4.3
/// and App. C1.1: 0.00154, 0.0044, 0.00569 kg m², Ixz = 0) and the controller's moment applied exactly: from attitudes
/// 0.5 to 3 rad away from hover, through the 90 deg pitch the Euler loops cannot cross,
/// it comes back within 1e-3 rad in 10 s, never turning faster than the rate limit allows
/// (plus the overshoot of a first-order rate loop).
#[test]
fn req_rigid_body_returns_to_hover_from_any_attitude() {
    let j = [0.00154, 0.0044, 0.00569];
    let gains = AttitudeGains::uniform(20.0, 4.0, 2.0).unwrap();
    let c = AttitudeController::new(gains, j).unwrap();
    let reference = hover();
    for (axis, angle) in [
        (Vector3::new(1.0, 0.0, 0.0), 3.0),
        (Vector3::new(0.0, 1.0, 0.0), 2.0),
        (Vector3::new(1.0, -1.0, 0.5), 1.5),
        (Vector3::new(0.0, 0.3, -1.0), 0.5),
    ] {
        let mut q = reference
            * UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let mut w = [0.0f64; 3];
        let dt = 1e-3;
        let mut fastest = 0.0f64;
        for _ in 0..10_000 {
            let m = c.moment(&rot(q), &rot(reference), w);
            // Euler's equations with the exact moment: J w' = M − w × J w
            let h = [j[0] * w[0], j[1] * w[1], j[2] * w[2]];
            let gyro = [
                w[1] * h[2] - w[2] * h[1],
                w[2] * h[0] - w[0] * h[2],
                w[0] * h[1] - w[1] * h[0],
            ];
            for k in 0..3 {
                w[k] += dt * (m[k] - gyro[k]) / j[k];
            }
            q *= UnitQuaternion::from_scaled_axis(Vector3::new(w[0], w[1], w[2]) * dt);
            fastest = fastest.max(w.iter().fold(0.0f64, |a, x| a.max(x.abs())));
        }
        let left = q.angle_to(&reference);
        assert!(
            left < 1e-3,
            "from {angle} rad about {axis:?}: {left} rad left"
        );
        assert!(fastest < 2.0 * 1.1, "{fastest} rad/s");
    }
}

/// The allocation divides each axis's moment by its surface's control power and clamps;
/// a surface with no authority (a hover without thrust) is an error naming it, not a NaN.
#[test]
fn analytic_allocation_and_its_bad_input() {
    let lim = Limits::new(-0.8, 0.8).unwrap();
    let s = AttitudeController::surfaces([0.01, -0.02, 1.0], [0.05, -0.1, 0.2], [lim; 3]).unwrap();
    assert!((s.delta_s_rad - 0.2).abs() < 1e-15);
    assert!((s.delta_ht_rad - 0.2).abs() < 1e-15);
    assert_eq!(s.delta_vt_rad, 0.8);
    assert!(matches!(
        AttitudeController::surfaces([0.0; 3], [0.05, 0.0, 0.2], [lim; 3]),
        Err(ControlError::NotPositive {
            name: "horizontal-tail control power",
            ..
        })
    ));
    assert!(AttitudeController::surfaces([0.0; 3], [f64::NAN, 1.0, 1.0], [lim; 3]).is_err());
    assert!(matches!(
        AttitudeGains::uniform(0.0, 4.0, 2.0),
        Err(ControlError::NotPositive { .. })
    ));
    let g = AttitudeGains::uniform(20.0, 4.0, 2.0).unwrap();
    assert!(AttitudeController::new(g, [0.0025, -1.0, 0.009]).is_err());
    // a non-finite rate: no demand (the caller holds the surfaces)
    let c = AttitudeController::new(g, [0.0025, 0.0094, 0.009]).unwrap();
    let q = rot(hover());
    assert_eq!(c.moment(&q, &q, [f64::NAN, 0.0, 0.0]), [0.0; 3]);
}

/// Hover position hold worked by hand: no error, no lean; a position error north asks
/// `k_p e` of acceleration and leans the thrust (body x) north by `atan(a / g)`, the shortest
/// way from the hover attitude (the belly's heading kept: no turn about the thrust); the lean
/// never passes the tilt limit.
#[test]
fn analytic_hover_hold_leans_the_thrust_towards_the_demand() {
    use mav_control::HoverHold;
    use mav_frames::Vec3;
    let g = 9.80665;
    let h = HoverHold::second_order(0.8, 0.9, 0.3).unwrap();
    let q = rot(hover());
    let (r, a) = h.reference(&q, [0.0, 0.0], [0.0, 0.0], g);
    assert_eq!(a, [0.0, 0.0]);
    assert!(r.quaternion().angle_to(q.quaternion()) < 1e-15);
    // 1 m north: a = 0.64 m/s² north
    let (r, a) = h.reference(&q, [1.0, 0.0], [0.0, 0.0], g);
    assert!((a[0] - 0.64).abs() < 1e-12 && a[1] == 0.0, "{a:?}");
    let x = r * Vec3::<Body>::new(1.0, 0.0, 0.0);
    let lean = (x.north()).atan2(-x.down());
    assert!((lean - (0.64f64 / g).atan()).abs() < 1e-12, "{lean}");
    assert!(x.east().abs() < 1e-12);
    // the belly (body z) still faces the hover's way, leaned with the thrust
    let z0 = q * Vec3::<Body>::new(0.0, 0.0, 1.0);
    let z = r * Vec3::<Body>::new(0.0, 0.0, 1.0);
    assert!((z.east() - z0.east()).abs() < 1e-12);
    // a large error: the lean stops at the limit
    let (r, a) = h.reference(&q, [100.0, -100.0], [0.0, 0.0], g);
    let x = r * Vec3::<Body>::new(1.0, 0.0, 0.0);
    let lean = (x.north().hypot(x.east())).atan2(-x.down());
    assert!((lean - 0.3).abs() < 1e-12, "{lean} {a:?}");
    // bad data
    assert!(HoverHold::second_order(0.8, 0.9, 1.6).is_err());
    assert!(HoverHold::second_order(-0.8, 0.9, 0.3).is_err());
    assert_eq!(h.acceleration([f64::NAN, 0.0], [0.0, 0.0], g), [0.0, 0.0]);
}
