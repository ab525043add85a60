//! The navigation estimate the loops fly on: attitude and gyro biases, heading, altitude and
//! climb rate, airspeed, and the horizontal position and course for track guidance.
//!
//! ```text
//! each accepted IMU sample (gyro ω_m, specific force f_m, period dt):
//!   ω = ω_m − b̂                                     (bias-corrected body rates)
//!   f_g = f_m − ω × [V̂, 0, 0]                        (centripetal correction: in a steady
//!                                                     turn or pull-up the accelerometer reads
//!                                                     ω × v on top of gravity)
//!   attitude: MEKF predict + accelerometer update with f_g (or the thesis's pitch filter)
//!   heading:  on a new GNSS fix with ground speed ≥ v_min:
//!             heading update with χ + ψ̇ (t − t_fix)  (course advanced over the fix's age)
//!   altitude: a_up = −(R f_m)_z − g;  h += v dt + a_up dt²/2;  v += a_up dt
//!             on a barometer reading h_b:  e = h_b − h;  h += 2 ω_h dt_b e;  v += ω_h² dt_b e
//!   airspeed: a_x = f_x + g d_x                      (body-x acceleration; d: body axes'
//!                                                     components of "down")
//!             V̂ += (a_x + b̂_V) dt;  on a pitot reading V_p:  e = V_p − V̂;
//!             V̂ += 2 ω_V dt_p e;  b̂_V += ω_V² dt_p e      (V̂ = nominal until the first)
//!   position: the last GNSS fix advanced by its velocity to now
//! ```
//!
//! Our assumptions (the thesis names no altitude, airspeed or heading sensor): the heading is
//! aided by the GNSS course, so in a crosswind the heading estimate reads the course (the
//! crab angle is not observable without a magnetometer); the centripetal correction takes the
//! air velocity along body x (α and β neglected: at α = 0.17 rad it leaves about 3 % of the
//! correction). The airspeed filter takes the body-x acceleration for the airspeed's rate:
//! the angle of attack, the rate terms (q w) and gusts make a slowly varying difference,
//! which `b̂_V` absorbs at the filter's bandwidth. Its point is the airspeed's rate: the
//! pitot's noise (0.2 m/s in the SITL), differentiated by the energy control, would move
//! the thrust and the pitch demand sample to sample.

pub use mav_estimation::GnssFix;
use mav_estimation::{
    AttitudeEstimator, AttitudeOptions, ImuSample, PitchFilter, PitchFilterConfig,
};
use nalgebra::{UnitQuaternion, Vector3};

use crate::config::{EstimatorConfig, EstimatorKind};
use crate::math::{atan2, sin_cos, sqrt, wrap_pi};

/// Time constant of the GNSS-course heading blend of [`EstimatorKind::ThesisPitch`], s.
pub const HEADING_BLEND_S: f64 = 5.0;

/// A GNSS fix is plausible: finite, within `max_position_m` and `max_speed_mps` per axis, and
/// valid no later than `t_s`.
pub(crate) fn plausible(fix: &GnssFix, t_s: f64, max_position_m: f64, max_speed_mps: f64) -> bool {
    let p = fix.position_ned_m;
    let v = fix.velocity_ned_mps;
    fix.t_s.is_finite()
        && fix.t_s <= t_s
        && p.iter().chain(&v).all(|x| x.is_finite())
        && p.iter().all(|x| x.abs() <= max_position_m)
        && v.iter().all(|x| x.abs() <= max_speed_mps)
}

/// What the loops fly on.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Estimate {
    /// Roll (bank), rad.
    pub roll_rad: f64,
    /// Pitch, rad.
    pub pitch_rad: f64,
    /// Heading (yaw), rad, in (−π, π].
    pub heading_rad: f64,
    /// Bias-corrected body rates p, q, r, rad/s.
    pub body_rate_rps: [f64; 3],
    /// Estimated gyro biases, rad/s.
    pub gyro_bias_rps: [f64; 3],
    /// One standard deviation of the tilt (roll/pitch) estimate, rad.
    pub tilt_std_rad: f64,
    /// Altitude, m (positive up).
    pub altitude_m: f64,
    /// Climb rate, m/s (positive up).
    pub climb_rate_mps: f64,
    /// Airspeed, m/s (the complementary filter of the pitot and the accelerometer).
    pub airspeed_mps: f64,
    /// Rate of the airspeed, m/s² (the filter's: body-x acceleration plus its correction).
    pub airspeed_rate_mps2: f64,
    /// The last accepted accelerometer reading (specific force, body axes), m/s².
    pub specific_force_mps2: [f64; 3],
    /// Horizontal position north, east, m (`None` before the first GNSS fix).
    pub position_ne_m: Option<[f64; 2]>,
    /// Course over the ground of the last GNSS fix, rad (`None` before the first fix).
    pub course_rad: Option<f64>,
}

/// The attitude engine.
// No heap: the size difference (the MEKF's 6 x 6 covariance) is the point of a static filter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
enum Attitude {
    Mekf(AttitudeEstimator),
    Thesis {
        pitch: PitchFilter,
        roll_rad: f64,
        heading_rad: f64,
    },
}

/// The estimator stack; see the [module docs](self).
#[derive(Debug, Clone)]
pub(crate) struct Navigator {
    config: EstimatorConfig,
    dt_s: f64,
    attitude: Option<Attitude>,
    altitude_m: f64,
    climb_mps: f64,
    altitude_aligned: bool,
    airspeed_mps: f64,
    /// Correction of the body-x acceleration to the airspeed's rate, m/s².
    airspeed_bias_mps2: f64,
    airspeed_aligned: bool,
    fix: Option<GnssFix>,
    estimate: Estimate,
    /// The third row of the attitude matrix (body → NED): body axes' components of "down".
    down_row: [f64; 3],
    /// Accelerometer updates skipped by the gate, in a row.
    pub(crate) gated_in_a_row: u32,
    /// The engine failed (covariance breakdown): not trustworthy until realigned.
    pub(crate) broken: bool,
}

/// What one navigation step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NavStep {
    pub(crate) accel_used: bool,
}

fn tilt(f: &[f64; 3]) -> (f64, f64) {
    // f ≈ −g Rᵀ e₃ = g [sin θ, −sin φ cos θ, −cos φ cos θ]
    let roll = atan2(-f[1], -f[2]);
    let pitch = atan2(f[0], sqrt(f[1] * f[1] + f[2] * f[2]));
    (roll, pitch)
}

impl Navigator {
    pub(crate) fn new(config: EstimatorConfig, dt_s: f64) -> Self {
        Self {
            config,
            dt_s,
            attitude: None,
            altitude_m: 0.0,
            climb_mps: 0.0,
            altitude_aligned: false,
            airspeed_mps: config.nominal_airspeed_mps,
            airspeed_bias_mps2: 0.0,
            airspeed_aligned: false,
            fix: None,
            estimate: Estimate {
                airspeed_mps: config.nominal_airspeed_mps,
                ..Estimate::default()
            },
            gated_in_a_row: 0,
            broken: false,
            down_row: [0.0, 0.0, 1.0],
        }
    }

    pub(crate) fn estimate(&self) -> &Estimate {
        &self.estimate
    }

    /// The attitude has been aligned (it is propagated, not realigned, on the next sample).
    pub(crate) fn has_attitude(&self) -> bool {
        self.attitude.is_some()
    }

    /// The altitude channel has a barometer reading to start from.
    pub(crate) fn has_altitude(&self) -> bool {
        self.altitude_aligned
    }

    pub(crate) fn is_aligned(&self, require_baro: bool) -> bool {
        self.attitude.is_some() && (self.altitude_aligned || !require_baro)
    }

    fn options(&self) -> AttitudeOptions {
        let c = &self.config;
        AttitudeOptions {
            gyro_noise_density: c.gyro_noise_density,
            gyro_bias_walk: c.gyro_bias_walk,
            accel_noise_std_mps2: c.accel_noise_std_mps2,
            accel_gate_mps2: c.accel_gate_mps2,
            accel_adaptive_gain: c.accel_adaptive_gain,
            gravity_mps2: c.gravity_mps2,
            initial_attitude_std_rad: c.initial_attitude_std_rad,
            initial_bias_std_rps: c.initial_bias_std_rps,
        }
    }

    /// (Re)starts the attitude from the accelerometer's tilt, with `heading_rad` and `bias`.
    /// The configuration was validated: the constructors cannot fail on it, and a failure
    /// leaves the navigator unaligned (the computer then stays out of ENGAGED).
    pub(crate) fn align(&mut self, f: &[f64; 3], heading_rad: f64, bias: [f64; 3]) {
        let (roll, pitch) = tilt(f);
        self.align_to(roll, pitch, heading_rad, bias);
    }

    /// (Re)starts the attitude at a known roll, pitch and heading with `bias`.
    pub(crate) fn align_to(&mut self, roll: f64, pitch: f64, heading_rad: f64, bias: [f64; 3]) {
        self.broken = false;
        self.gated_in_a_row = 0;
        self.attitude = match self.config.kind {
            EstimatorKind::Mekf => AttitudeEstimator::new(
                UnitQuaternion::from_euler_angles(roll, pitch, heading_rad),
                Vector3::from(bias),
                self.options(),
            )
            .ok()
            .map(Attitude::Mekf),
            EstimatorKind::ThesisPitch => {
                PitchFilter::new(PitchFilterConfig::thesis(self.dt_s), pitch, bias[1])
                    .ok()
                    .map(|p| Attitude::Thesis {
                        pitch: p,
                        roll_rad: roll,
                        heading_rad,
                    })
            }
        };
        self.update_attitude_estimate();
    }

    /// The heading to align with: the GNSS course if fast enough, else the current estimate
    /// (a realignment), else the configured initial heading.
    pub(crate) fn alignment_heading(&self) -> f64 {
        match self.fix {
            Some(f) if f.ground_speed_mps() >= self.config.heading_min_ground_speed_mps => {
                f.course_rad()
            }
            _ if self.attitude.is_some() => self.estimate.heading_rad,
            _ => self.config.initial_heading_rad,
        }
    }

    pub(crate) fn bias(&self) -> [f64; 3] {
        self.estimate.gyro_bias_rps
    }

    fn update_attitude_estimate(&mut self) {
        let e = &mut self.estimate;
        match &self.attitude {
            Some(Attitude::Mekf(m)) => {
                let (roll, pitch, yaw) = m.attitude().euler_angles();
                e.roll_rad = roll;
                e.pitch_rad = pitch;
                e.heading_rad = yaw;
                let b = m.bias_rps();
                e.gyro_bias_rps = [b.x, b.y, b.z];
                let p = m.covariance();
                e.tilt_std_rad = sqrt(p[(0, 0)].max(p[(1, 1)]));
                // third row of R(q), no trigonometry
                let q = m.attitude().quaternion();
                let (w, x, y, z) = (q.w, q.i, q.j, q.k);
                self.down_row = [
                    2.0 * (x * z - w * y),
                    2.0 * (y * z + w * x),
                    1.0 - 2.0 * (x * x + y * y),
                ];
            }
            Some(Attitude::Thesis {
                pitch,
                roll_rad,
                heading_rad,
            }) => {
                e.roll_rad = *roll_rad;
                e.pitch_rad = pitch.angle_rad();
                e.heading_rad = *heading_rad;
                e.gyro_bias_rps = [0.0, pitch.bias_rps(), 0.0];
                e.tilt_std_rad = sqrt(pitch.covariance()[0][0].max(0.0));
                let (sr, cr) = sin_cos(*roll_rad);
                let (sp, cp) = sin_cos(e.pitch_rad);
                // [−sin θ, sin φ cos θ, cos φ cos θ]
                self.down_row = [-sp, sr * cp, cr * cp];
            }
            None => {}
        }
    }

    /// The Euler yaw rate of body rates `w` at the current attitude, rad/s.
    fn yaw_rate(&self, w: &[f64; 3]) -> f64 {
        let (sr, cr) = sin_cos(self.estimate.roll_rad);
        let (_, cp) = sin_cos(self.estimate.pitch_rad);
        if cp.abs() < 1e-3 {
            return 0.0;
        }
        (w[1] * sr + w[2] * cr) / cp
    }

    /// One accepted IMU sample over `dt_s`.
    pub(crate) fn imu(&mut self, gyro: &[f64; 3], f: &[f64; 3], dt_s: f64) -> NavStep {
        let b = self.estimate.gyro_bias_rps;
        let w = [gyro[0] - b[0], gyro[1] - b[1], gyro[2] - b[2]];
        let v = self.airspeed_mps;
        // f − ω × [V, 0, 0] = f − [0, r V, −q V]
        let fg = [f[0], f[1] - w[2] * v, f[2] + w[1] * v];
        let g = self.config.gravity_mps2;
        let mut accel_used = false;
        match &mut self.attitude {
            Some(Attitude::Mekf(m)) => {
                let s = ImuSample {
                    gyro_rps: Vector3::from(*gyro),
                    specific_force_mps2: Vector3::from(fg),
                };
                match m.step(&s, dt_s) {
                    Ok(u) => accel_used = u.accel_used,
                    Err(_) => self.broken = true,
                }
            }
            Some(Attitude::Thesis {
                pitch,
                roll_rad,
                heading_rad,
            }) => {
                let norm = sqrt(fg[0] * fg[0] + fg[1] * fg[1] + fg[2] * fg[2]);
                accel_used = (norm - g).abs() <= self.config.accel_gate_mps2;
                let (sr, cr) = sin_cos(*roll_rad);
                let (sp, cp) = sin_cos(pitch.angle_rad());
                // Euler kinematics with the raw rates: the pitch filter estimates its own bias
                let pitch_rate = gyro[1] * cr - gyro[2] * sr;
                let (accel_roll, accel_pitch) = tilt(&fg);
                // gated out: the filter is fed its own prediction (a zero innovation)
                let measured = if accel_used {
                    accel_pitch
                } else {
                    pitch.angle_rad() + (pitch_rate - pitch.bias_rps()) * dt_s
                };
                if pitch.step(pitch_rate, measured).is_err() {
                    self.broken = true;
                }
                let tp = if cp.abs() < 1e-3 { 0.0 } else { sp / cp };
                let roll_rate = w[0] + (w[1] * sr + w[2] * cr) * tp;
                let k = if accel_used {
                    dt_s / self.config.roll_time_constant_s
                } else {
                    0.0
                };
                let predicted = *roll_rad + roll_rate * dt_s;
                *roll_rad = wrap_pi(predicted + k * wrap_pi(accel_roll - predicted));
                let yaw_rate = if cp.abs() < 1e-3 {
                    0.0
                } else {
                    (w[1] * sr + w[2] * cr) / cp
                };
                *heading_rad = wrap_pi(*heading_rad + yaw_rate * dt_s);
            }
            None => {}
        }
        if accel_used {
            self.gated_in_a_row = 0;
        } else {
            self.gated_in_a_row = self.gated_in_a_row.saturating_add(1);
        }
        self.update_attitude_estimate();
        // vertical channel: a_ned = R f + g e₃, up = −down
        let r = self.down_row;
        let a_down = r[0] * f[0] + r[1] * f[1] + r[2] * f[2] + g;
        let a_up = -a_down;
        if self.altitude_aligned {
            self.altitude_m += self.climb_mps * dt_s + 0.5 * a_up * dt_s * dt_s;
            self.climb_mps += a_up * dt_s;
        }
        // airspeed channel: the body-x acceleration a = f + g d
        let airspeed_rate = f[0] + g * r[0] + self.airspeed_bias_mps2;
        if self.airspeed_aligned {
            self.airspeed_mps += airspeed_rate * dt_s;
        }
        let b = self.estimate.gyro_bias_rps;
        let e = &mut self.estimate;
        e.body_rate_rps = [gyro[0] - b[0], gyro[1] - b[1], gyro[2] - b[2]];
        e.altitude_m = self.altitude_m;
        e.climb_rate_mps = self.climb_mps;
        e.airspeed_mps = self.airspeed_mps;
        e.specific_force_mps2 = *f;
        e.airspeed_rate_mps2 = if self.airspeed_aligned {
            airspeed_rate
        } else {
            0.0
        };
        NavStep { accel_used }
    }

    /// A barometric altitude reading (validated), `dt_b_s` since the previous one.
    pub(crate) fn baro(&mut self, altitude_m: f64, dt_b_s: f64) {
        if !self.altitude_aligned {
            self.altitude_m = altitude_m;
            self.climb_mps = 0.0;
            self.altitude_aligned = true;
        } else {
            let w = self.config.altitude_bandwidth_rps;
            let e = altitude_m - self.altitude_m;
            // critically damped; the gains saturate at 1 for a slow barometer
            self.altitude_m += (2.0 * w * dt_b_s).min(1.0) * e;
            self.climb_mps += (w * w * dt_b_s).min(1.0 / dt_b_s.max(1e-9)) * e;
        }
        self.estimate.altitude_m = self.altitude_m;
        self.estimate.climb_rate_mps = self.climb_mps;
    }

    /// An airspeed reading (validated), `dt_p_s` since the previous one.
    pub(crate) fn airspeed(&mut self, airspeed_mps: f64, dt_p_s: f64) {
        if !self.airspeed_aligned || self.attitude.is_none() {
            // no attitude: no acceleration to integrate, the reading is the estimate
            self.airspeed_mps = airspeed_mps;
            self.airspeed_bias_mps2 = 0.0;
            self.airspeed_aligned = self.attitude.is_some();
        } else {
            let w = self.config.airspeed_bandwidth_rps;
            let e = airspeed_mps - self.airspeed_mps;
            // critically damped; the gains saturate at 1 for a slow pitot (as the altitude's)
            self.airspeed_mps += (2.0 * w * dt_p_s).min(1.0) * e;
            self.airspeed_bias_mps2 += (w * w * dt_p_s).min(1.0 / dt_p_s.max(1e-9)) * e;
        }
        self.estimate.airspeed_mps = self.airspeed_mps;
    }

    /// A GNSS fix (validated) arriving at `t_s`, valid at `fix.t_s`: heading aiding and the
    /// position reference.
    pub(crate) fn gnss(&mut self, t_s: f64, fix: &GnssFix) {
        let c = self.config;
        let latency = (t_s - fix.t_s).max(0.0);
        let since_last = self
            .fix
            .map_or(0.0, |f| (fix.t_s - f.t_s).clamp(0.0, HEADING_BLEND_S));
        self.fix = Some(*fix);
        if fix.ground_speed_mps() >= c.heading_min_ground_speed_mps {
            let yaw_rate = self.yaw_rate(&self.estimate.body_rate_rps);
            let course_now = wrap_pi(fix.course_rad() + yaw_rate * latency);
            match &mut self.attitude {
                Some(Attitude::Mekf(m)) => {
                    let failed = m.update_heading(course_now, c.heading_std_rad).is_err();
                    self.broken |= failed;
                }
                Some(Attitude::Thesis { heading_rad, .. }) => {
                    // a first-order blend towards the course, time constant
                    // HEADING_BLEND_S, whatever the fix rate
                    let k = (since_last / HEADING_BLEND_S).min(1.0);
                    *heading_rad = wrap_pi(*heading_rad + k * wrap_pi(course_now - *heading_rad));
                }
                None => {}
            }
            self.update_attitude_estimate();
        }
        self.estimate.course_rad = Some(fix.course_rad());
    }

    /// The horizontal position now: the last fix advanced by its velocity.
    pub(crate) fn advance_position(&mut self, t_s: f64) {
        if let Some(f) = self.fix {
            let dt = (t_s - f.t_s).clamp(0.0, 5.0);
            self.estimate.position_ne_m = Some([
                f.position_ned_m[0] + f.velocity_ned_mps[0] * dt,
                f.position_ned_m[1] + f.velocity_ned_mps[1] * dt,
            ]);
        }
    }
}
