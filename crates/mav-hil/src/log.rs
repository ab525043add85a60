//! Flight logs: every byte the flight computer received and sent, with its time, in a
//! versioned binary format.
//!
//! ```text
//! header   b"MAVLOG" | version u16 LE (= 1) | flags u16 LE (= 0)
//! record   kind u8 | payload length u32 LE (<= MAX_PAYLOAD) | payload
//!   0 config   UTF-8 text (the flight computer's configuration, TOML)
//!   1 step     t f64 | mask u8 (1 baro, 2 airspeed, 4 GNSS, 8 re-arm request)
//!              | [baro f64] | [airspeed f64] | [GNSS t f64, position 3 f64, velocity 3 f64]
//!              | IMU byte count u16 | IMU bytes                (what arrived this step)
//!   2 sent     t f64 | byte count u16 | servo bytes             (what was written)
//!   3 event    t f64 | UTF-8 text                               (a status change)
//!   4 summary  UTF-8 text                                       (the end of a flight)
//!   5 align    t f64 | roll, pitch, heading 3 f64 | gyro bias 3 f64
//!                                              (an alignment to a known attitude)
//! every number little-endian; t in seconds since the start of the flight
//! ```
//!
//! The reader checks every length against the payload and [`MAX_PAYLOAD`], so a corrupt or
//! hostile file gives an error naming the record and the byte offset, never a panic or an
//! unbounded allocation.

use std::io::{self, Read, Write};

use mav_fcs::GnssFix;

/// The format's magic bytes.
pub const MAGIC: &[u8; 6] = b"MAVLOG";
/// The format version this crate writes and reads.
pub const VERSION: u16 = 1;
/// The largest payload a record may carry, bytes.
pub const MAX_PAYLOAD: u32 = 1 << 16;

/// What can go wrong reading a log.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LogError {
    /// The reader or writer failed.
    #[error("flight log I/O: {0}")]
    Io(#[from] io::Error),
    /// Not a flight log.
    #[error("not a flight log: the file starts with {found:?}, not \"MAVLOG\"")]
    NotALog {
        /// The first bytes found.
        found: [u8; 6],
    },
    /// A version this crate does not read.
    #[error("flight log version {found}, this reader reads version {VERSION}")]
    Version {
        /// The version found.
        found: u16,
    },
    /// A record that does not parse.
    #[error("flight log record at byte {offset} (kind {kind}): {reason}")]
    BadRecord {
        /// Offset of the record's first byte.
        offset: u64,
        /// Its kind byte.
        kind: u8,
        /// What is wrong.
        reason: &'static str,
    },
    /// A step or a text longer than the format allows.
    #[error("{what} of {len} bytes is longer than a flight log record allows ({max})")]
    TooLong {
        /// What was too long.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The limit.
        max: usize,
    },
}

/// One step's inputs as logged.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepRecord {
    /// Time, s.
    pub t_s: f64,
    /// The IMU bytes that arrived this step.
    pub imu_bytes: Vec<u8>,
    /// Barometric altitude, m.
    pub baro_altitude_m: Option<f64>,
    /// Airspeed, m/s.
    pub airspeed_mps: Option<f64>,
    /// A GNSS fix.
    pub gnss: Option<GnssFix>,
    /// A re-arm was requested before this step.
    pub rearm: bool,
}

/// A log record.
#[derive(Debug, Clone, PartialEq)]
pub enum Record {
    /// The flight computer's configuration (TOML).
    Config(String),
    /// One step's inputs.
    Step(StepRecord),
    /// Servo bytes written.
    Sent {
        /// Time, s.
        t_s: f64,
        /// The bytes.
        bytes: Vec<u8>,
    },
    /// A status change.
    Event {
        /// Time, s.
        t_s: f64,
        /// What happened.
        text: String,
    },
    /// The flight's summary.
    Summary(String),
    /// The computer was aligned to a known attitude ([`mav_fcs::FlightComputer::align`]).
    Align {
        /// Time, s.
        t_s: f64,
        /// Roll, pitch, heading, rad.
        attitude_rad: [f64; 3],
        /// Gyro biases, rad/s.
        gyro_bias_rps: [f64; 3],
    },
}

/// Writes a flight log.
#[derive(Debug)]
pub struct LogWriter<W: Write> {
    out: io::BufWriter<W>,
    buf: Vec<u8>,
}

/// A text of a record whose payload holds `header` bytes before it must fit in the rest.
fn text_len(what: &'static str, s: &str, header: usize) -> Result<(), LogError> {
    let max = MAX_PAYLOAD as usize - header;
    if s.len() > max {
        return Err(LogError::TooLong {
            what,
            len: s.len(),
            max,
        });
    }
    Ok(())
}

fn byte_len(what: &'static str, b: &[u8]) -> Result<u16, LogError> {
    u16::try_from(b.len()).map_err(|_| LogError::TooLong {
        what,
        len: b.len(),
        max: u16::MAX as usize,
    })
}

impl<W: Write> LogWriter<W> {
    /// A writer; writes the header.
    ///
    /// # Errors
    /// The writer's.
    pub fn new(w: W) -> Result<Self, LogError> {
        let mut out = io::BufWriter::with_capacity(1 << 14, w);
        out.write_all(MAGIC)?;
        out.write_all(&VERSION.to_le_bytes())?;
        out.write_all(&0u16.to_le_bytes())?;
        Ok(Self {
            out,
            buf: Vec::with_capacity(256),
        })
    }

    /// Writes the record in `buf`, or nothing if its payload is longer than the reader
    /// accepts ([`MAX_PAYLOAD`]): a step of 65 535 IMU bytes, or servo bytes, can be.
    fn emit(&mut self, kind: u8, what: &'static str) -> Result<(), LogError> {
        if self.buf.len() > MAX_PAYLOAD as usize {
            let len = self.buf.len();
            self.buf.clear();
            return Err(LogError::TooLong {
                what,
                len,
                max: MAX_PAYLOAD as usize,
            });
        }
        self.out.write_all(&[kind])?;
        let len = u32::try_from(self.buf.len()).unwrap_or(u32::MAX);
        self.out.write_all(&len.to_le_bytes())?;
        self.out.write_all(&self.buf)?;
        self.buf.clear();
        Ok(())
    }

    /// Writes any record.
    ///
    /// # Errors
    /// The writer's; [`LogError::TooLong`] for more than 65 535 IMU or servo bytes, or a
    /// record whose payload would be longer than [`MAX_PAYLOAD`] (what the reader accepts):
    /// a text beyond it (less the 8 bytes of an event's time), a step or servo bytes near
    /// 65 535 bytes with their other fields. A refused record writes nothing.
    pub fn write(&mut self, r: &Record) -> Result<(), LogError> {
        match r {
            Record::Config(text) => self.write_text(0, "configuration", None, text),
            Record::Step(s) => self.write_step(s),
            Record::Sent { t_s, bytes } => self.write_sent(*t_s, bytes),
            Record::Event { t_s, text } => self.write_text(3, "event text", Some(*t_s), text),
            Record::Summary(text) => self.write_text(4, "summary", None, text),
            Record::Align {
                t_s,
                attitude_rad,
                gyro_bias_rps,
            } => {
                self.buf.clear();
                for v in core::iter::once(t_s)
                    .chain(attitude_rad)
                    .chain(gyro_bias_rps)
                {
                    self.buf.extend_from_slice(&v.to_le_bytes());
                }
                self.emit(5, "alignment record payload")
            }
        }
    }

    fn write_text(
        &mut self,
        kind: u8,
        what: &'static str,
        t_s: Option<f64>,
        text: &str,
    ) -> Result<(), LogError> {
        text_len(what, text, if t_s.is_some() { 8 } else { 0 })?;
        self.buf.clear();
        if let Some(t) = t_s {
            self.buf.extend_from_slice(&t.to_le_bytes());
        }
        self.buf.extend_from_slice(text.as_bytes());
        self.emit(kind, what)
    }

    /// Writes a status change (an event record).
    ///
    /// # Errors
    /// As [`write`](Self::write).
    pub fn write_event(&mut self, t_s: f64, text: &str) -> Result<(), LogError> {
        self.write_text(3, "event text", Some(t_s), text)
    }

    /// Writes one step's inputs; allocates nothing once the writer's buffer has grown.
    ///
    /// # Errors
    /// As [`write`](Self::write).
    pub fn write_step(&mut self, s: &StepRecord) -> Result<(), LogError> {
        let n = byte_len("IMU bytes of a step", &s.imu_bytes)?;
        self.buf.clear();
        self.buf.extend_from_slice(&s.t_s.to_le_bytes());
        let mask = u8::from(s.baro_altitude_m.is_some())
            | u8::from(s.airspeed_mps.is_some()) << 1
            | u8::from(s.gnss.is_some()) << 2
            | u8::from(s.rearm) << 3;
        self.buf.push(mask);
        for v in s.baro_altitude_m.iter().chain(&s.airspeed_mps) {
            self.buf.extend_from_slice(&v.to_le_bytes());
        }
        if let Some(g) = &s.gnss {
            for v in core::iter::once(&g.t_s)
                .chain(&g.position_ned_m)
                .chain(&g.velocity_ned_mps)
            {
                self.buf.extend_from_slice(&v.to_le_bytes());
            }
        }
        self.buf.extend_from_slice(&n.to_le_bytes());
        self.buf.extend_from_slice(&s.imu_bytes);
        self.emit(1, "step record payload")
    }

    /// Writes the servo bytes sent at `t_s`.
    ///
    /// # Errors
    /// As [`write`](Self::write).
    pub fn write_sent(&mut self, t_s: f64, bytes: &[u8]) -> Result<(), LogError> {
        let n = byte_len("servo bytes", bytes)?;
        self.buf.clear();
        self.buf.extend_from_slice(&t_s.to_le_bytes());
        self.buf.extend_from_slice(&n.to_le_bytes());
        self.buf.extend_from_slice(bytes);
        self.emit(2, "servo-bytes record payload")
    }

    /// Flushes and gives the writer back.
    ///
    /// # Errors
    /// The writer's.
    pub fn finish(self) -> Result<W, LogError> {
        self.out
            .into_inner()
            .map_err(|e| LogError::Io(e.into_error()))
    }
}

/// Reads a flight log record by record (an iterator of `Result<Record, LogError>`; it ends
/// after the first error).
#[derive(Debug)]
pub struct LogReader<R: Read> {
    input: R,
    offset: u64,
    done: bool,
    payload: Vec<u8>,
}

/// A cursor over one payload that fails instead of reading past its end.
struct Cursor<'a> {
    bytes: &'a [u8],
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        if self.bytes.len() < n {
            return None;
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Some(head)
    }

    fn f64(&mut self) -> Option<f64> {
        let b = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Some(f64::from_le_bytes(a))
    }

    fn u16(&mut self) -> Option<u16> {
        let b = self.take(2)?;
        Some(u16::from_le_bytes([b[0], b[1]]))
    }

    fn u8(&mut self) -> Option<u8> {
        Some(self.take(1)?[0])
    }
}

impl<R: Read> LogReader<R> {
    /// A reader; checks the header.
    ///
    /// # Errors
    /// [`LogError::NotALog`], [`LogError::Version`], or the reader's error.
    pub fn new(mut input: R) -> Result<Self, LogError> {
        let mut head = [0u8; 10];
        input.read_exact(&mut head)?;
        let mut magic = [0u8; 6];
        magic.copy_from_slice(&head[..6]);
        if &magic != MAGIC {
            return Err(LogError::NotALog { found: magic });
        }
        let version = u16::from_le_bytes([head[6], head[7]]);
        if version != VERSION {
            return Err(LogError::Version { found: version });
        }
        Ok(Self {
            input,
            offset: 10,
            done: false,
            payload: Vec::new(),
        })
    }

    fn record(&mut self) -> Result<Option<Record>, LogError> {
        let mut head = [0u8; 5];
        let start = self.offset;
        // a clean end of file between records ends the log
        match self.input.read(&mut head[..1])? {
            0 => return Ok(None),
            _ => self.input.read_exact(&mut head[1..])?,
        }
        let kind = head[0];
        let len = u32::from_le_bytes([head[1], head[2], head[3], head[4]]);
        let bad = |reason| LogError::BadRecord {
            offset: start,
            kind,
            reason,
        };
        if len > MAX_PAYLOAD {
            return Err(bad("payload longer than the format allows"));
        }
        self.payload.resize(len as usize, 0);
        self.input.read_exact(&mut self.payload)?;
        self.offset += 5 + u64::from(len);
        let mut c = Cursor {
            bytes: &self.payload,
        };
        let text = |b: &[u8]| {
            core::str::from_utf8(b)
                .map(str::to_owned)
                .map_err(|_| bad("text is not UTF-8"))
        };
        let short = || bad("payload shorter than its fields");
        let r = match kind {
            0 => Record::Config(text(&self.payload)?),
            1 => {
                let t_s = c.f64().ok_or_else(short)?;
                let mask = c.u8().ok_or_else(short)?;
                if mask & !0x0F != 0 {
                    return Err(bad("unknown flags in the step mask"));
                }
                let baro = if mask & 1 != 0 {
                    Some(c.f64().ok_or_else(short)?)
                } else {
                    None
                };
                let airspeed = if mask & 2 != 0 {
                    Some(c.f64().ok_or_else(short)?)
                } else {
                    None
                };
                let gnss = if mask & 4 != 0 {
                    let mut v = [0.0; 7];
                    for x in &mut v {
                        *x = c.f64().ok_or_else(short)?;
                    }
                    Some(GnssFix {
                        t_s: v[0],
                        position_ned_m: [v[1], v[2], v[3]],
                        velocity_ned_mps: [v[4], v[5], v[6]],
                    })
                } else {
                    None
                };
                let n = c.u16().ok_or_else(short)?;
                let imu = c.take(n.into()).ok_or_else(short)?.to_vec();
                if !c.bytes.is_empty() {
                    return Err(bad("payload longer than its fields"));
                }
                Record::Step(StepRecord {
                    t_s,
                    imu_bytes: imu,
                    baro_altitude_m: baro,
                    airspeed_mps: airspeed,
                    gnss,
                    rearm: mask & 8 != 0,
                })
            }
            2 => {
                let t_s = c.f64().ok_or_else(short)?;
                let n = c.u16().ok_or_else(short)?;
                let bytes = c.take(n.into()).ok_or_else(short)?.to_vec();
                if !c.bytes.is_empty() {
                    return Err(bad("payload longer than its fields"));
                }
                Record::Sent { t_s, bytes }
            }
            3 => {
                let t_s = c.f64().ok_or_else(short)?;
                Record::Event {
                    t_s,
                    text: text(c.bytes)?,
                }
            }
            4 => Record::Summary(text(&self.payload)?),
            5 => {
                let mut v = [0.0; 7];
                for x in &mut v {
                    *x = c.f64().ok_or_else(short)?;
                }
                if !c.bytes.is_empty() {
                    return Err(bad("payload longer than its fields"));
                }
                Record::Align {
                    t_s: v[0],
                    attitude_rad: [v[1], v[2], v[3]],
                    gyro_bias_rps: [v[4], v[5], v[6]],
                }
            }
            _ => return Err(bad("unknown record kind")),
        };
        Ok(Some(r))
    }
}

impl<R: Read> Iterator for LogReader<R> {
    type Item = Result<Record, LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.record() {
            Ok(Some(r)) => Some(Ok(r)),
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}
