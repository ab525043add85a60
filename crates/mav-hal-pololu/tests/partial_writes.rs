//! A write that fails part-way through a command: the link finishes the cut command before
//! the safe positions (a start byte inside a command is a malformed stream, the board's fatal
//! state), reports truthfully whether the safe positions reached the wire, and the simulated
//! board fed the wire's bytes holds them.
// Pulses compared exactly are exact binary values (1500 µs = 500 + 127/254 · 2000).
#![allow(clippy::float_cmp)]

use mav_hal_pololu::{
    Command, MiniSscCommand, PololuCommand, PololuError, Protocol, ServoLink, SimulatedBoard,
};
use std::cell::RefCell;
use std::io::{ErrorKind, Write};
use std::rc::Rc;

/// A port whose bytes land on a shared wire. A write that would cross `fail_at` stops there
/// (a short write), and the next one fails once with `TimedOut`; from `dead_at` on every
/// write fails.
struct Port {
    wire: Rc<RefCell<Vec<u8>>>,
    fail_at: Option<usize>,
    dead_at: Option<usize>,
}

impl Port {
    fn new(wire: &Rc<RefCell<Vec<u8>>>, fail_at: Option<usize>, dead_at: Option<usize>) -> Self {
        Self {
            wire: Rc::clone(wire),
            fail_at,
            dead_at,
        }
    }
}

impl Write for Port {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut wire = self.wire.borrow_mut();
        let at = wire.len();
        let limit = match (self.fail_at, self.dead_at) {
            (Some(f), Some(d)) => f.min(d),
            (Some(x), None) | (None, Some(x)) => x,
            (None, None) => usize::MAX,
        };
        if at >= limit {
            if self.fail_at == Some(at) {
                self.fail_at = None; // once
            }
            return Err(ErrorKind::TimedOut.into());
        }
        let n = buf.len().min(limit - at);
        wire.extend_from_slice(&buf[..n]);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn mini(servo: u8, pos: u8) -> Command {
    MiniSscCommand::new(servo, pos).unwrap().into()
}

fn bytes(cmds: &[Command]) -> Vec<u8> {
    cmds.iter()
        .flat_map(|c| c.encode().unwrap().as_bytes().to_vec())
        .collect()
}

fn board_after(mode: Protocol, wire: &[u8]) -> SimulatedBoard {
    let mut b = SimulatedBoard::new(mode);
    b.feed(0.0, wire);
    b
}

/// The case that went wrong: `FF 08 9A` sent, then `FF 08 C0` times out after its 2 first
/// bytes. The old link wrote the safe `FF 08 7F` straight after `FF 08`, said "sent", and the
/// board went fatal holding 1712.6 µs (position 0x9A) instead of the safe 1500 µs.
#[test]
fn bad_input_partial_write_resynchronises_the_board() {
    let wire = Rc::new(RefCell::new(Vec::new()));
    let mut link = ServoLink::new(Port::new(&wire, Some(5), None), &[mini(8, 0x7F)]).unwrap();
    link.send(&mini(8, 0x9A)).unwrap();
    let e = link.send(&mini(8, 0xC0)).unwrap_err();
    assert_eq!(
        e,
        PololuError::PortLost {
            kind: ErrorKind::TimedOut,
            safe_sent: "sent"
        }
    );
    assert_eq!(
        e.to_string(),
        "servo port lost (timed out); safe positions sent"
    );
    let wire = wire.borrow().clone();
    assert_eq!(
        wire,
        [0xFF, 0x08, 0x9A, 0xFF, 0x08, 0xC0, 0xFF, 0x08, 0x7F],
        "the cut command is finished before the safe positions"
    );
    assert_eq!(link.bytes_written(), 9);
    let board = board_after(Protocol::MiniSsc, &wire);
    assert!(board.fatal().is_none(), "{:?}", board.fatal());
    assert_eq!(board.pulse_us(0), Some(1500.0));
}

/// A batch cut at every byte, in both protocols, with the port back after one timeout: the
/// safe positions are sent and the board holds them.
#[test]
fn bad_input_batch_cut_at_every_byte() {
    // (mode, batch, safe positions, pulses they hold on channels 0 and 1)
    type Case = (Protocol, Vec<Command>, Vec<Command>, [f64; 2]);
    let cases: [Case; 2] = [
        (
            Protocol::MiniSsc,
            vec![mini(8, 0x10), mini(9, 0xF0), mini(8, 0x40)],
            vec![mini(8, 0x7F), mini(9, 0x7F)],
            [1500.0, 1500.0],
        ),
        (
            Protocol::Pololu,
            vec![
                PololuCommand::SetSpeed { servo: 0, speed: 0 }.into(), // 5 bytes
                PololuCommand::SetPositionAbsolute {
                    servo: 0,
                    position: 4000,
                }
                .into(), // 6 bytes
                PololuCommand::SetPosition7 {
                    servo: 1,
                    position: 10,
                }
                .into(), // 5 bytes
            ],
            vec![
                PololuCommand::SetPositionAbsolute {
                    servo: 0,
                    position: 3000,
                }
                .into(),
                PololuCommand::SetPositionAbsolute {
                    servo: 1,
                    position: 2900,
                }
                .into(),
            ],
            [1500.0, 1450.0], // half-µs units / 2
        ),
    ];
    for (mode, batch, safe, held) in cases {
        let n = bytes(&batch).len();
        for cut in 0..n {
            let wire = Rc::new(RefCell::new(Vec::new()));
            let mut link = ServoLink::new(Port::new(&wire, Some(cut), None), &safe).unwrap();
            assert_eq!(
                link.send_all(&batch),
                Err(PololuError::PortLost {
                    kind: ErrorKind::TimedOut,
                    safe_sent: "sent"
                }),
                "{mode:?} cut at {cut}"
            );
            let board = board_after(mode, &wire.borrow());
            assert!(board.fatal().is_none(), "{mode:?} cut at {cut}");
            assert_eq!(
                [board.pulse_us(0), board.pulse_us(1)],
                held.map(Some),
                "{mode:?} cut at {cut}"
            );
        }
    }
}

/// A port that dies for good after N bytes: "not sent" whenever the safe positions did not
/// all get out, and a reattached port on the same board finishes what was cut before
/// writing them, so the board is never left fatal.
#[test]
fn bad_input_port_dead_after_n_bytes_then_reattached() {
    let batch = [mini(8, 0x10), mini(9, 0xF0)];
    let safe = [mini(8, 0x7F), mini(9, 0x7F)];
    let n = bytes(&batch).len();
    for dead in 0..n {
        let wire = Rc::new(RefCell::new(Vec::new()));
        let mut link = ServoLink::new(Port::new(&wire, None, Some(dead)), &safe).unwrap();
        assert_eq!(
            link.send_all(&batch),
            Err(PololuError::PortLost {
                kind: ErrorKind::TimedOut,
                safe_sent: "not sent"
            }),
            "dead at {dead}"
        );
        assert_eq!(wire.borrow().len(), dead);
        link.reattach(Port::new(&wire, None, None)).unwrap();
        let board = board_after(Protocol::MiniSsc, &wire.borrow());
        assert!(
            board.fatal().is_none(),
            "dead at {dead}: {:?}",
            board.fatal()
        );
        assert_eq!([board.pulse_us(0), board.pulse_us(1)], [Some(1500.0); 2]);
    }
    // dying inside the recovery: the safe positions did not get out, the rest is owed
    let wire = Rc::new(RefCell::new(Vec::new()));
    let mut link = ServoLink::new(Port::new(&wire, Some(4), Some(8)), &safe).unwrap();
    assert!(matches!(
        link.send_all(&batch),
        Err(PololuError::PortLost {
            safe_sent: "not sent",
            ..
        })
    ));
    // FF 08 10 FF | 09 F0 (the cut command finished) FF 08 | dead
    assert_eq!(
        *wire.borrow(),
        [0xFF, 0x08, 0x10, 0xFF, 0x09, 0xF0, 0xFF, 0x08]
    );
    link.reattach(Port::new(&wire, None, None)).unwrap();
    let board = board_after(Protocol::MiniSsc, &wire.borrow());
    assert!(board.fatal().is_none(), "{:?}", board.fatal());
    assert_eq!([board.pulse_us(0), board.pulse_us(1)], [Some(1500.0); 2]);
}

/// A writer that only ever says `Interrupted` does not hang the link.
#[test]
fn bad_input_endlessly_interrupted_port() {
    struct Interrupted;
    impl Write for Interrupted {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(ErrorKind::Interrupted.into())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let mut link = ServoLink::new(Interrupted, &[mini(8, 0x7F)]).unwrap();
    assert_eq!(
        link.send(&mini(8, 1)),
        Err(PololuError::PortLost {
            kind: ErrorKind::Interrupted,
            safe_sent: "not sent"
        })
    );
}
