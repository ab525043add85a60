//! Agreement with filterpy 2.0.0's `KalmanFilter` (and with a numpy
//! transcription of the thesis's Simon recursion) on committed sequences.
//! Data and generator: tests/reference/gen_filterpy.py (filterpy 2.0.0,
//! numpy 2.4.6, Python 3.11.7; versions in the CSV headers).

use mav_estimation::{
    CovarianceUpdate, KalmanFilter, KalmanOptions, LinearModel, PitchFilter, PitchFilterConfig,
    PitchForm,
};
use nalgebra::{Matrix1, Matrix1x2, Matrix2, Matrix2x1, Matrix2x3, Matrix3, Matrix3x2, Vector1};
use nalgebra::{Vector2, Vector3};

/// Both sides are double precision over a few hundred steps: the issue asks for
/// 1e-10, docs/model.md#tolerances 1e-12 against the reference script; the largest
/// deviation seen is below 1e-14.
const TOL: f64 = 1e-12;

fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1) // column names
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect()
}

const PITCH: &str = include_str!("reference/filterpy_pitch.csv");
const GENERIC: &str = include_str!("reference/filterpy_generic.csv");

#[test]
fn val_filterpy_textbook_pitch_filter_matches() {
    let data = rows(PITCH);
    assert_eq!(data.len(), 400);
    let cfg = PitchFilterConfig::thesis(0.02).with_form(PitchForm::Textbook);
    let mut f = PitchFilter::new(cfg, 0.0, 0.0).unwrap();
    for r in &data {
        let e = f.step(r[1], r[2]).unwrap();
        let p = f.covariance();
        let ours = [
            e.angle_rad,
            e.bias_rps,
            p[0][0],
            p[0][1],
            p[1][1],
            e.gain[0],
            e.gain[1],
        ];
        for (i, (a, b)) in ours.iter().zip(&r[3..10]).enumerate() {
            assert!(
                (a - b).abs() < TOL,
                "step {} column {}: {a} vs {b}",
                r[0],
                i + 3
            );
        }
    }
}

#[test]
fn val_numpy_simon_pitch_filter_matches() {
    // numpy transcription of the Simon recursion (docs/model.md#kalman), same script
    let data = rows(PITCH);
    let mut f = PitchFilter::new(PitchFilterConfig::thesis(0.02), 0.0, 0.0).unwrap();
    for r in &data {
        let e = f.step(r[1], r[2]).unwrap();
        let p = f.covariance();
        let ours = [
            e.angle_rad,
            e.bias_rps,
            p[0][0],
            p[0][1],
            p[1][1],
            e.gain[0],
            e.gain[1],
        ];
        for (i, (a, b)) in ours.iter().zip(&r[10..17]).enumerate() {
            assert!(
                (a - b).abs() < TOL,
                "step {} column {}: {a} vs {b}",
                r[0],
                i + 10
            );
        }
    }
}

#[test]
fn val_filterpy_generic_filter_pitch_model_matches() {
    let dt = 0.02;
    let sw = Matrix2::new(0.00005, 0.00089, 0.00089, 0.01788);
    let model = LinearModel {
        a: Matrix2::new(1.0, -dt, 0.0, 1.0),
        b: Matrix2x1::new(dt, 0.0),
        c: Matrix1x2::new(1.0, 0.0),
        q: sw,
        r: Matrix1::new(0.012),
    };
    for form in [CovarianceUpdate::Joseph, CovarianceUpdate::Standard] {
        let opts = KalmanOptions {
            covariance_update: form,
            ..Default::default()
        };
        let mut kf = KalmanFilter::new(model, Vector2::zeros(), sw, opts).unwrap();
        for r in rows(PITCH) {
            let rep = kf.step(&Vector1::new(r[1]), &Vector1::new(r[2])).unwrap();
            let (x, p) = (kf.state(), kf.covariance());
            let ours = [
                x[0],
                x[1],
                p[(0, 0)],
                p[(0, 1)],
                p[(1, 1)],
                rep.gain[0],
                rep.gain[1],
            ];
            for (i, (a, b)) in ours.iter().zip(&r[3..10]).enumerate() {
                assert!(
                    (a - b).abs() < TOL,
                    "{form:?} step {} col {}: {a} vs {b}",
                    r[0],
                    i + 3
                );
            }
        }
    }
}

#[test]
fn val_filterpy_generic_filter_3_state_matches() {
    // model written in the CSV header (gen_filterpy.py GENERIC_*)
    let model = LinearModel {
        a: Matrix3::new(1.0, 0.1, 0.005, 0.0, 1.0, 0.1, 0.0, 0.0, 0.98),
        b: Matrix3x2::new(0.005, 0.0, 0.1, 0.01, 0.0, 0.2),
        c: Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.5),
        q: Matrix3::new(1e-4, 2e-5, 0.0, 2e-5, 4e-4, 1e-5, 0.0, 1e-5, 2e-3),
        r: Matrix2::new(0.04, 0.01, 0.01, 0.09),
    };
    let p0 = Matrix3::new(1.0, 0.1, 0.0, 0.1, 0.5, 0.0, 0.0, 0.0, 0.2);
    let x0 = Vector3::new(0.5, -0.2, 0.1);
    let mut kf = KalmanFilter::new(model, x0, p0, KalmanOptions::default()).unwrap();
    let data = rows(GENERIC);
    assert_eq!(data.len(), 200);
    for r in &data {
        kf.step(&Vector2::new(r[1], r[2]), &Vector2::new(r[3], r[4]))
            .unwrap();
        let (x, p) = (kf.state(), kf.covariance());
        let ours = [
            x[0],
            x[1],
            x[2],
            p[(0, 0)],
            p[(0, 1)],
            p[(0, 2)],
            p[(1, 1)],
            p[(1, 2)],
            p[(2, 2)],
        ];
        for (i, (a, b)) in ours.iter().zip(&r[5..14]).enumerate() {
            assert!(
                (a - b).abs() < TOL,
                "step {} column {}: {a} vs {b}",
                r[0],
                i + 5
            );
        }
    }
}
