//! The quaternion attitude estimator (MEKF) through 90° pitch.

mod common;

use common::*;
use mav_estimation::{
    AttitudeEstimator, AttitudeOptions, ImuErrorModel, ImuRecord, ScriptedAttitude, SyntheticImu,
};

const DT_100HZ: f64 = 0.01;

/// Estimator tuned to an IMU error model: gyro density as simulated,
/// accelerometer per-sample σ with a 2× margin.
fn tuned(model: &ImuErrorModel, dt: f64) -> AttitudeOptions {
    AttitudeOptions {
        gyro_noise_density: model.gyro_noise_density,
        gyro_bias_walk: model.gyro_bias_walk.max(1e-5),
        accel_noise_std_mps2: 2.0 * model.accel_noise_density / dt.sqrt(),
        ..Default::default()
    }
}

fn records(
    script: &ScriptedAttitude<'_>,
    model: ImuErrorModel,
    dt: f64,
    t_end: f64,
    seed: u64,
) -> Vec<ImuRecord> {
    let n = (t_end / dt).round() as usize;
    SyntheticImu::new(*script, model, dt, seed)
        .unwrap()
        .take(n)
        .collect()
}

#[test]
fn analytic_motion_sequence_quaternion_estimator_within_2deg() {
    // Fig 5.7's 90° → 45° → 120° → 90° about body y, noise and bias as the
    // pitch-filter test; initialised from the first 2 s at rest (mean gyro as
    // bias, accelerometer tilt), as one does on the bench. The error is the full
    // attitude error angle, heading included.
    let script = motion_sequence();
    let traj = ScriptedAttitude::new(&script).unwrap();
    let model = realistic_imu();
    let recs = records(&traj, model, DT_100HZ, 28.0, 21);
    let init: Vec<_> = recs[..200].iter().map(|r| r.sample).collect();
    let mut est = AttitudeEstimator::from_static(&init, tuned(&model, DT_100HZ)).unwrap();
    let mut max_err = 0.0_f64;
    for r in &recs[200..] {
        est.step(&r.sample, DT_100HZ).unwrap();
        max_err = max_err.max(attitude_error_rad(&r.truth.attitude, est.attitude()));
    }
    eprintln!(
        "motion sequence: max attitude error {} deg",
        max_err.to_degrees()
    );
    assert!(max_err < 2f64.to_radians(), "{} deg", max_err.to_degrees());
}

#[test]
fn analytic_hover_to_cruise_roll_pitch_within_1deg_rms() {
    // 0° → 90° pitch with roll/pitch/yaw wobble; gyro bias [0.01, −0.02, 0.015]
    // rad/s unknown to the estimator (starts at zero bias, level), bias random
    // walk, white noise. RMS over t ≥ 5 s (after convergence).
    let script = transition();
    let [wr, wp, wy] = transition_wobble();
    let traj = ScriptedAttitude::new(&script)
        .unwrap()
        .with_wobble(wr, wp, wy)
        .unwrap();
    let model = transition_imu();
    let recs = records(&traj, model, DT_100HZ, 24.0, 33);
    let mut est = AttitudeEstimator::new(
        nalgebra::UnitQuaternion::identity(),
        nalgebra::Vector3::zeros(),
        tuned(&model, DT_100HZ),
    )
    .unwrap();
    let (mut tilt, mut pitch, mut roll) = (Vec::new(), Vec::new(), Vec::new());
    let mut max_theta = 0.0_f64;
    for r in &recs {
        est.step(&r.sample, DT_100HZ).unwrap();
        if r.t_s < 5.0 {
            continue;
        }
        let (rt, pt, _) = r.truth.attitude.euler_angles();
        let (re, pe, _) = est.attitude().euler_angles();
        max_theta = max_theta.max(pt);
        tilt.push(tilt_error_rad(&r.truth.attitude, est.attitude()));
        pitch.push(pe - pt);
        // Euler roll is undefined at ±90° pitch: compare it where cos θ > cos 80°
        if pt.abs() < 80f64.to_radians() {
            roll.push(wrap(re - rt));
        }
    }
    let (t, p, r) = (
        rms(&tilt).to_degrees(),
        rms(&pitch).to_degrees(),
        rms(&roll).to_degrees(),
    );
    eprintln!(
        "hover-to-cruise RMS: tilt {t} deg, pitch {p} deg, roll {r} deg; max pitch {} deg",
        max_theta.to_degrees()
    );
    assert!(max_theta > 89f64.to_radians()); // the script does reach 90°
    assert!(
        t < 1.0 && p < 1.0 && r < 1.0,
        "tilt {t}, pitch {p}, roll {r}"
    );
    // the bias components observable in cruise (body y, z horizontal) are learnt
    let b = est.bias_rps();
    let tb = recs.last().unwrap().gyro_bias_rps;
    assert!(
        (b.y - tb.y).abs() < 2e-3 && (b.z - tb.z).abs() < 2e-3,
        "{b:?} vs {tb:?}"
    );
}

#[test]
fn analytic_estimator_learns_bias_at_rest() {
    // level at rest: roll and pitch axes' bias observable within seconds
    let script = [mav_estimation::EulerWaypoint::deg(0.0, 10.0, -20.0, 30.0)];
    let traj = ScriptedAttitude::new(&script).unwrap();
    let model = ImuErrorModel {
        gyro_bias_rps: nalgebra::Vector3::new(0.02, -0.01, 0.0),
        ..realistic_imu()
    };
    let recs = records(&traj, model, DT_100HZ, 30.0, 3);
    let mut est = AttitudeEstimator::new(
        nalgebra::UnitQuaternion::identity(),
        nalgebra::Vector3::zeros(),
        tuned(&model, DT_100HZ),
    )
    .unwrap();
    for r in &recs {
        est.step(&r.sample, DT_100HZ).unwrap();
    }
    let last = recs.last().unwrap();
    let tilt = tilt_error_rad(&last.truth.attitude, est.attitude()).to_degrees();
    assert!(tilt < 0.5, "{tilt}");
    // bias component perpendicular to gravity
    let down = last
        .truth
        .attitude
        .inverse_transform_vector(&nalgebra::Vector3::z());
    let e = est.bias_rps() - last.gyro_bias_rps;
    let perp = e - down * e.dot(&down);
    assert!(perp.norm() < 1e-3, "{perp:?}");
}
