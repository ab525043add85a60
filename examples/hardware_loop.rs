//! The hardware loop of thesis ch.5 sec.2-3 in real time: the flight computer on the IMU port
//! and the servo port. With `--simulate` (the default) the plant emulator is the other end of
//! both cables, over pseudo-terminals; with `--imu PATH --servo PATH` the ports are real
//! devices (a LandMark 10 at 115 200 8E2, a Pololu board in Mini SSC II mode at 9600 8N1) or
//! the ports of an emulator started alone with `--emulator` in another process.
//! Level cruise at 100 m with the thesis's loops; prints the timing, the link statistics and
//! every status change; `--log FILE` records the flight log (replayable, `mav::hil::replay`);
//! `--telemetry ADDR` sends MAVLink 2 to a ground station (build with `--features mavlink`).
//! Ctrl-C: the safe positions are written, the log flushed and the summary printed.
//!
//! `cargo run --release --example hardware_loop -- --seconds 10 --log flight.mavlog`

mod common;

use common::outln;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use mav::hil::{ComputerIo, LogWriter, Record, Reopening, RunOptions, TelemetryConfig};
use mav::sim::flights::{
    ALTITUDE_HEADING_BANK, FlightError, HoldMode, Laws, hold_schedule, profile_trims,
    thesis_aircraft,
};
use mav::sim::pty::{Bench, PtyOptions, fly_on_ptys, serve_ptys};
use mav::sim::sitl::{Fault, SitlOptions, flight_computer};

const USAGE: &str = "\
The hardware loop in real time: the flight computer on the IMU and servo ports, the plant
emulator on pseudo-terminals (--simulate) or real devices.

Usage: cargo run --release --example hardware_loop -- [OPTIONS]

Options:
  --simulate         the plant emulator on pseudo-terminals, in this process (the default)
  --imu PATH         the LandMark 10's serial port (115200 8E2); needs --servo
  --servo PATH       the Pololu board's serial port (Mini SSC II, 9600 8N1); needs --imu
  --emulator         only the plant emulator, on pseudo-terminals whose paths it prints:
                     connect a flight computer to them (another `hardware_loop --imu PATH
                     --servo PATH`, or real hardware through a null-modem pair)
  --seconds S        how long to run, 0.1 to 3600 s (default 10)
  --log FILE         write the flight log there
  --telemetry ADDR   MAVLink 2 over UDP to ADDR (e.g. 127.0.0.1:14550 for QGroundControl);
                     needs a build with `--features mavlink`
  --servo-retries N  after a failed servo write, write the safe positions up to N more
                     times, 100 ms apart, re-opening the port (real devices; default 0)
  -h, --help         this text

Faults the emulator injects (--simulate; times in s from the start):
  --bit-errors RATE      from 1 s on, every bit on the IMU wire flips with probability RATE
                         (0 to 0.5)
  --dropout START,LEN    the IMU silent for LEN s from START
  --garbage START,BYTES  BYTES bytes of garbage on the IMU wire from START (1 to 100000)
  --close-imu-after S    the emulator pulls the IMU cable after S
  --close-servo-after S  the board stops reading and its cable is pulled after S
  --rearm-at S           a ground station's re-arm request at S (may be repeated)

Ctrl-C ends the run: safe positions written, log flushed, summary printed (exit status 130).";

enum Ports {
    Simulate,
    Devices(String, String),
    EmulatorOnly,
}

struct Args {
    faults: Vec<Fault>,
    close_imu_after_s: Option<f64>,
    close_servo_after_s: Option<f64>,
    rearm_at_s: Vec<f64>,
    ports: Ports,
    seconds: f64,
    log: Option<PathBuf>,
    telemetry: Option<SocketAddr>,
    servo_retries: u32,
}

fn args() -> Args {
    use common::{Long, Short};
    common::parse_args(USAGE, |p| {
        let (mut imu, mut servo, mut seconds, mut log) = (None, None, 10.0, None);
        let (mut telemetry, mut emulator, mut servo_retries) = (None, false, 0u32);
        let (mut faults, mut close_imu_after_s, mut close_servo_after_s) = (Vec::new(), None, None);
        let mut rearm_at_s = Vec::new();
        while let Some(arg) = p.next()? {
            match arg {
                Long("simulate") => {}
                Long("emulator") => emulator = true,
                Long("imu") => imu = Some(common::value::<String>(p, "--imu")?),
                Long("servo") => servo = Some(common::value::<String>(p, "--servo")?),
                Long("seconds") => seconds = common::positive(p, "--seconds")?,
                Long("log") => log = Some(PathBuf::from(p.value()?)),
                Long("telemetry") => {
                    telemetry = Some(common::value::<SocketAddr>(p, "--telemetry")?);
                }
                Long("servo-retries") => {
                    servo_retries = common::value::<u32>(p, "--servo-retries")?;
                }
                Long("bit-errors") => {
                    let rate: f64 = common::value(p, "--bit-errors")?;
                    if !(rate > 0.0 && rate <= 0.5) {
                        return Err(format!(
                            "--bit-errors must be above 0 and at most 0.5, got {rate}"
                        )
                        .into());
                    }
                    faults.push(Fault::BitErrors { from_s: 1.0, rate });
                }
                Long("dropout") => {
                    let (from_s, duration_s) = pair(p, "--dropout")?;
                    faults.push(Fault::Silence { from_s, duration_s });
                }
                Long("garbage") => {
                    let (t_s, bytes) = pair(p, "--garbage")?;
                    if !(1.0..=1e5).contains(&bytes) || bytes.fract() != 0.0 {
                        return Err(format!(
                            "--garbage: BYTES must be a whole number from 1 to 100000, got {bytes}"
                        )
                        .into());
                    }
                    faults.push(Fault::CorruptBytes {
                        t_s,
                        bytes: bytes as usize,
                    });
                }
                Long("close-imu-after") => close_imu_after_s = Some(time(p, "--close-imu-after")?),
                Long("close-servo-after") => {
                    close_servo_after_s = Some(time(p, "--close-servo-after")?);
                }
                Long("rearm-at") => rearm_at_s.push(time(p, "--rearm-at")?),
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        if !(0.1..=3600.0).contains(&seconds) {
            return Err(format!("--seconds must be 0.1 to 3600, got {seconds}").into());
        }
        if servo_retries > 100 {
            return Err(format!("--servo-retries must be 0 to 100, got {servo_retries}").into());
        }
        let ports = match (imu, servo, emulator) {
            (Some(i), Some(s), false) => Ports::Devices(i, s),
            (None, None, false) => Ports::Simulate,
            (None, None, true) => Ports::EmulatorOnly,
            (_, _, true) => return Err("--emulator takes no --imu or --servo".into()),
            _ => return Err("--imu and --servo go together".into()),
        };
        if !matches!(ports, Ports::Simulate)
            && (!faults.is_empty() || close_imu_after_s.is_some() || close_servo_after_s.is_some())
        {
            return Err("the fault options need the emulator in this process (--simulate)".into());
        }
        rearm_at_s.sort_by(f64::total_cmp);
        Ok(Args {
            faults,
            close_imu_after_s,
            close_servo_after_s,
            rearm_at_s,
            ports,
            seconds,
            log,
            telemetry,
            servo_retries,
        })
    })
}

/// A time in seconds, finite and >= 0.
fn time(p: &mut common::Parser, option: &str) -> Result<f64, lexopt::Error> {
    let t: f64 = common::value(p, option)?;
    if !(t.is_finite() && t >= 0.0) {
        return Err(format!("{option} must be a time >= 0 s, got {t}").into());
    }
    Ok(t)
}

/// `A,B`: two numbers, finite and >= 0.
fn pair(p: &mut common::Parser, option: &str) -> Result<(f64, f64), lexopt::Error> {
    let text: String = common::value(p, option)?;
    let parsed = text.split_once(',').and_then(|(a, b)| {
        let (a, b) = (a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?);
        (a.is_finite() && b.is_finite() && a >= 0.0 && b >= 0.0).then_some((a, b))
    });
    parsed.ok_or_else(|| format!("{option} takes two numbers >= 0 as A,B, got {text:?}").into())
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), FlightError> {
    let a = args();
    // before any other thread starts (the emulator's): Ctrl-C sets `stop`
    let stop = Arc::new(AtomicBool::new(false));
    if let Err(e) = mav::hil::stop_on_interrupt(Arc::clone(&stop)) {
        outln!("Ctrl-C will end the process at once (no handler: {e})");
    }
    let aircraft = thesis_aircraft();
    let trims = profile_trims(&aircraft, 100.0)?;
    let mut start = trims.level.state;
    start.position_ned = mav::dynamics::frames::Vec3::new(0.0, 0.0, -100.0);
    let modes = Laws::THESIS.apply(hold_schedule(
        &trims.level,
        100.0,
        ALTITUDE_HEADING_BANK,
        None,
    ));
    let mut sitl = SitlOptions::default();
    // the failsafe holds the level trim (docs/flight-computer.md, "Failsafe positions")
    sitl.fcs.failsafe.surfaces = trims.level.controls.surfaces;
    sitl.fcs.failsafe.thrust_n = trims.level.controls.thrust_n;
    let bench = Bench::Flight {
        start,
        trim: trims.level.controls,
    };
    let telemetry = a.telemetry.map(|address| TelemetryConfig {
        address,
        ..TelemetryConfig::default()
    });
    if let Ports::EmulatorOnly = a.ports {
        let run = serve_ptys(&aircraft, &bench, &sitl, a.seconds, &stop, |imu, servo| {
            outln!("emulator on pseudo-terminals: IMU {imu}, servos {servo}");
            outln!(
                "connect a flight computer: cargo run --release --example hardware_loop -- \
                 --imu {imu} --servo {servo}"
            );
        })?;
        outln!(
            "emulator: {} frames written, {} servo bytes received, {} late periods{}",
            run.frames_written,
            run.servo_bytes,
            run.late_periods,
            if stop.load(Ordering::Relaxed) {
                "; stopped by Ctrl-C"
            } else {
                ""
            }
        );
        return Ok(());
    }
    let summary;
    let mut log_bytes = None;
    match &a.ports {
        Ports::Devices(imu_path, servo_path) => {
            // no air data on real hardware here: an IMU-only computer (no altitude loop)
            sitl.fcs.air_data.require_baro = false;
            outln!(
                "devices: IMU {imu_path}, servos {servo_path}; no air-data source, so the \
                 altitude loop is off"
            );
            let mut imu =
                mav::hal_landmark10::transport::serial_builder(imu_path, &sitl.lm10.serial)
                    .timeout(Duration::from_millis(1))
                    .open()
                    .map_err(|e| format!("--imu {imu_path}: {e}"))?;
            let path = servo_path.clone();
            let mut servo = Reopening::new(move || {
                serialport::new(&path, 9600)
                    .timeout(Duration::from_millis(20))
                    .open()
                    .map_err(std::io::Error::from)
            })
            .map_err(|e| format!("--servo {servo_path}: {e}"))?;
            let fcs = flight_computer(&modes, HoldMode::Hold, &Laws::THESIS, &sitl.fcs)?;
            let mut io = ComputerIo::new(fcs, &sitl.lm10)?;
            let mut telemetry = match &telemetry {
                Some(c) => {
                    Some(mav::hil::Telemetry::new(c, sitl.fcs.rate_hz).map_err(|e| e.to_string())?)
                }
                None => None,
            };
            let mut log = match &a.log {
                Some(_) => {
                    let mut w = LogWriter::new(Vec::with_capacity(1 << 20))?;
                    w.write(&Record::Config(sitl.fcs.to_toml_string()?))?;
                    Some(w)
                }
                None => None,
            };
            summary = mav::hil::run(
                &mut io,
                &mut imu,
                &mut servo,
                |_| mav::hil::AirData::default(),
                log.as_mut(),
                &stop,
                &RunOptions {
                    duration_s: Some(a.seconds),
                    servo_retries: a.servo_retries,
                    ..Default::default()
                },
                |step, io| {
                    if let Some(t) = telemetry.as_mut() {
                        t.update(&step.output, io);
                    }
                },
            );
            if let Some(mut w) = log {
                w.write(&Record::Summary(summary.log_summary()))?;
                log_bytes = Some(w.finish()?);
            }
            print_runner(&summary);
            if servo.reopened() > 0 {
                outln!("  servo port re-opened {} times", servo.reopened());
            }
        }
        Ports::Simulate | Ports::EmulatorOnly => {
            let fcs = flight_computer(&modes, HoldMode::Hold, &Laws::THESIS, &sitl.fcs)?;
            let mut io = ComputerIo::new(fcs, &sitl.lm10)?;
            let safe = io.computer().safe_servos();
            sitl.faults = a.faults.clone();
            let mut options = PtyOptions::new(a.seconds, bench, sitl);
            options.log = a.log.is_some();
            options.close_imu_after_s = a.close_imu_after_s;
            options.close_servo_after_s = a.close_servo_after_s;
            options.rearm_at_s = a.rearm_at_s.clone();
            options.telemetry = telemetry;
            let seconds = a.seconds;
            let ready = |imu: &str, servo: &str| {
                outln!(
                    "level cruise at 100 m for {seconds} s, the plant emulator on pseudo-terminals \
                     in this process (the flight computer's IMU port {imu}, servo port {servo}); \
                     Ctrl-C ends it"
                );
            };
            let flight = fly_on_ptys(&aircraft, &mut io, &options, &stop, ready, |_, _| {})?;
            summary = flight.summary;
            print_runner(&summary);
            let run = &flight.emulator;
            let worst = run.max_altitude_error_m(100.0).unwrap_or(0.0);
            outln!(
                "  emulator: {} frames written, {} servo bytes received, {} late periods; \
                 max |h - 100 m| {worst:.2} m",
                run.frames_written,
                run.servo_bytes,
                run.late_periods
            );
            let pulses: Vec<String> = run
                .final_pulse_us
                .iter()
                .zip(safe.outputs)
                .zip(["delta_HT", "delta_VT", "delta_S"])
                .map(|((got, want), name)| match got {
                    Some(us) => format!("{name} {us:.0} us (safe {:.0})", want.pulse_us),
                    None => format!("{name} never commanded"),
                })
                .collect();
            outln!("  board at the end: {}", pulses.join(", "));
            if options.telemetry.is_some() {
                let (sent, failed) = flight.telemetry_sent;
                outln!("  telemetry: {sent} MAVLink datagrams sent, {failed} failed");
            }
            log_bytes = flight.log;
        }
    }
    if let (Some(path), Some(bytes)) = (&a.log, log_bytes) {
        std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        outln!("  wrote the flight log {}", path.display());
    }
    if stop.load(Ordering::Relaxed) {
        outln!("stopped by Ctrl-C");
        std::process::exit(130);
    }
    Ok(())
}

fn print_runner(summary: &mav::hil::RunSummary) {
    outln!("runner: {summary}");
    outln!("  flight computer: {}", summary.counters);
    outln!("  IMU decoder: {}", summary.decoder);
}
