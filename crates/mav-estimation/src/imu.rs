//! Synthetic IMU: body rates and specific force from an attitude history,
//! with bias, white noise and bias random walk, seeded.
//!
//! ```text
//! truth at t:   q(t) body→NED, ω(t) body rate (rad/s), a(t) NED acceleration (m/s²)
//! gyro:         ω_m = ω + b_g + σ_g/√dt · n,        b_g ← b_g + β_g √dt · n
//! accelerometer f_m = q⁻¹ (a − [0, 0, g]) + b_a + σ_a/√dt · n,   b_a ← b_a + β_a √dt · n
//! ```
//!
//! `σ` are white-noise densities (rad/s/√Hz, m/s²/√Hz), `β` bias random-walk
//! densities (rad/s/√s, m/s²/√s); `n` are independent N(0, 1) draws. Sample
//! `k` is taken at `t = k·dt` with the bias of that instant; the bias then
//! walks.
//!
//! [`Trajectory`] is the one-method interface (`point_at(t)`) through which
//! a flight-dynamics simulation can drive the IMU. [`ScriptedAttitude`] is a
//! built-in one: 3-2-1 Euler waypoints joined by minimum-jerk segments, plus
//! optional sinusoids, at a fixed position.

use nalgebra::{UnitQuaternion, Vector3};

use crate::math::{cos, finite, non_negative, positive, sin, sqrt};
use crate::rng::Gaussian;
use crate::{EstimationError, GRAVITY_MPS2, Result};

/// The true motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryPoint {
    /// Attitude, body → NED (`q * v_body = v_ned`).
    pub attitude: UnitQuaternion<f64>,
    /// Angular rate of the body relative to NED, in body axes, rad/s.
    pub body_rate_rps: Vector3<f64>,
    /// Acceleration of the body's origin in NED, m/s².
    pub accel_ned_mps2: Vector3<f64>,
}

/// Anything that can say where the vehicle's attitude is at time `t`.
pub trait Trajectory {
    /// The true motion at `t_s` seconds.
    fn point_at(&self, t_s: f64) -> TrajectoryPoint;
}

impl<T: Trajectory + ?Sized> Trajectory for &T {
    fn point_at(&self, t_s: f64) -> TrajectoryPoint {
        (**self).point_at(t_s)
    }
}

/// A 3-2-1 Euler attitude reached at time `t_s` (held until the next one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerWaypoint {
    /// Time, s.
    pub t_s: f64,
    /// Roll φ, rad.
    pub roll_rad: f64,
    /// Pitch θ, rad. Values beyond ±90° are allowed (the rotation is still
    /// `Rz(ψ) Ry(θ) Rx(φ)`), e.g. 120° about the body y axis.
    pub pitch_rad: f64,
    /// Yaw ψ, rad.
    pub yaw_rad: f64,
}

impl EulerWaypoint {
    /// A waypoint from angles in degrees.
    pub fn deg(t_s: f64, roll_deg: f64, pitch_deg: f64, yaw_deg: f64) -> Self {
        Self {
            t_s,
            roll_rad: roll_deg.to_radians(),
            pitch_rad: pitch_deg.to_radians(),
            yaw_rad: yaw_deg.to_radians(),
        }
    }
}

/// `amplitude · sin(2π f t + phase)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sinusoid {
    /// Amplitude, rad.
    pub amplitude_rad: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Phase, rad.
    pub phase_rad: f64,
}

impl Sinusoid {
    fn value_and_rate(&self, t: f64) -> (f64, f64) {
        let w = core::f64::consts::TAU * self.frequency_hz;
        let arg = w * t + self.phase_rad;
        (
            self.amplitude_rad * sin(arg),
            self.amplitude_rad * w * cos(arg),
        )
    }
}

/// Euler waypoints joined by minimum-jerk segments
/// (`s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`: zero rate and acceleration at each
/// waypoint), plus one [`Sinusoid`] per Euler angle; the position is fixed
/// (zero acceleration). Held constant before the first and after the last
/// waypoint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScriptedAttitude<'a> {
    waypoints: &'a [EulerWaypoint],
    wobble: [Sinusoid; 3],
}

impl<'a> ScriptedAttitude<'a> {
    /// A script through `waypoints`.
    ///
    /// # Errors
    /// [`EstimationError::TooFewSamples`] for an empty slice,
    /// [`EstimationError::NonFinite`] for a non-finite entry,
    /// [`EstimationError::NonIncreasingTime`] unless times increase strictly.
    pub fn new(waypoints: &'a [EulerWaypoint]) -> Result<Self> {
        if waypoints.is_empty() {
            return Err(EstimationError::TooFewSamples { needed: 1, got: 0 });
        }
        for (i, w) in waypoints.iter().enumerate() {
            finite("waypoint time", w.t_s)?;
            finite("waypoint roll", w.roll_rad)?;
            finite("waypoint pitch", w.pitch_rad)?;
            finite("waypoint yaw", w.yaw_rad)?;
            if i > 0 && w.t_s <= waypoints[i - 1].t_s {
                return Err(EstimationError::NonIncreasingTime {
                    index: i,
                    previous_s: waypoints[i - 1].t_s,
                    t_s: w.t_s,
                });
            }
        }
        Ok(Self {
            waypoints,
            wobble: [Sinusoid::default(); 3],
        })
    }

    /// Adds sinusoids to roll, pitch and yaw.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for a non-finite parameter.
    pub fn with_wobble(self, roll: Sinusoid, pitch: Sinusoid, yaw: Sinusoid) -> Result<Self> {
        for s in [&roll, &pitch, &yaw] {
            finite("wobble amplitude", s.amplitude_rad)?;
            finite("wobble frequency", s.frequency_hz)?;
            finite("wobble phase", s.phase_rad)?;
        }
        Ok(Self {
            wobble: [roll, pitch, yaw],
            ..self
        })
    }

    /// Euler angles `[φ, θ, ψ]` and their rates at `t_s`.
    pub fn euler_at(&self, t_s: f64) -> ([f64; 3], [f64; 3]) {
        let w = self.waypoints;
        let (mut angles, mut rates) = ([0.0; 3], [0.0; 3]);
        let first = &w[0];
        let last = &w[w.len() - 1];
        let seg = |a: &EulerWaypoint| [a.roll_rad, a.pitch_rad, a.yaw_rad];
        if t_s <= first.t_s || w.len() == 1 {
            angles = seg(first);
        } else if t_s >= last.t_s {
            angles = seg(last);
        } else {
            // index of the segment [i, i+1] containing t
            let i = w.partition_point(|p| p.t_s <= t_s) - 1;
            let (a, b) = (&w[i], &w[i + 1]);
            let span = b.t_s - a.t_s;
            let tau = (t_s - a.t_s) / span;
            let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
            let ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / span;
            let (ea, eb) = (seg(a), seg(b));
            for k in 0..3 {
                angles[k] = ea[k] + (eb[k] - ea[k]) * s;
                rates[k] = (eb[k] - ea[k]) * ds;
            }
        }
        for k in 0..3 {
            let (v, r) = self.wobble[k].value_and_rate(t_s);
            angles[k] += v;
            rates[k] += r;
        }
        (angles, rates)
    }
}

impl Trajectory for ScriptedAttitude<'_> {
    fn point_at(&self, t_s: f64) -> TrajectoryPoint {
        let ([phi, theta, psi], [dphi, dtheta, dpsi]) = self.euler_at(t_s);
        let (sphi, cphi) = (sin(phi), cos(phi));
        let (sth, cth) = (sin(theta), cos(theta));
        // body rates from 3-2-1 Euler rates (valid at every θ)
        let body_rate_rps = Vector3::new(
            dphi - dpsi * sth,
            dtheta * cphi + dpsi * sphi * cth,
            -dtheta * sphi + dpsi * cphi * cth,
        );
        TrajectoryPoint {
            attitude: UnitQuaternion::from_euler_angles(phi, theta, psi),
            body_rate_rps,
            accel_ned_mps2: Vector3::zeros(),
        }
    }
}

/// Sensor error model of [`SyntheticImu`] (see the module docs for the
/// equations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuErrorModel {
    /// Initial gyro bias, rad/s.
    pub gyro_bias_rps: Vector3<f64>,
    /// Gyro white-noise density σ_g, rad/s/√Hz.
    pub gyro_noise_density: f64,
    /// Gyro bias random-walk density β_g, rad/s/√s.
    pub gyro_bias_walk: f64,
    /// Initial accelerometer bias, m/s².
    pub accel_bias_mps2: Vector3<f64>,
    /// Accelerometer white-noise density σ_a, m/s²/√Hz.
    pub accel_noise_density: f64,
    /// Accelerometer bias random-walk density β_a, m/s²/√s.
    pub accel_bias_walk: f64,
    /// Gravity, m/s².
    pub gravity_mps2: f64,
}

impl Default for ImuErrorModel {
    /// A perfect IMU (no bias, no noise) with the thesis's `g = 9.81`.
    fn default() -> Self {
        Self {
            gyro_bias_rps: Vector3::zeros(),
            gyro_noise_density: 0.0,
            gyro_bias_walk: 0.0,
            accel_bias_mps2: Vector3::zeros(),
            accel_noise_density: 0.0,
            accel_bias_walk: 0.0,
            gravity_mps2: GRAVITY_MPS2,
        }
    }
}

impl ImuErrorModel {
    fn validate(&self) -> Result<()> {
        crate::kalman::all_finite("gyro bias", self.gyro_bias_rps.as_slice())?;
        crate::kalman::all_finite("accelerometer bias", self.accel_bias_mps2.as_slice())?;
        non_negative("gyro noise density", self.gyro_noise_density)?;
        non_negative("gyro bias walk", self.gyro_bias_walk)?;
        non_negative("accelerometer noise density", self.accel_noise_density)?;
        non_negative("accelerometer bias walk", self.accel_bias_walk)?;
        finite("gravity", self.gravity_mps2)?;
        Ok(())
    }
}

/// One IMU reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSample {
    /// Measured body rate, rad/s.
    pub gyro_rps: Vector3<f64>,
    /// Measured specific force, body axes, m/s².
    pub specific_force_mps2: Vector3<f64>,
}

/// A reading with the truth it was made from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuRecord {
    /// Sample time, s.
    pub t_s: f64,
    /// The true motion.
    pub truth: TrajectoryPoint,
    /// The reading.
    pub sample: ImuSample,
    /// The gyro bias in this reading, rad/s.
    pub gyro_bias_rps: Vector3<f64>,
    /// The accelerometer bias in this reading, m/s².
    pub accel_bias_mps2: Vector3<f64>,
}

/// A seeded synthetic IMU sampling `trajectory` every `dt`; an endless
/// iterator of [`ImuRecord`]s (use `take`).
///
/// ```
/// use mav_estimation::{EulerWaypoint, ImuErrorModel, ScriptedAttitude, SyntheticImu};
/// let script = [EulerWaypoint::deg(0.0, 0.0, 90.0, 0.0)];
/// let traj = ScriptedAttitude::new(&script)?;
/// let model = ImuErrorModel { gyro_bias_rps: [0.0, 0.02, 0.0].into(), ..Default::default() };
/// let imu = SyntheticImu::new(traj, model, 0.02, 1)?;
/// for r in imu.take(3) {
///     assert!((r.sample.gyro_rps.y - 0.02).abs() < 1e-15);
///     assert!((r.sample.specific_force_mps2.x - 9.81).abs() < 1e-12);
/// }
/// # Ok::<(), mav_estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SyntheticImu<T> {
    trajectory: T,
    errors: ImuErrors,
    dt_s: f64,
    k: u64,
}

/// The error process of an IMU alone: what [`SyntheticImu`] adds to the truth, for callers
/// that have their own truth (a 6-DOF simulation). Seeded and deterministic; allocates
/// nothing.
///
/// ```text
/// gyro  = ω + b_g + σ_g/√dt n₁      accel = f + b_a + σ_a/√dt n₂
/// then  b_g += β_g √dt n₃,  b_a += β_a √dt n₄        (n standard normal, per axis)
/// ```
#[derive(Debug, Clone)]
pub struct ImuErrors {
    model: ImuErrorModel,
    dt_s: f64,
    sqrt_dt: f64,
    noise: Gaussian,
    gyro_bias: Vector3<f64>,
    accel_bias: Vector3<f64>,
}

impl ImuErrors {
    /// The error process of `model` at sample period `dt_s`, noise seeded by `seed`.
    ///
    /// # Errors
    /// [`EstimationError::NotPositive`] for `dt <= 0`,
    /// [`EstimationError::NonFinite`] / [`EstimationError::Negative`] for a bad error model.
    pub fn new(model: ImuErrorModel, dt_s: f64, seed: u64) -> Result<Self> {
        positive("dt", dt_s)?;
        model.validate()?;
        Ok(Self {
            model,
            dt_s,
            sqrt_dt: sqrt(dt_s),
            noise: Gaussian::new(seed),
            gyro_bias: model.gyro_bias_rps,
            accel_bias: model.accel_bias_mps2,
        })
    }

    /// The error model.
    pub fn model(&self) -> &ImuErrorModel {
        &self.model
    }

    /// Sampling period, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The gyro bias the next reading carries, rad/s.
    pub fn gyro_bias_rps(&self) -> &Vector3<f64> {
        &self.gyro_bias
    }

    /// The accelerometer bias the next reading carries, m/s².
    pub fn accel_bias_mps2(&self) -> &Vector3<f64> {
        &self.accel_bias
    }

    /// Adds `step` to the gyro bias from the next reading on (a bias step fault), rad/s.
    pub fn shift_gyro_bias(&mut self, step_rps: &Vector3<f64>) {
        self.gyro_bias += step_rps;
    }

    /// The reading of true body rate `rate_rps` and true specific force `f_mps2`; the
    /// biases then walk one period.
    pub fn corrupt(&mut self, rate_rps: &Vector3<f64>, f_mps2: &Vector3<f64>) -> ImuSample {
        let m = &self.model;
        let sqrt_dt = self.sqrt_dt;
        let gyro =
            rate_rps + self.gyro_bias + self.noise.sample3() * (m.gyro_noise_density / sqrt_dt);
        let accel =
            f_mps2 + self.accel_bias + self.noise.sample3() * (m.accel_noise_density / sqrt_dt);
        self.gyro_bias += self.noise.sample3() * (m.gyro_bias_walk * sqrt_dt);
        self.accel_bias += self.noise.sample3() * (m.accel_bias_walk * sqrt_dt);
        ImuSample {
            gyro_rps: gyro,
            specific_force_mps2: accel,
        }
    }
}

impl<T: Trajectory> SyntheticImu<T> {
    /// An IMU sampling `trajectory` at period `dt_s` with error `model`,
    /// noise seeded by `seed`.
    ///
    /// # Errors
    /// [`EstimationError::NotPositive`] for `dt <= 0`,
    /// [`EstimationError::NonFinite`] / [`EstimationError::Negative`] for a
    /// bad error model.
    pub fn new(trajectory: T, model: ImuErrorModel, dt_s: f64, seed: u64) -> Result<Self> {
        Ok(Self {
            trajectory,
            errors: ImuErrors::new(model, dt_s, seed)?,
            dt_s,
            k: 0,
        })
    }

    /// Sampling period, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The next reading.
    pub fn next_record(&mut self) -> ImuRecord {
        let t_s = self.k as f64 * self.dt_s;
        self.k += 1;
        let truth = self.trajectory.point_at(t_s);
        let gravity_ned = Vector3::new(0.0, 0.0, self.errors.model.gravity_mps2);
        let f_true = truth
            .attitude
            .inverse_transform_vector(&(truth.accel_ned_mps2 - gravity_ned));
        let (gyro_bias_rps, accel_bias_mps2) = (self.errors.gyro_bias, self.errors.accel_bias);
        let sample = self.errors.corrupt(&truth.body_rate_rps, &f_true);
        ImuRecord {
            t_s,
            truth,
            sample,
            gyro_bias_rps,
            accel_bias_mps2,
        }
    }
}

impl<T: Trajectory> Iterator for SyntheticImu<T> {
    type Item = ImuRecord;

    fn next(&mut self) -> Option<ImuRecord> {
        Some(self.next_record())
    }
}
