//! Benches of mav-linear. Fixtures: the thesis's printed Tables 4.2/4.3 (same as the tests).
//! Anchors (python-control 0.10.2 on this machine class, `tests/reference/bench_python_control.py`).

use criterion::{Criterion, criterion_group, criterion_main};
use mav_linear::models::{LateralOptions, LongitudinalOptions, lateral_model, longitudinal_model};
use mav_linear::root_locus::{RootLocusOptions, root_locus, thesis_loop};
use mav_linear::time::Discrete;
use mav_linear::{MuConvention, TransferFunction, lateral_modes, thesis};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let r = thesis::reference_condition();
    let lat_d = thesis::table_4_3();
    let lon_d = thesis::table_4_2(MuConvention::AsPrinted);
    let lon = longitudinal_model(&lon_d, &r, LongitudinalOptions::default()).unwrap();
    let lat = lateral_model(&lat_d, &r, LateralOptions::default()).unwrap();

    c.bench_function("lateral: model + eigen + all 10 TFs", |b| {
        b.iter(|| {
            let sys =
                lateral_model(black_box(&lat_d), black_box(&r), LateralOptions::default()).unwrap();
            let e = sys.eigen().unwrap();
            let tfs = sys.transfer_functions().unwrap();
            black_box((e, tfs))
        })
    });
    c.bench_function("lateral: eigenvalues + eigenvectors", |b| {
        b.iter(|| black_box(black_box(&lat).eigen().unwrap()))
    });
    c.bench_function("lateral: all 10 TFs", |b| {
        b.iter(|| black_box(black_box(&lat).transfer_functions().unwrap()))
    });
    c.bench_function("lateral: model from derivatives", |b| {
        b.iter(|| {
            black_box(
                lateral_model(black_box(&lat_d), black_box(&r), LateralOptions::default()).unwrap(),
            )
        })
    });
    c.bench_function("lateral: modes (eigen + identification)", |b| {
        b.iter(|| black_box(lateral_modes(black_box(&lat)).unwrap()))
    });
    c.bench_function("poles (4x4 longitudinal)", |b| {
        b.iter(|| black_box(black_box(&lon).poles().unwrap()))
    });
    let theta = lon.siso(0, 3).unwrap();
    c.bench_function("SISO TF theta/dHT (4 states)", |b| {
        b.iter(|| black_box(black_box(&theta).transfer_function(0, 0).unwrap()))
    });
    c.bench_function("step 2001 samples incl. ZOH (theta/dHT)", |b| {
        b.iter(|| black_box(black_box(&theta).step(0, 20.0, 2001).unwrap()))
    });
    let disc = Discrete::zoh(&theta, 0.01).unwrap();
    let mut y = vec![vec![0.0; 2001]; 1];
    let mut x = vec![0.0; 8];
    c.bench_function("step 2001 samples, discretised, no allocation", |b| {
        b.iter(|| {
            disc.step_into(0, &mut x, &mut y).unwrap();
            black_box(y[0][2000])
        })
    });
    let g = TransferFunction::from_coefficients(
        &thesis::printed::EQ_4_56_NUM,
        &thesis::printed::EQ_4_56_DEN,
    )
    .unwrap();
    let l = thesis_loop(&g);
    c.bench_function("root locus + critical gains (pitch loop, TF 4.56)", |b| {
        b.iter(|| black_box(root_locus(black_box(&l), &RootLocusOptions::default()).unwrap()))
    });
    #[cfg(feature = "nonlinear")]
    nonlinear(c);
}

/// Numerical linearisation of the 6-DOF model at the thesis level trim (33 model
/// evaluations), alone and with the lateral cut, its eigen decomposition and all its TFs;
/// the lateral-only linearisation (14 evaluations) with the same eigen decomposition and TFs.
#[cfg(feature = "nonlinear")]
fn nonlinear(c: &mut Criterion) {
    use mav_aero::thesis::thesis_mav;
    use mav_dynamics::Aircraft;
    use mav_dynamics::environment::{Calm, ConstantDensity};
    use mav_linear::nonlinear::{LinearizeOptions, linearize_lateral, linearize_trim};
    use mav_trim::{Level, TrimCondition, TrimOptions, trim};
    let v = thesis_mav();
    let ac = Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL);
    let p = trim(
        &ac,
        &TrimCondition::level(Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
        &TrimOptions::default(),
    )
    .unwrap();
    let o = LinearizeOptions::default();
    c.bench_function(
        "nonlinear: linearise 6-DOF at trim (12 states, 4 inputs)",
        |b| b.iter(|| black_box(linearize_trim(black_box(&ac), black_box(&p), &o).unwrap())),
    );
    c.bench_function(
        "nonlinear: linearise + lateral cut + eigen + all 10 TFs",
        |b| {
            b.iter(|| {
                let lin = linearize_trim(black_box(&ac), black_box(&p), &o).unwrap();
                let lat = lin.lateral().unwrap();
                black_box((lat.eigen().unwrap(), lat.transfer_functions().unwrap()))
            })
        },
    );
    c.bench_function("nonlinear: lateral linearise + eigen + all 10 TFs", |b| {
        b.iter(|| {
            let lat = linearize_lateral(black_box(&ac), black_box(&p), &o).unwrap();
            black_box((lat.eigen().unwrap(), lat.transfer_functions().unwrap()))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
