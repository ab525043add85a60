//! Thesis chapter 4, reproduced from the printed derivatives: every table beside the thesis's
//! numbers (thesis, ours, relative error), and root-locus, Bode and step plots as SVG in
//! `target/mav-out/linear_analysis/`.
//!
//! ```text
//! cargo run --example linear_analysis
//! ```

mod common;

use common::outln;
use mav::linear::models::{LateralOptions, LongitudinalOptions, lateral_model, longitudinal_model};
use mav::linear::quality::{Category, mil_f_8785c_class_i};
use mav::linear::root_locus::closed_loop;
use mav::linear::thesis::{self, printed};
use mav::linear::{
    C64, LinearError, ModeKind, Modes, MuConvention, StateSpace, TransferFunction, lateral_modes,
    longitudinal_modes,
};
use mav::sim::plot::Plot;
use mav::sim::report::{ThesisLoci, root_locus_svg, thesis_loci};
use std::process::ExitCode;

fn row(name: &str, thesis: f64, ours: f64) {
    let rel = if thesis == 0.0 {
        (ours - thesis).abs()
    } else {
        ((ours - thesis) / thesis).abs()
    };
    outln!("  {name:<28} {thesis:>14.6} {ours:>14.6} {:>10.2e}", rel);
}

fn header(title: &str) {
    outln!("\n{title}");
    outln!(
        "  {:<28} {:>14} {:>14} {:>10}",
        "quantity",
        "thesis",
        "ours",
        "rel. err"
    );
}

fn upper(tf: &TransferFunction) -> Vec<C64> {
    tf.zeros().iter().copied().filter(|z| z.im >= 0.0).collect()
}

fn mode(m: &Modes, k: ModeKind) -> &mav::linear::DynamicMode {
    m.get(k).expect("mode present in the thesis models")
}

fn main() -> ExitCode {
    common::exit_status(try_main())
}

fn try_main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let out = common::out_only(
        "linear_analysis",
        "Thesis chapter 4 from the printed derivatives: tables beside the thesis, root-locus, Bode and step plots.",
    );
    let r = thesis::reference_condition();
    let lon_d = thesis::table_4_2(MuConvention::AsPrinted);
    let lon = longitudinal_model(&lon_d, &r, LongitudinalOptions::default())?;
    let lon_h = longitudinal_model(&lon_d, &r, LongitudinalOptions { altitude: true })?;
    let lat = lateral_model(&thesis::table_4_3(), &r, LateralOptions::default())?;

    outln!(
        "Thesis chapter 4 from the printed derivatives (Table 4.2 with M_u as printed, Table 4.3)."
    );

    // ---------------------------------------------------------------- derivatives
    let inp = thesis::derivative_inputs_printed();
    let s = inp.longitudinal()?;
    let c1 = thesis::c1_1().into_inner();
    let d = s.get();
    header("App. C1.1 (stability axes) from the formulas of Table 4.1 / C1.1");
    for (n, t, o) in [
        ("X_u", c1.x_u, d.x_u),
        ("Z_u", c1.z_u, d.z_u),
        ("X_w", c1.x_w, d.x_w),
        ("Z_w", c1.z_w, d.z_w),
        ("M_w", c1.m_w, d.m_w),
        ("X_q", c1.x_q, d.x_q),
        ("Z_q", c1.z_q, d.z_q),
        ("M_q", c1.m_q, d.m_q),
        ("X_dHT", c1.x_delta_ht, d.x_delta_ht),
        ("Z_dHT", c1.z_delta_ht, d.z_delta_ht),
        ("M_dHT", c1.m_delta_ht, d.m_delta_ht),
    ] {
        row(n, t, o);
    }
    let b = s.to_body(thesis::ALPHA_E_RAD, MuConvention::AsPrinted)?;
    let bc = s.to_body(thesis::ALPHA_E_RAD, MuConvention::Corrected)?;
    let t42 = lon_d.get();
    let b = b.get();
    header("Table 4.2 (body axes) = formulas + exact rotation (eqs 4.21-4.23)");
    for (n, t, o) in [
        ("X_u", t42.x_u, b.x_u),
        ("X_w", t42.x_w, b.x_w),
        ("X_q", t42.x_q, b.x_q),
        ("X_dHT", t42.x_delta_ht, b.x_delta_ht),
        ("Z_u", t42.z_u, b.z_u),
        ("Z_w", t42.z_w, b.z_w),
        ("Z_q", t42.z_q, b.z_q),
        ("Z_dHT", t42.z_delta_ht, b.z_delta_ht),
        ("M_u (as printed)", t42.m_u, b.m_u),
        (
            "M_u (corrected, eq 4.23)",
            thesis::M_U_CORRECTED,
            bc.get().m_u,
        ),
        ("M_w", t42.m_w, b.m_w),
        ("M_q", t42.m_q, b.m_q),
        ("M_dHT", t42.m_delta_ht, b.m_delta_ht),
    ] {
        row(n, t, o);
    }
    let l = inp.lateral()?;
    let l = l.get();
    let t43 = thesis::table_4_3().into_inner();
    header("Table 4.3 (body axes) from eqs 4.24-4.36");
    for (n, t, o) in [
        ("Y_beta", t43.y_beta, l.y_beta),
        ("Y_p", t43.y_p, l.y_p),
        ("Y_r", t43.y_r, l.y_r),
        ("Y_dVT", t43.y_delta_vt, l.y_delta_vt),
        ("L_beta", t43.l_beta, l.l_beta),
        ("L_p", t43.l_p, l.l_p),
        ("L_r", t43.l_r, l.l_r),
        ("L_dS", t43.l_delta_s, l.l_delta_s),
        ("N_beta", t43.n_beta, l.n_beta),
        ("N_p", t43.n_p, l.n_p),
        ("N_r", t43.n_r, l.n_r),
        ("N_dVT", t43.n_delta_vt, l.n_delta_vt),
    ] {
        row(n, t, o);
    }

    // ---------------------------------------------------------------- longitudinal
    let lm = longitudinal_modes(&lon)?;
    let sp = mode(&lm, ModeKind::ShortPeriod);
    let ph = mode(&lm, ModeKind::Phugoid);
    header("Eq 4.42 poles and eq 4.44 modes (longitudinal)");
    row("short period re", printed::SHORT_PERIOD.0, sp.eigenvalue.re);
    row("short period im", printed::SHORT_PERIOD.1, sp.eigenvalue.im);
    row("phugoid re", printed::PHUGOID.0, ph.eigenvalue.re);
    row("phugoid im", printed::PHUGOID.1, ph.eigenvalue.im);
    row("zeta_sp", printed::ZETA_SP, sp.damping_ratio());
    row(
        "omega_n,sp [rad/s]",
        printed::OMEGA_SP,
        sp.natural_frequency(),
    );
    row("zeta_ph", printed::ZETA_PH, ph.damping_ratio());
    row(
        "omega_n,ph [rad/s]",
        printed::OMEGA_PH,
        ph.natural_frequency(),
    );

    let u = lon.transfer_function_by_label("delta_ht", "u")?;
    let w = lon.transfer_function_by_label("delta_ht", "w")?;
    let th = lon.transfer_function_by_label("delta_ht", "theta")?;
    let h = lon_h.transfer_function_by_label("delta_ht", "h")?;
    header("Eqs 4.45-4.47 factored transfer functions");
    // Eqs 4.45-4.46: gain, a real zero and a complex pair (upper half-plane member).
    for (name, (gain, real, (pair_re, pair_im)), tf) in
        [("u", printed::U_DHT, &u), ("w", printed::W_DHT, &w)]
    {
        let zs = upper(tf);
        let zero = zs.iter().find(|z| z.im == 0.0);
        let pair = zs.iter().find(|z| z.im > 0.0);
        row(&format!("{name}/dHT gain"), gain, tf.gain());
        row(
            &format!("{name}/dHT zero"),
            real,
            zero.map_or(f64::NAN, |z| z.re),
        );
        row(
            &format!("{name}/dHT zero pair re"),
            pair_re,
            pair.map_or(f64::NAN, |z| z.re),
        );
        row(
            &format!("{name}/dHT zero pair im"),
            pair_im,
            pair.map_or(f64::NAN, |z| z.im),
        );
    }
    row("theta/dHT gain", printed::THETA_DHT.0, th.gain());
    row(
        "theta/dHT zero 1",
        printed::THETA_DHT.1[1],
        th.zeros()[0].re,
    );
    row(
        "theta/dHT zero 2",
        printed::THETA_DHT.1[0],
        th.zeros()[1].re,
    );
    outln!("  ours: u/dHT     = {u:.2}\n  ours: w/dHT     = {w:.2}\n  ours: theta/dHT = {th:.2}");

    header("Eq 4.56 theta/dHT coefficients (thesis inconsistent with Table 4.2 by up to 1.5 %)");
    for (k, (t, o)) in printed::EQ_4_56_NUM.iter().zip(th.numerator()).enumerate() {
        row(&format!("num s^{}", 2 - k), *t, o);
    }
    for (k, (t, o)) in printed::EQ_4_56_DEN
        .iter()
        .zip(th.denominator())
        .enumerate()
    {
        row(&format!("den s^{}", 4 - k), *t, o);
    }
    header("Eq 4.62 h/dHT coefficients (h' = V theta - w)");
    for (k, (t, o)) in printed::EQ_4_62_NUM.iter().zip(h.numerator()).enumerate() {
        row(&format!("num s^{}", 3 - k), *t, o);
    }
    for (k, (t, o)) in printed::EQ_4_62_DEN.iter().zip(h.denominator()).enumerate() {
        row(&format!("den s^{}", 5 - k), *t, o);
    }

    // ---------------------------------------------------------------- lateral
    let am = lateral_modes(&lat)?;
    let dr = mode(&am, ModeKind::DutchRoll);
    let roll = mode(&am, ModeKind::Roll);
    let spiral = mode(&am, ModeKind::Spiral);
    header("Eq 4.48 poles and eq 4.52 modes (lateral, Ixz = 0, V beta' form)");
    row("Dutch roll re", printed::DUTCH_ROLL.0, dr.eigenvalue.re);
    row("Dutch roll im", printed::DUTCH_ROLL.1, dr.eigenvalue.im);
    row("roll", printed::ROLL, roll.eigenvalue.re);
    row("spiral", printed::SPIRAL, spiral.eigenvalue.re);
    row("zeta_dr", printed::ZETA_DR, dr.damping_ratio());
    row(
        "omega_n,dr [rad/s]",
        printed::OMEGA_DR,
        dr.natural_frequency(),
    );
    row("T_s [s]", printed::T_SPIRAL, spiral.time_constant());
    row("T_r [s]", printed::T_ROLL, roll.time_constant());

    let bv = lat
        .transfer_function_by_label("delta_vt", "beta")?
        .cancel(1e-8);
    let pv = lat
        .transfer_function_by_label("delta_vt", "psi")?
        .cancel(1e-8);
    let fs = lat
        .transfer_function_by_label("delta_s", "phi")?
        .cancel(1e-8);
    header("Eqs 4.53-4.55 factored transfer functions (heading pole cancelled as printed)");
    // Eqs 4.53-4.54: gain and three real zeros (printed in the reverse order).
    for (name, (gain, zeros), tf) in [
        ("beta", printed::BETA_DVT, &bv),
        ("psi", printed::PSI_DVT, &pv),
    ] {
        row(&format!("{name}/dVT gain"), gain, tf.gain());
        for (k, z) in tf.zeros().iter().enumerate() {
            row(&format!("{name}/dVT zero {}", k + 1), zeros[2 - k], z.re);
        }
    }
    row("phi/dS gain", printed::PHI_DS.0, fs.gain());
    row("phi/dS zero pair re", printed::PHI_DS.1.0, fs.zeros()[0].re);
    row("phi/dS zero pair im", printed::PHI_DS.1.1, fs.zeros()[0].im);
    outln!("  ours: beta/dVT = {bv:.2}\n  ours: psi/dVT  = {pv:.2}\n  ours: phi/dS   = {fs:.2}");

    // ---------------------------------------------------------------- Tables 4.4-4.6
    outln!("\nTable 4.4 (linear column; the non-linear column is the thesis's Simulink estimate)");
    outln!(
        "  {:<28} {:>14} {:>14} {:>14}",
        "quantity",
        "thesis nonlin",
        "thesis linear",
        "ours linear"
    );
    outln!(
        "  {:<28} {:>14} {:>14} {:>14.4}",
        "zeta_ph",
        0.2,
        0.3117,
        ph.damping_ratio()
    );
    outln!(
        "  {:<28} {:>14} {:>14} {:>14.4}",
        "omega_ph [rad/s]",
        0.78,
        0.5553,
        ph.natural_frequency()
    );
    outln!(
        "  {:<28} {:>14} {:>14} {:>14.4}",
        "zeta_sp",
        "N.A.",
        0.378,
        sp.damping_ratio()
    );
    outln!(
        "  {:<28} {:>14} {:>14} {:>14.4}",
        "omega_d,sp [rad/s]",
        8.38,
        9.9544,
        sp.damped_frequency()
    );

    outln!("\nTables 4.5 / 4.6: peer MAVs (printed) and this MAV (ours)");
    outln!(
        "  {:<12} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "vehicle",
        "w_sp",
        "z_sp",
        "w_ph",
        "z_ph",
        "w_dr",
        "z_dr",
        "T_s",
        "T_r"
    );
    let opt = |v: Option<f64>| v.map_or("-".to_owned(), |x| format!("{x:.2}"));
    for p in thesis::peer_mavs() {
        outln!(
            "  {:<12} {:>8.2} {:>8.2} {:>8} {:>8} {:>8.2} {:>8.2} {:>8.2} {:>8.2}",
            p.name,
            p.omega_sp,
            p.zeta_sp,
            opt(p.omega_ph),
            opt(p.zeta_ph),
            p.omega_dr,
            p.zeta_dr,
            p.t_spiral,
            p.t_roll
        );
    }
    outln!(
        "  {:<12} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2}",
        "ours",
        sp.natural_frequency(),
        sp.damping_ratio(),
        ph.natural_frequency(),
        ph.damping_ratio(),
        dr.natural_frequency(),
        dr.damping_ratio(),
        spiral.time_constant(),
        roll.time_constant()
    );

    outln!("\nMIL-F-8785C, Class I (ours)");
    for cat in [Category::A, Category::B, Category::C] {
        let q = mil_f_8785c_class_i(Some(&lm), Some(&am), cat);
        let overall = q
            .overall()
            .map_or("no criterion".to_owned(), |l| l.to_string());
        outln!("  category {cat}: overall {overall}");
        for c in &q.criteria {
            outln!(
                "    {:<34} {:>9.4}  {:<18}  ({})",
                c.name,
                c.value,
                c.level,
                c.paragraph
            );
        }
    }

    // ---------------------------------------------------------------- root locus
    let ThesisLoci {
        pitch,
        pitch_locus: rl_p,
        altitude: alt,
        altitude_locus: rl_h,
    } = thesis_loci()?;
    header("Root-locus gains K_a, G_c = K_a/(s+10), 1 + G_c(-G) = 0 (ch.4 sec.7)");
    let first =
        |v: &[mav::linear::root_locus::CriticalPoint]| v.first().map_or(f64::NAN, |c| c.gain);
    row(
        "pitch: short period RHP",
        printed::KA_SHORT_PERIOD_RHP,
        first(&rl_p.imaginary_axis),
    );
    row(
        "pitch: phugoid real axis",
        printed::KA_PHUGOID_REAL,
        first(&rl_p.real_axis),
    );
    row(
        "altitude: unstable",
        printed::KA_ALTITUDE_UNSTABLE,
        first(&rl_h.imaginary_axis),
    );

    // corrected M_u (docs/model.md#i1)
    let lon_c = longitudinal_model(
        &thesis::table_4_2(MuConvention::Corrected),
        &r,
        LongitudinalOptions::default(),
    )?;
    let lc = longitudinal_modes(&lon_c)?;
    let (spc, phc) = (
        mode(&lc, ModeKind::ShortPeriod),
        mode(&lc, ModeKind::Phugoid),
    );
    outln!(
        "\nWith the corrected M_u = +1.1492: short period {:.4} +- {:.4}i, phugoid {:.4} +- {:.4}i \
         (omega_n {:.3}, zeta {:.3}); Simulink estimate 0.78 rad/s, 0.2",
        spc.eigenvalue.re,
        spc.eigenvalue.im,
        phc.eigenvalue.re,
        phc.eigenvalue.im,
        phc.natural_frequency(),
        phc.damping_ratio()
    );

    our_model_modes(&lm, &am)?;
    hover_modes_table()?;

    // ---------------------------------------------------------------- plots
    std::fs::create_dir_all(&out).map_err(mav::sim::report::at(&out))?;
    for (file, title, l, rl) in [
        (
            "root_locus_pitch.svg",
            "Pitch loop root locus (TF 4.56, G_c = K_a/(s+10))",
            &pitch,
            &rl_p,
        ),
        (
            "root_locus_altitude.svg",
            "Altitude loop root locus (TF 4.62)",
            &alt,
            &rl_h,
        ),
    ] {
        std::fs::write(
            out.join(file),
            root_locus_svg(title, l, rl, (-16.0, 4.0), 15.0),
        )?;
    }
    let omegas: Vec<f64> = (0..400)
        .map(|k| 10f64.powf(-2.0 + 5.0 * k as f64 / 399.0))
        .collect();
    let mut mag = Plot::new(
        "Bode magnitude (Table 4.2 model)",
        "omega [rad/s]",
        "|G| [dB]",
    );
    let mut pha = Plot::new(
        "Bode phase (Table 4.2 model)",
        "omega [rad/s]",
        "phase [deg]",
    );
    mag.log_x = true;
    pha.log_x = true;
    for (name, tf, colour) in [
        ("theta/dHT", &th, "#1f77b4"),
        ("u/dHT", &u, "#d62728"),
        ("w/dHT", &w, "#2ca02c"),
    ] {
        let b = tf.bode(&omegas);
        mag = mag.line(
            name,
            colour,
            b.iter().map(|p| (p.omega_rad_s, p.magnitude_db)).collect(),
        );
        pha = pha.line(
            name,
            colour,
            b.iter().map(|p| (p.omega_rad_s, p.phase_deg)).collect(),
        );
    }
    std::fs::write(out.join("bode_magnitude.svg"), mag.to_svg())?;
    std::fs::write(out.join("bode_phase.svg"), pha.to_svg())?;
    let mut st = Plot::new(
        "Pitch autopilot step, theta/theta_ref (TF 4.56)",
        "t [s]",
        "theta / theta_ref",
    );
    for (ka, colour) in [(0.3, "#1f77b4"), (1.5, "#2ca02c"), (3.0, "#d62728")] {
        let cl = closed_loop(&pitch, ka)?.to_state_space()?;
        let resp = cl.step(0, 10.0, 2001)?;
        st = st.line(
            &format!("K_a = {ka}"),
            colour,
            resp.t
                .iter()
                .copied()
                .zip(resp.y[0].iter().copied())
                .collect(),
        );
    }
    std::fs::write(out.join("step_pitch_autopilot.svg"), st.to_svg())?;
    let open = step_plot(
        &lon,
        "Open-loop response to a unit delta_HT step (Table 4.2)",
        10.0,
    )?;
    std::fs::write(out.join("step_open_loop.svg"), open.to_svg())?;
    outln!("\nSVG plots written to {}", out.display());
    Ok(())
}

/// Our model beside the thesis's tables: the numerical linearisation of our nonlinear 6-DOF
/// model (`mav_linear::nonlinear`) and the thesis's formulas fed from our aero model with the
/// consistent tail factor n^2 (`mav_linear::aero_derivatives`), both at our 15 m/s level trim.
fn our_model_modes(lm: &Modes, am: &Modes) -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    use mav::aero::thesis::thesis_mav;
    use mav::dynamics::Aircraft;
    use mav::dynamics::environment::{Calm, ConstantDensity};
    use mav::linear::aero_derivatives::{TailFactor, derivative_inputs_at_trim};
    use mav::linear::nonlinear::{LinearizeOptions, linearize_trim};
    use mav::trim::{Level, TrimCondition, TrimOptions, trim};

    let v = thesis_mav();
    let ac = Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL);
    let p = trim(
        &ac,
        &TrimCondition::level(Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
        &TrimOptions::default(),
    )?;
    let lin = linearize_trim(&ac, &p, &LinearizeOptions::default())?;
    let num_lon = longitudinal_modes(&lin.longitudinal(LongitudinalOptions::default())?)?;
    let num_lat = lateral_modes(&lin.lateral()?)?;
    let di = derivative_inputs_at_trim(&ac, &p, TailFactor::Consistent)?;
    let lon_b = di
        .longitudinal()?
        .to_body(p.alpha_rad, MuConvention::Corrected)?;
    let ana_lon = longitudinal_modes(&longitudinal_model(
        &lon_b,
        &lin.reference,
        LongitudinalOptions::default(),
    )?)?;
    let ana_lat = lateral_modes(&lateral_model(
        &di.lateral()?,
        &lin.reference,
        LateralOptions {
            exact_kinematics: true,
        },
    )?)?;
    outln!(
        "\nOur model at our 15 m/s level trim (alpha {:.4}, d_HT {:.4}, n^2 = {:.4}) beside the \
         thesis tables (Table 4.2 M_u as printed, Table 4.3, N_d = 1.52361)",
        p.alpha_rad,
        p.controls.surfaces.delta_ht_rad,
        di.tail_factor
    );
    outln!(
        "  {:<22} {:>11} {:>11} {:>11} {:>10}",
        "quantity",
        "thesis",
        "ours num.",
        "ours anal.",
        "num/thesis"
    );
    let r = |name: &str, t: f64, n: f64, a: f64| {
        outln!(
            "  {name:<22} {t:>11.4} {n:>11.4} {a:>11.4} {:>+9.1}%",
            100.0 * (n - t) / t.abs()
        );
    };
    for (k, label, th, num, ana) in [
        (
            ModeKind::ShortPeriod,
            "short period",
            lm,
            &num_lon,
            &ana_lon,
        ),
        (ModeKind::Phugoid, "phugoid", lm, &num_lon, &ana_lon),
        (ModeKind::DutchRoll, "Dutch roll", am, &num_lat, &ana_lat),
    ] {
        let (t, n, a) = (mode(th, k), mode(num, k), mode(ana, k));
        r(
            &format!("{label} re"),
            t.eigenvalue.re,
            n.eigenvalue.re,
            a.eigenvalue.re,
        );
        r(
            &format!("{label} im"),
            t.eigenvalue.im,
            n.eigenvalue.im,
            a.eigenvalue.im,
        );
        r(
            &format!("{label} zeta"),
            t.damping_ratio(),
            n.damping_ratio(),
            a.damping_ratio(),
        );
        r(
            &format!("{label} wn [rad/s]"),
            t.natural_frequency(),
            n.natural_frequency(),
            a.natural_frequency(),
        );
    }
    for (k, label) in [(ModeKind::Roll, "roll"), (ModeKind::Spiral, "spiral")] {
        let (t, n, a) = (mode(am, k), mode(&num_lat, k), mode(&ana_lat, k));
        r(
            &format!("{label} pole"),
            t.eigenvalue.re,
            n.eigenvalue.re,
            a.eigenvalue.re,
        );
        r(
            &format!("{label} T [s]"),
            t.time_constant(),
            n.time_constant(),
            a.time_constant(),
        );
    }
    outln!(
        "  (ours num. = central-difference Jacobian of the 6-DOF model; ours anal. = eqs \
         4.21-4.36 with n^2, which neglect the duct-flow\n   dependence on u and alpha, the \
         body-fixed tail force and the drag rotation with beta: docs/validation.md)"
    );
    Ok(())
}

/// The hover modes of our model (docs/vtol.md, "Linearisation about hover"): the
/// rotation-vector linearisation at the hover trim of each design variant of the vertical
/// mission, beside the cruise modes above.
fn hover_modes_table() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    use mav::sim::vtol::DesignVariant;
    for variant in [DesignVariant::WideStators, DesignVariant::CounterRotating] {
        hover_modes_of(variant)?;
    }
    outln!(
        "  (no restoring moment and no drag across the fan axis at rest: a tilt accelerates the \
         vehicle sideways at g per rad and nothing brings it back;\n   the zero roots of each \
         tilt are a chain tilt -> velocity -> position, which grows like t^2 after a tilt: \
         docs/vtol.md)"
    );
    Ok(())
}

fn hover_modes_of(
    variant: mav::sim::vtol::DesignVariant,
) -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    use mav::dynamics::Aircraft;
    use mav::dynamics::environment::{Calm, ConstantDensity};
    use mav::linear::hover_modes;
    use mav::linear::nonlinear::{LinearizeOptions, linearize_hover};
    use mav::trim::{Hover, trim_hover};

    let v = variant.vehicle()?;
    let ac = Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL);
    let o = variant.limits();
    let h = trim_hover(
        &ac,
        &Hover {
            altitude_m: 10.0,
            heading_rad: 0.0,
        },
        &o,
    )?;
    let lin = linearize_hover(&ac, &h, &LinearizeOptions::default())?;
    let modes = hover_modes(&lin.system)?;
    outln!(
        "\nHover of {}: thrust {:.4} N, d_S {:.4} rad; \
         rotation-vector linearisation (the Euler angles are singular at 90 deg of pitch)",
        variant.describe(),
        h.controls.thrust_n,
        h.controls.surfaces.delta_s_rad
    );
    outln!(
        "  {:<40} {:>22} {:>14} {:>9}  {}",
        "mode",
        "eigenvalue [1/s]",
        "omega_n [rad/s]",
        "damping",
        "time"
    );
    for m in &modes.modes {
        let name = match m.kind {
            ModeKind::Heave => "heave (along body x, the fan axis)",
            ModeKind::Spin => "spin about body x (p, rot_x)",
            ModeKind::TiltBodyY => "tilt about body y + translation along z",
            ModeKind::TiltBodyZ => "tilt about body z + translation along y",
            ModeKind::Position => "horizontal position (north, east)",
            ModeKind::Altitude => "altitude",
            _ => "other",
        };
        let z = m.eigenvalue;
        let eig = if z.im == 0.0 {
            format!("{:.4}", z.re)
        } else {
            format!("{:.4} ± {:.4}i", z.re, z.im)
        };
        let (damping, time) = if z.norm() == 0.0 {
            ("-".to_owned(), "neutral: 0, an integrator".to_owned())
        } else if let Some(t) = m.time_to_double() {
            (
                format!("{:.3}", m.damping_ratio()),
                format!("unstable, doubles in {t:.2} s"),
            )
        } else {
            (
                format!("{:.3}", m.damping_ratio()),
                format!("stable, time constant {:.3} s", m.time_constant()),
            )
        };
        outln!(
            "  {name:<40} {eig:>22} {:>14.4} {damping:>9}  {time}",
            m.natural_frequency()
        );
    }
    Ok(())
}

fn step_plot(sys: &StateSpace, title: &str, t_final: f64) -> Result<Plot, LinearError> {
    let r = sys.step(0, t_final, 2001)?;
    let mut p = Plot::new(title, "t [s]", "state per rad of delta_HT");
    for (k, colour) in ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]
        .iter()
        .enumerate()
        .take(sys.n_outputs())
    {
        p = p.line(
            &sys.outputs()[k],
            colour,
            r.t.iter().copied().zip(r.y[k].iter().copied()).collect(),
        );
    }
    Ok(p)
}
