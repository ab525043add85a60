//! Decoder throughput over a 1 MB recording (goal ≥ 200 MB/s), the thesis's 35-byte window
//! decoder over the same bytes for comparison, and the encoder per frame.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mav_hal_landmark10::thesis::ThesisWindowDecoder;
use mav_hal_landmark10::{Config, Decoder, Encoder, Motion, RawFrame, SimulatedLm10};
use std::hint::black_box;

/// A deterministic 1 MB recording: 100 Hz frames of a slow oscillation, with the counter
/// wrapping every 256 frames (so it passes the +1 alias case 227 times).
fn recording() -> Vec<u8> {
    let cfg = Config::default();
    let mut sim = SimulatedLm10::new(&cfg, |t: f64| Motion {
        rate_body_rps: [0.3 * (t * 2.0).sin(), 0.1, -0.05 * t.cos()],
        // specific force of a slow pitch oscillation θ = 0.2 t: [g sin θ, ·, −g cos θ]
        accel_body_mps2: [9.81 * (0.2 * t).sin(), 0.3, -9.81 * (0.2 * t).cos()],
        temperature_c: 25.0 + 0.01 * t,
    })
    .unwrap();
    let mut bytes = Vec::with_capacity(1 << 20);
    while bytes.len() + 18 <= 1 << 20 {
        bytes.extend_from_slice(&sim.next_frame());
    }
    bytes
}

fn benches(c: &mut Criterion) {
    let cfg = Config::default();
    let rec = recording();
    let mut g = c.benchmark_group("landmark10");
    g.throughput(Throughput::Bytes(rec.len() as u64));
    g.bench_function("decoder_1MB_recording", |b| {
        b.iter(|| {
            let mut dec = Decoder::new(&cfg).unwrap();
            let mut acc = 0.0;
            dec.feed(black_box(&rec), |r| {
                if let Ok(s) = r {
                    acc += s.rate_body_rps[0];
                }
            });
            black_box((acc, dec.stats().frames))
        });
    });
    g.bench_function("decoder_1MB_recording_in_64B_reads", |b| {
        b.iter(|| {
            let mut dec = Decoder::new(&cfg).unwrap();
            let mut n = 0u64;
            for chunk in black_box(&rec).chunks(64) {
                dec.feed(chunk, |r| n += u64::from(r.is_ok()));
            }
            black_box(n)
        });
    });
    g.bench_function("thesis_35_byte_window_1MB_recording", |b| {
        b.iter(|| {
            let mut dec = ThesisWindowDecoder::new(cfg.start_byte);
            let mut n = 0u64;
            for &byte in black_box(&rec) {
                n += u64::from(dec.push(byte).is_some());
            }
            black_box(n)
        });
    });
    g.finish();

    let enc = Encoder::new(&cfg).unwrap();
    let raw = RawFrame {
        counter: 9,
        gyro: [100, -50, 3],
        accel: [1, -2, 1000],
        temperature: 2500,
        status: 0x40,
    };
    let motion = Motion {
        rate_body_rps: [0.1, -0.2, 0.3],
        accel_body_mps2: [0.0, 0.5, -9.81],
        temperature_c: 25.0,
    };
    c.bench_function("landmark10/encode_frame", |b| {
        b.iter(|| black_box(enc.encode(black_box(&raw))))
    });
    c.bench_function("landmark10/encode_from_si", |b| {
        b.iter(|| black_box(enc.encode(&enc.raw(black_box(&motion), 9, 0))))
    });
}

criterion_group!(landmark10, benches);
criterion_main!(landmark10);
