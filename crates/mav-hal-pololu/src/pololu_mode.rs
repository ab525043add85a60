//! Pololu mode (jumper off): `80 01 cmd servo data…`, and the bank command `80 02 n`.
//!
//! ```text
//! 0x80  start (the only byte with bit 7 set)
//! 0x01  device id of the 8-servo controller  (0x02: the servo-number setting, 3 bytes)
//! cmd   0..=5
//! servo 0..=127
//! data  0..=0x7F, one byte (cmds 0, 1, 2) or two (cmds 3, 4, 5)
//!
//! cmd 0  set parameters  data = on << 6 | reversed << 5 | range (0..=31)
//! cmd 1  set speed       data = speed 0..=127 (×50 µs/s; 0 = instant)
//! cmd 2  position 7-bit  data = 0..=127
//! cmd 3  position 8-bit  data1 = pos >> 7, data2 = pos & 0x7F  (pos 0..=255)
//! cmd 4  absolute        data1 = pos >> 7, data2 = pos & 0x7F  (pos 500..=5500, 0.5 µs units)
//! cmd 5  set neutral     same as cmd 4
//! 80 02 n      bank n = 0..=15 (Pololu servos 8n..8n+7), stored, effective after a power cycle
//! 80 02 0x10   flash the current bank on the green LED
//! ```
//!
//! All from the manual's text (README, "Protocol facts" and "Sources").

use crate::command::Packet;
use crate::error::{PololuError, check};

/// Pololu-mode start byte.
pub const START: u8 = 0x80;
/// Device id of the 8-servo controller.
pub const DEVICE_SERVO: u8 = 0x01;
/// Device id of the servo-number (bank) setting.
pub const DEVICE_BANK: u8 = 0x02;
/// The bank "query" value: flash the setting on the green LED.
pub const BANK_QUERY: u8 = 0x10;
/// Shortest absolute position (0.5 µs units): 250 µs.
pub const ABSOLUTE_MIN: u16 = 500;
/// Longest absolute position (0.5 µs units): 2750 µs.
pub const ABSOLUTE_MAX: u16 = 5500;

/// A Pololu-mode command. Fields are checked when the command is encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PololuCommand {
    /// Command 0: on/off, direction and range.
    SetParameters {
        /// Servo number 0–127.
        servo: u8,
        /// Output on.
        on: bool,
        /// Reverse the direction of commands 2 and 3.
        reversed: bool,
        /// Range 0–31 (default 15; 0 holds the servo at neutral).
        range: u8,
    },
    /// Command 1: speed 0–127 (×50 µs/s; 0 jumps at once).
    SetSpeed {
        /// Servo number 0–127.
        servo: u8,
        /// Speed 0–127.
        speed: u8,
    },
    /// Command 2: 7-bit position 0–127 (scaled by range, offset by neutral; turns the servo on).
    SetPosition7 {
        /// Servo number 0–127.
        servo: u8,
        /// Position 0–127.
        position: u8,
    },
    /// Command 3: 8-bit position 0–255.
    SetPosition8 {
        /// Servo number 0–127.
        servo: u8,
        /// Position 0–255.
        position: u8,
    },
    /// Command 4: absolute pulse width in 0.5 µs units, 500–5500 (turns the servo on).
    SetPositionAbsolute {
        /// Servo number 0–127.
        servo: u8,
        /// Position 500–5500 (half microseconds).
        position: u16,
    },
    /// Command 5: neutral in 0.5 µs units, 500–5500 (default 3000; moves the servo there).
    SetNeutral {
        /// Servo number 0–127.
        servo: u8,
        /// Position 500–5500 (half microseconds).
        position: u16,
    },
    /// `80 02 n`: store servo-number setting `n` (0–15); effective after a power cycle. Send
    /// with only one board connected.
    SetBank {
        /// Bank 0–15.
        bank: u8,
    },
    /// `80 02 10`: flash the servo-number setting on the green LED; nothing changes.
    QueryBank,
}

impl PololuCommand {
    /// The command number (0–5), or `None` for the bank commands (device id 2).
    #[must_use]
    pub fn command_number(&self) -> Option<u8> {
        match self {
            Self::SetParameters { .. } => Some(0),
            Self::SetSpeed { .. } => Some(1),
            Self::SetPosition7 { .. } => Some(2),
            Self::SetPosition8 { .. } => Some(3),
            Self::SetPositionAbsolute { .. } => Some(4),
            Self::SetNeutral { .. } => Some(5),
            Self::SetBank { .. } | Self::QueryBank => None,
        }
    }

    /// Bytes on the wire: 5 (cmds 0–2), 6 (cmds 3–5) or 3 (bank commands).
    #[must_use]
    pub fn encoded_len(&self) -> usize {
        match self.command_number() {
            Some(0..=2) => 5,
            Some(_) => 6,
            None => 3,
        }
    }

    /// The servo number, if the command addresses one.
    #[must_use]
    pub fn servo(&self) -> Option<u8> {
        match *self {
            Self::SetParameters { servo, .. }
            | Self::SetSpeed { servo, .. }
            | Self::SetPosition7 { servo, .. }
            | Self::SetPosition8 { servo, .. }
            | Self::SetPositionAbsolute { servo, .. }
            | Self::SetNeutral { servo, .. } => Some(servo),
            Self::SetBank { .. } | Self::QueryBank => None,
        }
    }

    /// Checks every field against what the board accepts.
    ///
    /// # Errors
    /// [`PololuError::OutOfRange`] for a servo above 127, range above 31, speed or 7-bit position
    /// above 127, absolute or neutral position outside 500–5500, bank above 15.
    pub fn validate(&self) -> Result<(), PololuError> {
        if let Some(servo) = self.servo() {
            check("servo", servo.into(), 0, 127)?;
        }
        match *self {
            Self::SetParameters { range, .. } => check("range", range.into(), 0, 31),
            Self::SetSpeed { speed, .. } => check("speed", speed.into(), 0, 127),
            Self::SetPosition7 { position, .. } => check("position", position.into(), 0, 127),
            Self::SetPosition8 { .. } | Self::QueryBank => Ok(()),
            Self::SetPositionAbsolute { position, .. } | Self::SetNeutral { position, .. } => {
                check(
                    "position",
                    position.into(),
                    ABSOLUTE_MIN.into(),
                    ABSOLUTE_MAX.into(),
                )
            }
            Self::SetBank { bank } => check("bank", bank.into(), 0, 15),
        }
    }

    /// Validates and encodes the command.
    ///
    /// # Errors
    /// Whatever [`PololuCommand::validate`] rejects.
    pub fn encode(&self) -> Result<Packet, PololuError> {
        self.validate()?;
        let mut b = [0u8; 6];
        b[0] = START;
        match *self {
            Self::SetBank { bank } => {
                b[1] = DEVICE_BANK;
                b[2] = bank;
            }
            Self::QueryBank => {
                b[1] = DEVICE_BANK;
                b[2] = BANK_QUERY;
            }
            _ => {
                b[1] = DEVICE_SERVO;
                b[2] = self.command_number().unwrap_or(0);
                b[3] = self.servo().unwrap_or(0);
                match *self {
                    Self::SetParameters {
                        on,
                        reversed,
                        range,
                        ..
                    } => b[4] = (u8::from(on) << 6) | (u8::from(reversed) << 5) | range,
                    Self::SetSpeed { speed: v, .. } | Self::SetPosition7 { position: v, .. } => {
                        b[4] = v;
                    }
                    Self::SetPosition8 { position, .. } => {
                        b[4] = position >> 7;
                        b[5] = position & 0x7F;
                    }
                    Self::SetPositionAbsolute { position, .. }
                    | Self::SetNeutral { position, .. } => {
                        // position ≤ 5500 < 2^14 after validation, so both halves fit in 7 bits.
                        b[4] = ((position >> 7) & 0x7F) as u8;
                        b[5] = (position & 0x7F) as u8;
                    }
                    Self::SetBank { .. } | Self::QueryBank => {}
                }
            }
        }
        Ok(Packet::new(b, self.encoded_len()))
    }
}
