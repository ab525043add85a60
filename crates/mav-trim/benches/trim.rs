//! `cargo bench -p mav-trim`: the level trim of the thesis MAV (goal <= 100 us).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use mav_aero::thesis::thesis_mav;
use mav_dynamics::Aircraft;
use mav_dynamics::environment::{Calm, ConstantDensity};
use mav_trim::{Level, TrimCondition, TrimOptions, Turn, trim};

fn bench(c: &mut Criterion) {
    let v = thesis_mav();
    let ac = Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL);
    let o = TrimOptions::default();
    c.bench_function("trim/level 15 m/s", |b| {
        b.iter(|| {
            trim(
                &ac,
                black_box(&TrimCondition::level(Level {
                    airspeed_mps: 15.0,
                    altitude_m: 100.0,
                })),
                &o,
            )
        })
    });
    c.bench_function("trim/turn 0.2 rad/s", |b| {
        b.iter(|| {
            trim(
                &ac,
                black_box(&TrimCondition::turn(Turn {
                    airspeed_mps: 15.0,
                    altitude_m: 100.0,
                    turn_rate_radps: 0.2,
                })),
                &o,
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
