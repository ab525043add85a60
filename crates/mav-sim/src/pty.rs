//! The hardware loop on pseudo-terminals: the plant emulator ([`crate::emulator`]) on the
//! master ends of two pty pairs, the real-time runner ([`mav_hil::run`]) with the flight
//! computer on the slave ends, LandMark 10 frames one way and servo-board commands the other
//! — the whole byte-level path of thesis ch.5 sec.2-3 in one process, with the faults a bench
//! sees (a cable pulled, a board that stops reading, a stop request).
//!
//! ```text
//! emulator thread:  plant (6-DOF flight, or the vehicle on the table) --IMU bytes--> pty 1
//!                   board + servos <--servo bytes-- pty 2
//!                   air data and GNSS (no cable in the thesis's set-up) --> shared cell
//! this thread:      runner: pty 1 -> decoder -> flight computer -> pty 2, log, observer
//! end:              the runner stops (duration, stop, a lost port); 50 ms later the emulator
//!                   stops, having read the safe positions the runner wrote last
//! ```
//!
//! [`serve_ptys`] runs the emulator alone (its pty paths printed), for a flight computer in
//! another process or on another machine's serial ports.

use std::io::Read;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use mav_aero::AeroModel;
use mav_dynamics::environment::{Atmosphere, WindField};
use mav_dynamics::simulation::SimOptions;
use mav_dynamics::{Aircraft, Controls, State};
use mav_hil::{
    AirData, ComputerIo, IoStep, LogWriter, Record, RunOptions, RunSummary, TelemetryConfig,
};
use serialport::{SerialPort, TTYPort};

use crate::emulator::{EmulatorRun, emulate, emulate_table};
use crate::flights::FlightError;
use crate::plant::Motion;
use crate::sitl::SitlOptions;

/// What is at the other end of the cables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bench {
    /// The 6-DOF model flying from `start`, its servos and thrust at `trim`.
    Flight {
        /// Initial state.
        start: State,
        /// Thrust and initial surfaces.
        trim: Controls,
    },
    /// The vehicle held still (the prototype on the table: [`Motion::at_rest`]).
    Table {
        /// The motion the IMU senses.
        motion: Motion,
        /// Initial surfaces.
        trim: Controls,
    },
}

/// A pty flight's set-up.
#[derive(Debug, Clone)]
pub struct PtyOptions {
    /// How long the runner runs, s of wall time.
    pub seconds: f64,
    /// The plant.
    pub bench: Bench,
    /// The sensor models, wire faults and the flight computer's configuration.
    pub sitl: SitlOptions,
    /// The emulator pulls the IMU cable (ends, closing its end of both cables) after this long.
    pub close_imu_after_s: Option<f64>,
    /// The board stops reading and its end of the servo cable closes after this long.
    pub close_servo_after_s: Option<f64>,
    /// A stop (Ctrl-C) is requested from the runner after this long.
    pub stop_after_s: Option<f64>,
    /// Re-arm requests at these runner times, s.
    pub rearm_at_s: Vec<f64>,
    /// Record the flight log.
    pub log: bool,
    /// Ground-station telemetry (needs the `mavlink` feature).
    pub telemetry: Option<TelemetryConfig>,
    /// Servo retries after a failed write (see [`RunOptions`]).
    pub servo_retries: u32,
}

impl PtyOptions {
    /// `seconds` on `bench` with the default sensors, no faults, no log.
    #[must_use]
    pub fn new(seconds: f64, bench: Bench, sitl: SitlOptions) -> Self {
        Self {
            seconds,
            bench,
            sitl,
            close_imu_after_s: None,
            close_servo_after_s: None,
            stop_after_s: None,
            rearm_at_s: Vec::new(),
            log: false,
            telemetry: None,
            servo_retries: 0,
        }
    }
}

/// What a pty flight did.
#[derive(Debug)]
pub struct PtyFlight {
    /// The runner's summary (timing, how it ended, counters).
    pub summary: RunSummary,
    /// The emulator's side (the flight's record, the board's pulses).
    pub emulator: EmulatorRun,
    /// The flight log, if recorded (ends with the summary).
    pub log: Option<Vec<u8>>,
    /// Bytes that reached the servo wire after the board stopped reading.
    pub servo_tail: Vec<u8>,
    /// Telemetry datagrams sent and failed.
    pub telemetry_sent: (u64, u64),
}

/// Two connected pty pairs with a 1 ms read timeout on every end: (IMU master, IMU slave,
/// servo master, servo slave).
///
/// # Errors
/// The operating system's, opening the pseudo-terminals.
pub fn pty_pairs() -> Result<(TTYPort, TTYPort, TTYPort, TTYPort), FlightError> {
    let (mut a, mut b) = TTYPort::pair().map_err(|e| format!("a pseudo-terminal pair: {e}"))?;
    let (mut c, mut d) = TTYPort::pair().map_err(|e| format!("a pseudo-terminal pair: {e}"))?;
    for p in [&mut a, &mut b, &mut c, &mut d] {
        p.set_timeout(Duration::from_millis(1))
            .map_err(|e| format!("pseudo-terminal timeout: {e}"))?;
    }
    Ok((a, b, c, d))
}

/// A reader made of a function (the emulator's end of a cable that can be pulled).
struct FnReader<F: FnMut(&mut [u8]) -> std::io::Result<usize>>(F);

impl<F: FnMut(&mut [u8]) -> std::io::Result<usize>> Read for FnReader<F> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        (self.0)(buf)
    }
}

/// Runs the emulator of `bench` on the master ends until `stop` or `seconds`; the servo end is
/// dropped after `close_servo_after_s`; returns the run and the servo end if still open.
#[allow(clippy::too_many_arguments)]
fn run_emulator<A, W, E>(
    aircraft: &Aircraft<A, W, E>,
    bench: &Bench,
    sitl: &SitlOptions,
    seconds: f64,
    imu: &mut TTYPort,
    servo: TTYPort,
    close_servo_after_s: Option<f64>,
    air: impl FnMut(AirData),
    stop: &AtomicBool,
) -> Result<(EmulatorRun, Option<TTYPort>), FlightError>
where
    A: AeroModel,
    W: WindField,
    E: Atmosphere,
{
    let t0 = Instant::now();
    let mut servo = Some(servo);
    let run = {
        let mut reader = FnReader(|buf: &mut [u8]| {
            if close_servo_after_s.is_some_and(|t| t0.elapsed().as_secs_f64() >= t) {
                servo = None;
            }
            match servo.as_mut() {
                Some(p) => p.read(buf),
                None => Ok(0),
            }
        });
        match bench {
            Bench::Flight { start, trim } => {
                let options = SimOptions {
                    duration_s: seconds,
                    physics_dt_s: sitl.fcs.period_s(),
                    ..Default::default()
                };
                emulate(
                    aircraft,
                    start,
                    trim,
                    sitl,
                    &options,
                    imu,
                    &mut reader,
                    air,
                    stop,
                )?
            }
            Bench::Table { motion, trim } => {
                emulate_table(motion, trim, sitl, seconds, imu, &mut reader, air, stop)?
            }
        }
    };
    Ok((run, servo))
}

/// Keeps the newest air data and GNSS of the emulator for the runner's next step.
fn merge(cell: &Mutex<AirData>, x: AirData) {
    let mut shared = cell
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    shared.baro_altitude_m = x.baro_altitude_m.or(shared.baro_altitude_m);
    shared.airspeed_mps = x.airspeed_mps.or(shared.airspeed_mps);
    shared.gnss = x.gnss.or(shared.gnss);
}

/// Flies `io` against the emulator over two pty pairs; see the [module docs](self). `stop`
/// is the runner's stop (Ctrl-C); `ready` gets the paths of the flight computer's IMU and
/// servo ports before the flight starts; `observe` sees every step (after the telemetry, if
/// any).
///
/// # Errors
/// The pseudo-terminals', the emulator's (a bad configuration, a diverging state), a bad
/// telemetry set-up, the log's.
pub fn fly_on_ptys<M, A, W, E>(
    aircraft: &Aircraft<A, W, E>,
    io: &mut ComputerIo<M>,
    options: &PtyOptions,
    stop: &AtomicBool,
    ready: impl FnOnce(&str, &str),
    mut observe: impl FnMut(&IoStep<M>, &ComputerIo<M>),
) -> Result<PtyFlight, FlightError>
where
    M: Copy + PartialEq + core::fmt::Debug,
    A: AeroModel + Sync,
    W: WindField + Sync,
    E: Atmosphere + Sync,
{
    let o = options;
    let (mut imu_m, mut imu_s, servo_m, mut servo_s) = pty_pairs()?;
    ready(
        &imu_s.name().unwrap_or_default(),
        &servo_s.name().unwrap_or_default(),
    );
    let mut telemetry = match &o.telemetry {
        Some(c) => Some(mav_hil::Telemetry::new(c, o.sitl.fcs.rate_hz).map_err(|e| e.to_string())?),
        None => None,
    };
    let mut log = if o.log {
        let mut w = LogWriter::new(Vec::with_capacity(1 << 20)).map_err(|e| e.to_string())?;
        let config = o.sitl.fcs.to_toml_string().map_err(|e| e.to_string())?;
        w.write(&Record::Config(config))
            .map_err(|e| e.to_string())?;
        Some(w)
    } else {
        None
    };
    let air = Mutex::new(AirData::default());
    let stop_emulator = AtomicBool::new(false);
    let emulator_seconds = o.close_imu_after_s.unwrap_or(o.seconds + 1.0);
    let (summary, emulated) = std::thread::scope(|scope| {
        let emulator = scope.spawn(|| {
            let r = run_emulator(
                aircraft,
                &o.bench,
                &o.sitl,
                emulator_seconds,
                &mut imu_m,
                servo_m,
                o.close_servo_after_s,
                |x| merge(&air, x),
                &stop_emulator,
            );
            // the IMU cable is pulled when the emulator ends: drop its end of the pty
            drop(imu_m);
            r
        });
        let t0 = Instant::now();
        let mut rearm_next = 0usize;
        let summary = mav_hil::run(
            io,
            &mut imu_s,
            &mut servo_s,
            |t| {
                let mut a = std::mem::take(
                    &mut *air
                        .lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner),
                );
                // the first step at or after each requested time carries the request
                if o.rearm_at_s.get(rearm_next).is_some_and(|&r| t >= r) {
                    a.rearm = true;
                    rearm_next += 1;
                }
                if o.stop_after_s
                    .is_some_and(|s| t0.elapsed().as_secs_f64() >= s)
                {
                    stop.store(true, Ordering::Relaxed);
                }
                a
            },
            log.as_mut(),
            stop,
            &RunOptions {
                duration_s: Some(o.seconds),
                servo_retries: o.servo_retries,
                ..RunOptions::default()
            },
            |step, io| {
                if let Some(t) = telemetry.as_mut() {
                    t.update(&step.output, io);
                }
                observe(step, io);
            },
        );
        // let the emulator read what the runner wrote last (the safe positions), then end it
        std::thread::sleep(Duration::from_millis(50));
        stop_emulator.store(true, Ordering::Relaxed);
        let emulated = emulator
            .join()
            .unwrap_or_else(|_| Err("the emulator thread panicked".to_string().into()));
        (summary, emulated)
    });
    let (emulator, servo_m) = emulated?;
    // what reached the servo wire after the board stopped reading
    let mut servo_tail = Vec::new();
    if let Some(mut p) = servo_m {
        let mut buf = [0u8; 256];
        while let Ok(n) = p.read(&mut buf) {
            if n == 0 || servo_tail.len() > 1 << 16 {
                break;
            }
            servo_tail.extend_from_slice(&buf[..n]);
        }
    }
    let log = match log {
        Some(mut w) => {
            w.write(&Record::Summary(summary.log_summary()))
                .map_err(|e| e.to_string())?;
            Some(w.finish().map_err(|e| e.to_string())?)
        }
        None => None,
    };
    Ok(PtyFlight {
        summary,
        emulator,
        log,
        servo_tail,
        telemetry_sent: telemetry
            .as_ref()
            .map_or((0, 0), |t| (t.sent(), t.failed())),
    })
}

/// The emulator alone on two pty pairs for `seconds` (or until `stop`): `ready` gets the
/// paths of the IMU and servo ports to connect a flight computer to (the slave ends; the
/// emulator keeps them open, so a client can come and go). The air data has no cable: it is
/// dropped.
///
/// # Errors
/// The pseudo-terminals', the emulator's.
pub fn serve_ptys<A, W, E>(
    aircraft: &Aircraft<A, W, E>,
    bench: &Bench,
    sitl: &SitlOptions,
    seconds: f64,
    stop: &AtomicBool,
    ready: impl FnOnce(&str, &str),
) -> Result<EmulatorRun, FlightError>
where
    A: AeroModel,
    W: WindField,
    E: Atmosphere,
{
    let (mut imu_m, imu_s, servo_m, servo_s) = pty_pairs()?;
    let name = |p: &TTYPort| p.name().unwrap_or_default();
    ready(&name(&imu_s), &name(&servo_s));
    let (run, _) = run_emulator(
        aircraft,
        bench,
        sitl,
        seconds,
        &mut imu_m,
        servo_m,
        None,
        |_| {},
        stop,
    )?;
    drop((imu_s, servo_s));
    Ok(run)
}
