//! `cargo bench -p mav-aero`: one full evaluation of the thesis model (goal <= 75 ns).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use mav_aero::thesis::thesis_mav;
use mav_aero::{AeroInput, AeroModel, AirData, Surfaces};

/// The reconstructed level trim of thesis Table 3.1 with small rates and sideslip, so that
/// every term of the model is exercised.
fn fixture() -> AeroInput {
    AeroInput {
        air: AirData {
            airspeed_mps: 15.0,
            alpha_rad: 0.167697,
            beta_rad: 0.01,
            density_kgpm3: 1.225,
            p_radps: 0.02,
            q_radps: -0.01,
            r_radps: 0.03,
        },
        surfaces: Surfaces {
            delta_ht_rad: -0.052021,
            delta_vt_rad: 0.001,
            delta_s_rad: 0.090391,
        },
        thrust_n: 2.19422,
    }
}

fn bench(c: &mut Criterion) {
    let model = thesis_mav().aero;
    let input = fixture();
    c.bench_function("aero/evaluate thesis model", |b| {
        b.iter(|| model.evaluate(black_box(&input)))
    });
    c.bench_function("aero/breakdown thesis model", |b| {
        b.iter(|| model.breakdown(black_box(&input)))
    });
    // Transition: alpha 25 deg, beta 15 deg, 6 m/s, hover thrust: the flat plate blended with
    // the fits in both angles, outside the CFD envelope (docs/vtol.md).
    let mut transition = input;
    transition.air.airspeed_mps = 6.0;
    transition.air.alpha_rad = 0.436332;
    transition.air.beta_rad = 0.261799;
    transition.thrust_n = 4.5;
    c.bench_function("aero/evaluate thesis model, post-stall blend", |b| {
        b.iter(|| model.evaluate(black_box(&transition)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
