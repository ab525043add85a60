//! Quaternion attitude estimator with gyro-bias estimation: a multiplicative
//! extended Kalman filter (MEKF) on gyro and accelerometer, valid at every
//! attitude (no Euler angles inside, so nothing happens at 90° pitch).
//!
//! ```text
//! nominal state   q (body → NED, rotation matrix R), b (gyro bias, rad/s)
//! error state     δx = [δθ, δb] ∈ ℝ⁶,  q_true = Exp(δθ) ⊗ q (δθ in NED axes), b_true = b + δb
//!
//! predict (gyro ω_m, step dt):
//!   ω = ω_m − b,   q ← q ⊗ Exp(ω dt)
//!   Φ = [[I, −R dt], [0, I]]
//!   Q = [[(σ_g² dt + β² dt³/3) I, −(β² dt²/2) R], [·ᵀ, β² dt I]]
//!   P ← Φ P Φᵀ + Q
//!
//! update (specific force f_m, at rest or slow: f ≈ −g Rᵀ e₃):
//!   h = −g Rᵀ e₃,  H = [−g Rᵀ [e₃×], 0]
//!   R_f = σ_f² I₃; the three axes are processed one after another
//!   (exact for diagonal R_f, no matrix inverse), then
//!   q ← Exp(δθ) ⊗ q, b ← b + δb, δx ← 0
//!   skipped when | |f_m| − g | exceeds the gate (vehicle accelerating)
//! ```
//!
//! The attitude error is taken in NED axes (the "left" or world-frame error
//! of the invariant EKF): then the heading direction of `H` is the fixed
//! axis `e₃`, exactly zero whatever the estimate, and the update can move the
//! heading only through its correlation with the bias. With a body-frame
//! error the estimate's own tilt noise couples heading and tilt; in the
//! motion-sequence test (90° → 45° → 120° → 90°) the body-frame form reached
//! 2.7° of attitude error, the NED form 0.9°.
//!
//! Only roll and pitch (the down direction) are observable from the
//! accelerometer; heading drifts with the bias component along gravity, and
//! that component becomes observable only when the attitude changes.
//!
//! Limitations: gravity-only measurement (no magnetometer or GNSS), so the
//! heading is not held; with a large initial bias uncertainty the
//! linearisation lends the unobservable bias component (along gravity) a
//! spurious observability of the order of the tilt error, and it picks up
//! small corrections (about 2e-3 rad/s in 10 s at rest at 90° pitch from an
//! initial 0.05 rad/s standard deviation) — start from
//! [`AttitudeEstimator::from_static`] when heading matters. Vehicle
//! acceleration is treated as accelerometer noise (plus a gate). The
//! covariance reset after injection (`G P Gᵀ`, `G = I − ½[δθ×]`) is
//! neglected (second order).

use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3};

use crate::imu::ImuSample;
use crate::kalman::all_finite;
use crate::math::{abs, atan2, non_negative, positive, sqrt, wrap_pi};
use crate::{EstimationError, GRAVITY_MPS2, Result};

type Matrix6 = SMatrix<f64, 6, 6>;

/// Tuning of [`AttitudeEstimator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeOptions {
    /// Gyro white-noise density σ_g, rad/s/√Hz.
    pub gyro_noise_density: f64,
    /// Gyro bias random-walk density β, rad/s/√s.
    pub gyro_bias_walk: f64,
    /// Accelerometer measurement standard deviation per axis per sample,
    /// m/s² (sensor noise plus unmodelled vehicle acceleration).
    pub accel_noise_std_mps2: f64,
    /// The accelerometer update is skipped when `| |f| − g |` exceeds this,
    /// m/s² (`f64::INFINITY` never skips).
    pub accel_gate_mps2: f64,
    /// The accelerometer's standard deviation grows with the reading's departure from
    /// gravity: `σ = √(σ₀² + (k (|f| − g))²)`, `σ₀` the
    /// [`accel_noise_std_mps2`](Self::accel_noise_std_mps2), `k` this (dimensionless; 0, the
    /// default, keeps `σ = σ₀`). A reading that is not gravity alone (a gust's side or
    /// normal force) then tilts the estimate less, and the vehicle at rest keeps `σ₀`.
    pub accel_adaptive_gain: f64,
    /// Gravity, m/s².
    pub gravity_mps2: f64,
    /// Initial attitude standard deviation per axis, rad.
    pub initial_attitude_std_rad: f64,
    /// Initial bias standard deviation per axis, rad/s.
    pub initial_bias_std_rps: f64,
}

impl Default for AttitudeOptions {
    /// A MEMS-grade tuning: σ_g = 0.003 rad/s/√Hz, β = 1e-4 rad/s/√s,
    /// accelerometer 0.1 m/s², gate 2 m/s², g = 9.81, initial 0.1 rad and
    /// 0.05 rad/s.
    fn default() -> Self {
        Self {
            gyro_noise_density: 0.003,
            gyro_bias_walk: 1e-4,
            accel_noise_std_mps2: 0.1,
            accel_gate_mps2: 2.0,
            accel_adaptive_gain: 0.0,
            gravity_mps2: GRAVITY_MPS2,
            initial_attitude_std_rad: 0.1,
            initial_bias_std_rps: 0.05,
        }
    }
}

impl AttitudeOptions {
    fn validate(&self) -> Result<()> {
        non_negative("gyro noise density", self.gyro_noise_density)?;
        non_negative("gyro bias walk", self.gyro_bias_walk)?;
        positive("accelerometer noise", self.accel_noise_std_mps2)?;
        if self.accel_gate_mps2.is_nan() || self.accel_gate_mps2 < 0.0 {
            return Err(EstimationError::Negative {
                name: "accelerometer gate",
                value: self.accel_gate_mps2,
            });
        }
        non_negative("accelerometer adaptive gain", self.accel_adaptive_gain)?;
        positive("gravity", self.gravity_mps2)?;
        positive("initial attitude std", self.initial_attitude_std_rad)?;
        positive("initial bias std", self.initial_bias_std_rps)?;
        Ok(())
    }
}

/// What one [`AttitudeEstimator::step`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeUpdate {
    /// Whether the accelerometer update was applied (false: gated out).
    pub accel_used: bool,
    /// Accelerometer residual `f_m − h` before the update, m/s².
    pub residual_mps2: Vector3<f64>,
}

/// Multiplicative EKF for attitude and gyro bias (see the module docs).
///
/// ```
/// use mav_estimation::{AttitudeEstimator, AttitudeOptions, ImuSample};
/// use nalgebra::{UnitQuaternion, Vector3};
/// let mut est = AttitudeEstimator::new(UnitQuaternion::identity(), Vector3::zeros(),
///                                      AttitudeOptions::default())?;
/// // level and at rest: gyro reads its bias, the accelerometer −g on z
/// let s = ImuSample { gyro_rps: Vector3::new(0.01, -0.02, 0.0),
///                     specific_force_mps2: Vector3::new(0.0, 0.0, -9.81) };
/// for _ in 0..3000 {
///     est.step(&s, 0.01)?;
/// }
/// assert!((est.bias_rps().x - 0.01).abs() < 1e-3);
/// assert!((est.bias_rps().y + 0.02).abs() < 1e-3);
/// # Ok::<(), mav_estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct AttitudeEstimator {
    options: AttitudeOptions,
    q: UnitQuaternion<f64>,
    bias: Vector3<f64>,
    p: Matrix6,
}

impl AttitudeEstimator {
    /// An estimator starting at attitude `q0` (body → NED) and bias `bias0`.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite start,
    /// [`EstimationError::NotPositive`] / [`EstimationError::Negative`] for
    /// bad options.
    pub fn new(
        q0: UnitQuaternion<f64>,
        bias0_rps: Vector3<f64>,
        options: AttitudeOptions,
    ) -> Result<Self> {
        options.validate()?;
        all_finite("initial attitude", q0.coords.as_slice())?;
        all_finite("initial bias", bias0_rps.as_slice())?;
        let mut p = Matrix6::zeros();
        let (sa, sb) = (
            options.initial_attitude_std_rad,
            options.initial_bias_std_rps,
        );
        for i in 0..3 {
            p[(i, i)] = sa * sa;
            p[(i + 3, i + 3)] = sb * sb;
        }
        Ok(Self {
            options,
            q: q0,
            bias: bias0_rps,
            p,
        })
    }

    /// An estimator with an explicit initial error-state covariance `p0`
    /// (order `[δθ (NED axes), δb (body axes)]`, rad² and (rad/s)²).
    ///
    /// # Errors
    /// As [`AttitudeEstimator::new`], plus [`EstimationError::NotSymmetric`]
    /// or [`EstimationError::NotPositiveDefinite`] for a bad `p0`.
    pub fn with_covariance(
        q0: UnitQuaternion<f64>,
        bias0_rps: Vector3<f64>,
        p0: SMatrix<f64, 6, 6>,
        options: AttitudeOptions,
    ) -> Result<Self> {
        let mut est = Self::new(q0, bias0_rps, options)?;
        crate::kalman::check_covariance("initial covariance P0", &p0, 1e-9, false)?;
        est.p = p0;
        Ok(est)
    }

    /// An estimator initialised from samples taken at rest: the mean
    /// specific force gives the tilt ([`crate::tilt::tilt_quaternion`],
    /// heading arbitrary), the mean gyro reading the bias, whose initial
    /// variance is the variance of that mean (sample variance / n, at least
    /// `(1e-6 rad/s)²`). The attitude variance is
    /// `options.initial_attitude_std_rad²`.
    ///
    /// # Errors
    /// [`EstimationError::TooFewSamples`] for fewer than 2 samples, the
    /// errors of [`crate::tilt::tilt_quaternion`] and of
    /// [`AttitudeEstimator::new`].
    pub fn from_static(samples: &[ImuSample], options: AttitudeOptions) -> Result<Self> {
        if samples.len() < 2 {
            return Err(EstimationError::TooFewSamples {
                needed: 2,
                got: samples.len(),
            });
        }
        let n = samples.len() as f64;
        let (mut f, mut w) = (Vector3::zeros(), Vector3::zeros());
        for s in samples {
            all_finite("gyro rate", s.gyro_rps.as_slice())?;
            all_finite("specific force", s.specific_force_mps2.as_slice())?;
            f += s.specific_force_mps2;
            w += s.gyro_rps;
        }
        let (f, w) = (f / n, w / n);
        let mut var = Vector3::<f64>::zeros();
        for s in samples {
            let d = s.gyro_rps - w;
            var += d.component_mul(&d);
        }
        let var_of_mean = var / ((n - 1.0) * n);
        let q0 = crate::tilt::tilt_quaternion(&f)?;
        let mut est = Self::new(q0, w, options)?;
        for i in 0..3 {
            est.p[(i + 3, i + 3)] = var_of_mean[i].max(1e-12);
        }
        Ok(est)
    }

    /// Attitude estimate, body → NED.
    pub fn attitude(&self) -> &UnitQuaternion<f64> {
        &self.q
    }

    /// Gyro bias estimate, rad/s.
    pub fn bias_rps(&self) -> &Vector3<f64> {
        &self.bias
    }

    /// Error-state covariance, order `[δθ (3, NED axes), δb (3, body axes)]`.
    pub fn covariance(&self) -> &SMatrix<f64, 6, 6> {
        &self.p
    }

    /// The options.
    pub fn options(&self) -> &AttitudeOptions {
        &self.options
    }

    /// Propagates with gyro reading `gyro_rps` over `dt_s`, then updates with
    /// the specific force, atomically.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite reading,
    /// [`EstimationError::NotPositive`] for `dt <= 0`,
    /// [`EstimationError::NotPositiveDefinite`] if the covariance broke down.
    /// The estimator is unchanged on error.
    pub fn step(&mut self, sample: &ImuSample, dt_s: f64) -> Result<AttitudeUpdate> {
        all_finite("gyro rate", sample.gyro_rps.as_slice())?;
        all_finite("specific force", sample.specific_force_mps2.as_slice())?;
        positive("dt", dt_s)?;
        let (q, p) = self.predicted(&sample.gyro_rps, dt_s);
        let (q, bias, p, report) = self.updated(q, self.bias, p, &sample.specific_force_mps2)?;
        self.q = q;
        self.bias = bias;
        self.p = p;
        Ok(report)
    }

    /// Propagation only (no accelerometer), e.g. while the vehicle
    /// manoeuvres hard.
    ///
    /// # Errors
    /// As [`AttitudeEstimator::step`].
    pub fn predict(&mut self, gyro_rps: &Vector3<f64>, dt_s: f64) -> Result<()> {
        all_finite("gyro rate", gyro_rps.as_slice())?;
        positive("dt", dt_s)?;
        let (q, p) = self.predicted(gyro_rps, dt_s);
        check_diagonal(&p)?;
        self.q = q;
        self.p = p;
        Ok(())
    }

    /// The heading (yaw, rad) of the attitude estimate: `atan2(R₁₀, R₀₀)` of body → NED.
    #[must_use]
    pub fn heading_rad(&self) -> f64 {
        let r = self.q.to_rotation_matrix().into_inner();
        atan2(r[(1, 0)], r[(0, 0)])
    }

    /// A heading measurement update (a GNSS course, a magnetometer heading): `heading_rad`
    /// with standard deviation `std_rad`. The gravity-only filter cannot observe heading
    /// (module docs); this scalar update can, and through the covariance it also corrects the
    /// bias component along gravity.
    ///
    /// ```text
    /// ψ = atan2(c_y, c_x),  c = R e₁ (body x in NED), h² = c_x² + c_y²
    /// H = [−c_x c_z / h², −c_y c_z / h², 1, 0, 0, 0]   (NED-axis attitude error)
    /// innovation = wrap(ψ_m − ψ̂) into (−π, π]
    /// ```
    ///
    /// Returns the innovation, rad.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite heading,
    /// [`EstimationError::NotPositive`] for `std_rad <= 0`,
    /// [`EstimationError::NotPositiveDefinite`] if the covariance broke down. Near ±90°
    /// pitch (`h² < 1e-6`) heading is undefined and the update is skipped (returns 0).
    /// The estimator is unchanged on error.
    pub fn update_heading(&mut self, heading_rad: f64, std_rad: f64) -> Result<f64> {
        crate::math::finite("heading", heading_rad)?;
        positive("heading std", std_rad)?;
        let r = self.q.to_rotation_matrix().into_inner();
        let (cx, cy, cz) = (r[(0, 0)], r[(1, 0)], r[(2, 0)]);
        let h2 = cx * cx + cy * cy;
        if h2 < 1e-6 {
            return Ok(0.0);
        }
        let hrow = SVector::<f64, 6>::new(-cx * cz / h2, -cy * cz / h2, 1.0, 0.0, 0.0, 0.0);
        let innovation = wrap_pi(heading_rad - atan2(cy, cx));
        let pht = self.p * hrow;
        let s = hrow.dot(&pht) + std_rad * std_rad;
        let k = pht / s;
        let dx = k * innovation;
        let mut p = self.p - k * pht.transpose();
        p = (p + p.transpose()) * 0.5;
        check_diagonal(&p)?;
        let dtheta = dx.fixed_rows::<3>(0).into_owned();
        let q = UnitQuaternion::from_scaled_axis(dtheta) * self.q;
        let bias = self.bias + dx.fixed_rows::<3>(3);
        all_finite("attitude", q.coords.as_slice())?;
        all_finite("bias", bias.as_slice())?;
        self.q = q;
        self.bias = bias;
        self.p = p;
        Ok(innovation)
    }

    fn predicted(&self, gyro_rps: &Vector3<f64>, dt: f64) -> (UnitQuaternion<f64>, Matrix6) {
        let o = &self.options;
        let omega = gyro_rps - self.bias;
        let q = self.q * UnitQuaternion::from_scaled_axis(omega * dt);
        // Φ = [[I, −R dt], [0, I]] with R the attitude at the start of the step
        let r = self.q.to_rotation_matrix().into_inner();
        let paa = self.p.fixed_view::<3, 3>(0, 0).into_owned();
        let pab = self.p.fixed_view::<3, 3>(0, 3).into_owned();
        let pbb = self.p.fixed_view::<3, 3>(3, 3).into_owned();
        let r_pbb = r * pbb;
        let pab_rt = pab * r.transpose();
        let b2 = o.gyro_bias_walk * o.gyro_bias_walk;
        let qaa = o.gyro_noise_density * o.gyro_noise_density * dt + b2 * dt * dt * dt / 3.0;
        let qab = -b2 * dt * dt / 2.0;
        let qbb = b2 * dt;
        let eye = Matrix3::identity();
        let new_aa = paa - (pab_rt + pab_rt.transpose()) * dt
            + r_pbb * r.transpose() * (dt * dt)
            + eye * qaa;
        let new_ab = pab - r_pbb * dt + r * qab;
        let new_bb = pbb + eye * qbb;
        let mut p = Matrix6::zeros();
        p.fixed_view_mut::<3, 3>(0, 0).copy_from(&new_aa);
        p.fixed_view_mut::<3, 3>(0, 3).copy_from(&new_ab);
        p.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&new_ab.transpose());
        p.fixed_view_mut::<3, 3>(3, 3).copy_from(&new_bb);
        (q, p)
    }

    fn updated(
        &self,
        q: UnitQuaternion<f64>,
        bias: Vector3<f64>,
        mut p: Matrix6,
        f_m: &Vector3<f64>,
    ) -> Result<(UnitQuaternion<f64>, Vector3<f64>, Matrix6, AttitudeUpdate)> {
        let o = &self.options;
        let g = o.gravity_mps2;
        let r = q.to_rotation_matrix().into_inner();
        // NED down in body: the third row of R
        let v = r.row(2).transpose();
        let h = -v * g;
        let residual = f_m - h;
        let norm = sqrt(f_m.x * f_m.x + f_m.y * f_m.y + f_m.z * f_m.z);
        let accel_used = abs(norm - g) <= o.accel_gate_mps2;
        if !accel_used {
            check_diagonal(&p)?;
            return Ok((
                q,
                bias,
                p,
                AttitudeUpdate {
                    accel_used,
                    residual_mps2: residual,
                },
            ));
        }
        // H_θ = −g Rᵀ [e₃×]: row i is −g [R₁ᵢ, −R₀ᵢ, 0]. Its third column (heading) is
        // exactly zero, and so are the bias columns: only P's first two columns take part.
        let excess = o.accel_adaptive_gain * (norm - g);
        let var = o.accel_noise_std_mps2 * o.accel_noise_std_mps2 + excess * excess;
        let mut dx = SVector::<f64, 6>::zeros();
        for i in 0..3 {
            let (h0, h1) = (-g * r[(1, i)], g * r[(0, i)]);
            // P Hᵢᵀ
            let pht: SVector<f64, 6> = p.column(0) * h0 + p.column(1) * h1;
            let s = h0 * pht[0] + h1 * pht[1] + var;
            let k = pht / s;
            let innovation = residual[i] - (h0 * dx[0] + h1 * dx[1]);
            dx += k * innovation;
            // P ← P − K Hᵢ P = P − (P Hᵢᵀ)(P Hᵢᵀ)ᵀ / s
            p -= k * pht.transpose();
        }
        p = (p + p.transpose()) * 0.5;
        check_diagonal(&p)?;
        let dtheta = dx.fixed_rows::<3>(0).into_owned();
        let db = dx.fixed_rows::<3>(3).into_owned();
        let q = UnitQuaternion::from_scaled_axis(dtheta) * q;
        let bias = bias + db;
        all_finite("attitude", q.coords.as_slice())?;
        all_finite("bias", bias.as_slice())?;
        Ok((
            q,
            bias,
            p,
            AttitudeUpdate {
                accel_used,
                residual_mps2: residual,
            },
        ))
    }
}

/// Cheap positive-definiteness guard for the 6×6 covariance: finite and
/// strictly positive diagonal.
fn check_diagonal(p: &Matrix6) -> Result<()> {
    for i in 0..6 {
        let d = p[(i, i)];
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return Err(EstimationError::NotPositiveDefinite {
                name: "attitude covariance",
                index: i,
                pivot: d,
            });
        }
    }
    Ok(())
}
