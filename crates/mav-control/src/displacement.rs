//! The thesis's displacement autopilot (ch.4 sec.7, eq. 4.58).
//!
//! ```text
//! G_c(s) = K_a/(s + p),  p = 10 rad/s (the servo pole 1/tau, tau = 0.1 s), K_a > 0
//! loop: 1 + G_c(s)(−G(s)) = 0   <=>   delta = −K_a/(s + p) (ref − y)
//! exact ZOH equivalent (the c2d of G_c), a = e^{−p dt}:
//!   x_{k+1} = a x_k + (K_a/p)(1 − a) e_k ,   delta_k = −x_k ,   e_k = ref_k − y_k
//! ```
//! The block is strictly proper: `delta_k` depends on errors up to `k − 1`. Its DC gain is
//! `−K_a/p`, so Table 4.7's unity-DC-servo gain is `K = −K_a/10` (docs/model.md#control).
//!
//! A sample with a non-finite reference or measurement is skipped: the state is not advanced
//! and the output (which does not depend on that sample) is held.

use crate::block::{Controller, Reset, SampleTime};
use crate::error::{Result, finite, positive};
use crate::math::{exp, exp_m1};

/// The pole of the thesis's amplifier-servo block, rad/s (eq. 4.58: `s + 10`).
pub const THESIS_SERVO_POLE_RAD_S: f64 = 10.0;

/// `delta = −K_a/(s + p) (ref − y)`, discretised exactly; see the [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct DisplacementAutopilot {
    ka: f64,
    pole: f64,
    x: f64,
    cached_dt_s: f64,
    a: f64,
    b: f64,
}

impl DisplacementAutopilot {
    /// The thesis block `K_a/(s + 10)`.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`](crate::ControlError::NonFinite) for a non-finite `K_a`.
    pub fn thesis(ka: f64) -> Result<Self> {
        Self::new(ka, THESIS_SERVO_POLE_RAD_S)
    }

    /// `K_a/(s + pole)`.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`](crate::ControlError::NonFinite) for a non-finite `K_a`,
    /// [`ControlError::NotPositive`](crate::ControlError::NotPositive) for `pole <= 0`.
    pub fn new(ka: f64, pole_rad_s: f64) -> Result<Self> {
        finite("K_a", ka)?;
        positive("autopilot pole", pole_rad_s)?;
        Ok(Self {
            ka,
            pole: pole_rad_s,
            x: 0.0,
            cached_dt_s: f64::NAN,
            a: 0.0,
            b: 0.0,
        })
    }

    /// The gain `K_a`.
    #[must_use]
    pub fn ka(&self) -> f64 {
        self.ka
    }

    /// The equivalent unity-DC-servo gain `K = −K_a/p` (Table 4.7's convention).
    #[must_use]
    pub fn unity_servo_gain(&self) -> f64 {
        -self.ka / self.pole
    }

    /// Bumpless start: the next output is `current_output` (a non-finite one changes nothing).
    pub fn engage(&mut self, current_output: f64) {
        if current_output.is_finite() {
            self.x = -current_output;
        }
    }
}

impl Controller for DisplacementAutopilot {
    /// One update: returns `delta_k = −x_k`, then advances `x`. With a non-finite `reference`
    /// or `measurement` (or a state that would not be finite) the sample is skipped: the output
    /// is the same `−x_k` and `x` is not advanced, so the next update returns it again.
    fn update(&mut self, dt: SampleTime, reference: f64, measurement: f64) -> f64 {
        let out = -self.x;
        if !(reference.is_finite() && measurement.is_finite()) {
            return out;
        }
        let dt_s = dt.seconds();
        if self.cached_dt_s.to_bits() != dt_s.to_bits() {
            self.cached_dt_s = dt_s;
            self.a = exp(-self.pole * dt_s);
            self.b = -(self.ka / self.pole) * exp_m1(-self.pole * dt_s);
        }
        let x = self.a * self.x + self.b * (reference - measurement);
        if x.is_finite() {
            self.x = x;
        }
        out
    }
}

impl Reset for DisplacementAutopilot {
    fn reset(&mut self) {
        self.x = 0.0;
    }
}
