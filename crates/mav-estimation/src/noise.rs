//! Noise covariances `Sz` and `Sw` from static recordings, as the thesis
//! measured them with the IMU at rest at 0, 45 and 90° (ch.5 sec. 1.4).
//!
//! ```text
//! Sz  = sample variance of the accelerometer angle y_k at rest
//!
//! gyro at rest: u_k = b_k + n_k,   n white (variance σ²),
//!               b_{k+1} = b_k + w_k (random walk, increment variance q)
//! process noise of the pitch model x = [θ, b]:
//!   w_θ = −dt n_k,   w_b = w_k   ⇒   Sw = diag(dt² σ², q)
//!
//! σ² and q from two difference statistics (Allan-type, window M ≥ 2):
//!   D₁ = mean (u_{k+1} − u_k)²                     → E D₁ = 2σ² + q
//!   D_M = mean (m_{j+1} − m_j)², m_j = mean of window j (non-overlapping)
//!                                                  → E D_M = 2σ²/M + q (2M² + 1)/(3M)
//! ```
//!
//! The two expectations are solved for σ² and q (q is clamped at zero when
//! noise makes it negative). The cross term of `Sw` is zero in this model;
//! the thesis's printed `Sw` has a large one (correlation 0.94) whose origin
//! is not given, so it is not reproduced here.

use crate::math::{finite, positive};
use crate::{EstimationError, Result};

/// Count, mean and unbiased variance of a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleStats {
    /// Number of samples.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Unbiased sample variance (divisor `count − 1`).
    pub variance: f64,
}

/// Mean and variance (Welford's algorithm).
///
/// # Errors
/// [`EstimationError::TooFewSamples`] for fewer than 2 samples,
/// [`EstimationError::NonFinite`] for a non-finite sample.
pub fn sample_stats(samples: &[f64]) -> Result<SampleStats> {
    if samples.len() < 2 {
        return Err(EstimationError::TooFewSamples {
            needed: 2,
            got: samples.len(),
        });
    }
    let (mut mean, mut m2) = (0.0, 0.0);
    for (i, &x) in samples.iter().enumerate() {
        finite("sample", x)?;
        let d = x - mean;
        mean += d / (i + 1) as f64;
        m2 += d * (x - mean);
    }
    Ok(SampleStats {
        count: samples.len(),
        mean,
        variance: m2 / (samples.len() - 1) as f64,
    })
}

/// `Sz`: the variance of accelerometer angles recorded at rest.
///
/// # Errors
/// As [`sample_stats`].
pub fn measurement_noise(accel_angles_rad: &[f64]) -> Result<f64> {
    Ok(sample_stats(accel_angles_rad)?.variance)
}

/// Process noise estimated from a static gyro recording.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProcessNoise {
    /// `Sw = diag(dt² σ², q)` for the pitch model at the recording's `dt`.
    pub sw: [[f64; 2]; 2],
    /// Gyro white-noise variance per sample σ², (rad/s)².
    pub white_variance: f64,
    /// Bias random-walk increment variance per sample q, (rad/s)².
    pub bias_walk_variance: f64,
    /// Mean gyro reading (the bias estimate), rad/s.
    pub mean_rps: f64,
}

/// Estimates `Sw` from a gyro recording at rest sampled every `dt_s`, with
/// the Allan-type window `window` (samples; a few hundred suits a minute
/// at 50 Hz).
///
/// # Errors
/// [`EstimationError::NotPositive`] for `dt <= 0`,
/// [`EstimationError::TooFewSamples`] for `window < 2` (needed 2) or fewer
/// than four windows of data, [`EstimationError::NonFinite`] for a
/// non-finite sample.
pub fn process_noise(gyro_rps: &[f64], dt_s: f64, window: usize) -> Result<ProcessNoise> {
    positive("dt", dt_s)?;
    if window < 2 {
        return Err(EstimationError::TooFewSamples {
            needed: 2,
            got: window,
        });
    }
    let needed = 4 * window;
    if gyro_rps.len() < needed {
        return Err(EstimationError::TooFewSamples {
            needed,
            got: gyro_rps.len(),
        });
    }
    let stats = sample_stats(gyro_rps)?;
    // D₁
    let mut d1 = 0.0;
    for pair in gyro_rps.windows(2) {
        let d = pair[1] - pair[0];
        d1 += d * d;
    }
    d1 /= (gyro_rps.len() - 1) as f64;
    // D_M
    let mf = window as f64;
    let mut previous: Option<f64> = None;
    let (mut dm, mut count) = (0.0, 0usize);
    for chunk in gyro_rps.chunks_exact(window) {
        let mean = chunk.iter().sum::<f64>() / mf;
        if let Some(p) = previous {
            dm += (mean - p) * (mean - p);
            count += 1;
        }
        previous = Some(mean);
    }
    dm /= count as f64;
    finite("difference statistic", dm)?;
    // [2, 1; 2/M, (2M²+1)/(3M)] [σ², q]ᵀ = [D₁, D_M]ᵀ
    let (a11, a12, a21, a22) = (2.0, 1.0, 2.0 / mf, (2.0 * mf * mf + 1.0) / (3.0 * mf));
    let det = a11 * a22 - a12 * a21;
    let mut sigma2 = (d1 * a22 - a12 * dm) / det;
    let mut q = (a11 * dm - a21 * d1) / det;
    if q < 0.0 {
        q = 0.0;
        sigma2 = d1 / 2.0;
    }
    if sigma2 < 0.0 {
        sigma2 = 0.0;
    }
    Ok(ProcessNoise {
        sw: [[dt_s * dt_s * sigma2, 0.0], [0.0, q]],
        white_variance: sigma2,
        bias_walk_variance: q,
        mean_rps: stats.mean,
    })
}

/// One static recording: accelerometer angles and gyro rates at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticRecording<'a> {
    /// Accelerometer angle samples, rad.
    pub accel_angles_rad: &'a [f64],
    /// Gyro rate samples about the same axis, rad/s.
    pub gyro_rps: &'a [f64],
}

/// `Sz` and `Sw` from several static recordings (the thesis used 0, 45 and
/// 90°).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseEstimate {
    /// The largest `Sz` of the recordings.
    pub sz: f64,
    /// Entry-wise largest `Sw` of the recordings.
    pub sw: [[f64; 2]; 2],
    /// Number of recordings used.
    pub recordings: usize,
}

/// The conservative envelope (largest variance) of `Sz` and `Sw` over the
/// recordings, all sampled every `dt_s`.
///
/// # Errors
/// [`EstimationError::TooFewSamples`] for no recordings, and the errors of
/// [`measurement_noise`] and [`process_noise`].
pub fn estimate_noise(
    recordings: &[StaticRecording<'_>],
    dt_s: f64,
    window: usize,
) -> Result<NoiseEstimate> {
    if recordings.is_empty() {
        return Err(EstimationError::TooFewSamples { needed: 1, got: 0 });
    }
    let mut sz = 0.0_f64;
    let mut sw = [[0.0_f64; 2]; 2];
    for r in recordings {
        sz = sz.max(measurement_noise(r.accel_angles_rad)?);
        let p = process_noise(r.gyro_rps, dt_s, window)?;
        for (row, new_row) in sw.iter_mut().zip(p.sw.iter()) {
            for (v, &n) in row.iter_mut().zip(new_row.iter()) {
                *v = v.max(n);
            }
        }
    }
    Ok(NoiseEstimate {
        sz,
        sw,
        recordings: recordings.len(),
    })
}
