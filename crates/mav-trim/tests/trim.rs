//! Trim validation against thesis Table 3.1 / eqs 3.38-3.48 and solver properties.

use mav_aero::ComponentBuildUp;
use mav_aero::thesis::thesis_mav;
use mav_dynamics::environment::{Calm, ConstantDensity};
use mav_dynamics::sim::{Command, SimOptions, simulate};
use mav_dynamics::{Aircraft, Outputs, State, System};
use mav_trim::{
    Condition, FixedPointOptions, LateralConstraint, TrimError, TrimOptions, thesis_fixed_point,
    trim,
};
use proptest::prelude::*;

fn aircraft() -> Aircraft<ComponentBuildUp, Calm, ConstantDensity> {
    let v = thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

// Tolerances of the reference (thesis-mav reconstruction, c.2): thrust 5e-4 N, angles 2e-4 rad.
const T_TOL: f64 = 5e-4;
const A_TOL: f64 = 2e-4;

/// Level trim, thesis eqs 3.38-3.40 / Table 3.1: T 2.1941 N, alpha 0.1677, d_HT -0.052, d_S 0.0904.
#[test]
fn val_thesis_level_trim() {
    let p = trim(
        &aircraft(),
        &Condition::level(15.0, 100.0),
        &TrimOptions::default(),
    )
    .unwrap();
    assert!(
        (p.controls.thrust_n - 2.1941).abs() < T_TOL,
        "T {}",
        p.controls.thrust_n
    );
    assert!(
        (p.alpha_rad - 0.1677).abs() < A_TOL,
        "alpha {}",
        p.alpha_rad
    );
    assert!(
        (p.pitch_rad - 0.1677).abs() < A_TOL,
        "theta {}",
        p.pitch_rad
    );
    assert!((p.controls.surfaces.delta_ht_rad - -0.052).abs() < A_TOL);
    assert!((p.controls.surfaces.delta_s_rad - 0.0904).abs() < A_TOL);
    assert!(
        p.report.residual_norm < 1e-10 && p.report.iterations < 20,
        "{:?}",
        p.report
    );
}

/// Climb at 1 m/s, thesis Table 3.1: T 2.5663 N, alpha 0.1653, theta 0.232, d_HT -0.0486, d_S 0.1001.
#[test]
fn val_thesis_climb_trim() {
    let p = trim(
        &aircraft(),
        &Condition::climb(15.0, 100.0, 1.0),
        &TrimOptions::default(),
    )
    .unwrap();
    assert!(
        (p.controls.thrust_n - 2.5663).abs() < T_TOL,
        "T {}",
        p.controls.thrust_n
    );
    assert!((p.alpha_rad - 0.1653).abs() < A_TOL);
    assert!((p.pitch_rad - 0.232).abs() < A_TOL);
    assert!((p.controls.surfaces.delta_ht_rad - -0.0486).abs() < A_TOL);
    assert!((p.controls.surfaces.delta_s_rad - 0.1001).abs() < A_TOL);
    assert!((p.state.flight_path_rad() - (1.0f64 / 15.0).asin()).abs() < 1e-9);
}

/// The turn of thesis eq 3.48 (T 2.3946, alpha 0.1836, beta -0.0055, d_HT -0.0544, d_VT -0.0002,
/// d_S 0.0956 at psi_dot 0.2 rad/s) is known not to be reproducible (reference b, c.1 item 9).
/// Asserted here only what physics requires: R = V/psi_dot = 75 m (eq 3.46), bank consistent
/// with eq 3.45 within 2 %, residual below tolerance; ours and the thesis's are printed.
#[test]
fn val_thesis_turn_trim_physics() {
    let c = Condition::turn(15.0, 100.0, 0.2);
    let p = trim(&aircraft(), &c, &TrimOptions::default()).unwrap();
    let radius = c.airspeed_mps / c.turn_rate_radps;
    assert!((radius - 75.0).abs() < 1e-12);
    let bank_3_45 = (0.2f64 * 15.0 / 9.81).atan(); // 0.29678
    assert!(
        (p.bank_rad / bank_3_45 - 1.0).abs() < 0.02,
        "bank {} vs {bank_3_45}",
        p.bank_rad
    );
    assert!(p.report.residual_norm < 1e-10);
    println!(
        "turn trim: ours T {:.4} alpha {:.4} beta {:.4} dHT {:.4} dVT {:.5} dS {:.4} bank {:.4}; thesis 3.48: 2.3946 0.1836 -0.0055 -0.0544 -0.0002 0.0956 (0.3)",
        p.controls.thrust_n,
        p.alpha_rad,
        p.beta_rad,
        p.controls.surfaces.delta_ht_rad,
        p.controls.surfaces.delta_vt_rad,
        p.controls.surfaces.delta_s_rad,
        p.bank_rad
    );
    // The thesis's fixed bank of 0.3 rad (eq 3.47) as the closing equation instead of zero
    // sideslip: also a valid trim, with the bank as given. Recorded, not compared (c.2).
    let o = TrimOptions {
        lateral: LateralConstraint::Bank(0.3),
        ..Default::default()
    };
    let p = trim(&aircraft(), &c, &o).unwrap();
    assert!((p.bank_rad - 0.3).abs() < 1e-9 && p.report.residual_norm < 1e-10);
    println!(
        "turn trim, bank 0.3: T {:.4} alpha {:.4} beta {:.4}",
        p.controls.thrust_n, p.alpha_rad, p.beta_rad
    );
}

/// The thesis's fixed-point thrust iteration (Figure 3.5) over the printed small-angle
/// equations 3.35-3.37 converges to T = 2.1941 N (eq 3.38) from 5 N and from 1 N in "about 15"
/// iterations. With the printed d_S = 0.0888 inside the drag our duct law gives n^2 = 2.2173
/// and T = 2.1915 (-0.12 %: the thesis's Maple evidently had n^2 = 2.2217, reference c.1 item
/// 4), so that case is held to 0.2 %; with Table 3.1's consistent d_S = 0.0904 it is within the
/// trim tolerance of 5e-4 N.
#[test]
fn val_thesis_fixed_point_iteration() {
    let consistent = thesis_fixed_point(&FixedPointOptions {
        delta_s_rad: 0.0904,
        ..Default::default()
    })
    .unwrap();
    assert!(
        (consistent.thrust_n - 2.1941).abs() < T_TOL,
        "T {}",
        consistent.thrust_n
    );
    for start in [5.0, 1.0] {
        let r = thesis_fixed_point(&FixedPointOptions {
            initial_thrust_n: start,
            ..Default::default()
        })
        .unwrap();
        assert!(
            (r.thrust_n / 2.1941 - 1.0).abs() < 2e-3,
            "from {start}: T {}",
            r.thrust_n
        );
        assert!(
            (r.alpha_rad - 0.1677).abs() < A_TOL,
            "alpha {}",
            r.alpha_rad
        );
        assert!(
            (r.delta_ht_rad - -0.052).abs() < A_TOL,
            "dHT {}",
            r.delta_ht_rad
        );
        assert!(
            (5..=30).contains(&r.iterations),
            "from {start}: {} iterations",
            r.iterations
        );
        println!(
            "fixed point from {start} N: T {:.5} in {} iterations",
            r.thrust_n, r.iterations
        );
    }
}

/// A trim holds in the nonlinear simulation: level trim flown 60 s without a controller,
/// altitude changes < 0.1 m and airspeed < 0.01 m/s.
#[test]
fn trim_holds_in_nonlinear_simulation() {
    let ac = aircraft();
    let p = trim(&ac, &Condition::level(15.0, 100.0), &TrimOptions::default()).unwrap();
    let opts = SimOptions {
        duration_s: 60.0,
        record_every: 10,
        ..Default::default()
    };
    let rec = simulate(
        &ac,
        &p.state,
        &mut |_: f64, _: &State, _: &Outputs| Command::Hold(p.controls),
        &opts,
    )
    .unwrap();
    for s in &rec.samples {
        assert!(
            (s.state.altitude_m() - 100.0).abs() < 0.1,
            "t {}: h {}",
            s.t_s,
            s.state.altitude_m()
        );
        assert!(
            (s.air.airspeed_mps - 15.0).abs() < 0.01,
            "t {}: V {}",
            s.t_s,
            s.air.airspeed_mps
        );
    }
}

#[test]
fn bad_conditions_are_errors_with_numbers() {
    let ac = aircraft();
    let o = TrimOptions::default();
    assert!(matches!(
        trim(&ac, &Condition::level(0.0, 100.0), &o),
        Err(TrimError::InvalidCondition {
            name: "airspeed_mps",
            ..
        })
    ));
    assert!(matches!(
        trim(&ac, &Condition::level(f64::NAN, 100.0), &o),
        Err(TrimError::InvalidCondition { .. })
    ));
    // Too slow for the fits: alpha beyond 20 deg.
    let e = trim(&ac, &Condition::level(8.0, 100.0), &o).unwrap_err();
    assert!(
        matches!(
            e,
            TrimError::OutsideEnvelope { .. } | TrimError::Infeasible { .. }
        ),
        "{e}"
    );
    // A climb the motor cannot give (the default limit is 6 N).
    let e = trim(&ac, &Condition::climb(15.0, 100.0, 14.5), &o).unwrap_err();
    assert!(
        matches!(
            e,
            TrimError::Infeasible { .. } | TrimError::OutsideEnvelope { .. }
        ),
        "{e}"
    );
    assert!(matches!(
        trim(&ac, &Condition::climb(15.0, 100.0, 15.0), &o),
        Err(TrimError::InvalidCondition { .. })
    ));
    let e = trim(
        &ac,
        &Condition::level(15.0, 100.0),
        &TrimOptions {
            max_iterations: 1,
            ..o
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, TrimError::NotConverged { iterations: 1, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("residual"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random conditions in V [12, 20] m/s, climb [-1, 2] m/s, turn rate [-0.3, 0.3] rad/s: the
    /// solver converges and the model's derivative at the result is below 1e-8.
    #[test]
    fn converges_over_the_envelope(v in 12.0..20.0f64, climb in -1.0..2.0f64, turn in -0.3..0.3f64) {
        let ac = aircraft();
        let c = Condition { airspeed_mps: v, altitude_m: 100.0, climb_rate_mps: climb, turn_rate_radps: turn };
        let p = trim(&ac, &c, &TrimOptions::default());
        prop_assert!(p.is_ok(), "{c:?}: {:?}", p.err());
        let p = p.unwrap();
        let dx = ac.derivative(0.0, &p.state.to_vector(), &p.controls).unwrap();
        // Velocity and rate derivatives (indices 3..6, 10..13) vanish; position moves, and the
        // quaternion turns at the turn rate.
        for i in (3..6).chain(10..13) {
            prop_assert!(dx[i].abs() < 1e-8, "{c:?}: dx[{i}] = {}", dx[i]);
        }
        prop_assert!((-p.state.velocity_ned().down() - climb).abs() < 1e-8);
    }

    /// Outside the feasible set the solver returns an error, never a wrong success.
    #[test]
    fn infeasible_conditions_fail(v in 3.0..9.0f64, climb in 3.5..6.0f64) {
        let ac = aircraft();
        prop_assert!(trim(&ac, &Condition::level(v, 100.0), &TrimOptions::default()).is_err());
        // With a 3 N motor a climb of 3.5 m/s or more needs more thrust than there is.
        let mut o = TrimOptions::default();
        o.limits.thrust_n = [0.0, 3.0];
        let e = trim(&ac, &Condition::climb(15.0, 100.0, climb), &o);
        prop_assert!(matches!(e, Err(TrimError::Infeasible { control: "thrust_n", limit: 3.0, .. })), "{e:?}");
    }
}
