//! Fuzz target: the Pololu Micro Serial Servo Controller's byte stream.
//!
//! Input: `[mode, bank, chunking, stream...]`. The stream goes, in chunks whose lengths and
//! times come from `chunking` (times include zero, backwards, huge, NaN and infinite steps),
//! into a `SimulatedBoard` of the chosen protocol (Mini SSC II or Pololu mode) and bank; when
//! the mode byte asks for it the board is power-cycled after a fatal error so the rest of the
//! stream is still exercised. The whole stream also goes byte by byte into a
//! `CommandDecoder` of each protocol. Checks:
//!
//! - no panic;
//! - every output pulse and every recorded pulse lies in the board's 250–2750 us;
//! - every decoded command encodes, and its bytes decode back to the same command;
//! - the board obeys exactly the commands its decoder produced (up to a fatal error).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mav_hal_pololu::calibration::{BOARD_MAX_US, BOARD_MIN_US};
use mav_hal_pololu::{Command, CommandDecoder, Protocol, SimulatedBoard};

/// Time steps between chunks, s.
const STEPS: [f64; 8] = [0.0, 0.001, 0.02, 1.0, -0.5, 1e9, f64::NAN, f64::INFINITY];

fn decode_all(mode: Protocol, bytes: &[u8]) -> Vec<Result<Command, String>> {
    let mut dec = CommandDecoder::new(mode);
    assert_eq!(dec.protocol(), mode);
    let mut out = Vec::new();
    for &b in bytes {
        if let Some(item) = dec.push(b) {
            out.push(item.map_err(|e| e.to_string()));
        }
    }
    out
}

fn check_round_trip(mode: Protocol, cmd: &Command) {
    assert_eq!(cmd.protocol(), mode);
    let packet = cmd.encode().expect("a decoded command encodes");
    let mut buf = [0u8; 6];
    let n = cmd.encode_into(&mut buf).expect("six bytes are enough");
    assert_eq!(&buf[..n], packet.as_bytes());
    let again = decode_all(mode, packet.as_bytes());
    assert_eq!(again, [Ok(*cmd)], "{:02x?}", packet.as_bytes());
}

fn check_pulses(board: &SimulatedBoard) {
    let ok = |p: f64| (BOARD_MIN_US..=BOARD_MAX_US).contains(&p);
    for ch in 0..8 {
        if let Some(p) = board.pulse_us(ch) {
            assert!(ok(p), "channel {ch}: {p} us");
        }
    }
    assert_eq!(board.pulse_us(8), None);
    for e in board.history() {
        assert!(e.channel < 8, "{e:?}");
        if let Some(p) = e.pulse_us {
            assert!(ok(p), "{e:?}");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&[mode_byte, bank, chunking], stream)) = data.split_first_chunk::<3>() else {
        return;
    };
    let mode = if mode_byte & 1 == 0 {
        Protocol::MiniSsc
    } else {
        Protocol::Pololu
    };
    let revive = mode_byte & 2 != 0;

    for m in [Protocol::MiniSsc, Protocol::Pololu] {
        for cmd in decode_all(m, stream).iter().filter_map(|r| r.as_ref().ok()) {
            check_round_trip(m, cmd);
        }
    }

    let mut board = SimulatedBoard::new(mode).with_bank(bank & 0x0F);
    assert_eq!(board.bank(), bank & 0x0F);
    check_pulses(&board);
    let mut t = 0.0f64;
    let mut state = u32::from(chunking) | 1;
    let mut rest = stream;
    let mut revived = false;
    while !rest.is_empty() {
        // xorshift: chunk lengths 0..=15 and a time step per chunk
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        let len = (state as usize & 0x0F).min(rest.len());
        let step = STEPS[(state >> 4) as usize % STEPS.len()];
        let t_call = if step.is_finite() && step >= 0.0 {
            t += step;
            t
        } else {
            t + step
        };
        let (chunk, tail) = rest.split_at(len);
        rest = tail;
        board.feed(t_call, chunk);
        check_pulses(&board);
        if revive && board.fatal().is_some() {
            board.power_cycle();
            revived = true;
            assert!(board.fatal().is_none());
            check_pulses(&board);
        }
    }
    assert_eq!(board.received(), stream);

    let expected: Vec<Command> = decode_all(mode, stream)
        .into_iter()
        .map_while(Result::ok)
        .collect();
    if revived {
        assert!(board.commands().len() >= expected.len());
        assert_eq!(&board.commands()[..expected.len()], &expected[..]);
    } else {
        assert_eq!(board.commands(), &expected[..]);
    }
});
