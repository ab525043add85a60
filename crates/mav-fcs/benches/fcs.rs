//! `cargo bench -p mav-fcs --bench fcs`: one flight-computer step (validity, MEKF estimator,
//! altitude filter, scheduler and the Table 4.7 loops, servo calibration and encoding) on a
//! level-flight sample stream. Goal: <= 1 us a step.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use mav_control::{Autopilot, FlightMode, Lateral, LoopSet};
use mav_fcs::{EstimatorKind, FcsConfig, FlightComputer, ImuReading, Inputs};
use mav_frames::Controls;

fn computer(kind: EstimatorKind) -> FlightComputer<u8> {
    let trim = Controls {
        thrust_n: 2.1942,
        ..Default::default()
    };
    let loops = LoopSet {
        altitude: true,
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    let modes = [FlightMode::new(0u8, trim).with_loops(loops)];
    let ap = Autopilot::thesis(trim, LoopSet::NONE).expect("thesis autopilot");
    let mut config = FcsConfig::default();
    config.estimator.kind = kind;
    FlightComputer::new(&config, ap, &modes, 0, Lateral::Heading).expect("default configuration")
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("fcs");
    for (name, kind) in [
        ("flight-computer step, MEKF", EstimatorKind::Mekf),
        (
            "flight-computer step, thesis pitch filter",
            EstimatorKind::ThesisPitch,
        ),
    ] {
        let mut fcs = computer(kind);
        let mut k: u64 = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                let j = (k % 7) as f64 - 3.0;
                let imu = ImuReading {
                    counter: Some(k as u8),
                    gyro_rps: [1e-4 * j, -1e-4 * j, 5e-5 * j],
                    specific_force_mps2: [0.9, 0.01 * j, -9.77],
                };
                let inputs = Inputs {
                    imu: Some(imu),
                    baro_altitude_m: (k % 2 == 0).then_some(100.0 + 0.01 * j),
                    airspeed_mps: (k % 2 == 0).then_some(15.0),
                    gnss: None,
                };
                let out = fcs.step(black_box(k as f64 * 0.01), black_box(&inputs));
                let mut buf = [0u8; mav_fcs::servo::MAX_SERVO_BYTES];
                let n = out.servos.encode(&mut buf).unwrap_or(0);
                black_box((out.commands, n))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
