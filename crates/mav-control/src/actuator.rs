//! Servo model `delta/v = 1/(tau s + 1)` (thesis eq. 4.57, tau = 0.1 s) with position and
//! rate limits, discretised exactly for a command held over each sample.
//!
//! ```text
//! v_sat = clamp(v, lo, hi)                                   position limit on the command
//! delta' = sat_R((v_sat − delta)/tau)                        rate limit R (rad/s)
//! no rate limit:  delta_{k+1} = v_sat + e^{−dt/tau} (delta_k − v_sat)            (exact ZOH)
//! rate limited, g = |v_sat − delta_k|, s = sign(v_sat − delta_k):
//!   g <= R tau :  as above (the linear law is already within the rate limit)
//!   else        :  t1 = (g − R tau)/R  (time spent at the rate limit)
//!                  t1 >= dt : delta_{k+1} = delta_k + s R dt
//!                  t1 <  dt : delta_{k+1} = v_sat − s R tau e^{−(dt − t1)/tau}
//! tau = 0: an ideal servo (delta = v_sat), still subject to the rate limit.
//! ```
//! Because the command is clamped and the solution between samples is a convex combination of
//! the position and the clamped command, the position never leaves `[lo, hi]` once inside.
//!
//! A non-finite command holds the position over its sample (the state is unchanged); so does a
//! finite one whose new position would not be finite. The position is therefore always finite.

use crate::block::{Limits, Reset, SampleTime, Siso};
use crate::error::{Result, finite, positive, time_constant};
use crate::math::exp;

/// Servo time constant used by the thesis, s (eq. 4.57; typical servos 0.05-0.25 s).
pub const THESIS_SERVO_TIME_CONSTANT_S: f64 = 0.1;

/// Parameters of an [`Actuator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorOptions {
    /// First-order time constant `tau`, s (`>= 0`; 0 = ideal servo).
    pub time_constant_s: f64,
    /// Position limits on the deflection (`None`: unlimited).
    pub position_limits: Option<Limits>,
    /// Rate limit, units per second (`None`: unlimited; else `> 0`).
    pub rate_limit_per_s: Option<f64>,
}

impl Default for ActuatorOptions {
    /// The thesis servo: `tau = 0.1 s` (eq. 4.57), no limits.
    fn default() -> Self {
        Self {
            time_constant_s: THESIS_SERVO_TIME_CONSTANT_S,
            position_limits: None,
            rate_limit_per_s: None,
        }
    }
}

/// A first-order servo with position and rate limits; see the [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    tau_s: f64,
    limits: Option<Limits>,
    rate: Option<f64>,
    position: f64,
    cached_dt_s: f64,
    decay: f64,
}

impl Actuator {
    /// A servo at position 0.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`](crate::ControlError::NonFinite) for a non-finite time
    /// constant or rate, [`ControlError::NegativeTimeConstant`](crate::ControlError::NegativeTimeConstant)
    /// for `tau < 0`, [`ControlError::NotPositive`](crate::ControlError::NotPositive) for a
    /// rate limit `<= 0`.
    pub fn new(options: ActuatorOptions) -> Result<Self> {
        let tau_s = time_constant("servo time constant", options.time_constant_s)?;
        let rate = match options.rate_limit_per_s {
            Some(r) => Some(positive("servo rate limit", r)?),
            None => None,
        };
        let mut a = Self {
            tau_s,
            limits: options.position_limits,
            rate,
            position: 0.0,
            cached_dt_s: f64::NAN,
            decay: 0.0,
        };
        a.set_position(0.0)?;
        Ok(a)
    }

    /// Put the servo at `position` (clamped into the position limits), e.g. the trim deflection.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`](crate::ControlError::NonFinite) for a non-finite position.
    pub fn set_position(&mut self, position: f64) -> Result<()> {
        finite("servo position", position)?;
        self.position = self.limits.map_or(position, |l| l.clamp(position));
        Ok(())
    }

    /// Current position.
    #[must_use]
    pub fn position(&self) -> f64 {
        self.position
    }

    /// The time constant, s.
    #[must_use]
    pub fn time_constant_s(&self) -> f64 {
        self.tau_s
    }

    fn decay(&mut self, dt_s: f64) -> f64 {
        if self.cached_dt_s.to_bits() != dt_s.to_bits() {
            self.cached_dt_s = dt_s;
            self.decay = if self.tau_s == 0.0 {
                0.0
            } else {
                exp(-dt_s / self.tau_s)
            };
        }
        self.decay
    }
}

impl Siso for Actuator {
    /// Hold `command` over one sample; returns the position at the end of the sample.
    ///
    /// A non-finite command (NaN or infinite, with or without position limits: an infinite
    /// command is not read as full deflection) holds the position over the sample and changes
    /// no state; the next finite command continues from there.
    fn step(&mut self, dt: SampleTime, command: f64) -> f64 {
        if !command.is_finite() {
            return self.position;
        }
        let dt_s = dt.seconds();
        let v = self.limits.map_or(command, |l| l.clamp(command));
        let decay = self.decay(dt_s);
        let x = self.position;
        let next = match self.rate {
            None => v + decay * (x - v),
            Some(r) => {
                let gap = v - x;
                let g = gap.abs();
                let s = gap.signum();
                if g <= r * self.tau_s {
                    v + decay * (x - v)
                } else {
                    let t1 = (g - r * self.tau_s) / r;
                    if t1 >= dt_s {
                        x + s * r * dt_s
                    } else if self.tau_s == 0.0 {
                        v
                    } else {
                        v - s * r * self.tau_s * exp(-(dt_s - t1) / self.tau_s)
                    }
                }
            }
        };
        // A finite command far out of an unlimited servo's range can still overflow.
        if next.is_finite() {
            self.position = next;
        }
        self.position
    }
}

impl Reset for Actuator {
    /// Back to position 0 (clamped into the limits).
    fn reset(&mut self) {
        self.position = self.limits.map_or(0.0, |l| l.clamp(0.0));
    }
}
