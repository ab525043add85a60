//! `bad_input_`: options that are not meaningful are refused before the solver starts, with
//! the option and its value.

use mav_aero::ComponentBuildUp;
use mav_aero::thesis::thesis_mav;
use mav_dynamics::Aircraft;
use mav_dynamics::environment::{Calm, ConstantDensity};
use mav_trim::{
    FixedPointOptions, LateralConstraint, Level, MAX_ITERATIONS, TrimCondition, TrimError,
    TrimLimits, TrimOptions, thesis_fixed_point, trim,
};

fn aircraft() -> Aircraft<ComponentBuildUp, Calm, ConstantDensity> {
    let v = thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

/// A NaN tolerance made `norm > tolerance` false at once: `trim` returned `Ok` with the
/// initial guess unchanged (0 iterations, residual 1.85). Now every option is checked first.
#[test]
fn bad_input_nan_tolerance_and_other_meaningless_options() {
    let ac = aircraft();
    let level = TrimCondition::level(Level {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
    });
    let e = trim(
        &ac,
        &level,
        &TrimOptions {
            tolerance: f64::NAN,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, TrimError::InvalidOption { name: "tolerance", value } if value.is_nan()),
        "{e}"
    );
    assert_eq!(e.to_string(), "invalid option: tolerance = NaN");
    let mut guess = TrimOptions::default().initial_guess;
    guess[3] = f64::INFINITY;
    for (options, name, value) in [
        (
            TrimOptions {
                tolerance: 0.0,
                ..Default::default()
            },
            "tolerance",
            0.0,
        ),
        (
            TrimOptions {
                max_iterations: 0,
                ..Default::default()
            },
            "max_iterations",
            0.0,
        ),
        (
            TrimOptions {
                max_iterations: MAX_ITERATIONS + 1,
                ..Default::default()
            },
            "max_iterations",
            10_001.0,
        ),
        (
            TrimOptions {
                jacobian_step: -1e-7,
                ..Default::default()
            },
            "jacobian_step",
            -1e-7,
        ),
        (
            TrimOptions {
                initial_guess: guess,
                ..Default::default()
            },
            "initial_guess.delta_ht_rad",
            f64::INFINITY,
        ),
    ] {
        assert_eq!(
            trim(&ac, &level, &options).unwrap_err(),
            TrimError::InvalidOption { name, value }
        );
    }
    assert!(matches!(
        trim(&ac, &level, &TrimOptions {
            lateral: LateralConstraint::Bank(f64::NAN),
            ..Default::default()
        }),
        Err(TrimError::InvalidOption { name: "lateral bank_rad", value }) if value.is_nan()
    ));
    // The bound itself is accepted.
    assert!(
        trim(
            &ac,
            &level,
            &TrimOptions {
                max_iterations: MAX_ITERATIONS,
                ..Default::default()
            }
        )
        .is_ok()
    );
}

/// Thrust limits [6, 0] were reported as "infeasible: thrust_n would have to be 2.19, beyond
/// its limit 6" after a full solve: now the limits are refused first, as a range.
#[test]
fn bad_input_inverted_control_limits() {
    let ac = aircraft();
    let level = TrimCondition::level(Level {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
    });
    let o = |limits| TrimOptions {
        limits,
        ..Default::default()
    };
    let e = trim(
        &ac,
        &level,
        &o(TrimLimits {
            thrust_n: [6.0, 0.0],
            ..Default::default()
        }),
    )
    .unwrap_err();
    assert_eq!(
        e,
        TrimError::BadLimits {
            control: "thrust_n",
            min: 6.0,
            max: 0.0,
            reason: "min exceeds max"
        }
    );
    assert_eq!(e.to_string(), "thrust_n limits [6.0, 0.0]: min exceeds max");
    assert!(matches!(
        trim(
            &ac,
            &level,
            &o(TrimLimits {
                delta_s_rad: [0.0, f64::NAN],
                ..Default::default()
            })
        ),
        Err(TrimError::BadLimits {
            control: "delta_s_rad",
            min: 0.0,
            reason: "a limit is NaN",
            ..
        })
    ));
    // Equal limits are a range (a fixed control).
    let fixed = TrimLimits {
        delta_vt_rad: [0.0, 0.0],
        ..Default::default()
    };
    assert!(trim(&ac, &level, &o(fixed)).is_ok());
}

/// `max_iterations = 0` left the thrust history with one entry and the error's residual
/// indexed before it (a subtraction overflow): now the bound is checked first, as in `trim`.
#[test]
fn bad_input_fixed_point_iteration_bound_and_stator() {
    for (max_iterations, value) in [(0, 0.0), (MAX_ITERATIONS + 1, 10_001.0)] {
        assert_eq!(
            thesis_fixed_point(&FixedPointOptions {
                max_iterations,
                ..Default::default()
            }),
            Err(TrimError::InvalidOption {
                name: "max_iterations",
                value
            })
        );
    }
    assert!(matches!(
        thesis_fixed_point(&FixedPointOptions {
            delta_s_rad: f64::NAN,
            ..Default::default()
        }),
        Err(TrimError::InvalidCondition { name: "delta_s_rad", value }) if value.is_nan()
    ));
    // One iteration: not converged, with the change of that iteration.
    assert!(matches!(
        thesis_fixed_point(&FixedPointOptions {
            max_iterations: 1,
            ..Default::default()
        }),
        Err(TrimError::NotConverged { iterations: 1, residual, .. }) if residual > 0.0
    ));
}
