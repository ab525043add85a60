//! `cargo bench -p mav-sim --bench flights`: the thesis's combined profile (ch.4 §8.4) flown on
//! the nonlinear 6-DOF model with the Table 4.7 loops at 100 Hz, physics by RK4 at 100 Hz
//! (the production rate, shown by `tests/physics_rate.rs` to give the 1 kHz trajectory within
//! 1 cm) and at 1 kHz. Goal: <= 50 ms for the profile, i.e. >= 4000x real time.
//! Also the Monte Carlo criterion (`mav_sim::monte_carlo`, as `examples/monte_carlo.rs` flies it:
//! physics 200 Hz, rayon over the cores): 20 runs (seeds 1-20), whose time x 25 estimates
//! the 500 runs of the goal (<= 30 s on 2 cores).
//! And the profile through the whole software path (`mav_sim::sitl`, goal <= 100 ms).
//! And the vertical mission (`mav_sim::vtol`, docs/vtol.md: take-off, hover, transition,
//! 500 m of cruise, back-transition, landing; physics 200 Hz on the ground contact, control
//! 100 Hz): the flight alone (goal <= 50 ms) and with its set-up (the hover trim, the
//! corridor's trims and control powers).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use mav_dynamics::simulation::SimOptions;
use mav_sim::flights::{CombinedProfile, Laws, fly, thesis_aircraft};
use mav_sim::monte_carlo::{Outcome, Setup};
use mav_sim::sitl::{SitlOptions, fly_sitl};
use rayon::prelude::*;

fn bench(c: &mut Criterion) {
    let aircraft = thesis_aircraft();
    let profile = CombinedProfile::new(&aircraft).expect("thesis trims");
    let mut group = c.benchmark_group("flights");
    group.sample_size(10);
    for (name, physics_dt_s) in [
        ("combined profile, physics 100 Hz", 0.01),
        ("combined profile, physics 1 kHz", 0.001),
    ] {
        let options = SimOptions {
            duration_s: 400.0,
            physics_dt_s,
            ..Default::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                fly(
                    &aircraft,
                    black_box(&profile.start),
                    profile.modes.clone(),
                    CombinedProfile::FIRST,
                    CombinedProfile::LAST,
                    &options,
                )
                .expect("profile flies")
            })
        });
    }
    // The same profile through the whole software path (mav_sim::sitl): goal <= 100 ms,
    // quoted as a ratio to "combined profile, physics 100 Hz" above, measured in the same run.
    let options = SimOptions {
        duration_s: 400.0,
        physics_dt_s: 0.01,
        ..Default::default()
    };
    let sitl = SitlOptions::default();
    group.bench_function("combined profile, software in the loop", |b| {
        b.iter(|| {
            fly_sitl(
                &aircraft,
                black_box(&profile.start),
                profile.modes.clone(),
                CombinedProfile::FIRST,
                CombinedProfile::LAST,
                &options,
                &Laws::THESIS,
                &sitl,
            )
            .expect("profile flies")
        })
    });
    let setup = Setup::new(SimOptions {
        duration_s: 400.0,
        physics_dt_s: 0.005,
        ..Default::default()
    })
    .expect("monte carlo set-up");
    group.bench_function("monte carlo, 20 runs, physics 200 Hz", |b| {
        b.iter(|| {
            let out: Vec<Outcome> = (0..20u64)
                .into_par_iter()
                .map(|k| setup.run(1, black_box(k)))
                .collect();
            out
        })
    });
    let mission = mav_sim::vtol::VtolMission::design_variant().expect("the mission's laws");
    let vtol = mission.setup().expect("the mission's trims");
    group.bench_function("vtol mission, physics 200 Hz", |b| {
        b.iter(|| {
            mission
                .fly_in(black_box(&vtol), mav_dynamics::environment::Calm)
                .expect("the mission flies")
        })
    });
    group.bench_function("vtol mission with its set-up", |b| {
        b.iter(|| black_box(&mission).fly().expect("the mission flies"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
