//! Validation of `mav-aero` against the thesis (Nguyen 2010) and analytic properties.
//!
//! Reference numbers are copied here with their citation; the reconstructed trim points are
//! those of the project's reconstruction (docs/model.md, "Reconstructed parameters": thesis
//! Table 3.1 to its printed digits).

use mav_aero::thesis::{CnBetaFit, ThesisMavOptions, appendix_a, thesis_mav, thesis_mav_with};
use mav_aero::{
    AeroError, AeroInput, AeroModel, AirData, DuctFlowLaw, Inertia, MassProperties, OutOfRange,
    Surfaces, Vehicle, body_to_wind, fit_least_squares, wind_to_body,
};
use mav_frames::{Body, Vec3, Wind};
use proptest::prelude::*;

mod common;

const RHO: f64 = 1.225; // thesis ch.3 sec.2.1 (qbar = 137.8125 N/m^2 at 15 m/s)
const G: f64 = 9.81; // thesis ch.3 sec.2.1
const V: f64 = 15.0; // thesis ch.3 sec.2.1, cruise
const QS: f64 = 10.47375; // qbar S, thesis ch.3 sec.2.1 (printed 10.4738)
const QSB: f64 = 4.5037125; // qbar S b, thesis ch.3 sec.2.1 (printed 4.5037)

/// Residuals of the straight-flight balance (thesis eqs 3.17-3.22 with zero rates and
/// accelerations, 3.32-3.34), normalised: [X/qS, Z/qS, L/qSb, M/qSb].
fn straight_flight_residuals(
    thrust: f64,
    alpha: f64,
    delta_ht: f64,
    delta_s: f64,
    gamma: f64,
) -> [f64; 4] {
    let vehicle = thesis_mav();
    let input = AeroInput {
        air: AirData {
            airspeed_mps: V,
            alpha_rad: alpha,
            density_kgpm3: RHO,
            ..Default::default()
        },
        surfaces: Surfaces {
            delta_ht_rad: delta_ht,
            delta_s_rad: delta_s,
            delta_vt_rad: 0.0,
        },
        thrust_n: thrust,
    };
    let out = vehicle.aero.evaluate(&input).unwrap();
    assert!(out.envelope.is_inside());
    let m = vehicle.mass.mass_kg();
    let theta = alpha + gamma;
    let f = out.wrench.force_n;
    let x = thrust + f.x() - m * G * theta.sin();
    let z = f.z() + m * G * theta.cos();
    [
        x / QS,
        z / QS,
        out.wrench.moment_nm.x() / QSB,
        out.wrench.moment_nm.y() / QSB,
    ]
}

/// thesis eqs 3.32-3.34 close at the reconstructed level trim (Table 3.1: T 2.1941 N, alpha 0.1677,
/// delta_HT -0.052, delta_S 0.0904; reconstructed to more digits: 2.19422, 0.167697, -0.052021,
/// 0.090391). Tolerance 1e-4 of qbar S / qbar S b (the trim digits are 5-6 figures).
#[test]
fn val_thesis_level_trim_balance_closes() {
    let r = straight_flight_residuals(2.19422, 0.167697, -0.052021, 0.090391, 0.0);
    for (k, v) in r.iter().enumerate() {
        assert!(v.abs() < 1e-4, "equation {k}: residual {v}");
    }
}

/// thesis Table 3.1 climb at 1 m/s (gamma = asin(1/15)): T 2.5663, alpha 0.1653, theta 0.232,
/// delta_HT -0.0486, delta_S 0.1001; reconstructed 2.56655, 0.165308, -0.048613, 0.100084.
#[test]
fn val_thesis_climb_trim_balance_closes() {
    let r = straight_flight_residuals(
        2.56655,
        0.165308,
        -0.048613,
        0.100084,
        (1.0_f64 / 15.0).asin(),
    );
    for (k, v) in r.iter().enumerate() {
        assert!(v.abs() < 1e-4, "equation {k}: residual {v}");
    }
}

/// The stators cancel the motor torque at both trims (the roll balance behind Table 3.1's
/// delta_S), component by component.
#[test]
fn val_thesis_stators_cancel_motor_torque() {
    let vehicle = thesis_mav();
    for (t, a, dht, ds) in [
        (2.19422, 0.167697, -0.052021, 0.090391),
        (2.56655, 0.165308, -0.048613, 0.100084),
    ] {
        let input = AeroInput {
            air: AirData {
                airspeed_mps: V,
                alpha_rad: a,
                density_kgpm3: RHO,
                ..Default::default()
            },
            surfaces: Surfaces {
                delta_ht_rad: dht,
                delta_s_rad: ds,
                delta_vt_rad: 0.0,
            },
            thrust_n: t,
        };
        let b = vehicle.aero.breakdown(&input).unwrap();
        let stator = b.stators.moment_nm.x();
        let motor = b.motor.moment_nm.x();
        assert!(motor > 0.0 && stator < 0.0);
        assert!(
            ((stator + motor) / QSB).abs() < 1e-4,
            "stator {stator} motor {motor}"
        );
    }
}

/// Duct factor n at the trims (the reconstruction of eqs 3.14/3.16, docs/model.md#parameters:
/// level 1.48936, climb 1.53080), to 1e-4.
#[test]
fn val_thesis_duct_factor_at_trims() {
    let vehicle = thesis_mav();
    let level = vehicle
        .aero
        .duct_flow(V, 0.167697, RHO, 2.19422)
        .n()
        .unwrap();
    let climb = vehicle
        .aero
        .duct_flow(V, 0.165308, RHO, 2.56655)
        .n()
        .unwrap();
    assert!((level - 1.48936).abs() < 1e-4, "level n = {level}");
    assert!((climb - 1.53080).abs() < 1e-4, "climb n = {climb}");
}

/// The trait's duct flow (what a trim reports) is the flow that acted in the evaluation: the
/// breakdown's, for the three duct laws, at the level trim (n 1.48936, the constant factor's
/// n = sqrt(1.52361)) and at zero thrust (n = cos alpha); a bare model without a duct says none.
#[test]
fn analytic_duct_flow_at_is_the_evaluated_duct_flow() {
    struct Bare;
    impl AeroModel for Bare {
        fn evaluate(&self, _: &AeroInput) -> Result<mav_aero::AeroOutput, AeroError> {
            Ok(mav_aero::AeroOutput::default())
        }
    }
    let input = |alpha_rad: f64, thrust_n: f64| AeroInput {
        air: AirData {
            airspeed_mps: V,
            alpha_rad,
            density_kgpm3: RHO,
            q_radps: 0.1,
            ..Default::default()
        },
        surfaces: Surfaces {
            delta_ht_rad: -0.052021,
            delta_s_rad: 0.090391,
            ..Default::default()
        },
        thrust_n,
    };
    let thesis = thesis_mav().aero;
    let constant = thesis
        .clone()
        .with_duct_law(DuctFlowLaw::ConstantFactor { factor: 1.52361 })
        .unwrap();
    for (model, i, n) in [
        (&thesis, input(0.167697, 2.19422), 1.48936),
        (&thesis, input(0.3, 0.0), 0.3f64.cos()),
        (&constant, input(0.167697, 2.19422), 1.52361f64.sqrt()),
    ] {
        let at = model.duct_flow_at(&i).unwrap();
        assert_eq!(at, model.breakdown(&i).unwrap().duct);
        let got = at.n().unwrap();
        assert!((got - n).abs() < 1e-4, "n {got}, expected {n}");
    }
    assert_eq!(Bare.duct_flow_at(&input(0.1, 2.0)), None);
}

/// qbar S and qbar S b of thesis ch.3 sec.2.1 come out of the preset's geometry and density.
#[test]
fn val_thesis_reference_pressures() {
    let vehicle = thesis_mav();
    let d = vehicle.aero.duct_flow(V, 0.0, RHO, 0.0);
    let g = vehicle.aero.geometry();
    assert!((d.freestream_dynamic_pressure_pa - 137.8125).abs() < 1e-9);
    assert!((d.freestream_dynamic_pressure_pa * g.wing_area_m2 - QS).abs() < 1e-9);
    assert!((d.freestream_dynamic_pressure_pa * g.wing_area_m2 * g.span_m - QSB).abs() < 1e-9);
    // thesis eq 3.36: mg/(qbar S) = 0.4296 (4 digits)
    assert!((vehicle.mass.mass_kg() * G / QS - 0.4296).abs() < 5e-5);
}

fn assert_digits(name: &str, got: f64, printed: f64, half_unit: f64) {
    assert!(
        (got - printed).abs() <= half_unit,
        "{name}: fit {got}, printed {printed} (+-{half_unit})"
    );
}

/// Least squares over the shipped App. A tables reproduces the printed fits to their printed
/// digits (thesis eqs 3.1, 3.2, 3.4-3.6, 3.8-3.12). The half-unit tolerance is
/// the rounding of the printed coefficient. Table A.1's C_m row as extracted does not match eq
/// 3.3 (docs/model.md#i11) and is not asserted.
#[test]
fn val_thesis_appendix_a_fits_reproduce_printed_coefficients() {
    let a = appendix_a(OutOfRange::Extrapolate).unwrap();
    let fit = |t: &mav_aero::Table1D, p: &[i32]| fit_least_squares(t.x(), t.y(), p).unwrap();
    // eq 3.1: C_L = 2.3565 a + 0.0492 (least-squares line through A.1)
    let c = fit(&a.wb_lift, &[0, 1]);
    assert_digits("CL0", c[0], 0.0492, 5e-5);
    assert_digits("CLa", c[1], 2.3565, 5e-5);
    // eq 3.2: C_D = 2.3422 a^2 - 0.0787 a + 0.034 (quadratic through the 3 points of A.1)
    let c = fit(&a.wb_drag, &[0, 1, 2]);
    assert_digits("CD0", c[0], 0.034, 5e-4);
    assert_digits("CD1", c[1], -0.0787, 5e-5);
    assert_digits("CD2", c[2], 2.3422, 5e-5);
    // eqs 3.9-3.11: lines through the origin over A.2
    assert_digits("Cy_b", fit(&a.wb_side, &[1])[0], -1.5236, 5e-5);
    assert_digits("Cl_b", fit(&a.wb_roll, &[1])[0], -0.0083, 5e-5);
    assert_digits("Cn_b", fit(&a.wb_yaw, &[1])[0], 0.0218, 5e-5);
    // eq 3.4, 3.6 over A.3 (through the origin)
    assert_digits("CL_HT", fit(&a.tail_lift, &[1])[0], 0.2514, 5e-5);
    assert_digits("Cm_HT", fit(&a.tail_pitch, &[1])[0], -0.1631, 5e-5);
    // eq 3.12 over A.4 (through the origin)
    assert_digits("Cl_S", fit(&a.stator_roll, &[1])[0], -0.0425, 5e-5);
}

/// The odd cubic C_n fit of eq 3.11 (0.2508 beta^3 + 0.0153 beta) is the least-squares fit over
/// Table A.2 in the basis {beta, beta^3}, to its printed digits. The quadratic drag fits of eqs
/// 3.5 and 3.8 are not exactly least squares in {1, x^2}: LS gives 0.00885 + 0.1617 x^2 for the
/// tails (printed 0.0087, 0.1629) and 0.03709 + 0.2553 x^2 for the stators (printed 0.0371,
/// 0.2557); asserted to 2 %, the size of that difference (docs/validation.md).
#[test]
fn val_thesis_appendix_a_quadratic_and_cubic_fits() {
    let a = appendix_a(OutOfRange::Extrapolate).unwrap();
    let fit = |t: &mav_aero::Table1D, p: &[i32]| fit_least_squares(t.x(), t.y(), p).unwrap();
    let c = fit(&a.wb_yaw, &[1, 3]);
    assert_digits("Cn_b (cubic, linear term)", c[0], 0.0153, 5e-5);
    assert_digits("Cn_b3 (cubic)", c[1], 0.2508, 5e-5);
    let c = fit(&a.stator_drag, &[0, 2]);
    assert_digits("CD0_S", c[0], 0.0371, 5e-5);
    assert!((c[1] - 0.2557).abs() < 0.02 * 0.2557, "stator drag {c:?}");
    let c = fit(&a.tail_drag, &[0, 2]);
    assert!(
        (c[0] - 0.0087).abs() < 0.02 * 0.0087 && (c[1] - 0.1629).abs() < 0.02 * 0.1629,
        "tail drag {c:?}"
    );
}

#[test]
fn analytic_preset_parses_and_options_apply() {
    let cubic = thesis_mav();
    let linear = thesis_mav_with(ThesisMavOptions {
        cn_beta: CnBetaFit::Linear,
    });
    let mut input = AeroInput {
        air: AirData {
            airspeed_mps: V,
            alpha_rad: 0.1,
            beta_rad: 0.1,
            density_kgpm3: RHO,
            ..Default::default()
        },
        ..Default::default()
    };
    input.thrust_n = 2.0;
    let nc = cubic.aero.breakdown(&input).unwrap().wing_body;
    let nl = linear.aero.breakdown(&input).unwrap().wing_body;
    assert!(nc.moment_nm != nl.moment_nm);
    // eq 3.11 at beta = 0.1: linear 0.00218, cubic 0.2508e-3 + 0.00153 = 0.0017808 (stability axes)
    let cn = |w: mav_aero::Wrench| {
        let (s, c) = 0.1_f64.sin_cos();
        (w.moment_nm.x() * -s + w.moment_nm.z() * c) / QSB
    };
    assert!((cn(nl) - 0.00218).abs() < 1e-12 && (cn(nc) - 0.0017808).abs() < 1e-12);
}

/// The exit-velocity law is a run-time choice: the constant factor is the thesis's N_d.
#[test]
fn analytic_duct_law_is_a_runtime_choice() {
    let m = thesis_mav().aero;
    let c = m
        .clone()
        .with_duct_law(DuctFlowLaw::ConstantFactor { factor: 1.52361 })
        .unwrap();
    let o = m
        .clone()
        .with_duct_law(DuctFlowLaw::OnePlusInduced)
        .unwrap();
    let f = |m: &mav_aero::ComponentBuildUp| m.duct_flow(V, 0.1677, RHO, 2.1941).factor().unwrap();
    assert!((f(&c) - 1.52361).abs() < 1e-12);
    let vi = (2.1941 / (RHO * std::f64::consts::PI * 0.01)).sqrt();
    assert!((f(&o) - ((V + vi) / V).powi(2)).abs() < 1e-6);
    assert!((f(&m) - ((V * 0.1677_f64.cos() + vi) / V).powi(2)).abs() < 1e-6);
    assert!(matches!(
        m.with_duct_law(DuctFlowLaw::ConstantFactor { factor: -1.0 }),
        Err(AeroError::NonPositive { .. })
    ));
}

#[test]
fn bad_input_envelope_is_reported_not_panicked() {
    let m = thesis_mav().aero;
    let input = AeroInput {
        air: AirData {
            airspeed_mps: 0.0,
            alpha_rad: 1.5,
            beta_rad: 0.3,
            density_kgpm3: RHO,
            ..Default::default()
        },
        surfaces: Surfaces {
            delta_s_rad: -0.1,
            ..Default::default()
        },
        thrust_n: 5.0,
    };
    let out = m.evaluate(&input).unwrap();
    assert!(out.wrench.force_n.is_finite() && out.wrench.moment_nm.is_finite());
    let names: Vec<_> = out.envelope.names().collect();
    assert_eq!(names, ["alpha", "beta", "delta_s"]);
    // The same with a curve that refuses to extrapolate.
    let mut spec = m.spec().clone();
    spec.wing_body.lift = spec.wing_body.lift.with_out_of_range(OutOfRange::Error);
    let strict = mav_aero::ComponentBuildUp::new(spec).unwrap();
    assert!(matches!(
        strict.evaluate(&input),
        Err(AeroError::OutOfRange {
            quantity: "alpha",
            ..
        })
    ));
    let mut bad = input;
    bad.air.q_radps = f64::NAN;
    assert!(matches!(
        m.evaluate(&bad),
        Err(AeroError::NonFiniteInput {
            quantity: "q_radps",
            ..
        })
    ));
}

// ---------------------------------------------------------------------------------------------
// Bad input: each validation error has a test.

#[test]
fn bad_input_air_data_names_the_first_offending_input() {
    let m = thesis_mav().aero;
    let good = AeroInput {
        air: AirData {
            airspeed_mps: V,
            alpha_rad: 0.1677,
            density_kgpm3: RHO,
            ..Default::default()
        },
        surfaces: Surfaces::default(),
        thrust_n: 2.1941,
    };
    assert!(m.evaluate(&good).is_ok());
    let with = |f: &dyn Fn(&mut AeroInput)| {
        let mut i = good;
        f(&mut i);
        m.evaluate(&i)
    };
    // Non-finite values first, in AirData / surfaces / thrust order.
    assert!(matches!(
        with(&|i| {
            i.surfaces.delta_vt_rad = f64::INFINITY;
            i.air.r_radps = f64::NAN;
            i.air.airspeed_mps = -1.0;
        }),
        Err(AeroError::NonFiniteInput { quantity: "r_radps", value }) if value.is_nan()
    ));
    assert!(matches!(
        with(&|i| i.thrust_n = f64::NEG_INFINITY),
        Err(AeroError::NonFiniteInput { quantity: "thrust_n", value }) if value == f64::NEG_INFINITY
    ));
    // Then a negative airspeed, then a non-positive density.
    let out_of_range = |q: &'static str, v: f64| AeroError::OutOfRange {
        quantity: q,
        value: v,
        lo: 0.0,
        hi: f64::INFINITY,
    };
    assert_eq!(
        with(&|i| {
            i.air.airspeed_mps = -2.0;
            i.air.density_kgpm3 = 0.0;
        })
        .err(),
        Some(out_of_range("airspeed_mps", -2.0))
    );
    assert_eq!(
        with(&|i| i.air.density_kgpm3 = -0.5).err(),
        Some(out_of_range("density_kgpm3", -0.5))
    );
    assert_eq!(
        with(&|i| i.air.density_kgpm3 = 0.0).err(),
        Some(out_of_range("density_kgpm3", 0.0))
    );
}

#[test]
fn bad_input_mass_and_inertia() {
    let i = Inertia::new(0.00154, 0.0044, 0.00569, 0.0).unwrap();
    assert_eq!(
        MassProperties::new(-0.5, i),
        Err(AeroError::NonPositive {
            field: "mass.mass_kg".into(),
            value: -0.5
        })
    );
    assert!(matches!(
        MassProperties::new(f64::NAN, i),
        Err(AeroError::NonFinite { .. })
    ));
    assert_eq!(
        Inertia::new(0.0, 1.0, 1.0, 0.0),
        Err(AeroError::NonPositive {
            field: "mass.inertia.ixx_kgm2".into(),
            value: 0.0
        })
    );
    assert!(matches!(
        Inertia::new(1.0, f64::INFINITY, 1.0, 0.0),
        Err(AeroError::NonFinite { .. })
    ));
    assert_eq!(
        Inertia::new(1.0, 1.5, 1.0, 1.0),
        Err(AeroError::InertiaNotPositiveDefinite {
            field: "mass.inertia".into(),
            ixx: 1.0,
            izz: 1.0,
            ixz: 1.0
        })
    );
    let err = Inertia::new(1.0, 1.5, 1.0, 1.0).unwrap_err().to_string();
    assert!(
        err.starts_with("mass.inertia:") && err.contains("ixx = 1") && err.contains("ixz = 1"),
        "{err}"
    );
    // Ixx + Iyy < Izz: no rigid body has it.
    let e = Inertia::new(0.001, 0.002, 0.004, 0.0).unwrap_err();
    let AeroError::InertiaTriangleInequality {
        ref field,
        principal,
        largest,
        sum_of_others,
    } = e
    else {
        panic!("expected InertiaTriangleInequality, got {e:?}");
    };
    assert_eq!(field, "mass.inertia");
    assert!((largest - 0.004).abs() < 1e-15 && (sum_of_others - 0.003).abs() < 1e-15);
    assert!((principal[0] - 0.001).abs() < 1e-15 && (principal[1] - 0.002).abs() < 1e-15);
    let msg = e.to_string();
    assert!(
        msg.starts_with("mass.inertia:") && msg.contains("0.004") && msg.contains("0.003"),
        "{msg}"
    );
}

#[test]
fn bad_input_toml_names_the_field_and_value() {
    let text = mav_aero::thesis::THESIS_MAV_TOML.replace("mass_kg = 0.4587", "mass_kg = -0.4587");
    let err = Vehicle::from_toml_str(&text).unwrap_err().to_string();
    assert!(
        err.contains("mass.mass_kg") && err.contains("-0.4587"),
        "{err}"
    );
    let text = mav_aero::thesis::THESIS_MAV_TOML.replace("izz_kgm2 = 0.00569", "izz_kgm2 = 0.009");
    let err = Vehicle::from_toml_str(&text).unwrap_err().to_string();
    assert!(
        err.contains("mass.inertia")
            && err.contains("triangle inequality")
            && err.contains("0.009"),
        "{err}"
    );
    let text = mav_aero::thesis::THESIS_MAV_TOML.replace("ixz_kgm2 = 0.0 ", "ixz_kgm2 = 0.003 ");
    let err = Vehicle::from_toml_str(&text).unwrap_err().to_string();
    assert!(
        err.contains("mass.inertia") && err.contains("positive definite") && err.contains("0.003"),
        "{err}"
    );
    let text = mav_aero::thesis::THESIS_MAV_TOML.replace("span_m = 0.43", "span_m = 0.0");
    let err = Vehicle::from_toml_str(&text).unwrap_err().to_string();
    assert!(
        err.contains("aero.geometry.span_m") && err.contains("positive"),
        "{err}"
    );
    let text = mav_aero::thesis::THESIS_MAV_TOML.replace(
        "coefficients = [0.0492, 2.3565]",
        "coefficients = [0.0492, nan]",
    );
    let err = Vehicle::from_toml_str(&text).unwrap_err().to_string();
    assert!(err.contains("finite") && err.contains("NaN"), "{err}");
    let text = mav_aero::thesis::THESIS_MAV_TOML.replace(
        "lift = { kind = \"polynomial\", coefficients = [0.0492, 2.3565], range = [0.0, 0.349066], out_of_range = \"extrapolate\" }",
        "lift = { kind = \"table\", x = [0.0, 0.2, 0.1], y = [0.0, 0.5, 0.8] }",
    );
    let err = Vehicle::from_toml_str(&text).unwrap_err().to_string();
    assert!(
        err.contains("increase strictly") && err.contains("0.1"),
        "{err}"
    );
    assert!(matches!(
        Vehicle::from_toml_str("name = 3"),
        Err(AeroError::Toml { .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// Property tests.

fn input_strategy() -> impl Strategy<Value = AeroInput> {
    (
        (
            5.0..25.0f64,
            0.0..0.349f64,
            -0.17..0.17f64,
            -1.0..1.0f64,
            -1.0..1.0f64,
            -1.0..1.0f64,
        ),
        (-0.3..0.3f64, -0.3..0.3f64, 0.0..0.17f64, 0.0..5.0f64),
    )
        .prop_map(|((v, a, b, p, q, r), (dht, dvt, ds, t))| AeroInput {
            air: AirData {
                airspeed_mps: v,
                alpha_rad: a,
                beta_rad: b,
                density_kgpm3: RHO,
                p_radps: p,
                q_radps: q,
                r_radps: r,
            },
            surfaces: Surfaces {
                delta_ht_rad: dht,
                delta_vt_rad: dvt,
                delta_s_rad: ds,
            },
            thrust_n: t,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Mirror symmetry about the x-z plane: beta, delta_VT, p, r -> negatives flip side force,
    /// roll and yaw and keep the longitudinal forces. The stators and the motor torque are not
    /// mirror-symmetric (they roll), so they are switched off (delta_S = 0, thrust's k_Q term
    /// is removed by comparing without the motor component).
    #[test]
    fn prop_mirror_symmetry(input in input_strategy()) {
        let m = thesis_mav().aero;
        let mut i = input;
        i.surfaces.delta_s_rad = 0.0;
        let mut mirrored = i;
        mirrored.air.beta_rad = -i.air.beta_rad;
        mirrored.surfaces.delta_vt_rad = -i.surfaces.delta_vt_rad;
        mirrored.air.p_radps = -i.air.p_radps;
        mirrored.air.r_radps = -i.air.r_radps;
        let (err, scale) =
            common::mirror_error(&m.breakdown(&i).unwrap(), &m.breakdown(&mirrored).unwrap());
        prop_assert!(err < 1e-12 * scale, "{err:e}");
    }

    /// Wind -> body is a rotation: it preserves the norm and its transpose inverts it.
    #[test]
    fn prop_wind_to_body_is_a_rotation(a in -3.2..3.2f64, b in -1.6..1.6f64, x in -10.0..10.0f64, y in -10.0..10.0f64, z in -10.0..10.0f64) {
        let w = Vec3::<Wind>::new(x, y, z);
        let body = wind_to_body(w, a.sin_cos(), b.sin_cos());
        prop_assert!((body.norm() - w.norm()).abs() < 1e-12 * (1.0 + w.norm()));
        let back = body_to_wind(body, a.sin_cos(), b.sin_cos());
        prop_assert!((back - w).norm() < 1e-12 * (1.0 + w.norm()));
        // The wind x axis is the air-relative velocity direction [ca cb, sb, sa cb].
        let v = wind_to_body(Vec3::new(1.0, 0.0, 0.0), a.sin_cos(), b.sin_cos());
        prop_assert!((v - Vec3::<Body>::new(a.cos() * b.cos(), b.sin(), a.sin() * b.cos())).norm() < 1e-12);
    }

    /// Forces and moments are Lipschitz in every input (Hölder-1/2 in thrust near zero): a
    /// nudge `h` of any input moves the force and the moment by at most `L |h|`, with `L` built
    /// from the model's own scales at the sample ([`lipschitz_bound`]). A jump, or a slope
    /// larger than the fits allow, fails. Over 4e6 nudges of the same box the largest change
    /// seen was 0.29-0.92 of the force bound and 0.07-0.80 of the moment bound, per input.
    #[test]
    fn prop_continuous_in_every_input(input in input_strategy(), which in 0usize..10, sign in prop::bool::ANY) {
        let m = thesis_mav().aero;
        let h = if sign { 1e-7 } else { -1e-7 };
        let mut j = input;
        match which {
            0 => j.air.airspeed_mps += h,
            1 => j.air.alpha_rad += h,
            2 => j.air.beta_rad += h,
            3 => j.air.p_radps += h,
            4 => j.air.q_radps += h,
            5 => j.air.r_radps += h,
            6 => j.surfaces.delta_ht_rad += h,
            7 => j.surfaces.delta_vt_rad += h,
            8 => j.surfaces.delta_s_rad += h,
            _ => j.thrust_n = (j.thrust_n + h).max(0.0),
        }
        let a = m.evaluate(&input).unwrap().wrench;
        let b = m.evaluate(&j).unwrap().wrench;
        let (lf, lm) = lipschitz_bound(&m, &input, &j, which);
        // Round-off of the two evaluations (|F| ~ 10 N, 1e-15 relative per operation).
        let fp = 1e-13 * (1.0 + a.force_n.norm() + a.moment_nm.norm());
        let (df, dm) = ((a.force_n - b.force_n).norm(), (a.moment_nm - b.moment_nm).norm());
        prop_assert!(df <= lf + fp, "input {which}: |dF| = {df:e} > {lf:e}");
        prop_assert!(dm <= lm + fp, "input {which}: |dM| = {dm:e} > {lm:e}");
    }
}

/// Bound on the slope of every wing-body coefficient, including the turn of the wind-axis
/// force with alpha and beta: |dC_L/da| = 2.3565, |dC_D/da| <= 1.56 on [0, 0.35], |dC_y/db| =
/// 1.5236 (eqs 3.1, 3.2, 3.9), so |dC/da| <= 2.83, plus |C| <= 0.95 from the rotation: 4 /rad.
const KAPPA_WB: f64 = 4.0;
/// Largest |C_L|, |C_D|, |C_y| of the wing-body over the test box (0.87, 0.29, 0.26): |C| <= 1.
const C_WB_MAX: f64 = 1.0;
/// Slope bound of the wing-body moment coefficients (qbar S b), with their turn from stability
/// to body axes: |dC_m/da| = 0.1009 (eq 3.3), |dC_n/db| <= 0.038 (cubic eq 3.11 at 0.17 rad),
/// and |C_l, C_m, C_n| <= 0.04 turned by alpha: 0.2 /rad.
const KAPPA_M_WB: f64 = 0.2;
/// Largest wing-body moment coefficient over the test box (|C_m| <= 0.037): 0.1.
const C_M_WB_MAX: f64 = 0.1;
/// Slope bound of the tail and stator coefficients per rad of incidence (C_L,HT 0.2514, dC_D
/// 2 * 0.1629 * 0.35 = 0.114, C_m,HT 0.1631; eqs 3.4-3.8, 3.12): 0.3 /rad.
const KAPPA_T: f64 = 0.3;
/// Sum of the tail and stator force coefficients at |incidence| <= 0.35 (HT and VT 0.088 +
/// 0.029 each, stator drag 0.045): 0.28 < 0.3.
const C_T_MAX: f64 = 0.3;

/// `(L_force * |h|, L_moment * |h|)`: how far force (N) and moment (N m) may move when input
/// `which` goes from `x` to `y` (the order of `prop_continuous_in_every_input`), from the scales of
/// the model: the free-stream and duct-exit dynamic pressures at the sample, the coefficient
/// slope bounds above, the arms, the strip integral J, and `k_Q`.
fn lipschitz_bound(
    m: &mav_aero::ComponentBuildUp,
    x: &AeroInput,
    y: &AeroInput,
    which: usize,
) -> (f64, f64) {
    let spec = m.spec();
    let g = spec.geometry;
    let (s, b) = (g.wing_area_m2, g.span_m);
    let (l_ht, l_vt) = (spec.horizontal_tail.arm_m, spec.vertical_tail.arm_m);
    let arm = b.max(l_ht).max(l_vt);
    let rho = x.air.density_kgpm3;
    let v = x.air.airspeed_mps.max(y.air.airspeed_mps);
    let v_rate = x
        .air
        .airspeed_mps
        .min(y.air.airspeed_mps)
        .max(spec.rate_min_airspeed_mps);
    let t_hi = x.thrust_n.max(y.thrust_n);
    let t_lo = x.thrust_n.min(y.thrust_n);
    let induced = |t: f64| (t / (rho * g.duct_exit_area_m2)).sqrt();
    let v_exit = v + induced(t_hi);
    let qs = 0.5 * rho * v * v * s; // qbar S
    let qts = 0.5 * rho * v_exit * v_exit * s; // q_t S (n^2 qbar S)
    let omega = x.air.p_radps.abs() + x.air.q_radps.abs() + x.air.r_radps.abs();
    // Strip damping rho V J [..] (p, r): its brackets are below KAPPA_WB.
    let strip = rho * v * spec.wing_body.strip_integral_m4 * KAPPA_WB;
    let h = [
        y.air.airspeed_mps - x.air.airspeed_mps,
        y.air.alpha_rad - x.air.alpha_rad,
        y.air.beta_rad - x.air.beta_rad,
        y.air.p_radps - x.air.p_radps,
        y.air.q_radps - x.air.q_radps,
        y.air.r_radps - x.air.r_radps,
        y.surfaces.delta_ht_rad - x.surfaces.delta_ht_rad,
        y.surfaces.delta_vt_rad - x.surfaces.delta_vt_rad,
        y.surfaces.delta_s_rad - x.surfaces.delta_s_rad,
        y.thrust_n - x.thrust_n,
    ][which]
        .abs();
    let (lf, lm) = match which {
        // d(qbar S)/dV = rho V S, d(q_t S)/dV <= rho V_exit S; the rate incidences q l / V
        // move by omega l / V^2; the strip damping is proportional to V.
        0 => {
            let tail = rho * v_exit * s * C_T_MAX + KAPPA_T * qts * omega * arm / (v_rate * v_rate);
            let f = rho * v * s * C_WB_MAX + tail;
            let m = rho * v * s * b * C_M_WB_MAX + tail * arm + strip / v * 3.0 * omega;
            (f, m)
        }
        // Wing-body slopes and rotation; q_t falls with cos(alpha) (d/da <= rho V_exit V);
        // the stability-axis rates p_s, r_s turn with alpha.
        1 => {
            let tail = rho * v_exit * v * s * C_T_MAX;
            let m = KAPPA_M_WB * qs * b + tail * arm + 3.0 * strip * omega;
            (KAPPA_WB * qs + tail, m)
        }
        2 => (KAPPA_WB * qs, KAPPA_M_WB * qs * b),
        // p enters only the strip damping (no force).
        3 => (0.0, strip),
        // q and r move the tail incidences by l / V; r also enters the strip damping.
        4 => {
            let f = KAPPA_T * qts * l_ht / v_rate;
            (f, f * (b + l_ht))
        }
        5 => {
            let f = KAPPA_T * qts * l_vt / v_rate;
            (f, f * (b + l_vt) + strip)
        }
        // The surfaces: tail slopes in q_t.
        6..=8 => (KAPPA_T * qts, KAPPA_T * qts * (b + arm)),
        // Thrust: |sqrt(T + h) - sqrt(T)| <= min(h / (2 sqrt(T)), sqrt(h)) (Hölder-1/2 at
        // T = 0), d(q_t)/dV_exit = rho V_exit; the motor torque k_Q T.
        _ => {
            let d_sqrt = (h / (2.0 * t_lo.sqrt())).min(h.sqrt());
            let dv_exit = d_sqrt / (rho * g.duct_exit_area_m2).sqrt();
            let dqts = rho * v_exit * dv_exit * s;
            let f = C_T_MAX * dqts;
            return (f, f * arm + spec.motor.torque_per_thrust_m * h);
        }
    };
    (lf * h, lm * h)
}

/// The TOML preset round-trips: save -> load gives an identical model.
#[test]
fn analytic_preset_toml_round_trips() {
    for v in [
        thesis_mav(),
        thesis_mav_with(ThesisMavOptions {
            cn_beta: CnBetaFit::Linear,
        }),
    ] {
        let text = v.to_toml_string().unwrap();
        let back = Vehicle::from_toml_str(&text).unwrap();
        assert_eq!(back, v);
    }
}
