//! Test signals added to one reference of a flight mode: the steps and sinusoids of a flight
//! test or of the thesis's hardware-in-the-loop pitch tests (ch.5 sec.3: a 0.5 rad sinusoidal
//! and a 0.1 rad step pitch command), and the doublets of system identification.
//!
//! ```text
//! τ = time in the mode − start_s;  the reference gets + a · s(τ), with
//!   Step     s = 1                              for τ >= 0
//!   Sine     s = sin(2π τ / period_s)            for 0 <= τ < cycles · period_s
//!   Doublet  s = +1 on [0, width_s), −1 on [width_s, 2 width_s)
//!   and s = 0 outside those windows (before the start, after the last cycle)
//! ```
//!
//! The scheduler adds the signal after the altitude ramp and before any outer loop
//! ([`Scheduler::update_with`](crate::Scheduler::update_with)): the references a step reports
//! include it.

use crate::autopilot::References;
use crate::error::{ControlError, Result, finite, positive};

/// The reference a signal is added to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ReferenceChannel {
    /// Altitude, m.
    Altitude,
    /// Pitch angle, rad.
    Pitch,
    /// Heading (or course), rad.
    Heading,
    /// Bank angle, rad.
    Bank,
    /// Airspeed, m/s.
    Airspeed,
}

impl ReferenceChannel {
    /// The reference of this channel in `r`.
    fn slot(self, r: &mut References) -> &mut f64 {
        match self {
            Self::Altitude => &mut r.altitude_m,
            Self::Pitch => &mut r.pitch_rad,
            Self::Heading => &mut r.heading_rad,
            Self::Bank => &mut r.bank_rad,
            Self::Airspeed => &mut r.airspeed_mps,
        }
    }
}

/// The signal's shape (its unit amplitude form; see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum SignalShape {
    /// A step, held to the end of the mode.
    Step,
    /// Whole cycles of a sine starting upwards.
    Sine {
        /// Period, s (> 0).
        period_s: f64,
        /// Number of cycles (> 0; a fraction ends the signal mid-cycle).
        cycles: f64,
    },
    /// One doublet: up for `width_s`, down for `width_s`.
    Doublet {
        /// Width of each half, s (> 0).
        width_s: f64,
    },
}

/// A test signal on one reference; built with [`Excitation::new`] (validated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excitation {
    channel: ReferenceChannel,
    shape: SignalShape,
    amplitude: f64,
    start_s: f64,
}

impl Excitation {
    /// `amplitude` (the channel's unit: rad, m or m/s) times `shape`, starting `start_s` after
    /// the mode is entered.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`] for a non-finite amplitude or start;
    /// [`ControlError::NotPositive`] for a start before the mode's entry, or a period, a
    /// cycle count or a doublet width that is not > 0.
    pub fn new(
        channel: ReferenceChannel,
        shape: SignalShape,
        amplitude: f64,
        start_s: f64,
    ) -> Result<Self> {
        finite("excitation amplitude", amplitude)?;
        finite("excitation start", start_s)?;
        if start_s < 0.0 {
            return Err(ControlError::NotPositive {
                name: "excitation start (time in the mode, s)",
                value: start_s,
            });
        }
        match shape {
            SignalShape::Step => {}
            SignalShape::Sine { period_s, cycles } => {
                positive("excitation sine period", period_s)?;
                positive("excitation sine cycles", cycles)?;
            }
            SignalShape::Doublet { width_s } => {
                positive("excitation doublet width", width_s)?;
            }
        }
        Ok(Self {
            channel,
            shape,
            amplitude,
            start_s,
        })
    }

    /// The reference the signal is added to.
    #[must_use]
    pub fn channel(&self) -> ReferenceChannel {
        self.channel
    }

    /// The shape.
    #[must_use]
    pub fn shape(&self) -> SignalShape {
        self.shape
    }

    /// The amplitude (the channel's unit).
    #[must_use]
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// The signal at `time_in_mode_s` (0 before the start and after the end).
    #[must_use]
    pub fn value(&self, time_in_mode_s: f64) -> f64 {
        let tau = time_in_mode_s - self.start_s;
        if tau.is_nan() || tau < 0.0 {
            return 0.0;
        }
        let s = match self.shape {
            SignalShape::Step => 1.0,
            SignalShape::Sine { period_s, cycles } => {
                if tau < cycles * period_s {
                    crate::math::sin_cos(core::f64::consts::TAU * tau / period_s).0
                } else {
                    0.0
                }
            }
            SignalShape::Doublet { width_s } => {
                if tau < width_s {
                    1.0
                } else if tau < 2.0 * width_s {
                    -1.0
                } else {
                    0.0
                }
            }
        };
        self.amplitude * s
    }

    /// Adds the signal at `time_in_mode_s` to its reference in `references`.
    pub fn apply(&self, time_in_mode_s: f64, references: &mut References) {
        *self.channel.slot(references) += self.value(time_in_mode_s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_shapes() {
        let sine = SignalShape::Sine {
            period_s: 4.0,
            cycles: 1.5,
        };
        let e = Excitation::new(ReferenceChannel::Pitch, sine, 0.5, 2.0).unwrap();
        assert_eq!(e.value(1.999), 0.0);
        assert!((e.value(3.0) - 0.5).abs() < 1e-15); // a quarter period: the crest
        assert!((e.value(5.0) + 0.5).abs() < 1e-15); // three quarters: the trough
        assert_eq!(e.value(8.0), 0.0); // 1.5 cycles end at 2 + 6 s
        let step = Excitation::new(ReferenceChannel::Pitch, SignalShape::Step, 0.1, 1.0).unwrap();
        assert_eq!(
            (step.value(0.5), step.value(1.0), step.value(1e6)),
            (0.0, 0.1, 0.1)
        );
        let d = Excitation::new(
            ReferenceChannel::Bank,
            SignalShape::Doublet { width_s: 1.0 },
            0.2,
            0.0,
        )
        .unwrap();
        assert_eq!((d.value(0.5), d.value(1.5), d.value(2.0)), (0.2, -0.2, 0.0));
        let mut r = References {
            pitch_rad: 0.05,
            ..References::default()
        };
        e.apply(3.0, &mut r);
        assert!((r.pitch_rad - 0.55).abs() < 1e-15);
        assert!(e.value(f64::NAN) == 0.0);
    }

    #[test]
    fn bad_input_excitation() {
        let sine = |period_s, cycles| SignalShape::Sine { period_s, cycles };
        assert!(matches!(
            Excitation::new(ReferenceChannel::Pitch, SignalShape::Step, f64::NAN, 0.0),
            Err(ControlError::NonFinite { name: "excitation amplitude", value }) if value.is_nan()
        ));
        assert!(matches!(
            Excitation::new(ReferenceChannel::Pitch, sine(0.0, 1.0), 0.5, 0.0),
            Err(ControlError::NotPositive { name: "excitation sine period", value }) if value == 0.0
        ));
        assert!(matches!(
            Excitation::new(ReferenceChannel::Pitch, sine(4.0, -1.0), 0.5, 0.0),
            Err(ControlError::NotPositive { name: "excitation sine cycles", value }) if value == -1.0
        ));
        assert!(matches!(
            Excitation::new(
                ReferenceChannel::Pitch,
                SignalShape::Doublet {
                    width_s: f64::INFINITY
                },
                0.5,
                0.0
            ),
            Err(ControlError::NonFinite {
                name: "excitation doublet width",
                ..
            })
        ));
        assert!(matches!(
            Excitation::new(ReferenceChannel::Pitch, SignalShape::Step, 0.5, -1.0),
            Err(ControlError::NotPositive { value, .. }) if value == -1.0
        ));
    }
}
