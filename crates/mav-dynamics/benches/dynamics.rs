//! `cargo bench -p mav-dynamics`: one derivative, one RK4 step, one DP45 step, 60 s of flight
//! at 1 kHz in a constant wind (goals: RK4 step <= 300 ns, 60 s <= 20 ms).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use mav_dynamics::environment::ConstantWind;
use mav_dynamics::frames::Vec3;
use mav_dynamics::integrate::{DormandPrinceOptions, dormand_prince_attempt};
use mav_dynamics::simulation::{ControlAction, SimOptions, simulate};
use mav_dynamics::{Integrator, Outputs, State, System};

#[path = "../tests/common/mod.rs"]
mod common;

fn bench(c: &mut Criterion) {
    // Thesis wind of Fig 4.16 (2, 3.5, 2.75 m/s NED) on the level trim of Table 3.1.
    let ac = common::thesis_aircraft().with_wind(ConstantWind {
        velocity_ned: Vec3::new(2.0, 3.5, 2.75),
    });
    let (state, controls) = common::level_trim_state(100.0);
    let x = state.to_vector();
    c.bench_function("dynamics/derivative", |b| {
        b.iter(|| ac.derivative(0.0, black_box(&x), black_box(&controls)))
    });
    c.bench_function("dynamics/rk4 step (thesis model, wind)", |b| {
        b.iter(|| Integrator::Rk4.step(&ac, 0.0, black_box(&x), black_box(&controls), 0.001))
    });
    let o = DormandPrinceOptions::default();
    c.bench_function("dynamics/dp45 step attempt", |b| {
        b.iter(|| dormand_prince_attempt(&ac, 0.0, black_box(&x), black_box(&controls), 0.001, &o))
    });
    let opts = SimOptions {
        duration_s: 60.0,
        physics_dt_s: 0.001,
        control_dt_s: 0.01,
        ground_altitude_m: None,
        record_every: 10,
        ..Default::default()
    };
    let mut group = c.benchmark_group("dynamics/flight");
    group.sample_size(10);
    group.bench_function("60 s at 1 kHz, constant wind, RK4", |b| {
        b.iter(|| {
            simulate(
                &ac,
                black_box(&state),
                &mut |_: f64, _: &State, _: &Outputs| ControlAction::Hold(controls),
                &opts,
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
