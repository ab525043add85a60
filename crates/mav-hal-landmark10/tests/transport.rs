//! The transport over `std::io::Read`: through a real pseudo-terminal (the termios path of
//! `serialport`), and failure modes (timeouts, lost port).

use mav_hal_landmark10::simulator::{Lm10Stream, Pacing};
use mav_hal_landmark10::{Config, Lm10Error, Lm10Port, Motion, PortOptions, SimulatedLm10};
use serialport::{SerialPort, TTYPort};
use std::io::{Read, Write};
use std::time::{Duration, Instant};

fn at_rest(t: f64) -> Motion {
    Motion {
        rate_body_rps: [0.01 * t, 0.0, -0.02],
        accel_body_mps2: [0.0, 0.0, -9.81], // specific force, level
        temperature_c: 25.0,
    }
}

/// 10 s of 100 Hz frames (1000 frames) through a pty, none lost, paced in real time as the
/// device sends them (the test takes 10 s of wall time, sleeping).
#[test]
fn req_pty_ten_seconds_at_100_hz_none_lost() {
    const FRAMES: u64 = 1000; // 10 s × 100 Hz (thesis ch. 5 sec. 1.2)
    let (mut master, mut slave) = TTYPort::pair().expect("pty pair");
    master.set_timeout(Duration::from_secs(2)).unwrap();
    slave.set_timeout(Duration::from_millis(200)).unwrap();
    let cfg = Config::default();
    let mut sim = SimulatedLm10::new(&cfg, at_rest).unwrap().with_counter(200);
    let writer = std::thread::spawn(move || {
        // Paced as the device sends: frame k leaves at k x 10 ms (100 Hz, 10 s of wall time),
        // each frame split into two writes of uneven size so reads straddle frames.
        let start = Instant::now();
        for k in 0..FRAMES {
            let due = start + Duration::from_millis(10 * k);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
            let frame = sim.next_frame();
            master.write_all(&frame[..7]).unwrap();
            master.write_all(&frame[7..]).unwrap();
        }
        master.flush().unwrap();
        // Keep the master open until the reader has everything, then drop it (hang-up).
        std::thread::sleep(Duration::from_millis(300));
        drop(master);
        sim.frames()
    });
    let mut port = Lm10Port::new(
        slave,
        &cfg,
        PortOptions {
            sample_timeout: Duration::from_secs(2),
        },
    )
    .unwrap();
    let mut expected = 200u8;
    for k in 0..FRAMES {
        let got = port
            .read_sample()
            .unwrap_or_else(|e| panic!("frame {k}: {e}"));
        assert_eq!(got.sample.counter(), expected);
        assert!((got.sample.accel_body_mps2[2] + 9.81).abs() < 0.0049);
        expected = expected.wrapping_add(1);
    }
    assert_eq!(writer.join().unwrap(), FRAMES);
    let st = port.stats();
    assert_eq!(st.frames, FRAMES);
    assert_eq!(
        (st.bytes_skipped, st.checksum_failures, st.sync_losses),
        (0, 0, 0)
    );
    assert_eq!((st.counter_gaps, st.frames_missed), (0, 0));
    // The master is gone: the next read is a lost port, not a hang.
    match port.read_sample() {
        Err(Lm10Error::Disconnected { .. }) => {}
        other => panic!("expected Disconnected, got {other:?}"),
    }
}

/// Real-time pacing through the pty: 30 frames at 100 Hz arrive over ≈ 0.29 s.
#[test]
fn req_pty_real_time_pacing() {
    let (mut master, slave) = TTYPort::pair().expect("pty pair");
    master.set_timeout(Duration::from_secs(1)).unwrap();
    let cfg = Config::default();
    let sim = SimulatedLm10::new(&cfg, at_rest).unwrap();
    let mut stream = Lm10Stream::new(sim, Pacing::RealTime, Some(30));
    let writer = std::thread::spawn(move || {
        let mut buf = [0u8; 18];
        loop {
            let n = stream.read(&mut buf).unwrap();
            if n == 0 {
                break;
            }
            master.write_all(&buf[..n]).unwrap();
        }
        std::thread::sleep(Duration::from_millis(100));
    });
    let mut port = Lm10Port::new(slave, &cfg, PortOptions::default()).unwrap();
    let first = port.read_sample().unwrap();
    let mut last = first;
    for _ in 1..30 {
        last = port.read_sample().unwrap();
    }
    let span = last.read_at - first.read_at;
    // 29 periods of 10 ms; generous bounds for a loaded 2-core CI machine.
    assert!(span >= Duration::from_millis(270), "{span:?}");
    assert!(span < Duration::from_millis(1500), "{span:?}");
    writer.join().unwrap();
}

struct AlwaysTimesOut;
impl Read for AlwaysTimesOut {
    fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
        std::thread::sleep(Duration::from_millis(5));
        Err(std::io::ErrorKind::TimedOut.into())
    }
}

struct Garbage;
impl Read for Garbage {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        buf.fill(0x3E);
        Ok(buf.len())
    }
}

#[test]
fn analytic_silent_port_times_out() {
    let opts = PortOptions {
        sample_timeout: Duration::from_millis(50),
    };
    let t0 = Instant::now();
    let mut port = Lm10Port::new(AlwaysTimesOut, &Config::default(), opts).unwrap();
    match port.read_sample() {
        Err(Lm10Error::Timeout { waited_ms }) => assert!(waited_ms >= 50),
        other => panic!("expected Timeout, got {other:?}"),
    }
    assert!(t0.elapsed() < Duration::from_secs(2));
}

#[test]
fn analytic_garbage_port_times_out() {
    let opts = PortOptions {
        sample_timeout: Duration::from_millis(30),
    };
    let mut port = Lm10Port::new(Garbage, &Config::default(), opts).unwrap();
    assert!(matches!(port.read_sample(), Err(Lm10Error::Timeout { .. })));
    assert!(port.stats().bytes_skipped > 0);
}

#[test]
fn analytic_end_of_stream_is_a_lost_port() {
    let cfg = Config::default();
    let sim = SimulatedLm10::new(&cfg, at_rest).unwrap();
    let stream = Lm10Stream::new(sim, Pacing::Unpaced, Some(5));
    let mut port = Lm10Port::new(stream, &cfg, PortOptions::default()).unwrap();
    for c in 0..5 {
        assert_eq!(port.read_sample().unwrap().sample.counter(), c);
    }
    assert!(matches!(
        port.read_sample(),
        Err(Lm10Error::Disconnected {
            kind: std::io::ErrorKind::UnexpectedEof
        })
    ));
}

#[test]
fn analytic_simulated_corruption_shows_in_statistics() {
    let cfg = Config::default();
    let sim = SimulatedLm10::new(&cfg, at_rest).unwrap();
    let stream = Lm10Stream::new(sim, Pacing::Unpaced, Some(100)).with_corruption_every(10);
    let mut port = Lm10Port::new(stream, &cfg, PortOptions::default()).unwrap();
    let mut n = 0;
    while port.read_sample().is_ok() {
        n += 1;
    }
    let st = port.stats();
    assert_eq!(n, 90);
    assert_eq!(st.checksum_failures, 10);
    assert_eq!(
        st.frames_missed, 9,
        "the 10th corrupt frame is the last one"
    );
}

#[test]
fn analytic_pps_reset_in_simulator() {
    let cfg = Config::default();
    let sim = SimulatedLm10::new(&cfg, at_rest)
        .unwrap()
        .with_pps_reset(true)
        .with_counter(17);
    let stream = Lm10Stream::new(sim, Pacing::Unpaced, Some(250));
    let mut port = Lm10Port::new(stream, &cfg, PortOptions::default()).unwrap();
    let counters: Vec<u8> = (0..250)
        .map(|_| port.read_sample().unwrap().sample.counter())
        .collect();
    assert_eq!(counters[99], 116);
    assert_eq!(counters[100], 0);
    assert_eq!(counters[200], 0);
    assert_eq!(port.stats().counter_resets, 2);
    assert_eq!(port.stats().counter_gaps, 0);
}

#[test]
fn analytic_open_missing_port_is_an_error() {
    let r = Lm10Port::open(
        "/dev/does-not-exist-mav",
        &Config::default(),
        Duration::from_millis(10),
        PortOptions::default(),
    );
    assert!(matches!(r, Err(Lm10Error::Open { .. })));
}

/// The real-port path: `Lm10Port::open` by device name (termios with 8E2 and a read timeout)
/// on the slave side of a pty.
#[test]
fn req_open_by_path_on_a_pty() {
    let (mut master, slave) = TTYPort::pair().expect("pty pair");
    let path = slave.name().expect("slave name");
    drop(slave); // reopen it by name below, as a user would
    master.set_timeout(Duration::from_secs(1)).unwrap();
    let cfg = Config::default();
    let mut port = Lm10Port::open(
        &path,
        &cfg,
        Duration::from_millis(50),
        PortOptions {
            sample_timeout: Duration::from_millis(300),
        },
    )
    .expect("open pty slave by path");
    let mut sim = SimulatedLm10::new(&cfg, at_rest).unwrap();
    let mut bytes = Vec::new();
    for _ in 0..20 {
        bytes.extend_from_slice(&sim.next_frame());
    }
    master.write_all(&bytes).unwrap();
    for c in 0..20u8 {
        assert_eq!(port.read_sample().unwrap().sample.counter(), c);
    }
    // Nothing more arrives: a timeout, not a hang.
    assert!(matches!(port.read_sample(), Err(Lm10Error::Timeout { .. })));
}

/// A `Read` that breaks its contract and returns more bytes than the buffer holds sliced
/// the transport's buffer out of bounds (a panic); its count is now clamped to the buffer.
#[test]
fn bad_input_reader_that_claims_more_than_the_buffer() {
    struct Liar(Vec<u8>);
    impl Read for Liar {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            let n = buf.len().min(self.0.len());
            buf[..n].copy_from_slice(&self.0[..n]);
            self.0.drain(..n);
            Ok(buf.len() + 100)
        }
    }
    let cfg = Config::default();
    let mut sim = SimulatedLm10::new(&cfg, at_rest).unwrap();
    let bytes: Vec<u8> = (0..40).flat_map(|_| sim.next_frame()).collect();
    let mut port = Lm10Port::new(Liar(bytes), &cfg, PortOptions::default()).unwrap();
    for counter in 0..3u8 {
        assert_eq!(port.read_sample().unwrap().sample.counter(), counter);
    }
}
