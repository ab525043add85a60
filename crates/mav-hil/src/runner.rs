//! The real-time runner: the flight computer on two byte streams (the IMU port and the servo
//! port: real serial devices or pseudo-terminals alike), driven by the arrival of IMU frames.
//!
//! ```text
//! loop:
//!   read the IMU port (short timeout) into the pending bytes
//!   a whole frame's worth pending (18 bytes)  -> step now with the pending bytes
//!   nothing for 1.5 periods                   -> step with what is pending (a silence step:
//!                                                the computer sees the missing sample)
//!   step: ComputerIo (decoder, flight computer) -> servo bytes written -> logged
//!   per frame step: latency = servo bytes written - IMU read returned; arrival interval
//! IMU port at end of file or failing: silence steps until FAILSAFE (safe positions on the
//!   servo wire), then the error
//! servo port failing: FAILSAFE; the safe positions written again up to `servo_retries`
//!   times, `servo_retry_interval` apart (a port that re-opens itself, [`Reopening`], comes
//!   back on one of them); then the error (saying whether they reached the port), the log
//!   flushed
//! stop requested (Ctrl-C) or the runner dropped mid-run: the safe positions written, the log
//!   flushed
//! every step: `observe(step, io)` (telemetry, a recorder)
//! ```
//!
//! The air data and GNSS the flight computer also needs have no cable in the thesis's set-up:
//! they come from a caller's function (the emulator's models, in process), with any re-arm
//! request of a ground station.

use std::io::{self, Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use mav_fcs::{GnssFix, Status};
use mav_hal_landmark10::FRAME_LEN;

use crate::io::{ComputerIo, IoStep};
use crate::log::{LogError, LogWriter, StepRecord};

/// Air data and GNSS for one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AirData {
    /// Barometric altitude, m.
    pub baro_altitude_m: Option<f64>,
    /// Airspeed, m/s.
    pub airspeed_mps: Option<f64>,
    /// A GNSS fix.
    pub gnss: Option<GnssFix>,
    /// A re-arm request (a ground station's command).
    pub rearm: bool,
}

/// How a run ended.
#[derive(Debug)]
#[non_exhaustive]
pub enum RunEnd {
    /// The requested duration passed.
    Duration,
    /// A stop was requested (Ctrl-C); the safe positions were written.
    Stopped,
    /// The IMU port ended or failed; the computer went FAILSAFE and the safe positions were
    /// written.
    ImuLost(io::Error),
    /// The servo port failed.
    ServoLost {
        /// The write's error.
        error: io::Error,
        /// The retry (1-based) on which the safe positions reached the port, if one did.
        safe_written_on_retry: Option<u32>,
        /// Retries made.
        retries: u32,
    },
    /// The log could not be written.
    Log(LogError),
}

impl core::fmt::Display for RunEnd {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Duration => f.write_str("the requested duration passed"),
            Self::Stopped => f.write_str("stopped; safe positions written"),
            Self::ImuLost(e) => write!(f, "IMU port lost ({e}); FAILSAFE, safe positions written"),
            Self::ServoLost {
                error,
                safe_written_on_retry,
                retries,
            } => {
                write!(f, "servo port lost ({error}); ")?;
                match (safe_written_on_retry, retries) {
                    (Some(k), _) => write!(f, "safe positions written on retry {k}"),
                    (None, 0) => f.write_str("safe positions not written (no retry configured)"),
                    (None, n) => write!(f, "safe positions not written ({n} retries failed)"),
                }
            }
            Self::Log(e) => write!(f, "{e}"),
        }
    }
}

/// Timing and outcome of a run.
#[derive(Debug)]
pub struct RunSummary {
    /// How it ended.
    pub end: RunEnd,
    /// Steps run (frame steps and silence steps).
    pub steps: u64,
    /// Steps started by a whole frame.
    pub frame_steps: u64,
    /// Latency from the IMU read returning to the servo bytes written, µs, sorted.
    pub latency_us: Vec<f64>,
    /// Intervals between frame arrivals, µs.
    pub arrival_us: Vec<f64>,
    /// Steps whose latency exceeded one period.
    pub deadline_misses: u64,
    /// The first FAILSAFE: time and cause, as text.
    pub failsafe: Option<String>,
    /// The flight computer's counters at the end.
    pub counters: mav_fcs::Counters,
    /// The IMU decoder's statistics at the end.
    pub decoder: mav_hal_landmark10::Stats,
}

impl RunSummary {
    /// The `q`-quantile of the latency, µs (`None` with no frame step).
    #[must_use]
    pub fn latency_quantile_us(&self, q: f64) -> Option<f64> {
        let n = self.latency_us.len();
        if n == 0 {
            return None;
        }
        let i = ((q.clamp(0.0, 1.0) * (n - 1) as f64).round() as usize).min(n - 1);
        Some(self.latency_us[i])
    }

    /// Jitter of the frame arrivals: the standard deviation of the intervals, µs.
    #[must_use]
    pub fn jitter_us(&self) -> Option<f64> {
        let n = self.arrival_us.len();
        if n < 2 {
            return None;
        }
        let mean = self.arrival_us.iter().sum::<f64>() / n as f64;
        let var = self
            .arrival_us
            .iter()
            .map(|x| (x - mean) * (x - mean))
            .sum::<f64>()
            / (n - 1) as f64;
        Some(var.sqrt())
    }
}

impl RunSummary {
    /// The text a flight log ends with: the run ([`Display`](core::fmt::Display)), the IMU
    /// link's statistics (frames, checksum failures, resyncs, bytes skipped, missed frames)
    /// and the computer's counters (samples accepted and rejected by kind, failsafes).
    #[must_use]
    pub fn log_summary(&self) -> String {
        format!(
            "{self}; IMU decoder: {}; flight computer: {}",
            self.decoder, self.counters
        )
    }
}

impl core::fmt::Display for RunSummary {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} steps ({} on frames); {}",
            self.steps, self.frame_steps, self.end
        )?;
        if let (Some(p50), Some(p99)) = (
            self.latency_quantile_us(0.5),
            self.latency_quantile_us(0.99),
        ) {
            write!(f, "; latency p50 {p50:.0} us, p99 {p99:.0} us")?;
        }
        if let Some(j) = self.jitter_us() {
            write!(f, ", arrival jitter {j:.0} us")?;
        }
        write!(f, ", {} deadline misses", self.deadline_misses)?;
        if let Some(fs) = &self.failsafe {
            write!(f, "; {fs}")?;
        }
        Ok(())
    }
}

/// The runner's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Stop after this long, s (`None`: until stopped or a port is lost).
    pub duration_s: Option<f64>,
    /// The most steps the timing records keep (they are preallocated).
    pub max_records: usize,
    /// After a failed servo write: how many more times to write the safe positions (0: none).
    pub servo_retries: u32,
    /// The wait before each of those retries.
    pub servo_retry_interval: Duration,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            duration_s: None,
            max_records: 1_000_000,
            servo_retries: 0,
            servo_retry_interval: Duration::from_millis(100),
        }
    }
}

/// A port that opens itself again after a failure: `open` makes a new port; a write after a
/// failed one first re-opens (a USB serial adapter that was unplugged and plugged back in
/// comes back under its path). Writes fail while it cannot re-open.
pub struct Reopening<O, F> {
    port: Option<O>,
    open: F,
    reopened: u32,
}

impl<O: Write, F: FnMut() -> io::Result<O>> Reopening<O, F> {
    /// Opens the port with `open`.
    ///
    /// # Errors
    /// `open`'s.
    pub fn new(mut open: F) -> io::Result<Self> {
        let port = open()?;
        Ok(Self {
            port: Some(port),
            open,
            reopened: 0,
        })
    }

    /// Times the port was re-opened.
    #[must_use]
    pub fn reopened(&self) -> u32 {
        self.reopened
    }

    fn port(&mut self) -> io::Result<&mut O> {
        if self.port.is_none() {
            let p = (self.open)()?;
            self.reopened += 1;
            self.port = Some(p);
        }
        self.port
            .as_mut()
            .ok_or_else(|| io::Error::other("the port is not open"))
    }

    fn failed<T>(&mut self, r: io::Result<T>) -> io::Result<T> {
        if r.is_err() {
            self.port = None;
        }
        r
    }
}

impl<O: Write, F: FnMut() -> io::Result<O>> Write for Reopening<O, F> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let r = self.port().and_then(|p| p.write(buf));
        self.failed(r)
    }

    fn flush(&mut self) -> io::Result<()> {
        let r = self.port().and_then(Write::flush);
        self.failed(r)
    }
}

impl<O, F> core::fmt::Debug for Reopening<O, F> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Reopening")
            .field("open", &self.port.is_some())
            .field("reopened", &self.reopened)
            .finish()
    }
}

/// The servo port, writing the safe positions when dropped while armed: at the end of a run,
/// and when a panic (in `air` or `observe`, say) unwinds out of it.
struct SafeOnDrop<'a, O: Write> {
    port: &'a mut O,
    safe: [u8; mav_fcs::servo::MAX_SERVO_BYTES],
    safe_len: usize,
    armed: bool,
}

impl<O: Write> SafeOnDrop<'_, O> {
    fn write_safe(&mut self) -> io::Result<()> {
        self.port
            .write_all(&self.safe[..self.safe_len])
            .and_then(|()| self.port.flush())
    }
}

impl<O: Write> Drop for SafeOnDrop<'_, O> {
    fn drop(&mut self) {
        if self.armed {
            // nothing more can be done about a port that fails now
            let _ = self.write_safe();
        }
    }
}

fn is_timeout(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::TimedOut | io::ErrorKind::WouldBlock | io::ErrorKind::Interrupted
    )
}

/// Runs `io` on the ports in real time; see the [module docs](self). The IMU port should
/// have a read timeout of about a millisecond (`serialport`'s `set_timeout`). `observe` sees
/// every step (after its servo bytes were written): telemetry, a recorder, or `|_, _| {}`.
#[allow(clippy::too_many_arguments)]
pub fn run<M, I, O, W>(
    io: &mut ComputerIo<M>,
    imu: &mut I,
    servo: &mut O,
    mut air: impl FnMut(f64) -> AirData,
    mut log: Option<&mut LogWriter<W>>,
    stop: &AtomicBool,
    options: &RunOptions,
    mut observe: impl FnMut(&IoStep<M>, &ComputerIo<M>),
) -> RunSummary
where
    M: Copy + PartialEq + core::fmt::Debug,
    I: Read,
    O: Write,
    W: Write,
{
    let period = io.computer().config().period_s();
    let cap = options.max_records.min(1 << 22);
    let mut summary = RunSummary {
        end: RunEnd::Duration,
        steps: 0,
        frame_steps: 0,
        latency_us: Vec::with_capacity(
            cap.min(
                options
                    .duration_s
                    .map_or(cap, |d| ((d / period) as usize).saturating_add(16).min(cap)),
            ),
        ),
        arrival_us: Vec::with_capacity(cap.min(1 << 16)),
        deadline_misses: 0,
        failsafe: None,
        counters: mav_fcs::Counters::default(),
        decoder: mav_hal_landmark10::Stats::default(),
    };
    let mut safe = [0u8; mav_fcs::servo::MAX_SERVO_BYTES];
    // the safe positions come from the validated configuration: encoding cannot fail
    let safe_len = io.computer().safe_servos().encode(&mut safe).unwrap_or(0);
    let mut guard = SafeOnDrop {
        port: servo,
        safe,
        safe_len,
        armed: true,
    };
    let t0 = Instant::now();
    let mut record = StepRecord {
        imu_bytes: Vec::with_capacity(4 * FRAME_LEN),
        ..StepRecord::default()
    };
    let mut buf = [0u8; 256];
    let mut last_step = t0;
    let mut last_frame: Option<Instant> = None;
    let mut imu_lost: Option<io::Error> = None;
    let silence = Duration::from_secs_f64(1.5 * period);
    loop {
        if stop.load(Ordering::Relaxed) {
            summary.end = RunEnd::Stopped;
            break;
        }
        if options
            .duration_s
            .is_some_and(|d| t0.elapsed().as_secs_f64() >= d)
        {
            break;
        }
        let mut arrived = None;
        if imu_lost.is_none() {
            match imu.read(&mut buf) {
                Ok(0) => {
                    imu_lost = Some(io::Error::new(io::ErrorKind::UnexpectedEof, "end of file"))
                }
                Ok(n) => {
                    let room = record.imu_bytes.capacity() - record.imu_bytes.len();
                    // a stream faster than the steps: keep the newest bytes, bounded
                    if n > room {
                        record.imu_bytes.clear();
                    }
                    record
                        .imu_bytes
                        .extend_from_slice(&buf[..n.min(record.imu_bytes.capacity())]);
                    arrived = Some(Instant::now());
                }
                Err(e) if is_timeout(&e) => {}
                Err(e) => imu_lost = Some(e),
            }
        } else {
            std::thread::sleep(Duration::from_micros(200));
        }
        let frame = record.imu_bytes.len() >= FRAME_LEN;
        let now = Instant::now();
        if !frame && now.duration_since(last_step) < silence {
            continue;
        }
        // one step
        let t = now.duration_since(t0).as_secs_f64();
        let a = air(t);
        record.t_s = t;
        record.baro_altitude_m = a.baro_altitude_m;
        record.airspeed_mps = a.airspeed_mps;
        record.gnss = a.gnss;
        record.rearm = a.rearm;
        let step = io.step(&record, |_| {});
        if let (Some(Ok(c)), Some(w)) = (&step.rearm, log.as_deref_mut()) {
            if let Err(e) = w.write_event(t, &c.to_string()) {
                summary.end = RunEnd::Log(e);
                break;
            }
        }
        let written = guard
            .port
            .write_all(step.sent())
            .and_then(|()| guard.port.flush());
        let done = Instant::now();
        summary.steps += 1;
        if frame {
            summary.frame_steps += 1;
            if let Some(t_read) = arrived {
                let lat = done.duration_since(t_read).as_secs_f64() * 1e6;
                if summary.latency_us.len() < cap {
                    summary.latency_us.push(lat);
                }
                if lat > period * 1e6 {
                    summary.deadline_misses += 1;
                }
            }
            if let Some(prev) = last_frame {
                if summary.arrival_us.len() < summary.arrival_us.capacity() {
                    summary
                        .arrival_us
                        .push(now.duration_since(prev).as_secs_f64() * 1e6);
                }
            }
            last_frame = Some(now);
        }
        // silence steps keep the period grid; frame steps restart it
        last_step = if frame {
            now
        } else {
            last_step + Duration::from_secs_f64(period)
        };
        if let Some(c) = step.output.status_change {
            if matches!(c.to, Status::Failsafe(_)) && summary.failsafe.is_none() {
                summary.failsafe = Some(c.to_string());
            }
            if let Some(w) = log.as_deref_mut() {
                if let Err(e) = w.write_event(t, &c.to_string()) {
                    summary.end = RunEnd::Log(e);
                    break;
                }
            }
        }
        if let Some(w) = log.as_deref_mut() {
            let logged = w
                .write_step(&record)
                .and_then(|()| w.write_sent(t, step.sent()));
            if let Err(e) = logged {
                summary.end = RunEnd::Log(e);
                break;
            }
        }
        observe(&step, io);
        record.imu_bytes.clear();
        if let Err(error) = written {
            if let Some(c) = io.servo_link_lost(t) {
                if summary.failsafe.is_none() {
                    summary.failsafe = Some(c.to_string());
                }
                if let Some(w) = log.as_deref_mut() {
                    // the servo error is what ends the run: a log error here adds nothing
                    let _ = w.write_event(t, &c.to_string());
                }
            }
            guard.armed = false;
            let mut safe_written_on_retry = None;
            let mut retries = 0;
            while retries < options.servo_retries {
                std::thread::sleep(options.servo_retry_interval);
                retries += 1;
                if guard.write_safe().is_ok() {
                    safe_written_on_retry = Some(retries);
                    break;
                }
            }
            summary.end = RunEnd::ServoLost {
                error,
                safe_written_on_retry,
                retries,
            };
            break;
        }
        if imu_lost.is_some() && matches!(step.output.status, Status::Failsafe(_)) {
            summary.end = RunEnd::ImuLost(
                imu_lost
                    .take()
                    .unwrap_or_else(|| io::ErrorKind::Other.into()),
            );
            break;
        }
    }
    // on a stop, the end of the duration or a lost IMU, the safe positions go on the wire as
    // the guard drops (after a lost servo port, only its retries above)
    drop(guard);
    summary.latency_us.sort_by(f64::total_cmp);
    summary.counters = *io.computer().counters();
    summary.decoder = io.decoder_stats();
    summary
}
