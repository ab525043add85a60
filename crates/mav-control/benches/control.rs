//! Criterion benches of the control hot paths: PID update, servo update, full autopilot update,
//! scheduler update. Fixtures are the thesis loops and trims used in the tests.

use criterion::{Criterion, criterion_group, criterion_main};
use mav_control::{
    Actuator, ActuatorOptions, Autopilot, Controller, Controls, ExitCondition, FlightMode, Limits,
    LoopSet, Measurements, References, SampleTime, Scheduler, Siso, Surfaces, thesis,
};
use std::hint::black_box;

// thesis Table 3.1 (altitude hold)
const LEVEL: Controls = Controls {
    thrust_n: 2.1941,
    surfaces: Surfaces {
        delta_ht_rad: -0.052,
        delta_vt_rad: 0.0,
        delta_s_rad: 0.0904,
    },
};

fn benches(c: &mut Criterion) {
    let dt = SampleTime::from_hz(100.0).unwrap();

    let mut pid = thesis::heading_loop();
    let mut k = 0u32;
    c.bench_function("pid_update_heading", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let y = f64::from(k % 100) * 1e-3;
            pid.update(black_box(dt), black_box(0.1), black_box(y))
        })
    });

    let opts = ActuatorOptions {
        position_limits: Some(Limits::symmetric(0.349).unwrap()),
        rate_limit_per_s: Some(5.0),
        ..Default::default()
    };
    let mut act = Actuator::new(opts).unwrap();
    let mut k = 0u32;
    c.bench_function("actuator_update_rate_limited", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let cmd = if k % 64 < 32 { 0.3 } else { -0.3 };
            act.step(black_box(dt), black_box(cmd))
        })
    });

    let all = LoopSet {
        altitude: true,
        heading: true,
        bank: true,
        airspeed: true,
        ..LoopSet::NONE
    };
    let mut ap = Autopilot::thesis(LEVEL, all).unwrap();
    let r = References {
        altitude_m: 100.0,
        heading_rad: 0.0,
        bank_rad: 0.0,
        airspeed_mps: 15.0,
        pitch_rad: 0.0,
        ..Default::default()
    };
    let mut k = 0u32;
    c.bench_function("autopilot_update_4_loops", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let e = f64::from(k % 100) * 1e-3;
            let y = Measurements {
                altitude_m: 100.0 + e,
                heading_rad: e,
                bank_rad: -e,
                airspeed_mps: 15.0 - e,
                pitch_rad: 0.0,
                ..Default::default()
            };
            ap.update(black_box(dt), black_box(&r), black_box(&y))
        })
    });

    let modes = vec![
        FlightMode::new(0u8, LEVEL)
            .with_loops(all)
            .with_references(r)
            .then(ExitCondition::TimeInMode { seconds: 1e9 }, 1)
            .then(ExitCondition::TurnedThrough { angle_rad: 1e9 }, 1),
        FlightMode::new(1u8, LEVEL),
    ];
    let mut s =
        Scheduler::new(Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap(), &modes, 0).unwrap();
    let mut k = 0u32;
    c.bench_function("scheduler_update_4_loops_2_exits", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let e = f64::from(k % 100) * 1e-3;
            let y = Measurements {
                altitude_m: 100.0 + e,
                heading_rad: e,
                bank_rad: -e,
                airspeed_mps: 15.0 - e,
                pitch_rad: 0.0,
                ..Default::default()
            };
            s.update(black_box(dt), black_box(&y))
        })
    });
}

criterion_group!(control, benches);
criterion_main!(control);
