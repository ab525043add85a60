//! The sensors beyond the IMU: barometer, pitot and GNSS (models of our own; the thesis names
//! none). Statistics, rates, latency, quantisation, determinism and the configuration contract.
//!
//! Statistical tolerances: for `n` independent N(b, σ²) errors the sample mean has standard
//! error `σ/√n` and the sample standard deviation `σ/√(2n)` (large n); the tests allow 4 of
//! them. The seeds are fixed, so a test either always passes or always fails; a 2 % error in
//! σ or a bias off by 0.03 σ would fail the n = 40 000 checks.

use std::f64::consts::PI;

use mav_estimation::{
    Barometer, BarometerModel, EstimationError, Gnss, GnssFix, GnssModel, Pitot, PitotModel,
    SENSOR_DELAY_CAPACITY,
};

/// Times `k · step` for `k = 0, 1, ...` while below `end_s` (no accumulated round-off).
fn times(step_s: f64, end_s: f64) -> impl Iterator<Item = f64> {
    (0u64..)
        .map(move |k| k as f64 * step_s)
        .take_while(move |&t| t < end_s)
}

/// Sample mean and (population) standard deviation.
fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}

/// Asserts that the mean and the standard deviation of `errors` are `bias` and `sd` within 4
/// standard errors.
fn assert_stats(what: &str, errors: &[f64], bias: f64, sd: f64) {
    let n = errors.len() as f64;
    let (mean, s) = mean_sd(errors);
    assert!(
        (mean - bias).abs() < 4.0 * sd / n.sqrt(),
        "{what}: mean {mean}, expected {bias} (±{})",
        4.0 * sd / n.sqrt()
    );
    assert!(
        (s - sd).abs() < 4.0 * sd / (2.0 * n).sqrt(),
        "{what}: sd {s}, expected {sd} (±{})",
        4.0 * sd / (2.0 * n).sqrt()
    );
}

// ---------------------------------------------------------------------------------------------
// exact truth, statistics

#[test]
fn analytic_perfect_sensors_reproduce_the_truth() {
    // zero noise, bias, latency, no quantum, rate = 1/step: every call returns the truth
    let step = 0.01;
    let mut baro = Barometer::new(BarometerModel::perfect(100.0), step, 1).unwrap();
    let mut pitot = Pitot::new(PitotModel::perfect(100.0), step, 1).unwrap();
    let mut gnss = Gnss::new(GnssModel::perfect(100.0), step, 1).unwrap();
    for t in times(step, 20.0) {
        let h = 50.0 + 7.0 * (0.3 * t).sin();
        let v = 12.0 + 9.0 * (0.7 * t).sin(); // from 3 to 21 m/s
        let p = [100.0 * t.cos(), -40.0 * t, -h];
        let vel = [-100.0 * t.sin(), -40.0, -2.1 * (0.3 * t).cos()];
        assert_eq!(baro.sample(t, h).unwrap().to_bits(), h.to_bits(), "t {t}");
        assert_eq!(pitot.sample(t, v).unwrap().to_bits(), v.to_bits(), "t {t}");
        let fix = gnss.sample(t, p, vel).unwrap();
        assert_eq!(fix.t_s.to_bits(), t.to_bits());
        assert_eq!(fix.position_ned_m, p, "t {t}");
        assert_eq!(fix.velocity_ned_mps, vel, "t {t}");
    }
}

#[test]
fn analytic_barometer_mean_is_the_bias_and_sd_is_sigma() {
    let model = BarometerModel {
        noise_sd_m: 0.3,
        bias_m: 0.5,
        ..Default::default()
    };
    let mut baro = Barometer::new(model, 0.02, 11).unwrap();
    let errors: Vec<f64> = times(0.02, 800.0)
        .filter_map(|t| {
            let h = 20.0 + t;
            baro.sample(t, h).map(|r| r - h)
        })
        .collect();
    assert_eq!(errors.len(), 40_000);
    assert_stats("barometer", &errors, 0.5, 0.3);
}

#[test]
fn analytic_pitot_mean_is_the_bias_and_sd_is_sigma() {
    // at 15 m/s the clamp at 3 m/s is 60 σ away: it never acts
    let model = PitotModel {
        noise_sd_mps: 0.2,
        bias_mps: -0.3,
        ..Default::default()
    };
    let mut pitot = Pitot::new(model, 0.02, 12).unwrap();
    let errors: Vec<f64> = times(0.02, 800.0)
        .filter_map(|t| pitot.sample(t, 15.0).map(|r| r - 15.0))
        .collect();
    assert_eq!(errors.len(), 40_000);
    assert_stats("pitot", &errors, -0.3, 0.2);
}

#[test]
fn analytic_gnss_mean_is_the_bias_and_sd_is_sigma_on_every_axis() {
    // default σ (1.5, 1.5, 3 m; 0.1 m/s) and latency (0.2 s), biases on every axis; the error
    // is taken against the truth at the fix's time of validity
    let model = GnssModel {
        position_bias_m: [1.0, -2.0, 0.5],
        velocity_bias_mps: [0.05, 0.0, -0.05],
        ..Default::default()
    };
    let truth = |t: f64| ([3.0 * t, -4.0 * t, -30.0], [3.0, -4.0, 0.0]);
    let mut gnss = Gnss::new(model, 0.2, 13).unwrap();
    let mut err = [const { Vec::new() }; 6];
    for t in times(0.2, 8000.0) {
        let (p, v) = truth(t);
        if let Some(fix) = gnss.sample(t, p, v) {
            let (pt, vt) = truth(fix.t_s);
            for a in 0..3 {
                err[a].push(fix.position_ned_m[a] - pt[a]);
                err[3 + a].push(fix.velocity_ned_mps[a] - vt[a]);
            }
        }
    }
    assert_eq!(err[0].len(), 39_999); // the last capture is still waiting out its latency
    let names = ["north", "east", "down"];
    for a in 0..3 {
        let p_name = format!("{} position", names[a]);
        let v_name = format!("{} velocity", names[a]);
        assert_stats(
            &p_name,
            &err[a],
            model.position_bias_m[a],
            model.position_noise_sd_m[a],
        );
        assert_stats(&v_name, &err[3 + a], model.velocity_bias_mps[a], 0.1);
    }
    // the axes are independent: sample correlation of north and east within 4/√n of 0
    let n = err[0].len() as f64;
    let (mn, sn) = mean_sd(&err[0]);
    let (me, se) = mean_sd(&err[1]);
    let rho = err[0]
        .iter()
        .zip(&err[1])
        .map(|(a, b)| (a - mn) * (b - me))
        .sum::<f64>()
        / (n * sn * se);
    assert!(rho.abs() < 4.0 / n.sqrt(), "{rho}");
}

#[test]
fn analytic_bias_random_walk_increments_have_sd_beta_root_period() {
    // σ = 0 and truth 0: reading k is the bias b_k; b_{k+1} − b_k ~ N(0, β² T)
    let beta = 0.05;
    let model = BarometerModel {
        noise_sd_m: 0.0,
        bias_walk_m_per_sqrt_s: beta,
        ..Default::default()
    };
    let mut baro = Barometer::new(model, 0.02, 14).unwrap();
    let readings: Vec<f64> = times(0.02, 800.02)
        .filter_map(|t| baro.sample(t, 0.0))
        .collect();
    assert_eq!(readings[0], 0.0); // the initial bias
    let inc: Vec<f64> = readings.windows(2).map(|w| w[1] - w[0]).collect();
    assert_eq!(inc.len(), 40_000);
    assert_stats("barometer bias walk", &inc, 0.0, beta * 0.02f64.sqrt());

    // the GNSS down position at 5 Hz, with the accessor checked against the next fix
    let model = GnssModel {
        position_noise_sd_m: [0.0; 3],
        position_bias_walk_m_per_sqrt_s: [0.0, 0.0, 0.3],
        ..GnssModel::perfect(5.0)
    };
    let mut gnss = Gnss::new(model, 0.2, 15).unwrap();
    let mut downs = Vec::new();
    for t in times(0.2, 8000.2) {
        let next_bias = gnss.position_bias_m();
        let fix = gnss.sample(t, [0.0; 3], [0.0; 3]).unwrap();
        assert_eq!(fix.position_ned_m[2], next_bias[2]);
        assert_eq!(fix.position_ned_m[..2], [0.0, 0.0]);
        downs.push(fix.position_ned_m[2]);
    }
    let inc: Vec<f64> = downs.windows(2).map(|w| w[1] - w[0]).collect();
    assert_eq!(inc.len(), 40_000);
    assert_stats("gnss down bias walk", &inc, 0.0, 0.3 * 0.2f64.sqrt());
}

// ---------------------------------------------------------------------------------------------
// timing

/// Reading times of a sensor over `[0, end_s)`.
fn reading_times(mut read: impl FnMut(f64) -> bool, step_s: f64, end_s: f64) -> Vec<f64> {
    times(step_s, end_s).filter(|&t| read(t)).collect()
}

#[test]
fn analytic_rate_is_the_sensors_own_whatever_the_step() {
    // instant k/rate is captured within half a step of it, so over [0, 10 − T/2) there are
    // exactly 10·rate readings (instants 0 … 10 − T), and consecutive readings are T apart
    // within one step (exactly T when the step divides T)
    // (0.008 puts a call window's end exactly on an instant, where `late · rate` rounds just
    // below the integer: a scheduler that trusted it captured that instant twice)
    for step in [0.02, 0.01, 0.008, 0.003, 0.001] {
        let mut baro = Barometer::new(BarometerModel::perfect(50.0), step, 1).unwrap();
        let mut pitot = Pitot::new(PitotModel::perfect(50.0), step, 2).unwrap();
        let mut gnss = Gnss::new(GnssModel::perfect(5.0), step, 3).unwrap();
        let b = reading_times(|t| baro.sample(t, 1.0).is_some(), step, 10.0 - 0.01);
        let p = reading_times(|t| pitot.sample(t, 9.0).is_some(), step, 10.0 - 0.01);
        let g = reading_times(
            |t| gnss.sample(t, [0.0; 3], [0.0; 3]).is_some(),
            step,
            10.0 - 0.1,
        );
        assert_eq!((b.len(), p.len(), g.len()), (500, 500, 50), "step {step}");
        for (readings, period) in [(&b, 0.02), (&p, 0.02), (&g, 0.2)] {
            for w in readings.windows(2) {
                let gap = w[1] - w[0];
                // divisible steps: the gap is a whole number of steps, computed from k·step
                let tol = if ((period / step) - (period / step).round()).abs() < 1e-9 {
                    1e-9
                } else {
                    step + 1e-9
                };
                assert!((gap - period).abs() <= tol, "step {step}: gap {gap}");
            }
        }
    }
}

#[test]
fn analytic_latency_reports_the_truth_of_latency_ago() {
    // zero noise, ramp truths: the reading at t is the ramp at t − L
    let step = 0.01;
    let baro_model = BarometerModel {
        latency_s: 0.1,
        ..BarometerModel::perfect(50.0)
    };
    let mut baro = Barometer::new(baro_model, step, 1).unwrap();
    let pitot_model = PitotModel {
        latency_s: 0.06,
        ..PitotModel::perfect(50.0)
    };
    let mut pitot = Pitot::new(pitot_model, step, 2).unwrap();
    let mut gnss = Gnss::new(
        GnssModel {
            latency_s: 0.2,
            ..GnssModel::perfect(5.0)
        },
        step,
        3,
    )
    .unwrap();
    let ramp_p = |t: f64| [1.0 + 2.0 * t, -3.0 * t, -10.0 - 0.5 * t];
    let ramp_v = |t: f64| [2.0 + t, -3.0, -0.5];
    let (mut nb, mut np, mut ng) = (0, 0, 0);
    let mut first = [f64::NAN; 3];
    for t in times(step, 10.0) {
        if let Some(r) = baro.sample(t, 2.0 + 3.0 * t) {
            // t − L is t_capture up to the rounding of k·step (≤ 1e-15 s here, ×3 m/s)
            assert!((r - (2.0 + 3.0 * (t - 0.1))).abs() < 1e-12, "t {t}: {r}");
            first[0] = first[0].min(t);
            nb += 1;
        }
        if let Some(r) = pitot.sample(t, 5.0 + 2.0 * t) {
            assert!((r - (5.0 + 2.0 * (t - 0.06))).abs() < 1e-12, "t {t}: {r}");
            first[1] = first[1].min(t);
            np += 1;
        }
        if let Some(fix) = gnss.sample(t, ramp_p(t), ramp_v(t)) {
            assert!((fix.t_s - (t - 0.2)).abs() < 1e-12, "t {t}: {}", fix.t_s);
            // the fix is the truth at its time of validity, bit for bit
            assert_eq!(fix.position_ned_m, ramp_p(fix.t_s));
            assert_eq!(fix.velocity_ned_mps, ramp_v(fix.t_s));
            first[2] = first[2].min(t);
            ng += 1;
        }
    }
    // nothing before the first latency has passed
    for (f, l) in first.iter().zip([0.1, 0.06, 0.2]) {
        assert!((f - l).abs() < 1e-12, "{first:?}");
    }
    // captures at k·T up to 10 − T, those with k·T + L < 10 reported
    assert_eq!((nb, np, ng), (495, 497, 49));
}

#[test]
fn analytic_latency_off_the_step_grid_rounds_to_the_nearest_step() {
    // 0.1025 s and 0.1075 s at a 0.01 s step: reported after 0.10 s and 0.11 s
    for (latency, delay) in [(0.1025, 0.10), (0.1075, 0.11)] {
        let model = BarometerModel {
            latency_s: latency,
            ..BarometerModel::perfect(50.0)
        };
        let mut baro = Barometer::new(model, 0.01, 1).unwrap();
        let mut n = 0;
        for t in times(0.01, 2.0) {
            if let Some(r) = baro.sample(t, t) {
                assert!(
                    (t - r - delay).abs() < 1e-12,
                    "L {latency}: t {t}, read {r}"
                );
                n += 1;
            }
        }
        assert!(n > 80);
    }
}

#[test]
fn analytic_longest_latency_loses_no_reading() {
    // the buffer holds (capacity − 2) periods: 1.24 s at 50 Hz. Steps that do not divide the
    // period jitter the captures by up to a step; at 0.019825 s the full capacity is in use
    // (64 captures waiting at once), so a buffer one shorter would drop readings
    let max = (SENSOR_DELAY_CAPACITY - 2) as f64 / 50.0;
    assert_eq!(max, 1.24);
    for step in [0.02, 0.003, 0.019825] {
        let model = BarometerModel {
            latency_s: max,
            ..BarometerModel::perfect(50.0)
        };
        let mut baro = Barometer::new(model, step, 1).unwrap();
        let mut values = Vec::new();
        for t in times(step, 20.0) {
            if let Some(r) = baro.sample(t, t) {
                // the reading is its capture time; reported max ± half a step later
                assert!(
                    (t - r - max).abs() <= 0.5 * step + 1e-9,
                    "step {step}: {t} {r}"
                );
                values.push(r);
            }
        }
        // captures every T (within one step): none missing
        for w in values.windows(2) {
            assert!((w[1] - w[0] - 0.02).abs() <= step + 1e-9, "{w:?}");
        }
        assert!(values.len() >= 935, "{}", values.len()); // (20 − 1.24 − 0.02) · 50 ≈ 937
    }
}

#[test]
fn analytic_quantisation_rounds_to_the_nearest_step() {
    let step = 0.01;
    let baro_model = BarometerModel {
        quantum_m: Some(0.1),
        ..BarometerModel::perfect(100.0)
    };
    let mut baro = Barometer::new(baro_model, step, 1).unwrap();
    // hand values: nearest multiple of 0.1
    for (k, (h, q)) in [
        (1.26, 1.3),
        (1.24, 1.2),
        (-0.26, -0.3),
        (-0.24, -0.2),
        (7.0, 7.0),
    ]
    .into_iter()
    .enumerate()
    {
        let r = baro.sample(k as f64 * step, h).unwrap();
        assert!((r - q).abs() < 1e-12, "{h} read {r}, expected {q}");
    }
    // a sweep: within half a quantum of the truth, on the grid
    for k in 0..2000 {
        let h = -13.7 + 0.0137 * k as f64;
        let r = baro.sample((k + 10) as f64 * step, h).unwrap();
        assert!((r - h).abs() <= 0.05 + 1e-12, "{h} read {r}");
        assert!(((r / 0.1) - (r / 0.1).round()).abs() < 1e-9, "{r}");
    }
    let pitot_model = PitotModel {
        quantum_mps: Some(0.5),
        ..PitotModel::perfect(100.0)
    };
    let mut pitot = Pitot::new(pitot_model, step, 1).unwrap();
    assert_eq!(pitot.sample(0.0, 12.3), Some(12.5));
    assert_eq!(pitot.sample(0.01, 12.2), Some(12.0));
    let gnss_model = GnssModel {
        position_quantum_m: Some(0.25),
        velocity_quantum_mps: Some(0.01),
        ..GnssModel::perfect(100.0)
    };
    let mut gnss = Gnss::new(gnss_model, step, 1).unwrap();
    let fix = gnss
        .sample(0.0, [10.1, -3.4, -0.13], [1.234, -0.005_1, 0.0])
        .unwrap();
    assert_eq!(fix.position_ned_m, [10.0, -3.5, -0.25]);
    for (v, q) in fix.velocity_ned_mps.iter().zip([1.23, -0.01, 0.0]) {
        assert!((v - q).abs() < 1e-12, "{v} vs {q}");
    }
}

#[test]
fn analytic_pitot_reads_the_magnitude_and_zero_below_the_minimum() {
    let model = PitotModel {
        min_airspeed_mps: 3.0,
        ..PitotModel::perfect(100.0)
    };
    let mut pitot = Pitot::new(model, 0.01, 1).unwrap();
    let cases = [
        (2.9, 0.0),
        (3.0, 3.0),
        (3.1, 3.1),
        (-5.0, 5.0),
        (-2.0, 0.0),
        (0.0, 0.0),
    ];
    for (k, (v, expected)) in cases.into_iter().enumerate() {
        assert_eq!(pitot.sample(k as f64 * 0.01, v), Some(expected), "{v}");
    }
    // with noise the reading is never negative, even with no minimum
    let model = PitotModel {
        noise_sd_mps: 0.2,
        min_airspeed_mps: 0.0,
        ..Default::default()
    };
    let mut pitot = Pitot::new(model, 0.02, 2).unwrap();
    let readings: Vec<f64> = times(0.02, 100.0)
        .filter_map(|t| pitot.sample(t, 0.1))
        .collect();
    assert!(readings.iter().all(|&r| r >= 0.0));
    // P(0.1 + 0.2 n < 0) = Φ(−0.5) = 0.3085: about 1543 of 5000 read 0 (sd 33)
    let zeros = readings.iter().filter(|&&r| r == 0.0).count();
    assert!((zeros as f64 - 1542.7).abs() < 4.0 * 32.7, "{zeros}");
}

// ---------------------------------------------------------------------------------------------
// determinism

#[test]
fn analytic_same_seed_same_readings() {
    let run_baro = |seed| {
        let mut b = Barometer::new(BarometerModel::default(), 0.01, seed).unwrap();
        times(0.01, 10.0)
            .filter_map(|t| b.sample(t, 5.0 * t))
            .map(f64::to_bits)
            .collect::<Vec<_>>()
    };
    let run_pitot = |seed| {
        let mut p = Pitot::new(PitotModel::default(), 0.01, seed).unwrap();
        times(0.01, 10.0)
            .filter_map(|t| p.sample(t, 10.0 + t))
            .map(f64::to_bits)
            .collect::<Vec<_>>()
    };
    let run_gnss = |seed| {
        let mut g = Gnss::new(GnssModel::default(), 0.01, seed).unwrap();
        times(0.01, 10.0)
            .filter_map(|t| g.sample(t, [t, 2.0 * t, -3.0], [1.0, 2.0, 0.0]))
            .flat_map(|f| {
                let mut bits = [f.t_s.to_bits(); 7];
                for a in 0..3 {
                    bits[1 + a] = f.position_ned_m[a].to_bits();
                    bits[4 + a] = f.velocity_ned_mps[a].to_bits();
                }
                bits
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run_baro(7), run_baro(7));
    assert_ne!(run_baro(7), run_baro(8));
    assert_eq!(run_pitot(7), run_pitot(7));
    assert_ne!(run_pitot(7), run_pitot(8));
    assert_eq!(run_gnss(7), run_gnss(7));
    assert_ne!(run_gnss(7), run_gnss(8));
}

#[test]
fn analytic_sensors_with_the_same_seed_draw_independent_noise() {
    // a barometer and a pitot given the same seed and σ: their errors are uncorrelated
    // (sample correlation within 4/√n of 0), not the same stream
    let mut baro = Barometer::new(
        BarometerModel {
            noise_sd_m: 1.0,
            ..Default::default()
        },
        0.02,
        5,
    )
    .unwrap();
    let mut pitot = Pitot::new(
        PitotModel {
            noise_sd_mps: 1.0,
            ..Default::default()
        },
        0.02,
        5,
    )
    .unwrap();
    let (mut eb, mut ep) = (Vec::new(), Vec::new());
    for t in times(0.02, 400.0) {
        eb.push(baro.sample(t, 100.0).unwrap() - 100.0);
        ep.push(pitot.sample(t, 100.0).unwrap() - 100.0);
    }
    let n = eb.len() as f64;
    let ((mb, sb), (mp, sp)) = (mean_sd(&eb), mean_sd(&ep));
    let rho = eb
        .iter()
        .zip(&ep)
        .map(|(a, b)| (a - mb) * (b - mp))
        .sum::<f64>()
        / (n * sb * sp);
    assert!(rho.abs() < 4.0 / n.sqrt(), "{rho}");
}

// ---------------------------------------------------------------------------------------------
// the fix's helpers

#[test]
fn analytic_gnss_fix_ground_speed_and_course() {
    let fix = |vn: f64, ve: f64| GnssFix {
        t_s: 0.0,
        position_ned_m: [0.0; 3],
        velocity_ned_mps: [vn, ve, 7.0],
    };
    assert_eq!(fix(3.0, 4.0).ground_speed_mps(), 5.0);
    assert_eq!(fix(3.0, 4.0).course_rad(), 4.0f64.atan2(3.0));
    assert_eq!(fix(2.0, 0.0).course_rad(), 0.0); // north
    assert_eq!(fix(0.0, 2.0).course_rad(), PI / 2.0); // east
    assert_eq!(fix(0.0, -2.0).course_rad(), -PI / 2.0); // west
    assert_eq!(fix(-2.0, 0.0).course_rad(), PI); // south
    assert_eq!(fix(-1.0, -1.0).course_rad(), -3.0 * PI / 4.0);
    assert_eq!(fix(-1.0, -1.0).ground_speed_mps(), 2f64.sqrt());
}

// ---------------------------------------------------------------------------------------------
// bad input

/// The field name and offending value an error carries.
fn name_value(e: &EstimationError) -> (&'static str, f64) {
    match *e {
        EstimationError::NonFinite { name, value }
        | EstimationError::NotPositive { name, value }
        | EstimationError::Negative { name, value } => (name, value),
        EstimationError::RateAboveStepRate { name, rate_hz, .. } => (name, rate_hz),
        EstimationError::LatencyBeyondCapacity {
            name, latency_s, ..
        } => (name, latency_s),
        ref other => panic!("unexpected error {other}"),
    }
}

/// `got` is an error of `expected`'s variant naming the same field and value (NaN matches NaN),
/// and its message is lower case and names the field.
fn assert_error<T: std::fmt::Debug>(got: Result<T, EstimationError>, expected: EstimationError) {
    let e = got.expect_err("an error");
    assert_eq!(
        std::mem::discriminant(&e),
        std::mem::discriminant(&expected),
        "{e} vs {expected}"
    );
    let ((n1, v1), (n2, v2)) = (name_value(&e), name_value(&expected));
    assert_eq!(n1, n2, "{e}");
    assert!(
        v1.to_bits() == v2.to_bits() || (v1.is_nan() && v2.is_nan()),
        "{e}"
    );
    let msg = e.to_string();
    assert!(
        msg.starts_with(n1) && msg.contains(&format!("{v1}")),
        "{msg}"
    );
    assert!(msg.chars().next().unwrap().is_lowercase(), "{msg}");
}

use EstimationError::{LatencyBeyondCapacity, Negative, NonFinite, NotPositive, RateAboveStepRate};

fn non_finite(name: &'static str, value: f64) -> EstimationError {
    NonFinite { name, value }
}

#[test]
fn bad_input_barometer_model_fields() {
    let ok = BarometerModel::default();
    let nan = f64::NAN;
    let cases = [
        (
            BarometerModel { rate_hz: nan, ..ok },
            non_finite("barometer rate", nan),
        ),
        (
            BarometerModel { rate_hz: 0.0, ..ok },
            NotPositive {
                name: "barometer rate",
                value: 0.0,
            },
        ),
        (
            BarometerModel {
                rate_hz: -50.0,
                ..ok
            },
            NotPositive {
                name: "barometer rate",
                value: -50.0,
            },
        ),
        (
            BarometerModel {
                noise_sd_m: nan,
                ..ok
            },
            non_finite("barometer noise sd", nan),
        ),
        (
            BarometerModel {
                noise_sd_m: -0.3,
                ..ok
            },
            Negative {
                name: "barometer noise sd",
                value: -0.3,
            },
        ),
        (
            BarometerModel {
                bias_m: f64::INFINITY,
                ..ok
            },
            non_finite("barometer bias", f64::INFINITY),
        ),
        (
            BarometerModel {
                bias_walk_m_per_sqrt_s: nan,
                ..ok
            },
            non_finite("barometer bias walk", nan),
        ),
        (
            BarometerModel {
                bias_walk_m_per_sqrt_s: -0.01,
                ..ok
            },
            Negative {
                name: "barometer bias walk",
                value: -0.01,
            },
        ),
        (
            BarometerModel {
                latency_s: nan,
                ..ok
            },
            non_finite("barometer latency", nan),
        ),
        (
            BarometerModel {
                latency_s: -0.02,
                ..ok
            },
            Negative {
                name: "barometer latency",
                value: -0.02,
            },
        ),
        (
            // 50 Hz: at most 62 periods, 1.24 s
            BarometerModel {
                latency_s: 1.25,
                ..ok
            },
            LatencyBeyondCapacity {
                name: "barometer latency",
                latency_s: 1.25,
                max_s: 1.24,
                rate_hz: 50.0,
            },
        ),
        (
            BarometerModel {
                quantum_m: Some(0.0),
                ..ok
            },
            NotPositive {
                name: "barometer quantum",
                value: 0.0,
            },
        ),
        (
            BarometerModel {
                quantum_m: Some(-0.1),
                ..ok
            },
            NotPositive {
                name: "barometer quantum",
                value: -0.1,
            },
        ),
        (
            BarometerModel {
                quantum_m: Some(nan),
                ..ok
            },
            non_finite("barometer quantum", nan),
        ),
    ];
    for (model, expected) in cases {
        assert_error(model.validate(), expected);
        assert_error(Barometer::new(model, 0.01, 1), expected);
    }
    // a negative bias is a bias, and the longest latency fits
    Barometer::new(
        BarometerModel {
            bias_m: -2.0,
            latency_s: 1.24,
            ..ok
        },
        0.01,
        1,
    )
    .unwrap();
    assert_eq!(
        Barometer::new(
            BarometerModel {
                latency_s: 1.25,
                ..ok
            },
            0.01,
            1
        )
        .unwrap_err(),
        LatencyBeyondCapacity {
            name: "barometer latency",
            latency_s: 1.25,
            max_s: 1.24,
            rate_hz: 50.0
        }
    );
}

#[test]
fn bad_input_sensor_steps() {
    for step in [0.0, -0.01] {
        let expected = |name| NotPositive { name, value: step };
        assert_error(
            Barometer::new(BarometerModel::default(), step, 1),
            expected("barometer step"),
        );
        assert_error(
            Pitot::new(PitotModel::default(), step, 1),
            expected("pitot step"),
        );
        assert_error(
            Gnss::new(GnssModel::default(), step, 1),
            expected("gnss step"),
        );
    }
    for step in [f64::NAN, f64::INFINITY] {
        assert_error(
            Barometer::new(BarometerModel::default(), step, 1),
            non_finite("barometer step", step),
        );
        assert_error(
            Pitot::new(PitotModel::default(), step, 1),
            non_finite("pitot step", step),
        );
        assert_error(
            Gnss::new(GnssModel::default(), step, 1),
            non_finite("gnss step", step),
        );
    }
    // a sensor cannot read faster than it is called: 50 Hz needs a step of 0.02 s or less
    let above = |name, rate_hz, step_s| RateAboveStepRate {
        name,
        rate_hz,
        step_s,
    };
    assert_error(
        Barometer::new(BarometerModel::default(), 0.021, 1),
        above("barometer rate", 50.0, 0.021),
    );
    assert_error(
        Pitot::new(PitotModel::default(), 0.05, 1),
        above("pitot rate", 50.0, 0.05),
    );
    assert_error(
        Gnss::new(GnssModel::default(), 0.25, 1),
        above("gnss rate", 5.0, 0.25),
    );
    assert_eq!(
        Gnss::new(GnssModel::default(), 0.25, 1).unwrap_err(),
        above("gnss rate", 5.0, 0.25)
    );
    Barometer::new(BarometerModel::default(), 0.02, 1).unwrap();
    Gnss::new(GnssModel::default(), 0.2, 1).unwrap();
}

#[test]
fn bad_input_pitot_model_fields() {
    let ok = PitotModel::default();
    let nan = f64::NAN;
    let cases = [
        (
            PitotModel { rate_hz: nan, ..ok },
            non_finite("pitot rate", nan),
        ),
        (
            PitotModel {
                rate_hz: -1.0,
                ..ok
            },
            NotPositive {
                name: "pitot rate",
                value: -1.0,
            },
        ),
        (
            PitotModel {
                noise_sd_mps: nan,
                ..ok
            },
            non_finite("pitot noise sd", nan),
        ),
        (
            PitotModel {
                noise_sd_mps: -0.2,
                ..ok
            },
            Negative {
                name: "pitot noise sd",
                value: -0.2,
            },
        ),
        (
            PitotModel {
                bias_mps: f64::NEG_INFINITY,
                ..ok
            },
            non_finite("pitot bias", f64::NEG_INFINITY),
        ),
        (
            PitotModel {
                bias_walk_mps_per_sqrt_s: -1.0,
                ..ok
            },
            Negative {
                name: "pitot bias walk",
                value: -1.0,
            },
        ),
        (
            PitotModel {
                bias_walk_mps_per_sqrt_s: nan,
                ..ok
            },
            non_finite("pitot bias walk", nan),
        ),
        (
            PitotModel {
                latency_s: nan,
                ..ok
            },
            non_finite("pitot latency", nan),
        ),
        (
            PitotModel {
                latency_s: -0.1,
                ..ok
            },
            Negative {
                name: "pitot latency",
                value: -0.1,
            },
        ),
        (
            PitotModel {
                latency_s: 2.0,
                ..ok
            },
            LatencyBeyondCapacity {
                name: "pitot latency",
                latency_s: 2.0,
                max_s: 1.24,
                rate_hz: 50.0,
            },
        ),
        (
            PitotModel {
                quantum_mps: Some(-0.5),
                ..ok
            },
            NotPositive {
                name: "pitot quantum",
                value: -0.5,
            },
        ),
        (
            PitotModel {
                quantum_mps: Some(f64::INFINITY),
                ..ok
            },
            non_finite("pitot quantum", f64::INFINITY),
        ),
        (
            PitotModel {
                min_airspeed_mps: nan,
                ..ok
            },
            non_finite("pitot min airspeed", nan),
        ),
        (
            PitotModel {
                min_airspeed_mps: -3.0,
                ..ok
            },
            Negative {
                name: "pitot min airspeed",
                value: -3.0,
            },
        ),
    ];
    for (model, expected) in cases {
        assert_error(model.validate(), expected);
        assert_error(Pitot::new(model, 0.01, 1), expected);
    }
}

#[test]
fn bad_input_gnss_model_fields() {
    let ok = GnssModel::default();
    let nan = f64::NAN;
    let mut cases = vec![
        (
            GnssModel { rate_hz: nan, ..ok },
            non_finite("gnss rate", nan),
        ),
        (
            GnssModel { rate_hz: 0.0, ..ok },
            NotPositive {
                name: "gnss rate",
                value: 0.0,
            },
        ),
        (
            GnssModel {
                latency_s: nan,
                ..ok
            },
            non_finite("gnss latency", nan),
        ),
        (
            GnssModel {
                latency_s: -0.2,
                ..ok
            },
            Negative {
                name: "gnss latency",
                value: -0.2,
            },
        ),
        (
            // 5 Hz: at most 62 periods, 12.4 s
            GnssModel {
                latency_s: 12.5,
                ..ok
            },
            LatencyBeyondCapacity {
                name: "gnss latency",
                latency_s: 12.5,
                max_s: 12.4,
                rate_hz: 5.0,
            },
        ),
        (
            GnssModel {
                position_quantum_m: Some(0.0),
                ..ok
            },
            NotPositive {
                name: "gnss position quantum",
                value: 0.0,
            },
        ),
        (
            GnssModel {
                velocity_quantum_mps: Some(nan),
                ..ok
            },
            non_finite("gnss velocity quantum", nan),
        ),
    ];
    // every axis of every per-axis field
    let axes = ["north", "east", "down"];
    let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
    for (a, ax) in axes.into_iter().enumerate() {
        let with = |f: &dyn Fn(&mut GnssModel)| {
            let mut m = ok;
            f(&mut m);
            m
        };
        let set = |v: f64| [0, 1, 2].map(|i| if i == a { v } else { 0.5 });
        for quantity in ["position", "velocity"] {
            let pos = quantity == "position";
            let sd_name = leak(format!("gnss {ax} {quantity} noise sd"));
            let bias_name = leak(format!("gnss {ax} {quantity} bias"));
            let walk_name = leak(format!("gnss {ax} {quantity} bias walk"));
            cases.push((
                with(&|m| {
                    if pos {
                        m.position_noise_sd_m = set(nan)
                    } else {
                        m.velocity_noise_sd_mps = set(nan)
                    }
                }),
                non_finite(sd_name, nan),
            ));
            cases.push((
                with(&|m| {
                    if pos {
                        m.position_noise_sd_m = set(-1.5)
                    } else {
                        m.velocity_noise_sd_mps = set(-1.5)
                    }
                }),
                Negative {
                    name: sd_name,
                    value: -1.5,
                },
            ));
            cases.push((
                with(&|m| {
                    if pos {
                        m.position_bias_m = set(f64::INFINITY)
                    } else {
                        m.velocity_bias_mps = set(f64::INFINITY)
                    }
                }),
                non_finite(bias_name, f64::INFINITY),
            ));
            cases.push((
                with(&|m| {
                    if pos {
                        m.position_bias_walk_m_per_sqrt_s = set(-0.1)
                    } else {
                        m.velocity_bias_walk_mps_per_sqrt_s = set(-0.1)
                    }
                }),
                Negative {
                    name: walk_name,
                    value: -0.1,
                },
            ));
            cases.push((
                with(&|m| {
                    if pos {
                        m.position_bias_walk_m_per_sqrt_s = set(nan)
                    } else {
                        m.velocity_bias_walk_mps_per_sqrt_s = set(nan)
                    }
                }),
                non_finite(walk_name, nan),
            ));
        }
    }
    assert_eq!(cases.len(), 7 + 3 * 2 * 5);
    for (model, expected) in cases {
        assert_error(model.validate(), expected);
        assert_error(Gnss::new(model, 0.01, 1), expected);
    }
    // the longest latency at 5 Hz fits
    Gnss::new(
        GnssModel {
            latency_s: 12.4,
            ..ok
        },
        0.01,
        1,
    )
    .unwrap();
}

#[test]
fn bad_input_non_finite_truth_gives_no_reading_and_changes_nothing() {
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let step = 0.01;
    let mut baro = Barometer::new(
        BarometerModel {
            latency_s: 0.04,
            bias_walk_m_per_sqrt_s: 0.1,
            ..Default::default()
        },
        step,
        1,
    )
    .unwrap();
    let mut pitot = Pitot::new(PitotModel::default(), step, 2).unwrap();
    let mut gnss = Gnss::new(GnssModel::default(), step, 3).unwrap();
    for t in times(step, 0.595) {
        baro.sample(t, 10.0);
        pitot.sample(t, 10.0);
        gnss.sample(t, [1.0; 3], [1.0; 3]);
    }
    // t = 0.6 is a capture instant of all three and a report instant of the barometer
    let t = 0.6;
    let (b0, p0, g0) = (baro.clone(), pitot.clone(), gnss.clone());
    for x in bad {
        assert_eq!(baro.sample(x, 10.0), None);
        assert_eq!(baro.sample(t, x), None);
        assert_eq!(pitot.sample(x, 10.0), None);
        assert_eq!(pitot.sample(t, x), None);
        assert_eq!(gnss.sample(x, [1.0; 3], [1.0; 3]), None);
        for a in 0..3 {
            let mut v = [1.0; 3];
            v[a] = x;
            assert_eq!(gnss.sample(t, v, [1.0; 3]), None);
            assert_eq!(gnss.sample(t, [1.0; 3], v), None);
        }
        assert_eq!(baro, b0);
        assert_eq!(pitot, p0);
        assert_eq!(gnss, g0);
    }
    // the readings due then come on the next valid call, as from the untouched copies
    let (mut b1, mut p1) = (b0.clone(), p0.clone());
    assert_eq!(baro.sample(t, 10.0), b1.sample(t, 10.0));
    assert!(baro.sample(t + step, 10.0).is_none()); // 50 Hz: next report at t + 0.02
    assert_eq!(pitot.sample(t, 10.0), p1.sample(t, 10.0));
    assert!(b1.sample(t, 10.0).is_none()); // nothing twice
    let mut g1 = g0.clone();
    let due = gnss.sample(t, [1.0; 3], [1.0; 3]);
    assert!(due.is_some());
    assert_eq!(due, g1.sample(t, [1.0; 3], [1.0; 3]));
}
