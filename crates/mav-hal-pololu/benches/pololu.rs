//! Encoders per command (validation included), the calibrated angle → command path, and the
//! board-side decoder.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mav_hal_pololu::{
    Addressing, ChannelCalibration, Command, CommandDecoder, MiniSscCommand, MiniSscRange,
    MiniSscSpan, PololuCommand, Protocol, ServoChannel,
};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    use PololuCommand as P;
    let cases: [(&str, Command); 9] = [
        ("mini_ssc", MiniSscCommand::new(0x0A, 0x7F).unwrap().into()),
        (
            "pololu_set_parameters",
            P::SetParameters {
                servo: 0,
                on: true,
                reversed: false,
                range: 15,
            }
            .into(),
        ),
        (
            "pololu_set_speed",
            P::SetSpeed {
                servo: 3,
                speed: 10,
            }
            .into(),
        ),
        (
            "pololu_position_7bit",
            P::SetPosition7 {
                servo: 1,
                position: 64,
            }
            .into(),
        ),
        (
            "pololu_position_8bit",
            P::SetPosition8 {
                servo: 1,
                position: 200,
            }
            .into(),
        ),
        (
            "pololu_position_absolute",
            P::SetPositionAbsolute {
                servo: 0,
                position: 3000,
            }
            .into(),
        ),
        (
            "pololu_set_neutral",
            P::SetNeutral {
                servo: 0,
                position: 3000,
            }
            .into(),
        ),
        ("pololu_set_bank", P::SetBank { bank: 1 }.into()),
        ("pololu_query_bank", P::QueryBank.into()),
    ];
    let mut g = c.benchmark_group("pololu/encode");
    for (name, cmd) in cases {
        g.bench_function(name, |b| b.iter(|| black_box(black_box(&cmd).encode())));
    }
    g.finish();

    let ch = ServoChannel::new(
        2,
        Addressing::MiniSsc {
            bank: 0,
            range: MiniSscRange::Wide,
            span: MiniSscSpan::WIDE,
        },
        ChannelCalibration::default(),
    )
    .unwrap();
    c.bench_function("pololu/angle_to_mini_ssc_bytes", |b| {
        b.iter(|| black_box(ch.command(black_box(0.123)).map(|(c, _)| c.encode())))
    });

    let stream: Vec<u8> = (0..10_000u32)
        .flat_map(|k| {
            let c: Command = P::SetPositionAbsolute {
                servo: (k % 8) as u8,
                position: 1000 + (k % 4000) as u16,
            }
            .into();
            c.encode().unwrap().as_bytes().to_vec()
        })
        .collect();
    let mut g = c.benchmark_group("pololu/decode");
    g.throughput(Throughput::Bytes(stream.len() as u64));
    g.bench_function("board_decoder_60kB", |b| {
        b.iter(|| {
            let mut d = CommandDecoder::new(Protocol::Pololu);
            let mut n = 0u32;
            for &byte in black_box(&stream) {
                n += u32::from(matches!(d.push(byte), Some(Ok(_))));
            }
            black_box(n)
        })
    });
    g.finish();
}

criterion_group!(pololu, benches);
criterion_main!(pololu);
