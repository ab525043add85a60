//! Mini SSC II mode (jumper on): the 3-byte command `FF servo position`.
//!
//! ```text
//! byte 0: 0xFF            sync, the only byte that may be 0xFF
//! byte 1: servo number    0x00..=0xFE: 16·bank + channel (+ 8 for the wide range)
//! byte 2: position        0x00..=0xFE; 127 = neutral
//! ```
//!
//! Servo numbers 0–7 drive channels 0–7 with the narrow ("90°") range, 8–15 the same channels
//! with the wide ("180°", 500–2500 µs) range; a board whose servo-number setting is `n`
//! answers `16n..=16n+15` (README, "Protocol facts").

use crate::error::{PololuError, check};

/// The Mini SSC II sync byte.
pub const SYNC: u8 = 0xFF;
/// The largest servo number or position (0xFF is the sync).
pub const MAX_VALUE: u8 = 0xFE;
/// Neutral position.
pub const NEUTRAL: u8 = 127;

/// The pulse range selected by the servo number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MiniSscRange {
    /// Servo numbers 0–7 (+16·bank): about 1000–2000 µs (inferred).
    Narrow,
    /// Servo numbers 8–15 (+16·bank): 500–2500 µs (confirmed by Pololu staff).
    #[default]
    Wide,
}

/// A validated Mini SSC II command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MiniSscCommand {
    servo: u8,
    position: u8,
}

impl MiniSscCommand {
    /// A command from the raw servo number and position.
    ///
    /// # Errors
    /// [`PololuError::OutOfRange`] if either is 0xFF (the sync value).
    pub fn new(servo_number: u8, position: u8) -> Result<Self, PololuError> {
        check("servo", servo_number.into(), 0, MAX_VALUE.into())?;
        check("position", position.into(), 0, MAX_VALUE.into())?;
        Ok(Self {
            servo: servo_number,
            position,
        })
    }

    /// A command for `channel` (0–7) of the board with servo-number setting `bank` (0–15).
    ///
    /// # Errors
    /// [`PololuError::OutOfRange`] for a channel above 7, a bank above 15, a position of 0xFF, or
    /// bank 15 with the wide range on channel 7 (servo number 0xFF is the sync).
    pub fn for_channel(
        bank: u8,
        channel: u8,
        range: MiniSscRange,
        position: u8,
    ) -> Result<Self, PololuError> {
        check("channel", channel.into(), 0, 7)?;
        check("bank", bank.into(), 0, 15)?;
        let wide = if range == MiniSscRange::Wide { 8 } else { 0 };
        Self::new(16 * bank + channel + wide, position)
    }

    /// The servo number byte.
    #[must_use]
    pub fn servo_number(&self) -> u8 {
        self.servo
    }

    /// The position byte.
    #[must_use]
    pub fn position(&self) -> u8 {
        self.position
    }

    /// The channel (0–7) on its board.
    #[must_use]
    pub fn channel(&self) -> u8 {
        self.servo % 8
    }

    /// The servo-number setting (bank) of the board that answers this command.
    #[must_use]
    pub fn bank(&self) -> u8 {
        self.servo / 16
    }

    /// The pulse range selected by the servo number.
    #[must_use]
    pub fn range(&self) -> MiniSscRange {
        if self.servo % 16 >= 8 {
            MiniSscRange::Wide
        } else {
            MiniSscRange::Narrow
        }
    }

    /// The three bytes on the wire.
    #[must_use]
    pub fn encode(&self) -> [u8; 3] {
        [SYNC, self.servo, self.position]
    }
}
