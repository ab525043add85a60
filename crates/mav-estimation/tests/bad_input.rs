//! Bad input: clear errors, never a panic, the filter state untouched.

use mav_estimation::noise::{measurement_noise, process_noise};
use mav_estimation::tilt::tilt_quaternion;
use mav_estimation::{
    AttitudeEstimator, AttitudeOptions, CovarianceUpdate, EstimationError, EulerWaypoint,
    ImuErrorModel, ImuSample, KalmanFilter, KalmanOptions, LinearModel, PitchFilter,
    PitchFilterConfig, PitchForm, ScriptedAttitude, SyntheticImu,
};
use nalgebra::{Matrix1, Matrix1x2, Matrix2, Matrix2x1, UnitQuaternion, Vector1, Vector2, Vector3};

const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

fn is_non_finite(e: &EstimationError) -> bool {
    matches!(e, EstimationError::NonFinite { .. })
}

fn warmed_pitch_filter(form: PitchForm) -> PitchFilter {
    let mut f =
        PitchFilter::new(PitchFilterConfig::thesis(0.02).with_form(form), 0.1, 0.0).unwrap();
    for k in 0..50 {
        f.step(0.01 * k as f64, 0.1).unwrap();
    }
    f
}

#[test]
fn bad_input_pitch_filter_rejects_non_finite_and_keeps_state() {
    for form in [PitchForm::Simon, PitchForm::Textbook] {
        let mut f = warmed_pitch_filter(form);
        let before = f;
        for bad in BAD {
            let e = f.step(bad, 0.1).unwrap_err();
            assert!(is_non_finite(&e), "{e}");
            assert_eq!(f, before);
            let e = f.step(0.1, bad).unwrap_err();
            assert!(is_non_finite(&e), "{e}");
            assert_eq!(f, before);
        }
        // and the filter still works afterwards
        f.step(0.0, 0.1).unwrap();
    }
}

#[test]
fn bad_input_pitch_filter_config_validation() {
    let ok = PitchFilterConfig::thesis(0.02);
    let cases = [
        PitchFilterConfig { dt_s: 0.0, ..ok },
        PitchFilterConfig {
            dt_s: f64::NAN,
            ..ok
        },
        PitchFilterConfig { sz: -0.012, ..ok },
        PitchFilterConfig {
            sw: [[0.00005, 0.00089], [0.0, 0.01788]],
            ..ok
        },
        PitchFilterConfig {
            sw: [[0.00005, 0.01], [0.01, 0.01788]],
            ..ok
        }, // indefinite
        PitchFilterConfig {
            p0: [[0.0, 0.0], [0.0, 1.0]],
            ..ok
        },
        PitchFilterConfig {
            p0: [[1.0, f64::INFINITY], [f64::INFINITY, 1.0]],
            ..ok
        },
    ];
    for c in cases {
        let e = PitchFilter::new(c, 0.0, 0.0).unwrap_err();
        // lowercase messages carrying the value
        let msg = e.to_string();
        assert!(msg.chars().next().unwrap().is_lowercase(), "{msg}");
    }
    assert!(matches!(
        PitchFilter::new(PitchFilterConfig { sz: -0.012, ..ok }, 0.0, 0.0),
        Err(EstimationError::NotPositive { value, .. }) if value.to_bits() == (-0.012f64).to_bits()
    ));
    assert!(PitchFilter::new(ok, f64::NAN, 0.0).is_err());
    // a zero process noise is allowed (semi-definite)
    PitchFilter::new(
        PitchFilterConfig {
            sw: [[0.0; 2]; 2],
            ..ok
        },
        0.0,
        0.0,
    )
    .unwrap();
}

fn pitch_model() -> LinearModel<2, 1, 1> {
    let dt = 0.02;
    LinearModel {
        a: Matrix2::new(1.0, -dt, 0.0, 1.0),
        b: Matrix2x1::new(dt, 0.0),
        c: Matrix1x2::new(1.0, 0.0),
        q: Matrix2::new(0.00005, 0.00089, 0.00089, 0.01788),
        r: Matrix1::new(0.012),
    }
}

#[test]
fn bad_input_generic_filter_rejects_non_finite_and_keeps_state() {
    let m = pitch_model();
    let mut kf = KalmanFilter::new(m, Vector2::zeros(), m.q, KalmanOptions::default()).unwrap();
    kf.step(&Vector1::new(0.1), &Vector1::new(0.0)).unwrap();
    let before = kf.clone();
    for bad in BAD {
        assert!(is_non_finite(&kf.predict(&Vector1::new(bad)).unwrap_err()));
        assert!(is_non_finite(&kf.update(&Vector1::new(bad)).unwrap_err()));
        assert!(is_non_finite(
            &kf.step(&Vector1::new(bad), &Vector1::new(0.0)).unwrap_err()
        ));
        assert!(is_non_finite(
            &kf.step(&Vector1::new(0.0), &Vector1::new(bad)).unwrap_err()
        ));
        assert!(kf.reset(Vector2::new(bad, 0.0), m.q).is_err());
        assert_eq!(kf, before);
    }
}

#[test]
fn bad_input_generic_filter_constructor_validation() {
    let m = pitch_model();
    let o = KalmanOptions::default();
    let x0 = Vector2::zeros();
    let asym = Matrix2::new(1.0, 0.5, 0.0, 1.0);
    assert!(matches!(
        KalmanFilter::new(m, x0, asym, o),
        Err(EstimationError::NotSymmetric { row: 0, col: 1, .. })
    ));
    let indefinite = Matrix2::new(1.0, 2.0, 2.0, 1.0);
    assert!(matches!(
        KalmanFilter::new(m, x0, indefinite, o),
        Err(EstimationError::NotPositiveDefinite { index: 1, .. })
    ));
    let bad_r = LinearModel {
        r: Matrix1::new(0.0),
        ..m
    };
    assert!(matches!(
        KalmanFilter::new(bad_r, x0, m.q, o),
        Err(EstimationError::NotPositiveDefinite {
            name: "measurement noise R",
            ..
        })
    ));
    let bad_a = LinearModel {
        a: Matrix2::new(1.0, f64::NAN, 0.0, 1.0),
        ..m
    };
    assert!(KalmanFilter::new(bad_a, x0, m.q, o).is_err());
    let neg_q = LinearModel {
        q: Matrix2::new(-1.0, 0.0, 0.0, 1.0),
        ..m
    };
    assert!(KalmanFilter::new(neg_q, x0, m.q, o).is_err());
    // semi-definite Q is fine
    let zero_q = LinearModel {
        q: Matrix2::zeros(),
        ..m
    };
    KalmanFilter::new(zero_q, x0, m.q, o).unwrap();
}

#[test]
fn analytic_standard_form_loses_positive_definiteness_joseph_does_not() {
    // P nearly singular and R tiny: the standard form's posterior first pivot
    // 1 − 1/(1 + 1e-30) rounds to exactly 0; Joseph's keeps K R Kᵀ ≈ 1e-30 > 0.
    let model = LinearModel {
        a: Matrix2::identity(),
        b: Matrix2x1::zeros(),
        c: Matrix1x2::new(1.0, 0.0),
        q: Matrix2::zeros(),
        r: Matrix1::new(1e-30),
    };
    let p0 = Matrix2::new(1.0, 0.9, 0.9, 1.0);
    let standard = KalmanOptions {
        covariance_update: CovarianceUpdate::Standard,
        ..Default::default()
    };
    let mut kf = KalmanFilter::new(model, Vector2::zeros(), p0, standard).unwrap();
    let before = kf.clone();
    let e = kf.update(&Vector1::new(0.3)).unwrap_err();
    assert!(
        matches!(
            e,
            EstimationError::NotPositiveDefinite {
                name: "posterior covariance",
                index: 0,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(kf, before);
    let mut joseph =
        KalmanFilter::new(model, Vector2::zeros(), p0, KalmanOptions::default()).unwrap();
    joseph.update(&Vector1::new(0.3)).unwrap();
    assert!(joseph.covariance()[(0, 0)] > 0.0);
}

#[test]
fn bad_input_overflowing_prediction_is_rejected() {
    // A = 2 I: P⁻ = 4 P overflows
    let m = LinearModel {
        a: Matrix2::identity() * 2.0,
        ..pitch_model()
    };
    let huge = Matrix2::new(1e308, 0.0, 0.0, 1e308);
    let mut kf = KalmanFilter::new(m, Vector2::zeros(), huge, KalmanOptions::default()).unwrap();
    let before = kf.clone();
    let e = kf.predict(&Vector1::new(0.0)).unwrap_err();
    assert!(is_non_finite(&e), "{e}");
    assert_eq!(kf, before);
}

#[test]
fn bad_input_attitude_estimator_rejects_bad_input_and_keeps_state() {
    let mut est = AttitudeEstimator::new(
        UnitQuaternion::identity(),
        Vector3::zeros(),
        AttitudeOptions::default(),
    )
    .unwrap();
    let good = ImuSample {
        gyro_rps: Vector3::new(0.01, 0.0, 0.0),
        specific_force_mps2: Vector3::new(0.0, 0.0, -9.81),
    };
    for _ in 0..10 {
        est.step(&good, 0.01).unwrap();
    }
    let before = est.clone();
    for bad in BAD {
        let s = ImuSample {
            gyro_rps: Vector3::new(0.0, bad, 0.0),
            ..good
        };
        assert!(is_non_finite(&est.step(&s, 0.01).unwrap_err()));
        let s = ImuSample {
            specific_force_mps2: Vector3::new(0.0, 0.0, bad),
            ..good
        };
        assert!(is_non_finite(&est.step(&s, 0.01).unwrap_err()));
        assert!(est.step(&good, bad).is_err());
        assert!(est.predict(&Vector3::new(bad, 0.0, 0.0), 0.01).is_err());
        assert_eq!(est, before);
    }
    assert!(matches!(
        est.step(&good, 0.0),
        Err(EstimationError::NotPositive { .. })
    ));
    assert!(matches!(
        est.step(&good, -0.01),
        Err(EstimationError::NotPositive { .. })
    ));
    assert_eq!(est, before);
    // options
    let bad = AttitudeOptions {
        accel_noise_std_mps2: 0.0,
        ..Default::default()
    };
    assert!(AttitudeEstimator::new(UnitQuaternion::identity(), Vector3::zeros(), bad).is_err());
    let bad = AttitudeOptions {
        accel_gate_mps2: f64::NAN,
        ..Default::default()
    };
    assert!(AttitudeEstimator::new(UnitQuaternion::identity(), Vector3::zeros(), bad).is_err());
    let bad = AttitudeOptions {
        accel_adaptive_gain: -1.0,
        ..Default::default()
    };
    assert!(matches!(
        AttitudeEstimator::new(UnitQuaternion::identity(), Vector3::zeros(), bad),
        Err(EstimationError::Negative {
            name: "accelerometer adaptive gain",
            value: -1.0
        })
    ));
    assert!(matches!(
        AttitudeEstimator::from_static(&[], AttitudeOptions::default()),
        Err(EstimationError::TooFewSamples { needed: 2, got: 0 })
    ));
}

#[test]
fn bad_input_gated_accelerometer_is_not_used() {
    let mut est = AttitudeEstimator::new(
        UnitQuaternion::identity(),
        Vector3::zeros(),
        AttitudeOptions::default(),
    )
    .unwrap();
    let s = ImuSample {
        gyro_rps: Vector3::zeros(),
        specific_force_mps2: Vector3::new(5.0, 0.0, -14.0), // 5 m/s² off g
    };
    let report = est.step(&s, 0.01).unwrap();
    assert!(!report.accel_used);
    assert_eq!(est.attitude(), &UnitQuaternion::identity());
}

#[test]
fn bad_input_tilt_and_noise_helpers_reject_bad_input() {
    assert!(matches!(
        tilt_quaternion(&Vector3::new(0.0, 0.0, 1e-6)),
        Err(EstimationError::NoGravity { .. })
    ));
    assert!(is_non_finite(
        &tilt_quaternion(&Vector3::new(f64::NAN, 0.0, -9.81)).unwrap_err()
    ));
    assert!(matches!(
        measurement_noise(&[1.0]),
        Err(EstimationError::TooFewSamples { needed: 2, got: 1 })
    ));
    assert!(is_non_finite(
        &measurement_noise(&[1.0, f64::NAN]).unwrap_err()
    ));
    let data = vec![0.0; 100];
    assert!(matches!(
        process_noise(&data, 0.02, 50),
        Err(EstimationError::TooFewSamples {
            needed: 200,
            got: 100
        })
    ));
    assert!(matches!(
        process_noise(&data, 0.0, 10),
        Err(EstimationError::NotPositive { .. })
    ));
    assert!(matches!(
        process_noise(&data, 0.02, 1),
        Err(EstimationError::TooFewSamples { .. })
    ));
}

#[test]
fn bad_input_imu_and_script_validation() {
    assert!(ScriptedAttitude::new(&[]).is_err());
    let w = [
        EulerWaypoint::deg(1.0, 0.0, 0.0, 0.0),
        EulerWaypoint::deg(1.0, 0.0, 10.0, 0.0),
    ];
    assert!(matches!(
        ScriptedAttitude::new(&w),
        Err(EstimationError::NonIncreasingTime { index: 1, .. })
    ));
    let w = [EulerWaypoint::deg(0.0, f64::NAN, 0.0, 0.0)];
    assert!(ScriptedAttitude::new(&w).is_err());
    let w = [EulerWaypoint::deg(0.0, 0.0, 0.0, 0.0)];
    let traj = ScriptedAttitude::new(&w).unwrap();
    assert!(SyntheticImu::new(traj, ImuErrorModel::default(), 0.0, 1).is_err());
    let bad = ImuErrorModel {
        gyro_noise_density: -1.0,
        ..Default::default()
    };
    assert!(matches!(
        SyntheticImu::new(traj, bad, 0.01, 1),
        Err(EstimationError::Negative { value, .. }) if value.to_bits() == (-1.0f64).to_bits()
    ));
}
