//! Trim validation against thesis Table 3.1 / eqs 3.38-3.48 and solver properties.

use mav_aero::thesis::thesis_mav;
use mav_aero::{AeroError, AeroInput, AeroModel, AeroOutput, ComponentBuildUp, Curve};
use mav_dynamics::environment::{Calm, ConstantDensity};
use mav_dynamics::simulation::{ControlAction, SimOptions, simulate};
use mav_dynamics::{Aircraft, Outputs, State, System};
use mav_trim::{
    Climb, FixedPointOptions, FlightPath, LateralConstraint, Level, TrimCondition, TrimError,
    TrimOptions, Turn, thesis_fixed_point, trim,
};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

fn aircraft() -> Aircraft<ComponentBuildUp, Calm, ConstantDensity> {
    let v = thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

/// The preset with the thesis fits alone beyond the CFD range (no post-stall blend,
/// docs/vtol.md): the fits' polynomials extrapolated, as the trims outside the envelope
/// below were first worked out on.
fn fits_only() -> Aircraft<ComponentBuildUp, Calm, ConstantDensity> {
    let v = thesis_mav();
    let aero = v.aero.with_post_stall(None).unwrap();
    Aircraft::new(aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

// Tolerances (docs/model.md, "Tolerances"): thrust 5e-4 N, angles 2e-4 rad.
const T_TOL: f64 = 5e-4;
const A_TOL: f64 = 2e-4;

/// Level trim, thesis eqs 3.38-3.40 / Table 3.1: T 2.1941 N, alpha 0.1677, d_HT -0.052, d_S 0.0904.
#[test]
fn val_thesis_level_trim() {
    let p = trim(
        &aircraft(),
        &TrimCondition::level(Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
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
        &TrimCondition::climb(Climb {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
            climb_rate_mps: 1.0,
        }),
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
/// d_S 0.0956 at psi_dot 0.2 rad/s) is known not to be reproducible (docs/model.md#i9).
/// Asserted here only what physics requires: R = V/psi_dot = 75 m (eq 3.46), bank consistent
/// with eq 3.45 within 2 %, residual below tolerance; ours and the thesis's are printed.
/// The radius comes from the trimmed state, not from the condition: the horizontal ground
/// speed over the heading rate `psi_dot = (q sin(phi) + r cos(phi)) / cos(theta)` of the
/// trimmed attitude and body rates, and again from the track of the nonlinear model flown one
/// full circle (2 pi / 0.2 s) from the trim without a controller.
#[test]
fn val_thesis_turn_trim_physics() {
    let ac = aircraft();
    let c = TrimCondition::turn(Turn {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
        turn_rate_radps: 0.2,
    });
    let p = trim(&ac, &c, &TrimOptions::default()).unwrap();
    let e = p.state.euler();
    let w = p.state.rates_body;
    let (q, r) = (w.right(), w.down());
    let psi_dot = (q * e.roll_rad.sin() + r * e.roll_rad.cos()) / e.pitch_rad.cos();
    let vn = p.state.velocity_ned();
    let ground_speed = vn.north().hypot(vn.east());
    let radius = ground_speed / psi_dot;
    // eq 3.46: R = V / psi_dot = 15 / 0.2 = 75 m. The state's kinematics are exact; the only
    // error is the climb-rate residual (below the solver's 1e-10), so 1e-6 m.
    assert!(
        (radius - 75.0).abs() < 1e-6,
        "R = {radius} m, psi_dot {psi_dot}"
    );
    // The same from the flown track: the centre is the mean position over one circle, the
    // radius the mean distance from it. Tolerance 1e-5 relative (the unforced model drifts
    // slowly from the trim and RK4 at 1 ms; measured 2e-8).
    let opts = SimOptions {
        duration_s: 2.0 * std::f64::consts::PI / 0.2,
        record_every: 1,
        ..Default::default()
    };
    let rec = simulate(
        &ac,
        &p.state,
        &mut |_: f64, _: &State, _: &Outputs| ControlAction::Hold(p.controls),
        &opts,
    )
    .unwrap();
    let pts: Vec<(f64, f64)> = rec.samples[..rec.samples.len() - 1]
        .iter()
        .map(|s| (s.state.position_ned.north(), s.state.position_ned.east()))
        .collect();
    let n = pts.len() as f64;
    let centre = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let flown = pts
        .iter()
        .map(|p| (p.0 - centre.0).hypot(p.1 - centre.1))
        .sum::<f64>()
        / n;
    assert!((flown / 75.0 - 1.0).abs() < 1e-5, "flown radius {flown} m");
    println!("turn radius: from the state {radius:.9} m, flown {flown:.6} m");
    let bank_3_45 = (0.2f64 * 15.0 / 9.81).atan(); // 0.29678
    assert!(
        (p.bank_rad / bank_3_45 - 1.0).abs() < 0.02,
        "bank {} vs {bank_3_45}",
        p.bank_rad
    );
    // Why ours is 1.5 % above eq 3.45: with zero sideslip and no side force, the body-y
    // balance of a level turn, g sin(phi) cos(theta) = psi_dot V (cos(phi) cos(theta) cos(alpha)
    // + sin(theta) sin(alpha)) with tan(theta) = tan(alpha) cos(phi), gives
    // tan(phi) = psi_dot V / (g cos(alpha)) (0.30115 at our alpha). The small side force of the
    // VT that balances the yaw moment leaves 3e-5 rad; tolerance 1e-4 rad.
    let bank_coordinated = (0.2f64 * 15.0 / (9.81 * p.alpha_rad.cos())).atan();
    assert!(
        (p.bank_rad - bank_coordinated).abs() < 1e-4,
        "bank {} vs {bank_coordinated}",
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
    // sideslip: also a valid trim, with the bank as given. Recorded, not compared
    // (docs/model.md#tolerances).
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
/// and T = 2.1915 (-0.12 %: the thesis's Maple evidently had n^2 = 2.2217, docs/model.md#i4),
/// so that case is held to 0.2 %; with Table 3.1's consistent d_S = 0.0904 it is within the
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
        // n = cos a + sqrt(T/(rho A))/V at its (slightly lower) thrust: the level trim's
        // 1.48936 (docs/model.md#parameters) to 1e-3.
        let n = r.duct_factor_n();
        assert!((n - 1.48936).abs() < 1e-3, "from {start}: n {n}");
        assert!((n * n - r.n_squared).abs() < 1e-12, "n^2 {}", r.n_squared);
        println!(
            "fixed point from {start} N: T {:.5} in {} iterations",
            r.thrust_n, r.iterations
        );
    }
}

/// Each named quantity of the condition constructors lands in its own field (distinct values,
/// so a swap of any two shows); the flight-path form climbs at V sin gamma.
#[test]
fn analytic_condition_constructors_keep_each_quantity_in_its_field() {
    let level = TrimCondition::level(Level {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
    });
    assert_eq!(
        [
            level.airspeed_mps,
            level.altitude_m,
            level.climb_rate_mps,
            level.turn_rate_radps
        ],
        [15.0, 100.0, 0.0, 0.0]
    );
    let climb = TrimCondition::climb(Climb {
        airspeed_mps: 14.0,
        altitude_m: 120.0,
        climb_rate_mps: 1.5,
    });
    assert_eq!(
        [
            climb.airspeed_mps,
            climb.altitude_m,
            climb.climb_rate_mps,
            climb.turn_rate_radps
        ],
        [14.0, 120.0, 1.5, 0.0]
    );
    let turn = TrimCondition::turn(Turn {
        airspeed_mps: 16.0,
        altitude_m: 80.0,
        turn_rate_radps: 0.2,
    });
    assert_eq!(
        [
            turn.airspeed_mps,
            turn.altitude_m,
            turn.climb_rate_mps,
            turn.turn_rate_radps
        ],
        [16.0, 80.0, 0.0, 0.2]
    );
    // sin(pi/6) = 1/2: 15 m/s on a 30 deg path climbs at 7.5 m/s
    let path = TrimCondition::with_flight_path(FlightPath {
        airspeed_mps: 15.0,
        altitude_m: 50.0,
        flight_path_rad: std::f64::consts::FRAC_PI_6,
    });
    assert_eq!([path.airspeed_mps, path.altitude_m], [15.0, 50.0]);
    assert!((path.climb_rate_mps - 7.5).abs() < 1e-12, "{path:?}");
    assert_eq!(path.turn_rate_radps, 0.0);
}

/// An aerodynamic model that answers like the thesis MAV's but has no duct (the trait's
/// default `duct_flow_at`).
struct WithoutDuct(ComponentBuildUp);

impl AeroModel for WithoutDuct {
    fn evaluate(&self, input: &AeroInput) -> Result<AeroOutput, AeroError> {
        self.0.evaluate(input)
    }
}

/// The trims carry the duct-exit flow factor n of their state: mav-aero's own value at the
/// trimmed airspeed, alpha, density and thrust, the thesis law written out here
/// (cos alpha + sqrt(T/(rho A))/V), and the reconstruction's level and climb figures
/// (docs/model.md#parameters: 1.48936, 1.53080) to 1e-4. A model without a duct gives none.
#[test]
fn val_thesis_trims_carry_the_duct_factor() {
    let ac = aircraft();
    let o = TrimOptions::default();
    let level = TrimCondition::level(Level {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
    });
    let climb = TrimCondition::climb(Climb {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
        climb_rate_mps: 1.0,
    });
    let turn = TrimCondition::turn(Turn {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
        turn_rate_radps: 0.2,
    });
    let area = ac.aero().geometry().duct_exit_area_m2;
    for (c, thesis) in [(level, Some(1.48936)), (climb, Some(1.53080)), (turn, None)] {
        let p = trim(&ac, &c, &o).unwrap();
        let n = p.duct_factor_n.expect("the build-up has a duct");
        let (v, rho, t) = (15.0, 1.225, p.controls.thrust_n);
        let aero = ac
            .aero()
            .duct_flow(v, p.alpha_rad, rho, t)
            .n()
            .expect("V > 0");
        assert!((n - aero).abs() < 1e-12, "{c:?}: n {n}, mav-aero {aero}");
        let by_hand = p.alpha_rad.cos() + (t / (rho * area)).sqrt() / v;
        assert!(
            (n - by_hand).abs() < 1e-12,
            "{c:?}: n {n}, by hand {by_hand}"
        );
        if let Some(thesis) = thesis {
            assert!((n - thesis).abs() < 1e-4, "{c:?}: n {n}, thesis {thesis}");
        }
        // more thrust, more exit flow: the turn (2.275 N) lies above the level trim
        assert!(n > 1.48, "{c:?}: n {n}");
    }
    let v = thesis_mav();
    let plain = Aircraft::new(
        WithoutDuct(v.aero),
        v.mass,
        Calm,
        ConstantDensity::SEA_LEVEL,
    );
    let p = trim(&plain, &level, &o).unwrap();
    assert_eq!(p.duct_factor_n, None);
    assert!(
        (p.controls.thrust_n - 2.1941).abs() < T_TOL,
        "T {}",
        p.controls.thrust_n
    );
}

/// A trim holds in the nonlinear simulation: level trim flown 60 s without a controller,
/// altitude changes < 0.1 m and airspeed < 0.01 m/s.
#[test]
fn analytic_trim_holds_in_nonlinear_simulation() {
    let ac = aircraft();
    let p = trim(
        &ac,
        &TrimCondition::level(Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
        &TrimOptions::default(),
    )
    .unwrap();
    let opts = SimOptions {
        duration_s: 60.0,
        record_every: 10,
        ..Default::default()
    };
    let rec = simulate(
        &ac,
        &p.state,
        &mut |_: f64, _: &State, _: &Outputs| ControlAction::Hold(p.controls),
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
fn bad_input_conditions_are_errors_with_numbers() {
    let ac = aircraft();
    let o = TrimOptions::default();
    assert_eq!(
        trim(
            &ac,
            &TrimCondition::level(Level {
                airspeed_mps: 0.0,
                altitude_m: 100.0
            }),
            &o
        )
        .unwrap_err(),
        TrimError::InvalidCondition {
            name: "airspeed_mps",
            value: 0.0
        }
    );
    assert!(matches!(
        trim(&ac, &TrimCondition::level(Level { airspeed_mps: f64::NAN, altitude_m: 100.0 }), &o),
        Err(TrimError::InvalidCondition { name: "airspeed_mps", value }) if value.is_nan()
    ));
    assert_eq!(
        trim(
            &ac,
            &TrimCondition::climb(Climb {
                airspeed_mps: 15.0,
                altitude_m: 100.0,
                climb_rate_mps: 15.0
            }),
            &o
        )
        .unwrap_err(),
        TrimError::InvalidCondition {
            name: "climb_rate_mps",
            value: 15.0
        }
    );
    let e = trim(
        &ac,
        &TrimCondition::level(Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
        &TrimOptions {
            max_iterations: 1,
            ..o
        },
    )
    .unwrap_err();
    let TrimError::NotConverged {
        iterations,
        residual,
        tolerance,
        ..
    } = e
    else {
        panic!("expected NotConverged, got {e}");
    };
    assert!(
        iterations == 1 && residual > tolerance && tolerance == 1e-10,
        "{e}"
    );
    assert!(e.to_string().contains("residual"));
}

/// Too slow for the fits: level flight at 10 m/s needs alpha = 0.3650 rad, beyond the 20 deg
/// (0.349066 rad) of the CFD data (thesis App. A), with every control within its limits.
/// The error carries alpha and beta; without the envelope check the same trim is returned.
/// On the fits alone (extrapolated): with the post-stall blend the lift flattens beyond
/// 20 deg and no level trim at 10 m/s exists (the last assertion).
#[test]
fn bad_input_outside_envelope_carries_alpha() {
    let ac = fits_only();
    let c = TrimCondition::level(Level {
        airspeed_mps: 10.0,
        altitude_m: 100.0,
    });
    let e = trim(&ac, &c, &TrimOptions::default()).unwrap_err();
    let TrimError::OutsideEnvelope {
        ref inputs,
        alpha_rad,
        beta_rad,
    } = e
    else {
        panic!("expected OutsideEnvelope, got {e}");
    };
    assert_eq!(inputs, "alpha");
    // regress: our own value (4 figures), and beyond the envelope's 0.349066.
    assert!(
        (alpha_rad - 0.3650).abs() < 1e-4 && alpha_rad > 0.349066,
        "{e}"
    );
    assert!(beta_rad.abs() < 1e-12, "{e}");
    let p = trim(
        &ac,
        &c,
        &TrimOptions {
            require_envelope: false,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(p.alpha_rad, alpha_rad);
    // the preset, post-stall blend on: an error, not a trim beyond the lift it has
    let e = trim(
        &aircraft(),
        &c,
        &TrimOptions {
            require_envelope: false,
            ..Default::default()
        },
    );
    assert!(e.is_err(), "{e:?}");
}

/// A control beyond its limit: `Infeasible` names the control, the value the trim needs and
/// the limit. Level at 8 m/s needs delta_S = 0.2369 rad against the 10 deg (0.174533 rad) of
/// thesis Table A.4; a 14.5 m/s climb at 15 m/s needs 7.0785 N against the default 6 N. The
/// required values are the trims found with the limits widened (regress, 4 figures), on the
/// fits alone (the 8 m/s trim lies beyond the CFD range: see `fits_only`).
#[test]
fn bad_input_infeasible_names_control_required_and_limit() {
    let ac = fits_only();
    let wide = TrimOptions {
        limits: mav_trim::TrimLimits {
            thrust_n: [0.0, 100.0],
            delta_s_rad: [-1.0, 1.0],
            ..Default::default()
        },
        require_envelope: false,
        ..Default::default()
    };
    for (c, control, required, limit) in [
        (
            TrimCondition::level(Level {
                airspeed_mps: 8.0,
                altitude_m: 100.0,
            }),
            "delta_s_rad",
            0.2369,
            0.174533,
        ),
        (
            TrimCondition::climb(Climb {
                airspeed_mps: 15.0,
                altitude_m: 100.0,
                climb_rate_mps: 14.5,
            }),
            "thrust_n",
            7.0785,
            6.0,
        ),
    ] {
        let e = trim(&ac, &c, &TrimOptions::default()).unwrap_err();
        let TrimError::Infeasible {
            control: got_control,
            required: got_required,
            limit: got_limit,
        } = e
        else {
            panic!("{c:?}: expected Infeasible, got {e}");
        };
        assert_eq!((got_control, got_limit), (control, limit), "{e}");
        assert!((got_required - required).abs() < 1e-4, "{e}");
        assert!(got_required > got_limit);
        let p = trim(&ac, &c, &wide).unwrap();
        let needed = if control == "thrust_n" {
            p.controls.thrust_n
        } else {
            p.controls.surfaces.delta_s_rad
        };
        assert!((needed - got_required).abs() < 1e-9, "{c:?}: {needed}");
    }
}

/// A vehicle whose vertical tail has no effect at all (zero side-force slope and a drag that
/// does not depend on delta_VT) has a zero delta_VT column in the trim Jacobian: the lateral
/// problem has no yaw control, and the first Newton step reports it.
#[test]
fn bad_input_singular_jacobian_when_a_control_has_no_effect() {
    let v = thesis_mav();
    let mut spec = v.aero.spec().clone();
    let range = spec.vertical_tail.lift.range();
    let policy = spec.vertical_tail.lift.out_of_range();
    spec.vertical_tail.lift = Curve::polynomial(&[0.0], range, policy).unwrap();
    spec.vertical_tail.drag = Curve::polynomial(&[0.0087], range, policy).unwrap();
    let ac = Aircraft::new(
        ComponentBuildUp::new(spec).unwrap(),
        v.mass,
        Calm,
        ConstantDensity::SEA_LEVEL,
    );
    let e = trim(
        &ac,
        &TrimCondition::level(Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
        &TrimOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e, TrimError::SingularJacobian { iteration: 1 });
    assert_eq!(e.to_string(), "singular Jacobian at iteration 1");
}

/// Replays the committed `tests/trim.proptest-regressions` (and records new failures there).
/// proptest's default looks for a `lib.rs` beside the test file's ancestors, which an
/// integration test does not have.
fn proptest_config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/trim.proptest-regressions"
        )))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(proptest_config(48))]

    /// Random conditions in V [12, 20] m/s, climb [-1, 2] m/s, turn rate [-0.3, 0.3] rad/s: the
    /// solver converges and the model's derivative at the result is below 1e-8.
    #[test]
    fn prop_converges_over_the_envelope(v in 12.0..20.0f64, climb in -1.0..2.0f64, turn in -0.3..0.3f64) {
        let ac = aircraft();
        let c = TrimCondition { airspeed_mps: v, altitude_m: 100.0, climb_rate_mps: climb, turn_rate_radps: turn };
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
    fn prop_infeasible_conditions_fail(v in 3.0..9.0f64, climb in 3.5..6.0f64) {
        let ac = aircraft();
        let slow = TrimCondition::level(Level { airspeed_mps: v, altitude_m: 100.0 });
        prop_assert!(trim(&ac, &slow, &TrimOptions::default()).is_err());
        // With a 3 N motor a climb of 3.5 m/s or more needs more thrust than there is.
        let mut o = TrimOptions::default();
        o.limits.thrust_n = [0.0, 3.0];
        let steep = TrimCondition::climb(Climb { airspeed_mps: 15.0, altitude_m: 100.0, climb_rate_mps: climb });
        let e = trim(&ac, &steep, &o);
        prop_assert!(matches!(e, Err(TrimError::Infeasible { control: "thrust_n", limit: 3.0, .. })), "{e:?}");
    }
}
