//! The hardware loop of thesis ch.5 sec.2-3 in real time: the flight computer on the IMU port
//! and the servo port. With `--simulate` (the default) the plant emulator is the other end of
//! both cables, over pseudo-terminals; with `--imu PATH --servo PATH` the ports are real
//! devices (a LandMark 10 at 115 200 8E2, a Pololu board in Mini SSC II mode at 9600 8N1).
//! Level cruise at 100 m with the thesis's loops; prints the timing, the link statistics and
//! every status change; `--log FILE` records the flight log (replayable, `mav::hil::replay`).
//!
//! `cargo run --release --example hardware_loop -- --seconds 10 --log flight.mavlog`

mod common;

use common::outln;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use mav::dynamics::simulation::SimOptions;
use mav::hil::{AirData, ComputerIo, LogWriter, Record, RunOptions};
use mav::sim::flights::{
    ALTITUDE_HEADING_BANK, FlightError, HoldMode, Laws, hold_schedule, profile_trims,
    thesis_aircraft,
};
use mav::sim::sitl::{SitlOptions, flight_computer};
use serialport::{SerialPort, TTYPort};

const USAGE: &str = "\
The hardware loop in real time: the flight computer on the IMU and servo ports, the plant
emulator on pseudo-terminals (--simulate) or real devices.

Usage: cargo run --release --example hardware_loop -- [OPTIONS]

Options:
  --simulate       the plant emulator on pseudo-terminals (the default)
  --imu PATH       the LandMark 10's serial port (115200 8E2); needs --servo
  --servo PATH     the Pololu board's serial port (Mini SSC II, 9600 8N1); needs --imu
  --seconds S      how long to fly, 0.1 to 3600 s (default 10)
  --log FILE       write the flight log there
  -h, --help       this text";

struct Args {
    ports: Option<(String, String)>,
    seconds: f64,
    log: Option<PathBuf>,
}

fn args() -> Args {
    use common::{Long, Short};
    common::parse_args(USAGE, |p| {
        let (mut imu, mut servo, mut seconds, mut log) = (None, None, 10.0, None);
        while let Some(arg) = p.next()? {
            match arg {
                Long("simulate") => {}
                Long("imu") => imu = Some(common::value::<String>(p, "--imu")?),
                Long("servo") => servo = Some(common::value::<String>(p, "--servo")?),
                Long("seconds") => seconds = common::positive(p, "--seconds")?,
                Long("log") => log = Some(PathBuf::from(p.value()?)),
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        if !(0.1..=3600.0).contains(&seconds) {
            return Err(format!("--seconds must be 0.1 to 3600, got {seconds}").into());
        }
        let ports = match (imu, servo) {
            (Some(i), Some(s)) => Some((i, s)),
            (None, None) => None,
            _ => return Err("--imu and --servo go together".into()),
        };
        Ok(Args {
            ports,
            seconds,
            log,
        })
    })
}

fn main() -> Result<(), FlightError> {
    let a = args();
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
    let air = Arc::new(Mutex::new(AirData::default()));
    let stop = Arc::new(AtomicBool::new(false));
    let stop_emulator = Arc::new(AtomicBool::new(false));
    type Port = Box<dyn SerialPort>;
    let (mut imu, mut servo, emulator): (Port, Port, _) = match &a.ports {
        Some((imu_path, servo_path)) => {
            // no air data on real hardware here: an IMU-only computer (no altitude loop)
            sitl.fcs.air_data.require_baro = false;
            outln!(
                "real devices: IMU {imu_path}, servos {servo_path}; no air-data source, so the \
                 altitude loop is off"
            );
            let imu = mav::hal_landmark10::transport::serial_builder(imu_path, &sitl.lm10.serial)
                .timeout(Duration::from_millis(1))
                .open()
                .map_err(|e| format!("--imu {imu_path}: {e}"))?;
            let servo = serialport::new(servo_path, 9600)
                .timeout(Duration::from_millis(20))
                .open()
                .map_err(|e| format!("--servo {servo_path}: {e}"))?;
            (imu, servo, None)
        }
        None => {
            let (mut imu_m, mut imu_s) = TTYPort::pair()?;
            let (mut servo_m, mut servo_s) = TTYPort::pair()?;
            for p in [&mut imu_m, &mut imu_s, &mut servo_m, &mut servo_s] {
                p.set_timeout(Duration::from_millis(1))?;
            }
            outln!(
                "emulator on pseudo-terminals: IMU {}, servos {}",
                imu_s.name().unwrap_or_default(),
                servo_s.name().unwrap_or_default()
            );
            let (air, stop, sitl) = (Arc::clone(&air), Arc::clone(&stop_emulator), sitl.clone());
            let trim = trims.level.controls;
            let seconds = a.seconds;
            let handle = std::thread::spawn(move || {
                let options = SimOptions {
                    duration_s: seconds + 1.0,
                    physics_dt_s: 0.01,
                    ..Default::default()
                };
                mav::sim::emulator::emulate(
                    &thesis_aircraft(),
                    &start,
                    &trim,
                    &sitl,
                    &options,
                    &mut imu_m,
                    &mut servo_m,
                    |x| {
                        let mut shared = air.lock().unwrap_or_else(|e| e.into_inner());
                        shared.baro_altitude_m = x.baro_altitude_m.or(shared.baro_altitude_m);
                        shared.airspeed_mps = x.airspeed_mps.or(shared.airspeed_mps);
                        shared.gnss = x.gnss.or(shared.gnss);
                    },
                    &stop,
                )
                .map_err(|e| e.to_string())
            });
            (Box::new(imu_s), Box::new(servo_s), Some(handle))
        }
    };
    let fcs = flight_computer(&modes, HoldMode::Hold, &Laws::THESIS, &sitl.fcs)?;
    let mut io = ComputerIo::new(fcs, &sitl.lm10)?;
    let mut log = match &a.log {
        Some(_) => {
            let mut w = LogWriter::new(Vec::with_capacity(1 << 20))?;
            w.write(&Record::Config(sitl.fcs.to_toml_string()?))?;
            Some(w)
        }
        None => None,
    };
    let summary = mav::hil::run(
        &mut io,
        &mut imu,
        &mut servo,
        |_| std::mem::take(&mut *air.lock().unwrap_or_else(|e| e.into_inner())),
        log.as_mut(),
        &stop,
        &RunOptions {
            duration_s: Some(a.seconds),
            ..Default::default()
        },
    );
    stop.store(true, Ordering::Relaxed);
    std::thread::sleep(Duration::from_millis(30));
    stop_emulator.store(true, Ordering::Relaxed);
    outln!("runner: {summary}");
    outln!("  flight computer: {}", summary.counters);
    outln!("  IMU decoder: {}", summary.decoder);
    if let Some(h) = emulator {
        match h.join() {
            Ok(Ok(run)) => {
                let worst = run
                    .recording
                    .samples
                    .iter()
                    .map(|x| (x.state.altitude_m() - 100.0).abs())
                    .fold(0.0, f64::max);
                outln!(
                    "  emulator: {} frames written, {} servo bytes received, {} late periods; max |h - 100 m| {worst:.2} m",
                    run.frames_written,
                    run.servo_bytes,
                    run.late_periods
                );
            }
            Ok(Err(e)) => return Err(e.into()),
            Err(_) => return Err("the emulator thread panicked".into()),
        }
    }
    if let (Some(path), Some(mut w)) = (&a.log, log) {
        w.write(&Record::Summary(summary.to_string()))?;
        std::fs::write(path, w.finish()?)?;
        outln!("  wrote the flight log {}", path.display());
    }
    Ok(())
}
