//! A write-only transport (`std`): the board never replies, so the link only writes.
//!
//! Every command is validated and encoded before any byte is written, so nothing invalid
//! reaches the wire. The link holds a list of **safe positions** (validated at construction):
//!
//! - when a write fails, it tries once to write the safe positions (best effort: the failure
//!   may have been a timeout on a port that is still there), marks the port lost and returns
//!   [`PololuError::PortLost`]; further commands are refused without touching the port;
//! - [`ServoLink::reattach`] takes a new port and writes the safe positions *first*;
//! - [`ServoLink::go_safe`] writes them on demand (e.g. when the upstream IMU link is lost),
//!   and [`ServoLink::shutdown`] before giving the port back.

use crate::command::{Command, Protocol};
use crate::error::PololuError;
use std::io::{ErrorKind, Write};
use std::time::Duration;

/// Mini SSC II baud rate used by the thesis (ch. 5 sec. 2).
pub const MINI_SSC_BAUD: u32 = 9600;
/// Pololu-mode baud range (the board auto-detects within it; README, "Protocol facts").
pub const POLOLU_BAUD_RANGE: (u32, u32) = (2000, 40_000);

/// A servo board on a byte sink.
#[derive(Debug)]
pub struct ServoLink<W> {
    port: Option<W>,
    safe: Vec<u8>,
    lost: Option<(ErrorKind, &'static str)>,
    bytes_written: u64,
}

fn encode_all(cmds: &[Command]) -> Result<Vec<u8>, PololuError> {
    let mut out = Vec::with_capacity(6 * cmds.len());
    for c in cmds {
        out.extend_from_slice(c.encode()?.as_bytes());
    }
    Ok(out)
}

impl<W: Write> ServoLink<W> {
    /// Wraps a byte sink with the given safe positions (nothing is written yet).
    ///
    /// # Errors
    /// Whatever [`Command::encode`] rejects in `safe_positions`.
    pub fn new(port: W, safe_positions: &[Command]) -> Result<Self, PololuError> {
        Ok(Self {
            port: Some(port),
            safe: encode_all(safe_positions)?,
            lost: None,
            bytes_written: 0,
        })
    }

    /// Whether the port has been lost.
    #[must_use]
    pub fn is_lost(&self) -> bool {
        self.lost.is_some()
    }

    /// The port, unless it was lost.
    #[must_use]
    pub fn get_ref(&self) -> Option<&W> {
        if self.lost.is_some() {
            return None;
        }
        self.port.as_ref()
    }

    /// Bytes successfully written so far.
    #[must_use]
    pub fn bytes_written(&self) -> u64 {
        self.bytes_written
    }

    /// Sends one command.
    ///
    /// # Errors
    /// Validation errors (nothing is written), or [`PololuError::PortLost`].
    pub fn send(&mut self, cmd: &Command) -> Result<(), PololuError> {
        let p = cmd.encode()?;
        self.write(p.as_bytes())
    }

    /// Sends several commands in one write, after validating all of them.
    ///
    /// # Errors
    /// Validation errors (nothing is written), or [`PololuError::PortLost`].
    pub fn send_all(&mut self, cmds: &[Command]) -> Result<(), PololuError> {
        let bytes = encode_all(cmds)?;
        self.write(&bytes)
    }

    /// Writes the safe positions.
    ///
    /// # Errors
    /// [`PololuError::PortLost`].
    pub fn go_safe(&mut self) -> Result<(), PololuError> {
        let safe = std::mem::take(&mut self.safe);
        let r = self.write(&safe);
        self.safe = safe;
        r
    }

    /// Replaces the port (after a loss, or to switch ports) and writes the safe positions
    /// on it before anything else.
    ///
    /// # Errors
    /// [`PololuError::PortLost`] if the new port fails too.
    pub fn reattach(&mut self, port: W) -> Result<(), PololuError> {
        self.port = Some(port);
        self.lost = None;
        self.go_safe()
    }

    /// Writes the safe positions and gives the port back.
    ///
    /// # Errors
    /// [`PololuError::PortLost`] if the write fails (the port is then dropped).
    pub fn shutdown(mut self) -> Result<W, PololuError> {
        self.go_safe()?;
        self.port.take().ok_or(PololuError::PortLost {
            kind: ErrorKind::NotConnected,
            safe_sent: "not sent",
        })
    }

    /// Gives the port back without writing anything (`None` if it was lost).
    #[must_use]
    pub fn release(mut self) -> Option<W> {
        if self.lost.is_some() {
            return None;
        }
        self.port.take()
    }

    fn write(&mut self, bytes: &[u8]) -> Result<(), PololuError> {
        if let Some((kind, safe_sent)) = self.lost {
            return Err(PololuError::PortLost { kind, safe_sent });
        }
        let Some(port) = self.port.as_mut() else {
            return Err(PololuError::PortLost {
                kind: ErrorKind::NotConnected,
                safe_sent: "not sent",
            });
        };
        match port.write_all(bytes).and_then(|()| port.flush()) {
            Ok(()) => {
                self.bytes_written += bytes.len() as u64;
                Ok(())
            }
            Err(e) => {
                let safe_sent = match port.write_all(&self.safe).and_then(|()| port.flush()) {
                    Ok(()) => "sent",
                    Err(_) => "not sent",
                };
                self.lost = Some((e.kind(), safe_sent));
                Err(PololuError::PortLost {
                    kind: e.kind(),
                    safe_sent,
                })
            }
        }
    }
}

impl ServoLink<Box<dyn serialport::SerialPort>> {
    /// Opens a real serial port for the board: 8N1, 9600 baud in Mini SSC II mode, `baud` in
    /// Pololu mode (2000–40000), with a write timeout.
    ///
    /// # Errors
    /// [`PololuError::BaudOutOfRange`] for a Pololu-mode baud outside 2000–40000 (or anything
    /// but 9600 in Mini SSC mode), [`PololuError::Open`] if the port cannot be opened, and
    /// whatever [`ServoLink::new`] rejects.
    pub fn open(
        path: &str,
        protocol: Protocol,
        baud: u32,
        write_timeout: Duration,
        safe_positions: &[Command],
    ) -> Result<Self, PololuError> {
        let (min, max) = match protocol {
            Protocol::MiniSsc => (MINI_SSC_BAUD, MINI_SSC_BAUD),
            Protocol::Pololu => POLOLU_BAUD_RANGE,
        };
        if !(min..=max).contains(&baud) {
            return Err(PololuError::BaudOutOfRange { baud, min, max });
        }
        let port = serialport::new(path, baud)
            .data_bits(serialport::DataBits::Eight)
            .parity(serialport::Parity::None)
            .stop_bits(serialport::StopBits::One)
            .flow_control(serialport::FlowControl::None)
            .timeout(write_timeout)
            .open()
            .map_err(|e| PololuError::Open {
                path: path.to_owned(),
                message: e.to_string(),
            })?;
        ServoLink::new(port, safe_positions)
    }
}
