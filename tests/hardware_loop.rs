//! The hardware loop in real time over pseudo-terminals: the plant emulator
//! (`mav::sim::emulator`) on one end of two pty pairs, the runner (`mav::hil::run`) with the
//! flight computer on the other, LandMark 10 frames at 100 Hz one way and Mini SSC II
//! commands the other. docs/flight-computer.md ("The hardware loop") gives the numbers.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use mav::dynamics::simulation::SimOptions;
use mav::hil::{AirData, ComputerIo, LogReader, LogWriter, RunEnd, RunOptions, replay};
use mav::sim::emulator::emulate;
use mav::sim::flights::{HoldMode, Laws, hold_schedule, profile_trims, thesis_aircraft};
use mav::sim::sitl::{Fault, SitlOptions, flight_computer};
use serialport::{SerialPort, TTYPort};

/// Level cruise at 100 m (thesis sec.8.1 set-up) for `seconds` of wall time, with `faults` on
/// the emulator's IMU wire; returns the runner's summary, the emulator's run and the log.
fn fly(
    seconds: f64,
    faults: Vec<Fault>,
    close_imu_after_s: Option<f64>,
) -> (
    mav::hil::RunSummary,
    mav::sim::emulator::EmulatorRun,
    Vec<u8>,
    Vec<u8>,
) {
    let aircraft = thesis_aircraft();
    let trims = profile_trims(&aircraft, 100.0).unwrap();
    let mut start = trims.level.state;
    start.position_ned = mav::dynamics::frames::Vec3::new(0.0, 0.0, -100.0);
    let modes = Laws::THESIS.apply(hold_schedule(
        &trims.level,
        100.0,
        mav::sim::flights::ALTITUDE_HEADING_BANK,
        None,
    ));
    let mut sitl = SitlOptions {
        faults,
        ..Default::default()
    };
    sitl.fcs.failsafe.surfaces = trims.level.controls.surfaces;
    sitl.fcs.failsafe.thrust_n = trims.level.controls.thrust_n;
    let fcs = flight_computer(&modes, HoldMode::Hold, &Laws::THESIS, &sitl.fcs).unwrap();
    let mut io = ComputerIo::new(fcs, &sitl.lm10).unwrap();
    let (mut imu_master, mut imu_slave) = TTYPort::pair().expect("a pty pair");
    let (mut servo_master, mut servo_slave) = TTYPort::pair().expect("a pty pair");
    for p in [
        &mut imu_master,
        &mut imu_slave,
        &mut servo_master,
        &mut servo_slave,
    ] {
        p.set_timeout(Duration::from_millis(1)).unwrap();
    }
    let air = Arc::new(Mutex::new(AirData::default()));
    let stop = Arc::new(AtomicBool::new(false));
    let emulator = {
        let (air, stop, sitl) = (Arc::clone(&air), Arc::clone(&stop), sitl.clone());
        let trim = trims.level.controls;
        std::thread::spawn(move || {
            let aircraft = thesis_aircraft();
            let options = SimOptions {
                duration_s: close_imu_after_s.unwrap_or(seconds + 1.0),
                physics_dt_s: 0.01,
                ..Default::default()
            };
            let run = emulate(
                &aircraft,
                &start,
                &trim,
                &sitl,
                &options,
                &mut imu_master,
                &mut servo_master,
                |a| {
                    let mut shared = air.lock().unwrap();
                    shared.baro_altitude_m = a.baro_altitude_m.or(shared.baro_altitude_m);
                    shared.airspeed_mps = a.airspeed_mps.or(shared.airspeed_mps);
                    shared.gnss = a.gnss.or(shared.gnss);
                },
                &stop,
            )
            .unwrap();
            // the IMU cable is pulled when the emulator ends: drop its end of the pty
            drop(imu_master);
            (run, servo_master)
        })
    };
    let mut log = LogWriter::new(Vec::new()).unwrap();
    let summary = mav::hil::run(
        &mut io,
        &mut imu_slave,
        &mut servo_slave,
        |_| std::mem::take(&mut *air.lock().unwrap()),
        Some(&mut log),
        &stop,
        &RunOptions {
            duration_s: Some(seconds),
            ..Default::default()
        },
    );
    stop.store(true, Ordering::Relaxed);
    let (run, mut servo_master) = emulator.join().unwrap();
    // what reached the servo wire after the emulator stopped reading
    let mut tail = Vec::new();
    let mut buf = [0u8; 256];
    while let Ok(n) = std::io::Read::read(&mut servo_master, &mut buf) {
        if n == 0 {
            break;
        }
        tail.extend_from_slice(&buf[..n]);
    }
    (summary, run, log.finish().unwrap(), tail)
}

/// 4 s of level cruise in real time: no frame lost, never FAILSAFE, altitude within 2 m,
/// latency p99 within 1 ms; and the recorded log replays the servo bytes bit for bit.
#[test]
fn req_pty_level_cruise_in_real_time() {
    let (s, run, log, _) = fly(4.0, vec![], None);
    println!("runner: {s}");
    println!(
        "emulator: {} frames, {} servo bytes, {} late periods",
        run.frames_written, run.servo_bytes, run.late_periods
    );
    assert!(matches!(s.end, RunEnd::Duration), "{}", s.end);
    assert!(s.failsafe.is_none(), "{s}");
    let frames = run.frames_written;
    assert!(frames >= 390, "{frames} frames in 4 s");
    // every frame written before the runner stopped was used (the last one or two may be
    // in flight when it stops)
    assert!(
        s.frame_steps + 2 >= frames.min(400),
        "{} of {frames}",
        s.frame_steps
    );
    let worst = run
        .recording
        .samples
        .iter()
        .map(|x| (x.state.altitude_m() - 100.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 2.0, "altitude off by {worst} m");
    let p99 = s.latency_quantile_us(0.99).unwrap();
    assert!(p99 <= 1000.0, "p99 latency {p99} us");
    // replay
    let aircraft = thesis_aircraft();
    let trims = profile_trims(&aircraft, 100.0).unwrap();
    let modes = Laws::THESIS.apply(hold_schedule(
        &trims.level,
        100.0,
        mav::sim::flights::ALTITUDE_HEADING_BANK,
        None,
    ));
    let mut sitl = SitlOptions::default();
    sitl.fcs.failsafe.surfaces = trims.level.controls.surfaces;
    sitl.fcs.failsafe.thrust_n = trims.level.controls.thrust_n;
    let fcs = flight_computer(&modes, HoldMode::Hold, &Laws::THESIS, &sitl.fcs).unwrap();
    let mut io = ComputerIo::new(fcs, &sitl.lm10).unwrap();
    let report = replay(LogReader::new(&log[..]).unwrap(), &mut io).unwrap();
    println!("replay: {report}");
    assert!(report.identical(), "{report}");
}

/// The IMU cable pulled after 2 s: the computer goes FAILSAFE within 30 ms + one frame of
/// the last frame, the safe positions reach the servo wire, and the run ends with the error.
#[test]
fn req_pty_imu_port_closed_mid_flight() {
    let (s, run, _, wire) = fly(5.0, vec![], Some(2.0));
    println!("runner: {s}");
    assert!(matches!(s.end, RunEnd::ImuLost(_)), "{}", s.end);
    let fs = s.failsafe.as_deref().expect("failsafe");
    assert!(fs.contains("IMU silent"), "{fs}");
    // "IMU silent for N ms": at most 30 ms + one frame period
    let ms: f64 = fs
        .split("IMU silent for ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .expect("the silence in ms");
    assert!(ms <= 40.0, "{fs}");
    assert!(run.frames_written >= 190);
    // the last commands on the servo wire are the safe positions (the level trim)
    let trims = profile_trims(&thesis_aircraft(), 100.0).unwrap();
    let mut config = SitlOptions::default().fcs;
    config.failsafe.surfaces = trims.level.controls.surfaces;
    let modes = Laws::THESIS.apply(hold_schedule(
        &trims.level,
        100.0,
        mav::sim::flights::ALTITUDE_HEADING_BANK,
        None,
    ));
    let fcs = flight_computer(&modes, HoldMode::Hold, &Laws::THESIS, &config).unwrap();
    let mut safe = [0u8; mav::fcs::servo::MAX_SERVO_BYTES];
    let n = fcs.safe_servos().encode(&mut safe).unwrap();
    assert!(
        wire.len() >= n,
        "{} bytes on the wire after the loss",
        wire.len()
    );
    assert_eq!(&wire[wire.len() - n..], &safe[..n], "{wire:02X?}");
}
