//! The thesis's pitch filter (ch.5 sec. 1.4; docs/model.md#kalman): steady-state gains, the drift
//! experiment (Figs 5.5–5.6) and the motion sequence (Fig 5.7).

mod common;

use common::*;
use mav_estimation::pitch::steady_state;
use mav_estimation::tilt::{pitch_full_range_rad, pitch_thesis_rad};
use mav_estimation::{PitchFilter, PitchFilterConfig, PitchForm, ScriptedAttitude, SyntheticImu};

/// The steady-state gains against scipy's discrete algebraic Riccati solver
/// (`tests/reference/gen_scipy_dare.py`, scipy 1.14.1; the thesis prints no gains). The
/// recursion is iterated to a 1e-13 change, and scipy's solution is accurate to ~1e-15,
/// so 1e-9 leaves room for the recursion's stopping point and nothing else.
const GAIN_TOL: f64 = 1e-9;

#[test]
fn val_scipy_steady_state_gain_dt_0_01() {
    // gen_scipy_dare.txt: dt = 0.01 s, K = [0.168624923146, -1.120465888032]
    let ss = steady_state(&PitchFilterConfig::thesis(0.01), 1e-13, 100_000).unwrap();
    assert!(
        (ss.gain[0] - 0.168624923146).abs() < GAIN_TOL,
        "{:?}",
        ss.gain
    );
    assert!(
        (ss.gain[1] - -1.120465888032).abs() < GAIN_TOL,
        "{:?}",
        ss.gain
    );
}

#[test]
fn val_scipy_steady_state_gain_dt_0_02() {
    // gen_scipy_dare.txt: dt = 0.02 s, K = [0.230030283766, -1.086103476091]
    let ss = steady_state(&PitchFilterConfig::thesis(0.02), 1e-13, 100_000).unwrap();
    assert!(
        (ss.gain[0] - 0.230030283766).abs() < GAIN_TOL,
        "{:?}",
        ss.gain
    );
    assert!(
        (ss.gain[1] - -1.086103476091).abs() < GAIN_TOL,
        "{:?}",
        ss.gain
    );
}

#[test]
fn analytic_simon_gain_is_a_times_textbook_gain() {
    // Both forms run the same Riccati recursion for the predicted covariance;
    // the one-step-predictor gain is A K_textbook = [K0 − dt K1, K1].
    for dt in [0.01, 0.02, 0.05] {
        let cfg = PitchFilterConfig::thesis(dt);
        let s = steady_state(&cfg, 1e-14, 100_000).unwrap();
        let t = steady_state(&cfg.with_form(PitchForm::Textbook), 1e-14, 100_000).unwrap();
        assert!((s.gain[0] - (t.gain[0] - dt * t.gain[1])).abs() < 1e-10);
        assert!((s.gain[1] - t.gain[1]).abs() < 1e-10);
        // and the textbook gain differs (docs/model.md#kalman)
        assert!((s.gain[0] - t.gain[0]).abs() > 1e-3);
    }
}

/// Runs the drift experiment; returns (pure-integration drift, angle errors
/// and bias estimates over the last 20 s).
fn drift_experiment(noisy: bool, thesis_formula: bool) -> (f64, Vec<f64>, Vec<f64>) {
    let script = at_rest_90deg();
    let traj = ScriptedAttitude::new(&script).unwrap();
    let imu = SyntheticImu::new(traj, drift_imu(noisy), DT_50HZ, 5).unwrap();
    let n = (60.0 / DT_50HZ).round() as usize; // 60 s at 50 Hz
    let measure = |f: &nalgebra::Vector3<f64>| {
        if thesis_formula {
            pitch_thesis_rad(f.x)
        } else {
            pitch_full_range_rad(f)
        }
    };
    let mut filter: Option<PitchFilter> = None;
    let mut integrated = 0.0;
    let (mut errors, mut biases) = (Vec::new(), Vec::new());
    for (k, r) in imu.take(n).enumerate() {
        let y = measure(&r.sample.specific_force_mps2);
        let u = r.sample.gyro_rps.y;
        let f = filter.get_or_insert_with(|| {
            integrated = y;
            PitchFilter::new(PitchFilterConfig::thesis(DT_50HZ), y, 0.0).unwrap()
        });
        integrated += u * DT_50HZ;
        let e = f.step(u, y).unwrap();
        if k >= n - (20.0 / DT_50HZ) as usize {
            errors.push(e.angle_rad - std::f64::consts::FRAC_PI_2);
            biases.push(e.bias_rps);
        }
    }
    (integrated - std::f64::consts::FRAC_PI_2, errors, biases)
}

#[test]
fn analytic_drift_experiment_noise_free() {
    // Figs 5.5–5.6: at rest at 90°, gyro bias 0.02 rad/s, 60 s at 50 Hz.
    let (drift, errors, biases) = drift_experiment(false, false);
    // pure integration drifts bias × time = 0.02 × 60 = 1.2 rad
    assert!((drift - 1.2).abs() < 1e-9, "{drift}");
    // the filter holds the angle within 1e-3 rad and the bias within 5 %,
    // at every sample of the last 20 s
    let max_err = errors.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
    eprintln!(
        "noise-free drift {drift} rad, max error {max_err:e} rad, last bias {:?}",
        biases.last()
    );
    assert!(max_err < 1e-3, "{max_err}");
    for b in &biases {
        assert!((b - DRIFT_BIAS_RPS).abs() < 0.05 * DRIFT_BIAS_RPS, "{b}");
    }
}

#[test]
fn analytic_drift_experiment_with_noise() {
    // As above with gyro noise 0.005 rad/s and accelerometer noise 0.05 m/s²
    // per sample: the time-averaged angle error over the last 20 s stays within
    // 1e-3 rad and the averaged bias within 5 % (single samples scatter by the
    // filtered noise, RMS about 2e-3 rad).
    let (drift, errors, biases) = drift_experiment(true, false);
    // 1.2 rad ± the integrated white noise (σ √N dt ≈ 0.0055 rad; 5σ)
    assert!((drift - 1.2).abs() < 0.03, "{drift}");
    let m = mean(&errors);
    eprintln!(
        "noisy drift {drift} rad, mean error {m:e}, rms {:e}, mean bias {}",
        rms(&errors),
        mean(&biases)
    );
    assert!(m.abs() < 1e-3, "mean error {m}, rms {}", rms(&errors));
    assert!(rms(&errors) < 5e-3, "{}", rms(&errors));
    let b = mean(&biases);
    assert!((b - DRIFT_BIAS_RPS).abs() < 0.05 * DRIFT_BIAS_RPS, "{b}");
}

#[test]
fn analytic_thesis_formula_reads_low_at_90deg_with_noise() {
    // asin is flat at 90°: with f_x = g + n, n ~ N(0, σ²), half the samples are
    // clamped to 90° and the other half read 90° − √(2|n|/g), so the mean reading
    // is 90° − ½ √(2σ/g) E|Z|^½ with E|Z|^½ = 2^¼ Γ(¾)/√π.
    let (_, errors, _) = drift_experiment(true, true);
    let sigma = ACCEL_NOISE_DENSITY / DT_50HZ.sqrt();
    let gamma_3_4 = 1.225_416_702_465_177_6;
    let e_sqrt_abs_z = 2f64.powf(0.25) * gamma_3_4 / std::f64::consts::PI.sqrt();
    let expected = -0.5 * (2.0 * sigma / 9.81).sqrt() * e_sqrt_abs_z;
    let m = mean(&errors);
    eprintln!("thesis formula at 90 deg: mean error {m} rad, closed form {expected}");
    // 20 %: first-order expansion of asin and the filter's smoothing
    assert!(
        (m - expected).abs() < 0.2 * expected.abs(),
        "{m} vs {expected}"
    );
    assert!(m < -0.03, "{m}"); // about −2.4°, thirty times the full-range error bound
}

/// Runs the motion sequence through the pitch filter; returns (t, truth, estimate).
fn motion_sequence_run(thesis_formula: bool) -> Vec<(f64, f64, f64)> {
    let script = motion_sequence();
    let traj = ScriptedAttitude::new(&script).unwrap();
    let imu = SyntheticImu::new(traj, realistic_imu(), DT_50HZ, 11).unwrap();
    let n = (28.0 / DT_50HZ) as usize;
    let cfg = PitchFilterConfig {
        wrap_innovation: !thesis_formula,
        ..PitchFilterConfig::thesis(DT_50HZ)
    };
    let mut filter: Option<PitchFilter> = None;
    let mut out = Vec::new();
    for r in imu.take(n) {
        let f = &r.sample.specific_force_mps2;
        let y = if thesis_formula {
            pitch_thesis_rad(f.x)
        } else {
            pitch_full_range_rad(f)
        };
        let kf = filter.get_or_insert_with(|| PitchFilter::new(cfg, y, 0.0).unwrap());
        let e = kf.step(r.sample.gyro_rps.y, y).unwrap();
        // truth: the rotation angle about body y (the script's pitch)
        let ([_, theta, _], _) = traj.euler_at(r.t_s);
        out.push((r.t_s, theta, e.angle_rad));
    }
    out
}

#[test]
fn analytic_motion_sequence_full_range_tilt_filter_within_2deg() {
    // Fig 5.7: 90° → 45° → 120° → 90° about the body y axis.
    let run = motion_sequence_run(false);
    let mut max_err = 0.0_f64;
    for &(t, truth, est) in &run {
        if t >= 1.0 {
            max_err = max_err.max((est - truth).abs());
        }
    }
    eprintln!(
        "full-range tilt filter max error {} deg",
        max_err.to_degrees()
    );
    assert!(
        max_err < 2f64.to_radians(),
        "max error {} deg",
        max_err.to_degrees()
    );
}

#[test]
fn analytic_motion_sequence_thesis_formula_folds_beyond_90deg() {
    // asin(f_x/g) cannot exceed 90°: a rotation α beyond 90° reads 180° − α, so
    // during the 120° hold the thesis filter settles at 60°, 60° off.
    let run = motion_sequence_run(true);
    let hold: Vec<f64> = run
        .iter()
        .filter(|(t, _, _)| (17.0..20.0).contains(t))
        .map(|&(_, _, est)| est.to_degrees())
        .collect();
    let m = mean(&hold);
    eprintln!("thesis filter at the 120 deg hold: {m} deg");
    assert!(
        (m - 60.0).abs() < 3.0,
        "thesis filter at the 120° hold: {m} deg"
    );
    // and it is fine below 90° (the 45° hold)
    let hold45: Vec<f64> = run
        .iter()
        .filter(|(t, _, _)| (9.0..12.0).contains(t))
        .map(|&(_, truth, est)| (est - truth).to_degrees())
        .collect();
    assert!(mean(&hold45).abs() < 1.0, "{}", mean(&hold45));
}
