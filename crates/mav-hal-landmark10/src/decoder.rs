//! The streaming decoder: push bytes in any chunking, get samples out.
//!
//! ```text
//! hunting:  find i with buf[i] = S and sum(buf[i..i+18]) ≡ 0 (mod 256), then CONFIRM:
//!           buf[i+18] = S and sum(buf[i+18..i+36]) ≡ 0. Only then emit frame i and lock.
//!           A failed candidate advances one byte.
//! locked:   the next frame must sit exactly 18 bytes later with start byte S and sum ≡ 0.
//!           A failure is reported once, lock is dropped and hunting restarts one byte after
//!           the start of the previous (accepted) frame.
//! ```
//!
//! Why the previous frame: while locked, garbage in the 18 bytes after a good frame passes
//! as a frame when it starts with S and sums to 0 (about 1 in 256 such windows). The true
//! frame then starts inside that window, and hunting from the failure after it would lose
//! it; hunting again over the window's bytes recovers it. Those bytes are re-examined, not
//! counted twice in [`Stats::bytes_skipped`].
//!
//! The confirmation is what rejects the +1 alias (docs/model.md#i20): the window starting
//! at the counter byte of frame k always sums to 0 (`(0 − S) + S`), and starts with S when
//! the counter equals S, but the window 18 bytes after it starts at the next counter
//! `C + 1 ≠ S`.
//!
//! Memory is a fixed 36-byte buffer; nothing allocates. Whole frames are decoded straight
//! from the input slice while locked.
//!
//! Units and sign: gyro in rad/s, accelerometer as **specific force, body axes, −g on z at
//! rest** (see [`Lm10Sample`]); the raw counts are kept as the wire carries them.

use crate::config::{ByteOrder, Config, Mounting};
use crate::error::Lm10Error;
use crate::frame::{FRAME_LEN, RawFrame, byte_sum};

const BUF_LEN: usize = 2 * FRAME_LEN;

/// Link statistics kept by the [`Decoder`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Frames decoded and emitted.
    pub frames: u64,
    /// Locked frames with the right start byte but a bad sum.
    pub checksum_failures: u64,
    /// Locked frames whose start byte was wrong (bytes dropped or inserted).
    pub sync_losses: u64,
    /// Bytes discarded while hunting for a frame (or dropped by [`Decoder::reset`]).
    pub bytes_skipped: u64,
    /// Bytes that ended in emitted frames, each counted once: `18 x frames`, less the bytes a
    /// frame shares with the frame emitted before it (a garbage window accepted while locked,
    /// with the true frame starting inside it; see the module docs). Every byte pushed in is
    /// in exactly one of `frame_bytes`, `bytes_skipped` and [`Decoder::buffered`].
    pub frame_bytes: u64,
    /// Checksum-valid candidates rejected because the following frame did not confirm them
    /// (this is where the +1 alias ends up).
    pub candidates_rejected: u64,
    /// Counter discontinuities other than a reset to 0.
    pub counter_gaps: u64,
    /// Frames missing according to the counter (sum of the gap sizes).
    pub frames_missed: u64,
    /// Counter jumps to 0 not explained by wrap-around (the 1 pps reset).
    pub counter_resets: u64,
}

impl core::fmt::Display for Stats {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} frames, {} checksum failures, {} sync losses, {} bytes skipped, {} candidates \
             rejected, {} counter gaps ({} frames missed), {} counter resets",
            self.frames,
            self.checksum_failures,
            self.sync_losses,
            self.bytes_skipped,
            self.candidates_rejected,
            self.counter_gaps,
            self.frames_missed,
            self.counter_resets
        )
    }
}

/// One decoded sample, in SI units and the body frame, with the raw frame kept.
///
/// `accel_body_mps2` is the **specific force, body axes (x forward, y right, z down), −g on z
/// at rest**: `f = C_bn (a − g_ned)` with `g_ned = [0, 0, +9.81]` m/s², so a unit at rest and
/// level reads `[0, 0, −g]`. The thesis writes the reading with the opposite sign (eq 5.1:
/// `acc_thesis = D [0, 0, g]ᵀ = −f`). The raw counts in `raw` are what the wire carries; the
/// decoder applies [`crate::Config::accel_sign`] when it scales them. Attitude from this
/// vector is flight maths and lives in the estimator (`mav_estimation::tilt`), not here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lm10Sample {
    /// The raw counts, counter and status as received (sensor axes, wire sign).
    pub raw: RawFrame,
    /// Angular rate in the body frame, rad/s.
    pub rate_body_rps: [f64; 3],
    /// Specific force in the body frame, m/s²: `[0, 0, −g]` at rest and level.
    pub accel_body_mps2: [f64; 3],
    /// Temperature in °C.
    pub temperature_c: f64,
}

impl Lm10Sample {
    /// Message counter.
    #[must_use]
    pub fn counter(&self) -> u8 {
        self.raw.counter
    }

    /// Status byte.
    #[must_use]
    pub fn status(&self) -> u8 {
        self.raw.status
    }
}

/// Precomputed conversion from raw frames to [`Lm10Sample`]s.
#[derive(Debug, Clone, Copy)]
struct Scale {
    gyro: f64,
    /// Specific force per count, sign included ([`Config::specific_force_mps2_per_count`]).
    accel: f64,
    temperature: f64,
    mounting: Mounting,
}

impl Scale {
    #[inline]
    fn sample(&self, raw: RawFrame) -> Lm10Sample {
        let g = raw.gyro.map(|c| f64::from(c) * self.gyro);
        let a = raw.accel.map(|c| f64::from(c) * self.accel);
        Lm10Sample {
            raw,
            rate_body_rps: self.mounting.to_body(g),
            accel_body_mps2: self.mounting.to_body(a),
            temperature_c: f64::from(raw.temperature) * self.temperature,
        }
    }
}

/// Sans-IO streaming decoder for the 18-byte LandMark 10 frame.
///
/// ```
/// use mav_hal_landmark10::{Config, Decoder, RawFrame};
/// let cfg = Config::default();
/// let mut stream = Vec::new();
/// for counter in 0..3u8 {
///     let raw = RawFrame { counter, accel: [0, 0, 1000], ..RawFrame::default() };
///     stream.extend_from_slice(&raw.encode(cfg.start_byte, cfg.byte_order));
/// }
/// let mut dec = Decoder::new(&cfg).unwrap();
/// let mut input = &stream[..];
/// let mut samples = Vec::new();
/// while let Some(item) = dec.decode(&mut input) {
///     samples.push(item.unwrap());
/// }
/// let counters: Vec<u8> = samples.iter().map(|s| s.counter()).collect();
/// assert_eq!(counters, [0, 1, 2]);
/// // +1000 counts on z (the thesis eq 5.1 sign at rest) is a specific force of −1 g:
/// assert_eq!(samples[0].raw.accel, [0, 0, 1000]);
/// assert!((samples[0].accel_body_mps2[2] + 9.80665).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct Decoder {
    scale: Scale,
    start: u8,
    order: ByteOrder,
    buf: [u8; BUF_LEN],
    len: usize,
    locked: bool,
    /// The bytes of the last frame emitted (hunting restarts inside it after a failure).
    prev: [u8; FRAME_LEN],
    /// Bytes at the front of `buf` that were emitted before and are being hunted over again.
    rescan: usize,
    last_counter: Option<u8>,
    stats: Stats,
}

impl Decoder {
    /// A decoder for the given configuration.
    ///
    /// # Errors
    /// Whatever [`Config::validate`] rejects.
    pub fn new(config: &Config) -> Result<Self, Lm10Error> {
        config.validate()?;
        Ok(Self {
            scale: Scale {
                gyro: config.gyro_rps_per_count(),
                accel: config.specific_force_mps2_per_count(),
                temperature: config.temperature_lsb_c,
                mounting: config.mounting,
            },
            start: config.start_byte,
            order: config.byte_order,
            buf: [0; BUF_LEN],
            len: 0,
            locked: false,
            prev: [0; FRAME_LEN],
            rescan: 0,
            last_counter: None,
            stats: Stats::default(),
        })
    }

    /// Link statistics so far.
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Whether the decoder is locked onto the frame boundary.
    #[must_use]
    pub fn is_locked(&self) -> bool {
        self.locked
    }

    /// Bytes pushed in that are neither in an emitted frame nor skipped yet: what the decoder
    /// holds to decide about (at most 36). Re-examined bytes of an emitted frame are not
    /// counted again. So `bytes pushed = stats().frame_bytes + stats().bytes_skipped +
    /// buffered()` at every moment.
    #[must_use]
    pub fn buffered(&self) -> usize {
        self.len - self.rescan
    }

    /// Forgets the buffered bytes (counted as skipped) and the lock; the statistics are kept.
    pub fn reset(&mut self) {
        self.stats.bytes_skipped += self.buffered() as u64;
        self.len = 0;
        self.locked = false;
        self.rescan = 0;
        self.last_counter = None;
    }

    /// Consumes bytes from the front of `input` until one item is ready, and returns it;
    /// returns `None` once `input` is empty and nothing more can be emitted. Call it in a loop
    /// (`while let Some(item) = dec.decode(&mut input)`); any split of a stream into calls
    /// gives the same items.
    ///
    /// # Errors
    /// An item is [`Lm10Error::ChecksumMismatch`] or [`Lm10Error::StartByteMismatch`] when a locked
    /// frame fails; the decoder has then already dropped lock and carries on by itself.
    pub fn decode(&mut self, input: &mut &[u8]) -> Option<Result<Lm10Sample, Lm10Error>> {
        loop {
            if self.locked {
                let orig: &[u8] = input;
                if let (0, Some((frame, rest))) = (self.len, orig.split_first_chunk::<FRAME_LEN>())
                {
                    match self.check_locked(frame) {
                        Ok(raw) => {
                            self.prev = *frame;
                            *input = rest;
                            return Some(Ok(self.emit(raw, FRAME_LEN)));
                        }
                        Err(e) => {
                            // The failed frame stays in `input`; hunting starts before it.
                            self.rescan_prev();
                            return Some(Err(e));
                        }
                    }
                }
                self.fill(input, FRAME_LEN);
                if self.len < FRAME_LEN {
                    return None;
                }
                let frame = self.head();
                match self.check_locked(&frame) {
                    Ok(raw) => {
                        self.prev = frame;
                        self.consume(FRAME_LEN);
                        return Some(Ok(self.emit(raw, FRAME_LEN)));
                    }
                    Err(e) => {
                        self.rescan_prev();
                        return Some(Err(e));
                    }
                }
            }
            // Hunting.
            while self.len > 0 && self.buf[0] != self.start {
                self.skip_one();
            }
            if self.len == 0 {
                let skip = input
                    .iter()
                    .position(|&b| b == self.start)
                    .unwrap_or(input.len());
                self.stats.bytes_skipped += skip as u64;
                *input = &input[skip..];
                if input.is_empty() {
                    return None;
                }
            }
            self.fill(input, FRAME_LEN);
            if self.len < FRAME_LEN {
                return None;
            }
            if byte_sum(&self.buf[..FRAME_LEN]) != 0 {
                self.skip_one();
                continue;
            }
            self.fill(input, BUF_LEN);
            if self.len < BUF_LEN {
                return None;
            }
            if self.buf[FRAME_LEN] == self.start && byte_sum(&self.buf[FRAME_LEN..]) == 0 {
                let frame = self.head();
                self.prev = frame;
                self.consume(FRAME_LEN);
                // re-examined bytes of the previous frame now in this one are not new
                let reused = self.rescan.min(FRAME_LEN);
                self.rescan -= reused;
                self.locked = true;
                let raw = RawFrame::parse_unchecked(&frame, self.order);
                return Some(Ok(self.emit(raw, FRAME_LEN - reused)));
            }
            self.stats.candidates_rejected += 1;
            self.skip_one();
        }
    }

    /// Decodes all of `bytes`, handing every item to `sink`.
    pub fn feed(&mut self, bytes: &[u8], mut sink: impl FnMut(Result<Lm10Sample, Lm10Error>)) {
        let mut input = bytes;
        while let Some(item) = self.decode(&mut input) {
            sink(item);
        }
    }

    /// After a locked failure: puts the previous frame's bytes after its start byte in front
    /// of the buffered bytes (at most one frame while locked), to be hunted over again.
    #[cold]
    fn rescan_prev(&mut self) {
        const BACK: usize = FRAME_LEN - 1;
        self.buf.copy_within(..self.len, BACK);
        self.buf[..BACK].copy_from_slice(&self.prev[1..]);
        self.len += BACK;
        self.rescan = BACK;
    }

    /// Drops the first buffered byte while hunting; counted as skipped unless it is one of
    /// the re-examined bytes of an emitted frame.
    #[inline]
    fn skip_one(&mut self) {
        self.consume(1);
        if self.rescan > 0 {
            self.rescan -= 1;
        } else {
            self.stats.bytes_skipped += 1;
        }
    }

    #[inline]
    fn head(&self) -> [u8; FRAME_LEN] {
        let mut f = [0u8; FRAME_LEN];
        f.copy_from_slice(&self.buf[..FRAME_LEN]);
        f
    }

    #[inline]
    fn check_locked(&mut self, frame: &[u8; FRAME_LEN]) -> Result<RawFrame, Lm10Error> {
        if frame[0] != self.start {
            self.locked = false;
            self.stats.sync_losses += 1;
            return Err(Lm10Error::StartByteMismatch {
                expected: self.start,
                got: frame[0],
            });
        }
        let sum = byte_sum(frame);
        if sum != 0 {
            self.locked = false;
            self.stats.checksum_failures += 1;
            return Err(Lm10Error::ChecksumMismatch {
                counter: frame[1],
                sum,
            });
        }
        Ok(RawFrame::parse_unchecked(frame, self.order))
    }

    /// Counts an emitted frame, `new_bytes` of whose bytes were in no emitted frame before.
    #[inline]
    fn emit(&mut self, raw: RawFrame, new_bytes: usize) -> Lm10Sample {
        if let Some(prev) = self.last_counter {
            let expected = prev.wrapping_add(1);
            if raw.counter != expected {
                if raw.counter == 0 {
                    self.stats.counter_resets += 1;
                } else {
                    self.stats.counter_gaps += 1;
                    self.stats.frames_missed += u64::from(raw.counter.wrapping_sub(expected));
                }
            }
        }
        self.last_counter = Some(raw.counter);
        self.stats.frames += 1;
        self.stats.frame_bytes += new_bytes as u64;
        self.scale.sample(raw)
    }

    /// Moves bytes from `input` into the buffer until it holds `upto` bytes or input runs out.
    #[inline]
    fn fill(&mut self, input: &mut &[u8], upto: usize) {
        if self.len >= upto {
            return;
        }
        let n = (upto - self.len).min(input.len());
        self.buf[self.len..self.len + n].copy_from_slice(&input[..n]);
        self.len += n;
        *input = &input[n..];
    }

    #[inline]
    fn consume(&mut self, n: usize) {
        self.buf.copy_within(n..self.len, 0);
        self.len -= n;
    }
}
