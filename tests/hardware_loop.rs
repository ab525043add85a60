//! The hardware loop in real time over pseudo-terminals: the plant emulator
//! (`mav::sim::emulator`) on one end of two pty pairs, the runner (`mav::hil::run`) with the
//! flight computer on the other, LandMark 10 frames at 100 Hz one way and Mini SSC II
//! commands the other. docs/flight-computer.md ("The hardware loop") gives the numbers.

use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

use mav::hil::{ComputerIo, LogReader, RunEnd, replay};
use mav::sim::flights::{HoldMode, Laws, hold_schedule, profile_trims, thesis_aircraft};
use mav::sim::pty::{Bench, PtyFlight, PtyOptions, fly_on_ptys};
use mav::sim::sitl::{Fault, SitlOptions, flight_computer};

/// The level cruise at 100 m (thesis sec.8.1 set-up) with the thesis's loops: the start, the
/// schedule, and the SITL options whose failsafe holds the level trim.
fn setup() -> (
    mav::dynamics::State,
    Vec<mav::control::FlightMode<HoldMode>>,
    SitlOptions,
    mav::dynamics::Controls,
) {
    let trims = profile_trims(&thesis_aircraft(), 100.0).unwrap();
    let mut start = trims.level.state;
    start.position_ned = mav::dynamics::frames::Vec3::new(0.0, 0.0, -100.0);
    let modes = Laws::THESIS.apply(hold_schedule(
        &trims.level,
        100.0,
        mav::sim::flights::ALTITUDE_HEADING_BANK,
        None,
    ));
    let mut sitl = SitlOptions::default();
    sitl.fcs.failsafe.surfaces = trims.level.controls.surfaces;
    sitl.fcs.failsafe.thrust_n = trims.level.controls.thrust_n;
    (start, modes, sitl, trims.level.controls)
}

fn computer() -> ComputerIo<HoldMode> {
    let (_, modes, sitl, _) = setup();
    let fcs = flight_computer(&modes, HoldMode::Hold, &Laws::THESIS, &sitl.fcs).unwrap();
    ComputerIo::new(fcs, &sitl.lm10).unwrap()
}

/// The flights run one at a time: each is a real-time loop of two threads, and the 2-core
/// machine's test harness would otherwise run them side by side.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Level cruise at 100 m (thesis sec.8.1 set-up) for `seconds` of wall time on pseudo-terminals
/// with the events of `tweak` (faults, cables pulled, a stop, re-arms), the log recorded.
fn fly(seconds: f64, tweak: impl FnOnce(&mut PtyOptions)) -> PtyFlight {
    let _serial = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let (start, _, sitl, trim) = setup();
    let mut options = PtyOptions::new(seconds, Bench::Flight { start, trim }, sitl);
    options.log = true;
    tweak(&mut options);
    let mut io = computer();
    fly_on_ptys(
        &thesis_aircraft(),
        &mut io,
        &options,
        &AtomicBool::new(false),
        |_, _| {},
        |_, _| {},
    )
    .unwrap()
}

/// As [`fly`], flown once more if the first flight was starved: the emulator woke up late by
/// more than half a period (a shared machine descheduling it), so what the test checks was
/// not what the loop did. The reason is printed; a second starved flight is returned as is.
fn fly_unstarved(seconds: f64, tweak: impl Fn(&mut PtyOptions)) -> PtyFlight {
    let f = fly(seconds, &tweak);
    if f.emulator.late_periods == 0 {
        return f;
    }
    println!(
        "starved ({} late periods; runner: {}): flying once more",
        f.emulator.late_periods, f.summary
    );
    fly(seconds, &tweak)
}

/// 4 s of level cruise in real time: no frame lost, never FAILSAFE, altitude within 2 m,
/// latency p99 within 1 ms; and the recorded log replays the servo bytes bit for bit.
#[test]
fn req_pty_level_cruise_in_real_time() {
    let f = fly_unstarved(4.0, |_| {});
    let (s, run, log) = (&f.summary, &f.emulator, f.log.as_deref().unwrap());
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
    let worst = run.max_altitude_error_m(100.0).unwrap();
    assert!(worst < 2.0, "altitude off by {worst} m");
    let p99 = s.latency_quantile_us(0.99).unwrap();
    assert!(p99 <= 1000.0, "p99 latency {p99} us");
    // replay
    let mut io = computer();
    let report = replay(LogReader::new(log).unwrap(), &mut io).unwrap();
    println!("replay: {report}");
    assert!(report.identical(), "{report}");
}

/// The IMU cable pulled after 2 s: the computer goes FAILSAFE within 30 ms + one frame of
/// the last frame, the safe positions reach the servo wire, and the run ends with the error.
#[test]
fn req_pty_imu_port_closed_mid_flight() {
    let f = fly(5.0, |o| o.close_imu_after_s = Some(2.0));
    let (s, run, wire) = (&f.summary, &f.emulator, &f.servo_tail);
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
    let safe = safe_bytes();
    let n = safe.len();
    assert!(
        wire.len() >= n,
        "{} bytes on the wire after the loss",
        wire.len()
    );
    assert_eq!(&wire[wire.len() - n..], &safe[..], "{wire:02X?}");
}

fn safe_computer() -> mav::fcs::FlightComputer<HoldMode> {
    computer().computer().clone()
}

fn safe_bytes() -> Vec<u8> {
    let mut safe = [0u8; mav::fcs::servo::MAX_SERVO_BYTES];
    let n = safe_computer().safe_servos().encode(&mut safe).unwrap();
    safe[..n].to_vec()
}

fn safe_pulses() -> [Option<f64>; 3] {
    safe_computer()
        .safe_servos()
        .outputs
        .map(|o| Some(o.pulse_us))
}

/// The servo cable pulled after 1.5 s: the run ends with a clear error naming the servo port,
/// and the log holds every step up to it.
#[test]
fn req_pty_servo_port_closed() {
    let f = fly(4.0, |o| o.close_servo_after_s = Some(1.5));
    let (s, log) = (&f.summary, f.log.as_deref().unwrap());
    println!("runner: {s}");
    assert!(matches!(s.end, RunEnd::ServoLost { .. }), "{}", s.end);
    // no retry configured: the message says so
    assert!(
        s.end.to_string().contains("no retry configured"),
        "{}",
        s.end
    );
    // the computer ends in FAILSAFE: on the lost link, unless it was there already (a loaded
    // machine can starve the emulator long enough for an IMU silence first)
    let events: Vec<String> = LogReader::new(log)
        .unwrap()
        .filter_map(|r| match r {
            Ok(mav::hil::Record::Event { text, .. }) => Some(text),
            _ => None,
        })
        .collect();
    let last = events.last().expect("a status change");
    assert!(last.contains("-> FAILSAFE"), "{events:?}");
    if !events.iter().any(|e| e.contains("IMU silent")) {
        assert!(last.contains("servo link lost"), "{events:?}");
    }
    assert!(s.end.to_string().contains("servo port lost"), "{}", s.end);
    let steps = LogReader::new(log)
        .unwrap()
        .filter(|r| matches!(r, Ok(mav::hil::Record::Step(_))))
        .count() as u64;
    assert_eq!(steps, s.steps, "the log was flushed with every step");
    assert!((140..=160).contains(&steps), "{steps} steps in 1.5 s");
}

/// 1 % bit errors on the IMU wire (every bit flips with probability 0.01) for 2.5 s: a frame
/// of 144 bits survives with probability 0.99^144 = 0.235, so three frames in a row are lost
/// within a fraction of a second and the 30 ms silence rule trips: FAILSAFE. What must hold:
/// the corrupted frames are rejected by the decoder (checksum, start byte, counter), every
/// sample the computer was given is finite and in range, and the MAV keeps flying on the
/// failsafe's level trim (altitude within 2 m).
#[test]
fn req_pty_one_percent_bit_errors() {
    let f = fly(3.0, |o| {
        o.sitl.faults = vec![Fault::BitErrors {
            from_s: 0.5,
            rate: 0.01,
        }];
    });
    let (s, run) = (&f.summary, &f.emulator);
    println!(
        "runner: {s}; {} bits flipped; decoder: {}; computer: {}",
        run.bit_errors, s.decoder, s.counters
    );
    // 2.5 s x 100 frames x 144 bits x 1 % = 360 expected flips
    assert!(run.bit_errors > 200, "{} bits flipped", run.bit_errors);
    assert!(matches!(s.end, RunEnd::Duration), "{}", s.end);
    // most frames are lost: skipped as garbage or failing the checksum
    let d = s.decoder;
    assert!(d.frames_missed + d.checksum_failures > 100, "{d}");
    assert_eq!(
        s.counters.non_finite + s.counters.out_of_range,
        0,
        "{}",
        s.counters
    );
    let worst = run.max_altitude_error_m(100.0).unwrap();
    assert!(worst < 2.0, "altitude off by {worst} m");
}

/// A 200 ms dropout: FAILSAFE, then a re-arm 1.2 s after the frames return brings the loops
/// back.
#[test]
fn req_pty_dropout_200_ms_then_rearm() {
    let f = fly_unstarved(3.5, |o| {
        o.sitl.faults = vec![Fault::Silence {
            from_s: 1.0,
            duration_s: 0.2,
        }];
        o.rearm_at_s = vec![2.45];
    });
    let (s, log) = (&f.summary, f.log.as_deref().unwrap());
    println!("runner: {s}");
    let fs = s.failsafe.as_deref().expect("failsafe");
    assert!(fs.contains("IMU silent"), "{fs}");
    let events: Vec<String> = LogReader::new(log)
        .unwrap()
        .filter_map(|r| match r {
            Ok(mav::hil::Record::Event { text, .. }) => Some(text),
            _ => None,
        })
        .collect();
    println!("{events:?}");
    assert!(
        events.iter().any(|e| e.contains("FAILSAFE -> ENGAGED")),
        "re-armed: {events:?}"
    );
}

/// A stop (Ctrl-C) after 1 s: the run ends as stopped and the board holds the safe
/// positions.
#[test]
fn req_pty_stop_writes_the_safe_positions() {
    let f = fly(3.0, |o| o.stop_after_s = Some(1.0));
    let (s, run) = (&f.summary, &f.emulator);
    println!("runner: {s}");
    assert!(matches!(s.end, RunEnd::Stopped), "{}", s.end);
    // the safe pulses, to the Mini SSC II's resolution (half a step of 1000 us / 254)
    for (got, want) in run.final_pulse_us.iter().zip(safe_pulses()) {
        let (g, w) = (got.expect("a pulse"), want.unwrap());
        assert!(
            (g - w).abs() <= 0.5 * 1000.0 / 254.0 + 1e-9,
            "board {g} us, safe {w} us"
        );
    }
}

/// The IMU side of a bench without ports: LandMark 10 frames of the vehicle at rest in level
/// attitude, one per read (then the end of the stream).
struct Frames {
    plant: mav::sim::plant::Plant,
    k: u32,
    n: u32,
}

impl std::io::Read for Frames {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.k >= self.n {
            return Ok(0);
        }
        let t = f64::from(self.k) * 0.01;
        self.k += 1;
        let at_rest = mav::sim::plant::Motion::at_rest(0.1, 100.0, 9.80665);
        let s = self.plant.sense_motion(t, &at_rest);
        buf[..s.imu_len].copy_from_slice(s.imu());
        Ok(s.imu_len)
    }
}

/// A servo port that fails `failures` writes in a row from write number `fail_at` on, and
/// records what it was given.
struct FlakyServo {
    writes: usize,
    fail_at: usize,
    failures: usize,
    after_failure: Vec<u8>,
}

impl std::io::Write for FlakyServo {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writes += 1;
        if self.writes >= self.fail_at && self.writes < self.fail_at + self.failures {
            return Err(std::io::ErrorKind::BrokenPipe.into());
        }
        if self.writes >= self.fail_at {
            self.after_failure.extend_from_slice(buf);
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn imu_only_computer() -> (ComputerIo<HoldMode>, SitlOptions) {
    let (_, modes, mut sitl, _) = setup();
    // no barometer on this bench: the computer engages on the IMU alone
    sitl.fcs.air_data.require_baro = false;
    let fcs = flight_computer(&modes, HoldMode::Hold, &Laws::THESIS, &sitl.fcs).unwrap();
    (ComputerIo::new(fcs, &sitl.lm10).unwrap(), sitl)
}

/// The runner on in-memory cables: `frames` IMU frames at rest, the servo writer given, up
/// to `servo_retries` retries 1 ms apart.
fn run_on(
    io: &mut ComputerIo<HoldMode>,
    sitl: &SitlOptions,
    frames: u32,
    servo: &mut impl std::io::Write,
    servo_retries: u32,
) -> mav::hil::RunSummary {
    let (_, _, _, trim) = setup();
    let mut imu = Frames {
        plant: mav::sim::plant::Plant::new(sitl, &trim).unwrap(),
        k: 0,
        n: frames,
    };
    mav::hil::run(
        io,
        &mut imu,
        servo,
        |_| mav::hil::AirData::default(),
        None::<&mut mav::hil::LogWriter<Vec<u8>>>,
        &AtomicBool::new(false),
        &mav::hil::RunOptions {
            servo_retries,
            servo_retry_interval: std::time::Duration::from_millis(1),
            ..Default::default()
        },
        |_, _| {},
    )
}

/// A servo write fails at the 50th step and twice more: the computer goes FAILSAFE on the
/// lost link, the runner writes the safe positions again, and the second retry reaches the
/// port with exactly the safe positions' bytes; the end says so. With no retry configured
/// nothing more is written.
#[test]
fn req_servo_write_failure_retries_the_safe_positions() {
    for (retries, want) in [(3, Some(2)), (0, None)] {
        let (mut io, sitl) = imu_only_computer();
        let safe = {
            let mut b = [0u8; mav::fcs::servo::MAX_SERVO_BYTES];
            let n = io.computer().safe_servos().encode(&mut b).unwrap();
            b[..n].to_vec()
        };
        let mut servo = FlakyServo {
            writes: 0,
            fail_at: 50,
            failures: 2,
            after_failure: Vec::new(),
        };
        let s = run_on(&mut io, &sitl, 400, &mut servo, retries);
        println!("retries {retries}: {s}");
        match &s.end {
            RunEnd::ServoLost {
                safe_written_on_retry,
                retries: made,
                ..
            } => {
                assert_eq!(*safe_written_on_retry, want);
                assert_eq!(*made, if want.is_some() { 2 } else { 0 });
            }
            other => panic!("{other}"),
        }
        let fs = s.failsafe.as_deref().expect("failsafe");
        assert!(fs.contains("servo link lost"), "{fs}");
        let expected = if want.is_some() {
            safe.clone()
        } else {
            Vec::new()
        };
        assert_eq!(servo.after_failure, expected);
    }
}

/// A port that re-opens itself: the first port breaks at its 30th write; the runner's first
/// retry re-opens it (a new port) and the safe positions reach that one.
#[test]
fn req_reopening_port_takes_the_safe_positions() {
    let (mut io, sitl) = imu_only_computer();
    let opened = std::cell::Cell::new(0);
    let received = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    struct Port {
        first: bool,
        writes: usize,
        got: std::rc::Rc<std::cell::RefCell<Vec<u8>>>,
    }
    impl std::io::Write for Port {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.writes += 1;
            if self.first && self.writes >= 30 {
                return Err(std::io::ErrorKind::BrokenPipe.into());
            }
            if !self.first {
                self.got.borrow_mut().extend_from_slice(buf);
            }
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let mut servo = mav::hil::Reopening::new(|| {
        opened.set(opened.get() + 1);
        Ok(Port {
            first: opened.get() == 1,
            writes: 0,
            got: std::rc::Rc::clone(&received),
        })
    })
    .unwrap();
    let s = run_on(&mut io, &sitl, 200, &mut servo, 1);
    println!("{s}");
    assert!(
        matches!(
            s.end,
            RunEnd::ServoLost {
                safe_written_on_retry: Some(1),
                ..
            }
        ),
        "{}",
        s.end
    );
    assert_eq!(servo.reopened(), 1);
    let mut safe = [0u8; mav::fcs::servo::MAX_SERVO_BYTES];
    let n = io.computer().safe_servos().encode(&mut safe).unwrap();
    assert_eq!(&received.borrow()[..], &safe[..n]);
}

/// The example `hardware_loop` as built by `cargo test` (target/<profile>/examples/).
fn example_binary() -> std::path::PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    let dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/deps")
        .join("examples");
    dir.join(format!("hardware_loop{}", std::env::consts::EXE_SUFFIX))
}

/// Ctrl-C (here its twin SIGTERM) on the example mid-flight: the run ends as stopped, the safe positions reach the
/// (emulated) board, the summary is printed, the log is written and replays bit for bit, and
/// the process exits with status 130 (interrupted).
#[test]
#[cfg(unix)]
fn req_ctrl_c_writes_the_safe_positions_and_the_log() {
    use std::io::BufRead;
    let _serial = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let log = std::env::temp_dir().join(format!("mav_ctrl_c_{}.mavlog", std::process::id()));
    let mut child = std::process::Command::new(example_binary())
        .args(["--seconds", "30", "--log"])
        .arg(&log)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("the hardware_loop example (built by cargo test)");
    let mut out = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    out.read_line(&mut first).unwrap(); // "level cruise ...": the loop is starting
    std::thread::sleep(std::time::Duration::from_millis(1500));
    // SIGINT is Ctrl-C; a background job of a non-interactive shell (a CI runner's, say)
    // starts with SIGINT ignored, so the test sends SIGTERM, which takes the same handler
    let killed = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut out, &mut rest).unwrap();
    let status = child.wait().unwrap();
    println!("{first}{rest}");
    assert_eq!(status.code(), Some(130), "{rest}");
    assert!(rest.contains("stopped; safe positions written"), "{rest}");
    assert!(rest.contains("stopped by Ctrl-C"), "{rest}");
    // the board's last pulses are the safe ones: "delta_HT 1425 us (safe 1425)"
    let board = rest
        .lines()
        .find(|l| l.contains("board at the end"))
        .expect("the board's state");
    for part in board.split(", ") {
        let nums: Vec<&str> = part
            .split(|c: char| !c.is_ascii_digit())
            .filter(|s| !s.is_empty())
            .collect();
        assert_eq!(nums.len(), 2, "{part}");
        assert_eq!(nums[0], nums[1], "{board}");
    }
    let bytes = std::fs::read(&log).expect("the log was written");
    std::fs::remove_file(&log).ok();
    let mut io = computer();
    let report = replay(LogReader::new(&bytes[..]).unwrap(), &mut io).unwrap();
    assert!(report.identical(), "{report}");
    assert!(
        report
            .summary
            .as_deref()
            .is_some_and(|s| s.contains("stopped")),
        "{report:?}"
    );
}

/// The emulator alone in one process (`hardware_loop --emulator`), the flight computer in
/// this one on the pty paths it prints: frames flow at 100 Hz across the process boundary
/// and the emulator's board receives the servo commands.
#[test]
#[cfg(unix)]
fn req_emulator_alone_serves_another_process() {
    use std::io::BufRead;
    use std::time::Duration;
    let _serial = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let mut child = std::process::Command::new(example_binary())
        .args(["--emulator", "--seconds", "4"])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("the hardware_loop example (built by cargo test)");
    let mut out = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    out.read_line(&mut line).unwrap();
    // "emulator on pseudo-terminals: IMU /dev/pts/N, servos /dev/pts/M"
    let imu_path = line
        .split("IMU ")
        .nth(1)
        .and_then(|r| r.split(',').next())
        .expect("the IMU path")
        .trim()
        .to_owned();
    let servo_path = line
        .split("servos ")
        .nth(1)
        .expect("the servo path")
        .trim()
        .to_owned();
    let mut imu = serialport::new(&imu_path, 115_200)
        .timeout(Duration::from_millis(1))
        .open()
        .unwrap();
    let mut servo = serialport::new(&servo_path, 9600)
        .timeout(Duration::from_millis(20))
        .open()
        .unwrap();
    let (mut io, _) = imu_only_computer();
    let s = mav::hil::run(
        &mut io,
        &mut imu,
        &mut servo,
        |_| mav::hil::AirData::default(),
        None::<&mut mav::hil::LogWriter<Vec<u8>>>,
        &AtomicBool::new(false),
        &mav::hil::RunOptions {
            duration_s: Some(2.0),
            ..Default::default()
        },
        |_, _| {},
    );
    drop((imu, servo));
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut out, &mut rest).unwrap();
    let status = child.wait().unwrap();
    println!("runner: {s}\n{line}{rest}");
    assert!(status.success(), "{rest}");
    assert!(matches!(s.end, RunEnd::Duration), "{}", s.end);
    // 2 s at 100 Hz, less the frames in flight at the ends
    assert!(s.frame_steps >= 190, "{} frames", s.frame_steps);
    // the emulator's summary: "... N servo bytes received ..."
    let received: u64 = rest
        .split(" servo bytes received")
        .next()
        .and_then(|r| r.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .expect("the emulator's byte count");
    assert!(received >= 190 * 9, "{received} servo bytes");
}
