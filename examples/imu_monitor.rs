//! LandMark 10 monitor: prints angular rates, specific force, tilt (pitch and roll from the
//! accelerometer, `mav_estimation::tilt::roll_pitch_rad`, thesis eqs 5.1–5.4 in the atan2
//! form) and link statistics, from a real serial port or from the simulated IMU.
//!
//! ```text
//! cargo run --example imu_monitor -- --simulate                 # 3 s, then exits
//! cargo run --example imu_monitor -- --simulate --seconds 10 --corrupt-every 25
//! cargo run --example imu_monitor -- --port /dev/ttyUSB0 --baud 115200 --parity even --stop-bits 2
//! ```
//!
//! Options (all inferred protocol facts are options; defaults as in the crate README):
//! `--port PATH` | `--simulate`, `--seconds S` (simulate: default 3; port: default 0 = until
//! Ctrl-C), `--baud N` (115200), `--parity none|even|odd` (even), `--stop-bits 1|2` (2),
//! `--start-byte 0xNN` (0x3E), `--big-endian`, `--gyro-lsb DPS` (0.01), `--accel-lsb G`
//! (0.001), `--accel-sign thesis|specific-force` (thesis: the raw counts are −f, +1000 on z
//! level and at rest, as thesis eq 5.1; specific-force: they are f), `--print-hz N` (5),
//! `--corrupt-every N` (simulate only: flip a bit in every N-th frame, default 0 = never).
//!
//! The accelerations printed are the specific force in body axes (x forward, y right,
//! z down): level and at rest they read `[0, 0, −9.81]` m/s².

mod common;

use common::{Long, Short, outln};
use mav::estimation::tilt::roll_pitch_rad;
use mav::hal_landmark10::simulator::{Lm10Stream, Pacing};
use mav::hal_landmark10::{
    AccelSign, ByteOrder, Config, Lm10Error, Lm10Port, Motion, Parity, PortOptions, SimulatedLm10,
    StopBits,
};
use std::io::Read;
use std::process::ExitCode;
use std::time::{Duration, Instant};

struct Args {
    port: Option<String>,
    simulate: bool,
    seconds: Option<f64>,
    print_hz: f64,
    corrupt_every: u64,
    config: Config,
}

const USAGE: &str = "usage: imu_monitor (--simulate | --port PATH) [--seconds S] [--baud N] \
     [--parity none|even|odd] [--stop-bits 1|2] [--start-byte 0xNN] [--big-endian] \
     [--gyro-lsb DPS] [--accel-lsb G] [--accel-sign thesis|specific-force] [--print-hz N] \
     [--corrupt-every N]";

/// A byte given in decimal or as `0xNN`.
fn byte(p: &mut common::Parser, option: &str) -> Result<u8, lexopt::Error> {
    let s: String = common::value(p, option)?;
    let r = match s.strip_prefix("0x").or_else(|| s.strip_prefix("0X")) {
        Some(hex) => u8::from_str_radix(hex, 16),
        None => s.parse(),
    };
    r.map_err(|e| format!("{option} \"{s}\": {e} (a byte: 0 to 255, or 0x00 to 0xFF)").into())
}

fn parse_args() -> Args {
    common::parse_args(USAGE, |p| {
        let mut a = Args {
            port: None,
            simulate: false,
            seconds: None,
            print_hz: 5.0,
            corrupt_every: 0,
            config: Config::default(),
        };
        while let Some(arg) = p.next()? {
            match arg {
                Long("simulate") => a.simulate = true,
                Long("port") => a.port = Some(common::value(p, "--port")?),
                Long("seconds") => a.seconds = Some(common::value(p, "--seconds")?),
                Long("baud") => a.config.serial.baud = common::value(p, "--baud")?,
                Long("parity") => {
                    a.config.serial.parity =
                        match common::choice(p, "--parity", &["none", "even", "odd"])? {
                            "none" => Parity::None,
                            "even" => Parity::Even,
                            _ => Parity::Odd,
                        }
                }
                Long("stop-bits") => {
                    a.config.serial.stop_bits = match common::choice(p, "--stop-bits", &["1", "2"])?
                    {
                        "1" => StopBits::One,
                        _ => StopBits::Two,
                    }
                }
                Long("start-byte") => a.config.start_byte = byte(p, "--start-byte")?,
                Long("big-endian") => a.config.byte_order = ByteOrder::BigEndian,
                Long("gyro-lsb") => a.config.gyro_lsb_dps = common::value(p, "--gyro-lsb")?,
                Long("accel-lsb") => a.config.accel_lsb_g = common::value(p, "--accel-lsb")?,
                Long("accel-sign") => {
                    a.config.accel_sign =
                        match common::choice(p, "--accel-sign", &["thesis", "specific-force"])? {
                            "thesis" => AccelSign::NegatedSpecificForce,
                            _ => AccelSign::SpecificForce,
                        }
                }
                Long("print-hz") => a.print_hz = common::positive(p, "--print-hz")?,
                Long("corrupt-every") => a.corrupt_every = common::value(p, "--corrupt-every")?,
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        if a.simulate == a.port.is_some() {
            return Err("give exactly one of --simulate and --port".into());
        }
        if a.seconds.is_some_and(|s| !(s.is_finite() && s >= 0.0)) {
            return Err("--seconds must be a non-negative number".into());
        }
        Ok(a)
    })
}

/// A slow pitch oscillation θ(t) = 0.5 sin(0.5 t) rad with some roll, as the IMU would sense
/// it with no acceleration of its own: the specific force `f = C_bn (0 − g_ned)` with
/// g = 9.81, i.e. minus the thesis's eq 5.1 reading.
fn pitching(t: f64) -> Motion {
    let theta = 0.5 * (0.5 * t).sin();
    let q = 0.25 * (0.5 * t).cos();
    let phi: f64 = 0.1;
    let g: f64 = 9.81;
    Motion {
        rate_body_rps: [0.0, q, 0.0],
        accel_body_mps2: [
            g * theta.sin(),
            -g * phi.sin() * theta.cos(),
            -g * phi.cos() * theta.cos(),
        ],
        temperature_c: 25.0 + 0.02 * t,
    }
}

fn monitor<P: Read>(
    mut port: Lm10Port<P>,
    seconds: Option<f64>,
    print_hz: f64,
) -> Result<(), Lm10Error> {
    let start = Instant::now();
    let end = seconds.filter(|&s| s > 0.0).map(Duration::from_secs_f64);
    let print_every = Duration::from_secs_f64(1.0 / print_hz);
    let mut next_print = start;
    let mut frames_at_print = 0u64;
    let mut last_print = start;
    outln!(
        "{:>6} {:>4} | {:>24} | {:>24} | {:>13} | {:>6} {:>6} {:>4} {:>5} {:>4} {:>4}",
        "t s",
        "cnt",
        "rate deg/s (x y z)",
        "accel m/s^2 (x y z)",
        "pitch roll °",
        "Hz",
        "frames",
        "csum",
        "skip",
        "gap",
        "rst"
    );
    loop {
        if end.is_some_and(|e| start.elapsed() >= e) {
            break;
        }
        let rx = match port.read_sample() {
            Ok(rx) => rx,
            Err(Lm10Error::Disconnected { .. }) if seconds.is_some() => break,
            Err(e) => return Err(e),
        };
        let now = rx.read_at;
        if now >= next_print {
            let s = rx.sample;
            let st = port.stats();
            let dt = now.duration_since(last_print).as_secs_f64();
            let hz = if dt > 0.0 {
                (st.frames - frames_at_print) as f64 / dt
            } else {
                0.0
            };
            let (roll_rad, pitch_rad) = roll_pitch_rad(&s.accel_body_mps2.into());
            let r = s.rate_body_rps.map(f64::to_degrees);
            let a = s.accel_body_mps2;
            outln!(
                "{:6.2} {:4} | {:7.2} {:7.2} {:7.2}  | {:7.3} {:7.3} {:7.3}  | {:6.1} {:6.1} | {:6.1} {:6} {:4} {:5} {:4} {:4}",
                now.duration_since(start).as_secs_f64(),
                s.counter(),
                r[0],
                r[1],
                r[2],
                a[0],
                a[1],
                a[2],
                pitch_rad.to_degrees(),
                roll_rad.to_degrees(),
                hz,
                st.frames,
                st.checksum_failures,
                st.bytes_skipped,
                st.counter_gaps,
                st.counter_resets
            );
            frames_at_print = st.frames;
            last_print = now;
            next_print += print_every;
        }
    }
    let st = port.stats();
    outln!("link statistics: {st}");
    Ok(())
}

fn main() -> ExitCode {
    let args = parse_args();
    let result = if args.simulate {
        let seconds = args.seconds.unwrap_or(3.0);
        let frames = (seconds * 100.0).ceil() as u64;
        SimulatedLm10::new(&args.config, pitching)
            .map(|sim| {
                Lm10Stream::new(sim, Pacing::RealTime, Some(frames))
                    .with_corruption_every(args.corrupt_every)
            })
            .and_then(|stream| Lm10Port::new(stream, &args.config, PortOptions::default()))
            .and_then(|port| monitor(port, Some(seconds), args.print_hz))
    } else {
        let path = args.port.clone().unwrap_or_default();
        Lm10Port::open(
            &path,
            &args.config,
            Duration::from_millis(100),
            PortOptions::default(),
        )
        .and_then(|port| monitor(port, args.seconds, args.print_hz))
    };
    common::exit_status(result)
}
