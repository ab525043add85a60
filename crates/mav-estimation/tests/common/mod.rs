//! Deterministic fixtures shared by the integration tests and the benches.
#![allow(dead_code, unreachable_pub)]

use mav_estimation::{EulerWaypoint, ImuErrorModel, Sinusoid};
use nalgebra::{UnitQuaternion, Vector3};

/// The thesis's decoder rate: 50 Hz (ch.5 sec. 1.2: one packet per 35 bytes).
pub const DT_50HZ: f64 = 0.02;

/// "Realistic" MEMS noise used in the scenarios: gyro white noise
/// 7e-4 rad/s/√Hz (0.005 rad/s per sample at 50 Hz), accelerometer
/// 7e-3 m/s²/√Hz (0.05 m/s² per sample at 50 Hz).
pub const GYRO_NOISE_DENSITY: f64 = 7e-4;
/// See [`GYRO_NOISE_DENSITY`].
pub const ACCEL_NOISE_DENSITY: f64 = 7e-3;

/// The drift experiment (thesis Figs 5.5–5.6): gyro bias 0.02 rad/s.
pub const DRIFT_BIAS_RPS: f64 = 0.02;

/// At rest at 90° pitch.
pub fn at_rest_90deg() -> [EulerWaypoint; 1] {
    [EulerWaypoint::deg(0.0, 0.0, 90.0, 0.0)]
}

/// Gyro bias 0.02 rad/s about y; optional noise.
pub fn drift_imu(noisy: bool) -> ImuErrorModel {
    ImuErrorModel {
        gyro_bias_rps: Vector3::new(0.0, DRIFT_BIAS_RPS, 0.0),
        gyro_noise_density: if noisy { GYRO_NOISE_DENSITY } else { 0.0 },
        accel_noise_density: if noisy { ACCEL_NOISE_DENSITY } else { 0.0 },
        ..Default::default()
    }
}

/// The motion sequence of thesis Fig 5.7: 90° → 45° → 120° → 90° about the
/// body y axis, holds and minimum-jerk moves (28 s).
pub fn motion_sequence() -> [EulerWaypoint; 8] {
    [
        EulerWaypoint::deg(0.0, 0.0, 90.0, 0.0),
        EulerWaypoint::deg(5.0, 0.0, 90.0, 0.0),
        EulerWaypoint::deg(8.0, 0.0, 45.0, 0.0),
        EulerWaypoint::deg(12.0, 0.0, 45.0, 0.0),
        EulerWaypoint::deg(16.0, 0.0, 120.0, 0.0),
        EulerWaypoint::deg(20.0, 0.0, 120.0, 0.0),
        EulerWaypoint::deg(23.0, 0.0, 90.0, 0.0),
        EulerWaypoint::deg(28.0, 0.0, 90.0, 0.0),
    ]
}

/// Biased, noisy IMU for the motion sequence and the transition:
/// the drift bias on y plus smaller x and z biases, bias random walk
/// 1e-4 rad/s/√s.
pub fn realistic_imu() -> ImuErrorModel {
    ImuErrorModel {
        gyro_bias_rps: Vector3::new(0.005, DRIFT_BIAS_RPS, -0.004),
        gyro_noise_density: GYRO_NOISE_DENSITY,
        gyro_bias_walk: 1e-4,
        accel_noise_density: ACCEL_NOISE_DENSITY,
        ..Default::default()
    }
}

/// A stronger bias for the hover-to-cruise transition, including a z bias
/// that is unobservable in hover and must be learnt during the transition.
pub fn transition_imu() -> ImuErrorModel {
    ImuErrorModel {
        gyro_bias_rps: Vector3::new(0.01, -0.02, 0.015),
        ..realistic_imu()
    }
}

/// Hover-to-cruise transition 0° → 90° pitch over 6 s after 8 s at 0°,
/// then 10 s at 90°, with roll, pitch and yaw wobble (24 s).
pub fn transition() -> [EulerWaypoint; 4] {
    [
        EulerWaypoint::deg(0.0, 0.0, 0.0, 0.0),
        EulerWaypoint::deg(8.0, 0.0, 0.0, 0.0),
        EulerWaypoint::deg(14.0, 0.0, 90.0, 0.0),
        EulerWaypoint::deg(24.0, 0.0, 90.0, 0.0),
    ]
}

/// Wobble of the transition: roll 3° at 0.3 Hz, pitch 2° at 0.5 Hz, yaw 5°
/// at 0.1 Hz.
pub fn transition_wobble() -> [Sinusoid; 3] {
    let s = |deg: f64, hz: f64, phase: f64| Sinusoid {
        amplitude_rad: deg.to_radians(),
        frequency_hz: hz,
        phase_rad: phase,
    };
    [s(3.0, 0.3, 0.0), s(2.0, 0.5, 1.0), s(5.0, 0.1, 0.5)]
}

/// Angle of the rotation between two attitudes, rad.
pub fn attitude_error_rad(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    (a.inverse() * b).angle()
}

/// Angle between the NED down directions (in body axes) of two attitudes:
/// the combined roll/pitch error, heading excluded, defined at any attitude.
pub fn tilt_error_rad(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let va = a.inverse_transform_vector(&Vector3::z());
    let vb = b.inverse_transform_vector(&Vector3::z());
    va.cross(&vb).norm().atan2(va.dot(&vb))
}

/// Wraps into (−π, π].
pub fn wrap(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    PI - (PI - x).rem_euclid(TAU)
}

/// Root mean square.
pub fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

/// Mean.
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}
