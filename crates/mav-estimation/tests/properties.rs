//! Property tests (CI-sized case counts).

use mav_estimation::tilt::{
    pitch_full_range_rad, pitch_thesis_rad, roll_pitch_rad, tilt_quaternion,
};
use mav_estimation::{
    CovarianceUpdate, KalmanFilter, KalmanOptions, LinearModel, PitchFilter, PitchFilterConfig,
    PitchForm,
};
use nalgebra::{Matrix1, Matrix1x2, Matrix2, Matrix2x1, UnitQuaternion, Vector1, Vector2, Vector3};
use proptest::prelude::*;

const G: f64 = 9.81;

fn specific_force(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    q.inverse_transform_vector(&Vector3::new(0.0, 0.0, -G))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn prop_textbook_pitch_filter_equals_generic_filter(
        dt in 0.005f64..0.05,
        data in proptest::collection::vec((-2.0f64..2.0, -1.5f64..1.5), 1..60),
    ) {
        // two independent implementations of the same textbook recursion
        let cfg = PitchFilterConfig::thesis(dt).with_form(PitchForm::Textbook);
        let mut a = PitchFilter::new(cfg, 0.0, 0.0).unwrap();
        let sw = Matrix2::new(cfg.sw[0][0], cfg.sw[0][1], cfg.sw[1][0], cfg.sw[1][1]);
        let model = LinearModel {
            a: Matrix2::new(1.0, -dt, 0.0, 1.0),
            b: Matrix2x1::new(dt, 0.0),
            c: Matrix1x2::new(1.0, 0.0),
            q: sw,
            r: Matrix1::new(cfg.sz),
        };
        let opts = KalmanOptions { covariance_update: CovarianceUpdate::Standard, ..Default::default() };
        let mut b = KalmanFilter::new(model, Vector2::zeros(), sw, opts).unwrap();
        for (u, y) in data {
            let e = a.step(u, y).unwrap();
            b.step(&Vector1::new(u), &Vector1::new(y)).unwrap();
            prop_assert!((e.angle_rad - b.state()[0]).abs() < 1e-12);
            prop_assert!((e.bias_rps - b.state()[1]).abs() < 1e-12);
            let p = a.covariance();
            prop_assert!((p[0][0] - b.covariance()[(0, 0)]).abs() < 1e-14);
            prop_assert!((p[1][1] - b.covariance()[(1, 1)]).abs() < 1e-12);
        }
    }

    #[test]
    fn prop_roll_pitch_round_trip(roll in -179.0f64..179.0, pitch in -89.0f64..89.0, yaw in -180.0f64..180.0) {
        let q = UnitQuaternion::from_euler_angles(roll.to_radians(), pitch.to_radians(), yaw.to_radians());
        let (r, p) = roll_pitch_rad(&specific_force(&q));
        prop_assert!((r - roll.to_radians()).abs() < 1e-12);
        prop_assert!((p - pitch.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn prop_full_range_pitch_and_thesis_fold(alpha in -179.9f64..179.9) {
        // pure rotation α about body y
        let a = alpha.to_radians();
        let q = UnitQuaternion::from_euler_angles(0.0, a, 0.0);
        let f = specific_force(&q);
        prop_assert!((pitch_full_range_rad(&f) - a).abs() < 1e-12);
        // thesis asin: α for |α| ≤ 90°, ±180° − α beyond
        let folded = if a > std::f64::consts::FRAC_PI_2 {
            std::f64::consts::PI - a
        } else if a < -std::f64::consts::FRAC_PI_2 {
            -std::f64::consts::PI - a
        } else {
            a
        };
        prop_assert!((pitch_thesis_rad(f.x) - folded).abs() < 1e-7);
    }

    #[test]
    fn prop_tilt_quaternion_matches_down_direction(
        roll in -179.0f64..179.0, pitch in -89.9f64..89.9, yaw in -180.0f64..180.0, scale in 0.5f64..2.0,
    ) {
        let q = UnitQuaternion::from_euler_angles(roll.to_radians(), pitch.to_radians(), yaw.to_radians());
        let f = specific_force(&q) * scale;
        let t = tilt_quaternion(&f).unwrap();
        // same down direction in body axes
        let d_true = q.inverse_transform_vector(&Vector3::z());
        let d_est = t.inverse_transform_vector(&Vector3::z());
        prop_assert!((d_true - d_est).norm() < 1e-12);
    }

    #[test]
    fn prop_tilt_quaternion_exact_for_pure_pitch(alpha in -179.0f64..179.0) {
        let q = UnitQuaternion::from_euler_angles(0.0, alpha.to_radians(), 0.0);
        let t = tilt_quaternion(&specific_force(&q)).unwrap();
        prop_assert!((q.inverse() * t).angle() < 1e-7);
    }

    #[test]
    fn prop_filters_never_panic_on_arbitrary_floats(
        u in proptest::num::f64::ANY, y in proptest::num::f64::ANY,
    ) {
        let mut f = PitchFilter::new(PitchFilterConfig::thesis(0.02), 0.0, 0.0).unwrap();
        let before = f;
        if f.step(u, y).is_err() {
            prop_assert_eq!(f, before);
        }
        let _ = tilt_quaternion(&Vector3::new(u, y, -9.81));
    }
}
