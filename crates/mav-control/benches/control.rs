//! Criterion benches of the control hot paths: PID update, servo update, full autopilot update,
//! scheduler update, the total-energy control with envelope protection (goal: one update
//! <= 100 ns, docs/flights.md "Control beyond the thesis"). Fixtures are the thesis loops and
//! trims used in the tests.

use criterion::{Criterion, criterion_group, criterion_main};
use mav_control::{
    Actuator, ActuatorOptions, Autopilot, Controller, Controls, EnergyConfig, EnergyInputs,
    Envelope, ExitCondition, FlightMode, GainSchedule, Limits, LoopSet, Measurements, References,
    SampleTime, Scheduler, Siso, Surfaces, Tecs, thesis,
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

/// One TECS update with envelope protection (alpha limiter, underspeed), on a varying sample;
/// and the whole autopilot flying the energy laws (TECS, pitch loop under it, heading and
/// bank, the envelope's bank limit, the gain schedule).
fn energy_benches(c: &mut Criterion) {
    let dt = SampleTime::from_hz(100.0).unwrap();
    let weight_n = 0.4587 * 9.806_65; // docs/model.md, parameters: m = 0.45870 kg
    let envelope = Envelope::THESIS_MAV;
    let thrust = Limits::new(0.0, 5.0).unwrap();
    let mut tecs = Tecs::new(EnergyConfig::for_weight(weight_n)).unwrap();
    let mut k = 0u32;
    c.bench_function("tecs_update_with_protection", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let e = f64::from(k % 100) * 1e-3;
            let x = EnergyInputs {
                altitude_ref_m: 150.0,
                climb_rate_ff_mps: 1.0,
                airspeed_ref_mps: 15.0,
                altitude_m: 149.0 + e,
                climb_rate_mps: 0.9 + e,
                airspeed_mps: 14.8 + e,
                pitch_rad: 0.2 + e,
                alpha_rad: 0.17 + e,
                bank_rad: 0.0,
            };
            tecs.update(
                black_box(dt),
                black_box(&x),
                black_box(2.5663),
                thrust,
                Some(black_box(&envelope)),
            )
        })
    });

    let loops = LoopSet {
        energy: true,
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    let mut ap = Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap();
    ap.set_energy_control(Tecs::new(EnergyConfig::for_weight(weight_n)).unwrap());
    ap.set_envelope(Some(envelope)).unwrap();
    ap.set_gain_schedule(Some(GainSchedule::thesis()));
    ap.set_mode(LEVEL, loops, mav_control::Transfer::Bumpless)
        .unwrap();
    let r = References {
        altitude_m: 100.0,
        airspeed_mps: 15.0,
        heading_rad: 0.1,
        ..Default::default()
    };
    let mut k = 0u32;
    c.bench_function("autopilot_update_energy_laws", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let e = f64::from(k % 100) * 1e-3;
            let y = Measurements {
                altitude_m: 100.0 + e,
                pitch_rad: 0.17 + e,
                heading_rad: e,
                bank_rad: -e,
                airspeed_mps: 15.0 - e,
                climb_rate_mps: e,
                alpha_rad: 0.17,
            };
            ap.update(black_box(dt), black_box(&r), black_box(&y))
        })
    });
}

criterion_group!(control, benches, energy_benches);
criterion_main!(control);
