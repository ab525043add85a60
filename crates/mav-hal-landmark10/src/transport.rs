//! A transport that owns a byte stream and turns it into samples (`std` only).
//!
//! Any `std::io::Read` works (a file, a pty, the simulator's [`crate::simulator::Lm10Stream`]);
//! [`Lm10Port::open`] opens a real port with `serialport`. Timeouts and a lost port are errors:
//!
//! - the port's own read timeout (`TimedOut`/`WouldBlock`) is retried until
//!   [`PortOptions::sample_timeout`] has passed without a valid sample → [`Lm10Error::Timeout`];
//! - end of file, `BrokenPipe` (a hang-up), `UnexpectedEof`, `NotConnected` and `EIO`
//!   → [`Lm10Error::Disconnected`]; other I/O errors → [`Lm10Error::Io`].

use crate::config::{Config, Parity, SerialSettings, StopBits};
use crate::decoder::{Decoder, Lm10Sample, Stats};
use crate::error::Lm10Error;
use std::io::{ErrorKind, Read};
use std::time::{Duration, Instant};

/// Transport options.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PortOptions {
    /// Longest wait for a valid sample before [`Lm10Error::Timeout`] (default 500 ms = 50 frames
    /// at 100 Hz).
    pub sample_timeout: Duration,
}

impl Default for PortOptions {
    fn default() -> Self {
        Self {
            sample_timeout: Duration::from_millis(500),
        }
    }
}

/// A sample and the host time of the read that completed it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Received {
    /// The decoded sample.
    pub sample: Lm10Sample,
    /// When the `read` that delivered the sample's last byte returned.
    pub read_at: Instant,
}

const READ_BUF: usize = 512;

/// A LandMark 10 on a byte stream.
#[derive(Debug)]
pub struct Lm10Port<P> {
    port: P,
    decoder: Decoder,
    options: PortOptions,
    buf: [u8; READ_BUF],
    start: usize,
    end: usize,
    read_at: Instant,
}

/// Whether an I/O error kind means the device is gone.
fn is_disconnect(e: &std::io::Error) -> bool {
    matches!(
        e.kind(),
        ErrorKind::BrokenPipe
            | ErrorKind::UnexpectedEof
            | ErrorKind::NotConnected
            | ErrorKind::ConnectionAborted
            | ErrorKind::ConnectionReset
    ) || e.raw_os_error() == Some(5) // EIO: what a closed pty or unplugged USB adapter returns
}

impl<P: Read> Lm10Port<P> {
    /// Wraps a byte stream.
    ///
    /// # Errors
    /// Whatever [`Config::validate`] rejects.
    pub fn new(port: P, config: &Config, options: PortOptions) -> Result<Self, Lm10Error> {
        Ok(Self {
            port,
            decoder: Decoder::new(config)?,
            options,
            buf: [0; READ_BUF],
            start: 0,
            end: 0,
            read_at: Instant::now(),
        })
    }

    /// Link statistics of the decoder.
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.decoder.stats()
    }

    /// Reads until the next valid sample. Frames that fail while locked are counted in
    /// [`Lm10Port::stats`] and skipped.
    ///
    /// # Errors
    /// [`Lm10Error::Timeout`] if no valid sample arrives within the sample timeout,
    /// [`Lm10Error::Disconnected`] if the port is gone, [`Lm10Error::Io`] for other read errors.
    pub fn read_sample(&mut self) -> Result<Received, Lm10Error> {
        let began = Instant::now();
        loop {
            let mut input = &self.buf[self.start..self.end];
            let before = input.len();
            let mut found = None;
            while let Some(item) = self.decoder.decode(&mut input) {
                if let Ok(sample) = item {
                    found = Some(sample);
                    break;
                }
            }
            self.start += before - input.len();
            if let Some(sample) = found {
                return Ok(Received {
                    sample,
                    read_at: self.read_at,
                });
            }
            let waited = began.elapsed();
            if waited > self.options.sample_timeout {
                return Err(Lm10Error::Timeout {
                    waited_ms: u64::try_from(waited.as_millis()).unwrap_or(u64::MAX),
                });
            }
            match self.port.read(&mut self.buf) {
                Ok(0) => {
                    return Err(Lm10Error::Disconnected {
                        kind: ErrorKind::UnexpectedEof,
                    });
                }
                Ok(n) => {
                    self.start = 0;
                    // a reader that claims more than the buffer holds gets the buffer
                    self.end = n.min(READ_BUF);
                    self.read_at = Instant::now();
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted
                    ) => {}
                Err(e) if is_disconnect(&e) => {
                    return Err(Lm10Error::Disconnected { kind: e.kind() });
                }
                Err(e) => return Err(Lm10Error::Io(e)),
            }
        }
    }

    /// Gives the port back.
    #[must_use]
    pub fn release(self) -> P {
        self.port
    }
}

impl Lm10Port<Box<dyn serialport::SerialPort>> {
    /// Opens a real serial port with the configuration's line settings (8 data bits) and the
    /// given per-read timeout.
    ///
    /// # Errors
    /// [`Lm10Error::InvalidBaud`] for a zero baud rate, [`Lm10Error::Open`] if `serialport`
    /// cannot open or configure the port.
    pub fn open(
        path: &str,
        config: &Config,
        read_timeout: Duration,
        options: PortOptions,
    ) -> Result<Self, Lm10Error> {
        config.validate()?;
        let port = serial_builder(path, &config.serial)
            .timeout(read_timeout)
            .open()
            .map_err(|e| Lm10Error::Open {
                path: path.to_owned(),
                message: e.to_string(),
            })?;
        Lm10Port::new(port, config, options)
    }
}

/// A `serialport` builder with these line settings.
#[must_use]
pub fn serial_builder(path: &str, s: &SerialSettings) -> serialport::SerialPortBuilder {
    serialport::new(path, s.baud)
        .data_bits(serialport::DataBits::Eight)
        .parity(match s.parity {
            Parity::None => serialport::Parity::None,
            Parity::Even => serialport::Parity::Even,
            Parity::Odd => serialport::Parity::Odd,
        })
        .stop_bits(match s.stop_bits {
            StopBits::One => serialport::StopBits::One,
            StopBits::Two => serialport::StopBits::Two,
        })
        .flow_control(serialport::FlowControl::None)
}
