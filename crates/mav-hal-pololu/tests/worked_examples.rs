//! Byte-exact checks of every worked example in the crate README ("Worked examples": Mini
//! SSC II and Pololu mode). The bytes are re-declared here, not taken from the driver, and
//! each is also decoded back by the board-side decoder.

use mav_hal_pololu::{
    Command, CommandDecoder, MiniSscCommand, MiniSscRange, PololuCommand, Protocol,
};

fn decode(mode: Protocol, bytes: &[u8]) -> Vec<Command> {
    let mut d = CommandDecoder::new(mode);
    bytes
        .iter()
        .filter_map(|&b| d.push(b))
        .map(|r| r.unwrap())
        .collect()
}

fn check(cmd: Command, expected: &[u8]) {
    assert_eq!(cmd.encode().unwrap().as_bytes(), expected, "{cmd:?}");
    assert_eq!(decode(cmd.protocol(), expected), [cmd]);
}

#[test]
fn val_datasheet_mini_ssc_examples() {
    // Servo 2 to centre, narrow range: FF 02 7F
    check(
        MiniSscCommand::for_channel(0, 2, MiniSscRange::Narrow, 127)
            .unwrap()
            .into(),
        &[0xFF, 0x02, 0x7F],
    );
    // Servo 2 to centre, wide range: FF 0A 7F
    check(
        MiniSscCommand::for_channel(0, 2, MiniSscRange::Wide, 127)
            .unwrap()
            .into(),
        &[0xFF, 0x0A, 0x7F],
    );
    // Servo 2 full one way, wide range (≈2500 µs): FF 0A FE
    check(
        MiniSscCommand::for_channel(0, 2, MiniSscRange::Wide, 254)
            .unwrap()
            .into(),
        &[0xFF, 0x0A, 0xFE],
    );
    // Servo 0 full the other way, wide range (≈500 µs): FF 08 00
    check(
        MiniSscCommand::for_channel(0, 0, MiniSscRange::Wide, 0)
            .unwrap()
            .into(),
        &[0xFF, 0x08, 0x00],
    );
    // Servo 3 on a board with servo-number setting 1, narrow range: FF 13 7F
    check(
        MiniSscCommand::for_channel(1, 3, MiniSscRange::Narrow, 127)
            .unwrap()
            .into(),
        &[0xFF, 0x13, 0x7F],
    );
}

#[test]
fn val_datasheet_pololu_mode_examples() {
    use PololuCommand as P;
    let cases: [(P, &[u8]); 12] = [
        // Servo 0: on, forward, range 15
        (
            P::SetParameters {
                servo: 0,
                on: true,
                reversed: false,
                range: 15,
            },
            &[0x80, 0x01, 0x00, 0x00, 0x4F],
        ),
        // Servo 1: on, forward, range 8 (the qmast wiki example)
        (
            P::SetParameters {
                servo: 1,
                on: true,
                reversed: false,
                range: 8,
            },
            &[0x80, 0x01, 0x00, 0x01, 0x48],
        ),
        // Servo 3: off (range 0, forward)
        (
            P::SetParameters {
                servo: 3,
                on: false,
                reversed: false,
                range: 0,
            },
            &[0x80, 0x01, 0x00, 0x03, 0x00],
        ),
        // Servo 3: speed 10 (500 µs/s)
        (
            P::SetSpeed {
                servo: 3,
                speed: 10,
            },
            &[0x80, 0x01, 0x01, 0x03, 0x0A],
        ),
        // Servo 1: 7-bit position 64
        (
            P::SetPosition7 {
                servo: 1,
                position: 64,
            },
            &[0x80, 0x01, 0x02, 0x01, 0x40],
        ),
        // Servo 1: 8-bit position 200 (0xC8)
        (
            P::SetPosition8 {
                servo: 1,
                position: 200,
            },
            &[0x80, 0x01, 0x03, 0x01, 0x01, 0x48],
        ),
        // Servo 0: absolute 3000 (1500 µs) = 23·128 + 56
        (
            P::SetPositionAbsolute {
                servo: 0,
                position: 3000,
            },
            &[0x80, 0x01, 0x04, 0x00, 0x17, 0x38],
        ),
        // Servo 2: absolute 2000 (1000 µs)
        (
            P::SetPositionAbsolute {
                servo: 2,
                position: 2000,
            },
            &[0x80, 0x01, 0x04, 0x02, 0x0F, 0x50],
        ),
        // Servo 2: absolute 4000 (2000 µs)
        (
            P::SetPositionAbsolute {
                servo: 2,
                position: 4000,
            },
            &[0x80, 0x01, 0x04, 0x02, 0x1F, 0x20],
        ),
        // Servo 0: neutral 3000
        (
            P::SetNeutral {
                servo: 0,
                position: 3000,
            },
            &[0x80, 0x01, 0x05, 0x00, 0x17, 0x38],
        ),
        // Set bank 1
        (P::SetBank { bank: 1 }, &[0x80, 0x02, 0x01]),
        // Query bank via the green LED
        (P::QueryBank, &[0x80, 0x02, 0x10]),
    ];
    for (cmd, bytes) in cases {
        check(cmd.into(), bytes);
        assert_eq!(cmd.encoded_len(), bytes.len());
    }
}

#[test]
fn val_datasheet_command_sizes() {
    // docs/model.md#i19: 5 bytes for cmds 0–2, 6 for cmds 3–5, 3 for the bank command.
    let sizes: Vec<usize> = [
        PololuCommand::SetParameters {
            servo: 0,
            on: true,
            reversed: false,
            range: 15,
        },
        PololuCommand::SetSpeed { servo: 0, speed: 0 },
        PololuCommand::SetPosition7 {
            servo: 0,
            position: 0,
        },
        PololuCommand::SetPosition8 {
            servo: 0,
            position: 0,
        },
        PololuCommand::SetPositionAbsolute {
            servo: 0,
            position: 500,
        },
        PololuCommand::SetNeutral {
            servo: 0,
            position: 500,
        },
        PololuCommand::SetBank { bank: 0 },
    ]
    .iter()
    .map(|c| c.encode().unwrap().len())
    .collect();
    assert_eq!(sizes, [5, 5, 5, 6, 6, 6, 3]);
}
