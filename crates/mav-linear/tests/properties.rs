//! Property tests: the stability <-> body transformation is an exact rotation (round trip,
//! eigenvalues preserved); the derivative formulas scale as qbar, 1/m and 1/I; transfer
//! functions agree with the state-space frequency response.

use mav_linear::models::{LongitudinalOptions, longitudinal_model};
use mav_linear::{
    Axes, C64, LongitudinalDerivatives, MuConvention, ReferenceCondition, Stability, StateSpace,
    thesis,
};
use nalgebra::DMatrix;
use proptest::prelude::*;

fn derivs() -> impl Strategy<Value = LongitudinalDerivatives> {
    prop::array::uniform12(-10.0f64..10.0).prop_map(|v| LongitudinalDerivatives {
        x_u: v[0] * 0.1,
        x_w: v[1] * 0.1,
        x_q: v[2] * 0.1,
        x_delta_ht: v[3],
        z_u: v[4] * 0.2,
        z_w: v[5] * 0.5,
        z_q: v[6] * 0.1,
        z_delta_ht: v[7],
        m_u: v[8] * 0.1,
        m_w: v[9],
        m_q: v[10],
        m_delta_ht: v[11] * 20.0,
    })
}

fn sorted(sys: &StateSpace) -> Vec<C64> {
    sys.poles().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn prop_stability_body_round_trip(d in derivs(), alpha in -0.6f64..0.6) {
        let s = Axes::<Stability, _>::new(d);
        let back = s.to_body(alpha, MuConvention::Corrected).unwrap().to_stability(alpha).unwrap();
        let (a, b) = (s.get(), back.get());
        for (x, y) in [(a.x_u, b.x_u), (a.x_w, b.x_w), (a.z_u, b.z_u), (a.z_w, b.z_w), (a.x_q, b.x_q),
                       (a.z_q, b.z_q), (a.m_u, b.m_u), (a.m_w, b.m_w), (a.x_delta_ht, b.x_delta_ht),
                       (a.z_delta_ht, b.z_delta_ht), (a.m_q, b.m_q), (a.m_delta_ht, b.m_delta_ht)] {
            prop_assert!((x - y).abs() <= 1e-12 * (1.0 + x.abs()), "{x} vs {y}");
        }
    }

    /// The model in stability axes (U_e = V, W_e = 0, Theta_e = 0) and the model in body axes
    /// (U_e = V cos a, W_e = V sin a, Theta_e = a) are similar matrices: same eigenvalues.
    #[test]
    fn prop_stability_body_preserves_eigenvalues(d in derivs(), alpha in -0.5f64..0.5, v in 5.0f64..40.0) {
        let s = Axes::<Stability, _>::new(d);
        let b = s.to_body(alpha, MuConvention::Corrected).unwrap();
        let rs = ReferenceCondition::level(v, 0.0, 9.81).unwrap();
        let rb = ReferenceCondition::level(v, alpha, 9.81).unwrap();
        let ms = longitudinal_model(&Axes::new(*s.get()), &rs, LongitudinalOptions::default()).unwrap();
        let mb = longitudinal_model(&b, &rb, LongitudinalOptions::default()).unwrap();
        let (ps, pb) = (sorted(&ms), sorted(&mb));
        let scale = 1.0 + ps.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for z in &ps {
            let best = pb.iter().map(|w| (w - z).norm()).fold(f64::INFINITY, f64::min);
            prop_assert!(best <= 1e-7 * scale, "eigenvalue {z} not preserved (nearest {best:.2e})");
        }
    }

    /// Every derivative is proportional to qbar S (at fixed U_e and rho scaling with qbar),
    /// force derivatives scale as 1/m and moment derivatives as 1/I of their axis.
    #[test]
    fn prop_formulas_scale_with_qbar_mass_and_inertia(k in 0.3f64..3.0) {
        let base = thesis::derivative_inputs_printed();
        let lon0 = *base.longitudinal().unwrap().get();
        let lat0 = *base.lateral().unwrap().get();
        let q = mav_linear::DerivativeInputs { qbar_pa: base.qbar_pa * k, ..base };
        let m = mav_linear::DerivativeInputs { mass_kg: base.mass_kg * k, ..base };
        let i = mav_linear::DerivativeInputs {
            ixx_kgm2: base.ixx_kgm2 * k, iyy_kgm2: base.iyy_kgm2 * k, izz_kgm2: base.izz_kgm2 * k, ..base
        };
        let (lq, aq) = (*q.longitudinal().unwrap().get(), *q.lateral().unwrap().get());
        let (lm, am) = (*m.longitudinal().unwrap().get(), *m.lateral().unwrap().get());
        let (li, ai) = (*i.longitudinal().unwrap().get(), *i.lateral().unwrap().get());
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        let lon_f = |d: &LongitudinalDerivatives| [d.x_u, d.x_w, d.x_q, d.x_delta_ht, d.z_u, d.z_w, d.z_q, d.z_delta_ht];
        let lon_m = |d: &LongitudinalDerivatives| [d.m_w, d.m_q, d.m_delta_ht];
        let lat_f = |d: &mav_linear::LateralDerivatives| [d.y_beta, d.y_r, d.y_delta_vt];
        let lat_m = |d: &mav_linear::LateralDerivatives| [d.l_beta, d.l_p, d.l_r, d.l_delta_s, d.n_beta, d.n_p, d.n_r, d.n_delta_vt];
        for (a, b) in lon_f(&lq).iter().zip(lon_f(&lon0)).chain(lon_m(&lq).iter().zip(lon_m(&lon0))) {
            prop_assert!(close(*a, b * k));
        }
        for (a, b) in lat_f(&aq).iter().zip(lat_f(&lat0)).chain(lat_m(&aq).iter().zip(lat_m(&lat0))) {
            prop_assert!(close(*a, b * k));
        }
        for (a, b) in lon_f(&lm).iter().zip(lon_f(&lon0)).chain(lat_f(&am).iter().zip(lat_f(&lat0))) {
            prop_assert!(close(*a, b / k));
        }
        for (a, b) in lon_m(&lm).iter().zip(lon_m(&lon0)).chain(lat_m(&am).iter().zip(lat_m(&lat0))) {
            prop_assert!(close(*a, b));
        }
        for (a, b) in lon_m(&li).iter().zip(lon_m(&lon0)).chain(lat_m(&ai).iter().zip(lat_m(&lat0))) {
            prop_assert!(close(*a, b / k));
        }
        for (a, b) in lon_f(&li).iter().zip(lon_f(&lon0)).chain(lat_f(&ai).iter().zip(lat_f(&lat0))) {
            prop_assert!(close(*a, b));
        }
    }

    /// The factored TF equals C (sI - A)^-1 B + D at random points (two independent routes).
    #[test]
    fn prop_transfer_function_matches_resolvent(seed in prop::array::uniform32(-1.0f64..1.0), w in 0.05f64..20.0) {
        let n = 4;
        let a = DMatrix::from_fn(n, n, |i, j| seed[i * n + j] * 2.0 - if i == j { 1.5 } else { 0.0 });
        let b = DMatrix::from_fn(n, 1, |i, _| seed[16 + i]);
        let c = DMatrix::from_fn(1, n, |_, j| seed[20 + j]);
        let d = DMatrix::from_element(1, 1, if seed[24] > 0.5 { seed[25] } else { 0.0 });
        let sys = StateSpace::new(a.clone(), b.clone(), c.clone(), d.clone()).unwrap();
        let tf = sys.transfer_function(0, 0).unwrap();
        let s = C64::new(seed[26], w);
        let m = DMatrix::<C64>::identity(n, n) * s - a.map(|x| C64::new(x, 0.0));
        let x = m.lu().solve(&b.map(|x| C64::new(x, 0.0))).unwrap();
        let g = (c.map(|x| C64::new(x, 0.0)) * x)[(0, 0)] + d[(0, 0)];
        prop_assert!((tf.eval(s) - g).norm() <= 1e-8 * (1.0 + g.norm()), "{} vs {g}", tf.eval(s));
    }
}

fn lat_derivs() -> impl Strategy<Value = mav_linear::LateralDerivatives> {
    prop::array::uniform15(-10.0f64..10.0).prop_map(|v| mav_linear::LateralDerivatives {
        y_beta: v[0] * 3.0,
        y_p: v[1] * 0.1,
        y_r: v[2] * 0.1,
        y_delta_vt: v[3],
        y_delta_s: v[4] * 0.1,
        l_beta: v[5] * 3.0,
        l_p: v[6] * 2.0,
        l_r: v[7],
        l_delta_vt: v[8],
        l_delta_s: v[9] * 20.0,
        n_beta: v[10],
        n_p: v[11] * 0.1,
        n_r: v[12],
        n_delta_vt: v[13] * 20.0,
        n_delta_s: v[14],
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// derivatives -> state space -> derivatives is the identity (longitudinal and lateral,
    /// with a product of inertia), so a numerical Jacobian can be compared derivative by
    /// derivative.
    #[test]
    fn prop_model_derivative_round_trip(d in derivs(), l in lat_derivs(), alpha in -0.4f64..0.4, ixz in -0.5f64..0.5) {
        use mav_linear::models::{LateralOptions, lateral_derivatives, lateral_model, longitudinal_derivatives};
        let r = ReferenceCondition::level(15.0, alpha, 9.81).unwrap().with_inertia(1.0, 1.3, ixz).unwrap();
        let sys = longitudinal_model(&Axes::new(d), &r, LongitudinalOptions { altitude: true }).unwrap();
        let back = *longitudinal_derivatives(&sys, &r).unwrap().get();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        prop_assert!(close(back.x_q, d.x_q) && close(back.z_q, d.z_q) && close(back.m_u, d.m_u) && close(back.x_u, d.x_u));
        prop_assert!(close(back.z_delta_ht, d.z_delta_ht) && close(back.m_delta_ht, d.m_delta_ht));
        let sys = lateral_model(&Axes::new(l), &r, LateralOptions::default()).unwrap();
        let b = *lateral_derivatives(&sys, &r).unwrap().get();
        for (x, y) in [(b.y_beta, l.y_beta), (b.y_p, l.y_p), (b.y_r, l.y_r), (b.y_delta_vt, l.y_delta_vt),
                       (b.y_delta_s, l.y_delta_s), (b.l_beta, l.l_beta), (b.l_p, l.l_p), (b.l_r, l.l_r),
                       (b.l_delta_vt, l.l_delta_vt), (b.l_delta_s, l.l_delta_s), (b.n_beta, l.n_beta),
                       (b.n_p, l.n_p), (b.n_r, l.n_r), (b.n_delta_vt, l.n_delta_vt), (b.n_delta_s, l.n_delta_s)] {
            prop_assert!((x - y).abs() <= 1e-11 * (1.0 + y.abs()), "{x} vs {y}");
        }
    }

    /// Eigenvectors are checked by their residual |A v - lambda v| (faer).
    #[test]
    fn prop_eigenvector_residuals(seed in prop::array::uniform25(-1.0f64..1.0)) {
        let n = 5;
        let a = DMatrix::from_fn(n, n, |i, j| seed[i * n + j] * 3.0);
        let sys = StateSpace::new(a.clone(), DMatrix::zeros(n, 1), DMatrix::zeros(1, n), DMatrix::zeros(1, 1)).unwrap();
        let e = sys.eigen().unwrap();
        let ac = a.map(|x| C64::new(x, 0.0));
        for k in 0..n {
            let v = e.vectors.column(k).into_owned();
            let res = (&ac * &v - v.clone() * e.values[k]).norm();
            prop_assert!(res <= 1e-12 * n as f64 * (1.0 + a.norm()), "residual {res:e}");
        }
    }
}
