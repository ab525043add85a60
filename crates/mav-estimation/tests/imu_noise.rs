//! The synthetic IMU and the Sz/Sw helpers.

mod common;

use common::*;
use mav_estimation::noise::{
    StaticRecording, estimate_noise, measurement_noise, process_noise, sample_stats,
};
use mav_estimation::tilt::{pitch_full_range_rad, pitch_thesis_rad};
use mav_estimation::{EulerWaypoint, ImuErrorModel, ScriptedAttitude, SyntheticImu, Trajectory};
use nalgebra::Vector3;

#[test]
fn analytic_body_rate_matches_attitude_derivative() {
    // ω from the Euler-rate formula vs the central difference of the
    // quaternion: ω ≈ log(q(t−h)⁻¹ q(t+h)) / 2h, through 90° and 120° pitch
    let script = motion_sequence();
    let [wr, wp, wy] = transition_wobble();
    let traj = ScriptedAttitude::new(&script)
        .unwrap()
        .with_wobble(wr, wp, wy)
        .unwrap();
    let h = 1e-5;
    let mut t = 0.05;
    while t < 28.0 {
        let w = traj.point_at(t).body_rate_rps;
        let fd = (traj.point_at(t - h).attitude.inverse() * traj.point_at(t + h).attitude)
            .scaled_axis()
            / (2.0 * h);
        // central difference error O(h²·ω'''), round-off O(ε/h)
        assert!((w - fd).norm() < 1e-8, "t {t}: {w:?} vs {fd:?}");
        t += 0.37;
    }
}

#[test]
fn analytic_noise_free_imu_at_rest_reads_gravity_and_bias() {
    let w = [EulerWaypoint::deg(0.0, 20.0, 120.0, -40.0)];
    let traj = ScriptedAttitude::new(&w).unwrap();
    let bias = Vector3::new(0.01, -0.02, 0.03);
    let model = ImuErrorModel {
        gyro_bias_rps: bias,
        ..Default::default()
    };
    for r in SyntheticImu::new(traj, model, 0.01, 9).unwrap().take(10) {
        assert!((r.sample.gyro_rps - bias).norm() < 1e-15);
        let f = r.sample.specific_force_mps2;
        assert!((f.norm() - 9.81).abs() < 1e-12);
        // f is minus gravity rotated into the body: NED down maps to −f/g
        let down = r.truth.attitude.transform_vector(&(-f / 9.81));
        assert!((down - Vector3::z()).norm() < 1e-12);
    }
}

#[test]
fn analytic_imu_noise_and_bias_walk_statistics() {
    // per-sample white noise σ/√dt; bias increments β√dt (5 standard errors)
    let w = [EulerWaypoint::deg(0.0, 0.0, 0.0, 0.0)];
    let traj = ScriptedAttitude::new(&w).unwrap();
    let dt: f64 = 0.01;
    let model = ImuErrorModel {
        gyro_noise_density: 1e-3,
        gyro_bias_walk: 1e-3,
        accel_noise_density: 1e-2,
        ..Default::default()
    };
    let n = 40_000;
    let recs: Vec<_> = SyntheticImu::new(traj, model, dt, 17)
        .unwrap()
        .take(n)
        .collect();
    let gyro_err: Vec<f64> = recs
        .iter()
        .map(|r| r.sample.gyro_rps.x - r.gyro_bias_rps.x)
        .collect();
    let acc_err: Vec<f64> = recs
        .iter()
        .map(|r| r.sample.specific_force_mps2.y)
        .collect();
    let walk: Vec<f64> = recs
        .windows(2)
        .map(|p| p[1].gyro_bias_rps.z - p[0].gyro_bias_rps.z)
        .collect();
    let se = 5.0 * (2.0 / n as f64).sqrt(); // relative standard error of a variance
    for (data, sigma) in [
        (&gyro_err, 1e-3 / dt.sqrt()),
        (&acc_err, 1e-2 / dt.sqrt()),
        (&walk, 1e-3 * dt.sqrt()),
    ] {
        let s = sample_stats(data).unwrap();
        assert!(
            (s.variance / (sigma * sigma) - 1.0).abs() < se,
            "{} vs {}",
            s.variance,
            sigma * sigma
        );
        assert!(s.mean.abs() < 5.0 * sigma / (n as f64).sqrt());
    }
}

#[test]
fn analytic_process_noise_recovers_white_and_walk_variances() {
    let w = [EulerWaypoint::deg(0.0, 0.0, 45.0, 0.0)];
    let traj = ScriptedAttitude::new(&w).unwrap();
    let dt: f64 = 0.02;
    let sigma: f64 = 0.01; // rad/s per sample
    let q: f64 = 1e-7; // (rad/s)² per sample
    let model = ImuErrorModel {
        gyro_bias_rps: Vector3::new(0.0, 0.02, 0.0),
        gyro_noise_density: sigma * dt.sqrt(),
        gyro_bias_walk: (q / dt).sqrt(),
        ..Default::default()
    };
    let gyro: Vec<f64> = SyntheticImu::new(traj, model, dt, 77)
        .unwrap()
        .take(30_000)
        .map(|r| r.sample.gyro_rps.y)
        .collect();
    let p = process_noise(&gyro, dt, 300).unwrap();
    // D₁ has ~30 000 terms (≈1 % error); D_M 99 (≈14 %): 5 % and 50 %
    assert!(
        (p.white_variance / (sigma * sigma) - 1.0).abs() < 0.05,
        "{p:?}"
    );
    assert!((p.bias_walk_variance / q - 1.0).abs() < 0.5, "{p:?}");
    assert!((p.sw[0][0] - dt * dt * p.white_variance).abs() < 1e-18);
    assert_eq!(p.sw[0][1].to_bits(), 0.0f64.to_bits());
    // the bias walks by β√T ≈ 0.05 rad/s over 600 s: the mean is just the sample mean
    assert!((p.mean_rps - sample_stats(&gyro).unwrap().mean).abs() < 1e-15);
    // pure white noise: no walk detected (q clamps at 0 or stays tiny)
    let white = ImuErrorModel {
        gyro_bias_walk: 0.0,
        ..model
    };
    let gyro: Vec<f64> = SyntheticImu::new(traj, white, dt, 78)
        .unwrap()
        .take(30_000)
        .map(|r| r.sample.gyro_rps.y)
        .collect();
    let p = process_noise(&gyro, dt, 300).unwrap();
    assert!(p.bias_walk_variance < 0.05 * q, "{p:?}");
}

#[test]
fn analytic_sz_of_thesis_formula_grows_as_one_over_cos_squared() {
    // δθ = δf_x / (g cos θ) for asin, δθ = (cos θ δf_x + sin θ δf_z)/g for atan2:
    // Sz(thesis) at 45° is twice Sz at 0°; the full-range Sz does not depend on θ.
    let dt: f64 = 0.02;
    let model = ImuErrorModel {
        accel_noise_density: ACCEL_NOISE_DENSITY,
        gyro_noise_density: GYRO_NOISE_DENSITY,
        ..Default::default()
    };
    let sigma_theta2 = (ACCEL_NOISE_DENSITY / dt.sqrt() / 9.81).powi(2);
    let mut thesis = Vec::new();
    let mut full = Vec::new();
    let mut gyros = Vec::new();
    for (i, deg) in [0.0, 45.0, 90.0].into_iter().enumerate() {
        let w = [EulerWaypoint::deg(0.0, 0.0, deg, 0.0)];
        let traj = ScriptedAttitude::new(&w).unwrap();
        let recs: Vec<_> = SyntheticImu::new(traj, model, dt, 100 + i as u64)
            .unwrap()
            .take(20_000)
            .collect();
        thesis.push(
            recs.iter()
                .map(|r| pitch_thesis_rad(r.sample.specific_force_mps2.x))
                .collect::<Vec<_>>(),
        );
        full.push(
            recs.iter()
                .map(|r| pitch_full_range_rad(&r.sample.specific_force_mps2))
                .collect::<Vec<_>>(),
        );
        gyros.push(recs.iter().map(|r| r.sample.gyro_rps.y).collect::<Vec<_>>());
    }
    let se = 5.0 * (2.0 / 20_000f64).sqrt();
    let sz_t0 = measurement_noise(&thesis[0]).unwrap();
    let sz_t45 = measurement_noise(&thesis[1]).unwrap();
    assert!(
        (sz_t0 / sigma_theta2 - 1.0).abs() < se,
        "{sz_t0} vs {sigma_theta2}"
    );
    assert!(
        (sz_t45 / (2.0 * sigma_theta2) - 1.0).abs() < 2.0 * se,
        "{sz_t45}"
    );
    for f in &full {
        let sz = measurement_noise(f).unwrap();
        assert!(
            (sz / sigma_theta2 - 1.0).abs() < se,
            "{sz} vs {sigma_theta2}"
        );
    }
    // the envelope over the three recordings, as the thesis measured them
    let recs: Vec<_> = (0..3)
        .map(|i| StaticRecording {
            accel_angles_rad: &full[i],
            gyro_rps: &gyros[i],
        })
        .collect();
    let est = estimate_noise(&recs, dt, 200).unwrap();
    assert_eq!(est.recordings, 3);
    assert!((est.sz / sigma_theta2 - 1.0).abs() < se);
    let white = (GYRO_NOISE_DENSITY / dt.sqrt()).powi(2);
    assert!(
        (est.sw[0][0] / (dt * dt * white) - 1.0).abs() < 0.1,
        "{:?}",
        est.sw
    );
}
