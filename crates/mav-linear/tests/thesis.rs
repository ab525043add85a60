//! `val_thesis_*`: chapter 4 of Nguyen H. Q., M.Eng. thesis, NTU 2010. Each expected number
//! is re-declared here beside its equation/table; the tolerances and their reasons are those of
//! docs/model.md, "Tolerances"; docs/validation.md lists ours beside the thesis's.

use mav_linear::models::{LateralOptions, LongitudinalOptions, lateral_model, longitudinal_model};
use mav_linear::root_locus::{imaginary_axis_crossings, real_axis_break_points, thesis_loop};
use mav_linear::{
    C64, ModeKind, MuConvention, StateSpace, TransferFunction, lateral_modes, longitudinal_modes,
    thesis,
};

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn assert_rel(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        rel(got, want) <= tol,
        "{what}: got {got}, thesis {want}, rel {:.2e} > {tol:.1e}",
        rel(got, want)
    );
}

fn assert_abs(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, thesis {want}, abs {:.2e} > {tol:.1e}",
        (got - want).abs()
    );
}

fn lon(altitude: bool) -> StateSpace {
    longitudinal_model(
        &thesis::table_4_2(MuConvention::AsPrinted),
        &thesis::reference_condition(),
        LongitudinalOptions { altitude },
    )
    .unwrap()
}

fn lat() -> StateSpace {
    lateral_model(
        &thesis::table_4_3(),
        &thesis::reference_condition(),
        LateralOptions::default(),
    )
    .unwrap()
}

/// The thesis's numbers are printed as in Table 4.2; check the crate's copy against a copy
/// re-declared here (Table 4.2, Table 4.3, App. C1.1).
#[test]
fn val_thesis_printed_tables_copied_exactly() {
    let t = thesis::table_4_2(MuConvention::AsPrinted).into_inner();
    let want = [
        -0.3765, 0.137, 0.0097, 0.5622, -0.6522, -4.0564, -0.1504, -8.7461, -0.0758, -6.7886,
        -4.043, -254.3564,
    ];
    let got = [
        t.x_u,
        t.x_w,
        t.x_q,
        t.x_delta_ht,
        t.z_u,
        t.z_w,
        t.z_q,
        t.z_delta_ht,
        t.m_u,
        t.m_w,
        t.m_q,
        t.m_delta_ht,
    ];
    assert_eq!(got, want);
    let l = thesis::table_4_3().into_inner();
    let want = [
        -34.7894, 0.0, 0.1465, 8.7461, -28.0786, -15.2959, 2.8508, -189.3693, 5.1798, -0.2313,
        -3.0209, -175.7121,
    ];
    let got = [
        l.y_beta,
        l.y_p,
        l.y_r,
        l.y_delta_vt,
        l.l_beta,
        l.l_p,
        l.l_r,
        l.l_delta_s,
        l.n_beta,
        l.n_p,
        l.n_r,
        l.n_delta_vt,
    ];
    assert_eq!(got, want);
}

// ---------------------------------------------------------------- longitudinal, Table 4.2

#[test]
fn val_thesis_eq_4_42_longitudinal_poles() {
    // eq 4.42: s_sp = -4.0648 +- 9.9541i, s_ph = -0.1731 +- 0.5276i
    // tolerance 2e-4 relative: the thesis prints 4 figures (reproduced to 1e-5)
    let p = lon(false).poles().unwrap();
    let up: Vec<C64> = p.into_iter().filter(|z| z.im > 0.0).collect();
    assert_eq!(up.len(), 2);
    assert_rel("phugoid re", up[0].re, -0.1731, 2e-4);
    assert_rel("phugoid im", up[0].im, 0.5276, 2e-4);
    assert_rel("short period re", up[1].re, -4.0648, 2e-4);
    assert_rel("short period im", up[1].im, 9.9541, 2e-4);
}

#[test]
fn val_thesis_eq_4_44_longitudinal_modes() {
    // eq 4.44: zeta_sp 0.378, omega_sp 10.7521; zeta_ph 0.3117, omega_ph 0.5553
    // tolerance 2e-4 relative (docs/model.md, "Tolerances": eq 4.42 poles, eq 4.44 modes;
    // reproduced to 1e-5), zeta_sp included although it is printed with 3 figures:
    // ours 0.378054 is 1.4e-4 from 0.378, so the rounding of the printed value does not bite
    let m = longitudinal_modes(&lon(false)).unwrap();
    let sp = m.get(ModeKind::ShortPeriod).unwrap();
    let ph = m.get(ModeKind::Phugoid).unwrap();
    assert_rel("zeta_sp", sp.damping_ratio(), 0.378, 2e-4);
    assert_rel("omega_sp", sp.natural_frequency(), 10.7521, 2e-4);
    assert_rel("zeta_ph", ph.damping_ratio(), 0.3117, 2e-4);
    assert_rel("omega_ph", ph.natural_frequency(), 0.5553, 2e-4);
    // Table 4.4 omega_d,sp 9.9544 is a misprint of 9.9541 (eq 4.42): check against 4.42
    assert_rel("omega_d_sp", sp.damped_frequency(), 9.9541, 2e-4);
}

#[test]
fn val_thesis_eq_4_62_altitude_transfer_function() {
    // eq 4.62: h/dHT = (8.7465 s^3 - 52.752 s^2 - 14610.1215 s - 4355.1375)
    //                / (s^5 + 8.4759 s^4 + 118.7294 s^3 + 42.5313 s^2 + 35.6487 s)
    // tolerance 3e-4 relative per coefficient (docs/model.md#tolerances; reproduced to 1.4e-4)
    let sys = lon(true);
    let tf = sys.transfer_function_by_label("delta_ht", "h").unwrap();
    let num = tf.numerator();
    let den = tf.denominator();
    let want_num = [8.7465, -52.752, -14610.1215, -4355.1375];
    let want_den = [1.0, 8.4759, 118.7294, 42.5313, 35.6487];
    assert_eq!(num.len(), 4);
    for (k, (g, w)) in num.iter().zip(want_num).enumerate() {
        assert_rel(&format!("num s^{}", 3 - k), *g, w, 3e-4);
    }
    for (k, (g, w)) in den.iter().zip(want_den).enumerate() {
        assert_rel(&format!("den s^{}", 5 - k), *g, w, 3e-4);
    }
    // the s^0 coefficient is 0 (pole at the origin): |coefficient| below 1e-9 of the s^1 one
    assert!(den[5].abs() < 1e-9 * den[4].abs(), "den s^0 = {}", den[5]);
}

fn real_zero(tf: &TransferFunction) -> Vec<f64> {
    tf.zeros()
        .iter()
        .filter(|z| z.im == 0.0)
        .map(|z| z.re)
        .collect()
}

fn pair(tf: &TransferFunction) -> C64 {
    *tf.zeros().iter().find(|z| z.im > 0.0).unwrap()
}

#[test]
fn val_thesis_eqs_4_45_to_4_47_factored_transfer_functions() {
    // tolerance: 0.5 % relative (2-3 printed figures), abs 0.005 for zeros below 1
    // (docs/model.md#tolerances; the u zero 1131.85 is reproduced as 1127.36, 0.40 %: #i13)
    let sys = lon(false);
    let zero_ok = |what: &str, got: f64, want: f64| {
        if want.abs() < 1.0 {
            assert_abs(what, got, want, 0.005);
        } else {
            assert_rel(what, got, want, 0.005);
        }
    };
    // eq 4.45: u/dHT = 0.56 (s + 1131.85)(s + 3.49 +- 1.65i) / D4
    let u = sys.transfer_function_by_label("delta_ht", "u").unwrap();
    assert_rel("u gain", u.gain(), 0.56, 0.005);
    assert_eq!(u.zeros().len(), 3);
    zero_ok("u zero", real_zero(&u)[0], -1131.85);
    zero_ok("u pair re", pair(&u).re, -3.49);
    zero_ok("u pair im", pair(&u).im, 1.65);
    // eq 4.46: w/dHT = -8.75 (s + 429.64)(s + 0.19 +- 0.59i) / D4
    let w = sys.transfer_function_by_label("delta_ht", "w").unwrap();
    assert_rel("w gain", w.gain(), -8.75, 0.005);
    zero_ok("w zero", real_zero(&w)[0], -429.64);
    zero_ok("w pair re", pair(&w).re, -0.19);
    zero_ok("w pair im", pair(&w).im, 0.59);
    // eq 4.47: theta/dHT = -254.36 (s + 3.8)(s + 0.4) / D4
    let th = sys.transfer_function_by_label("delta_ht", "theta").unwrap();
    assert_rel("theta gain", th.gain(), -254.36, 0.005);
    let z = real_zero(&th);
    assert_eq!(z.len(), 2);
    zero_ok("theta zero 1", z[0], -0.4);
    zero_ok("theta zero 2", z[1], -3.8);
}

#[test]
fn val_thesis_eq_4_56_pitch_transfer_function() {
    // eq 4.56 differs from Table 4.2's characteristic polynomial by up to 1.52 % (s^0):
    // a thesis inconsistency (docs/model.md#i5); tolerance 2 % per coefficient
    let tf = lon(false)
        .transfer_function_by_label("delta_ht", "theta")
        .unwrap();
    let want_num = [-254.3564, -1066.3888, -387.4048];
    let want_den = [1.0, 8.4689, 118.7992, 42.7402, 36.1987];
    for (g, w) in tf.numerator().iter().zip(want_num) {
        assert_rel("4.56 num", *g, w, 0.02);
    }
    for (g, w) in tf.denominator().iter().zip(want_den) {
        assert_rel("4.56 den", *g, w, 0.02);
    }
}

// ---------------------------------------------------------------- lateral, Table 4.3

#[test]
fn val_thesis_eq_4_48_lateral_poles() {
    // eq 4.48: Dutch roll -2.7156 +- 2.4513i (1 %), roll -15.0177, spiral -0.225 (0.2 %),
    // heading 0. Tolerances: docs/model.md#tolerances (the lateral results do not quite
    // follow from Table 4.3: docs/model.md#i6)
    let m = lateral_modes(&lat()).unwrap();
    let dr = m.get(ModeKind::DutchRoll).unwrap().eigenvalue;
    assert_rel("DR re", dr.re, -2.7156, 0.01);
    assert_rel("DR im", dr.im, 2.4513, 0.01);
    assert_rel(
        "roll",
        m.get(ModeKind::Roll).unwrap().eigenvalue.re,
        -15.0177,
        0.002,
    );
    assert_rel(
        "spiral",
        m.get(ModeKind::Spiral).unwrap().eigenvalue.re,
        -0.225,
        0.002,
    );
    assert!(m.get(ModeKind::Heading).unwrap().eigenvalue.norm() < 1e-9);
}

#[test]
fn val_thesis_eq_4_52_lateral_modes() {
    // eq 4.52: zeta_dr 0.7423 (1 %), omega_dr 3.6583 (0.5 %), T_s 4.44 s (0.5 %),
    // T_r 0.0666 s (0.2 %); T = -1/s. Tolerances: docs/model.md#tolerances
    let m = lateral_modes(&lat()).unwrap();
    let dr = m.get(ModeKind::DutchRoll).unwrap();
    assert_rel("zeta_dr", dr.damping_ratio(), 0.7423, 0.01);
    assert_rel("omega_dr", dr.natural_frequency(), 3.6583, 0.005);
    assert_rel(
        "T_s",
        m.get(ModeKind::Spiral).unwrap().time_constant(),
        4.44,
        0.005,
    );
    assert_rel(
        "T_r",
        m.get(ModeKind::Roll).unwrap().time_constant(),
        0.0666,
        0.002,
    );
}

#[test]
fn val_thesis_eqs_4_53_to_4_55_lateral_transfer_functions() {
    // gains 1.5 %, zeros 1 % (abs 0.01 below 1): docs/model.md#tolerances; phi/dS gain is
    // 1.22 % off (docs/model.md#i6). The heading pole at 0 cancels in 4.53 and 4.55 as the
    // thesis prints them.
    let sys = lat();
    let zero_ok = |what: &str, got: f64, want: f64| {
        if want.abs() < 1.0 {
            assert_abs(what, got, want, 0.01);
        } else {
            assert_rel(what, got, want, 0.01);
        }
    };
    // eq 4.53: beta/dVT = 0.58 (s + 300.54)(s + 14.84)(s - 0.12) / D5
    let b = sys
        .transfer_function_by_label("delta_vt", "beta")
        .unwrap()
        .cancel(1e-8);
    assert_eq!(b.poles().len(), 4);
    assert_rel("beta gain", b.gain(), 0.58, 0.015);
    let z = real_zero(&b);
    assert_eq!(z.len(), 3);
    zero_ok("beta zero 0.12", z[0], 0.12);
    zero_ok("beta zero -14.84", z[1], -14.84);
    zero_ok("beta zero -300.54", z[2], -300.54);
    // eq 4.54: psi/dVT = -175.83 (s + 15.03)(s + 1.95)(s + 0.62) / (s D5)
    let p = sys
        .transfer_function_by_label("delta_vt", "psi")
        .unwrap()
        .cancel(1e-8);
    assert_eq!(p.poles().len(), 5);
    assert_rel("psi gain", p.gain(), -175.83, 0.015);
    let z = real_zero(&p);
    zero_ok("psi zero -0.62", z[0], -0.62);
    zero_ok("psi zero -1.95", z[1], -1.95);
    zero_ok("psi zero -15.03", z[2], -15.03);
    // eq 4.55: phi/dS = -187.09 (s + 2.67 +- 2.22i) / D5
    let f = sys
        .transfer_function_by_label("delta_s", "phi")
        .unwrap()
        .cancel(1e-8);
    assert_eq!(f.poles().len(), 4);
    assert_rel("phi gain", f.gain(), -187.09, 0.015);
    assert_eq!(f.zeros().len(), 2);
    zero_ok("phi zeros re", pair(&f).re, -2.67);
    zero_ok("phi zeros im", pair(&f).im, 2.22);
}

// ---------------------------------------------------------------- root locus, ch.4 sec.7

#[test]
fn val_thesis_root_locus_pitch_loop() {
    // ch.4 sec.7.1 on TF 4.56 with G_c = K_a/(s+10), loop 1 + G_c(-G) = 0:
    // short period enters the RHP at K_a "about 6.5" (2 %; reproduced 6.541), the phugoid
    // reaches the real axis at "about 2.5" (read off a plot: 15 %; reproduced 2.197)
    let g = TransferFunction::from_coefficients(
        &[-254.3564, -1066.3888, -387.4048],
        &[1.0, 8.4689, 118.7992, 42.7402, 36.1987],
    )
    .unwrap();
    let l = thesis_loop(&g);
    let cross = imaginary_axis_crossings(&l).unwrap();
    assert_rel("K_a short-period crossing", cross[0].gain, 6.5, 0.02);
    let brk = real_axis_break_points(&l).unwrap();
    assert_rel("K_a phugoid on real axis", brk[0].gain, 2.5, 0.15);
    // the same from Table 4.2 directly (docs/model.md#i5: the gains are insensitive to 4.56's
    // error)
    let g2 = lon(false)
        .transfer_function_by_label("delta_ht", "theta")
        .unwrap();
    let l2 = thesis_loop(&g2);
    assert_rel(
        "K_a crossing (Table 4.2)",
        imaginary_axis_crossings(&l2).unwrap()[0].gain,
        6.5,
        0.02,
    );
    assert_rel(
        "K_a break (Table 4.2)",
        real_axis_break_points(&l2).unwrap()[0].gain,
        2.5,
        0.15,
    );
}

#[test]
fn val_thesis_root_locus_altitude_loop() {
    // ch.4 sec.7.2 on TF 4.62: the phugoid goes unstable for K_a > 0.062 (5 %; reproduced 0.0604)
    let g = TransferFunction::from_coefficients(
        &[8.7465, -52.752, -14610.1215, -4355.1375],
        &[1.0, 8.4759, 118.7294, 42.5313, 35.6487, 0.0],
    )
    .unwrap();
    let l = thesis_loop(&g);
    let cross = imaginary_axis_crossings(&l).unwrap();
    assert_rel("K_a altitude", cross[0].gain, 0.062, 0.05);
    // the crossing is a real loss of stability: just above it a root has Re > 0
    let poles = mav_linear::root_locus::closed_loop_poles(&l, cross[0].gain * 1.01).unwrap();
    assert!(poles.iter().any(|p| p.re > 0.0));
    let poles = mav_linear::root_locus::closed_loop_poles(&l, cross[0].gain * 0.99).unwrap();
    assert!(poles.iter().all(|p| p.re < 0.0));
}

// ---------------------------------------------------------------- derivative formulas

/// One unit in the last printed digit.
const U4: f64 = 1e-4;

#[test]
fn val_thesis_app_c1_1_and_table_4_2_from_formulas() {
    // App. C1.1 (stability axes) and Table 4.2 (body axes, M_u as printed) from the
    // derivative-evaluation inputs (docs/model.md#parameters); tolerance one unit in the last
    // printed digit, except X_q (printed with 2-3 figures: 5e-5 abs, docs/model.md#tolerances)
    // and M_d (7 figures, determined by N_d = 1.52361 (6 figures) and I_yy: 1e-5 relative)
    let inp = thesis::derivative_inputs_printed();
    let s = inp.longitudinal().unwrap();
    let d = s.get();
    // App. C1.1
    for (name, got, want, tol) in [
        ("X_u", d.x_u, -0.5638, U4),
        ("Z_u", d.z_u, -1.2435, U4),
        ("X_w", d.x_w, -0.4543, U4),
        ("Z_w", d.z_w, -3.8691, U4),
        ("M_w", d.m_w, -6.8852, U4),
        ("X_q", d.x_q, -0.0156, 5e-5),
        ("Z_q", d.z_q, -0.1499, U4),
        ("M_q", d.m_q, -4.043, 1e-3),
        ("X_d", d.x_delta_ht, -0.9056, U4),
        ("Z_d", d.z_delta_ht, -8.7172, U4),
        ("M_u", d.m_u, 0.0, 0.0),
    ] {
        assert_abs(name, got, want, tol);
    }
    assert_rel("M_d", d.m_delta_ht, -254.3564, 1e-5);
    // Table 4.2
    let b = s
        .to_body(thesis::ALPHA_E_RAD, MuConvention::AsPrinted)
        .unwrap();
    let b = b.get();
    for (name, got, want, tol) in [
        ("X_u,b", b.x_u, -0.3765, U4),
        ("X_w,b", b.x_w, 0.137, 1e-3),
        ("X_q,b", b.x_q, 0.0097, 5e-5),
        ("X_d,b", b.x_delta_ht, 0.5622, U4),
        ("Z_u,b", b.z_u, -0.6522, U4),
        ("Z_w,b", b.z_w, -4.0564, U4),
        ("Z_q,b", b.z_q, -0.1504, U4),
        ("Z_d,b", b.z_delta_ht, -8.7461, U4),
        ("M_u,b (as printed)", b.m_u, -0.0758, U4),
        ("M_w,b", b.m_w, -6.7886, U4),
        ("M_q,b", b.m_q, -4.043, 1e-3),
    ] {
        assert_abs(name, got, want, tol);
    }
    // corrected M_u: eq 4.23 gives +1.1492 (docs/model.md#i1)
    let c = s
        .to_body(thesis::ALPHA_E_RAD, MuConvention::Corrected)
        .unwrap();
    assert_abs("M_u,b (corrected)", c.get().m_u, 1.1492, U4);
}

#[test]
fn val_thesis_table_4_2_from_printed_c1_1_rotation() {
    // Table 4.2 X and Z entries from the printed C1.1 values by eqs 4.21-4.23: 1.5 units in
    // the last digit (the inputs are rounded; docs/model.md#tolerances)
    let b = thesis::c1_1()
        .to_body(thesis::ALPHA_E_RAD, MuConvention::AsPrinted)
        .unwrap();
    let b = b.get();
    for (name, got, want) in [
        ("X_u", b.x_u, -0.3765),
        ("X_w", b.x_w, 0.137),
        ("X_q", b.x_q, 0.0097),
        ("X_d", b.x_delta_ht, 0.5622),
        ("Z_u", b.z_u, -0.6522),
        ("Z_w", b.z_w, -4.0564),
        ("Z_q", b.z_q, -0.1504),
        ("Z_d", b.z_delta_ht, -8.7461),
        ("M_u", b.m_u, -0.0758),
        ("M_w", b.m_w, -6.7886),
    ] {
        assert_abs(name, got, want, 1.5e-4);
    }
}

#[test]
fn val_thesis_table_4_3_from_formulas() {
    // Table 4.3 from eqs 4.24-4.36 and the derivative-evaluation inputs: 1 % relative
    // (Table 4.3 is not exactly consistent with one parameter set: docs/model.md#i7), except Y_b,
    // Y_dVT (one unit in the last digit) and L_dS (7 printed figures set by N_d and I_xx:
    // 1e-5 relative)
    let l = thesis::derivative_inputs_printed().lateral().unwrap();
    let l = l.get();
    assert_abs("Y_b", l.y_beta, -34.7894, U4);
    assert_abs("Y_dVT", l.y_delta_vt, 8.7461, U4);
    assert_rel("L_dS", l.l_delta_s, -189.3693, 1e-5);
    assert_eq!(l.y_p, 0.0); // eq 4.28
    for (name, got, want) in [
        ("Y_r", l.y_r, 0.1465),
        ("L_b", l.l_beta, -28.0786),
        ("L_p", l.l_p, -15.2959),
        ("L_r", l.l_r, 2.8508),
        ("N_b", l.n_beta, 5.1798),
        ("N_p", l.n_p, -0.2313),
        ("N_r", l.n_r, -3.0209),
        ("N_dVT", l.n_delta_vt, -175.7121),
    ] {
        assert_rel(name, got, want, 0.01);
    }
}

#[test]
fn val_thesis_corrected_m_u_modes() {
    // docs/model.md#i1: with M_u = +1.1492 the short period is -3.9877 +- 10.0585i and the
    // phugoid -0.2502 +- 0.8092i (4 figures: 2e-4 relative, 5e-4 for the 4-digit phugoid re)
    let sys = longitudinal_model(
        &thesis::table_4_2(MuConvention::Corrected),
        &thesis::reference_condition(),
        LongitudinalOptions::default(),
    )
    .unwrap();
    let m = longitudinal_modes(&sys).unwrap();
    let sp = m.get(ModeKind::ShortPeriod).unwrap().eigenvalue;
    let ph = m.get(ModeKind::Phugoid).unwrap().eigenvalue;
    assert_rel("sp re", sp.re, -3.9877, 2e-4);
    assert_rel("sp im", sp.im, 10.0585, 2e-4);
    assert_rel("ph re", ph.re, -0.2502, 5e-4);
    assert_rel("ph im", ph.im, 0.8092, 2e-4);
}

#[test]
fn val_thesis_tables_4_5_4_6_this_mav_row() {
    // Tables 4.5/4.6, "this MAV" (2 decimals): omega_sp 10.75, zeta_sp 0.38, omega_ph 0.56,
    // zeta_ph 0.31, omega_dr 3.66, zeta_dr 0.74, T_s 4.44, T_r 0.07. Tolerance: half a unit of
    // the last printed digit (0.005 abs), except T_s (1 %: our 4.448 vs 4.44, docs/model.md#i6)
    let lm = longitudinal_modes(&lon(false)).unwrap();
    let am = lateral_modes(&lat()).unwrap();
    let sp = lm.get(ModeKind::ShortPeriod).unwrap();
    let ph = lm.get(ModeKind::Phugoid).unwrap();
    let dr = am.get(ModeKind::DutchRoll).unwrap();
    for (name, got, want) in [
        ("omega_sp", sp.natural_frequency(), 10.75),
        ("zeta_sp", sp.damping_ratio(), 0.38),
        ("omega_ph", ph.natural_frequency(), 0.56),
        ("zeta_ph", ph.damping_ratio(), 0.31),
        ("omega_dr", dr.natural_frequency(), 3.66),
        ("zeta_dr", dr.damping_ratio(), 0.74),
        ("T_r", am.get(ModeKind::Roll).unwrap().time_constant(), 0.07),
    ] {
        assert_abs(name, got, want, 0.005);
    }
    assert_rel(
        "T_s",
        am.get(ModeKind::Spiral).unwrap().time_constant(),
        4.44,
        0.01,
    );
    // the crate's copy of the tables carries the same row
    let row = thesis::peer_mavs()[0];
    assert_eq!(
        (row.omega_sp, row.zeta_dr, row.t_spiral),
        (10.75, 0.74, 4.44)
    );
}

#[test]
fn analytic_flying_qualities_of_the_thesis_mav_are_level_1() {
    // MIL-F-8785C Class I boundaries, checked by hand: with Table 4.2/4.3 every criterion is
    // Level 1 in all categories (zeta_sp 0.378 >= 0.35, zeta_ph 0.31 >= 0.04, Dutch roll 0.74 / 3.66 rad/s, T_R 0.067 s,
    // stable spiral)
    use mav_linear::quality::{Category, Level, mil_f_8785c_class_i};
    let lm = longitudinal_modes(&lon(false)).unwrap();
    let am = lateral_modes(&lat()).unwrap();
    for cat in [Category::A, Category::B, Category::C] {
        let q = mil_f_8785c_class_i(Some(&lm), Some(&am), cat);
        assert_eq!(q.criteria.len(), 7);
        assert_eq!(q.overall(), Some(Level::One));
    }
}
