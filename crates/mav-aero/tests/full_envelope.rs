//! The model over the whole alpha/beta sphere and at any airspeed (docs/vtol.md): the fits
//! unchanged inside the CFD envelope, the flat plate beyond it, blended C^1; the duct-exit flow
//! at rest and in cruise; the torque authority of the stators in hover.

use std::f64::consts::{FRAC_PI_2, PI};

use mav_aero::thesis::{THESIS_MAV_TOML, thesis_mav};
use mav_aero::{
    AeroError, AeroInput, AeroModel, AirData, ComponentBuildUp, DuctFlowLaw, EnvelopeFlags,
    Surfaces, Vehicle, Wrench,
};
use proptest::prelude::*;

mod common;

const RHO: f64 = 1.225; // thesis ch.3 sec.2.1
const G: f64 = 9.81; // thesis ch.3 sec.2.1

// The preset's numbers, copied from their sources (crates/mav-aero/data/thesis_mav.toml says
// where each comes from) so that the hand formulas below do not read them from the model.
const S: f64 = 0.076; // thesis ch.3 sec.2.1
const B: f64 = 0.43; // thesis ch.3 sec.2.1
const A_EXIT: f64 = 0.031415927; // pi (0.1 m)^2, docs/model.md "Reconstructed parameters"
const K_Q: f64 = 0.017491; // m, docs/model.md "Reconstructed parameters"
const C_L_DS: f64 = -0.0425; // per rad, thesis eq 3.12
const C_L_HT: f64 = 0.2514; // per rad, thesis eq 3.4
const L_HT: f64 = 0.2579; // m, docs/model.md "Reconstructed parameters"
const DELTA_S_MAX: f64 = 0.174533; // rad, thesis Table A.4: the CFD and the travel stop at 10 deg
const MASS: f64 = 0.4587; // kg, docs/model.md "Reconstructed parameters"
// The preset's post-stall data (docs/vtol.md, assumptions A1-A4).
const C_N90: f64 = 1.154;
const C_X0: f64 = 0.034;
const C_Y90: f64 = 1.531;
const C_M90: f64 = -0.1085;
const BLEND: f64 = 0.174533;

fn input(v: f64, alpha: f64, beta: f64, thrust_n: f64, surfaces: Surfaces) -> AeroInput {
    AeroInput {
        air: AirData {
            airspeed_mps: v,
            alpha_rad: alpha,
            beta_rad: beta,
            density_kgpm3: RHO,
            ..Default::default()
        },
        surfaces,
        thrust_n,
    }
}

/// The preset without its post-stall table: the thesis fits alone, extrapolated.
fn fits_only() -> ComponentBuildUp {
    let m = thesis_mav().aero;
    assert!(m.post_stall().is_some());
    m.with_post_stall(None).unwrap()
}

// ---------------------------------------------------------------------------------------------
// The duct-exit flow at any airspeed.

/// At rest the exit flow is the fan's alone: `V_exit = sqrt(T/(rho A))`, so
/// `q_exit = rho V_exit^2 / 2 = T / (2 A)` for the thesis's law, its small-angle form and the
/// momentum form alike. By hand, hovering (T = m g = 0.4587 * 9.81 = 4.49985 N):
/// q_exit = 4.49985 / (2 * 0.031415927) = 71.617 Pa. Tolerance: rounding (1e-13 relative).
#[test]
fn analytic_duct_exit_pressure_at_rest_is_thrust_over_twice_the_exit_area() {
    let thesis = thesis_mav().aero;
    let t = MASS * G;
    assert!((t / (2.0 * A_EXIT) - 71.617).abs() < 5e-4);
    for law in [
        DuctFlowLaw::CosAlphaPlusInduced,
        DuctFlowLaw::OnePlusInduced,
        DuctFlowLaw::Momentum,
    ] {
        let m = thesis.clone().with_duct_law(law).unwrap();
        for (thrust, alpha) in [(t, 0.0), (t, 1.2), (2.0, -2.5), (6.0, PI)] {
            let d = m.duct_flow(0.0, alpha, RHO, thrust);
            let want = thrust / (2.0 * A_EXIT);
            assert!(
                (d.dynamic_pressure_pa - want).abs() <= 1e-13 * want,
                "{law:?}: {} vs {want}",
                d.dynamic_pressure_pa
            );
            assert_eq!(d.n(), None);
            assert_eq!(d.freestream_dynamic_pressure_pa, 0.0);
        }
    }
}

/// In cruise the thesis's law is today's `n = cos(alpha) + sqrt(T/(rho A)) / V`, i.e.
/// `q_exit = n^2 qbar` (to rounding), at the level and climb trims of thesis Table 3.1. The
/// momentum form satisfies its own definition `T = rho A V_e (V_e - V cos alpha)` (to rounding)
/// and gives a smaller exit flow: at the level trim n^2 = 1.4342 instead of 2.2182 (by hand:
/// V0 = 15 cos 0.167697 = 14.7896, T/(rho A) = 2.19422 / 0.038485 = 57.0157,
/// V_e = 7.3948 + sqrt(54.6830 + 57.0157) = 17.9635, n^2 = (17.9635 / 15)^2 = 1.4342; the thesis
/// law V_e = 14.7896 + 7.5509 = 22.3404, n^2 = 2.2182 = 1.48936^2). Tolerance of the hand values:
/// their 5 printed digits.
#[test]
fn analytic_duct_law_in_cruise_is_the_thesis_factor_and_the_momentum_form_is_smaller() {
    let thesis = thesis_mav().aero;
    let momentum = thesis.clone().with_duct_law(DuctFlowLaw::Momentum).unwrap();
    let v = 15.0; // thesis ch.3 sec.2.1
    for (t, a) in [(2.19422, 0.167697), (2.56655, 0.165308)] {
        let d = thesis.duct_flow(v, a, RHO, t);
        let n = a.cos() + (t / (RHO * A_EXIT)).sqrt() / v;
        let qbar = 0.5 * RHO * v * v;
        assert!((d.dynamic_pressure_pa - n * n * qbar).abs() <= 1e-13 * n * n * qbar);
        let m = momentum.duct_flow(v, a, RHO, t);
        let ve = m.exit_mps;
        let residual = RHO * A_EXIT * ve * (ve - v * a.cos()) - t;
        assert!(residual.abs() < 1e-12 * t, "momentum residual {residual}");
        assert!(m.dynamic_pressure_pa < d.dynamic_pressure_pa);
    }
    let level = |m: &ComponentBuildUp| m.duct_flow(v, 0.167697, RHO, 2.19422).factor().unwrap();
    assert!((level(&momentum) - 1.4342).abs() < 5e-5);
    assert!((level(&thesis) - 2.2182).abs() < 5e-5);
}

/// The rate-induced tail incidence uses `V_rate = max(V, sqrt(T/(rho A)), 1 m/s)`: in hover the
/// fan's exit velocity, in cruise the thesis's V. By hand at rest with T = 4.5 N and q = 1
/// rad/s: V_rate = sqrt(4.5 / (1.225 * 0.031415927)) = 10.8134 m/s, a_h = -0.05 + 0.2579 /
/// 10.8134 = -0.026150, HT lift = q_exit S C_L,HT(a_h) with q_exit = 4.5 / (2 A) = 71.620 Pa:
/// 71.620 * 0.076 * 0.2514 * (-0.026150) = -0.035784 N (body z force +0.035784 N). In cruise
/// (V = 15 m/s) the incidence is -0.05 + 0.2579 / 15 as in thesis eqs 3.4-3.6. With no flow at
/// all the floor keeps the evaluation finite and the tails carry nothing.
#[test]
fn analytic_rate_terms_use_the_fans_flow_in_hover_and_the_airspeed_in_cruise() {
    let m = thesis_mav().aero;
    let dht = Surfaces {
        delta_ht_rad: -0.05,
        ..Default::default()
    };
    let mut hover = input(0.0, 0.0, 0.0, 4.5, dht);
    hover.air.q_radps = 1.0;
    let b = m.breakdown(&hover).unwrap();
    let v_rate = (4.5 / (RHO * A_EXIT)).sqrt();
    assert!((v_rate - 10.8134).abs() < 5e-5);
    let a_h = -0.05 + L_HT / v_rate;
    let want = -(4.5 / (2.0 * A_EXIT)) * S * C_L_HT * a_h;
    assert!((want - 0.035784).abs() < 5e-7);
    // Rounding only: the same products in another order.
    assert!((b.horizontal_tail.force_n.z() - want).abs() < 1e-14);
    let mut cruise = input(15.0, 0.1, 0.0, 2.2, dht);
    cruise.air.q_radps = 1.0;
    let c = m.breakdown(&cruise).unwrap();
    let q_exit = c.duct.dynamic_pressure_pa;
    let want = -q_exit * S * C_L_HT * (-0.05 + L_HT / 15.0);
    assert!((c.horizontal_tail.force_n.z() - want).abs() < 1e-13 * want.abs());
    let mut still = hover;
    still.thrust_n = 0.0;
    let s = m.breakdown(&still).unwrap();
    assert_eq!(s.horizontal_tail.force_n.norm(), 0.0);
    assert!(s.horizontal_tail.moment_nm.is_finite());
}

// ---------------------------------------------------------------------------------------------
// The model outside the CFD range.

/// One wing-body width beyond the envelope only the flat plate acts: at alpha = 90 deg the
/// normal force `-qbar S C_N,90` along body z and the pitching moment `qbar S b C_m,90`; at
/// beta = 90 deg the side force `-qbar S C_Y,90`; at alpha = 180 deg (tail first) the axial
/// force `+qbar S C_X,0`. By hand at V = 10 m/s: qbar S = 0.5 * 1.225 * 100 * 0.076 = 4.655 N,
/// so F_z = -5.37187 N, M_y = -0.217179 N m, F_y = -7.126805 N, F_x = 0.158270 N. Zero thrust,
/// so the tails and stators carry nothing. Tolerance: rounding of sin/cos at the poles (1e-12).
#[test]
fn analytic_far_outside_the_envelope_the_wing_body_is_the_flat_plate() {
    let m = thesis_mav().aero;
    let qs = 0.5 * RHO * 100.0 * S;
    assert!((qs - 4.655).abs() < 1e-12);
    let wb = |alpha: f64, beta: f64| {
        let b = m
            .breakdown(&input(10.0, alpha, beta, 0.0, Surfaces::default()))
            .unwrap();
        assert!(
            b.envelope.contains(EnvelopeFlags::ALPHA) || b.envelope.contains(EnvelopeFlags::BETA)
        );
        b.wing_body
    };
    let close = |got: f64, want: f64| assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    let normal = wb(FRAC_PI_2, 0.0);
    close(normal.force_n.z(), -qs * C_N90);
    close(normal.force_n.z(), -5.37187);
    close(normal.moment_nm.y(), qs * B * C_M90);
    close(normal.force_n.x(), 0.0);
    let side = wb(0.1, FRAC_PI_2);
    close(side.force_n.y(), -qs * C_Y90);
    close(side.force_n.y(), -7.126805);
    let back = wb(PI, 0.0);
    close(back.force_n.x(), qs * C_X0);
    close(back.force_n.x(), 0.158270);
    // alpha is read modulo 2 pi: 0.3 rad + 2 pi is the fits' 0.3 rad (inside the envelope),
    // not the plate. Rounding of sin/cos of 6.58 rad: 1e-12 N.
    let fits = m
        .breakdown(&input(10.0, 0.3, 0.0, 0.0, Surfaces::default()))
        .unwrap()
        .wing_body;
    let turned = m
        .breakdown(&input(10.0, 0.3 + 2.0 * PI, 0.0, 0.0, Surfaces::default()))
        .unwrap();
    assert!(turned.envelope.is_inside());
    let (df, dm) = delta(fits, turned.wing_body);
    assert!(df < 1e-12 && dm < 1e-12, "{df:e} {dm:e}");
}

/// Half-way through the blend the smooth step is 1/2 (3/4 - 2/8): at alpha = 20 + 5 deg, beta
/// = 0 the wing-body is the mean of the fits (the preset without its post-stall table) and the
/// hand-computed plate; at a quarter (alpha = 20 + 2.5 deg) the weight on the fits is
/// 3 (3/4)^2 - 2 (3/4)^3 = 27/32. V = 12 m/s, zero thrust and rates. Tolerance: rounding.
#[test]
fn analytic_the_blend_weight_is_the_smooth_step() {
    let m = thesis_mav().aero;
    let fits = fits_only();
    let v = 12.0;
    let qs = 0.5 * RHO * v * v * S;
    for (alpha, w) in [
        (0.349066 + BLEND / 2.0, 0.5),
        (0.349066 + BLEND / 4.0, 27.0 / 32.0),
    ] {
        let i = input(v, alpha, 0.0, 0.0, Surfaces::default());
        let got = m.breakdown(&i).unwrap().wing_body;
        let fit = fits.breakdown(&i).unwrap().wing_body;
        let (sa, ca) = alpha.sin_cos();
        let plate = [-qs * C_X0 * ca, 0.0, -qs * C_N90 * sa];
        let plate_m = [0.0, qs * B * C_M90 * sa, 0.0];
        let f = [fit.force_n.x(), fit.force_n.y(), fit.force_n.z()];
        let fm = [fit.moment_nm.x(), fit.moment_nm.y(), fit.moment_nm.z()];
        let g = [got.force_n.x(), got.force_n.y(), got.force_n.z()];
        let gm = [got.moment_nm.x(), got.moment_nm.y(), got.moment_nm.z()];
        for k in 0..3 {
            let want = w * f[k] + (1.0 - w) * plate[k];
            assert!((g[k] - want).abs() < 1e-13, "force {k}: {} vs {want}", g[k]);
            let want = w * fm[k] + (1.0 - w) * plate_m[k];
            assert!(
                (gm[k] - want).abs() < 1e-13,
                "moment {k}: {} vs {want}",
                gm[k]
            );
        }
    }
}

fn surfaces_strategy() -> impl Strategy<Value = Surfaces> {
    (-0.3..0.3f64, -0.3..0.3f64, 0.0..0.17f64).prop_map(|(h, v, s)| Surfaces {
        delta_ht_rad: h,
        delta_vt_rad: v,
        delta_s_rad: s,
    })
}

/// `(|dF| / h, |dM| / h)` that a move of alpha or beta by `h` may not exceed (module docs of
/// this test, `prop_continuous_over_the_whole_sphere`).
fn slope_bound(v: f64, thrust: f64) -> (f64, f64) {
    let qs = 0.5 * RHO * v * v * S;
    let v_exit = v + (thrust / (RHO * A_EXIT)).sqrt();
    // Tails and stators: q_exit moves with cos(alpha), |d q_exit / d alpha| <= rho V_exit V;
    // their force coefficients sum to <= 0.3 (HT, VT lift and drag and stator drag at the
    // test's deflections, eqs 3.4-3.8), arms <= 0.43 m.
    let tails = RHO * v_exit * v * S * 0.3;
    // Wing-body: |w'| <= 1.5 / width = 8.6 / rad times |fit - plate| <= 3 (forces) / 0.2
    // (moments); the fits' slopes with their rotation <= 8 / 0.5 over the blend zone (C_L, C_D
    // at 30 deg: 1.28, 0.64, slopes 2.36, 2.37; C_y at 20 deg 0.53); the plate's <= 2 / 0.2.
    let f = qs * (8.6 * 3.0 + 8.0 + 2.0) + tails;
    let m = qs * B * (8.6 * 0.2 + 0.5 + 0.2) + tails * B;
    (f, m)
}

/// The preset's fits ranges (assumption A8 of docs/vtol.md): alpha -10 to 20 deg, beta
/// +-20 deg; the blend boundaries are their edges and one width beyond.
fn fits_ranges(m: &mav_aero::ComponentBuildUp) -> ([f64; 2], [f64; 2]) {
    let p = m.post_stall().expect("the preset has a post-stall table");
    let env = m.spec().envelope;
    let (fa, fb) = (p.fits_alpha(&env), p.fits_beta(&env));
    assert!((fa[0] + 0.174533).abs() < 1e-12 && (fb[1] - 0.349066).abs() < 1e-12);
    (fa, fb)
}

fn delta(a: Wrench, b: Wrench) -> (f64, f64) {
    (
        (a.force_n - b.force_n).norm(),
        (a.moment_nm - b.moment_nm).norm(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Inside the envelope the post-stall table changes nothing: the preset and the preset
    /// without it give the same breakdown, bit for bit (the plate is not evaluated there).
    #[test]
    fn prop_inside_the_envelope_the_outputs_are_the_fits_bit_for_bit(
        v in 0.0..30.0f64, a in 0.0..0.349066f64, b in -0.174533..0.174533f64,
        p in -2.0..2.0f64, q in -2.0..2.0f64, r in -2.0..2.0f64,
        s in surfaces_strategy(), t in 0.0..6.0f64,
    ) {
        let with = thesis_mav().aero;
        let mut i = input(v, a, b, t, s);
        (i.air.p_radps, i.air.q_radps, i.air.r_radps) = (p, q, r);
        prop_assert_eq!(with.breakdown(&i).unwrap(), fits_only().breakdown(&i).unwrap());
    }

    /// Forces and moments are continuous over the whole sphere, alpha in (-180, 180] deg and
    /// beta in [-90, 90] deg, seam and poles included: a step `h = 1e-6` rad of alpha or beta
    /// moves them by at most `L h`, with `L` from [`slope_bound`] (a jump of the blend, or a
    /// slope it does not allow, fails). Half the cases start the step half a step before a
    /// blend boundary (the envelope's edges and one width beyond), so that it crosses it. Zero
    /// rates: they enter only the strip damping of the fits and the tail incidences, which alpha
    /// and beta do not move.
    #[test]
    fn prop_continuous_over_the_whole_sphere(
        v in 1.0..25.0f64, a in -PI..PI, b in -FRAC_PI_2..FRAC_PI_2,
        s in surfaces_strategy(), t in 0.0..6.0f64, which in 0usize..2, sign in prop::bool::ANY,
        snap in 0usize..8,
    ) {
        let m = thesis_mav().aero;
        let h = if sign { 1e-6 } else { -1e-6 };
        let (fa, fb) = fits_ranges(&m);
        let edges = |[lo, hi]: [f64; 2]| [lo - BLEND, lo, hi, hi + BLEND];
        let (mut a, mut b) = (a, b);
        if snap < 4 {
            if which == 0 {
                a = edges(fa)[snap] - h / 2.0;
            } else {
                b = edges(fb)[snap] - h / 2.0;
            }
        }
        let x = input(v, a, b, t, s);
        let mut y = x;
        match which {
            0 => y.air.alpha_rad = if a + h > PI { a + h - 2.0 * PI } else { a + h },
            _ => y.air.beta_rad = (b + h).clamp(-FRAC_PI_2, FRAC_PI_2),
        }
        let (df, dm) = delta(m.evaluate(&x).unwrap().wrench, m.evaluate(&y).unwrap().wrench);
        let (lf, lm) = slope_bound(v, t);
        // Rounding of two evaluations, |F| <= 20 N.
        let fp = 1e-12;
        prop_assert!(df <= lf * 1e-6 + fp, "|dF| = {df:e} > {:e}", lf * 1e-6);
        prop_assert!(dm <= lm * 1e-6 + fp, "|dM| = {dm:e} > {:e}", lm * 1e-6);
    }

    /// C^1 across each blend boundary (the fits' edges alpha = -10, 20 deg, beta = +-20 deg,
    /// and one blend width beyond each): the one-sided slopes `(f(x0 + h) - f(x0)) / h` and
    /// `(f(x0) - f(x0 - h)) / h` of every force and moment component agree within `h M2`, `M2`
    /// bounding the second derivative: the smooth step's `6 / width^2 = 197 / rad^2` times
    /// |fit - plate| <= 3 (forces, 0.2 for moments), plus `3 / width` times the slopes' difference
    /// (<= 10), plus the fits' and plate's own curvature (<= 20): 900 qbar S (forces), 80 qbar S b
    /// (moments), with h = 1e-6: 9e-4 qbar S. A blend with a slope jump fails by far: a linear
    /// ramp over the same width jumps by |fit - plate| / width, 2.9 qbar S per rad for the lift
    /// at 20 deg (0.87 against 0.36). The tails' curvature in alpha is <= rho (V_exit + V) V S
    /// 0.3; rounding 1e-12 N over h.
    #[test]
    fn prop_c1_across_each_blend_boundary(
        v in 3.0..25.0f64, other in -PI..PI, s in surfaces_strategy(), t in 0.0..6.0f64,
        edge in 0usize..8,
    ) {
        let m = thesis_mav().aero;
        let (fa, fb) = fits_ranges(&m);
        let (is_alpha, x0) = match edge {
            0 => (true, fa[0] - BLEND),
            1 => (true, fa[0]),
            2 => (true, fa[1]),
            3 => (true, fa[1] + BLEND),
            4 => (false, fb[0] - BLEND),
            5 => (false, fb[0]),
            6 => (false, fb[1]),
            _ => (false, fb[1] + BLEND),
        };
        let at = |x: f64| {
            let i = if is_alpha {
                // beta over its whole range (inside and outside its own blend).
                input(v, x, other / 2.0, t, s)
            } else {
                // alpha over the sphere.
                input(v, other, x, t, s)
            };
            m.evaluate(&i).unwrap().wrench
        };
        let h = 1e-6;
        let (lo, mid, hi) = (at(x0 - h), at(x0), at(x0 + h));
        let qs = 0.5 * RHO * v * v * S;
        let v_exit = v + (t / (RHO * A_EXIT)).sqrt();
        let tails = RHO * (v_exit + v) * v * S * 0.3;
        let tol_f = h * (900.0 * qs + tails) + 2e-12 / h;
        let tol_m = h * (80.0 * qs * B + tails * B) + 2e-12 / h;
        let comps = |w: Wrench| [
            w.force_n.x(), w.force_n.y(), w.force_n.z(),
            w.moment_nm.x(), w.moment_nm.y(), w.moment_nm.z(),
        ];
        let (l, c, r) = (comps(lo), comps(mid), comps(hi));
        for k in 0..6 {
            let (left, right) = ((c[k] - l[k]) / h, (r[k] - c[k]) / h);
            let tol = if k < 3 { tol_f } else { tol_m };
            prop_assert!(
                (right - left).abs() <= tol,
                "edge {edge} at {x0}, component {k}: slopes {left} and {right}, tol {tol:e}"
            );
        }
    }

    /// Mirror symmetry over the whole sphere: beta, delta_VT, p, r -> negatives flip side force,
    /// roll and yaw and keep the longitudinal forces and the pitching moment, as inside the
    /// envelope (`prop_mirror_symmetry` of tests/thesis.rs); the stators and the motor torque
    /// roll one way only and are left out the same way.
    #[test]
    fn prop_mirror_symmetry_over_the_whole_sphere(
        v in 0.0..25.0f64, a in -PI..PI, b in -FRAC_PI_2..FRAC_PI_2,
        p in -1.0..1.0f64, q in -1.0..1.0f64, r in -1.0..1.0f64,
        s in surfaces_strategy(), t in 0.0..6.0f64,
    ) {
        let m = thesis_mav().aero;
        let mut i = input(v, a, b, t, s);
        i.surfaces.delta_s_rad = 0.0;
        (i.air.p_radps, i.air.q_radps, i.air.r_radps) = (p, q, r);
        let mut mirrored = i;
        mirrored.air.beta_rad = -b;
        mirrored.surfaces.delta_vt_rad = -i.surfaces.delta_vt_rad;
        mirrored.air.p_radps = -p;
        mirrored.air.r_radps = -r;
        let (err, scale) =
            common::mirror_error(&m.breakdown(&i).unwrap(), &m.breakdown(&mirrored).unwrap());
        prop_assert!(err < 1e-12 * scale, "{err:e}");
    }
}

/// The seam of the sphere: alpha = 180 deg and -180 deg + h are neighbours (the plate alone acts
/// there, and the duct flow depends on cos alpha), and at the poles beta = +-90 deg alpha does
/// not matter (the air comes from the side whatever alpha is). Tolerance: the slope bound of
/// `prop_continuous_over_the_whole_sphere` over 2e-6 rad; rounding at the poles (1e-12 N).
#[test]
fn analytic_the_seam_and_the_poles_are_continuous() {
    let m = thesis_mav().aero;
    let s = Surfaces {
        delta_ht_rad: 0.1,
        delta_vt_rad: -0.05,
        delta_s_rad: 0.05,
    };
    let w = |a: f64, b: f64| m.evaluate(&input(12.0, a, b, 3.0, s)).unwrap().wrench;
    let (lf, lm) = slope_bound(12.0, 3.0);
    let (df, dm) = delta(w(PI, 0.2), w(-PI + 1e-6, 0.2));
    assert!(df <= lf * 1e-6 && dm <= lm * 1e-6, "seam: {df:e} {dm:e}");
    for pole in [FRAC_PI_2, -FRAC_PI_2] {
        let at_pole = w(0.0, pole);
        for a in [-3.0, -1.0, 0.5, 2.0, PI] {
            // The tails' flow still turns with alpha (q_exit from V cos alpha), so compare the
            // wing-body alone.
            let i = |a: f64| input(12.0, a, pole, 3.0, s);
            let (x, y) = (
                m.breakdown(&i(0.0)).unwrap().wing_body,
                m.breakdown(&i(a)).unwrap().wing_body,
            );
            let (df, dm) = delta(x, y);
            assert!(
                df < 1e-12 && dm < 1e-12,
                "pole {pole}, alpha {a}: {df:e} {dm:e}"
            );
        }
        assert!(at_pole.force_n.is_finite());
    }
}

// ---------------------------------------------------------------------------------------------
// Torque authority in hover (docs/vtol.md).

/// In hover (V = 0) the motor torque `k_Q T` and the stators' `C_l,dS delta_S q_exit S b` both
/// scale with T (q_exit = T / (2 A)), so the deflection that zeroes the roll moment is
/// `delta_S = 2 A k_Q / (-C_l,dS S b)` whatever the thrust. By hand: 2 * 0.031415927 * 0.017491
/// / (0.0425 * 0.076 * 0.43) = 0.791268 rad (45.3 deg), 4.53 times the stators' 0.174533 rad of
/// CFD data and travel (thesis Table A.4). The model's root is found from its own roll moment
/// (linear in delta_S: the stators' C_l is the line of eq 3.12, extrapolated beyond 10 deg by the
/// curve's policy, and flagged outside the envelope), at three thrusts. Tolerance: rounding (the
/// secant of a line is exact to 1e-12).
#[test]
fn analytic_hover_stator_deflection_for_zero_roll_is_beyond_the_travel() {
    let m = thesis_mav().aero;
    let hand = 2.0 * A_EXIT * K_Q / (-C_L_DS * S * B);
    assert!((hand - 0.791268).abs() < 5e-7);
    for thrust in [2.0, MASS * G, 6.0] {
        let roll = |ds: f64| {
            let s = Surfaces {
                delta_s_rad: ds,
                ..Default::default()
            };
            m.evaluate(&input(0.0, 0.0, 0.0, thrust, s))
                .unwrap()
                .wrench
                .moment_nm
                .x()
        };
        let (l0, l1) = (roll(0.0), roll(0.1));
        let root = -0.1 * l0 / (l1 - l0);
        assert!(
            (root - hand).abs() < 1e-12,
            "T = {thrust}: model {root}, hand {hand}"
        );
        assert!(roll(root).abs() < 1e-12 * l0.abs());
        // The motor torque the stators face: k_Q T, against at most their travel's worth.
        assert!((l0 - K_Q * thrust).abs() < 1e-6 * K_Q * thrust);
        assert!(root > 4.5 * DELTA_S_MAX);
        let s = Surfaces {
            delta_s_rad: root,
            ..Default::default()
        };
        let out = m.evaluate(&input(0.0, 0.0, 0.0, thrust, s)).unwrap();
        assert!(out.envelope.contains(EnvelopeFlags::DELTA_S));
    }
}

// ---------------------------------------------------------------------------------------------
// Bad blend and thrust data.

fn preset_with(from: &str, to: &str) -> String {
    assert!(THESIS_MAV_TOML.contains(from), "{from}");
    THESIS_MAV_TOML.replacen(from, to, 1)
}

fn load_err(from: &str, to: &str) -> String {
    Vehicle::from_toml_str(&preset_with(from, to))
        .unwrap_err()
        .to_string()
}

/// Bad post-stall and thrust data are refused with the field's path, its value and the line
/// of its key: a blend width that is not positive, one that reaches a pole (alpha's bound is
/// pi - 0.349066 = 2.792527, beta's pi/2 - 0.174533 = 1.396263), a non-finite or non-positive
/// plate coefficient, an unknown key, thrust limits out of order.
#[test]
fn bad_input_post_stall_and_thrust_data_name_the_field_and_value() {
    let blend = "blend_alpha_rad = 0.174533";
    let e = load_err(blend, "blend_alpha_rad = -0.1");
    assert!(
        e.contains("aero.post_stall.blend_alpha_rad")
            && e.contains("-0.1")
            && e.contains("positive"),
        "{e}"
    );
    let text = preset_with(blend, "blend_alpha_rad = 3.0");
    match Vehicle::from_toml_str(&text).unwrap_err() {
        AeroError::TomlValue {
            key, source, line, ..
        } => {
            assert_eq!(key, "aero.post_stall.blend_alpha_rad");
            let want_line = text[..text.find("blend_alpha_rad = 3.0").unwrap()]
                .matches('\n')
                .count()
                + 1;
            assert_eq!(line, want_line);
            let AeroError::BlendTooWide { value, max, .. } = *source else {
                panic!("expected BlendTooWide, got {source:?}");
            };
            assert_eq!(value, 3.0);
            assert!((max - (PI - 0.349066)).abs() < 1e-15);
        }
        other => panic!("expected a located error, got {other:?}"),
    }
    // the pole at 90 deg, the fits' edge at 20 deg: below 70 deg = 1.2217 rad
    let e = load_err("blend_beta_rad = 0.174533", "blend_beta_rad = 1.4");
    assert!(
        e.contains("aero.post_stall.blend_beta_rad") && e.contains("1.4") && e.contains("1.2217"),
        "{e}"
    );
    let e = load_err(
        "fits_beta_rad = [-0.349066, 0.349066]",
        "fits_beta_rad = [-0.1, 0.349066]",
    );
    assert!(
        e.contains("aero.post_stall.fits_beta_rad")
            && e.contains("-0.1")
            && e.contains("must contain the envelope's range [-0.174533"),
        "{e}"
    );
    let e = load_err("normal_force_90 = 1.154", "normal_force_90 = 0.0");
    assert!(
        e.contains("aero.post_stall.normal_force_90") && e.contains("positive"),
        "{e}"
    );
    let e = load_err("yaw_90 = 0.0231", "yaw_90 = inf");
    assert!(
        e.contains("aero.post_stall.yaw_90") && e.contains("finite"),
        "{e}"
    );
    let e = load_err("yaw_90 = 0.0231", "yaw_90 = 0.0231\nblend_width = 0.1");
    assert!(
        e.contains("blend_width") && e.contains("unknown field"),
        "{e}"
    );
    // The same checks when the table is set in code.
    let m = thesis_mav().aero;
    let mut wide = *m.post_stall().unwrap();
    wide.blend_beta_rad = 1.4;
    assert!(matches!(
        m.with_post_stall(Some(wide)),
        Err(AeroError::BlendTooWide { ref field, value, .. })
            if field == "aero.post_stall.blend_beta_rad" && value == 1.4
    ));
    let e = load_err("max_thrust_n = 6.0", "max_thrust_n = -1.0");
    assert!(
        e.contains("aero.motor.max_thrust_n") && e.contains("-1"),
        "{e}"
    );
    let e = load_err("min_thrust_n = 0.0", "min_thrust_n = 7.5");
    assert!(
        e.contains("aero.motor.max_thrust_n") && e.contains("7.5") && e.contains("6"),
        "{e}"
    );
}
