//! `bad_input_*`: inputs that once panicked, hung, aborted or returned NaN get a named error
//! carrying the numbers (or, where the answer exists, the answer), and the caps on sizes.

use mav_linear::root_locus::{MAX_LOCUS_POINTS, RootLocusOptions, root_locus};
use mav_linear::time::{Discrete, MAX_SAMPLES, expm};
use mav_linear::{C64, LinearError, MAX_ORDER, StateSpace, TransferFunction};
use nalgebra::{DMatrix, dmatrix};

fn first_order(a: f64) -> StateSpace {
    StateSpace::new(dmatrix![a], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0]).unwrap()
}

fn real(v: &[f64]) -> Vec<C64> {
    v.iter().map(|&x| C64::new(x, 0.0)).collect()
}

/// A system without states (a pure gain D) is valid, but a time response of it has nothing
/// to sample: it panicked in the step kernel ("chunk size must be non-zero").
#[test]
fn bad_input_step_of_a_system_without_states() {
    let sys = StateSpace::new(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, 1),
        DMatrix::zeros(1, 0),
        dmatrix![2.0],
    )
    .unwrap();
    let want = LinearError::Empty {
        states: 0,
        inputs: 1,
        outputs: 1,
    };
    assert_eq!(sys.step(0, 1.0, 10), Err(want.clone()));
    assert_eq!(sys.impulse(0, 1.0, 10), Err(want.clone()));
    assert_eq!(
        want.to_string(),
        "the system is empty: 0 states, 1 inputs, 1 outputs"
    );
    // the same through a hand-built discretisation (its fields are public)
    let disc = Discrete {
        phi: DMatrix::zeros(0, 0),
        gamma: DMatrix::zeros(0, 1),
        c: DMatrix::zeros(1, 0),
        d: dmatrix![2.0],
        dt_s: 0.1,
    };
    let mut y = vec![vec![0.0; 4]];
    assert_eq!(disc.step_into(0, &mut [], &mut y), Err(want.clone()));
    assert_eq!(disc.impulse_into(&[], &mut [], &mut y), Err(want));
}

/// Entries near f64::MAX: the 1-norm overflowed to infinity, which asked for 2^31 squarings
/// (a hang). Now the exponential either exists (nilpotent, see
/// `analytic_expm_of_nilpotent_matrices_near_f64_max`) or is reported as an overflow.
#[test]
fn bad_input_expm_with_entries_near_f64_max() {
    let a = DMatrix::from_element(2, 2, 1e308); // eigenvalues 2e308 and 0
    let e = expm(&a).unwrap_err();
    assert_eq!(
        e,
        LinearError::ExpmOverflow {
            row: 0,
            col: 0,
            largest: 1e308
        }
    );
    assert_eq!(
        e.to_string(),
        "the matrix exponential overflows f64 at (0, 0); the argument's largest entry is 1e308"
    );
}

/// exp(diag(1e300)) is not representable: it returned Ok with every entry NaN.
#[test]
fn bad_input_expm_that_overflows() {
    let a = DMatrix::from_diagonal_element(2, 2, 1e300);
    assert_eq!(
        expm(&a),
        Err(LinearError::ExpmOverflow {
            row: 0,
            col: 0,
            largest: 1e300
        })
    );
    // a discretisation over a long sample time hits it too: exp(100 * 10) = e^1000
    assert_eq!(
        first_order(100.0).step(0, 100.0, 11),
        Err(LinearError::ExpmOverflow {
            row: 0,
            col: 0,
            largest: 1000.0 // the entry A dt of [[A dt, B dt], [0, 0]]
        })
    );
}

/// N^2 = 0 gives exp(N) = I + N: exact answers for entries near f64::MAX, through both
/// routes of the scaling (1-norm finite, and 1-norm overflowing with s > 1023 squarings).
#[test]
fn analytic_expm_of_nilpotent_matrices_near_f64_max() {
    let n1 = dmatrix![0.0, 1e308; 0.0, 0.0];
    // six entries 1e308 in the last column (last row zero): column sum 6e308 overflows
    let n2 = DMatrix::from_fn(7, 7, |i, j| if j == 6 && i < 6 { 1e308 } else { 0.0 });
    for n in [n1, n2] {
        let want = DMatrix::identity(n.nrows(), n.ncols()) + &n;
        let got = expm(&n).unwrap();
        for (g, w) in got.iter().zip(want.iter()) {
            // the Pade step rounds once (relative 1 ulp), the squarings double exactly
            assert!((g - w).abs() <= 4.0 * f64::EPSILON * w.abs(), "{g} vs {w}");
        }
    }
}

/// 2^36 samples aborted the process (a 512 GiB allocation), usize::MAX panicked with a
/// capacity overflow.
#[test]
fn bad_input_step_sample_count_above_the_cap() {
    let sys = first_order(-1.0);
    for n in [MAX_SAMPLES + 1, 1usize << 36, usize::MAX] {
        for r in [sys.step(0, 1.0, n), sys.impulse(0, 1.0, n)] {
            assert_eq!(
                r,
                Err(LinearError::TooLarge {
                    name: "n_samples",
                    size: n,
                    cap: 1_000_000
                })
            );
        }
    }
    assert_eq!(
        sys.step(0, 1.0, 1 << 36).unwrap_err().to_string(),
        "n_samples = 68719476736 is above the cap of 1000000"
    );
    assert_eq!(sys.step(0, 1.0, MAX_SAMPLES).unwrap().t.len(), MAX_SAMPLES);
}

/// An unstable response that leaves the range of f64 returned NaN samples.
#[test]
fn bad_input_step_response_that_overflows() {
    // x' = 10 x + u sampled every 0.1 s: x_k = (e^k - 1)/10 exactly; the first k above
    // f64::MAX = e^709.78 is k = 713 (e^713 / 10 = e^710.70)
    match first_order(10.0).step(0, 100.0, 1001) {
        Err(LinearError::ResponseOverflow {
            kind: "step",
            output: 0,
            sample: 713,
            time_s,
        }) => assert!((time_s - 71.3).abs() < 1e-12, "{time_s}"),
        other => panic!("{other:?}"),
    }
    match first_order(10.0).impulse(0, 100.0, 1001) {
        // impulse x_k = e^k: first above f64::MAX at k = 710
        Err(LinearError::ResponseOverflow {
            kind: "impulse",
            output: 0,
            sample: 710,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
}

/// `Discrete`'s fields are public: matrices that do not fit each other, a non-finite entry or
/// output rows of different lengths are refused instead of indexing out of bounds.
#[test]
fn bad_input_discrete_with_inconsistent_matrices() {
    let good = Discrete::zoh(&first_order(-1.0), 0.1).unwrap();
    let mut x = [0.0; 2];
    let mut y = vec![vec![0.0; 3]];
    let bad = Discrete {
        gamma: DMatrix::zeros(2, 1),
        ..good.clone()
    };
    assert_eq!(
        bad.step_into(0, &mut x, &mut y),
        Err(LinearError::DimensionMismatch {
            name: "Gamma",
            rows: 2,
            cols: 1,
            expected_rows: 1,
            expected_cols: 1
        })
    );
    let bad = Discrete {
        c: DMatrix::zeros(1, 3),
        ..good.clone()
    };
    assert!(matches!(
        bad.impulse_into(&[1.0], &mut x, &mut y),
        Err(LinearError::DimensionMismatch { name: "C", .. })
    ));
    let bad = Discrete {
        phi: dmatrix![f64::NAN],
        ..good.clone()
    };
    assert!(matches!(
        bad.step_into(0, &mut x, &mut y),
        Err(LinearError::NonFinite { name: "Phi", row: 0, col: 0, value }) if value.is_nan()
    ));
    let mut two = vec![vec![0.0; 3], vec![0.0; 2]];
    let two_out = Discrete {
        c: dmatrix![1.0; 1.0],
        d: dmatrix![0.0; 0.0],
        ..good.clone()
    };
    assert_eq!(
        two_out.impulse_into(&[1.0], &mut x, &mut two),
        Err(LinearError::DimensionMismatch {
            name: "output buffer row",
            rows: 2,
            cols: 1,
            expected_rows: 3,
            expected_cols: 1
        })
    );
}

/// `impulse_into` with a scratch longer than 2 n (the docs ask for at least 2 n) indexed past
/// `Phi` and panicked; now it uses the first 2 n entries, as `step_into` does.
#[test]
fn regress_impulse_into_accepts_a_longer_scratch() {
    let disc = Discrete::zoh(&first_order(-1.0), 0.5).unwrap();
    let mut x = [7.0; 5];
    let mut y = vec![vec![0.0; 3]];
    disc.impulse_into(&[1.0], &mut x, &mut y).unwrap();
    // y_k = e^(-0.5 k)
    for (k, v) in y[0].iter().enumerate() {
        assert!((v - (-0.5 * k as f64).exp()).abs() < 1e-15);
    }
}

/// The docs promised an infinite DC gain at a pole in the origin; 1/s gave NaN (0/0 in the
/// complex division), and so did a gain whose factored product overflows on the way.
#[test]
fn bad_input_dc_gain_is_never_nan() {
    let tf = |k: f64, z: &[f64], p: &[f64]| TransferFunction::new(k, real(z), real(p)).unwrap();
    assert_eq!(tf(1.0, &[], &[0.0]).dc_gain(), f64::INFINITY);
    // sign as G(s) for small s > 0: -2 / (s (s + 1)) -> -inf
    assert_eq!(tf(-2.0, &[], &[0.0, -1.0]).dc_gain(), f64::NEG_INFINITY);
    // a zero and a pole at the origin cancel: s (s + 1) / (s (s + 2)) -> 1/2
    assert_eq!(tf(1.0, &[0.0, -1.0], &[0.0, -2.0]).dc_gain(), 0.5);
    // more zeros than poles at the origin: s^2 / (s (s + 1)) -> 0
    assert_eq!(tf(1.0, &[0.0, 0.0], &[0.0, -1.0]).dc_gain(), 0.0);
    // (s + 1e200)^2 / (s + 1e200)^2 = 1: the direct product overflows (1e400)
    let g = tf(1.0, &[-1e200, -1e200], &[-1e200, -1e200]).dc_gain();
    assert!((g - 1.0).abs() < 1e-13, "{g}");
    // unchanged where it was finite: 2 (s + 3) / ((s + 1)(s + 4)) -> 6/4
    assert_eq!(tf(2.0, &[-3.0], &[-1.0, -4.0]).dc_gain(), 1.5);
}

/// A Bode point exactly on a pole gave NaN magnitude and phase (`G(j omega)` divided by
/// zero). It is `+inf` dB, with the phase of the other factors (the mean of the limits from
/// either side); on a zero `-inf` dB; a pole and a zero at the same point cancel.
#[test]
fn bad_input_bode_exactly_on_a_pole_or_a_zero() {
    let j = |w: f64| C64::new(0.0, w);
    // 1/(s^2 + 1), poles +-j. By hand: G(0.5 j) = 1/0.75 (0 deg); at s = j the other factor
    // is 1/(j - (-j)) = 1/(2 j) (-90 deg); G(2 j) = -1/3 (180 deg, unwrapped to -180 from
    // -90). Below the pole the phase is 0, above it -180: -90 is their mean.
    let tf = TransferFunction::new(1.0, vec![], vec![j(1.0), j(-1.0)]).unwrap();
    let b = tf.bode(&[0.5, 1.0, 2.0]);
    assert_eq!(b[1].magnitude_db, f64::INFINITY);
    let phases: Vec<f64> = b.iter().map(|p| p.phase_deg).collect();
    assert_eq!(phases, [0.0, -90.0, -180.0]);
    // Magnitudes beside the pole, by hand: 20 log10(4/3) and 20 log10(1/3); 1e-12 dB is a
    // few ulps.
    assert!((b[0].magnitude_db - 20.0 * (4.0f64 / 3.0).log10()).abs() < 1e-12);
    assert!((b[2].magnitude_db - 20.0 * (1.0f64 / 3.0).log10()).abs() < 1e-12);

    // 1/s at omega = 0: +inf dB; the phase is -90 deg for omega > 0, +90 for omega < 0: 0.
    let integrator = TransferFunction::new(1.0, vec![], real(&[0.0])).unwrap();
    let b = integrator.bode(&[0.0]);
    assert_eq!((b[0].magnitude_db, b[0].phase_deg), (f64::INFINITY, 0.0));

    // (s^2 + 4)/(s + 1) at omega = 2, on the zero 2 j: -inf dB, and the phase of
    // (2 j + 2 j)/(2 j + 1): 90 deg - atan(2) = 26.565... deg (to a few ulps).
    let notch = TransferFunction::new(1.0, vec![j(2.0), j(-2.0)], real(&[-1.0])).unwrap();
    let b = notch.bode(&[2.0]);
    assert_eq!(b[0].magnitude_db, f64::NEG_INFINITY);
    let want = 90.0 - 2f64.atan().to_degrees();
    assert!((b[0].phase_deg - want).abs() < 1e-12, "{}", b[0].phase_deg);

    // 2 (s - j)/(s - j) at omega = 1: the pole and the zero cancel, G = 2 (6.0206 dB, 0 deg).
    let cancelled = TransferFunction::new(2.0, vec![j(1.0)], vec![j(1.0)]).unwrap();
    let b = cancelled.bode(&[1.0]);
    assert!((b[0].magnitude_db - 20.0 * 2f64.log10()).abs() < 1e-12);
    assert_eq!(b[0].phase_deg, 0.0);

    // A zero gain stays zero on a pole: -inf dB, not +inf.
    let zero = TransferFunction::new(0.0, vec![], real(&[0.0])).unwrap();
    assert_eq!(zero.bode(&[0.0])[0].magnitude_db, f64::NEG_INFINITY);
}

/// The root locus of 0/(s + 1) failed with "polynomial coefficient has a non-finite entry
/// NaN" (the default k_max divided by a zero gain); an improper loop returned Ok with only
/// the K = 0 point (every gain skipped as a "degree drop").
#[test]
fn bad_input_root_locus_of_a_zero_or_improper_loop() {
    let opts = RootLocusOptions::default();
    let zero = TransferFunction::new(0.0, vec![], real(&[-1.0])).unwrap();
    let e = root_locus(&zero, &opts).unwrap_err();
    assert!(matches!(
        e,
        LinearError::InvalidParameter { name: "loop gain", value, .. } if value == 0.0
    ));
    assert_eq!(
        e.to_string(),
        "invalid loop gain = 0: must be non-zero (with L = 0 the closed-loop poles are the \
         open-loop poles at every gain)"
    );
    let improper = TransferFunction::new(1.0, real(&[-1.0, -1.0]), real(&[-2.0])).unwrap();
    let e = root_locus(&improper, &opts).unwrap_err();
    assert_eq!(e, LinearError::Improper { zeros: 2, poles: 1 });
    assert_eq!(
        e.to_string(),
        "the loop is improper: 2 zeros and 1 poles (a root locus needs zeros <= poles)"
    );
}

/// The bounds of the tracer: `max_points` above its cap, samples running out before
/// `k_max` (was a silently truncated Ok), a `k_max` at which `K N(s)` overflows.
#[test]
fn bad_input_root_locus_bounds() {
    // L = 1/(s (s + 1)(s + 2)): imaginary-axis crossing at K = 6, so k_max = 3 x 6 = 18
    let l = TransferFunction::new(1.0, vec![], real(&[0.0, -1.0, -2.0])).unwrap();
    let opts = |max_points, k_max| RootLocusOptions {
        max_points,
        k_max,
        ..Default::default()
    };
    assert_eq!(
        root_locus(&l, &opts(MAX_LOCUS_POINTS + 1, None)),
        Err(LinearError::TooLarge {
            name: "max_points",
            size: 1_000_001,
            cap: 1_000_000
        })
    );
    match root_locus(&l, &opts(3, None)) {
        Err(LinearError::LocusPointLimit {
            max_points: 3,
            gain,
            k_max,
        }) => {
            assert!((k_max - 18.0).abs() < 1e-9, "{k_max}");
            assert!(gain > 0.0 && gain < k_max, "{gain}");
        }
        other => panic!("{other:?}"),
    }
    let l10 = TransferFunction::new(10.0, vec![], real(&[-1.0])).unwrap();
    assert!(matches!(
        root_locus(&l10, &opts(4000, Some(1e308))),
        Err(LinearError::InvalidParameter { name: "k_max", value, .. }) if value == 1e308
    ));
    assert!(root_locus(&l10, &opts(4000, Some(1e300))).is_ok());
}

/// Dense matrices built from a smaller input (a companion matrix from a coefficient list,
/// the ZOH matrix of n states and m inputs) are capped at MAX_ORDER.
#[test]
fn bad_input_orders_above_the_cap() {
    let mut den = vec![0.0; MAX_ORDER + 2];
    den[0] = 1.0;
    den[MAX_ORDER + 1] = 1.0; // s^2049 + 1
    assert_eq!(
        TransferFunction::from_coefficients(&[1.0], &den),
        Err(LinearError::TooLarge {
            name: "polynomial degree",
            size: 2049,
            cap: 2048
        })
    );
    let m = MAX_ORDER; // one state and 2048 inputs: n + m = 2049
    let sys = StateSpace::new(
        dmatrix![-1.0],
        DMatrix::from_element(1, m, 1.0),
        dmatrix![1.0],
        DMatrix::zeros(1, m),
    )
    .unwrap();
    assert_eq!(
        sys.step(0, 1.0, 10),
        Err(LinearError::TooLarge {
            name: "states + inputs",
            size: 2049,
            cap: 2048
        })
    );
    // a coefficient over a tiny leading one overflows in the companion matrix
    assert!(matches!(
        TransferFunction::from_coefficients(&[1.0], &[1e-300, 1e10, 1.0]),
        Err(LinearError::NonFinite { row: 0, col: 0, value, .. }) if value == f64::NEG_INFINITY
    ));
}

/// faer 0.24's `generalized_eigen` panicked ("buffer is not large enough") on a 1 x 1 pencil
/// and on one with a complex pair; the invariant zeros of a system without inputs and
/// outputs (the pencil `A - s I`) hit both.
#[test]
fn regress_zeros_of_a_pencil_of_order_1_or_with_a_complex_pair() {
    let bare = |a: DMatrix<f64>| {
        let n = a.nrows();
        StateSpace::new(
            a,
            DMatrix::zeros(n, 0),
            DMatrix::zeros(0, n),
            DMatrix::zeros(0, 0),
        )
        .unwrap()
    };
    assert_eq!(bare(dmatrix![-1.75]).zeros().unwrap(), real(&[-1.75]));
    // [[0, 1], [-1, 0]]: +-i
    let z = bare(dmatrix![0.0, 1.0; -1.0, 0.0]).zeros().unwrap();
    assert_eq!(z, vec![C64::new(0.0, 1.0), C64::new(0.0, -1.0)]);
}

/// The balancing of the eigenvalue kernel looped forever when a column sum overflowed to
/// infinity (`while c > g { c /= 4 }` with c = inf): `poles` hung.
#[test]
fn regress_poles_when_a_column_sum_overflows() {
    let a = dmatrix![1.0, 1.0, 1.0; 1e308, 1.0, 1.0; 1e308, 1.0, 1.0];
    let sys =
        StateSpace::new(a, DMatrix::zeros(3, 1), DMatrix::zeros(1, 3), dmatrix![0.0]).unwrap();
    for r in [sys.poles(), sys.eigen().map(|e| e.values)] {
        match r {
            Ok(p) => assert!(
                p.iter().all(|z| z.re.is_finite() && z.im.is_finite()),
                "{p:?}"
            ),
            Err(e) => assert_eq!(e, LinearError::EigenNotConverged { n: 3 }),
        }
    }
}

/// The balancing of the eigenvalue kernel also looped forever when a scaling factor left the
/// exponent range: row 0's off-diagonal sum is subnormal (2 x 4.9e-324) against a column sum
/// of 2e300, so balancing it takes a factor f = 2^-1035 whose reciprocal, the row's factor,
/// is infinite; row 0 became infinite, column 1's sum with it, and `while c > g { c /= 4 }`
/// never ended (found by the `linear_analysis` fuzz target; a sum that is not finite is now
/// not balanced).
#[test]
fn regress_poles_when_balancing_a_subnormal_row_against_a_huge_column() {
    let eps = f64::from_bits(1); // the smallest subnormal, 4.9e-324
    let a = dmatrix![0.0, eps, eps; 1e300, 0.0, 1.0; 1e300, 1.0, 0.0];
    let sys =
        StateSpace::new(a, DMatrix::zeros(3, 1), DMatrix::zeros(1, 3), dmatrix![0.0]).unwrap();
    // By hand: with a zero diagonal, det(lambda I - A) = lambda^3 - (a01 a10 + a02 a20 +
    // a12 a21) lambda - (a01 a12 a20 + a02 a21 a10) = lambda^3 - (1 + 2 d) lambda - 2 d,
    // d = 1e300 eps = 4.9e-24, which is (lambda + 1)(lambda^2 - lambda - 2 d): the
    // eigenvalues are -1, 1 + 2 d and -2 d, i.e. -1, 1 and 0 to within 1e-23.
    let want = [-1.0, 0.0, 1.0];
    // The eigenvalues are well conditioned once balanced (their matrix has entries of order
    // 1); 1e-12 is a few thousand ulps of 1.
    for r in [sys.poles(), sys.eigen().map(|e| e.values)] {
        let mut p = r.unwrap();
        assert_eq!(p.len(), 3);
        p.sort_by(|x, y| x.re.total_cmp(&y.re));
        for (z, w) in p.iter().zip(want) {
            assert!((z.re - w).abs() < 1e-12 && z.im.abs() < 1e-12, "{p:?}");
        }
    }
}
