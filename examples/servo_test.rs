//! The thesis's stand-alone servo board test (ch. 5 sec. 2, Figs 5.9–5.10): an input drives
//! the horizontal-tail (channel 0) and vertical-tail (channel 1) servos through the Pololu
//! board. The thesis used a joystick stick and scroll button through Simulink; here the input
//! is a sine or the keyboard, and the board is a real port or the simulated board.
//!
//! ```text
//! cargo run --example servo_test -- --simulate                    # sine, 3 s, then exits
//! cargo run --example servo_test -- --simulate --input keys       # w/s: HT, a/d: VT, 0: centre, q: quit (Enter after each)
//! cargo run --example servo_test -- --port /dev/ttyUSB1 --mode mini-ssc --seconds 20
//! cargo run --example servo_test -- --port /dev/ttyUSB1 --mode pololu --baud 38400
//! ```
//!
//! Options: `--port PATH` | `--simulate`, `--mode mini-ssc|pololu` (mini-ssc, the thesis's
//! choice), `--baud N` (9600 in Mini SSC II mode; 2000–40000 in Pololu mode, default 38400),
//! `--input sine|keys` (sine), `--seconds S` (default 3 when simulated, 0 = no limit on a
//! port), `--rate-hz N` command rate (50), `--amplitude RAD` sine amplitude (0.5, as the
//! thesis's HIL test), `--frequency HZ` sine frequency (0.5).
//!
//! Calibration (configuration, not measured servos): HT neutral 1500 µs, 700 µs/rad, travel
//! 1100–1900 µs; VT neutral 1500 µs, 700 µs/rad reversed, travel 1150–1850 µs (the HT and VT
//! collide on the thesis's airframe, so both are limited).

mod common;

use common::{Long, Short, outln};
use mav::hal_pololu::transport::MINI_SSC_BAUD;
use mav::hal_pololu::{
    Addressing, ChannelCalibration, Command, Direction, MiniSscRange, MiniSscSpan, PololuError,
    Protocol, ServoChannel, ServoLink, SimulatedBoard,
};
use std::io::{BufRead, Write};
use std::process::ExitCode;
use std::sync::mpsc;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, PartialEq)]
enum Input {
    Sine,
    Keys,
}

struct Args {
    port: Option<String>,
    simulate: bool,
    mode: Protocol,
    baud: Option<u32>,
    input: Input,
    seconds: Option<f64>,
    rate_hz: f64,
    amplitude_rad: f64,
    frequency_hz: f64,
}

const USAGE: &str = "usage: servo_test (--simulate | --port PATH) [--mode mini-ssc|pololu] [--baud N] \
                     [--input sine|keys] [--seconds S] [--rate-hz N] [--amplitude RAD] [--frequency HZ]";

fn parse_args() -> Args {
    common::parse_args(USAGE, |p| {
        let mut a = Args {
            port: None,
            simulate: false,
            mode: Protocol::MiniSsc,
            baud: None,
            input: Input::Sine,
            seconds: None,
            rate_hz: 50.0,
            amplitude_rad: 0.5,
            frequency_hz: 0.5,
        };
        while let Some(arg) = p.next()? {
            match arg {
                Long("simulate") => a.simulate = true,
                Long("port") => a.port = Some(common::value(p, "--port")?),
                Long("mode") => {
                    a.mode = match common::choice(p, "--mode", &["mini-ssc", "pololu"])? {
                        "mini-ssc" => Protocol::MiniSsc,
                        _ => Protocol::Pololu,
                    }
                }
                Long("input") => {
                    a.input = match common::choice(p, "--input", &["sine", "keys"])? {
                        "sine" => Input::Sine,
                        _ => Input::Keys,
                    }
                }
                Long("baud") => a.baud = Some(common::value(p, "--baud")?),
                Long("seconds") => a.seconds = Some(common::value(p, "--seconds")?),
                Long("rate-hz") => a.rate_hz = common::value(p, "--rate-hz")?,
                Long("amplitude") => a.amplitude_rad = common::value(p, "--amplitude")?,
                Long("frequency") => a.frequency_hz = common::value(p, "--frequency")?,
                Short('h') | Long("help") => common::help(USAGE),
                _ => return Err(arg.unexpected()),
            }
        }
        if a.simulate == a.port.is_some() {
            return Err("give exactly one of --simulate and --port".into());
        }
        if !(a.rate_hz.is_finite() && a.rate_hz > 0.0 && a.rate_hz <= 1000.0) {
            return Err(format!("--rate-hz must be in (0, 1000], got {}", a.rate_hz).into());
        }
        if a.seconds.is_some_and(|s| !(s.is_finite() && s >= 0.0)) {
            return Err("--seconds must be a non-negative number".into());
        }
        Ok(a)
    })
}

/// The simulated board as a byte sink, stamped with wall-clock time since the start.
struct BoardSink {
    board: SimulatedBoard,
    t0: Instant,
}

impl Write for BoardSink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.board.feed(self.t0.elapsed().as_secs_f64(), buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn channels(mode: Protocol) -> Result<[ServoChannel; 2], PololuError> {
    let addressing = match mode {
        Protocol::MiniSsc => Addressing::MiniSsc {
            bank: 0,
            range: MiniSscRange::Wide,
            span: MiniSscSpan::WIDE,
        },
        Protocol::Pololu => Addressing::Pololu { bank: 0 },
    };
    let ht = ChannelCalibration::new(1500.0, 700.0, Direction::Normal, 1100.0, 1900.0)?;
    let vt = ChannelCalibration::new(1500.0, 700.0, Direction::Reversed, 1150.0, 1850.0)?;
    Ok([
        ServoChannel::new(0, addressing, ht)?,
        ServoChannel::new(1, addressing, vt)?,
    ])
}

/// Keyboard lines on a thread, so the command loop never blocks on stdin.
fn spawn_keys() -> mpsc::Receiver<String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::stdin().lock().lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

fn run<W: Write>(
    link: &mut ServoLink<W>,
    chans: &[ServoChannel; 2],
    args: &Args,
    seconds: Option<f64>,
    mut report: impl FnMut(&ServoLink<W>) -> String,
) -> Result<(), PololuError> {
    let keys = (args.input == Input::Keys).then(spawn_keys);
    if keys.is_some() {
        outln!("keys: w/s = HT ±0.05 rad, a/d = VT ±0.05 rad, 0 = centre, q = quit (then Enter)");
    }
    let period = Duration::from_secs_f64(1.0 / args.rate_hz);
    let start = Instant::now();
    let mut next = start;
    let mut next_print = start;
    let mut ht_rad: f64 = 0.0;
    let mut vt_rad: f64 = 0.0;
    link.go_safe()?;
    loop {
        let t = start.elapsed().as_secs_f64();
        if seconds.is_some_and(|s| s > 0.0 && t >= s) {
            break;
        }
        match &keys {
            None => {
                let w = 2.0 * std::f64::consts::PI * args.frequency_hz;
                ht_rad = args.amplitude_rad * (w * t).sin();
                vt_rad = 0.6 * args.amplitude_rad * (0.5 * w * t).sin();
            }
            Some(rx) => {
                while let Ok(line) = rx.try_recv() {
                    for c in line.chars() {
                        match c {
                            'w' => ht_rad += 0.05,
                            's' => ht_rad -= 0.05,
                            'd' => vt_rad += 0.05,
                            'a' => vt_rad -= 0.05,
                            '0' => (ht_rad, vt_rad) = (0.0, 0.0),
                            'q' => return Ok(()),
                            _ => {}
                        }
                    }
                }
            }
        }
        let (ht_cmd, ht_p) = chans[0].command(ht_rad)?;
        let (vt_cmd, vt_p) = chans[1].command(vt_rad)?;
        link.send_all(&[ht_cmd, vt_cmd])?;
        if Instant::now() >= next_print {
            outln!(
                "{t:6.2} s  HT {ht_rad:+.3} rad → {:7.1} µs{}  VT {vt_rad:+.3} rad → {:7.1} µs{}  {}",
                ht_p.pulse.get(),
                if ht_p.saturated {
                    " (limit)"
                } else {
                    "        "
                },
                vt_p.pulse.get(),
                if vt_p.saturated {
                    " (limit)"
                } else {
                    "        "
                },
                report(link)
            );
            next_print += Duration::from_millis(200);
        }
        next += period;
        if let Some(wait) = next.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = parse_args();
    let chans = match channels(args.mode) {
        Ok(c) => c,
        Err(e) => return common::exit_status(Err(e)),
    };
    let safe: Vec<Command> = chans
        .iter()
        .filter_map(|c| c.command(0.0).ok())
        .map(|(c, _)| c)
        .collect();
    let result = if args.simulate {
        let sink = BoardSink {
            board: SimulatedBoard::new(args.mode),
            t0: Instant::now(),
        };
        ServoLink::new(sink, &safe).and_then(|mut link| {
            let seconds = Some(args.seconds.unwrap_or(3.0));
            run(&mut link, &chans, &args, seconds, |l| match l.get_ref() {
                Some(sink) => {
                    let f = |c: u8| {
                        sink.board
                            .pulse_us(c)
                            .map_or("off".to_owned(), |p| format!("{p:.1}"))
                    };
                    format!("board outputs {} / {} µs", f(0), f(1))
                }
                None => "board lost".to_owned(),
            })?;
            let sink = link.shutdown()?;
            let b = &sink.board;
            let pulse = |ch: u8| {
                b.pulse_us(ch)
                    .map_or("off".to_owned(), |us| format!("{us:.1} µs"))
            };
            let fatal = b.fatal().map_or("none".to_owned(), |e| format!("\"{e}\""));
            outln!(
                "simulated board: {} bytes, {} commands, {} pulse changes, fatal error: {fatal}; \
                 outputs now HT {}, VT {}",
                b.received().len(),
                b.commands().len(),
                b.history().len(),
                pulse(0),
                pulse(1)
            );
            Ok(())
        })
    } else {
        let baud = args.baud.unwrap_or(match args.mode {
            Protocol::MiniSsc => MINI_SSC_BAUD,
            Protocol::Pololu => 38_400,
        });
        let path = args.port.clone().unwrap_or_default();
        ServoLink::open(&path, args.mode, baud, Duration::from_millis(200), &safe).and_then(
            |mut link| {
                run(&mut link, &chans, &args, args.seconds, |l| {
                    format!("{} bytes sent", l.bytes_written())
                })?;
                link.shutdown().map(|_| ())
            },
        )
    };
    common::exit_status(result)
}
