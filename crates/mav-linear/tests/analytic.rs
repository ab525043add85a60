//! `analytic_*`: closed forms; error handling of the validated constructors.

use mav_linear::root_locus::{
    RootLocusOptions, imaginary_axis_crossings, real_axis_break_points, root_locus,
};
use mav_linear::time::expm;
use mav_linear::{C64, LinearError, ModeKind, StateSpace, TransferFunction};
use nalgebra::{DMatrix, dmatrix};

fn ss(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> StateSpace {
    StateSpace::new(a, b, c, d).unwrap()
}

#[test]
fn analytic_expm_rotation_and_diagonal() {
    // exp([[0, w], [-w, 0]] t) = [[cos wt, sin wt], [-sin wt, cos wt]]; large norm exercises squaring
    for &(w, t) in &[(1.0f64, 0.3f64), (7.0, 3.0), (50.0, 2.0)] {
        let e = expm(&(dmatrix![0.0, w; -w, 0.0] * t)).unwrap();
        let (s, c) = (w * t).sin_cos();
        let want = dmatrix![c, s; -s, c];
        assert!((e - want).amax() < 1e-12, "w {w} t {t}");
    }
    let e = expm(&dmatrix![-2.0, 0.0; 0.0, 0.5]).unwrap();
    assert!(
        (e[(0, 0)] - (-2.0f64).exp()).abs() < 1e-15 && (e[(1, 1)] - 0.5f64.exp()).abs() < 1e-14
    );
}

#[test]
fn analytic_first_order_step_and_impulse() {
    // G = 1/(tau s + 1): step y = 1 - exp(-t/tau), impulse y = exp(-t/tau)/tau
    let tau = 0.1;
    let sys = ss(
        dmatrix![-1.0 / tau],
        dmatrix![1.0 / tau],
        dmatrix![1.0],
        dmatrix![0.0],
    );
    let r = sys.step(0, 1.0, 101).unwrap();
    for (t, y) in r.t.iter().zip(&r.y[0]) {
        assert!((y - (1.0 - (-t / tau).exp())).abs() < 1e-14);
    }
    let r = sys.impulse(0, 1.0, 101).unwrap();
    for (t, y) in r.t.iter().zip(&r.y[0]) {
        assert!((y - (-t / tau).exp() / tau).abs() < 1e-12);
    }
}

#[test]
fn analytic_transfer_function_of_canonical_form() {
    // controllable canonical form of (2 s^2 + 3 s + 5) / (s^3 + 4 s^2 + 6 s + 4): the TF
    // coefficients are the matrix entries
    let sys = ss(
        dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; -4.0, -6.0, -4.0],
        dmatrix![0.0; 0.0; 1.0],
        dmatrix![5.0, 3.0, 2.0],
        dmatrix![0.0],
    );
    let tf = sys.transfer_function(0, 0).unwrap();
    for (g, w) in tf.numerator().iter().zip([2.0, 3.0, 5.0]) {
        assert!((g - w).abs() < 1e-12, "{g} vs {w}");
    }
    for (g, w) in tf.denominator().iter().zip([1.0, 4.0, 6.0, 4.0]) {
        assert!((g - w).abs() < 1e-12, "{g} vs {w}");
    }
    // poles of s^3 + 4s^2 + 6s + 4 = (s + 2)(s^2 + 2 s + 2)
    let p = sys.poles().unwrap();
    assert!(
        (p[0] - C64::new(-1.0, 1.0)).norm() < 1e-12 && (p[2] - C64::new(-2.0, 0.0)).norm() < 1e-12
    );
    // with a feedthrough D = 1 the numerator is num + den
    let sys_d = ss(
        sys.a().clone(),
        sys.b().clone(),
        sys.c().clone(),
        dmatrix![1.0],
    );
    let tf = sys_d.transfer_function(0, 0).unwrap();
    for (g, w) in tf.numerator().iter().zip([1.0, 6.0, 9.0, 9.0]) {
        assert!((g - w).abs() < 1e-11, "{g} vs {w}");
    }
    // from_coefficients gives back the same factored form
    let tf2 = TransferFunction::from_coefficients(&[2.0, 3.0, 5.0], &[1.0, 4.0, 6.0, 4.0]).unwrap();
    let s = C64::new(0.3, 1.7);
    assert!((tf2.eval(s) - sys.transfer_function(0, 0).unwrap().eval(s)).norm() < 1e-12);
}

#[test]
fn analytic_second_order_mode_characteristics() {
    // x'' + 2 zeta w x' + w^2 x = 0 with zeta = 0.3, w = 2
    let (z, w) = (0.3, 2.0);
    let sys = ss(
        dmatrix![0.0, 1.0, 0.0, 0.0; -w * w, -2.0 * z * w, 0.0, 0.0; 0.0, 0.0, -0.5, 0.0; 0.0, 0.0, 0.0, -20.0],
        DMatrix::zeros(4, 1),
        DMatrix::identity(4, 4),
        DMatrix::zeros(4, 1),
    );
    let m = mav_linear::longitudinal_modes(&sys).unwrap();
    // rule: the two largest-modulus roots (-20 and the pair member...) form the short period
    let sp: Vec<_> = m.all(ModeKind::ShortPeriod).collect();
    let ph: Vec<_> = m.all(ModeKind::Phugoid).collect();
    assert_eq!(sp.len() + ph.len(), 3, "{m:?}");
    let osc = m.modes.iter().find(|x| x.is_oscillatory()).unwrap();
    assert!((osc.damping_ratio() - z).abs() < 1e-12);
    assert!((osc.natural_frequency() - w).abs() < 1e-12);
    assert!((osc.damped_frequency() - w * (1.0 - z * z).sqrt()).abs() < 1e-12);
    assert!((osc.time_to_half().unwrap() - 2f64.ln() / (z * w)).abs() < 1e-12);
    assert!(osc.time_to_double().is_none());
}

#[test]
fn analytic_root_locus_third_order() {
    // L = 1/(s (s + 1)(s + 2)): crossing at w = sqrt 2 with K = 6; break-away at
    // s = -1 + 1/sqrt 3 with K = 2/(3 sqrt 3)
    let l = TransferFunction::new(
        1.0,
        vec![],
        vec![C64::new(0.0, 0.0), C64::new(-1.0, 0.0), C64::new(-2.0, 0.0)],
    )
    .unwrap();
    let c = imaginary_axis_crossings(&l).unwrap();
    assert_eq!(c.len(), 1);
    assert!((c[0].gain - 6.0).abs() < 1e-10 && (c[0].s.im - 2f64.sqrt()).abs() < 1e-10);
    let b = real_axis_break_points(&l).unwrap();
    assert_eq!(b.len(), 1);
    assert!((b[0].s.re - (-1.0 + 1.0 / 3f64.sqrt())).abs() < 1e-10);
    assert!((b[0].gain - 2.0 / (3.0 * 3f64.sqrt())).abs() < 1e-10);
    // the traced locus samples the critical gains and every point satisfies 1 + K L = 0
    let rl = root_locus(&l, &RootLocusOptions::default()).unwrap();
    assert!(rl.points.iter().any(|p| p.gain == c[0].gain));
    for p in rl.points.iter().skip(1) {
        for r in &p.roots {
            let res = C64::new(1.0, 0.0) + l.eval(*r) * p.gain;
            let scale = 1.0 + (l.eval(*r) * p.gain).norm();
            assert!(
                res.norm() < 1e-7 * scale || r.norm() < 1e-9,
                "K {} root {r}",
                p.gain
            );
        }
    }
    // branch continuity: no root jumps more than the step rule allows (5 % of 1 + |r|) away
    // from the critical points
    for w in rl.points.windows(2) {
        for (a, b) in w[0].roots.iter().zip(&w[1].roots) {
            assert!(
                (b - a).norm() <= 0.2 * (1.0 + a.norm()),
                "jump at K {}",
                w[1].gain
            );
        }
    }
}

#[test]
fn analytic_bode_first_order() {
    // 1/(s + 1): -3.0103 dB and -45 deg at w = 1
    let tf = TransferFunction::new(1.0, vec![], vec![C64::new(-1.0, 0.0)]).unwrap();
    let b = tf.bode(&[0.01, 1.0, 100.0]);
    assert!((b[1].magnitude_db + 10.0 * 2f64.log10()).abs() < 1e-12);
    assert!((b[1].phase_deg + 45.0).abs() < 1e-12);
    assert!((b[2].phase_deg + 90.0).abs() < 0.6);
}

#[test]
fn analytic_errors_carry_the_numbers() {
    let e = StateSpace::new(
        DMatrix::zeros(2, 2),
        DMatrix::zeros(3, 1),
        DMatrix::zeros(1, 2),
        DMatrix::zeros(1, 1),
    );
    assert_eq!(
        e,
        Err(LinearError::DimensionMismatch {
            name: "B",
            rows: 3,
            cols: 1,
            expected_rows: 2,
            expected_cols: 1
        })
    );
    let mut a = DMatrix::zeros(2, 2);
    a[(1, 0)] = f64::NAN;
    match StateSpace::new(
        a,
        DMatrix::zeros(2, 1),
        DMatrix::zeros(1, 2),
        DMatrix::zeros(1, 1),
    ) {
        Err(LinearError::NonFinite {
            name: "A",
            row: 1,
            col: 0,
            value,
        }) => assert!(value.is_nan()),
        other => panic!("{other:?}"),
    }
    let sys = ss(dmatrix![-1.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]);
    assert!(matches!(
        sys.transfer_function(1, 0),
        Err(LinearError::IndexOutOfRange {
            kind: "input",
            index: 1,
            count: 1
        })
    ));
    assert!(matches!(
        sys.step(0, -1.0, 10),
        Err(LinearError::InvalidParameter {
            name: "t_final_s",
            ..
        })
    ));
    assert!(matches!(
        sys.transfer_function_by_label("x", "y0"),
        Err(LinearError::UnknownLabel { .. })
    ));
    let msg = LinearError::DimensionMismatch {
        name: "C",
        rows: 1,
        cols: 3,
        expected_rows: 1,
        expected_cols: 2,
    }
    .to_string();
    assert_eq!(msg, "matrix C is 1x3, expected 1x2");
}

#[test]
fn analytic_realisation_round_trip_and_closed_loop() {
    // (2 s + 3)/(s^2 + 3 s + 2) -> state space -> TF gives back the same coefficients
    let tf = TransferFunction::from_coefficients(&[2.0, 3.0], &[1.0, 3.0, 2.0]).unwrap();
    let back = tf
        .to_state_space()
        .unwrap()
        .transfer_function(0, 0)
        .unwrap();
    for (a, b) in back.numerator().iter().zip([2.0, 3.0]) {
        assert!((a - b).abs() < 1e-12);
    }
    // closed loop of L = 1/(s (s + 2)) with K = 1: 1/(s^2 + 2 s + 1), double pole at -1
    let l =
        TransferFunction::new(1.0, vec![], vec![C64::new(0.0, 0.0), C64::new(-2.0, 0.0)]).unwrap();
    let cl = mav_linear::root_locus::closed_loop(&l, 1.0).unwrap();
    for (a, b) in cl.denominator().iter().zip([1.0, 2.0, 1.0]) {
        assert!((a - b).abs() < 1e-7, "{a} vs {b}");
    }
    assert!((cl.dc_gain() - 1.0).abs() < 1e-7);
}

#[test]
fn analytic_large_system_uses_qz_path() {
    // 14 states (above the small-kernel limit): a chain of first-order lags 1/(s + k) feeding
    // each other, observed at the end, plus a feedthrough path; compare the factored TF with
    // the resolvent C (sI - A)^-1 B at a few points
    let n = 14;
    let a = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            -(1.0 + i as f64 * 0.5)
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let b = DMatrix::from_fn(n, 1, |i, _| if i < 2 { 1.0 } else { 0.0 });
    let c = DMatrix::from_fn(1, n, |_, j| if j == n - 1 || j == 3 { 1.0 } else { 0.0 });
    let sys = ss(a.clone(), b.clone(), c.clone(), DMatrix::zeros(1, 1));
    let tf = sys.transfer_function(0, 0).unwrap();
    for s in [C64::new(0.1, 0.7), C64::new(-0.3, 2.0), C64::new(1.0, 0.0)] {
        let m = DMatrix::<C64>::identity(n, n) * s - a.map(|x| C64::new(x, 0.0));
        let x = m.lu().solve(&b.map(|x| C64::new(x, 0.0))).unwrap();
        let g = (c.map(|x| C64::new(x, 0.0)) * x)[(0, 0)];
        assert!(
            (tf.eval(s) - g).norm() <= 1e-8 * g.norm(),
            "{} vs {g}",
            tf.eval(s)
        );
    }
}

#[test]
fn analytic_select_recovers_a_decoupled_block() {
    // block-diagonal 9-state model: longitudinal (4) + lateral (5) from the thesis tables;
    // selecting the lateral labels gives back exactly the lateral model
    use mav_linear::models::{
        LateralOptions, LongitudinalOptions, lateral_model, longitudinal_model,
    };
    use mav_linear::{MuConvention, thesis};
    let r = thesis::reference_condition();
    let lon = longitudinal_model(
        &thesis::table_4_2(MuConvention::AsPrinted),
        &r,
        LongitudinalOptions::default(),
    )
    .unwrap();
    let lat = lateral_model(&thesis::table_4_3(), &r, LateralOptions::default()).unwrap();
    let mut a = DMatrix::zeros(9, 9);
    a.view_mut((0, 0), (4, 4)).copy_from(lon.a());
    a.view_mut((4, 4), (5, 5)).copy_from(lat.a());
    let mut b = DMatrix::zeros(9, 3);
    b.view_mut((0, 0), (4, 1)).copy_from(lon.b());
    b.view_mut((4, 1), (5, 2)).copy_from(lat.b());
    let labels = ["u", "w", "q", "theta", "beta", "p", "r", "phi", "psi"];
    let full = StateSpace::new(a, b, DMatrix::identity(9, 9), DMatrix::zeros(9, 3))
        .unwrap()
        .with_labels(&labels, &["delta_ht", "delta_vt", "delta_s"], &labels)
        .unwrap();
    let states = ["beta", "p", "r", "phi", "psi"];
    let sub = full
        .select(&states, &["delta_vt", "delta_s"], &states)
        .unwrap();
    assert_eq!(sub, lat);
    assert!(matches!(
        full.select(&["v"], &[], &[]),
        Err(LinearError::UnknownLabel { .. })
    ));
}
