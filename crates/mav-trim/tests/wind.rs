//! Trim in a constant wind (`mav_trim::trim_in_wind`): the ground-relative condition is met
//! over the ground, the air-relative state is the still-air trim's, and the trimmed state is
//! a steady state of the 6-DOF model in that wind.

use mav_aero::ComponentBuildUp;
use mav_aero::thesis::thesis_mav;
use mav_dynamics::environment::{Calm, ConstantDensity, ConstantWind};
use mav_dynamics::frames::{Ned, Vec3};
use mav_dynamics::simulation::{ControlAction, SimOptions, simulate};
use mav_dynamics::{Aircraft, Outputs, State};
use mav_trim::{
    Climb, Level, TrimCondition, TrimError, TrimOptions, Turn, trim, trim_in_wind, trimmed_in_wind,
    trimmed_in_wind_on_course,
};

fn aircraft() -> Aircraft<ComponentBuildUp, Calm, ConstantDensity> {
    let v = thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

/// The thesis's wind of Fig 4.16 read as NED air velocity over ground (2 m/s north,
/// 3.5 m/s east, 2.75 m/s down).
fn thesis_wind() -> Vec3<Ned> {
    Vec3::new(2.0, 3.5, 2.75)
}

/// A straight climb of 1 m/s over the ground on course 30 deg in the thesis wind: the
/// ground velocity is the air velocity plus the wind (to rounding), its course is 30 deg
/// and its climb rate 1 m/s; the air-relative trim is the still-air trim at 1 + 2.75 m/s.
#[test]
fn analytic_climb_on_course_in_wind_meets_the_ground_condition() {
    let ac = aircraft();
    let o = TrimOptions::default();
    let chi = 30f64.to_radians();
    let p = trim_in_wind(
        &ac,
        &TrimCondition::climb(Climb {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
            climb_rate_mps: 1.0,
        }),
        thesis_wind(),
        Some(chi),
        &o,
    )
    .unwrap();
    let v_g = p.state.velocity_ned();
    assert!(
        (p.state.ground_track_rad() - chi).abs() < 1e-12,
        "{}",
        p.state.ground_track_rad()
    );
    assert!(
        (-v_g.down() - 1.0).abs() < 1e-9,
        "climb over ground {}",
        -v_g.down()
    );
    // The air-relative velocity is the still-air trim's at the air-relative climb rate.
    let still = trim(
        &ac,
        &TrimCondition::climb(Climb {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
            climb_rate_mps: 3.75,
        }),
        &o,
    )
    .unwrap();
    let v_air = v_g - thesis_wind();
    assert!((v_air.norm() - 15.0).abs() < 1e-9);
    assert_eq!(p.controls, still.controls);
    assert!((p.alpha_rad - still.alpha_rad).abs() < 1e-15);
    let e = (p.state.euler(), still.state.euler());
    assert!((e.0.pitch_rad - e.1.pitch_rad).abs() < 1e-12);
    assert!((e.0.roll_rad - e.1.roll_rad).abs() < 1e-12);
}

/// Flown in the wind it was trimmed for, the state stays steady: after 5 s at fixed trim
/// controls the air-relative speed, the pitch and the course have moved by less than the
/// trim tolerance's effect (1e-4), not by the wind's 4.9 m/s.
#[test]
fn analytic_trim_in_wind_is_a_steady_state_of_the_windy_model() {
    let ac = aircraft();
    let w = thesis_wind();
    let chi = 0.0;
    let p = trim_in_wind(
        &ac,
        &TrimCondition::level(Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
        w,
        Some(chi),
        &TrimOptions::default(),
    )
    .unwrap();
    let windy = ac.clone().with_wind(ConstantWind { velocity_ned: w });
    let o = SimOptions {
        duration_s: 5.0,
        ..Default::default()
    };
    let c = p.controls;
    let rec = simulate(
        &windy,
        &p.state,
        &mut |_: f64, _: &State, _: &Outputs| ControlAction::Hold(c),
        &o,
    )
    .unwrap();
    let end = rec.samples.last().unwrap();
    assert!(
        (end.air.airspeed_mps - 15.0).abs() < 1e-3,
        "{}",
        end.air.airspeed_mps
    );
    assert!((end.state.ground_track_rad() - chi).abs() < 1e-3);
    assert!((end.state.euler().pitch_rad - p.state.euler().pitch_rad).abs() < 1e-3);
    assert!(
        (end.state.altitude_m() - 100.0).abs() < 5e-3,
        "{}",
        end.state.altitude_m()
    );
}

/// In calm air `trim_in_wind` is `trim`, and `trimmed_in_wind` leaves the state alone.
#[test]
fn analytic_calm_air_is_the_still_air_trim() {
    let ac = aircraft();
    let o = TrimOptions::default();
    let c = TrimCondition::turn(Turn {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
        turn_rate_radps: 0.2,
    });
    let a = trim_in_wind(&ac, &c, Vec3::ZERO, None, &o).unwrap();
    let b = trim(&ac, &c, &o).unwrap();
    assert_eq!(a.state, b.state);
    assert_eq!(trimmed_in_wind(&b.state, Vec3::ZERO), b.state);
}

#[test]
fn bad_input_crosswind_faster_than_the_airspeed_is_an_error_with_the_numbers() {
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
    // 20 m/s from the west across a northbound course.
    let e = trimmed_in_wind_on_course(&p.state, Vec3::new(0.0, 20.0, 0.0), 0.0).unwrap_err();
    match e {
        TrimError::CrosswindTooStrong {
            crosswind_mps,
            horizontal_airspeed_mps,
        } => {
            assert_eq!(crosswind_mps, 20.0);
            assert!((horizontal_airspeed_mps - 15.0).abs() < 1e-9);
        }
        other => panic!("{other}"),
    }
}

/// 20 m/s from the north against a northbound course at 15 m/s: no ground progress.
#[test]
fn bad_input_headwind_faster_than_the_airspeed_is_an_error_with_the_numbers() {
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
    let e = trimmed_in_wind_on_course(&p.state, Vec3::new(-20.0, 0.0, 0.0), 0.0).unwrap_err();
    match e {
        TrimError::HeadwindTooStrong {
            headwind_mps,
            airspeed_along_course_mps,
        } => {
            assert_eq!(headwind_mps, 20.0);
            assert!((airspeed_along_course_mps - 15.0).abs() < 1e-9);
        }
        other => panic!("{other}"),
    }
    // A NaN course names itself.
    assert!(matches!(
        trimmed_in_wind_on_course(&p.state, Vec3::ZERO, f64::NAN),
        Err(TrimError::InvalidCondition {
            name: "course_rad",
            ..
        })
    ));
}

#[test]
fn bad_input_course_of_a_turn_and_non_finite_wind_are_rejected() {
    let ac = aircraft();
    let o = TrimOptions::default();
    let turn = TrimCondition::turn(Turn {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
        turn_rate_radps: 0.2,
    });
    assert!(matches!(
        trim_in_wind(&ac, &turn, Vec3::ZERO, Some(0.0), &o),
        Err(TrimError::InvalidCondition { value, .. }) if value == 0.0
    ));
    let level = TrimCondition::level(Level {
        airspeed_mps: 15.0,
        altitude_m: 100.0,
    });
    assert!(matches!(
        trim_in_wind(&ac, &level, Vec3::new(f64::NAN, 0.0, 0.0), None, &o),
        Err(TrimError::InvalidCondition {
            name: "wind_north_mps",
            ..
        })
    ));
    assert!(matches!(
        trim_in_wind(&ac, &level, Vec3::ZERO, Some(f64::INFINITY), &o),
        Err(TrimError::InvalidCondition { .. })
    ));
}
