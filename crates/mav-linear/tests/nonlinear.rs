//! The numerical linearisation of the nonlinear 6-DOF model (`mav-dynamics`) about `mav-trim`
//! trim points against the thesis's analytic derivatives fed from the same aero model
//! (`mav_linear::aero_derivatives`, `TailFactor::Consistent`).
//!
//! What the thesis's formulas neglect, and our model has (each is computed here from the
//! model's pieces and added to the formula before the tight comparison; its size at the
//! thesis level trim is in docs/validation.md):
//!
//! 1. duct-flow dependence on the velocity: the formulas scale the tail/stator forces with
//!    `N_d qbar` (so `dq_t/du_s = 2 q_t / V`, `dq_t/dw_s = 0`, and `M_u = 0` by Table 4.1);
//!    the model has `q_t = rho (u_b + v_i)^2 / 2` (`V cos alpha + sqrt(T/(rho A))`, eq 3.14),
//!    so `dq_t/du_s = rho V_exit cos alpha_e`, `dq_t/dw_s = -rho V_exit sin alpha_e`.
//!    Affects X_u, Z_u, M_u, X_w, Z_w, M_w.
//! 2. tail forces rotating with the wind: X_w and Z_w use the total C_L, C_D (tail included)
//!    as if the tail force turned with alpha; in the model it is fixed in body axes (the duct
//!    flow is along body x), so only the wing-body lift and drag rotate. Affects X_w, Z_w.
//! 3. drag rotation with sideslip: `Y_beta = C_y,beta qS/m` omits the `-C_D,WB qS/m` of the
//!    wind-axis drag turned by beta. Affects Y_beta.
//!
//! Zero in both (nothing to exclude): Y_p (the VT sees only `r l_VT / V`, eq 4.28), the
//! alpha-dot and beta-dot terms (the model is quasi-steady), L_dVT, N_dS, Y_dS.
//! The thrust column and the couplings between the decoupled sets are outside the formulas.
#![cfg(feature = "nonlinear")]

use mav_aero::ComponentBuildUp;
use mav_aero::thesis::thesis_mav;
use mav_dynamics::Aircraft;
use mav_dynamics::environment::{Calm, ConstantDensity};
use mav_linear::aero_derivatives::{TailFactor, derivative_inputs_at_trim};
use mav_linear::models::{LongitudinalOptions, longitudinal_model};
use mav_linear::nonlinear::{
    Linearization, LinearizeOptions, full, linearize, linearize_lateral, linearize_trim,
};
use mav_linear::{
    Axes, LateralDerivatives, LongitudinalDerivatives, ModeKind, MuConvention, longitudinal_modes,
    thesis,
};
use mav_trim::{Climb, TrimCondition, TrimOptions, TrimPoint, trim};
use proptest::prelude::*;

type Craft = Aircraft<ComponentBuildUp, Calm, ConstantDensity>;

fn aircraft() -> Craft {
    let v = thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

fn trimmed(ac: &Craft, v: f64, climb: f64) -> TrimPoint {
    trim(
        ac,
        &TrimCondition::climb(Climb {
            airspeed_mps: v,
            altitude_m: 100.0,
            climb_rate_mps: climb,
        }),
        &TrimOptions::default(),
    )
    .unwrap()
}

/// Numerical (body -> stability) and analytic (stability) longitudinal derivatives, and the
/// analytic ones with the neglected terms 1 and 2 added.
struct Lon {
    numerical: LongitudinalDerivatives,
    formula: LongitudinalDerivatives,
    corrected: LongitudinalDerivatives,
}

/// Numerical and analytic lateral derivatives (body axes), and the analytic ones with term 3.
struct Lat {
    numerical: LateralDerivatives,
    formula: LateralDerivatives,
    corrected: LateralDerivatives,
}

fn compare(ac: &Craft, p: &TrimPoint) -> (Lon, Lat, Linearization) {
    let lin = linearize_trim(ac, p, &LinearizeOptions::default()).unwrap();
    let alpha = p.alpha_rad;
    let numerical = *lin
        .longitudinal_derivatives()
        .unwrap()
        .to_stability(alpha)
        .unwrap()
        .get();
    let di = derivative_inputs_at_trim(ac, p, TailFactor::Consistent).unwrap();
    let formula = *di.longitudinal().unwrap().get();
    // the model's pieces (module docs)
    let spec = ac.aero().spec();
    let out = ac.outputs(0.0, &p.state, &p.controls).unwrap();
    let (v, rho) = (out.air.airspeed_mps, out.density_kgpm3);
    let duct = ac.aero().duct_flow(v, alpha, rho, p.controls.thrust_n);
    let (s, c) = alpha.sin_cos();
    let nd = di.tail_factor;
    let qbar = di.qbar_pa;
    let (area, span) = (di.wing_area_m2, di.span_m);
    let (m, iyy) = (di.mass_kg, di.iyy_kgm2);
    let dcl = nd * (di.cl_ht * c - di.tail_stator_drag * s);
    let dcd = nd * (di.tail_stator_drag * c + di.cl_ht * s);
    let (fx, fz) = (-dcd * area / nd, -dcl * area / nd); // tail force per unit q_t, stability axes
    let cm_ht = spec
        .horizontal_tail
        .moment
        .as_ref()
        .unwrap()
        .eval(p.controls.surfaces.delta_ht_rad)
        .unwrap()
        .value;
    let mt = cm_ht * area * span; // HT pitching moment per unit q_t at q = 0
    let du = rho * duct.exit_mps * c - 2.0 * duct.dynamic_pressure_pa / v;
    let dw = -rho * duct.exit_mps * s;
    let k = qbar * area / (m * v);
    let corrected = LongitudinalDerivatives {
        x_u: formula.x_u + fx * du / m,
        z_u: formula.z_u + fz * du / m,
        m_u: formula.m_u + mt * du / iyy,
        x_w: formula.x_w + fx * dw / m - dcl * k,
        z_w: formula.z_w + fz * dw / m + dcd * k,
        m_w: formula.m_w + mt * dw / iyy,
        ..formula
    };
    let lat_num = *lin.lateral_derivatives().unwrap().get();
    let lat_f = *di.lateral().unwrap().get();
    let lat_c = LateralDerivatives {
        y_beta: lat_f.y_beta - di.cd_wb * qbar * area / m,
        ..lat_f
    };
    (
        Lon {
            numerical,
            formula,
            corrected,
        },
        Lat {
            numerical: lat_num,
            formula: lat_f,
            corrected: lat_c,
        },
        lin,
    )
}

/// Agreement of the numerical Jacobian (central differences, eps^(1/3) steps: about 1e-9
/// absolute, 2e-10 relative measured at the thesis trim) and the formulas with the named
/// terms: relative 1e-8 of the entry plus 1e-7 absolute (for the zero entries Y_p, Y_dS,
/// L_dVT, N_dS, read back through `a V - W_e`).
const TIGHT_REL: f64 = 1e-8;
const TIGHT_ABS: f64 = 1e-7;

fn check_all(
    num: &[(&'static str, f64)],
    ana: &[(&'static str, f64)],
) -> std::result::Result<(), String> {
    for ((n, x), (_, y)) in num.iter().zip(ana) {
        let err = (x - y).abs();
        if err > TIGHT_REL * y.abs() + TIGHT_ABS {
            return Err(format!(
                "{n}: numerical {x} vs analytic {y} (err {err:.2e})"
            ));
        }
    }
    Ok(())
}

/// At the thesis level trim (15 m/s, Table 3.1), every derivative of the numerical
/// linearisation equals the formula plus its named neglected term; the raw formula differs
/// only in the derivatives of those terms. Prints the table of docs/validation.md.
#[test]
fn analytic_numerical_jacobian_equals_formulas_plus_named_terms_at_thesis_trim() {
    let ac = aircraft();
    let p = trimmed(&ac, 15.0, 0.0);
    let (lon, lat, _) = compare(&ac, &p);
    let (n, f, c) = (
        lon.numerical.named(),
        lon.formula.named(),
        lon.corrected.named(),
    );
    println!(
        "{:<8} {:>12} {:>12} {:>10} {:>10}",
        "lon (s)", "numerical", "formula", "rel.err", "corr.err"
    );
    for k in 0..12 {
        let (name, x) = n[k];
        let rel = (x - f[k].1).abs() / x.abs().max(1e-12);
        let cor = (x - c[k].1).abs() / x.abs().max(1e-12);
        println!(
            "{name:<8} {x:>12.5} {:>12.5} {rel:>10.2e} {cor:>10.2e}",
            f[k].1
        );
    }
    let (ln, lf, lc) = (
        lat.numerical.named(),
        lat.formula.named(),
        lat.corrected.named(),
    );
    for k in 0..15 {
        let (name, x) = ln[k];
        let rel = (x - lf[k].1).abs() / x.abs().max(1e-12);
        let cor = (x - lc[k].1).abs() / x.abs().max(1e-12);
        println!(
            "{name:<8} {x:>12.5} {:>12.5} {rel:>10.2e} {cor:>10.2e}",
            lf[k].1
        );
    }
    check_all(&n, &c).unwrap();
    check_all(&ln, &lc).unwrap();
    // the terms the formulas do not neglect agree without any correction
    let untouched = |name: &str| !matches!(name, "X_u" | "Z_u" | "M_u" | "X_w" | "Z_w" | "M_w");
    let keep = |v: &[(&'static str, f64)]| -> Vec<(&'static str, f64)> {
        v.iter().copied().filter(|(n, _)| untouched(n)).collect()
    };
    check_all(&keep(&n), &keep(&f)).unwrap();
    let keep_lat = |v: &[(&'static str, f64)]| -> Vec<(&'static str, f64)> {
        v.iter().copied().filter(|(n, _)| *n != "Y_beta").collect()
    };
    check_all(&keep_lat(&ln), &keep_lat(&lf)).unwrap();
    // and the named terms are not negligible: each changes its derivative by > 1 %
    for name in ["X_u", "Z_u", "X_w", "Z_w", "M_w"] {
        let k = n.iter().position(|(m, _)| *m == name).unwrap();
        assert!(
            (n[k].1 - f[k].1).abs() > 0.01 * n[k].1.abs(),
            "{name}: the neglected term is below 1 %"
        );
    }
    assert!(lon.numerical.m_u.abs() > 0.1, "M_u {}", lon.numerical.m_u);
}

/// Exact kinematic entries of the full linearisation at a level trim (closed forms):
/// `u' = ... - g cos(Theta) theta`, `w' = ... - g sin(Theta) theta`, `theta' = q`,
/// `phi' = p + tan(Theta) r`, `psi' = r / cos(Theta)`, `h' = sin(Theta) u - cos(Theta) w +
/// (u cos Theta + w sin Theta) theta`, `north' = cos(Theta) u + sin(Theta) w`.
#[test]
fn analytic_kinematic_rows_of_the_full_linearisation() {
    let ac = aircraft();
    let p = trimmed(&ac, 15.0, 0.0);
    let lin = linearize_trim(&ac, &p, &LinearizeOptions::default()).unwrap();
    let a = lin.system.a();
    let th = p.pitch_rad;
    let (st, ct) = th.sin_cos();
    let (ue, we) = (lin.reference.u_e_mps, lin.reference.w_e_mps);
    let g = 9.81;
    use full::*;
    for (i, j, want) in [
        (U, THETA, -g * ct),
        (W, THETA, -g * st),
        (THETA, Q, 1.0),
        (THETA, R, 0.0),
        (PHI, P, 1.0),
        (PHI, R, st / ct),
        (PSI, R, 1.0 / ct),
        (H, U, st),
        (H, W, -ct),
        (H, THETA, ue * ct + we * st),
        (NORTH, U, ct),
        (NORTH, W, st),
        (EAST, PSI, ue * ct + we * st),
        (U, NORTH, 0.0),
        (Q, PSI, 0.0),
    ] {
        let got = a[(i, j)];
        assert!(
            (got - want).abs() <= 1e-8 * (1.0 + want.abs()),
            "A[{}, {}] = {got}, closed form {want}",
            STATES[i],
            STATES[j]
        );
    }
    // at a trim the residual is the trim's (1e-10) and h' = 0
    assert!(
        lin.residual.iter().take(9).all(|r| r.abs() < 1e-9),
        "{:?}",
        lin.residual
    );
    assert_eq!(lin.evaluations, 33);
}

/// What `Linearization::residual` holds at a trim, entry by entry, at level, climbing,
/// descending and turning trims: the eight dynamic entries (u' to theta') are zero; psi' is
/// the turn rate; north', east' are the ground velocity (|.| = V cos gamma; east' zero when
/// straight, -V sin(alpha) sin(phi) in the banked turn heading north); h' is the climb rate.
#[test]
fn analytic_residual_at_a_trim_is_zero_only_in_the_dynamic_entries() {
    use full::{EAST, H, NORTH, PSI, STATES};
    let ac = aircraft();
    let v = 15.0;
    for (climb, turn) in [(0.0, 0.0), (1.0, 0.0), (-1.5, 0.0), (0.0, 0.2)] {
        let c = TrimCondition {
            airspeed_mps: v,
            altitude_m: 100.0,
            climb_rate_mps: climb,
            turn_rate_radps: turn,
        };
        let p = trim(&ac, &c, &TrimOptions::default()).unwrap();
        let r = linearize_trim(&ac, &p, &LinearizeOptions::default())
            .unwrap()
            .residual;
        for (i, ri) in r.iter().enumerate().take(8) {
            assert!(ri.abs() < 1e-9, "{c:?}: {}' = {ri}", STATES[i]);
        }
        assert!((r[PSI] - turn).abs() < 1e-9, "{c:?}: psi' = {}", r[PSI]);
        assert!((r[H] - climb).abs() < 1e-9, "{c:?}: h' = {}", r[H]);
        let ground = r[NORTH].hypot(r[EAST]);
        let horizontal = (v * v - climb * climb).sqrt();
        assert!(
            (ground - horizontal).abs() < 1e-9,
            "{c:?}: ground speed {ground}, V cos gamma {horizontal}"
        );
        let east = -v * p.alpha_rad.sin() * p.bank_rad.sin();
        assert!((r[EAST] - east).abs() < 1e-9, "{c:?}: east' = {}", r[EAST]);
        // the navigation entries are far from zero
        assert!(r[NORTH] > 14.0, "{c:?}: north' = {}", r[NORTH]);
        if turn != 0.0 {
            assert!(r[EAST] < -0.5, "{c:?}: east' = {}", r[EAST]);
        }
    }
}

/// The lateral-only linearisation (14 evaluations) is the lateral cut of the full one
/// (33 evaluations): the same steps and model evaluations, so the same numbers and labels
/// (checked to 1e-12 relative; they are in fact bit-identical), at level, climbing and
/// descending trims and with a non-default step rule.
#[test]
fn analytic_lateral_linearisation_equals_the_cut_of_the_full_one() {
    let ac = aircraft();
    let fine = LinearizeOptions {
        step_factor: 1e-5,
        min_scale: 0.5,
        ..LinearizeOptions::default()
    };
    for (v, climb, o) in [
        (15.0, 0.0, LinearizeOptions::default()),
        (12.0, 1.0, LinearizeOptions::default()),
        (19.0, -1.0, fine),
    ] {
        let p = trimmed(&ac, v, climb);
        let direct = linearize_lateral(&ac, &p, &o).unwrap();
        let cut = linearize_trim(&ac, &p, &o).unwrap().lateral().unwrap();
        assert_eq!(direct.states(), cut.states());
        assert_eq!(direct.inputs(), cut.inputs());
        assert_eq!(direct.outputs(), cut.outputs());
        for (name, x, y) in [
            ("A", direct.a(), cut.a()),
            ("B", direct.b(), cut.b()),
            ("C", direct.c(), cut.c()),
            ("D", direct.d(), cut.d()),
        ] {
            let scale = y.amax().max(1.0);
            let err = (x - y).amax();
            assert!(
                err <= 1e-12 * scale,
                "{name} at V {v}, climb {climb}: {err:e}\n{x}{y}"
            );
        }
        // not a trivial system: Y_beta, L_p, N_r, N_dVT are non-zero
        for (i, j) in [(0, 0), (1, 1), (2, 2)] {
            assert!(
                direct.a()[(i, j)] < -0.1,
                "A[{i}, {j}] = {}",
                direct.a()[(i, j)]
            );
        }
        assert!(direct.b()[(2, 0)].abs() > 1.0);
    }
}

/// The longitudinal eigenvalues of our model (numerical linearisation, and the analytic
/// Consistent derivatives) beside the thesis-table model (Table 4.2, M_u as printed; eq 4.42).
/// They are not equal: ours uses n^2 = 2.218 where the thesis tables used N_d = 1.52361
/// (docs/model.md#i2) and keeps the terms the formulas neglect. What must hold: the same
/// modes exist, the short period is stable and faster with the larger tail factor, and the
/// analytic Consistent model with the named terms added has the numerical model's poles.
#[test]
fn analytic_longitudinal_eigenvalues_ours_vs_thesis_tables() {
    let ac = aircraft();
    let p = trimmed(&ac, 15.0, 0.0);
    let (lon, _, lin) = compare(&ac, &p);
    let ours =
        longitudinal_modes(&lin.longitudinal(LongitudinalOptions::default()).unwrap()).unwrap();
    let r = lin.reference;
    let corrected = Axes::new(lon.corrected)
        .to_body(p.alpha_rad, MuConvention::Corrected)
        .unwrap();
    let formula = Axes::new(lon.formula)
        .to_body(p.alpha_rad, MuConvention::Corrected)
        .unwrap();
    let mc = longitudinal_modes(
        &longitudinal_model(&corrected, &r, LongitudinalOptions::default()).unwrap(),
    )
    .unwrap();
    let mf = longitudinal_modes(
        &longitudinal_model(&formula, &r, LongitudinalOptions::default()).unwrap(),
    )
    .unwrap();
    let th = longitudinal_modes(
        &longitudinal_model(
            &thesis::table_4_2(MuConvention::AsPrinted),
            &thesis::reference_condition(),
            LongitudinalOptions::default(),
        )
        .unwrap(),
    )
    .unwrap();
    for (name, m) in [
        ("thesis Table 4.2", &th),
        ("analytic Consistent", &mf),
        ("analytic + terms", &mc),
        ("numerical", &ours),
    ] {
        let sp = m.get(ModeKind::ShortPeriod).unwrap();
        let ph = m.get(ModeKind::Phugoid).unwrap();
        println!(
            "{name:<20} SP {:.4} +- {:.4}i (zeta {:.3}, wn {:.3})  PH {:.4} +- {:.4}i (zeta {:.3}, wn {:.3})",
            sp.eigenvalue.re,
            sp.eigenvalue.im,
            sp.damping_ratio(),
            sp.natural_frequency(),
            ph.eigenvalue.re,
            ph.eigenvalue.im,
            ph.damping_ratio(),
            ph.natural_frequency()
        );
    }
    let (sp, ph) = (
        ours.get(ModeKind::ShortPeriod).unwrap(),
        ours.get(ModeKind::Phugoid).unwrap(),
    );
    let (sp_t, _) = (
        th.get(ModeKind::ShortPeriod).unwrap(),
        th.get(ModeKind::Phugoid).unwrap(),
    );
    assert!(sp.eigenvalue.re < 0.0 && sp.natural_frequency() > sp_t.natural_frequency());
    assert!(ph.eigenvalue.im > 0.0, "phugoid oscillatory");
    for k in [ModeKind::ShortPeriod, ModeKind::Phugoid] {
        let (a, b) = (
            mc.get(k).unwrap().eigenvalue,
            ours.get(k).unwrap().eigenvalue,
        );
        assert!((a - b).norm() <= 1e-5 * b.norm(), "{k:?}: {a} vs {b}");
    }
}

/// `TailFactor::ThesisTables` from our aero model at our 15 m/s level trim against the printed
/// App. C1.1 / Table 4.3: the derivatives that depend only on N_d, the geometry, mass and the
/// wing-body fits come out within one unit of the last printed digit (C1.1) or 1 % (Table 4.3,
/// docs/model.md#tolerances). The others differ because the thesis evaluated them at another point
/// (delta_HT -0.0496 vs our -0.0520, D_t 0.0677 vs 0.0570, C_n,beta 0.00805 vs the cubic's
/// 0.0153; docs/model.md#i3, #i7); they are printed, not asserted.
#[test]
fn val_thesis_tables_option_from_our_aero_model() {
    let ac = aircraft();
    let p = trimmed(&ac, 15.0, 0.0);
    let di = derivative_inputs_at_trim(&ac, &p, TailFactor::ThesisTables).unwrap();
    assert_eq!(di.tail_factor, 1.52361);
    let lon = *di.longitudinal().unwrap().get();
    let lat = *di.lateral().unwrap().get();
    let c1 = thesis::c1_1().into_inner();
    let t43 = thesis::table_4_3().into_inner();
    // App. C1.1 (stability axes): one unit in the last printed digit; M_d printed with 7
    // figures set by N_d (6 figures) and I_yy: 1e-5 relative (as tests/thesis.rs)
    for (n, got, want, unit) in [
        ("M_w", lon.m_w, c1.m_w, 1e-4),
        ("M_q", lon.m_q, c1.m_q, 1e-3),
        ("M_dHT", lon.m_delta_ht, c1.m_delta_ht, 1e-5 * 254.3564),
    ] {
        println!("{n:<8} ours {got:>12.5} thesis {want:>12.5}");
        assert!((got - want).abs() <= unit, "{n}: {got} vs {want}");
    }
    for (n, got, want) in [
        ("Y_r", lat.y_r, t43.y_r),
        ("Y_dVT", lat.y_delta_vt, t43.y_delta_vt),
        ("L_p", lat.l_p, t43.l_p),
        ("L_r", lat.l_r, t43.l_r),
        ("L_dS", lat.l_delta_s, t43.l_delta_s),
        ("N_p", lat.n_p, t43.n_p),
        ("N_r", lat.n_r, t43.n_r),
        ("N_dVT", lat.n_delta_vt, t43.n_delta_vt),
    ] {
        println!("{n:<8} ours {got:>12.5} thesis {want:>12.5}");
        assert!(
            (got - want).abs() <= 0.01 * want.abs(),
            "{n}: {got} vs {want}"
        );
    }
    for (n, got, want) in [
        ("X_u", lon.x_u, c1.x_u),
        ("Z_u", lon.z_u, c1.z_u),
        ("X_w", lon.x_w, c1.x_w),
        ("X_q", lon.x_q, c1.x_q),
        ("Z_w", lon.z_w, c1.z_w),
        ("Z_q", lon.z_q, c1.z_q),
        ("X_dHT", lon.x_delta_ht, c1.x_delta_ht),
        ("Z_dHT", lon.z_delta_ht, c1.z_delta_ht),
        ("Y_beta", lat.y_beta, t43.y_beta),
        ("L_beta", lat.l_beta, t43.l_beta),
        ("N_beta", lat.n_beta, t43.n_beta),
    ] {
        println!("{n:<8} ours {got:>12.5} thesis {want:>12.5}  (other point, not asserted)");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// At random trims (12-20 m/s, climb -1..1 m/s) the numerical Jacobian of the nonlinear
    /// model and the analytic derivatives (Consistent) with the named neglected terms agree
    /// within 1e-8 relative + 1e-7 absolute, derivative by derivative.
    #[test]
    fn prop_numerical_jacobian_matches_analytic_derivatives(v in 12.0f64..20.0, climb in -1.0f64..1.0) {
        let ac = aircraft();
        let p = trimmed(&ac, v, climb);
        let (lon, lat, _) = compare(&ac, &p);
        check_all(&lon.numerical.named(), &lon.corrected.named()).map_err(TestCaseError::fail)?;
        check_all(&lat.numerical.named(), &lat.corrected.named()).map_err(TestCaseError::fail)?;
    }

    /// With a constant duct factor (every aerodynamic force then proportional to the density
    /// at a fixed velocity), the derivatives read from the numerical linearisation at a fixed
    /// state scale as qbar (density), force derivatives as 1/m and moment derivatives as 1/I
    /// (I scaled on every axis), exactly up to the finite-difference error.
    #[test]
    fn prop_numerical_derivatives_scale_with_qbar_mass_and_inertia(k in 0.5f64..2.0) {
        use mav_aero::{DuctFlowLaw, Inertia, MassProperties};
        let veh = thesis_mav();
        let aero = veh.aero.clone().with_duct_law(DuctFlowLaw::ConstantFactor { factor: 2.2 }).unwrap();
        let base = Aircraft::new(aero.clone(), veh.mass, Calm, ConstantDensity::SEA_LEVEL);
        let p = trimmed(&base, 15.0, 0.0);
        let (m0, i0) = (veh.mass.mass_kg(), *veh.mass.inertia());
        let dense = Aircraft::new(aero.clone(), veh.mass, Calm, ConstantDensity::new(1.225 * k).unwrap());
        let heavy = Aircraft::new(aero.clone(), MassProperties::new(m0 * k, i0).unwrap(), Calm, ConstantDensity::SEA_LEVEL);
        let i_k = Inertia::new(i0.ixx() * k, i0.iyy() * k, i0.izz() * k, i0.ixz() * k).unwrap();
        let stiff = Aircraft::new(aero, MassProperties::new(m0, i_k).unwrap(), Calm, ConstantDensity::SEA_LEVEL);
        let o = LinearizeOptions::default();
        let d = |a: &Craft| {
            let l = linearize(a, &p.state, &p.controls, &o).unwrap();
            (*l.longitudinal_derivatives().unwrap().get(), *l.lateral_derivatives().unwrap().get())
        };
        let (lon0, lat0) = d(&base);
        let force = |n: &str| n.starts_with('X') || n.starts_with('Z') || n.starts_with('Y');
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs() + 1e-7;
        for (a, (scale_f, scale_m)) in [(&dense, (k, k)), (&heavy, (1.0 / k, 1.0)), (&stiff, (1.0, 1.0 / k))] {
            let (lon1, lat1) = d(a);
            for ((n, x), (_, y)) in lon1.named().iter().zip(lon0.named()).chain(lat1.named().iter().zip(lat0.named())) {
                let s = if force(n) { scale_f } else { scale_m };
                prop_assert!(close(*x, y * s), "{n}: {x} vs {} (k = {k})", y * s);
            }
        }
    }
}

/// Bad input gives errors that carry the numbers, never a panic.
#[test]
fn analytic_errors_of_the_linearisation_and_the_model_derivatives() {
    use mav_aero::{AeroInput, AirData, Curve, OutOfRange};
    use mav_dynamics::State;
    use mav_dynamics::frames::{Euler321, Rot};
    use mav_linear::LinearError;
    use mav_linear::aero_derivatives::derivative_inputs;
    let ac = aircraft();
    let p = trimmed(&ac, 15.0, 0.0);
    let bad = LinearizeOptions {
        step_factor: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        linearize(&ac, &p.state, &p.controls, &bad),
        Err(LinearError::InvalidParameter { name: "step_factor", value, .. }) if value == 0.0
    ));
    let vertical = State {
        attitude: Rot::from_euler(Euler321 {
            roll_rad: 0.0,
            pitch_rad: std::f64::consts::FRAC_PI_2,
            yaw_rad: 0.0,
        }),
        ..p.state
    };
    assert!(matches!(
        linearize(&ac, &vertical, &p.controls, &LinearizeOptions::default()),
        Err(LinearError::InvalidParameter { name: "theta", .. })
    ));
    let mut nan = p.controls;
    nan.thrust_n = f64::NAN;
    assert!(matches!(
        linearize(&ac, &p.state, &nan, &LinearizeOptions::default()),
        Err(LinearError::NonFinite { row: 12, .. })
    ));
    // the lateral-only linearisation checks the same
    assert!(matches!(
        linearize_lateral(&ac, &p, &bad),
        Err(LinearError::InvalidParameter { name: "step_factor", value, .. }) if value == 0.0
    ));
    let vertical_trim = TrimPoint {
        state: vertical,
        ..p
    };
    assert!(matches!(
        linearize_lateral(&ac, &vertical_trim, &LinearizeOptions::default()),
        Err(LinearError::InvalidParameter { name: "theta", .. })
    ));
    let nan_trim = TrimPoint { controls: nan, ..p };
    assert!(matches!(
        linearize_lateral(&ac, &nan_trim, &LinearizeOptions::default()),
        Err(LinearError::NonFinite { row: 12, .. })
    ));
    // the model derivatives: zero airspeed, a VT slope unlike the HT's, a curve that refuses
    let veh = thesis_mav();
    let point = AeroInput {
        air: AirData {
            airspeed_mps: 15.0,
            alpha_rad: 0.1677,
            beta_rad: 0.0,
            density_kgpm3: 1.225,
            ..Default::default()
        },
        surfaces: p.controls.surfaces,
        thrust_n: p.controls.thrust_n,
    };
    let still = AeroInput {
        air: AirData {
            airspeed_mps: 0.0,
            ..point.air
        },
        ..point
    };
    assert!(matches!(
        derivative_inputs(&veh.aero, &veh.mass, &still, TailFactor::Consistent),
        Err(LinearError::InvalidParameter { name: "airspeed_mps", value, .. }) if value == 0.0
    ));
    let mut spec = veh.aero.spec().clone();
    spec.vertical_tail.lift =
        Curve::polynomial(&[0.0, 0.3], [-0.35, 0.35], OutOfRange::Extrapolate).unwrap();
    let odd = ComponentBuildUp::new(spec).unwrap();
    assert!(matches!(
        derivative_inputs(&odd, &veh.mass, &point, TailFactor::Consistent),
        Err(LinearError::InvalidParameter { value, .. }) if value == 0.3
    ));
    let mut spec = veh.aero.spec().clone();
    spec.wing_body.lift = spec
        .wing_body
        .lift
        .clone()
        .with_out_of_range(OutOfRange::Error);
    let strict = ComponentBuildUp::new(spec).unwrap();
    let steep = AeroInput {
        air: AirData {
            alpha_rad: 0.5,
            ..point.air
        },
        ..point
    };
    assert!(matches!(
        derivative_inputs(&strict, &veh.mass, &steep, TailFactor::Consistent),
        Err(LinearError::Aero(_))
    ));
}
