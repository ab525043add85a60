//! Round trips and validation of the typed frames: Euler <-> quaternion <-> DCM, frame
//! A -> B -> A, and what `Rot::from_dcm` refuses.

use mav_frames::{Body, DCM_ORTHONORMALITY_TOL, Euler321, FrameError, Ned, Rot, Vec3};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

/// `Rot::from_dcm` refuses what is not a rotation, with the numbers: a NaN entry (its row,
/// column and value), a matrix scaled by 1.01 (`max |C^T C - I| = 1.01^2 - 1 = 0.0201`), a
/// reflection (`det = -1`); it accepts rounding-level noise and the 180 deg rotations.
#[test]
fn bad_input_dcm_to_quaternion_and_its_edge_cases() {
    let mut c = Matrix3::identity();
    c[(1, 2)] = f64::NAN;
    assert!(matches!(
        Rot::<Body, Ned>::from_dcm(&c),
        Err(FrameError::NonFiniteMatrix { row: 1, col: 2, value }) if value.is_nan()
    ));
    let c = Euler321 {
        roll_rad: 0.3,
        pitch_rad: -0.4,
        yaw_rad: 2.0,
    }
    .to_dcm()
        * 1.01;
    match Rot::<Body, Ned>::from_dcm(&c) {
        Err(FrameError::NotARotation {
            orthonormality_error,
            tolerance,
            determinant,
        }) => {
            assert!(
                (orthonormality_error - 0.0201).abs() < 1e-12,
                "{orthonormality_error}"
            );
            assert_eq!(tolerance, DCM_ORTHONORMALITY_TOL);
            assert!((determinant - 1.01f64.powi(3)).abs() < 1e-12);
        }
        other => panic!("expected NotARotation, got {other:?}"),
    }
    let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    assert!(matches!(
        Rot::<Body, Ned>::from_dcm(&mirror),
        Err(FrameError::NotARotation { determinant, .. }) if determinant == -1.0
    ));
    // Rounding-level noise passes (and is normalised away).
    let noisy = Euler321 {
        roll_rad: 0.1,
        pitch_rad: 0.2,
        yaw_rad: 0.3,
    }
    .to_dcm()
        + Matrix3::from_element(1e-12);
    assert!(Rot::<Body, Ned>::from_dcm(&noisy).is_ok());
    // 180 deg about each axis: w = 0 exactly, the branch on the largest diagonal finds the axis.
    for (axis, d) in [
        (0, [1.0, -1.0, -1.0]),
        (1, [-1.0, 1.0, -1.0]),
        (2, [-1.0, -1.0, 1.0]),
    ] {
        let r = Rot::<Body, Ned>::from_dcm(&Matrix3::from_diagonal(&Vector3::from(d))).unwrap();
        let q = r.quaternion().quaternion().coords; // [x, y, z, w]
        assert!(
            (q[axis].abs() - 1.0).abs() < 1e-15 && q[3].abs() < 1e-15,
            "{r:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Property tests.

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Euler -> quaternion -> DCM -> Euler gives the same rotation (at gimbal lock the angles
    /// are not unique, the rotation is), and the same angles away from it.
    #[test]
    fn prop_euler_quaternion_dcm_round_trip(e in mav_frames::strategies::euler321()) {
        let q: Rot<Body, Ned> = Rot::from_euler(e);
        prop_assert!((q.dcm() - e.to_dcm()).norm() < 1e-12);
        let back = q.to_euler();
        let q2: Rot<Body, Ned> = Rot::from_euler(back);
        prop_assert!((q.inverse() * q2).angle() < 1e-6, "{e:?} -> {back:?}");
        if (core::f64::consts::FRAC_PI_2 - e.pitch_rad.abs()) > 1e-3 {
            prop_assert!((back.roll_rad - e.roll_rad).abs() < 1e-9);
            prop_assert!((back.pitch_rad - e.pitch_rad).abs() < 1e-9);
            prop_assert!((back.yaw_rad - e.yaw_rad).abs() < 1e-9);
        }
        // DCM -> quaternion (Shepperd): the same rotation as Euler -> quaternion, to rounding,
        // also at +-90 deg pitch; and back to the same DCM and Euler angles.
        let from_dcm: Rot<Body, Ned> = Rot::from_dcm(&e.to_dcm()).unwrap();
        prop_assert!((q.inverse() * from_dcm).angle() < 1e-12, "{e:?}: {from_dcm:?} vs {q:?}");
        prop_assert!((from_dcm.dcm() - e.to_dcm()).norm() < 1e-12);
        prop_assert!((from_dcm.quaternion().norm() - 1.0).abs() < 1e-15);
        prop_assert!(from_dcm.quaternion().w >= 0.0);
        let back2 = Euler321::from_dcm(&from_dcm.dcm());
        let q3: Rot<Body, Ned> = Rot::from_euler(back2);
        prop_assert!((q.inverse() * q3).angle() < 1e-6, "{e:?} -> {back2:?}");
    }

    /// Quaternion -> DCM -> quaternion for any attitude, including rotations of nearly 180 deg
    /// (w ~ 0, where a trace-only formula divides by ~0 and Shepperd's branch on the largest
    /// diagonal element is needed): the same rotation (q or -q) to rounding.
    #[test]
    fn prop_quaternion_dcm_quaternion_round_trip(w in prop_oneof![-1.0..1.0f64, Just(0.0), Just(1e-9)],
                                            x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64) {
        prop_assume!(w * w + x * x + y * y + z * z > 1e-3);
        let r: Rot<Body, Ned> = Rot::from_wxyz(w, x, y, z);
        let back: Rot<Body, Ned> = Rot::from_dcm(&r.dcm()).unwrap();
        prop_assert!((r.inverse() * back).angle() < 1e-12, "{r:?} -> {back:?}");
        let (a, b) = (r.quaternion().quaternion().coords, back.quaternion().quaternion().coords);
        prop_assert!((a - b).norm().min((a + b).norm()) < 1e-12);
    }

    /// Frame A -> B -> A is the identity, and rotations preserve norms.
    #[test]
    fn prop_frame_round_trip(w in -1.0..1.0f64, x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64,
                        v in prop::array::uniform3(-100.0..100.0f64)) {
        prop_assume!(w * w + x * x + y * y + z * z > 1e-3);
        let r: Rot<Body, Ned> = Rot::from_wxyz(w, x, y, z);
        let b = Vec3::<Body>::new(v[0], v[1], v[2]);
        let n = r * b;
        prop_assert!((n.norm() - b.norm()).abs() < 1e-9);
        prop_assert!((r.inverse() * n - b).norm() < 1e-9);
        let alpha = Rot::from_alpha(x);
        let s = alpha.inverse() * b;
        prop_assert!((alpha * s - b).norm() < 1e-9);
    }
}
