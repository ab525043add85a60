//! A simulated LandMark 10: turns a motion source into a stream of frames at a fixed rate
//! (100 Hz by default, thesis ch. 5 sec. 1.2), through the same [`Config`] as the decoder.

use crate::config::{ByteOrder, Config, Mounting};
use crate::error::Lm10Error;
use crate::frame::{FRAME_LEN, RawFrame};

/// What the IMU senses at one instant, in SI units and the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Angular rate, body frame, rad/s.
    pub rate_body_rps: [f64; 3],
    /// Specific force, body frame, m/s²: `f = C_bn (a − g_ned)`, `g_ned = [0, 0, +g]`, so
    /// `[0, 0, −g]` at rest and level (the thesis's eq 5.1 reading is `−f`). The encoder
    /// turns it into raw counts with the wire sign of [`Config::accel_sign`].
    pub accel_body_mps2: [f64; 3],
    /// Temperature, °C.
    pub temperature_c: f64,
}

/// A source of motion samples for the simulator: one method, `t_s` is the frame time.
pub trait SampleSource {
    /// The motion at time `t_s` (seconds since the first frame).
    fn motion(&mut self, t_s: f64) -> Motion;
}

impl<F: FnMut(f64) -> Motion> SampleSource for F {
    fn motion(&mut self, t_s: f64) -> Motion {
        self(t_s)
    }
}

/// Rounds half away from zero and saturates into `i16` (no `std` needed).
#[inline]
fn to_count(value: f64, per_count: f64) -> i16 {
    let x = value / per_count;
    let r = if x >= 0.0 { x + 0.5 } else { x - 0.5 };
    // `as` saturates and maps NaN to 0.
    r as i16
}

/// Encodes SI values into raw frames: the inverse of the decoder's scaling, accelerometer
/// sign and mounting, so raw frames round-trip exactly.
#[derive(Debug, Clone, Copy)]
pub struct Encoder {
    start: u8,
    order: ByteOrder,
    gyro: f64,
    /// Specific force per count, sign included ([`Config::specific_force_mps2_per_count`]).
    accel: f64,
    temperature: f64,
    mounting: Mounting,
}

impl Encoder {
    /// An encoder for the given configuration.
    ///
    /// # Errors
    /// Whatever [`Config::validate`] rejects.
    pub fn new(config: &Config) -> Result<Self, Lm10Error> {
        config.validate()?;
        Ok(Self {
            start: config.start_byte,
            order: config.byte_order,
            gyro: config.gyro_rps_per_count(),
            accel: config.specific_force_mps2_per_count(),
            temperature: config.temperature_lsb_c,
            mounting: config.mounting,
        })
    }

    /// Quantises a motion sample into raw counts (rounded, saturated at the i16 limits).
    #[must_use]
    pub fn raw(&self, motion: &Motion, counter: u8, status: u8) -> RawFrame {
        let g = self.mounting.to_sensor(motion.rate_body_rps);
        let a = self.mounting.to_sensor(motion.accel_body_mps2);
        RawFrame {
            counter,
            gyro: g.map(|v| to_count(v, self.gyro)),
            accel: a.map(|v| to_count(v, self.accel)),
            temperature: to_count(motion.temperature_c, self.temperature),
            status,
        }
    }

    /// Encodes a raw frame with this configuration's start byte and byte order.
    #[must_use]
    pub fn encode(&self, raw: &RawFrame) -> [u8; FRAME_LEN] {
        raw.encode(self.start, self.order)
    }
}

/// A simulated LandMark 10 streaming frames from a [`SampleSource`].
#[derive(Debug, Clone)]
pub struct SimulatedLm10<S> {
    encoder: Encoder,
    source: S,
    rate_hz: f64,
    index: u64,
    counter: u8,
    status: u8,
    pps_reset: bool,
}

impl<S: SampleSource> SimulatedLm10<S> {
    /// A simulator at 100 Hz with counter 0 first, status 0 and no 1 pps reset.
    ///
    /// # Errors
    /// Whatever [`Config::validate`] rejects.
    pub fn new(config: &Config, source: S) -> Result<Self, Lm10Error> {
        Ok(Self {
            encoder: Encoder::new(config)?,
            source,
            rate_hz: 100.0,
            index: 0,
            counter: 0,
            status: 0,
            pps_reset: false,
        })
    }

    /// Sets the output rate.
    ///
    /// # Errors
    /// [`Lm10Error::InvalidRate`] unless `rate_hz` is finite and positive.
    pub fn with_rate_hz(mut self, rate_hz: f64) -> Result<Self, Lm10Error> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(Lm10Error::InvalidRate { rate_hz });
        }
        self.rate_hz = rate_hz;
        Ok(self)
    }

    /// Starts the counter at `counter` (to exercise the wrap or the alias).
    #[must_use]
    pub fn with_counter(mut self, counter: u8) -> Self {
        self.counter = counter;
        self
    }

    /// Status byte sent in every frame.
    #[must_use]
    pub fn with_status(mut self, status: u8) -> Self {
        self.status = status;
        self
    }

    /// Resets the counter to 0 at every whole second, as a 1 pps input would.
    #[must_use]
    pub fn with_pps_reset(mut self, on: bool) -> Self {
        self.pps_reset = on;
        self
    }

    /// Frame period in seconds.
    #[must_use]
    pub fn period_s(&self) -> f64 {
        1.0 / self.rate_hz
    }

    /// Time of the next frame, in seconds since the first.
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.index as f64 / self.rate_hz
    }

    /// Frames produced so far.
    #[must_use]
    pub fn frames(&self) -> u64 {
        self.index
    }

    /// The raw content of the next frame, advancing the simulator.
    pub fn next_raw(&mut self) -> RawFrame {
        let t = self.time_s();
        if self.pps_reset && self.index > 0 {
            let prev = (self.index - 1) as f64 / self.rate_hz;
            if libm::floor(t) > libm::floor(prev) {
                self.counter = 0;
            }
        }
        let motion = self.source.motion(t);
        let raw = self.encoder.raw(&motion, self.counter, self.status);
        self.counter = self.counter.wrapping_add(1);
        self.index += 1;
        raw
    }

    /// The bytes of the next frame, advancing the simulator.
    pub fn next_frame(&mut self) -> [u8; FRAME_LEN] {
        let raw = self.next_raw();
        self.encoder.encode(&raw)
    }
}

#[cfg(feature = "std")]
pub use stream::{Lm10Stream, Pacing};

#[cfg(feature = "std")]
mod stream {
    use super::{SampleSource, SimulatedLm10};
    use crate::frame::FRAME_LEN;
    use std::time::{Duration, Instant};

    /// How a [`Lm10Stream`] paces its frames.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Pacing {
        /// Each frame is released at its simulated time (a read blocks until then).
        RealTime,
        /// As fast as the reader reads.
        Unpaced,
    }

    /// The simulator as a `std::io::Read` byte stream, for use in place of a serial port.
    #[derive(Debug)]
    pub struct Lm10Stream<S> {
        sim: SimulatedLm10<S>,
        pacing: Pacing,
        limit: Option<u64>,
        corrupt_every: u64,
        started: Option<Instant>,
        frame: [u8; FRAME_LEN],
        pos: usize,
    }

    impl<S: SampleSource> Lm10Stream<S> {
        /// Wraps a simulator. `limit` frames are produced before end of file (`None`: never).
        #[must_use]
        pub fn new(sim: SimulatedLm10<S>, pacing: Pacing, limit: Option<u64>) -> Self {
            Self {
                sim,
                pacing,
                limit,
                corrupt_every: 0,
                started: None,
                frame: [0; FRAME_LEN],
                pos: FRAME_LEN,
            }
        }

        /// Flips one data bit in every `n`-th frame (0: never), to exercise the statistics.
        #[must_use]
        pub fn with_corruption_every(mut self, n: u64) -> Self {
            self.corrupt_every = n;
            self
        }

        /// The simulator inside.
        #[must_use]
        pub fn simulator(&self) -> &SimulatedLm10<S> {
            &self.sim
        }
    }

    impl<S: SampleSource> std::io::Read for Lm10Stream<S> {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            if buf.is_empty() {
                return Ok(0);
            }
            if self.pos == FRAME_LEN {
                if self.limit.is_some_and(|l| self.sim.frames() >= l) {
                    return Ok(0);
                }
                if self.pacing == Pacing::RealTime {
                    let start = *self.started.get_or_insert_with(Instant::now);
                    let due = start + Duration::from_secs_f64(self.sim.time_s());
                    let now = Instant::now();
                    if due > now {
                        std::thread::sleep(due - now);
                    }
                }
                let index = self.sim.frames();
                self.frame = self.sim.next_frame();
                if self.corrupt_every > 0 && (index + 1) % self.corrupt_every == 0 {
                    self.frame[5] ^= 0x10;
                }
                self.pos = 0;
            }
            let n = buf.len().min(FRAME_LEN - self.pos);
            buf[..n].copy_from_slice(&self.frame[self.pos..self.pos + n]);
            self.pos += n;
            Ok(n)
        }
    }
}
