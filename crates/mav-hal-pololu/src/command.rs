//! Either protocol as one [`Command`], its encoded [`Packet`], and the board-side
//! [`CommandDecoder`] (used by the simulated board and the round-trip tests).

use crate::error::PololuError;
use crate::mini_ssc::{self, MiniSscCommand};
use crate::pololu_mode::{self, PololuCommand};

/// An encoded command: up to 6 bytes, no allocation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Packet {
    bytes: [u8; 6],
    len: u8,
}

impl Packet {
    pub(crate) fn new(bytes: [u8; 6], len: usize) -> Self {
        Self {
            bytes,
            len: len.min(6) as u8,
        }
    }

    /// The bytes on the wire.
    #[must_use]
    pub fn as_bytes(&self) -> &[u8] {
        &self.bytes[..usize::from(self.len)]
    }

    /// Number of bytes.
    #[must_use]
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }

    /// Never true for an encoded command.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// The board's protocol, chosen by its jumper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Protocol {
    /// Jumper on: Mini SSC II (the thesis's choice, 9600 baud).
    #[default]
    MiniSsc,
    /// Jumper off: Pololu mode (2000–40000 baud, auto-detected).
    Pololu,
}

/// A command in either protocol.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// Mini SSC II.
    MiniSsc(MiniSscCommand),
    /// Pololu mode.
    Pololu(PololuCommand),
}

impl From<MiniSscCommand> for Command {
    fn from(c: MiniSscCommand) -> Self {
        Self::MiniSsc(c)
    }
}

impl From<PololuCommand> for Command {
    fn from(c: PololuCommand) -> Self {
        Self::Pololu(c)
    }
}

impl Command {
    /// Which protocol the command belongs to.
    #[must_use]
    pub fn protocol(&self) -> Protocol {
        match self {
            Self::MiniSsc(_) => Protocol::MiniSsc,
            Self::Pololu(_) => Protocol::Pololu,
        }
    }

    /// Validates and encodes.
    ///
    /// # Errors
    /// Whatever [`PololuCommand::validate`] rejects (Mini SSC commands are valid by
    /// construction).
    pub fn encode(&self) -> Result<Packet, PololuError> {
        match self {
            Self::MiniSsc(c) => {
                let [a, b, d] = c.encode();
                Ok(Packet::new([a, b, d, 0, 0, 0], 3))
            }
            Self::Pololu(c) => c.encode(),
        }
    }

    /// Validates and encodes into `out`, returning the number of bytes written.
    ///
    /// # Errors
    /// [`PololuError::BufferTooSmall`] if `out` is too short, or whatever
    /// [`Command::encode`] rejects.
    pub fn encode_into(&self, out: &mut [u8]) -> Result<usize, PololuError> {
        let p = self.encode()?;
        let got = out.len();
        let dst = out.get_mut(..p.len()).ok_or(PololuError::BufferTooSmall {
            needed: p.len(),
            got,
        })?;
        dst.copy_from_slice(p.as_bytes());
        Ok(p.len())
    }
}

/// Board-side decoder of the byte stream, for one [`Protocol`]. Any byte the real board would
/// reject (its red-LED fatal state) is an error; the decoder then waits for the next start
/// byte.
#[derive(Debug, Clone)]
pub struct CommandDecoder {
    mode: Protocol,
    buf: [u8; 6],
    len: usize,
}

impl CommandDecoder {
    /// A decoder for `mode`.
    #[must_use]
    pub fn new(mode: Protocol) -> Self {
        Self {
            mode,
            buf: [0; 6],
            len: 0,
        }
    }

    /// The protocol being decoded.
    #[must_use]
    pub fn protocol(&self) -> Protocol {
        self.mode
    }

    fn fail(
        &mut self,
        byte: u8,
        offset: usize,
        mode: &'static str,
    ) -> Option<Result<Command, PololuError>> {
        self.len = 0;
        Some(Err(PololuError::UnexpectedByte {
            byte,
            offset: offset as u8,
            mode,
        }))
    }

    /// Pushes one byte; returns a command when one is complete, or an error for a byte the
    /// board would reject.
    ///
    /// # Errors
    /// An item is [`PololuError::UnexpectedByte`] for a malformed stream, or
    /// [`PololuError::OutOfRange`] for a well-formed Pololu command with an invalid absolute
    /// position.
    pub fn push(&mut self, byte: u8) -> Option<Result<Command, PololuError>> {
        match self.mode {
            Protocol::MiniSsc => self.push_mini_ssc(byte),
            Protocol::Pololu => self.push_pololu(byte),
        }
    }

    fn push_mini_ssc(&mut self, byte: u8) -> Option<Result<Command, PololuError>> {
        const M: &str = "mini ssc";
        let offset = self.len;
        if offset == 0 {
            if byte != mini_ssc::SYNC {
                return self.fail(byte, 0, M);
            }
            self.buf[0] = byte;
            self.len = 1;
            return None;
        }
        if byte == mini_ssc::SYNC {
            // A sync inside a command: report it, and take it as the start of the next one.
            let r = self.fail(byte, offset, M);
            self.buf[0] = byte;
            self.len = 1;
            return r;
        }
        self.buf[offset] = byte;
        self.len += 1;
        if self.len < 3 {
            return None;
        }
        self.len = 0;
        Some(MiniSscCommand::new(self.buf[1], self.buf[2]).map(Command::MiniSsc))
    }

    fn push_pololu(&mut self, byte: u8) -> Option<Result<Command, PololuError>> {
        const M: &str = "pololu";
        let offset = self.len;
        if byte == pololu_mode::START {
            let r = if offset > 0 {
                self.fail(byte, offset, M)
            } else {
                None
            };
            self.buf[0] = byte;
            self.len = 1;
            return r;
        }
        if offset == 0 || byte & 0x80 != 0 {
            return self.fail(byte, offset, M);
        }
        self.buf[offset] = byte;
        self.len += 1;
        let b = self.buf;
        match (b[1], self.len) {
            (pololu_mode::DEVICE_BANK, 3) => {
                self.len = 0;
                match b[2] {
                    0..=15 => Some(Ok(Command::Pololu(PololuCommand::SetBank { bank: b[2] }))),
                    pololu_mode::BANK_QUERY => Some(Ok(Command::Pololu(PololuCommand::QueryBank))),
                    other => self.fail(other, 2, M),
                }
            }
            (pololu_mode::DEVICE_BANK | pololu_mode::DEVICE_SERVO, _) if self.len < 3 => None,
            (pololu_mode::DEVICE_SERVO, _) => {
                let cmd = b[2];
                let needed = match cmd {
                    0..=2 => 5,
                    3..=5 => 6,
                    _ => return self.fail(cmd, 2, M),
                };
                if self.len < needed {
                    return None;
                }
                self.len = 0;
                let servo = b[3];
                let wide = (u16::from(b[4]) << 7) | u16::from(b[5]);
                let c = match cmd {
                    0 => PololuCommand::SetParameters {
                        servo,
                        on: b[4] & 0x40 != 0,
                        reversed: b[4] & 0x20 != 0,
                        range: b[4] & 0x1F,
                    },
                    1 => PololuCommand::SetSpeed { servo, speed: b[4] },
                    2 => PololuCommand::SetPosition7 {
                        servo,
                        position: b[4],
                    },
                    3 => {
                        if b[4] > 1 {
                            return self.fail(b[4], 4, M);
                        }
                        PololuCommand::SetPosition8 {
                            servo,
                            position: (b[4] << 7) | b[5],
                        }
                    }
                    4 => PololuCommand::SetPositionAbsolute {
                        servo,
                        position: wide,
                    },
                    _ => PololuCommand::SetNeutral {
                        servo,
                        position: wide,
                    },
                };
                Some(c.validate().map(|()| Command::Pololu(c)))
            }
            (other, _) => self.fail(other, 1, M),
        }
    }
}
