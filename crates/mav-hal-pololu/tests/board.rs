//! The simulated board, the write-only link, and a servo sweep through a real pty.
// Pulses compared exactly are exact binary values (clamp limits, half-µs multiples).
#![allow(clippy::float_cmp)]

use mav_hal_pololu::{
    Addressing, ChannelCalibration, Command, Direction, MiniSscCommand, MiniSscRange, MiniSscSpan,
    PololuCommand, PololuError, Protocol, ServoChannel, ServoLink, SimulatedBoard,
};
use serialport::{SerialPort, TTYPort};
use std::io::{Read, Write};
use std::time::Duration;

fn bytes_of(cmds: &[Command]) -> Vec<u8> {
    cmds.iter()
        .flat_map(|c| c.encode().unwrap().as_bytes().to_vec())
        .collect()
}

#[test]
fn val_pololu_forum_8_bit_pulse_arithmetic() {
    // Pololu's Jan on the Pololu forum (README, "Sources"): range 15 → 7.5 µs per 8-bit step; with
    // neutral 1500 µs position 0 → 540 µs, position 4 → 570 µs (2430 µs reversed).
    let mut b = SimulatedBoard::new(Protocol::Pololu);
    assert_eq!(b.pulse_us(0), None, "Pololu mode waits for a command");
    let cmds = [
        PololuCommand::SetPosition8 {
            servo: 0,
            position: 4,
        },
        PololuCommand::SetPosition8 {
            servo: 1,
            position: 0,
        },
        PololuCommand::SetParameters {
            servo: 2,
            on: true,
            reversed: true,
            range: 15,
        },
        PololuCommand::SetPosition8 {
            servo: 2,
            position: 4,
        },
        PololuCommand::SetPositionAbsolute {
            servo: 3,
            position: 2000,
        },
    ];
    let cmds: Vec<Command> = cmds.into_iter().map(Command::from).collect();
    b.feed(0.0, &bytes_of(&cmds));
    assert!(b.fatal().is_none());
    assert_eq!(b.pulse_us(0), Some(570.0));
    assert_eq!(b.pulse_us(1), Some(540.0));
    assert_eq!(b.pulse_us(2), Some(2430.0));
    assert_eq!(b.pulse_us(3), Some(1000.0));
}

#[test]
fn analytic_mini_ssc_board_spans_banks_and_power_up() {
    let mut b = SimulatedBoard::new(Protocol::MiniSsc).with_bank(1);
    // README, "Protocol facts": Mini SSC mode sets all servos to neutral at power-up.
    assert_eq!(b.pulse_us(5), Some(1500.0));
    let cmds: Vec<Command> = [
        MiniSscCommand::new(0x1A, 0xFE).unwrap(), // bank 1, wide, channel 2 → 2500 µs
        MiniSscCommand::new(0x13, 0x00).unwrap(), // bank 1, narrow, channel 3 → 1000 µs
        MiniSscCommand::new(0x02, 0x00).unwrap(), // bank 0: another board's
    ]
    .into_iter()
    .map(Command::from)
    .collect();
    b.feed(0.5, &bytes_of(&cmds));
    assert_eq!(b.pulse_us(2), Some(2500.0));
    assert_eq!(b.pulse_us(3), Some(1000.0));
    assert_eq!(b.history().len(), 2);
    assert_eq!(b.history()[0].t_s, 0.5);
}

#[test]
fn analytic_speed_ramps_at_50_us_per_s_per_unit() {
    let mut b = SimulatedBoard::new(Protocol::Pololu);
    let set = |p: u16| -> Command {
        PololuCommand::SetPositionAbsolute {
            servo: 0,
            position: p,
        }
        .into()
    };
    b.feed(0.0, &bytes_of(&[set(3000)]));
    b.feed(
        0.0,
        &bytes_of(&[
            PololuCommand::SetSpeed {
                servo: 0,
                speed: 10,
            }
            .into(),
            set(4000),
        ]),
    );
    // speed 10 → 500 µs/s (README, "Protocol facts"): 1500 → 2000 µs in 1 s.
    b.advance_to(0.5);
    assert!((b.pulse_us(0).unwrap() - 1750.0).abs() < 1e-9);
    b.advance_to(2.0);
    assert_eq!(b.pulse_us(0), Some(2000.0));
}

#[test]
fn analytic_fatal_state_and_bank_after_power_cycle() {
    let mut b = SimulatedBoard::new(Protocol::Pololu);
    b.feed(0.0, &[0x80, 0x02, 0x03]); // store bank 3
    assert_eq!(b.bank(), 0);
    b.feed(0.0, &[0x80, 0x01, 0x04, 0x00, 0x97, 0x38]); // data byte above 0x7F
    assert!(matches!(
        b.fatal(),
        Some(PololuError::UnexpectedByte { byte: 0x97, .. })
    ));
    b.feed(0.1, &[0x80, 0x01, 0x04, 0x18, 0x17, 0x38]);
    assert_eq!(b.pulse_us(0), None, "a fatal board ignores everything");
    b.power_cycle();
    assert_eq!(b.bank(), 3);
    b.feed(0.2, &[0x80, 0x01, 0x04, 0x18, 0x17, 0x38]); // servo 24 = bank 3, channel 0
    assert_eq!(b.pulse_us(0), Some(1500.0));
}

struct FailingWriter {
    fail: bool,
    written: Vec<u8>,
}
impl Write for FailingWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.fail {
            return Err(std::io::ErrorKind::BrokenPipe.into());
        }
        self.written.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn analytic_link_validates_first_and_goes_safe_on_loss() {
    let neutral: Command = MiniSscCommand::new(8, 127).unwrap().into();
    let mut link = ServoLink::new(
        FailingWriter {
            fail: false,
            written: Vec::new(),
        },
        &[neutral],
    )
    .unwrap();
    // Invalid commands never reach the wire, not even part of a batch.
    let bad: Command = PololuCommand::SetSpeed {
        servo: 0,
        speed: 200,
    }
    .into();
    let good: Command = MiniSscCommand::new(8, 10).unwrap().into();
    assert!(link.send_all(&[good, bad]).is_err());
    assert_eq!(link.bytes_written(), 0);
    link.send(&good).unwrap();
    assert_eq!(link.bytes_written(), 3);
    let w = link.release().unwrap();
    assert_eq!(w.written, [0xFF, 0x08, 10]);

    // A failing port: the error says the safe positions could not be sent, further sends
    // are refused, and a new port gets the safe positions first.
    let mut link = ServoLink::new(
        FailingWriter {
            fail: true,
            written: Vec::new(),
        },
        &[neutral],
    )
    .unwrap();
    assert!(matches!(
        link.send(&good),
        Err(PololuError::PortLost {
            kind: std::io::ErrorKind::BrokenPipe,
            safe_sent: "not sent"
        })
    ));
    assert!(link.is_lost());
    assert!(matches!(
        link.send(&good),
        Err(PololuError::PortLost { .. })
    ));
    link.reattach(FailingWriter {
        fail: false,
        written: Vec::new(),
    })
    .unwrap();
    link.send(&good).unwrap();
    let w = link.shutdown().unwrap();
    assert_eq!(
        w.written,
        [0xFF, 0x08, 127, 0xFF, 0x08, 10, 0xFF, 0x08, 127]
    );
}

/// A servo sweep written through a pty arrives byte-exact at the simulated board.
#[test]
fn req_pty_servo_sweep_arrives_byte_exact() {
    let (master, mut slave) = TTYPort::pair().expect("pty pair");
    slave.set_timeout(Duration::from_millis(500)).unwrap();
    let mut master = master;
    master.set_timeout(Duration::from_secs(1)).unwrap();

    // Horizontal tail on channel 0 (wide range), vertical tail on channel 1 (reversed).
    let ht = ServoChannel::new(
        0,
        Addressing::MiniSsc {
            bank: 0,
            range: MiniSscRange::Wide,
            span: MiniSscSpan::WIDE,
        },
        ChannelCalibration::new(1500.0, 700.0, Direction::Normal, 1100.0, 1900.0).unwrap(),
    )
    .unwrap();
    let vt = ServoChannel::new(
        1,
        Addressing::MiniSsc {
            bank: 0,
            range: MiniSscRange::Wide,
            span: MiniSscSpan::WIDE,
        },
        ChannelCalibration::new(1480.0, 650.0, Direction::Reversed, 1000.0, 2000.0).unwrap(),
    )
    .unwrap();
    let safe = [ht.command(0.0).unwrap().0, vt.command(0.0).unwrap().0];
    let mut link = ServoLink::new(master, &safe).unwrap();

    // Sweep −0.8 … +0.8 rad in 161 steps on both channels (beyond the HT's travel: clamped).
    let angles: Vec<f64> = (0..=160).map(|k| -0.8 + 0.01 * f64::from(k)).collect();
    let mut expected = Vec::new();
    let mut expected_pulses = Vec::new();
    for &a in &angles {
        for (ch, neutral, gain, sign, lo, hi) in [
            (0u8, 1500.0, 700.0, 1.0, 1100.0, 1900.0),
            (1u8, 1480.0, 650.0, -1.0, 1000.0, 2000.0),
        ] {
            // Independent arithmetic: clamp, then position = round((p − 500) / 2000 · 254).
            let p: f64 = (neutral + sign * gain * a).clamp(lo, hi);
            let pos = ((p - 500.0) / 2000.0 * 254.0).round() as u8;
            expected.extend_from_slice(&[0xFF, 8 + ch, pos]);
            expected_pulses.push((ch, 500.0 + f64::from(pos) / 254.0 * 2000.0));
        }
    }
    let reader = std::thread::spawn(move || {
        let mut got = Vec::new();
        let mut buf = [0u8; 64];
        loop {
            match slave.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => got.extend_from_slice(&buf[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => break,
                Err(_) => break,
            }
        }
        got
    });
    for &a in &angles {
        let cmds = [ht.command(a).unwrap().0, vt.command(a).unwrap().0];
        link.send_all(&cmds).unwrap();
    }
    let received = reader.join().unwrap();
    drop(link);

    let mut board = SimulatedBoard::new(Protocol::MiniSsc);
    for (k, chunk) in received.chunks(7).enumerate() {
        board.feed(k as f64 * 0.01, chunk);
    }
    assert_eq!(board.received(), &expected[..]);
    assert!(board.fatal().is_none());
    let pulses: Vec<(u8, f64)> = board
        .history()
        .iter()
        .map(|e| (e.channel, e.pulse_us.unwrap()))
        .collect();
    assert_eq!(pulses.len(), expected_pulses.len());
    for (g, w) in pulses.iter().zip(&expected_pulses) {
        assert_eq!(g.0, w.0);
        assert!((g.1 - w.1).abs() < 1e-9);
    }
    // Travel limits held: the HT never left 1100–1900 µs (± half a 7.87 µs step).
    assert!(
        pulses
            .iter()
            .filter(|p| p.0 == 0)
            .all(|p| p.1 >= 1100.0 - 4.0 && p.1 <= 1900.0 + 4.0)
    );
}

/// The real-port path: `ServoLink::open` by device name (8N1, 9600 baud) on a pty slave; the
/// master side reads what the board would receive.
#[test]
fn req_open_by_path_on_a_pty() {
    let (mut master, slave) = TTYPort::pair().expect("pty pair");
    let path = slave.name().expect("slave name");
    drop(slave);
    master.set_timeout(Duration::from_millis(300)).unwrap();
    let neutral: Command = MiniSscCommand::new(8, 127).unwrap().into();
    assert!(matches!(
        ServoLink::open(
            &path,
            Protocol::MiniSsc,
            19_200,
            Duration::from_millis(100),
            &[neutral]
        ),
        Err(PololuError::BaudOutOfRange { baud: 19_200, .. })
    ));
    assert!(matches!(
        ServoLink::open(
            &path,
            Protocol::Pololu,
            57_600,
            Duration::from_millis(100),
            &[]
        ),
        Err(PololuError::BaudOutOfRange { max: 40_000, .. })
    ));
    let mut link = ServoLink::open(
        &path,
        Protocol::MiniSsc,
        9600,
        Duration::from_millis(100),
        &[neutral],
    )
    .expect("open pty slave by path");
    link.send(&MiniSscCommand::new(9, 0).unwrap().into())
        .unwrap();
    link.go_safe().unwrap();
    let mut got = Vec::new();
    let mut buf = [0u8; 16];
    while got.len() < 6 {
        let n = master.read(&mut buf).expect("bytes from the link");
        got.extend_from_slice(&buf[..n]);
    }
    assert_eq!(got, [0xFF, 0x09, 0x00, 0xFF, 0x08, 0x7F]);
}
