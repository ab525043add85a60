//! Benches of mav-estimation: the thesis filter step (goal ≤ 30 ns; filterpy
//! 2.0.0 takes about 20 µs, see tests/reference/time_filterpy.py), the
//! generic filter, and the attitude estimator step (goal ≤ 300 ns).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use mav_estimation::tilt::{pitch_full_range_rad, tilt_quaternion};
use mav_estimation::{
    AttitudeEstimator, AttitudeOptions, ImuRecord, KalmanFilter, KalmanOptions, LinearModel,
    PitchFilter, PitchFilterConfig, PitchForm, ScriptedAttitude, SyntheticImu,
};
use nalgebra::{Matrix1, Matrix1x2, Matrix2, Matrix2x1, UnitQuaternion, Vector1, Vector2, Vector3};

#[path = "../tests/common/mod.rs"]
mod common;

fn transition_records(n: usize) -> Vec<ImuRecord> {
    let script = common::transition();
    let [wr, wp, wy] = common::transition_wobble();
    let traj = ScriptedAttitude::new(&script)
        .unwrap()
        .with_wobble(wr, wp, wy)
        .unwrap();
    SyntheticImu::new(traj, common::transition_imu(), 0.01, 33)
        .unwrap()
        .take(n)
        .collect()
}

fn pitch(c: &mut Criterion) {
    for (name, form) in [
        ("pitch_filter_step_simon", PitchForm::Simon),
        ("pitch_filter_step_textbook", PitchForm::Textbook),
    ] {
        let mut f =
            PitchFilter::new(PitchFilterConfig::thesis(0.02).with_form(form), 1.5, 0.0).unwrap();
        for _ in 0..500 {
            f.step(0.02, 1.57).unwrap();
        }
        c.bench_function(name, |b| {
            b.iter(|| f.step(black_box(0.0201), black_box(1.5701)).unwrap());
        });
    }
}

fn generic(c: &mut Criterion) {
    let dt = 0.02;
    let sw = Matrix2::new(0.00005, 0.00089, 0.00089, 0.01788);
    let model = LinearModel {
        a: Matrix2::new(1.0, -dt, 0.0, 1.0),
        b: Matrix2x1::new(dt, 0.0),
        c: Matrix1x2::new(1.0, 0.0),
        q: sw,
        r: Matrix1::new(0.012),
    };
    let mut kf = KalmanFilter::new(model, Vector2::zeros(), sw, KalmanOptions::default()).unwrap();
    c.bench_function("generic_kf_2x1x1_step_joseph", |b| {
        b.iter(|| {
            kf.step(
                &black_box(Vector1::new(0.0201)),
                &black_box(Vector1::new(0.01)),
            )
            .unwrap()
        });
    });
}

fn attitude(c: &mut Criterion) {
    let recs = transition_records(2400);
    let mut est = AttitudeEstimator::new(
        UnitQuaternion::identity(),
        Vector3::zeros(),
        AttitudeOptions::default(),
    )
    .unwrap();
    // run the transition once so that the covariance is realistic
    for r in &recs {
        est.step(&r.sample, 0.01).unwrap();
    }
    let sample = recs[recs.len() - 1].sample;
    c.bench_function("attitude_estimator_step", |b| {
        b.iter(|| est.step(black_box(&sample), black_box(0.01)).unwrap());
    });
    let f = sample.specific_force_mps2;
    c.bench_function("tilt_full_range", |b| {
        b.iter(|| pitch_full_range_rad(black_box(&f)))
    });
    c.bench_function("tilt_quaternion", |b| {
        b.iter(|| tilt_quaternion(black_box(&f)).unwrap())
    });
    c.bench_function("attitude_estimator_transition_24s_100hz", |b| {
        b.iter(|| {
            let mut e = AttitudeEstimator::new(
                UnitQuaternion::identity(),
                Vector3::zeros(),
                AttitudeOptions::default(),
            )
            .unwrap();
            for r in &recs {
                e.step(black_box(&r.sample), 0.01).unwrap();
            }
            *e.attitude()
        });
    });
}

fn imu(c: &mut Criterion) {
    let script = common::transition();
    let traj = ScriptedAttitude::new(&script).unwrap();
    let mut imu = SyntheticImu::new(traj, common::transition_imu(), 0.01, 1).unwrap();
    c.bench_function("synthetic_imu_sample", |b| b.iter(|| imu.next_record()));
}

criterion_group!(benches, pitch, generic, attitude, imu);
criterion_main!(benches);
