//! A write-only transport (`std`): the board never replies, so the link only writes.
//!
//! Every command is validated and encoded before any byte is written, so nothing invalid
//! reaches the wire. The link holds a list of **safe positions** (validated at construction):
//!
//! - when a write fails, it tries once to write the safe positions (best effort: the failure
//!   may have been a timeout on a port that is still there), marks the port lost and returns
//!   [`PololuError::PortLost`], whose `safe_sent` says whether they reached the wire;
//!   further commands are refused without touching the port;
//! - a write cut short inside a command leaves the board's decoder waiting for the rest of
//!   it, and a start byte there (`0xFF` in Mini SSC II mode, `0x80` in Pololu mode) is a
//!   malformed stream: the board goes to its fatal state and ignores the safe positions. So
//!   the link first writes the rest of the cut command (the bytes the caller asked for; the
//!   safe positions then override it), and only then the safe positions;
//! - [`ServoLink::reattach`] takes a new port and writes the safe positions *first* (after
//!   the rest of a command still cut short on the wire, if the recovery write failed too: the
//!   board keeps its decoder state while the host reopens the port);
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

/// How many `Interrupted` errors in a row a write retries before it counts as failed.
const MAX_INTERRUPTED: u32 = 64;

/// A servo board on a byte sink.
#[derive(Debug)]
pub struct ServoLink<W> {
    port: Option<W>,
    safe: Vec<u8>,
    lost: Option<(ErrorKind, &'static str)>,
    bytes_written: u64,
    /// The rest of a command that a failed recovery left cut short on the wire (the board's
    /// decoder waits for it); written before anything else on the next write.
    owed: ([u8; 6], usize),
}

/// Length of the encoded command starting at `bytes[0]` (our own encodings only: Mini SSC
/// `FF s p`; Pololu `80 02 n`, `80 01 cmd ...` of 5 bytes for commands 0–2, 6 for 3–5).
fn packet_len(bytes: &[u8]) -> usize {
    let len = match (bytes.first(), bytes.get(1), bytes.get(2)) {
        (
            Some(&crate::pololu_mode::START),
            Some(&crate::pololu_mode::DEVICE_SERVO),
            Some(0..=2),
        ) => 5,
        (Some(&crate::pololu_mode::START), Some(&crate::pololu_mode::DEVICE_SERVO), _) => 6,
        _ => 3, // Mini SSC II, and the Pololu bank command
    };
    len.min(bytes.len()).max(1)
}

/// The first command boundary at or after `at` in `bytes`, whose first `start` bytes are the
/// tail of a command and the rest whole encoded commands.
fn next_boundary(bytes: &[u8], start: usize, at: usize) -> usize {
    if at <= start {
        return start.min(bytes.len());
    }
    let mut pos = start;
    while pos < at && pos < bytes.len() {
        pos += packet_len(&bytes[pos..]);
    }
    pos.min(bytes.len())
}

/// Writes `bytes` and flushes; returns how many bytes the port accepted, and the error that
/// stopped it (`Interrupted` is retried, at most [`MAX_INTERRUPTED`] times in a row; a
/// zero-length write is `WriteZero`).
fn write_counted<W: Write>(port: &mut W, bytes: &[u8]) -> (usize, std::io::Result<()>) {
    let mut done = 0;
    let mut interrupted = 0;
    while done < bytes.len() {
        match port.write(&bytes[done..]) {
            Ok(0) => return (done, Err(ErrorKind::WriteZero.into())),
            Ok(n) => {
                done += n.min(bytes.len() - done);
                interrupted = 0;
            }
            Err(e) if e.kind() == ErrorKind::Interrupted && interrupted < MAX_INTERRUPTED => {
                interrupted += 1;
            }
            Err(e) => return (done, Err(e)),
        }
    }
    (done, port.flush())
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
            owed: ([0; 6], 0),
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

    /// Bytes the port accepted so far (those of a failed write included).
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
    /// on it before anything else: after the rest of a command that the loss left cut short
    /// on the wire, if any (the same board, whose decoder still waits for it).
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
        // The rest of a command still cut short on the wire goes first.
        let (owed, owed_len) = std::mem::take(&mut self.owed);
        let joined;
        let (buf, start) = if owed_len == 0 {
            (bytes, 0)
        } else {
            joined = [&owed[..owed_len], bytes].concat();
            (&joined[..], owed_len)
        };
        let (done, result) = write_counted(port, buf);
        self.bytes_written += done as u64;
        let Err(e) = result else {
            return Ok(());
        };
        // Finish the command the failure cut (if any), so that the board's decoder is at a
        // command boundary, then the safe positions; once.
        let end = next_boundary(buf, start, done);
        let cut = end - done;
        let recovery = [&buf[done..end], &self.safe[..]].concat();
        let (sent, result) = write_counted(port, &recovery);
        self.bytes_written += sent as u64;
        let safe_sent = match result {
            Ok(()) => "sent",
            Err(_) => {
                let end = next_boundary(&recovery, cut, sent);
                let rest = &recovery[sent..end];
                let mut owed = [0; 6];
                let n = rest.len().min(owed.len());
                owed[..n].copy_from_slice(&rest[..n]);
                self.owed = (owed, n);
                "not sent"
            }
        };
        self.lost = Some((e.kind(), safe_sent));
        Err(PololuError::PortLost {
            kind: e.kind(),
            safe_sent,
        })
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
