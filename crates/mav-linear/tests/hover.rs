//! The linearisation on the rotation-vector attitude state (`linearize_rotation`,
//! `linearize_hover`) and the hover modes (`hover_modes`), on the thesis preset in still air:
//! against the Euler-angle linearisation at the 15 m/s level trim of thesis Table 3.1, and at
//! the hover trim of the design variant of docs/vtol.md (stators ±0.8 rad, thrust to 8 N;
//! the preset's stators cannot hold the motor torque in hover).
#![cfg(feature = "nonlinear")]

use mav_aero::ComponentBuildUp;
use mav_aero::thesis::thesis_mav;
use mav_dynamics::environment::{Atmosphere, Calm, ConstantDensity};
use mav_dynamics::frames::{Body, Rot, Vec3};
use mav_dynamics::{Aircraft, State, System};
use mav_linear::nonlinear::{
    LinearizeOptions, full, linearize, linearize_hover, linearize_rotation, linearize_trim,
    rotation,
};
use mav_linear::{LinearError, ModeKind, hover_modes};
use mav_trim::{
    Hover, Level, SteadyTrim, TransitionOptions, TrimCondition, TrimOptions, trim, trim_hover,
};
use nalgebra::{DMatrix, Quaternion, UnitQuaternion, Vector3};

type Craft = Aircraft<ComponentBuildUp, Calm, ConstantDensity>;

fn aircraft() -> Craft {
    let v = thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

/// The hover trim of the design variant (docs/vtol.md, "Hover trim and the transition
/// corridor"), 10 m up, the belly (body z) to the north.
fn hover(ac: &Craft) -> SteadyTrim {
    let mut o = TransitionOptions::default();
    o.limits.delta_s_rad = [-0.8, 0.8];
    o.limits.thrust_n = [0.0, 8.0];
    trim_hover(
        ac,
        &Hover {
            altitude_m: 10.0,
            heading_rad: 0.0,
        },
        &o,
    )
    .unwrap()
}

/// The central differences are accurate to about 1e-9 absolute on this model
/// (tests/nonlinear.rs, "TIGHT"); 1e-8 leaves 10 x.
const FD_ABS: f64 = 1e-8;

/// The 15 m/s level trim at 100 m (thesis Table 3.1's cruise).
fn level_trim(ac: &Craft) -> mav_trim::TrimPoint {
    trim(
        ac,
        &TrimCondition::level(Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
        &TrimOptions::default(),
    )
    .unwrap()
}

/// At the 15 m/s level trim (thesis Table 3.1) both charts describe the same dynamics: with
/// the Euler-rate map derived by hand, `d delta = E d(phi, theta, psi)`,
///
/// ```text
/// E = [1, 0, -sin theta; 0, cos phi, sin phi cos theta; 0, -sin phi, cos phi cos theta]
/// ```
///
/// (the body-axis rotation of a small Euler increment, the matrix of `p, q, r` from the
/// Euler rates), `x_rot = T x_euler` with `T = diag(I6, E, I3)`, so `A_rot = T A_euler T^-1`
/// and `B_rot = T B_euler` (exact at a point where the attitude rates vanish, as here: the
/// second derivative of the coordinate change meets a zero rate). The eigenvalues agree too.
#[test]
fn analytic_rotation_and_euler_linearisations_agree_at_cruise() {
    let ac = aircraft();
    let p = level_trim(&ac);
    let o = LinearizeOptions::default();
    let euler = linearize_trim(&ac, &p, &o).unwrap();
    let rot = linearize_rotation(&ac, &p.state, &p.controls, &o).unwrap();
    let e = p.state.euler();
    let (sf, cf) = e.roll_rad.sin_cos();
    let (st, ct) = e.pitch_rad.sin_cos();
    let mut t = DMatrix::<f64>::identity(12, 12);
    let em = [[1.0, 0.0, -st], [0.0, cf, sf * ct], [0.0, -sf, cf * ct]];
    for i in 0..3 {
        for j in 0..3 {
            t[(6 + i, 6 + j)] = em[i][j];
        }
    }
    let t_inv = t.clone().try_inverse().unwrap();
    let a_expected = &t * euler.system.a() * &t_inv;
    let b_expected = &t * euler.system.b();
    for (name, got, want) in [
        ("A", rot.system.a(), &a_expected),
        ("B", rot.system.b(), &b_expected),
    ] {
        for i in 0..got.nrows() {
            for j in 0..got.ncols() {
                let (g, w) = (got[(i, j)], want[(i, j)]);
                assert!(
                    (g - w).abs() <= FD_ABS * (1.0 + w.abs()),
                    "{name}[{i}, {j}]: rotation {g}, T A T^-1 {w}"
                );
            }
        }
    }
    // The eigenvalues (both sorted by the crate rule): 1e-6 relative of the modulus, the
    // FD error of 1e-8 amplified by the conditioning of the phugoid and spiral roots.
    let (pe, pr) = (euler.system.poles().unwrap(), rot.system.poles().unwrap());
    assert_eq!(pe.len(), pr.len());
    for (a, b) in pe.iter().zip(pr.iter()) {
        assert!(
            (a - b).norm() <= 1e-6 * (1.0 + a.norm()),
            "Euler {a}, rotation {b}"
        );
    }
    // straight flight: the rotation-vector rates of the residual are the body rates, 0
    for k in [rotation::ROT_X, rotation::ROT_Y, rotation::ROT_Z] {
        assert!(rot.residual[k].abs() < 1e-12, "{:?}", rot.residual);
    }
}

/// At hover (pitch 90 deg, where the Euler linearisation refuses) the kinematic rows are
/// exact: `delta' = omega` (no reference rate), and with body x up and the belly north,
/// `north' = w`, `east' = v`, `h' = u`; the gravity of a tilt is `v' = g rot_z`,
/// `w' = -g rot_y` (`g_body = Exp(-delta) (-g, 0, 0)`, the thrust fixed in body axes). The
/// residual is zero at the trim (its tolerance is 1e-11).
#[test]
fn analytic_hover_kinematic_rows_are_exact() {
    let ac = aircraft();
    let h = hover(&ac);
    // the Euler linearisation refuses this attitude
    assert!(matches!(
        linearize(&ac, &h.state, &h.controls, &LinearizeOptions::default()),
        Err(LinearError::InvalidParameter { name: "theta", .. })
    ));
    let lin = linearize_hover(&ac, &h, &LinearizeOptions::default()).unwrap();
    let (a, b) = (lin.system.a(), lin.system.b());
    use rotation::*;
    let g = ac.gravity_mps2();
    let mut expected = [[0.0; 12]; 12];
    expected[ROT_X][P] = 1.0;
    expected[ROT_Y][Q] = 1.0;
    expected[ROT_Z][R] = 1.0;
    expected[NORTH][W] = 1.0;
    expected[EAST][V] = 1.0;
    expected[H][U] = 1.0;
    for i in [ROT_X, ROT_Y, ROT_Z, NORTH, EAST, H] {
        for j in 0..12 {
            assert!(
                (a[(i, j)] - expected[i][j]).abs() <= 1e-12,
                "A[{i}, {j}] = {}",
                a[(i, j)]
            );
        }
        for k in 0..4 {
            assert_eq!(b[(i, k)], 0.0, "B[{i}, {k}]");
        }
    }
    assert!((a[(V, ROT_Z)] - g).abs() <= FD_ABS * g, "{}", a[(V, ROT_Z)]);
    assert!((a[(W, ROT_Y)] + g).abs() <= FD_ABS * g, "{}", a[(W, ROT_Y)]);
    for (k, r) in lin.residual.iter().enumerate() {
        assert!(r.abs() < 1e-10, "residual {k} = {r}");
    }
    assert_eq!(lin.evaluations, 2 * (12 + 4) + 1 + 6);
}

/// The rate of the rotation vector of `R = R0 Exp(delta)` from the model's quaternion
/// derivative, to first order: `omega = 2 vec(conj(q) q')`, `delta' = omega + delta x omega / 2`.
fn delta_rate(q: UnitQuaternion<f64>, dq: Quaternion<f64>, delta: &Vector3<f64>) -> Vector3<f64> {
    let omega = (q.quaternion().conjugate() * dq).imag() * 2.0;
    omega + delta.cross(&omega) * 0.5
}

/// The model's own derivative at perturbed hover states (built here with nalgebra's
/// `Exp`, not the code under test) matches `A dx + B du`: the second-order terms at
/// `|dx| = 1e-4` (g |delta|^2, the duct drag's rho u^2 S / m, the wing-body's rho |v|^2 S C / m
/// at rest, the rates' delta x omega) are below 1e-7; 1e-6 is under 1e-2 of the smallest
/// first-order term each perturbation drives (8e-6 m/s^2 of X_q q).
///
/// No case combines a heave `u` with a sideways `v`: the model's duct inflow `V cos alpha`
/// (thesis eq 3.14, `alpha = atan2(w, u)`) counts a sideways velocity as inflow, `|v|` at
/// `u = w = 0`, a kink at rest that no linearisation follows (docs/vtol.md, "Linearisation
/// about hover": `u = v = 1e-4` gives a `u'` 2.3e-5 off, 40 % of the heave term).
#[test]
fn analytic_hover_linearisation_predicts_the_models_derivative() {
    let ac = aircraft();
    let h = hover(&ac);
    let lin = linearize_hover(&ac, &h, &LinearizeOptions::default()).unwrap();
    let q0 = *h.state.attitude.quaternion();
    let s = 1e-4;
    let cases: [[f64; 12]; 4] = [
        [s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, -s, s, 0.0, s, 0.0, 0.0, -s, s, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, s, -s, s, s, 0.0, 0.0, 1.0, -1.0, 0.5],
        [s, 0.0, -s, -s, s, s, s, s, -s, 0.3, 0.2, -0.1],
    ];
    for dx in cases {
        let delta = Vector3::new(dx[6], dx[7], dx[8]);
        let q = q0 * UnitQuaternion::from_scaled_axis(delta);
        let p0 = h.state.position_ned;
        let state = State {
            position_ned: Vec3::new(p0.north() + dx[9], p0.east() + dx[10], p0.down() - dx[11]),
            velocity_body: Vec3::<Body>::new(dx[0], dx[1], dx[2]),
            attitude: Rot::from_quaternion(q),
            rates_body: Vec3::new(dx[3], dx[4], dx[5]),
        };
        let d = ac.derivative(0.0, &state.to_vector(), &h.controls).unwrap();
        let k = State::ATTITUDE;
        let dq = Quaternion::new(d[k], d[k + 1], d[k + 2], d[k + 3]);
        let dd = delta_rate(q, dq, &delta);
        let model = [
            d[State::VELOCITY],
            d[State::VELOCITY + 1],
            d[State::VELOCITY + 2],
            d[State::RATES],
            d[State::RATES + 1],
            d[State::RATES + 2],
            dd.x,
            dd.y,
            dd.z,
            d[State::POSITION],
            d[State::POSITION + 1],
            -d[State::POSITION + 2],
        ];
        let linear = lin.system.a() * DMatrix::from_column_slice(12, 1, &dx);
        for i in 0..12 {
            let want = lin.residual[i] + linear[i];
            assert!(
                (model[i] - want).abs() < 1e-6,
                "{dx:?}: state {} model {} linear {want}",
                rotation::STATES[i],
                model[i]
            );
        }
    }
}

/// Heave in hover is the duct drag's damping: the tails and stators in the fan's flow drag
/// `D = T - m g` (the hover balance) with `D ~ q_exit = rho V_exit^2 / 2`, `V_exit = u +
/// sqrt(T / (rho A))` (thesis eq 3.14), so `X_u = -2 D / (m V_exit)`: the heave root is
/// `-2 (T - m g) / (m V_exit)`. The rest of the hover roots come by group: the spin (no rate
/// damping about the fan axis: two zeros), each tilt with its translation (the rate
/// subsidence and two zeros: tilt -> velocity -> position, with no restoring moment), the
/// horizontal position (two zeros) and the altitude (one).
#[test]
fn analytic_hover_modes_heave_is_the_duct_drag_damping() {
    let ac = aircraft();
    let h = hover(&ac);
    let lin = linearize_hover(&ac, &h, &LinearizeOptions::default()).unwrap();
    let modes = hover_modes(&lin.system).unwrap();
    let m = ac.mass().mass_kg();
    let t = h.controls.thrust_n;
    let rho = ConstantDensity::SEA_LEVEL.density_kgpm3(10.0);
    let v_exit = ac.aero().duct_flow(0.0, 0.0, rho, t).exit_mps;
    let heave = -2.0 * (t - m * ac.gravity_mps2()) / (m * v_exit);
    let got = modes.get(ModeKind::Heave).unwrap().eigenvalue;
    // 1e-8 relative: the FD error (1e-9 absolute) and the trim's residual (1e-11)
    assert!(
        (got.re - heave).abs() <= 1e-8 * heave.abs() && got.im == 0.0,
        "heave {got}, closed form {heave}"
    );
    let a = lin.system.a();
    let roots = |k: ModeKind| {
        let mut r: Vec<f64> = modes
            .all(k)
            .map(|m| {
                assert_eq!(m.eigenvalue.im, 0.0, "{k:?}");
                m.eigenvalue.re
            })
            .collect();
        r.sort_by(f64::total_cmp);
        r
    };
    use rotation::{Q, R};
    assert_eq!(roots(ModeKind::Spin), [0.0, 0.0]);
    assert_eq!(roots(ModeKind::TiltBodyY), [a[(Q, Q)], 0.0, 0.0]);
    assert_eq!(roots(ModeKind::TiltBodyZ), [a[(R, R)], 0.0, 0.0]);
    assert_eq!(roots(ModeKind::Position), [0.0, 0.0]);
    assert_eq!(roots(ModeKind::Altitude), [0.0]);
    assert_eq!(modes.modes.len(), 12);
    assert!(
        a[(Q, Q)] < -1.0 && a[(R, R)] < -1.0,
        "{} {}",
        a[(Q, Q)],
        a[(R, R)]
    );
}

/// A non-finite operating point (velocity, attitude, input) is an error with the number and
/// its place, never a panic; a system that is not on the hover state is refused by
/// `hover_modes` with the offending label or size.
#[test]
fn bad_input_non_finite_hover_state_and_wrong_system() {
    let ac = aircraft();
    let h = hover(&ac);
    let o = LinearizeOptions::default();
    let mut s = h.state;
    s.velocity_body = Vec3::new(f64::NAN, 0.0, 0.0);
    match linearize_rotation(&ac, &s, &h.controls, &o) {
        Err(LinearError::NonFinite { row, value, .. }) => {
            assert_eq!(row, full::U);
            assert!(value.is_nan());
        }
        other => panic!("{other:?}"),
    }
    let mut s = h.state;
    s.attitude = Rot::from_quaternion(UnitQuaternion::new_unchecked(Quaternion::new(
        f64::INFINITY,
        0.0,
        0.0,
        0.0,
    )));
    match linearize_rotation(&ac, &s, &h.controls, &o) {
        Err(LinearError::NonFinite { row, value, .. }) => {
            assert_eq!(row, rotation::ROT_X);
            assert_eq!(value, f64::INFINITY);
        }
        other => panic!("{other:?}"),
    }
    let mut c = h.controls;
    c.thrust_n = f64::NEG_INFINITY;
    match linearize_rotation(&ac, &h.state, &c, &o) {
        Err(LinearError::NonFinite { row, value, .. }) => {
            assert_eq!(row, full::N_STATES + full::THRUST);
            assert_eq!(value, f64::NEG_INFINITY);
        }
        other => panic!("{other:?}"),
    }
    let bad = LinearizeOptions {
        step_factor: 0.0,
        ..o
    };
    assert!(matches!(
        linearize_hover(&ac, &h, &bad),
        Err(LinearError::InvalidParameter {
            name: "step_factor",
            ..
        })
    ));
    // the Euler linearisation of a cruise trim has phi where hover_modes wants rot_x
    let p = level_trim(&ac);
    let euler = linearize_trim(&ac, &p, &o).unwrap();
    match hover_modes(&euler.system) {
        Err(LinearError::UnknownLabel { label, .. }) => assert_eq!(label, "phi"),
        other => panic!("{other:?}"),
    }
    let lon = euler.longitudinal(Default::default()).unwrap();
    assert!(matches!(
        hover_modes(&lon),
        Err(LinearError::DimensionMismatch { rows: 4, .. })
    ));
}
