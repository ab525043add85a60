//! Per-channel calibration: surface angle (rad) → pulse width (µs) → protocol units.
//!
//! ```text
//! pulse_us = clamp(neutral_us + s · us_per_rad · angle_rad, min_us, max_us)   s = +1 / −1
//! Mini SSC II position = round((pulse_us − span.min_us) / (span.max_us − span.min_us) · 254)
//! Pololu absolute      = round(2 · pulse_us)                      (0.5 µs units, 500..=5500)
//! ```
//!
//! The travel limits matter: the thesis's horizontal and vertical tails collide (ch. 6), so
//! a channel's `min_us..=max_us` is where its surface may go, and commands beyond it are
//! clamped (and flagged as saturated), never sent.

use crate::command::Command;
use crate::error::PololuError;
use crate::mini_ssc::{self, MiniSscCommand, MiniSscRange};
use crate::pololu_mode::{ABSOLUTE_MAX, ABSOLUTE_MIN, PololuCommand};

/// Shortest pulse the board can produce, µs (the manual; README, "Protocol facts").
pub const BOARD_MIN_US: f64 = 250.0;
/// Longest pulse the board can produce, µs (the manual; README, "Protocol facts").
pub const BOARD_MAX_US: f64 = 2750.0;

/// A servo pulse width in microseconds (finite by construction).
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct PulseUs(f64);

impl PulseUs {
    /// A pulse width.
    ///
    /// # Errors
    /// [`PololuError::NotFinite`] for NaN or infinity.
    pub fn new(pulse_us: f64) -> Result<Self, PololuError> {
        if pulse_us.is_finite() {
            Ok(Self(pulse_us))
        } else {
            Err(PololuError::NotFinite {
                field: "pulse_us",
                value: pulse_us,
            })
        }
    }

    /// The width in µs.
    #[must_use]
    pub fn get(self) -> f64 {
        self.0
    }

    /// Pololu absolute position (0.5 µs units) for this pulse.
    ///
    /// # Errors
    /// [`PololuError::PulseOutOfRange`] outside 250–2750 µs.
    pub fn to_absolute(self) -> Result<u16, PololuError> {
        let half = round_non_negative(self.0 * 2.0);
        if half < f64::from(ABSOLUTE_MIN) || half > f64::from(ABSOLUTE_MAX) {
            return Err(PololuError::PulseOutOfRange {
                pulse_us: self.0,
                min_us: f64::from(ABSOLUTE_MIN) / 2.0,
                max_us: f64::from(ABSOLUTE_MAX) / 2.0,
            });
        }
        Ok(half as u16)
    }
}

/// Rounds half up; negative input gives a negative result that callers reject.
fn round_non_negative(x: f64) -> f64 {
    if x < 0.0 {
        return x;
    }
    let t = (x + 0.5) as u64;
    t as f64
}

/// Direction of a channel: whether a positive angle lengthens the pulse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// Positive angle → longer pulse.
    #[default]
    Normal,
    /// Positive angle → shorter pulse.
    Reversed,
}

/// The pulse range a Mini SSC II position 0–254 spans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MiniSscSpan {
    /// Pulse at position 0, µs.
    pub min_us: f64,
    /// Pulse at position 254, µs.
    pub max_us: f64,
}

impl MiniSscSpan {
    /// Servo numbers 8–15: 500–2500 µs (confirmed by Pololu staff; README, "Sources").
    pub const WIDE: Self = Self {
        min_us: 500.0,
        max_us: 2500.0,
    };
    /// Servo numbers 0–7: about 1000–2000 µs (inferred: half the wide span about neutral).
    pub const NARROW: Self = Self {
        min_us: 1000.0,
        max_us: 2000.0,
    };

    /// The default span of a range.
    #[must_use]
    pub fn of(range: MiniSscRange) -> Self {
        match range {
            MiniSscRange::Wide => Self::WIDE,
            MiniSscRange::Narrow => Self::NARROW,
        }
    }

    /// The pulse width of a position (linear, 254 steps).
    #[must_use]
    pub fn pulse_us(&self, position: u8) -> f64 {
        self.min_us
            + f64::from(position) / f64::from(mini_ssc::MAX_VALUE) * (self.max_us - self.min_us)
    }

    /// The nearest position for a pulse width.
    ///
    /// # Errors
    /// [`PololuError::PulseOutOfRange`] if the pulse lies outside the span (by more than half a
    /// step).
    pub fn position(&self, pulse: PulseUs) -> Result<u8, PololuError> {
        let steps = (pulse.get() - self.min_us) / (self.max_us - self.min_us)
            * f64::from(mini_ssc::MAX_VALUE);
        let pos = round_non_negative(steps);
        if !(0.0..=f64::from(mini_ssc::MAX_VALUE)).contains(&pos) {
            return Err(PololuError::PulseOutOfRange {
                pulse_us: pulse.get(),
                min_us: self.min_us,
                max_us: self.max_us,
            });
        }
        Ok(pos as u8)
    }
}

/// A pulse computed from an angle, and whether the travel limits clipped it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// The pulse to send.
    pub pulse: PulseUs,
    /// True if the requested angle was beyond the travel limits.
    pub saturated: bool,
}

/// Calibration of one channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelCalibration {
    neutral_us: f64,
    us_per_rad: f64,
    direction: Direction,
    min_us: f64,
    max_us: f64,
}

impl Default for ChannelCalibration {
    /// Neutral 1500 µs, 1000 µs per 90° (≈ 636.6 µs/rad), normal direction, travel
    /// 1000–2000 µs (±45°). Configuration, not a measured servo.
    fn default() -> Self {
        Self {
            neutral_us: 1500.0,
            us_per_rad: 1000.0 / core::f64::consts::FRAC_PI_2,
            direction: Direction::Normal,
            min_us: 1000.0,
            max_us: 2000.0,
        }
    }
}

impl ChannelCalibration {
    /// A validated calibration.
    ///
    /// # Errors
    /// [`PololuError::NotFinite`] for a non-finite neutral or limit,
    /// [`PololuError::InvalidGain`] for a zero or non-finite gain,
    /// [`PololuError::InvalidTravel`] unless `min_us < max_us` inside the board's 250–2750 µs,
    /// [`PololuError::NeutralOutsideTravel`] unless the neutral lies inside.
    pub fn new(
        neutral_us: f64,
        us_per_rad: f64,
        direction: Direction,
        min_us: f64,
        max_us: f64,
    ) -> Result<Self, PololuError> {
        for (field, value) in [
            ("neutral_us", neutral_us),
            ("min_us", min_us),
            ("max_us", max_us),
        ] {
            if !value.is_finite() {
                return Err(PololuError::NotFinite { field, value });
            }
        }
        if !(us_per_rad.is_finite() && us_per_rad != 0.0) {
            return Err(PololuError::InvalidGain { us_per_rad });
        }
        if !(min_us < max_us && min_us >= BOARD_MIN_US && max_us <= BOARD_MAX_US) {
            return Err(PololuError::InvalidTravel {
                min_us,
                max_us,
                hw_min_us: BOARD_MIN_US,
                hw_max_us: BOARD_MAX_US,
            });
        }
        if !(min_us..=max_us).contains(&neutral_us) {
            return Err(PololuError::NeutralOutsideTravel {
                neutral_us,
                min_us,
                max_us,
            });
        }
        Ok(Self {
            neutral_us,
            us_per_rad,
            direction,
            min_us,
            max_us,
        })
    }

    /// Neutral pulse, µs.
    #[must_use]
    pub fn neutral_us(&self) -> f64 {
        self.neutral_us
    }

    /// Travel limits, µs.
    #[must_use]
    pub fn travel_us(&self) -> (f64, f64) {
        (self.min_us, self.max_us)
    }

    fn signed_gain(&self) -> f64 {
        match self.direction {
            Direction::Normal => self.us_per_rad,
            Direction::Reversed => -self.us_per_rad,
        }
    }

    /// Travel limits as angles, rad (smaller first).
    #[must_use]
    pub fn travel_rad(&self) -> (f64, f64) {
        let a = self.angle_rad(PulseUs(self.min_us));
        let b = self.angle_rad(PulseUs(self.max_us));
        (a.min(b), a.max(b))
    }

    /// The pulse for a surface angle, clamped to the travel limits.
    ///
    /// # Errors
    /// [`PololuError::NotFinite`] for a NaN or infinite angle.
    pub fn pulse(&self, angle_rad: f64) -> Result<Pulse, PololuError> {
        if !angle_rad.is_finite() {
            return Err(PololuError::NotFinite {
                field: "angle_rad",
                value: angle_rad,
            });
        }
        let raw = self.neutral_us + self.signed_gain() * angle_rad;
        let clamped = raw.clamp(self.min_us, self.max_us);
        Ok(Pulse {
            pulse: PulseUs(clamped),
            saturated: raw < self.min_us || raw > self.max_us,
        })
    }

    /// The surface angle a pulse corresponds to (no clamping).
    #[must_use]
    pub fn angle_rad(&self, pulse: PulseUs) -> f64 {
        (pulse.get() - self.neutral_us) / self.signed_gain()
    }
}

/// How a channel is addressed on the wire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Addressing {
    /// Mini SSC II: board bank (servo-number setting), range and the span of that range.
    MiniSsc {
        /// Servo-number setting of the board (0–15).
        bank: u8,
        /// Narrow or wide range.
        range: MiniSscRange,
        /// Pulse span of positions 0–254 in that range.
        span: MiniSscSpan,
    },
    /// Pololu mode, absolute positions (command 4); servo number = 8·bank + channel.
    Pololu {
        /// Servo-number setting of the board (0–15).
        bank: u8,
    },
}

/// One calibrated servo output: channel, addressing and calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoChannel {
    channel: u8,
    addressing: Addressing,
    calibration: ChannelCalibration,
}

impl ServoChannel {
    /// A channel (0–7).
    ///
    /// # Errors
    /// [`PololuError::OutOfRange`] for a channel above 7 or bank above 15 (or bank 15, wide
    /// range, channel 7 in Mini SSC mode), [`PololuError::PulseOutOfRange`] if the travel
    /// limits do not fit in the Mini SSC span.
    pub fn new(
        channel: u8,
        addressing: Addressing,
        calibration: ChannelCalibration,
    ) -> Result<Self, PololuError> {
        let ch = Self {
            channel,
            addressing,
            calibration,
        };
        // Both travel ends must be encodable.
        ch.command_for_pulse(PulseUs(calibration.min_us))?;
        ch.command_for_pulse(PulseUs(calibration.max_us))?;
        Ok(ch)
    }

    /// The calibration.
    #[must_use]
    pub fn calibration(&self) -> &ChannelCalibration {
        &self.calibration
    }

    /// The channel number (0–7).
    #[must_use]
    pub fn channel(&self) -> u8 {
        self.channel
    }

    /// The command for a pulse width.
    ///
    /// # Errors
    /// Out-of-range channel/bank, or a pulse outside what the protocol can express.
    pub fn command_for_pulse(&self, pulse: PulseUs) -> Result<Command, PololuError> {
        crate::error::check("channel", self.channel.into(), 0, 7)?;
        match self.addressing {
            Addressing::MiniSsc { bank, range, span } => {
                let pos = span.position(pulse)?;
                Ok(MiniSscCommand::for_channel(bank, self.channel, range, pos)?.into())
            }
            Addressing::Pololu { bank } => {
                crate::error::check("bank", bank.into(), 0, 15)?;
                let cmd = PololuCommand::SetPositionAbsolute {
                    servo: 8 * bank + self.channel,
                    position: pulse.to_absolute()?,
                };
                cmd.validate()?;
                Ok(cmd.into())
            }
        }
    }

    /// The command for a surface angle (clamped to the travel limits), and the pulse.
    ///
    /// # Errors
    /// [`PololuError::NotFinite`] for a NaN or infinite angle.
    pub fn command(&self, angle_rad: f64) -> Result<(Command, Pulse), PololuError> {
        let p = self.calibration.pulse(angle_rad)?;
        Ok((self.command_for_pulse(p.pulse)?, p))
    }
}
