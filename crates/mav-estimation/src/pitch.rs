//! The thesis's two-state pitch Kalman filter (chapter 5, sec. 1.4, Fig 5.4;
//! docs/model.md#kalman).
//!
//! ```text
//! state    x = [angle θ, gyro bias b]ᵀ, input u = gyro rate, measurement y = accelerometer angle
//! A = [[1, −dt], [0, 1]],  B = [dt, 0]ᵀ,  C = [1, 0]
//! Sz = 0.012,  Sw = [[0.00005, 0.00089], [0.00089, 0.01788]],  P₀ = Sw
//!
//! Simon (2001) one-step-predictor form, as the thesis's Fig 5.4:
//!   x̂  ← A x̂ + B u                     (θ ← θ + dt (u − b))
//!   Inn = y − C x̂                      (= y − θ)
//!   s   = C P Cᵀ + Sz                  (= P00 + Sz)
//!   K   = A P Cᵀ / s                   (= [P00 − dt P10, P10]ᵀ / s)
//!   x̂  ← x̂ + K Inn
//!   P   ← A P Aᵀ − (A P Cᵀ)(A P Cᵀ)ᵀ / s + Sw
//!
//! Textbook form (predict, then update):
//!   x̂⁻ = A x̂ + B u,   P⁻ = A P Aᵀ + Sw
//!   K  = P⁻ Cᵀ / (C P⁻ Cᵀ + Sz)
//!   x̂  = x̂⁻ + K (y − C x̂⁻),   P = (I − K C) P⁻
//! ```
//!
//! Both forms run the same Riccati recursion; at steady state the Simon gain
//! is `A` times the textbook gain: `K_simon = [K0 − dt K1, K1]`.
//!
//! The filter is a hand-unrolled 2×2 implementation (no matrix library in
//! the loop), about ten nanoseconds a step.

use crate::math::{abs, finite, positive, wrap_pi};
use crate::{EstimationError, Result};

/// The thesis's measurement noise `Sz` (rad²), ch.5 sec. 1.4.
pub const THESIS_SZ: f64 = 0.012;
/// The thesis's process noise `Sw`, ch.5 sec. 1.4.
pub const THESIS_SW: [[f64; 2]; 2] = [[0.00005, 0.00089], [0.00089, 0.01788]];

/// Which recursion the filter runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum PitchForm {
    /// D. Simon's one-step-predictor form, the thesis reference (Fig 5.4).
    #[default]
    Simon,
    /// The textbook predict/update form.
    Textbook,
}

/// Configuration of [`PitchFilter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchFilterConfig {
    /// Sampling period, s.
    pub dt_s: f64,
    /// Measurement-noise variance `Sz`, rad².
    pub sz: f64,
    /// Process-noise covariance `Sw` of `[angle, bias]`.
    pub sw: [[f64; 2]; 2],
    /// Initial covariance `P₀`.
    pub p0: [[f64; 2]; 2],
    /// The recursion.
    pub form: PitchForm,
    /// Wrap the innovation into `(−π, π]`. Off in the thesis (its angles are
    /// in ±90°); turn it on when the measurement is a full-range angle
    /// ([`crate::tilt::pitch_full_range_rad`]) that can jump by 2π.
    pub wrap_innovation: bool,
}

impl PitchFilterConfig {
    /// The thesis's filter at sampling period `dt_s`: `Sz = 0.012`,
    /// `Sw = [[0.00005, 0.00089], [0.00089, 0.01788]]`, `P₀ = Sw`, Simon form,
    /// no wrapping (ch.5 sec. 1.4; docs/model.md#kalman).
    pub fn thesis(dt_s: f64) -> Self {
        Self {
            dt_s,
            sz: THESIS_SZ,
            sw: THESIS_SW,
            p0: THESIS_SW,
            form: PitchForm::Simon,
            wrap_innovation: false,
        }
    }

    /// The same configuration with another recursion.
    pub fn with_form(self, form: PitchForm) -> Self {
        Self { form, ..self }
    }

    fn validate(&self) -> Result<()> {
        positive("dt", self.dt_s)?;
        positive("measurement noise Sz", self.sz)?;
        check_2x2("process noise Sw", &self.sw, true)?;
        check_2x2("initial covariance P0", &self.p0, false)?;
        Ok(())
    }
}

fn check_2x2(name: &'static str, m: &[[f64; 2]; 2], semi: bool) -> Result<()> {
    for row in m {
        for &v in row {
            finite(name, v)?;
        }
    }
    let difference = abs(m[0][1] - m[1][0]);
    if difference > 1e-12 * (abs(m[0][0]) + abs(m[1][1])) {
        return Err(EstimationError::NotSymmetric {
            name,
            row: 0,
            col: 1,
            difference,
        });
    }
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let bad =
        |index: usize, pivot: f64| EstimationError::NotPositiveDefinite { name, index, pivot };
    if semi {
        if m[0][0] < 0.0 {
            return Err(bad(0, m[0][0]));
        }
        if m[1][1] < 0.0 || det < -1e-15 * (m[0][0] * m[1][1]) {
            return Err(bad(
                1,
                if m[0][0] > 0.0 {
                    det / m[0][0]
                } else {
                    m[1][1]
                },
            ));
        }
    } else {
        if m[0][0] <= 0.0 {
            return Err(bad(0, m[0][0]));
        }
        if det <= 0.0 {
            return Err(bad(1, det / m[0][0]));
        }
    }
    Ok(())
}

/// The output of one [`PitchFilter::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchEstimate {
    /// Estimated angle θ, rad.
    pub angle_rad: f64,
    /// Estimated gyro bias b, rad/s.
    pub bias_rps: f64,
    /// Innovation `y − θ⁻`, rad.
    pub innovation_rad: f64,
    /// Gain `K` used in this step.
    pub gain: [f64; 2],
}

/// The thesis's two-state pitch filter (ch.5 sec. 1.4, Fig 5.4; docs/model.md#kalman).
///
/// ```
/// use mav_estimation::{PitchFilter, PitchFilterConfig};
/// let mut f = PitchFilter::new(PitchFilterConfig::thesis(0.02), 0.0, 0.0)?;
/// // at rest at 0.3 rad with a gyro bias of 0.02 rad/s
/// for _ in 0..2000 {
///     f.step(0.02, 0.3)?;
/// }
/// assert!((f.angle_rad() - 0.3).abs() < 1e-9);
/// assert!((f.bias_rps() - 0.02).abs() < 1e-9);
/// # Ok::<(), mav_estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchFilter {
    config: PitchFilterConfig,
    angle: f64,
    bias: f64,
    // symmetric covariance
    p00: f64,
    p01: f64,
    p11: f64,
}

impl PitchFilter {
    /// A filter starting from `angle_rad` and `bias_rps` with covariance `P₀`.
    ///
    /// # Errors
    /// [`EstimationError::NotPositive`] for `dt <= 0` or `Sz <= 0`,
    /// [`EstimationError::NonFinite`], [`EstimationError::NotSymmetric`] or
    /// [`EstimationError::NotPositiveDefinite`] for a bad `Sw` (must be
    /// positive semi-definite) or `P₀` (positive definite), and
    /// [`EstimationError::NonFinite`] for a non-finite initial state.
    pub fn new(config: PitchFilterConfig, angle_rad: f64, bias_rps: f64) -> Result<Self> {
        config.validate()?;
        finite("initial angle", angle_rad)?;
        finite("initial bias", bias_rps)?;
        Ok(Self {
            config,
            angle: angle_rad,
            bias: bias_rps,
            p00: config.p0[0][0],
            p01: config.p0[0][1],
            p11: config.p0[1][1],
        })
    }

    /// Estimated angle, rad.
    pub fn angle_rad(&self) -> f64 {
        self.angle
    }

    /// Estimated gyro bias, rad/s.
    pub fn bias_rps(&self) -> f64 {
        self.bias
    }

    /// Covariance `P` (in the Simon form: of the one-step prediction).
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        [[self.p00, self.p01], [self.p01, self.p11]]
    }

    /// The configuration.
    pub fn config(&self) -> &PitchFilterConfig {
        &self.config
    }

    /// One filter step with gyro rate `gyro_rps` (the input u) and
    /// accelerometer angle `accel_angle_rad` (the measurement y).
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] if an input is NaN or infinite (or the
    /// result overflows), [`EstimationError::NotPositiveDefinite`] if the
    /// covariance lost positive definiteness. The filter is unchanged on error.
    #[inline]
    pub fn step(&mut self, gyro_rps: f64, accel_angle_rad: f64) -> Result<PitchEstimate> {
        finite("gyro rate", gyro_rps)?;
        finite("accelerometer angle", accel_angle_rad)?;
        let c = &self.config;
        let dt = c.dt_s;
        let (p00, p01, p11) = (self.p00, self.p01, self.p11);
        // x̂ ← A x̂ + B u
        let angle_pred = self.angle + dt * (gyro_rps - self.bias);
        let mut inn = accel_angle_rad - angle_pred;
        if c.wrap_innovation {
            inn = wrap_pi(inn);
        }
        // A P Aᵀ
        let a00 = p00 - dt * (2.0 * p01) + dt * dt * p11;
        let a01 = p01 - dt * p11;
        let a11 = p11;
        let (k0, k1, n00, n01, n11) = match c.form {
            PitchForm::Simon => {
                let s = p00 + c.sz;
                // A P Cᵀ
                let v0 = p00 - dt * p01;
                let v1 = p01;
                let k0 = v0 / s;
                let k1 = v1 / s;
                (
                    k0,
                    k1,
                    a00 - v0 * k0 + c.sw[0][0],
                    a01 - v0 * k1 + c.sw[0][1],
                    a11 - v1 * k1 + c.sw[1][1],
                )
            }
            PitchForm::Textbook => {
                let m00 = a00 + c.sw[0][0];
                let m01 = a01 + c.sw[0][1];
                let m11 = a11 + c.sw[1][1];
                let s = m00 + c.sz;
                let k0 = m00 / s;
                let k1 = m01 / s;
                // (I − K C) P⁻
                (k0, k1, (1.0 - k0) * m00, (1.0 - k0) * m01, m11 - k1 * m01)
            }
        };
        let angle = angle_pred + k0 * inn;
        let bias = self.bias + k1 * inn;
        if !(angle.is_finite() && bias.is_finite()) {
            return Err(EstimationError::NonFinite {
                name: "updated state",
                value: if angle.is_finite() { bias } else { angle },
            });
        }
        // 2×2 positive definiteness: both Cholesky pivots positive
        if n00.is_nan() || n00 <= 0.0 {
            return Err(EstimationError::NotPositiveDefinite {
                name: "posterior covariance",
                index: 0,
                pivot: n00,
            });
        }
        let pivot1 = n11 - n01 * n01 / n00;
        if pivot1.is_nan() || pivot1 <= 0.0 || !n11.is_finite() {
            return Err(EstimationError::NotPositiveDefinite {
                name: "posterior covariance",
                index: 1,
                pivot: pivot1,
            });
        }
        self.angle = angle;
        self.bias = bias;
        self.p00 = n00;
        self.p01 = n01;
        self.p11 = n11;
        Ok(PitchEstimate {
            angle_rad: angle,
            bias_rps: bias,
            innovation_rad: inn,
            gain: [k0, k1],
        })
    }
}

/// A converged Riccati recursion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// Steady-state gain `K` of the configured form.
    pub gain: [f64; 2],
    /// Steady-state covariance `P`.
    pub covariance: [[f64; 2]; 2],
    /// Recursion steps taken.
    pub iterations: usize,
}

/// Runs the covariance recursion of `config` from `P₀` until the gain changes
/// by less than `tolerance` (max norm) between two steps.
///
/// The recursion does not depend on the data, so this is the gain the filter
/// settles to.
///
/// # Errors
/// As [`PitchFilter::new`] for the configuration,
/// [`EstimationError::NotPositive`] for `tolerance <= 0`,
/// [`EstimationError::NotConverged`] after `max_iterations` steps.
pub fn steady_state(
    config: &PitchFilterConfig,
    tolerance: f64,
    max_iterations: usize,
) -> Result<SteadyState> {
    positive("tolerance", tolerance)?;
    let mut f = PitchFilter::new(*config, 0.0, 0.0)?;
    let mut last = [f64::INFINITY; 2];
    let mut change = f64::INFINITY;
    for i in 1..=max_iterations {
        // zero data: the state stays zero, only the covariance evolves
        let e = f.step(0.0, 0.0)?;
        change = abs(e.gain[0] - last[0]).max(abs(e.gain[1] - last[1]));
        last = e.gain;
        if change < tolerance {
            return Ok(SteadyState {
                gain: e.gain,
                covariance: f.covariance(),
                iterations: i,
            });
        }
    }
    Err(EstimationError::NotConverged {
        iterations: max_iterations,
        change,
        tolerance,
    })
}
