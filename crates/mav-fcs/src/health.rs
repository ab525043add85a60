//! Sensor validity: which samples reach the estimator, and the counts of those that do not.
//!
//! ```text
//! an IMU sample is rejected (counted, never fed to a filter or a loop) when
//!   non-finite      any rate or specific force is NaN or infinite
//!   out of range    |rate| >= gyro_range or |specific force| >= accel_range on any axis
//!                   (a saturated sensor reads its full scale)
//!   stale           its frame counter equals the last accepted sample's (a repeated frame),
//!                   or its time is not after the last accepted sample's
//!   stuck           the three gyro readings bit-identical for `stuck_samples` in a row
//! ```

use mav_hal_landmark10::Lm10Sample;

use crate::config::ImuLimits;

/// One IMU sample as the flight computer takes it: body rates and specific force in body
/// axes, and the frame counter if the sensor has one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuReading {
    /// The sensor's frame counter (`None`: the sensor has none; staleness is then judged by
    /// time only).
    pub counter: Option<u8>,
    /// Body rates p, q, r, rad/s.
    pub gyro_rps: [f64; 3],
    /// Specific force in body axes, m/s² (`[0, 0, −g]` level at rest).
    pub specific_force_mps2: [f64; 3],
}

impl From<&Lm10Sample> for ImuReading {
    fn from(s: &Lm10Sample) -> Self {
        Self {
            counter: Some(s.counter()),
            gyro_rps: s.rate_body_rps,
            specific_force_mps2: s.accel_body_mps2,
        }
    }
}

/// Why a sample was not used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Rejection {
    /// A NaN or infinite value.
    NonFinite,
    /// A value at or beyond the sensor's range.
    OutOfRange,
    /// A repeated frame or a time that does not advance.
    Stale,
    /// The gyro readings have not changed for the configured number of samples.
    Stuck,
}

impl core::fmt::Display for Rejection {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::NonFinite => "not finite",
            Self::OutOfRange => "out of the sensor's range",
            Self::Stale => "stale (repeated frame)",
            Self::Stuck => "gyro stuck",
        })
    }
}

/// What became of this step's IMU sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleVerdict {
    /// Used.
    Accepted,
    /// No sample this step.
    Missing,
    /// Rejected, and why.
    Rejected(Rejection),
}

/// Counts since start (they saturate; they never wrap).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    /// Steps run.
    pub steps: u64,
    /// IMU samples accepted.
    pub accepted: u64,
    /// Steps with no IMU sample.
    pub missing: u64,
    /// IMU samples rejected as not finite.
    pub non_finite: u64,
    /// IMU samples rejected as out of range.
    pub out_of_range: u64,
    /// IMU samples rejected as stale.
    pub stale: u64,
    /// IMU samples rejected as stuck.
    pub stuck: u64,
    /// Accelerometer updates skipped by the gate.
    pub accel_gated: u64,
    /// Barometric altitudes rejected (not finite or implausible).
    pub baro_rejected: u64,
    /// Airspeeds rejected.
    pub airspeed_rejected: u64,
    /// GNSS fixes rejected.
    pub gnss_rejected: u64,
    /// Times FAILSAFE was entered.
    pub failsafes: u64,
}

impl core::fmt::Display for Counters {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} steps: IMU {} accepted, {} missing, {} rejected ({} not finite, {} out of range, \
             {} stale, {} stuck); {} accelerometer updates gated; rejected {} baro, {} airspeed, \
             {} GNSS; {} failsafes",
            self.steps,
            self.accepted,
            self.missing,
            self.non_finite + self.out_of_range + self.stale + self.stuck,
            self.non_finite,
            self.out_of_range,
            self.stale,
            self.stuck,
            self.accel_gated,
            self.baro_rejected,
            self.airspeed_rejected,
            self.gnss_rejected,
            self.failsafes
        )
    }
}

pub(crate) fn bump(c: &mut u64) {
    *c = c.saturating_add(1);
}

/// The IMU checker: remembers the last accepted sample and the run of identical gyro readings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ImuChecker {
    limits: ImuLimits,
    last_counter: Option<u8>,
    last_t_s: Option<f64>,
    last_gyro: [u64; 3],
    same_in_a_row: u32,
}

impl ImuChecker {
    pub(crate) fn new(limits: ImuLimits) -> Self {
        Self {
            limits,
            last_counter: None,
            last_t_s: None,
            last_gyro: [u64::MAX; 3],
            same_in_a_row: 0,
        }
    }

    /// The verdict on `s` at `t_s`; an accepted sample becomes the reference for the next.
    pub(crate) fn check(&mut self, t_s: f64, s: &ImuReading) -> SampleVerdict {
        let all = s.gyro_rps.iter().chain(&s.specific_force_mps2);
        if !t_s.is_finite() || all.clone().any(|v| !v.is_finite()) {
            return SampleVerdict::Rejected(Rejection::NonFinite);
        }
        if s.gyro_rps
            .iter()
            .any(|v| v.abs() >= self.limits.gyro_range_rps)
            || s.specific_force_mps2
                .iter()
                .any(|v| v.abs() >= self.limits.accel_range_mps2)
        {
            return SampleVerdict::Rejected(Rejection::OutOfRange);
        }
        let repeated = matches!((s.counter, self.last_counter), (Some(a), Some(b)) if a == b);
        let not_later = self.last_t_s.is_some_and(|t0| t_s <= t0);
        if repeated || not_later {
            return SampleVerdict::Rejected(Rejection::Stale);
        }
        let bits = s.gyro_rps.map(f64::to_bits);
        if bits == self.last_gyro {
            self.same_in_a_row = self.same_in_a_row.saturating_add(1);
        } else {
            self.same_in_a_row = 1;
            self.last_gyro = bits;
        }
        if self.same_in_a_row >= self.limits.stuck_samples {
            return SampleVerdict::Rejected(Rejection::Stuck);
        }
        self.last_counter = s.counter;
        self.last_t_s = Some(t_s);
        SampleVerdict::Accepted
    }
}
