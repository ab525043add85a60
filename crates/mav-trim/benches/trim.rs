//! `cargo bench -p mav-trim`: the level trim of the thesis MAV (goal <= 100 us), and the
//! hover and corridor trims (the same Newton solver on the transition's unknowns).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use mav_aero::thesis::thesis_mav;
use mav_dynamics::Aircraft;
use mav_dynamics::environment::{Calm, ConstantDensity};
use mav_trim::{
    Corridor, Hover, Level, TransitionOptions, TrimCondition, TrimLimits, TrimOptions, Turn,
    transition_corridor, trim, trim_hover,
};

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
    // Limits wide enough for the preset's hover (its stators need 0.79 rad).
    let wide = TransitionOptions {
        limits: TrimLimits {
            thrust_n: [0.0, 8.0],
            delta_s_rad: [-0.8, 0.8],
            ..TrimLimits::default()
        },
        ..TransitionOptions::default()
    };
    c.bench_function("trim_hover", |b| {
        b.iter(|| {
            trim_hover(
                &ac,
                black_box(&Hover {
                    altitude_m: 10.0,
                    heading_rad: 0.0,
                }),
                &wide,
            )
        })
    });
    let corridor = Corridor::every(4.0, 16.0, 100.0, 0.0);
    c.bench_function("transition_corridor 4..16 m/s", |b| {
        b.iter(|| {
            corridor
                .as_ref()
                .map(|k| transition_corridor(&ac, black_box(k), &wide))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
