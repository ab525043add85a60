//! Writes the seed inputs of the fuzz targets into `fuzz/corpus/<target>/seed-*`, every one
//! made by the crates' own encoders (the LandMark 10 `Encoder`, the Pololu `Command`s, the
//! flight log's `LogWriter`) or copied from the repository (the thesis vehicle TOML).
//!
//! ```text
//! cargo run --manifest-path fuzz/seeds/Cargo.toml --target-dir fuzz/target/seeds
//! ```
//! `linear_analysis` takes structured input (`arbitrary`) and starts from an empty corpus.

use std::fs;
use std::path::{Path, PathBuf};

use mav_fcs::GnssFix;
use mav_hal_landmark10::{ByteOrder, Config, Encoder, Motion};
use mav_hal_pololu::{Command, MiniSscCommand, MiniSscRange, PololuCommand};
use mav_hil::log::{LogWriter, Record, StepRecord};

fn corpus(target: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../corpus")
        .join(target);
    fs::create_dir_all(&dir).expect("create the corpus directory");
    dir
}

fn write(target: &str, name: &str, bytes: &[u8]) {
    let path = corpus(target).join(format!("seed-{name}"));
    fs::write(&path, bytes).expect("write a seed");
    println!("{} ({} bytes)", path.display(), bytes.len());
}

/// `n` frames at rest and level, counters from `counter0`, with the given configuration.
fn frames(cfg: &Config, counter0: u8, n: u8) -> Vec<u8> {
    let enc = Encoder::new(cfg).expect("a valid configuration");
    let mut out = Vec::new();
    for k in 0..n {
        let motion = Motion {
            rate_body_rps: [0.01 * f64::from(k), -0.2, 0.5],
            accel_body_mps2: [0.3, -0.1, -9.80665],
            temperature_c: 25.0,
        };
        let raw = enc.raw(&motion, counter0.wrapping_add(k), 0x40);
        out.extend_from_slice(&enc.encode(&raw));
    }
    out
}

fn landmark10() {
    const T: &str = "landmark10_decoder";
    let cfg = Config::default();
    // [configuration byte, split byte, stream]: 0 = the default configuration
    let mut clean = vec![0, 40];
    clean.extend(frames(&cfg, 0, 4));
    write(T, "four-frames", &clean);

    let mut noisy = vec![0, 7, 0x3E, 0x00, 0x3E, 0x11];
    noisy.extend(frames(&cfg, 250, 3));
    let mut bad = frames(&cfg, 253, 1);
    bad[9] ^= 0x20; // a checksum failure while locked
    noisy.extend(bad);
    noisy.extend(frames(&cfg, 0, 3)); // a counter reset
    noisy.extend(&frames(&cfg, 9, 1)[1..]); // a dropped start byte
    noisy.extend(frames(&cfg, 11, 2)); // a gap
    write(T, "glitches", &noisy);

    // configuration byte 3: the stream's first byte is the start byte, big-endian
    let other = Config {
        start_byte: 0x2A,
        byte_order: ByteOrder::BigEndian,
        ..Config::default()
    };
    let mut big = vec![3, 18];
    big.extend(frames(&other, 62, 3)); // counter 62 = 0x3E, the default start byte
    write(T, "big-endian-start-2a", &big);
}

fn pololu() {
    const T: &str = "pololu_board";
    // [mode (bit 0: Pololu mode, bit 1: power-cycle after a fatal error), bank, chunking]
    let mut mini = vec![0, 0, 7];
    for (servo, position) in [
        (0, 127),
        (1, 254),
        (2, 0),
        (8, 0),
        (9, 254),
        (15, 100),
        (16, 5),
    ] {
        mini.extend(MiniSscCommand::new(servo, position).unwrap().encode());
    }
    let c = MiniSscCommand::for_channel(0, 7, MiniSscRange::Wide, 200).unwrap();
    mini.extend(c.encode());
    write(T, "mini-ssc", &mini);

    let mut revive = vec![2, 1, 3];
    revive.extend(MiniSscCommand::new(16, 10).unwrap().encode());
    revive.extend([0xFF, 0x03, 0xFF, 0x03, 0x80]); // a sync inside a command: fatal
    revive.extend(MiniSscCommand::new(17, 240).unwrap().encode());
    write(T, "mini-ssc-fatal-and-power-cycle", &revive);

    let cmds = [
        PololuCommand::SetParameters {
            servo: 0,
            on: true,
            reversed: true,
            range: 31,
        },
        PololuCommand::SetSpeed {
            servo: 0,
            speed: 10,
        },
        PololuCommand::SetPosition7 {
            servo: 0,
            position: 127,
        },
        PololuCommand::SetPosition8 {
            servo: 1,
            position: 255,
        },
        PololuCommand::SetPositionAbsolute {
            servo: 2,
            position: 5500,
        },
        PololuCommand::SetNeutral {
            servo: 3,
            position: 500,
        },
        PololuCommand::SetBank { bank: 1 },
        PololuCommand::QueryBank,
        PololuCommand::SetPosition7 {
            servo: 9,
            position: 0,
        },
    ];
    let mut pol = vec![1, 0, 11];
    for c in cmds {
        pol.extend_from_slice(Command::from(c).encode().unwrap().as_bytes());
    }
    write(T, "pololu-mode", &pol);
}

fn flight_log() {
    const T: &str = "flight_log";
    let imu = frames(&Config::default(), 0, 1);
    let mut servo = Vec::new();
    for (s, p) in [(0, 127), (1, 130), (2, 90)] {
        servo.extend(MiniSscCommand::new(s, p).unwrap().encode());
    }
    let records = [
        Record::Config("rate_hz = 100.0\n[limits]\nthrust_n = [0.5, 6.0]\n".into()),
        Record::Step(StepRecord {
            t_s: 0.01,
            imu_bytes: imu.clone(),
            baro_altitude_m: Some(100.25),
            airspeed_mps: Some(11.5),
            gnss: Some(GnssFix {
                t_s: -0.19,
                position_ned_m: [1.0, -2.0, -100.0],
                velocity_ned_mps: [15.0, 0.1, -1.0],
            }),
            rearm: false,
        }),
        Record::Sent {
            t_s: 0.01,
            bytes: servo,
        },
        Record::Step(StepRecord {
            t_s: 0.02,
            imu_bytes: imu[..7].to_vec(),
            rearm: true,
            ..StepRecord::default()
        }),
        Record::Event {
            t_s: 0.02,
            text: "t = 0.020 s: ENGAGED -> FAILSAFE (IMU silent for 30 ms)".into(),
        },
        Record::Summary("1 step, 1 failsafe".into()),
    ];
    let mut w = LogWriter::new(Vec::new()).unwrap();
    for r in &records {
        w.write(r).unwrap();
    }
    let bytes = w.finish().unwrap();
    write(T, "every-kind", &bytes);
    write(T, "truncated", &bytes[..bytes.len() - 5]);
}

fn vehicle_toml() {
    let preset =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../crates/mav-aero/data/thesis_mav.toml");
    let text = fs::read(&preset).expect("the thesis vehicle preset");
    write("vehicle_toml", "thesis-vehicle", &text);
}

fn main() {
    landmark10();
    pololu();
    flight_log();
    vehicle_toml();
}
