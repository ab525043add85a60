//! Validation of `mav-aero` against the thesis (Nguyen 2010) and analytic properties.
//!
//! Reference numbers are copied here with their citation; the reconstructed trim points are
//! those of the project's reference reconstruction (thesis Table 3.1 to its printed digits).

use mav_aero::thesis::{CnBetaFit, ThesisMavOptions, appendix_a, thesis_mav, thesis_mav_with};
use mav_aero::{
    AeroError, AeroInput, AeroModel, AirData, BodyVector, DuctFlowLaw, Inertia, MassProperties,
    OutOfRange, Surfaces, Vehicle, body_to_wind, fit_least_squares, wind_to_body,
};
use proptest::prelude::*;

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
    let x = thrust + f.x - m * G * theta.sin();
    let z = f.z + m * G * theta.cos();
    [
        x / QS,
        z / QS,
        out.wrench.moment_nm.x / QSB,
        out.wrench.moment_nm.y / QSB,
    ]
}

/// thesis eqs 3.32-3.34 close at the reconstructed level trim (Table 3.1: T 2.1941 N, alpha 0.1677,
/// delta_HT -0.052, delta_S 0.0904; reconstructed to more digits: 2.19422, 0.167697, -0.052021,
/// 0.090391). Tolerance 1e-4 of qbar S / qbar S b (issue: the trim digits are 5-6 figures).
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
        let stator = b.stators.moment_nm.x;
        let motor = b.motor.moment_nm.x;
        assert!(motor > 0.0 && stator < 0.0);
        assert!(
            ((stator + motor) / QSB).abs() < 1e-4,
            "stator {stator} motor {motor}"
        );
    }
}

/// Duct factor n at the trims (reference reconstruction of eqs 3.14/3.16: level 1.48936, climb
/// 1.53080), to 1e-4.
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
/// digits (thesis eqs 3.1, 3.2, 3.4-3.6, 3.8-3.12; reference a.2). The half-unit tolerance is
/// the rounding of the printed coefficient. Table A.1's C_m row as extracted does not match eq
/// 3.3 (reference c.1 item 11) and is not asserted.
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
fn preset_parses_and_options_apply() {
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
        (w.moment_nm.x * -s + w.moment_nm.z * c) / QSB
    };
    assert!((cn(nl) - 0.00218).abs() < 1e-12 && (cn(nc) - 0.0017808).abs() < 1e-12);
}

/// The exit-velocity law is a run-time choice: the constant factor is the thesis's N_d.
#[test]
fn duct_law_is_a_runtime_choice() {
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
fn envelope_is_reported_not_panicked() {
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
fn bad_mass_and_inertia() {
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
    assert!(
        matches!(Inertia::new(0.0, 1.0, 1.0, 0.0), Err(AeroError::NonPositive { ref field, .. }) if field == "inertia.ixx_kgm2")
    );
    assert!(matches!(
        Inertia::new(1.0, f64::INFINITY, 1.0, 0.0),
        Err(AeroError::NonFinite { .. })
    ));
    assert_eq!(
        Inertia::new(1.0, 1.5, 1.0, 1.0),
        Err(AeroError::InertiaNotPositiveDefinite {
            ixx: 1.0,
            izz: 1.0,
            ixz: 1.0
        })
    );
    // Ixx + Iyy < Izz: no rigid body has it.
    assert!(matches!(
        Inertia::new(0.001, 0.002, 0.004, 0.0),
        Err(AeroError::InertiaTriangleInequality { largest, sum_of_others, .. }) if largest == 0.004 && sum_of_others == 0.003
    ));
}

#[test]
fn bad_toml_names_the_field_and_value() {
    let text = mav_aero::thesis::THESIS_MAV_TOML.replace("mass_kg = 0.4587", "mass_kg = -0.4587");
    let err = Vehicle::from_toml_str(&text).unwrap_err().to_string();
    assert!(
        err.contains("mass.mass_kg") && err.contains("-0.4587"),
        "{err}"
    );
    let text = mav_aero::thesis::THESIS_MAV_TOML.replace("izz_kgm2 = 0.00569", "izz_kgm2 = 0.009");
    let err = Vehicle::from_toml_str(&text).unwrap_err().to_string();
    assert!(err.contains("triangle inequality"), "{err}");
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
    fn mirror_symmetry(input in input_strategy()) {
        let m = thesis_mav().aero;
        let mut i = input;
        i.surfaces.delta_s_rad = 0.0;
        let mut mirrored = i;
        mirrored.air.beta_rad = -i.air.beta_rad;
        mirrored.surfaces.delta_vt_rad = -i.surfaces.delta_vt_rad;
        mirrored.air.p_radps = -i.air.p_radps;
        mirrored.air.r_radps = -i.air.r_radps;
        let a = m.breakdown(&i).unwrap();
        let b = m.breakdown(&mirrored).unwrap();
        let (wa, wb) = (a.total() + mav_aero::Wrench { force_n: BodyVector::ZERO, moment_nm: -a.motor.moment_nm - a.stators.moment_nm },
                        b.total() + mav_aero::Wrench { force_n: BodyVector::ZERO, moment_nm: -b.motor.moment_nm - b.stators.moment_nm });
        let tol = 1e-12 * (1.0 + wa.force_n.norm() + wa.moment_nm.norm());
        prop_assert!((wa.force_n.x - wb.force_n.x).abs() < tol);
        prop_assert!((wa.force_n.z - wb.force_n.z).abs() < tol);
        prop_assert!((wa.moment_nm.y - wb.moment_nm.y).abs() < tol);
        prop_assert!((wa.force_n.y + wb.force_n.y).abs() < tol);
        prop_assert!((wa.moment_nm.x + wb.moment_nm.x).abs() < tol);
        prop_assert!((wa.moment_nm.z + wb.moment_nm.z).abs() < tol);
    }

    /// Wind -> body is a rotation: it preserves the norm and its transpose inverts it.
    #[test]
    fn wind_to_body_is_a_rotation(a in -3.2..3.2f64, b in -1.6..1.6f64, x in -10.0..10.0f64, y in -10.0..10.0f64, z in -10.0..10.0f64) {
        let w = BodyVector::new(x, y, z);
        let body = wind_to_body(w, a.sin_cos(), b.sin_cos());
        prop_assert!((body.norm() - w.norm()).abs() < 1e-12 * (1.0 + w.norm()));
        let back = body_to_wind(body, a.sin_cos(), b.sin_cos());
        prop_assert!((back - w).norm() < 1e-12 * (1.0 + w.norm()));
        // The wind x axis is the air-relative velocity direction [ca cb, sb, sa cb].
        let v = wind_to_body(BodyVector::new(1.0, 0.0, 0.0), a.sin_cos(), b.sin_cos());
        prop_assert!((v - BodyVector::new(a.cos() * b.cos(), b.sin(), a.sin() * b.cos())).norm() < 1e-12);
    }

    /// Forces and moments are continuous in every input: a 1e-7 nudge of any input moves the
    /// wrench by at most a Lipschitz-like bound.
    #[test]
    fn continuous_in_every_input(input in input_strategy(), which in 0usize..10, sign in prop::bool::ANY) {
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
        prop_assert!((a.force_n - b.force_n).norm() < 1e-4);
        prop_assert!((a.moment_nm - b.moment_nm).norm() < 1e-4);
    }
}

/// The TOML preset round-trips: save -> load gives an identical model.
#[test]
fn preset_toml_round_trips() {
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
