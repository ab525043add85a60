//! The thesis flights in wind (ch.4 sec.8.1-8.3, Figs 4.16-4.24) on the nonlinear 6-DOF model,
//! with the two physical facts the thesis glosses over asserted openly, and the control laws
//! beyond the thesis (airspeed on thrust, course hold with track guidance, altitude integral)
//! that meet the thesis's claims in the full wind vector.
//!
//! Wind: NED air velocity over ground, `THESIS_WIND_NED` = (2, 3.5, 2.75) m/s (thesis Fig 4.16:
//! "2, 3.5, 2.75 m/s along X, Y, Z"): 2 m/s north, 3.5 m/s east, 2.75 m/s down (a downdraft).
//! The aircraft starts trimmed in still air, moved into the wind (`trimmed_in_wind`), except
//! in `req_beyond_thesis_climb_in_full_wind`, which starts from the trims solved in the wind
//! (`profile_trims_in_wind`).

use mav::control::{Lateral, LoopSet};
use mav::dynamics::environment::ConstantWind;
use mav::dynamics::frames::Vec3;
use mav::dynamics::simulation::{SimOptions, StopReason};
use mav::sim::flights::*;
use mav::sim::report::metrics;
use mav::trim::trimmed_in_wind;

const MASS_KG: f64 = 0.4587; // docs/model.md#parameters: m = 0.45870 kg
const G: f64 = 9.81; // thesis ch.3 sec.2.1
const V: f64 = 15.0; // thesis Table 3.1 airspeed

fn wind(w: [f64; 3]) -> Vec3<mav::dynamics::frames::Ned> {
    Vec3::new(w[0], w[1], w[2])
}

fn level_start(trims: &ProfileTrims, w: [f64; 3]) -> mav::dynamics::State {
    let mut s = trims.level.state;
    s.position_ned = Vec3::new(0.0, 0.0, -100.0);
    trimmed_in_wind(&s, wind(w))
}

/// The altitude hold at 100 m (heading and bank loops on) from the still-air level trim moved
/// into the constant wind `w`, flown for `duration_s` with `laws`.
fn hold_in_wind(w: [f64; 3], duration_s: f64, laws: &Laws) -> Flight<HoldMode> {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let acw = ac.with_wind(ConstantWind {
        velocity_ned: wind(w),
    });
    let loops = LoopSet {
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    fly_with(
        &acw,
        &level_start(&trims, w),
        hold_schedule(&trims.level, 100.0, loops, None),
        HoldMode::Hold,
        None,
        &options(duration_s),
        laws,
    )
    .unwrap()
}

fn options(duration_s: f64) -> SimOptions {
    SimOptions {
        duration_s,
        ..Default::default()
    }
}

/// Fact (1): with thrust fixed at the trim value a 2.75 m/s downdraft cannot be held.
/// Holding altitude means climbing 2.75 m/s through the air at 15 m/s. The extra thrust this
/// needs comes from `mav-trim` (the climb trim at 2.75 m/s air-relative climb minus the level
/// trim) and is checked against the closed form `m g sin(gamma)`, gamma = asin(2.75/15)
/// (0.825 N); the elevator alone trades airspeed for height until the MAV stalls and falls.
#[test]
fn req_thesis_laws_fixed_thrust_cannot_hold_a_downdraft() {
    use mav::trim::{Climb, Level, TrimCondition, TrimOptions, trim};
    let closed_form = MASS_KG * G * (2.75 / V); // sin(gamma) = climb rate / airspeed
    let ac0 = thesis_aircraft();
    let o = TrimOptions::default();
    let level = trim(
        &ac0,
        &TrimCondition::level(Level {
            airspeed_mps: V,
            altitude_m: 100.0,
        }),
        &o,
    )
    .unwrap();
    let climb = trim(
        &ac0,
        &TrimCondition::climb(Climb {
            airspeed_mps: V,
            altitude_m: 100.0,
            climb_rate_mps: 2.75,
        }),
        &o,
    )
    .unwrap();
    let extra = climb.controls.thrust_n - level.controls.thrust_n;
    eprintln!("trim: extra thrust {extra} N, closed form {closed_form} N");
    // The trim needs 1.00 N, 22 % more than the closed form, which ignores the drag of the
    // tails and stators in the faster duct flow and the trim change with thrust. Bound: the
    // closed form is a lower bound, and the trim is within 30 % of it.
    assert!(
        (1.0..1.3).contains(&(extra / closed_form)),
        "trim {extra} N vs m g sin(gamma) {closed_form} N"
    );
    let w = [0.0, 0.0, 2.75];
    let f = hold_in_wind(w, 60.0, &Laws::THESIS);
    let m = metrics(&f, 0.0);
    eprintln!(
        "fixed thrust in downdraft: {m:?} stop {:?}",
        f.recording.stop
    );
    // Thrust never left the trim value.
    assert!((m.thrust_range_n.1 - m.thrust_range_n.0).abs() < 1e-9);
    // The airspeed collapses (below 60 % of the trim speed) and the altitude is lost by
    // more than 10 m.
    assert!(
        m.airspeed_range_mps.0 < 0.6 * V,
        "{:?}",
        m.airspeed_range_mps
    );
    assert!(m.max_altitude_error_m.unwrap() > 10.0, "{m:?}");
    // The same with the airspeed loop on thrust holds it: thrust rises by the trim's extra
    // thrust (5 %: the loops settle onto the climb trim; the altitude integral is still moving).
    let laws = Laws {
        lateral: Lateral::Heading,
        ..Laws::beyond_thesis()
    };
    let f = hold_in_wind(w, 100.0, &laws);
    let m = metrics(&f, 40.0);
    let t_end = f.recording.samples.last().unwrap().controls.thrust_n;
    eprintln!("airspeed on thrust in downdraft: {m:?}, final thrust {t_end}");
    assert_eq!(f.recording.stop, StopReason::Time);
    assert!(m.max_altitude_error_m.unwrap() < 1.0, "{m:?}");
    let dt = t_end - level.controls.thrust_n;
    assert!(
        (dt / extra - 1.0).abs() < 0.05,
        "extra thrust {dt} N vs {extra} N"
    );
}

/// Fact (2): a pure heading hold in a 3.5 m/s crosswind drifts sideways with the wind:
/// 350 m in the 100 s it takes to fly 1500 m through the air.
#[test]
fn req_thesis_laws_heading_hold_drifts_in_crosswind() {
    let w = [0.0, 3.5, 0.0];
    let f = hold_in_wind(w, 100.0, &Laws::THESIS);
    let m = metrics(&f, 0.0);
    eprintln!("heading hold in crosswind: {m:?}");
    // 1500 m through the air (north), 3.5 m/s x 100 s = 350 m east (2 %).
    let end = f.recording.final_state.position_ned;
    assert!(
        (end.north() - 1500.0).abs() < 0.02 * 1500.0,
        "{}",
        end.north()
    );
    assert!((end.east() - 350.0).abs() < 0.02 * 350.0, "{}", end.east());
    assert!((m.final_cross_track_m.unwrap() - 350.0).abs() < 0.02 * 350.0);
}

/// Beyond the thesis, in the full wind vector: airspeed on thrust, altitude PID, course hold
/// with track guidance. |h - h_ref| < 1 m after the initial transient (20 s) and cross-track
/// < 10 m over 1500 m (thesis Fig 4.19: "within 10 m over 1500 m").
#[test]
fn req_beyond_thesis_altitude_and_track_hold_in_full_wind() {
    altitude_and_track_hold_in_full_wind(&Laws::beyond_thesis());
}

/// The same with the total-energy control and envelope protection ([`Laws::energy`]).
#[test]
fn req_energy_control_altitude_and_track_hold_in_full_wind() {
    altitude_and_track_hold_in_full_wind(&Laws::energy(weight_n(&mav::aero::thesis::thesis_mav())));
}

fn altitude_and_track_hold_in_full_wind(laws: &Laws) {
    let w = THESIS_WIND_NED;
    let f = hold_in_wind(w, 100.0, laws);
    let m = metrics(&f, 20.0);
    eprintln!("beyond thesis, full wind: {m:?}");
    assert_eq!(f.recording.stop, StopReason::Time);
    let end = f.recording.final_state.position_ned;
    assert!(end.north() > 1500.0, "only {} m north", end.north());
    assert!(m.max_altitude_error_m.unwrap() < 1.0, "{m:?}");
    assert!(m.max_cross_track_m.unwrap() < 10.0, "{m:?}");
    // Independent of the flight code's cross-track value: the track is north through the
    // start (east = 0), so the east position itself is the deviation.
    let e0 = f.recording.samples[0].state.position_ned.east();
    let dev = f
        .recording
        .samples
        .iter()
        .map(|x| (x.state.position_ned.east() - e0).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "east: start {e0}, end {}, max |east - east_0| {dev}",
        end.east()
    );
    assert!(dev < 10.0, "max |east - east_0| {dev} m");
    assert!(
        (end.east() - e0).abs() < 0.5,
        "east at the end {} m",
        end.east()
    );
}

/// Climb 100 -> 150 m at 1 m/s in the same wind set-up, beyond-thesis laws: reaches 150 +- 1 m
/// and holds it; |bank| < 0.05 rad throughout the climb and its two mode switches (which
/// change thrust, hence motor torque, and the stator trim together).
#[test]
fn req_beyond_thesis_climb_in_full_wind() {
    climb_in_full_wind(&Laws::beyond_thesis());
}

/// The same with the total-energy control and envelope protection ([`Laws::energy`]).
#[test]
fn req_energy_control_climb_in_full_wind() {
    climb_in_full_wind(&Laws::energy(weight_n(&mav::aero::thesis::thesis_mav())));
}

fn climb_in_full_wind(laws: &Laws) {
    let ac = thesis_aircraft();
    let w = THESIS_WIND_NED;
    // Trimmed in the wind: level over the ground is a 2.75 m/s climb through the air.
    let trims = profile_trims_in_wind(&ac, 100.0, wind(w), 0.0).unwrap();
    let acw = ac.clone().with_wind(ConstantWind {
        velocity_ned: wind(w),
    });
    let level_s = 40.0;
    let mut start = trims.level.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let f = fly_with(
        &acw,
        &start,
        climb_schedule(&trims, 100.0, 150.0, 1.0, level_s),
        ClimbMode::Level,
        None,
        &options(level_s + 50.0 + 40.0),
        laws,
    )
    .unwrap();
    let s = &f.recording.samples;
    let m = metrics(&f, 0.0);
    let top = s[f.modes.iter().position(|m| *m == ClimbMode::Top).unwrap()].t_s;
    eprintln!("climb: {m:?}; top at {top} s");
    // The climb takes 50 s at 1 m/s (+-3 s for the capture).
    assert!((top - level_s - 50.0).abs() < 3.0, "top reached at {top} s");
    assert!(
        (m.final_altitude_m - 150.0).abs() < 1.0,
        "{}",
        m.final_altitude_m
    );
    for x in s.iter().filter(|x| x.t_s > top + 10.0) {
        assert!(
            (x.state.altitude_m() - 150.0).abs() < 1.0,
            "t {}: h {}",
            x.t_s,
            x.state.altitude_m()
        );
    }
    // |bank| < 0.05 rad throughout (from t = 0): the aircraft starts trimmed in the wind
    // (crabbed onto its course, climbing 2.75 m/s through the air) and keeps the bank through
    // the climb and its two mode switches, which change thrust, motor torque and the stator
    // trim together.
    assert!(m.max_bank_rad < 0.05, "max bank {} rad", m.max_bank_rad);
}

/// Climb 100 -> 150 m at 1 m/s in the altitude-hold set-up: the still-air trims dropped into
/// the full wind (`trimmed_in_wind`): neither the trims nor the loops know the wind. After the
/// wind-onset transient (to t = 15 s) |bank| < 0.05 rad through the climb and both mode
/// switches; 150 +- 1 m at the end.
#[test]
fn req_beyond_thesis_climb_from_still_air_trim_in_full_wind() {
    climb_from_still_air_trim_in_full_wind(&Laws::beyond_thesis());
}

/// The same with the total-energy control and envelope protection ([`Laws::energy`]).
#[test]
fn req_energy_control_climb_from_still_air_trim_in_full_wind() {
    climb_from_still_air_trim_in_full_wind(&Laws::energy(weight_n(
        &mav::aero::thesis::thesis_mav(),
    )));
}

fn climb_from_still_air_trim_in_full_wind(laws: &Laws) {
    let ac = thesis_aircraft();
    let w = THESIS_WIND_NED;
    let trims = profile_trims(&ac, 100.0).unwrap();
    let acw = ac.clone().with_wind(ConstantWind {
        velocity_ned: wind(w),
    });
    let level_s = 40.0;
    let f = fly_with(
        &acw,
        &level_start(&trims, w),
        climb_schedule(&trims, 100.0, 150.0, 1.0, level_s),
        ClimbMode::Level,
        None,
        &options(level_s + 50.0 + 40.0),
        laws,
    )
    .unwrap();
    let s = &f.recording.samples;
    let top = s[f.modes.iter().position(|m| *m == ClimbMode::Top).unwrap()].t_s;
    // The wind-onset transient (the downdraft and crosswind hit a still-air trim) banks the
    // MAV up to 0.28 rad; |bank| is last above 0.05 rad at 13.3 s. From t = 15 s on (through
    // the level leg, the climb from 40 s, and both mode switches) it stays below 0.05 rad.
    let onset_s = 15.0;
    let after = s
        .iter()
        .filter(|x| x.t_s >= onset_s)
        .map(|x| x.state.euler().roll_rad.abs())
        .fold(0.0, f64::max);
    eprintln!("still-air trim in wind: top at {top} s, max |bank| after {onset_s} s {after} rad");
    assert!(
        top > level_s && (top - level_s - 50.0).abs() < 3.0,
        "top at {top} s"
    );
    assert!(f.modes.contains(&ClimbMode::Climb));
    assert!(
        (f.recording.final_state.altitude_m() - 150.0).abs() < 1.0,
        "{}",
        f.recording.final_state.altitude_m()
    );
    assert!(after < 0.05, "max |bank| after {onset_s} s: {after} rad");
}

/// Turning flight in the full wind (thesis Fig 4.23: "still a circular pattern"): three
/// circles complete at the turn trim, the altitude held within 2 m after 20 s with the
/// beyond-thesis laws; over the ground the circles drift with the horizontal wind, by
/// |(2, 3.5)| m/s x one period each.
#[test]
fn req_turning_flight_in_wind_runs_and_drifts_with_the_wind() {
    turning_flight_in_wind(&Laws::beyond_thesis());
}

/// The same with the total-energy control and envelope protection ([`Laws::energy`]).
#[test]
fn req_energy_control_turning_flight_in_wind() {
    turning_flight_in_wind(&Laws::energy(weight_n(&mav::aero::thesis::thesis_mav())));
}

fn turning_flight_in_wind(laws: &Laws) {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let w = THESIS_WIND_NED;
    let acw = ac.clone().with_wind(ConstantWind {
        velocity_ned: wind(w),
    });
    let mut start = trimmed_in_wind(&trims.turn.state, wind(w));
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let f = fly_with(
        &acw,
        &start,
        turn_schedule(&trims.turn, 100.0, 3.0),
        TurnMode::Circling,
        Some(TurnMode::Done),
        &options(200.0),
        laws,
    )
    .unwrap();
    assert_eq!(
        f.recording.stop,
        StopReason::ControlLaw,
        "three circles not completed"
    );
    let m = metrics(&f, 20.0);
    let s = &f.recording.samples;
    let period = s.last().unwrap().t_s / 3.0;
    eprintln!("turn in wind: {m:?}, period {period} s");
    assert!(m.max_altitude_error_m.unwrap() < 2.0, "{m:?}");
    // The air-relative turn is unchanged: the period stays near the calm-air 2 pi / 0.2 s
    // within 15 % (the course, not the heading, counts the circles).
    assert!(
        (period / (std::f64::consts::TAU / 0.2) - 1.0).abs() < 0.15,
        "{period}"
    );
    // Drift of the circle centre over the three circles: |w_h| x 3 periods (15 %).
    let drift = (w[0].hypot(w[1])) * 3.0 * period;
    let (a, b) = (
        s[0].state.position_ned,
        f.recording.final_state.position_ned,
    );
    let d = (b.north() - a.north()).hypot(b.east() - a.east());
    assert!(
        (d / drift - 1.0).abs() < 0.15,
        "moved {d} m, wind drift {drift} m"
    );
}

/// The Monte Carlo flies its physics at 200 Hz (RK4) instead of 1 kHz: on the combined
/// profile in the thesis wind with the beyond-thesis laws, the trajectory differs by less
/// than 1 cm at every recorded sample (the controller still runs at 100 Hz).
#[test]
fn req_physics_at_200_hz_matches_1_khz_within_1_cm() {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let w = THESIS_WIND_NED;
    let acw = ac.clone().with_wind(ConstantWind {
        velocity_ned: wind(w),
    });
    let mut start = trims.climb.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let start = trimmed_in_wind(&start, wind(w));
    let run = |physics_dt_s: f64| {
        fly_with(
            &acw,
            &start,
            combined_schedule(&trims, 150.0, 30.0, 60.0),
            ProfileMode::Climb,
            Some(ProfileMode::Done),
            &SimOptions {
                duration_s: 400.0,
                physics_dt_s,
                record_every: 10,
                ..Default::default()
            },
            &Laws::beyond_thesis(),
        )
        .unwrap()
    };
    let (fine, coarse) = (run(0.001), run(0.005));
    assert_eq!(fine.recording.stop, StopReason::ControlLaw);
    assert_eq!(fine.recording.samples.len(), coarse.recording.samples.len());
    let worst = fine
        .recording
        .samples
        .iter()
        .zip(&coarse.recording.samples)
        .map(|(a, b)| (a.state.position_ned - b.state.position_ned).norm())
        .fold(0.0, f64::max);
    eprintln!("200 Hz vs 1 kHz: worst position gap {worst} m");
    assert!(worst < 0.01, "{worst} m");
}

/// Track guidance with the crab-angle course hold settles for lookaheads of 50-400 m in the
/// full thesis wind (max cross-track < 10 m, < 0.5 m at the end of 150 s); a shorter
/// lookahead holds the track tighter. (Feeding the course itself to the heading loop, an
/// earlier design, oscillated and diverged at 100 m.)
#[test]
fn regress_track_guidance_lookahead_in_crosswind() {
    use mav::control::{CourseHold, TrackGuidance, TrackGuidanceOptions};
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let w = THESIS_WIND_NED;
    let acw = ac.clone().with_wind(ConstantWind {
        velocity_ned: wind(w),
    });
    let loops = LoopSet {
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    let mut result = Vec::new();
    for l in [50.0, 100.0, 200.0, 400.0] {
        let laws = Laws {
            lateral: Lateral::Track(
                TrackGuidance::new(TrackGuidanceOptions {
                    lookahead_m: l,
                    max_intercept_rad: 0.5,
                })
                .unwrap(),
                CourseHold::default(),
            ),
            ..Laws::beyond_thesis()
        };
        let f = fly_with(
            &acw,
            &level_start(&trims, w),
            hold_schedule(&trims.level, 100.0, loops, None),
            HoldMode::Hold,
            None,
            &options(150.0),
            &laws,
        );
        let m = f.as_ref().map(|f| metrics(f, 20.0));
        eprintln!(
            "lookahead {l} m: {:?}",
            m.as_ref()
                .map(|m| (m.max_cross_track_m, m.final_cross_track_m, m.max_bank_rad))
        );
        result.push(m.ok());
    }
    for (l, m) in [50.0, 100.0, 200.0, 400.0].iter().zip(&result) {
        let m = m.unwrap_or_else(|| panic!("lookahead {l} m failed"));
        assert!(
            m.max_cross_track_m.is_some_and(|v| v < 10.0)
                && m.final_cross_track_m.is_some_and(|v| v.abs() < 0.5),
            "lookahead {l} m: {m:?}"
        );
    }
}

/// Bad laws are errors carrying the values, before anything is flown.
#[test]
fn bad_input_laws_are_errors_with_the_values() {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let fly = |laws: Laws| {
        fly_with(
            &ac,
            &level_start(&trims, [0.0; 3]),
            hold_schedule(&trims.level, 100.0, LoopSet::NONE, None),
            HoldMode::Hold,
            None,
            &options(1.0),
            &laws,
        )
        .map(|_| ())
        .unwrap_err()
        .to_string()
    };
    let e = fly(Laws {
        altitude_gains: Some(mav::control::PidGains {
            kp: f64::NAN,
            ki: 0.0,
            kd: 0.0,
        }),
        ..Laws::beyond_thesis()
    });
    assert!(e.contains("kp") && e.contains("NaN"), "{e}");
    let e = fly(Laws {
        thrust_to_stator_rad_per_n: f64::INFINITY,
        ..Laws::beyond_thesis()
    });
    assert!(e.contains("thrust-to-stator") && e.contains("inf"), "{e}");
    let e = fly(Laws {
        airspeed_hold_mps: Some(f64::NAN),
        ..Laws::beyond_thesis()
    });
    assert!(e.contains("airspeed") && e.contains("NaN"), "{e}");
    let e = fly_with(
        &ac,
        &level_start(&trims, [0.0; 3]),
        hold_schedule(&trims.level, 100.0, LoopSet::NONE, None),
        HoldMode::Hold,
        None,
        &SimOptions {
            control_dt_s: -0.01,
            ..options(1.0)
        },
        &Laws::THESIS,
    )
    .map(|_| ())
    .unwrap_err()
    .to_string();
    assert!(e.contains("-0.01"), "{e}");
}
