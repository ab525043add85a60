//! The flight-log format: records round-trip, and a corrupt or hostile file is an error
//! naming the record, never a panic or an unbounded allocation.

use mav_fcs::GnssFix;
use mav_hil::log::{LogError, LogReader, LogWriter, Record, StepRecord};
use proptest::prelude::*;

fn sample_log() -> (Vec<Record>, Vec<u8>) {
    let records = vec![
        Record::Config("rate_hz = 100.0\n".into()),
        Record::Step(StepRecord {
            t_s: 0.01,
            imu_bytes: (0..18).collect(),
            baro_altitude_m: Some(100.25),
            airspeed_mps: None,
            gnss: Some(GnssFix {
                t_s: -0.19,
                position_ned_m: [1.0, -2.0, -100.0],
                velocity_ned_mps: [15.0, 0.1, -1.0],
            }),
            rearm: true,
        }),
        Record::Sent {
            t_s: 0.01,
            bytes: vec![0xFF, 0, 127, 0xFF, 1, 127],
        },
        Record::Event {
            t_s: 0.02,
            text: "t = 0.020 s: ENGAGED -> FAILSAFE (IMU silent for 30 ms)".into(),
        },
        Record::Step(StepRecord::default()),
        Record::Align {
            t_s: 0.0,
            attitude_rad: [0.01, 0.2, -3.1],
            gyro_bias_rps: [0.02, -0.02, 0.02],
        },
        Record::Summary("done".into()),
    ];
    let mut w = LogWriter::new(Vec::new()).unwrap();
    for r in &records {
        w.write(r).unwrap();
    }
    (records, w.finish().unwrap())
}

#[test]
fn req_every_record_kind_round_trips() {
    let (records, bytes) = sample_log();
    let back: Vec<Record> = LogReader::new(&bytes[..])
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(back, records);
    assert_eq!(&bytes[..6], b"MAVLOG");
}

#[test]
fn bad_input_not_a_log_and_other_versions() {
    match LogReader::new(&b"PNG\x0d\x0a\x1a\x0a....."[..]) {
        Err(e @ LogError::NotALog { .. }) => assert!(e.to_string().contains("MAVLOG"), "{e}"),
        other => panic!("{other:?}"),
    }
    let mut v = b"MAVLOG".to_vec();
    v.extend_from_slice(&7u16.to_le_bytes());
    v.extend_from_slice(&0u16.to_le_bytes());
    assert!(matches!(
        LogReader::new(&v[..]),
        Err(LogError::Version { found: 7 })
    ));
}

#[test]
fn bad_input_truncated_oversized_and_unknown_records() {
    let (_, bytes) = sample_log();
    // cut inside the second record: an I/O error (unexpected end), after the first record
    let cut = &bytes[..40];
    let out: Vec<_> = LogReader::new(cut).unwrap().collect();
    assert!(out[0].is_ok());
    assert!(matches!(out.last(), Some(Err(LogError::Io(_)))), "{out:?}");
    // a record claiming a 4 GB payload: refused before allocating
    let mut huge = bytes[..10].to_vec();
    huge.push(1);
    huge.extend_from_slice(&u32::MAX.to_le_bytes());
    let e = LogReader::new(&huge[..])
        .unwrap()
        .next()
        .unwrap()
        .unwrap_err();
    assert!(
        matches!(
            e,
            LogError::BadRecord {
                offset: 10,
                kind: 1,
                ..
            }
        ),
        "{e}"
    );
    // an unknown kind
    let mut odd = bytes[..10].to_vec();
    odd.push(9);
    odd.extend_from_slice(&0u32.to_le_bytes());
    let e = LogReader::new(&odd[..])
        .unwrap()
        .next()
        .unwrap()
        .unwrap_err();
    assert!(e.to_string().contains("unknown record kind"), "{e}");
    // a step whose byte count runs past its payload
    let mut short = bytes[..10].to_vec();
    short.push(1);
    short.extend_from_slice(&11u32.to_le_bytes());
    short.extend_from_slice(&0.5f64.to_le_bytes());
    short.push(0);
    short.extend_from_slice(&500u16.to_le_bytes());
    let e = LogReader::new(&short[..])
        .unwrap()
        .next()
        .unwrap()
        .unwrap_err();
    assert!(e.to_string().contains("shorter than its fields"), "{e}");
}

#[test]
fn bad_input_a_step_too_long_for_the_format_is_refused_by_the_writer() {
    let mut w = LogWriter::new(Vec::new()).unwrap();
    let s = StepRecord {
        imu_bytes: vec![0; 70_000],
        ..Default::default()
    };
    match w.write_step(&s) {
        Err(LogError::TooLong { len, max, .. }) => assert_eq!((len, max), (70_000, 65_535)),
        other => panic!("{other:?}"),
    }
}

proptest! {
    /// Any bytes after a valid header: records or an error, never a panic, and the reader
    /// stops after the first error.
    #[test]
    fn prop_arbitrary_bytes_never_panic(tail in proptest::collection::vec(any::<u8>(), 0..600)) {
        let mut bytes = sample_log().1[..10].to_vec();
        bytes.extend_from_slice(&tail);
        let mut errors = 0;
        for r in LogReader::new(&bytes[..]).unwrap() {
            if r.is_err() {
                errors += 1;
            }
        }
        prop_assert!(errors <= 1);
    }
}

/// The writer checked the IMU and servo byte counts against `u16::MAX` only, so a step of
/// 65 535 IMU bytes (payload 65 618 bytes with all its optional fields) or 65 535 servo
/// bytes (65 545) was written, and the reader, which accepts payloads up to `MAX_PAYLOAD`
/// (65 536), refused the log at that record. Texts were held to `MAX_PAYLOAD - 8` bytes
/// whether or not their record has a time, so a configuration the reader accepts could not be
/// written again. Now every record the writer accepts reads back, up to the byte: found while
/// writing the `flight_log` fuzz target (it re-writes every record it reads).
#[test]
fn regress_writer_wrote_records_the_reader_refuses() {
    use mav_hil::log::MAX_PAYLOAD;
    let max = MAX_PAYLOAD as usize;
    let fix = Some(GnssFix {
        t_s: 1.0,
        position_ned_m: [1.0, 2.0, 3.0],
        velocity_ned_mps: [4.0, 5.0, 6.0],
    });
    // t, mask, baro, airspeed, GNSS (7 numbers), IMU count: 8 + 1 + 8 + 8 + 56 + 2 bytes
    let step_fields = 83;
    let step = |imu: usize| {
        Record::Step(StepRecord {
            t_s: 0.5,
            imu_bytes: vec![0x3E; imu],
            baro_altitude_m: Some(10.0),
            airspeed_mps: Some(12.0),
            gnss: fix,
            rearm: true,
        })
    };
    let sent = |n: usize| Record::Sent {
        t_s: 0.5,
        bytes: vec![0xFF; n],
    };
    let text = |n: usize| "x".repeat(n);
    let fits = [
        step(max - step_fields),
        sent(max - 10),
        Record::Config(text(max)),
        Record::Summary(text(max)),
        Record::Event {
            t_s: 0.5,
            text: text(max - 8),
        },
    ];
    let too_long = [
        (step(max - step_fields + 1), max + 1),
        (step(u16::MAX as usize), step_fields + u16::MAX as usize),
        (sent(max - 9), max + 1),
        (sent(u16::MAX as usize), 10 + u16::MAX as usize),
        (Record::Config(text(max + 1)), max + 1),
        (
            Record::Event {
                t_s: 0.5,
                text: text(max - 7),
            },
            max - 7,
        ),
    ];
    let mut w = LogWriter::new(Vec::new()).unwrap();
    for r in &fits {
        w.write(r).unwrap();
    }
    for (r, len) in &too_long {
        match w.write(r) {
            Err(LogError::TooLong { len: got, .. }) => assert_eq!(got, *len),
            other => panic!("{other:?}"),
        }
    }
    let bytes = w.finish().unwrap();
    let back: Vec<Record> = LogReader::new(&bytes[..])
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(back, fits);
}
