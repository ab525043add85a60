//! The flight computer: one step per IMU sample period, from sensor readings to surface
//! angles, servo commands and thrust.
//!
//! ```text
//! step(t, inputs):
//!   1. validity: the IMU sample is accepted, missing or rejected (non-finite, out of range,
//!      stale, stuck) and counted; air data and GNSS fixes are checked the same way
//!   2. estimation, with accepted data only: airspeed, IMU (align on the first sample or
//!      after a gap of more than REALIGN_AFTER_SAMPLES periods), GNSS heading aiding, barometer
//!   3. status:  ALIGNING --aligned and healthy--> ENGAGED --fault--> FAILSAFE --re-arm--> ENGAGED
//!   4. ENGAGED: the mode scheduler and loops on the estimate (track guidance on the GNSS
//!      position); ALIGNING / FAILSAFE: the configured safe surfaces and thrust
//!   5. surfaces -> calibrated servo pulses -> board commands
//! ```
//!
//! The faults that end ENGAGED, checked in this order each step:
//!
//! | cause | condition |
//! |---|---|
//! | gyro stuck | the three gyro readings bit-identical for `imu.stuck_samples` samples |
//! | IMU silent | no accepted IMU sample for `failsafe.silence_samples` periods |
//! | estimator failed | the attitude filter's covariance broke down |
//! | estimator diverged | tilt standard deviation above `estimator.max_attitude_std_rad` |
//! | accelerometer gated | `estimator.max_gated_in_a_row` accelerometer updates skipped in a row |
//! | altitude lost | no valid barometric altitude for `air_data.baro_timeout_s` |
//!
//! FAILSAFE is left only through [`FlightComputer::rearm`], accepted once the sensors and the
//! estimator have been healthy (every check above passing, an IMU sample accepted each step)
//! for `failsafe.rearm_healthy_s`. The loops then restart from their trims (`Transfer::Reset`).
//! While in FAILSAFE the estimator keeps running on accepted samples; the scheduler is frozen
//! (its time-in-mode does not advance).
//!
//! Nothing here allocates, and nothing in the step can panic or return an error: every
//! configuration value was validated by [`FlightComputer::new`].

use mav_control::{
    Autopilot, FlightMode, Lateral, LateralGuidance, LateralInputs, Measurements, PidGains,
    Protections, References, SampleTime, Scheduler, Transfer,
};
use mav_frames::{Controls, Surfaces};

use crate::FcsError;
use crate::config::{AlphaSource, FcsConfig, LoopGains};
use crate::health::{Counters, ImuChecker, ImuReading, Rejection, SampleVerdict, bump};
use crate::nav::{Estimate, GnssFix, Navigator};
use crate::servo::{ServoMap, Servos};

/// After a gap of more than this many sample periods without an accepted IMU sample, the
/// attitude is realigned from the accelerometer (keeping the heading and the biases) instead
/// of being propagated over the gap.
pub const REALIGN_AFTER_SAMPLES: f64 = 5.0;

/// Why the computer entered FAILSAFE.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum FailsafeCause {
    /// The gyro readings stopped changing.
    GyroStuck {
        /// Identical samples in a row.
        samples: u32,
    },
    /// No accepted IMU sample for this long.
    ImuSilent {
        /// Time since the last accepted sample, s.
        silent_s: f64,
    },
    /// The attitude filter's covariance broke down.
    EstimatorFailed,
    /// The tilt standard deviation exceeded its bound.
    EstimatorDiverged {
        /// Tilt standard deviation, rad.
        tilt_std_rad: f64,
    },
    /// The accelerometer updates were skipped by the gate this many times in a row.
    AccelerometerGated {
        /// Updates skipped in a row.
        updates: u32,
    },
    /// No valid barometric altitude for this long.
    AltitudeLost {
        /// Time since the last valid reading, s.
        silent_s: f64,
    },
    /// The servo link failed (reported by the runner: [`FlightComputer::servo_link_lost`]).
    ServoLinkLost,
}

impl core::fmt::Display for FailsafeCause {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::GyroStuck { samples } => {
                write!(f, "gyro stuck ({samples} identical samples)")
            }
            Self::ImuSilent { silent_s } => write!(f, "IMU silent for {:.0} ms", silent_s * 1e3),
            Self::EstimatorFailed => f.write_str("attitude filter covariance broke down"),
            Self::EstimatorDiverged { tilt_std_rad } => write!(
                f,
                "attitude estimate untrustworthy (tilt std {:.1} deg)",
                tilt_std_rad.to_degrees()
            ),
            Self::AccelerometerGated { updates } => {
                write!(
                    f,
                    "accelerometer rejected by the gate {updates} times in a row"
                )
            }
            Self::AltitudeLost { silent_s } => write!(
                f,
                "no valid barometric altitude for {:.0} ms",
                silent_s * 1e3
            ),
            Self::ServoLinkLost => f.write_str("servo link lost"),
        }
    }
}

/// The computer's status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Status {
    /// Waiting for the first accepted IMU sample and barometer reading (safe outputs).
    Aligning,
    /// Flying the schedule.
    Engaged,
    /// Safe outputs until re-armed.
    Failsafe(FailsafeCause),
}

impl Status {
    /// `ALIGNING`, `ENGAGED` or `FAILSAFE`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Aligning => "ALIGNING",
            Self::Engaged => "ENGAGED",
            Self::Failsafe(_) => "FAILSAFE",
        }
    }
}

impl core::fmt::Display for Status {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Failsafe(c) => write!(f, "FAILSAFE ({c})"),
            s => f.write_str(s.name()),
        }
    }
}

/// A status transition: when, from what, to what.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatusChange {
    /// Time, s.
    pub t_s: f64,
    /// Status before.
    pub from: Status,
    /// Status after (a FAILSAFE carries its cause).
    pub to: Status,
    /// For a re-arm: how long the sensors had been healthy, s.
    pub healthy_s: Option<f64>,
}

impl core::fmt::Display for StatusChange {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "t = {:.3} s: {} -> {}",
            self.t_s,
            self.from.name(),
            self.to
        )?;
        if let Some(h) = self.healthy_s {
            write!(f, " (re-armed after {h:.2} s healthy)")?;
        }
        Ok(())
    }
}

/// One step's sensor data; `None` where nothing arrived this step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs {
    /// The IMU sample.
    pub imu: Option<ImuReading>,
    /// Barometric altitude, m (positive up).
    pub baro_altitude_m: Option<f64>,
    /// Indicated airspeed, m/s.
    pub airspeed_mps: Option<f64>,
    /// A GNSS fix that arrived this step.
    pub gnss: Option<GnssFix>,
}

/// What one step produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output<M> {
    /// Time of the step, s.
    pub t_s: f64,
    /// Status after the step.
    pub status: Status,
    /// The scheduler's mode.
    pub mode: M,
    /// `Some((from, to))` when the scheduler switched mode in this step.
    pub mode_change: Option<(M, M)>,
    /// `Some` when the status changed in this step.
    pub status_change: Option<StatusChange>,
    /// What became of this step's IMU sample.
    pub sample: SampleVerdict,
    /// Thrust and surface commands.
    pub commands: Controls,
    /// The servo pulses and board commands for the surfaces.
    pub servos: Servos,
    /// The navigation estimate.
    pub estimate: Estimate,
    /// The references the loops used (ENGAGED), else the last ones.
    pub references: References,
    /// What the envelope protections and limits did in this step (none outside ENGAGED).
    pub protections: Protections,
}

/// The flight computer; see the [module docs](self).
#[derive(Debug, Clone)]
pub struct FlightComputer<M> {
    config: FcsConfig,
    dt: SampleTime,
    scheduler: Scheduler<M>,
    guidance: LateralGuidance,
    nav: Navigator,
    checker: ImuChecker,
    servos: ServoMap,
    status: Status,
    counters: Counters,
    last_imu_s: Option<f64>,
    last_baro_s: Option<f64>,
    last_airspeed_s: Option<f64>,
    healthy_since_s: Option<f64>,
    /// The estimate may count as settled from this time on, s: `estimator.settle_s` after
    /// an alignment from the accelerometer, at once after one to a known attitude.
    settle_from_s: Option<f64>,
    /// The estimate has settled since the last alignment (latched until the next).
    settled: bool,
    references: References,
    last_change: Option<StatusChange>,
}

fn pid(g: LoopGains) -> PidGains {
    PidGains {
        kp: g.kp,
        ki: g.ki,
        kd: g.kd,
    }
}

fn clamp_into(s: &Surfaces, travel: &[(f64, f64); 3]) -> Surfaces {
    Surfaces {
        delta_ht_rad: s.delta_ht_rad.clamp(travel[0].0, travel[0].1),
        delta_vt_rad: s.delta_vt_rad.clamp(travel[1].0, travel[1].1),
        delta_s_rad: s.delta_s_rad.clamp(travel[2].0, travel[2].1),
    }
}

impl<M: Copy + PartialEq + core::fmt::Debug> FlightComputer<M> {
    /// A computer flying `modes` from `initial` with `autopilot` (its gains replaced by
    /// those `config.gains` gives), the lateral law `lateral`, configured by `config`.
    ///
    /// # Errors
    /// The first invalid configuration field ([`FcsConfig::validate`]), a bad schedule
    /// ([`FcsError::Control`]).
    pub fn new(
        config: &FcsConfig,
        mut autopilot: Autopilot,
        modes: &[FlightMode<M>],
        initial: M,
        lateral: Lateral,
    ) -> Result<Self, FcsError> {
        config.validate()?;
        let g = &config.gains;
        let loops = autopilot.loops_mut();
        if let Some(k) = g.altitude {
            loops.altitude.set_gains(pid(k))?;
        }
        if let Some(k) = g.pitch {
            loops.pitch.set_gains(pid(k))?;
        }
        if let Some(k) = g.heading {
            loops.heading.set_gains(pid(k))?;
        }
        if let Some(k) = g.bank {
            loops.bank.set_gains(pid(k))?;
        }
        if let Some(k) = g.airspeed {
            loops.airspeed.set_gains(pid(k))?;
        }
        if let Some(k) = g.thrust_to_stator_rad_per_n {
            autopilot.set_thrust_to_stator(k)?;
        }
        let limits = config.limits.applied_to(autopilot.limits())?;
        autopilot.set_limits(limits);
        let dt = SampleTime::new(config.period_s())?;
        let scheduler = Scheduler::new(autopilot, modes, initial)?;
        // before it engages, the references of the mode it will fly
        let references = scheduler.current().references;
        Ok(Self {
            config: *config,
            dt,
            scheduler,
            guidance: LateralGuidance::new(lateral),
            nav: Navigator::new(config.estimator, config.period_s()),
            checker: ImuChecker::new(config.imu),
            servos: ServoMap::new(&config.servos)?,
            status: Status::Aligning,
            counters: Counters::default(),
            last_imu_s: None,
            last_baro_s: None,
            last_airspeed_s: None,
            healthy_since_s: None,
            settle_from_s: None,
            settled: false,
            references,
            last_change: None,
        })
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &FcsConfig {
        &self.config
    }

    /// The status.
    #[must_use]
    pub fn status(&self) -> Status {
        self.status
    }

    /// The counts of accepted, missing and rejected data, and of failsafes.
    #[must_use]
    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    /// Whether the attitude estimate has settled since the last alignment
    /// (`estimator.settle_s` and `estimator.settled_attitude_std_rad`): until then the
    /// total-energy control is on standby.
    #[must_use]
    pub fn estimate_settled(&self) -> bool {
        self.settled
    }

    /// The navigation estimate.
    #[must_use]
    pub fn estimate(&self) -> &Estimate {
        self.nav.estimate()
    }

    /// The mode scheduler (its mode, the autopilot and its loops).
    #[must_use]
    pub fn scheduler(&self) -> &Scheduler<M> {
        &self.scheduler
    }

    /// The last status change.
    #[must_use]
    pub fn last_change(&self) -> Option<StatusChange> {
        self.last_change
    }

    /// The servo outputs of the configured safe positions (what a runner writes when a link
    /// is lost or it is stopped).
    #[must_use]
    pub fn safe_servos(&self) -> Servos {
        let s = clamp_into(&self.config.failsafe.surfaces, self.servos.travel_rad());
        self.servos.map(&s)
    }

    /// How long the sensors and estimator have been healthy at `t_s`, s (0 if not now).
    #[must_use]
    pub fn healthy_for_s(&self, t_s: f64) -> f64 {
        self.healthy_since_s.map_or(0.0, |t0| (t_s - t0).max(0.0))
    }

    fn change(&mut self, t_s: f64, to: Status, healthy_s: Option<f64>) -> StatusChange {
        let c = StatusChange {
            t_s,
            from: self.status,
            to,
            healthy_s,
        };
        if matches!(to, Status::Failsafe(_)) {
            bump(&mut self.counters.failsafes);
        }
        self.status = to;
        self.last_change = Some(c);
        c
    }

    /// The runner could not write to the servo link at `t_s`: FAILSAFE (from any status; the
    /// change, or `None` if already in FAILSAFE). Its outputs are the safe positions, for a
    /// link that comes back.
    pub fn servo_link_lost(&mut self, t_s: f64) -> Option<StatusChange> {
        if matches!(self.status, Status::Failsafe(_)) {
            return None;
        }
        Some(self.change(t_s, Status::Failsafe(FailsafeCause::ServoLinkLost), None))
    }

    /// Aligns the attitude estimate to a known attitude at `t_s` (roll, pitch, heading, rad)
    /// with gyro biases `gyro_bias_rps`, instead of from the first accelerometer sample: an
    /// alignment done before (on the ground at rest, or carried over a restart). The
    /// estimator's initial standard deviations stay those of the configuration; the estimate
    /// counts as settled without the wait `estimator.settle_s` of an alignment from the
    /// accelerometer (its tilt deviation must still be within the bound). The
    /// status changes at the next step as usual (ENGAGED on the first accepted sample with
    /// the air data the configuration needs).
    ///
    /// # Errors
    /// [`FcsError::InvalidConfig`] for a non-finite angle or bias; nothing changes then.
    pub fn align(
        &mut self,
        t_s: f64,
        attitude_rad: [f64; 3],
        gyro_bias_rps: [f64; 3],
    ) -> Result<(), FcsError> {
        let names = ["alignment roll", "alignment pitch", "alignment heading"];
        for (name, v) in names.into_iter().zip(attitude_rad) {
            crate::config::finite(name, v)?;
        }
        for v in gyro_bias_rps {
            crate::config::finite("alignment gyro bias", v)?;
        }
        crate::config::finite("alignment time", t_s)?;
        let [roll, pitch, heading] = attitude_rad;
        self.nav.align_to(roll, pitch, heading, gyro_bias_rps);
        self.settle_from_s = Some(t_s);
        self.settled = false;
        Ok(())
    }

    /// Leaves FAILSAFE: the loops restart from the current mode's trim.
    ///
    /// # Errors
    /// [`FcsError::NotInFailsafe`]; [`FcsError::RearmRefused`] with how long the sensors
    /// have been healthy and how long they must be.
    pub fn rearm(&mut self, t_s: f64) -> Result<StatusChange, FcsError> {
        if !matches!(self.status, Status::Failsafe(_)) {
            return Err(FcsError::NotInFailsafe);
        }
        let healthy_s = self.healthy_for_s(t_s);
        let needed_s = self.config.failsafe.rearm_healthy_s;
        // 1 ns of slack: sample times are sums of periods
        if self.healthy_since_s.is_none() || healthy_s < needed_s - 1e-9 {
            return Err(FcsError::RearmRefused {
                healthy_s,
                needed_s,
            });
        }
        self.scheduler.reengage(Transfer::Reset);
        self.guidance = LateralGuidance::new(self.guidance.lateral());
        Ok(self.change(t_s, Status::Engaged, Some(healthy_s)))
    }

    fn verdict(&mut self, t_s: f64, imu: Option<&ImuReading>) -> SampleVerdict {
        let c = &mut self.counters;
        let Some(r) = imu else {
            bump(&mut c.missing);
            return SampleVerdict::Missing;
        };
        let v = self.checker.check(t_s, r);
        match v {
            SampleVerdict::Accepted => bump(&mut c.accepted),
            SampleVerdict::Missing => bump(&mut c.missing),
            SampleVerdict::Rejected(Rejection::NonFinite) => bump(&mut c.non_finite),
            SampleVerdict::Rejected(Rejection::OutOfRange) => bump(&mut c.out_of_range),
            SampleVerdict::Rejected(Rejection::Stale) => bump(&mut c.stale),
            SampleVerdict::Rejected(Rejection::Stuck) => bump(&mut c.stuck),
        }
        v
    }

    /// The first fault that holds now, if any.
    fn fault(&self, t_s: f64, verdict: SampleVerdict) -> Option<FailsafeCause> {
        let period = self.config.period_s();
        if verdict == SampleVerdict::Rejected(Rejection::Stuck) {
            return Some(FailsafeCause::GyroStuck {
                samples: self.config.imu.stuck_samples,
            });
        }
        let silence = f64::from(self.config.failsafe.silence_samples) * period;
        if let Some(t0) = self.last_imu_s {
            let silent_s = t_s - t0;
            if silent_s >= silence - 1e-6 * period {
                return Some(FailsafeCause::ImuSilent { silent_s });
            }
        }
        if self.nav.broken {
            return Some(FailsafeCause::EstimatorFailed);
        }
        let e = self.nav.estimate();
        if e.tilt_std_rad > self.config.estimator.max_attitude_std_rad {
            return Some(FailsafeCause::EstimatorDiverged {
                tilt_std_rad: e.tilt_std_rad,
            });
        }
        if self.nav.gated_in_a_row >= self.config.estimator.max_gated_in_a_row {
            return Some(FailsafeCause::AccelerometerGated {
                updates: self.nav.gated_in_a_row,
            });
        }
        let timeout = self.config.air_data.baro_timeout_s;
        match self.last_baro_s {
            Some(t0) if self.config.air_data.require_baro && t_s - t0 >= timeout => {
                Some(FailsafeCause::AltitudeLost { silent_s: t_s - t0 })
            }
            _ => None,
        }
    }

    /// One step at time `t_s` with this step's sensor data. Never fails, never allocates.
    pub fn step(&mut self, t_s: f64, inputs: &Inputs) -> Output<M> {
        bump(&mut self.counters.steps);
        let period = self.config.period_s();
        let verdict = self.verdict(t_s, inputs.imu.as_ref());
        let limits = self.config.air_data;
        // 2. estimation, accepted data only
        let accepted = verdict == SampleVerdict::Accepted;
        if let (true, Some(r)) = (accepted, inputs.imu.as_ref()) {
            let gap = self.last_imu_s.map(|t0| t_s - t0);
            match gap {
                Some(dt) if self.nav.has_attitude() && dt <= REALIGN_AFTER_SAMPLES * period => {
                    let s = self.nav.imu(&r.gyro_rps, &r.specific_force_mps2, dt);
                    if !s.accel_used {
                        bump(&mut self.counters.accel_gated);
                    }
                }
                // aligned before the first sample ([`FlightComputer::align`])
                None if self.nav.has_attitude() => {
                    let s = self.nav.imu(&r.gyro_rps, &r.specific_force_mps2, period);
                    if !s.accel_used {
                        bump(&mut self.counters.accel_gated);
                    }
                }
                _ => {
                    let heading = self.nav.alignment_heading();
                    let bias = self.nav.bias();
                    self.nav.align(&r.specific_force_mps2, heading, bias);
                    self.settle_from_s = Some(t_s + self.config.estimator.settle_s);
                    self.settled = false;
                }
            }
            self.last_imu_s = Some(t_s);
        }
        // the pitot after the IMU: the filter compares it with the airspeed propagated to now
        if let Some(v) = inputs.airspeed_mps {
            if v.is_finite() && (0.0..=limits.max_airspeed_mps).contains(&v) {
                let dt_p = self
                    .last_airspeed_s
                    .map_or(period, |t0| (t_s - t0).max(period));
                self.nav.airspeed(v, dt_p);
                self.last_airspeed_s = Some(t_s);
            } else {
                bump(&mut self.counters.airspeed_rejected);
            }
        }
        if let Some(fix) = inputs.gnss {
            if crate::nav::plausible(
                &fix,
                t_s,
                limits.max_gnss_position_m,
                limits.max_gnss_speed_mps,
            ) {
                self.nav.gnss(t_s, &fix);
            } else {
                bump(&mut self.counters.gnss_rejected);
            }
        }
        if let Some(h) = inputs.baro_altitude_m {
            if h.is_finite() && (limits.min_altitude_m..=limits.max_altitude_m).contains(&h) {
                let dt_b = self.last_baro_s.map_or(period, |t0| (t_s - t0).max(period));
                self.nav.baro(h, dt_b);
                self.last_baro_s = Some(t_s);
            } else {
                bump(&mut self.counters.baro_rejected);
            }
        }
        self.nav.advance_position(t_s);
        // 3. health and status
        let fault = if self.nav.is_aligned(self.config.air_data.require_baro) {
            self.fault(t_s, verdict)
        } else {
            None
        };
        let healthy =
            accepted && self.nav.is_aligned(self.config.air_data.require_baro) && fault.is_none();
        if healthy {
            self.healthy_since_s.get_or_insert(t_s);
        } else {
            self.healthy_since_s = None;
        }
        let mut status_change = None;
        match (self.status, fault) {
            (Status::Aligning, None) if healthy => {
                status_change = Some(self.change(t_s, Status::Engaged, None));
            }
            (Status::Engaged, Some(cause)) => {
                status_change = Some(self.change(t_s, Status::Failsafe(cause), None));
            }
            _ => {}
        }
        // 4. commands
        let mut protections = Protections::default();
        let (commands, mode_change) = if self.status == Status::Engaged {
            let e = *self.nav.estimate();
            let c = &self.config.estimator;
            self.settled |= self.settle_from_s.is_some_and(|t0| t_s >= t0 - 1e-9)
                && e.tilt_std_rad <= c.settled_attitude_std_rad;
            // the energy control flies the estimated pitch: only on a settled estimate
            self.scheduler
                .autopilot_mut()
                .set_energy_standby(!self.settled);
            let y = Measurements {
                altitude_m: e.altitude_m,
                pitch_rad: e.pitch_rad,
                heading_rad: e.heading_rad,
                bank_rad: e.roll_rad,
                airspeed_mps: e.airspeed_mps,
                climb_rate_mps: e.climb_rate_mps,
                alpha_rad: alpha_estimate(&e, &self.config.estimator.alpha),
            };
            let lateral = e.position_ne_m.map(|[n, east]| LateralInputs {
                north_m: n,
                east_m: east,
                heading_rad: e.heading_rad,
                course_rad: e.course_rad.unwrap_or(e.heading_rad),
            });
            let dt = self.dt;
            let guidance = &mut self.guidance;
            let step = self.scheduler.update_with(dt, &y, |mode, r| {
                if let Some(l) = &lateral {
                    guidance.update(dt, mode.loops.heading, &mut r.heading_rad, l);
                }
            });
            self.references = step.references;
            protections = step.protections;
            (step.commands, step.switched)
        } else {
            if self.status == Status::Aligning && self.nav.has_altitude() {
                // not engaged yet: the mode's references, at the altitude it will start from
                self.references = References {
                    altitude_m: self.nav.estimate().altitude_m,
                    ..self.scheduler.current().references
                };
            }
            let f = &self.config.failsafe;
            (
                Controls {
                    thrust_n: f.thrust_n,
                    surfaces: f.surfaces,
                },
                None,
            )
        };
        // 5. servos (the commands are clamped into the servos' travel: what the board does)
        let travel = self.servos.travel_rad();
        let commands = Controls {
            thrust_n: commands.thrust_n,
            surfaces: clamp_into(&commands.surfaces, travel),
        };
        Output {
            t_s,
            status: self.status,
            mode: self.scheduler.mode(),
            mode_change,
            status_change,
            sample: verdict,
            commands,
            servos: self.servos.map(&commands.surfaces),
            estimate: *self.nav.estimate(),
            references: self.references,
            protections,
        }
    }
}

/// The angle of attack for the energy control's alpha limiter, from `source`
/// ([`AlphaSource`]); NaN (no limiting) for [`AlphaSource::None`] and below 3 m/s of airspeed.
fn alpha_estimate(e: &Estimate, source: &AlphaSource) -> f64 {
    if e.airspeed_mps.is_nan() || e.airspeed_mps < 3.0 {
        return f64::NAN;
    }
    match source {
        AlphaSource::None => f64::NAN,
        AlphaSource::FlightPath => {
            let sin_gamma = (e.climb_rate_mps / e.airspeed_mps).clamp(-1.0, 1.0);
            e.pitch_rad
                - crate::math::atan2(sin_gamma, crate::math::sqrt(1.0 - sin_gamma * sin_gamma))
        }
        AlphaSource::Load(l) => {
            let q = 0.5 * l.air_density_kgpm3 * e.airspeed_mps * e.airspeed_mps;
            l.alpha_at_zero_load_rad - l.rad_per_load_per_pa * e.specific_force_mps2[2] / q
        }
    }
}
