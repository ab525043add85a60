//! Validation, round trips and calibration.
// Pulses compared exactly are exact binary values (clamp limits, half-µs multiples).
#![allow(clippy::float_cmp)]

use mav_hal_pololu::calibration::{BOARD_MAX_US, BOARD_MIN_US};
use mav_hal_pololu::{
    Addressing, ChannelCalibration, Command, CommandDecoder, Direction, MiniSscCommand,
    MiniSscRange, MiniSscSpan, PololuCommand, PololuError, Protocol, PulseUs, ServoChannel,
};
use proptest::prelude::*;

fn out_of_range(r: Result<impl std::fmt::Debug, PololuError>, field: &str, value: u32) {
    match r {
        Err(PololuError::OutOfRange {
            field: f, value: v, ..
        }) => {
            assert_eq!((f, v), (field, value));
        }
        other => panic!("expected OutOfRange {field} {value}, got {other:?}"),
    }
}

#[test]
fn analytic_invalid_fields_never_encode() {
    // README, "Protocol facts": 0xFF only as sync, position ≤ 254.
    out_of_range(MiniSscCommand::new(0, 255), "position", 255);
    out_of_range(MiniSscCommand::new(255, 0), "servo", 255);
    out_of_range(
        MiniSscCommand::for_channel(0, 8, MiniSscRange::Wide, 0),
        "channel",
        8,
    );
    out_of_range(
        MiniSscCommand::for_channel(16, 0, MiniSscRange::Wide, 0),
        "bank",
        16,
    );
    // Bank 15, wide, channel 7 would be servo number 0xFF = the sync.
    out_of_range(
        MiniSscCommand::for_channel(15, 7, MiniSscRange::Wide, 0),
        "servo",
        255,
    );
    use PololuCommand as P;
    out_of_range(
        P::SetSpeed {
            servo: 128,
            speed: 0,
        }
        .encode(),
        "servo",
        128,
    );
    out_of_range(
        P::SetSpeed {
            servo: 0,
            speed: 128,
        }
        .encode(),
        "speed",
        128,
    );
    out_of_range(
        P::SetPosition7 {
            servo: 0,
            position: 0x80,
        }
        .encode(),
        "position",
        128,
    );
    out_of_range(
        P::SetParameters {
            servo: 0,
            on: true,
            reversed: false,
            range: 32,
        }
        .encode(),
        "range",
        32,
    );
    for bad in [0u16, 499, 5501, 0xFFFF] {
        out_of_range(
            P::SetPositionAbsolute {
                servo: 0,
                position: bad,
            }
            .encode(),
            "position",
            bad.into(),
        );
        out_of_range(
            P::SetNeutral {
                servo: 0,
                position: bad,
            }
            .encode(),
            "position",
            bad.into(),
        );
    }
    out_of_range(P::SetBank { bank: 16 }.encode(), "bank", 16);
    // Boundaries are accepted.
    assert!(
        P::SetPositionAbsolute {
            servo: 127,
            position: 500
        }
        .encode()
        .is_ok()
    );
    assert!(
        P::SetPositionAbsolute {
            servo: 127,
            position: 5500
        }
        .encode()
        .is_ok()
    );
    // A short buffer is an error, not a panic.
    let cmd: Command = P::SetPositionAbsolute {
        servo: 0,
        position: 3000,
    }
    .into();
    let mut small = [0u8; 5];
    assert_eq!(
        cmd.encode_into(&mut small),
        Err(PololuError::BufferTooSmall { needed: 6, got: 5 })
    );
    let mut big = [0u8; 8];
    assert_eq!(cmd.encode_into(&mut big), Ok(6));
}

#[test]
fn analytic_decoder_flags_what_the_board_would_reject() {
    let mut d = CommandDecoder::new(Protocol::Pololu);
    // Data byte with bit 7 set.
    let items: Vec<_> = [0x80, 0x01, 0x02, 0x00, 0xC0]
        .iter()
        .filter_map(|&b| d.push(b))
        .collect();
    assert!(matches!(
        items[..],
        [Err(PololuError::UnexpectedByte {
            byte: 0xC0,
            offset: 4,
            ..
        })]
    ));
    // Absolute position 0 is well-formed on the wire but invalid.
    let items: Vec<_> = [0x80, 0x01, 0x04, 0x00, 0x00, 0x00]
        .iter()
        .filter_map(|&b| d.push(b))
        .collect();
    assert!(matches!(
        items[..],
        [Err(PololuError::OutOfRange {
            field: "position",
            value: 0,
            ..
        })]
    ));
    // Mini SSC: 0xFF as the position.
    let mut m = CommandDecoder::new(Protocol::MiniSsc);
    let items: Vec<_> = [0xFF, 0x00, 0xFF, 0x01, 0x7F]
        .iter()
        .filter_map(|&b| m.push(b))
        .collect();
    assert_eq!(items.len(), 2);
    assert!(items[0].is_err());
    assert_eq!(items[1], Ok(MiniSscCommand::new(1, 0x7F).unwrap().into()));
}

#[test]
fn analytic_calibration_maps_angle_to_pulse_and_clamps() {
    let cal = ChannelCalibration::new(1520.0, 600.0, Direction::Normal, 1200.0, 1800.0).unwrap();
    let p = cal.pulse(0.25).unwrap();
    assert!((p.pulse.get() - (1520.0 + 150.0)).abs() < 1e-12);
    assert!(!p.saturated);
    let p = cal.pulse(1.0).unwrap();
    assert_eq!(p.pulse.get(), 1800.0);
    assert!(p.saturated);
    let rev = ChannelCalibration::new(1520.0, 600.0, Direction::Reversed, 1200.0, 1800.0).unwrap();
    assert!((rev.pulse(0.25).unwrap().pulse.get() - 1370.0).abs() < 1e-12);
    let (lo, hi) = rev.travel_rad();
    assert!((lo + 280.0 / 600.0).abs() < 1e-12 && (hi - 320.0 / 600.0).abs() < 1e-12);
    assert!(matches!(
        cal.pulse(f64::NAN),
        Err(PololuError::NotFinite {
            field: "angle_rad",
            ..
        })
    ));
}

#[test]
fn analytic_invalid_calibrations_are_errors() {
    let d = Direction::Normal;
    assert!(matches!(
        ChannelCalibration::new(1500.0, 0.0, d, 1000.0, 2000.0),
        Err(PololuError::InvalidGain { .. })
    ));
    assert!(matches!(
        ChannelCalibration::new(1500.0, 600.0, d, 2000.0, 1000.0),
        Err(PololuError::InvalidTravel { .. })
    ));
    assert!(matches!(
        ChannelCalibration::new(1500.0, 600.0, d, 200.0, 2000.0),
        Err(PololuError::InvalidTravel { hw_min_us, .. }) if hw_min_us == BOARD_MIN_US
    ));
    assert!(matches!(
        ChannelCalibration::new(1500.0, 600.0, d, 1000.0, 2800.0),
        Err(PololuError::InvalidTravel { hw_max_us, .. }) if hw_max_us == BOARD_MAX_US
    ));
    assert!(matches!(
        ChannelCalibration::new(2100.0, 600.0, d, 1000.0, 2000.0),
        Err(PololuError::NeutralOutsideTravel { .. })
    ));
    assert!(matches!(
        ChannelCalibration::new(f64::NAN, 600.0, d, 1000.0, 2000.0),
        Err(PololuError::NotFinite { .. })
    ));
    // Travel wider than the narrow Mini SSC span cannot be encoded.
    let wide_travel = ChannelCalibration::new(1500.0, 600.0, d, 800.0, 2200.0).unwrap();
    let narrow = Addressing::MiniSsc {
        bank: 0,
        range: MiniSscRange::Narrow,
        span: MiniSscSpan::NARROW,
    };
    assert!(matches!(
        ServoChannel::new(0, narrow, wide_travel),
        Err(PololuError::PulseOutOfRange { .. })
    ));
    assert!(matches!(
        ServoChannel::new(8, Addressing::Pololu { bank: 0 }, wide_travel),
        Err(PololuError::OutOfRange {
            field: "channel",
            ..
        })
    ));
}

#[test]
fn analytic_channel_commands_in_both_protocols() {
    let cal = ChannelCalibration::default(); // 1500 µs, 1000 µs per 90°, 1000–2000 µs
    let wide = Addressing::MiniSsc {
        bank: 0,
        range: MiniSscRange::Wide,
        span: MiniSscSpan::WIDE,
    };
    let ch = ServoChannel::new(2, wide, cal).unwrap();
    let (cmd, p) = ch.command(0.0).unwrap();
    assert_eq!(cmd.encode().unwrap().as_bytes(), [0xFF, 0x0A, 0x7F]);
    assert_eq!(p.pulse.get(), 1500.0);
    // +45° → 2000 µs → position round(1500/2000 · 254) = 190.5 → 191 (round half up).
    let (cmd, _) = ch.command(std::f64::consts::FRAC_PI_4).unwrap();
    assert_eq!(cmd.encode().unwrap().as_bytes(), [0xFF, 0x0A, 191]);
    let pol = ServoChannel::new(2, Addressing::Pololu { bank: 1 }, cal).unwrap();
    let (cmd, _) = pol.command(-std::f64::consts::FRAC_PI_4).unwrap();
    // 1000 µs = absolute 2000 = 0x0F·128 + 0x50, servo 8·1 + 2.
    assert_eq!(
        cmd.encode().unwrap().as_bytes(),
        [0x80, 0x01, 0x04, 0x0A, 0x0F, 0x50]
    );
    assert_eq!(
        PulseUs::new(249.0).unwrap().to_absolute().map_err(|_| ()),
        Err(())
    );
    assert!(PulseUs::new(f64::INFINITY).is_err());
}

fn arb_pololu() -> impl Strategy<Value = PololuCommand> {
    use PololuCommand as P;
    let servo = 0u8..=127;
    prop_oneof![
        (servo.clone(), any::<bool>(), any::<bool>(), 0u8..=31).prop_map(
            |(servo, on, reversed, range)| {
                P::SetParameters {
                    servo,
                    on,
                    reversed,
                    range,
                }
            }
        ),
        (servo.clone(), 0u8..=127).prop_map(|(servo, speed)| P::SetSpeed { servo, speed }),
        (servo.clone(), 0u8..=127)
            .prop_map(|(servo, position)| P::SetPosition7 { servo, position }),
        (servo.clone(), any::<u8>())
            .prop_map(|(servo, position)| P::SetPosition8 { servo, position }),
        (servo.clone(), 500u16..=5500)
            .prop_map(|(servo, position)| P::SetPositionAbsolute { servo, position }),
        (servo, 500u16..=5500).prop_map(|(servo, position)| P::SetNeutral { servo, position }),
        (0u8..=15).prop_map(|bank| P::SetBank { bank }),
        Just(P::QueryBank),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn prop_pololu_round_trip_and_seven_bit_rule(cmds in prop::collection::vec(arb_pololu(), 1..20)) {
        let mut bytes = Vec::new();
        for c in &cmds {
            let p = c.encode().unwrap();
            prop_assert_eq!(p.as_bytes()[0], 0x80);
            prop_assert!(p.as_bytes()[1..].iter().all(|&b| b <= 0x7F), "{:?}", p);
            bytes.extend_from_slice(p.as_bytes());
        }
        let mut d = CommandDecoder::new(Protocol::Pololu);
        let got: Vec<Command> = bytes.iter().filter_map(|&b| d.push(b)).map(|r| r.unwrap()).collect();
        let want: Vec<Command> = cmds.into_iter().map(Command::from).collect();
        prop_assert_eq!(got, want);
    }

    #[test]
    fn prop_mini_ssc_round_trip_only_sync_is_ff(
        cmds in prop::collection::vec((0u8..=254, 0u8..=254), 1..30)
    ) {
        let cmds: Vec<Command> = cmds.iter().map(|&(s, p)| MiniSscCommand::new(s, p).unwrap().into()).collect();
        let mut bytes = Vec::new();
        for c in &cmds {
            let p = c.encode().unwrap();
            prop_assert_eq!(p.as_bytes()[0], 0xFF);
            prop_assert!(p.as_bytes()[1..].iter().all(|&b| b != 0xFF));
            bytes.extend_from_slice(p.as_bytes());
        }
        let mut d = CommandDecoder::new(Protocol::MiniSsc);
        let got: Vec<Command> = bytes.iter().filter_map(|&b| d.push(b)).map(|r| r.unwrap()).collect();
        prop_assert_eq!(got, cmds);
    }

    #[test]
    fn prop_board_decoder_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..500)) {
        for mode in [Protocol::MiniSsc, Protocol::Pololu] {
            let mut d = CommandDecoder::new(mode);
            for &b in &bytes {
                if let Some(Ok(c)) = d.push(b) {
                    // Anything decoded re-encodes to valid bytes.
                    prop_assert!(c.encode().is_ok());
                }
            }
        }
    }

    #[test]
    fn prop_span_position_round_trip(pos in 0u8..=254) {
        for span in [MiniSscSpan::WIDE, MiniSscSpan::NARROW] {
            let p = PulseUs::new(span.pulse_us(pos)).unwrap();
            prop_assert_eq!(span.position(p).unwrap(), pos);
        }
    }

    #[test]
    fn prop_calibrated_commands_always_encode(angle in -10.0f64..10.0, ch in 0u8..8, bank in 0u8..8) {
        let cal = ChannelCalibration::default();
        for addr in [
            Addressing::MiniSsc { bank, range: MiniSscRange::Wide, span: MiniSscSpan::WIDE },
            Addressing::MiniSsc { bank, range: MiniSscRange::Narrow, span: MiniSscSpan::NARROW },
            Addressing::Pololu { bank },
        ] {
            let c = ServoChannel::new(ch, addr, cal).unwrap();
            let (cmd, p) = c.command(angle).unwrap();
            prop_assert!(cmd.encode().is_ok());
            let (lo, hi) = cal.travel_us();
            prop_assert!(p.pulse.get() >= lo && p.pulse.get() <= hi);
        }
    }
}
