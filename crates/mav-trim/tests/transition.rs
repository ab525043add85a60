//! Hover trim and the transition corridor (docs/vtol.md, "Hover trim and the transition
//! corridor").

use mav_aero::ComponentBuildUp;
use mav_aero::thesis::thesis_mav;
use mav_dynamics::Aircraft;
use mav_dynamics::environment::{Calm, ConstantDensity};
use mav_trim::{
    Corridor, CorridorPoint, Hover, Level, TransitionOptions, TrimCondition, TrimError, TrimLimits,
    TrimOptions, stator_limit_crossings, transition_corridor, trim, trim_hover,
};

fn aircraft() -> Aircraft<ComponentBuildUp, Calm, ConstantDensity> {
    let v = thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

// The preset's numbers (crates/mav-aero/data/thesis_mav.toml, docs/model.md "Parameters").
const MASS: f64 = 0.4587;
const G: f64 = 9.81;
const A_EXIT: f64 = 0.031415927;
const S: f64 = 0.076;
const B: f64 = 0.43;
const K_Q: f64 = 0.017491;
/// thesis eq 3.12: C_l,S = -0.0425 delta_S (a line; extrapolated beyond 10 deg, A7).
const C_L_DS: f64 = 0.0425;
/// thesis eqs 3.5 and 3.7: C_D,HT = C_D,VT = 0.1629 d^2 + 0.0087.
const C_D_TAIL_0: f64 = 0.0087;
/// thesis eq 3.8: C_D,S = 0.2557 d^2 + 0.0371.
const C_D_S: [f64; 2] = [0.0371, 0.2557];
/// The stators' travel (thesis Table A.4: 0..10 deg).
const TRAVEL: f64 = 0.174533;

/// A design variant, not the preset: stators of +-0.8 rad and a fan of up to 8 N.
fn wide(thrust_max: f64) -> TransitionOptions {
    TransitionOptions {
        limits: TrimLimits {
            thrust_n: [0.0, thrust_max],
            delta_s_rad: [-0.8, 0.8],
            ..TrimLimits::default()
        },
        ..TransitionOptions::default()
    }
}

/// The hover closed form (docs/vtol.md, "Hover trim"): at V = 0 the wing-body has no
/// dynamic pressure and the tails and stators see q_exit = T / (2 A). Tail moments
/// -0.1631 d_HT q S b and -l_VT 0.2514 d_VT q S vanish only at d_HT = d_VT = 0 (and then so
/// do their lifts, so no tilt); roll k_Q T = 0.0425 d_S q S b gives d_S = 2 A k_Q / (0.0425 S b)
/// at any thrust; along body x, T - q S (2 C_D,tail(0) + C_D,S(d_S)) = m g, so
/// T = m g / (1 - S / (2 A) (2 * 0.0087 + 0.0371 + 0.2557 d_S^2)): not m g, the duct
/// surfaces' drag in the fan's own flow is 26 % of the thrust. Tolerance 1e-9: the solver's
/// residual is below 1e-11 m/s^2, i.e. 1e-11 N of thrust; the closed form is exact.
#[test]
fn analytic_hover_trim_is_the_closed_form() {
    let ds = 2.0 * A_EXIT * K_Q / (C_L_DS * S * B);
    let cd = 2.0 * C_D_TAIL_0 + C_D_S[0] + C_D_S[1] * ds * ds;
    let thrust = MASS * G / (1.0 - S / (2.0 * A_EXIT) * cd);
    assert!((ds - 0.7913).abs() < 1e-4 && (thrust - 6.0773).abs() < 1e-4);
    for heading in [0.0, 1.0, -2.5] {
        let p = trim_hover(
            &aircraft(),
            &Hover {
                altitude_m: 10.0,
                heading_rad: heading,
            },
            &wide(8.0),
        )
        .unwrap();
        let s = p.controls.surfaces;
        assert!((s.delta_s_rad - ds).abs() < 1e-9, "{}", s.delta_s_rad);
        assert!(
            (p.controls.thrust_n - thrust).abs() < 1e-9,
            "{}",
            p.controls.thrust_n
        );
        assert!(
            s.delta_ht_rad.abs() < 1e-9 && s.delta_vt_rad.abs() < 1e-9,
            "{s:?}"
        );
        assert!((p.pitch_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        assert!(p.lateral_tilt_rad.abs() < 1e-9);
        // The state: at rest, nose straight up.
        assert_eq!(p.state.velocity_body.x(), 0.0);
        let up = p.state.attitude * mav_dynamics::frames::Vec3::new(1.0, 0.0, 0.0);
        assert!((up.down() + 1.0).abs() < 1e-12);
        // q_exit = T / (2 A) (docs/vtol.md, "The duct flow at any airspeed").
        let q = p.exit_dynamic_pressure_pa.unwrap();
        assert!((q - thrust / (2.0 * A_EXIT)).abs() < 1e-9 * q);
        assert!(p.duct_factor_n.is_none());
    }
}

/// The preset cannot hover: its stators would need 0.7913 rad (the closed form above) against
/// their 0.174533 rad. Its thrust (6.0773 N) is also beyond its 6 N; the stators, 3.5 travels
/// beyond against the thrust's 1 %, are the control reported. With the stators widened alone,
/// the thrust is the one.
#[test]
fn bad_input_preset_hover_is_infeasible_on_the_stators() {
    let ac = aircraft();
    let hover = Hover {
        altitude_m: 10.0,
        heading_rad: 0.0,
    };
    let ds = 2.0 * A_EXIT * K_Q / (C_L_DS * S * B);
    match trim_hover(&ac, &hover, &TransitionOptions::default()).unwrap_err() {
        TrimError::Infeasible {
            control,
            required,
            limit,
        } => {
            assert_eq!(control, "delta_s_rad");
            assert!((required - ds).abs() < 1e-9, "{required}");
            assert_eq!(limit, TRAVEL);
        }
        e => panic!("{e}"),
    }
    let e = trim_hover(&ac, &hover, &wide(6.0)).unwrap_err();
    assert!(
        matches!(e, TrimError::Infeasible { control: "thrust_n", required, limit: 6.0 } if (required - 6.0773).abs() < 1e-4),
        "{e}"
    );
    let msg = e.to_string();
    assert!(msg.contains("thrust_n") && msg.contains("6.077"), "{msg}");
    // Invalid numbers are named.
    let bad = Hover {
        altitude_m: f64::NAN,
        heading_rad: 0.0,
    };
    assert!(matches!(
        trim_hover(&ac, &bad, &TransitionOptions::default()),
        Err(TrimError::InvalidCondition {
            name: "altitude_m",
            ..
        })
    ));
}

fn corridor(step: f64) -> Vec<CorridorPoint> {
    let c = Corridor::every(step, 20.0, 100.0, 0.0).unwrap();
    transition_corridor(&aircraft(), &c, &TransitionOptions::default()).unwrap()
}

/// The corridor at 15 m/s is the level trim of thesis Table 3.1 (T 2.1941 N, alpha 0.1677,
/// d_HT -0.052, d_S 0.0904) to the tolerances of tests/trim.rs (docs/model.md,
/// "Tolerances": 5e-4 N, 2e-4 rad), and the general trim's to 1e-8 (two solvers of the same
/// equations, both converged below 1e-10).
#[test]
fn req_corridor_at_15_mps_is_the_level_trim() {
    let pts = corridor(1.0);
    let at15: Vec<_> = pts.iter().filter(|p| p.airspeed_mps == 15.0).collect();
    assert_eq!(at15.len(), 1);
    let p = at15[0].trim.as_ref().unwrap();
    assert!((p.controls.thrust_n - 2.1941).abs() < 5e-4);
    assert!((p.alpha_rad - 0.1677).abs() < 2e-4 && (p.pitch_rad - 0.1677).abs() < 2e-4);
    assert!((p.controls.surfaces.delta_ht_rad - -0.052).abs() < 2e-4);
    assert!((p.controls.surfaces.delta_s_rad - 0.0904).abs() < 2e-4);
    let t = trim(
        &aircraft(),
        &TrimCondition::level(Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
        &TrimOptions::default(),
    )
    .unwrap();
    assert!((p.controls.thrust_n - t.controls.thrust_n).abs() < 1e-8);
    assert!((p.pitch_rad - t.pitch_rad).abs() < 1e-8);
    assert!((p.controls.surfaces.delta_ht_rad - t.controls.surfaces.delta_ht_rad).abs() < 1e-8);
    assert!((p.controls.surfaces.delta_s_rad - t.controls.surfaces.delta_s_rad).abs() < 1e-8);
    assert!((p.duct_factor_n.unwrap() - t.duct_factor_n.unwrap()).abs() < 1e-8);
}

/// Requirement (docs/vtol.md): the corridor is one continuous branch. Along the trace, at a
/// 0.5 m/s spacing, adjacent points differ by less than 0.1 rad of pitch, 0.6 N of thrust and
/// 0.05 rad of d_S or d_HT (the largest: 0.09 rad of pitch near hover, where
/// V ~ sqrt(90 deg - theta), and 0.47 N of thrust on the stall fold's middle branch); and halving the spacing to 0.25 m/s halves the largest step
/// away from hover (above 3 m/s) to within 0.7 of it: a jump between branches would not shrink.
/// Every point has a steady state: never a NaN.
#[test]
fn req_corridor_is_continuous() {
    let jumps = |pts: &[CorridorPoint], from: f64| {
        let mut worst = [0.0f64; 4];
        for w in pts.windows(2) {
            let (a, b) = (
                w[0].unlimited.as_ref().unwrap(),
                w[1].unlimited.as_ref().unwrap(),
            );
            if w[0].airspeed_mps < from {
                continue;
            }
            let d = [
                (a.pitch_rad - b.pitch_rad).abs(),
                (a.controls.thrust_n - b.controls.thrust_n).abs(),
                (a.controls.surfaces.delta_s_rad - b.controls.surfaces.delta_s_rad).abs(),
                (a.controls.surfaces.delta_ht_rad - b.controls.surfaces.delta_ht_rad).abs(),
            ];
            for k in 0..4 {
                worst[k] = worst[k].max(d[k]);
            }
        }
        worst
    };
    let half = corridor(0.5);
    for p in &half {
        let u = p.unlimited.as_ref().expect("a steady state at every speed");
        assert!(u.controls.thrust_n.is_finite() && u.pitch_rad.is_finite());
    }
    let w = jumps(&half, 0.0);
    assert!(
        w[0] < 0.1 && w[1] < 0.6 && w[2] < 0.05 && w[3] < 0.05,
        "{w:?}"
    );
    let (coarse, fine) = (jumps(&half, 3.0), jumps(&corridor(0.25), 3.0));
    for k in 0..4 {
        assert!(
            fine[k] < 0.7 * coarse[k],
            "{k}: {} vs {}",
            fine[k],
            coarse[k]
        );
    }
}

/// On the preset, every speed of the hover branch below the stators' crossing (one crossing,
/// computed from the model: 13.03 m/s, where the thrust is 3.85 N, not m g) is infeasible with
/// `delta_s_rad` the limiting control, its `required` the steady state's d_S, its limit the
/// travel; every point after it, through the stall fold down to 10.02 m/s and up to cruise,
/// is a trim. On the widened-stator variant (+-0.8 rad, 6 N) only 1-3 m/s fail, on the thrust.
#[test]
fn req_preset_corridor_runs_out_of_stator_below_the_crossing() {
    let ac = aircraft();
    let o = TransitionOptions::default();
    let x = stator_limit_crossings(&ac, 100.0, TRAVEL, 20.0, &o).unwrap();
    assert_eq!(x.len(), 1, "{x:?}");
    let cross = x[0];
    assert!(
        cross.airspeed_mps > 12.0 && cross.airspeed_mps < 14.0,
        "{cross:?}"
    );
    let pts = corridor(1.0);
    let mut before = true;
    for p in &pts {
        let u = p.unlimited.as_ref().unwrap();
        if before && u.pitch_rad < cross.pitch_rad {
            before = false;
        }
        match (&p.trim, before) {
            (
                Err(TrimError::Infeasible {
                    control,
                    required,
                    limit,
                }),
                true,
            ) => {
                assert_eq!(*control, "delta_s_rad");
                assert_eq!(*limit, TRAVEL);
                assert_eq!(*required, u.controls.surfaces.delta_s_rad);
                assert!(*required > TRAVEL);
            }
            (Ok(t), false) => assert!(t.controls.surfaces.delta_s_rad <= TRAVEL),
            (r, _) => panic!("{} m/s: {r:?}", p.airspeed_mps),
        }
    }
    assert!(!before);
    let c = Corridor::every(1.0, 20.0, 100.0, 0.0).unwrap();
    for p in transition_corridor(&ac, &c, &wide(6.0)).unwrap() {
        match &p.trim {
            Err(TrimError::Infeasible { control, .. }) => {
                assert!(p.airspeed_mps <= 3.0 && *control == "thrust_n", "{p:?}")
            }
            Ok(_) => assert!(p.airspeed_mps >= 4.0),
            Err(e) => panic!("{e}"),
        }
    }
}
