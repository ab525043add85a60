//! The vertical mission on the 6-DOF model (docs/vtol.md, "The vertical mission"): take-off
//! from the tail, hover at 10 m, the transition to the 15 m/s cruise trim, a cruise leg of at
//! least 500 m on the cruise autopilot, the back-transition, the hover over the landing point
//! and the vertical landing, on the documented design variants (the thesis MAV cannot hover:
//! docs/vtol.md, "Torque authority in hover"): the counter-rotating fan pair (the default)
//! and the wide stators.

use mav::control::VtolPhase;
use mav::sim::vtol::{DesignVariant, MissionBounds, VtolFlight, VtolMission, study_wind};
use std::sync::OnceLock;

/// One flight for every test of this file (13 ms in release, about 0.3 s in the test profile).
fn flight() -> &'static VtolFlight {
    static FLIGHT: OnceLock<VtolFlight> = OnceLock::new();
    FLIGHT.get_or_init(|| {
        let mission = VtolMission::design_variant().expect("the mission's laws");
        mission.fly().expect("the mission flies")
    })
}

fn some(x: Option<f64>, what: &str) -> f64 {
    x.unwrap_or_else(|| panic!("{what}: the phase was not reached"))
}

/// Requirement (docs/vtol.md, "The vertical mission"): the mission flies every phase in order
/// and ends on the ground, with one lift-off and one touchdown (no bounce).
#[test]
fn req_vtol_mission_flies_every_phase_in_order_and_lands() {
    let f = flight();
    let flown: Vec<VtolPhase> = f.phases.iter().map(|p| p.phase).collect();
    assert_eq!(flown, VtolPhase::ALL.to_vec(), "{:?}", f.phases);
    assert!(f.metrics.completed);
    assert_eq!(
        f.metrics.extra_contacts, 0,
        "{:?}",
        f.recording.contact_events
    );
    assert_eq!(f.recording.lift_offs().count(), 1);
    assert_eq!(f.recording.touchdowns().count(), 1);
}

/// Requirement (docs/vtol.md, "The vertical mission"): hover holds position within 0.5 m and
/// altitude within 0.3 m, over the take-off point (from 3 s after the climb's end) and over
/// the landing point (from the arrival).
#[test]
fn req_vtol_mission_hovers_within_half_a_metre_and_thirty_centimetres() {
    let m = &flight().metrics;
    let (p0, h0) = (
        some(m.hover_position_m, "hover"),
        some(m.hover_altitude_m, "hover"),
    );
    let (p1, h1) = (
        some(m.target_hover_position_m, "hover over the landing point"),
        some(m.target_hover_altitude_m, "hover over the landing point"),
    );
    eprintln!(
        "hover over the take-off point: within {p0:.3} m and {h0:.3} m of 10 m; over the landing point: {p1:.3} m, {h1:.3} m"
    );
    assert!(p0 < 0.5 && p1 < 0.5, "{p0} m, {p1} m");
    assert!(h0 < 0.3 && h1 < 0.3, "{h0} m, {h1} m");
}

/// Requirement (docs/vtol.md, "The vertical mission"): the altitude changes by at most 3 m in
/// the transition and in the back-transition; the pitch-over reaches the hand-over airspeed
/// (14 m/s) within the stated 15 s; the cruise autopilot flies at least 500 m.
#[test]
fn req_vtol_mission_transitions_within_three_metres() {
    let m = &flight().metrics;
    let up = some(m.pitch_over_altitude_m, "pitch-over");
    let back = some(m.back_transition_altitude_m, "back-transition");
    let t = some(m.pitch_over_s, "pitch-over");
    let v = some(m.pitch_over_end_airspeed_mps, "pitch-over");
    let leg = some(m.cruise_distance_m, "cruise");
    eprintln!(
        "pitch-over {t:.2} s to {v:.2} m/s, altitude within {up:.3} m; back-transition within {back:.3} m; cruise leg {leg:.1} m"
    );
    assert!(up <= 3.0, "{up} m");
    assert!(back <= 3.0, "{back} m");
    assert!(t <= 15.0, "{t} s");
    assert!(v >= 14.0, "{v} m/s");
    assert!(leg >= 500.0, "{leg} m");
}

/// Requirement (docs/vtol.md, "The vertical mission"): touchdown within 1 m of the landing
/// point at no more than 0.5 m/s, upright (within 5 deg of 90 deg pitch).
#[test]
fn req_vtol_mission_lands_on_the_point_gently() {
    let m = &flight().metrics;
    let miss = some(m.touchdown_miss_m, "touchdown");
    let speed = some(m.touchdown_speed_mps, "touchdown");
    let pitch = some(m.touchdown_pitch_rad, "touchdown");
    eprintln!(
        "touchdown {miss:.3} m from the landing point at {speed:.3} m/s, pitch {:.2} deg",
        pitch.to_degrees()
    );
    assert!(miss < 1.0, "{miss} m");
    assert!(speed.abs() <= 0.5, "{speed} m/s");
    assert!((pitch.to_degrees() - 90.0).abs() < 5.0, "{pitch} rad");
    assert!(m.touchdown_within_limits);
}

/// The hand-over to the cruise autopilot is bumpless: the surface commands of the first
/// cruise update are within 0.02 rad of the transition's last (the elevator's rate limit of
/// a servo in one 10 ms period is of this order), and the cruise then holds 10 m within
/// 0.3 m and 15 m/s within 0.5 m/s from 10 s after the hand-over. The thrust is recorded as
/// the motor's lagged value, so it is continuous by construction and not checked here.
#[test]
fn req_vtol_mission_hands_over_to_cruise_without_a_bump() {
    let f = flight();
    let cruise = f.span(VtolPhase::Cruise).expect("a cruise");
    let s = &f.recording.samples;
    let i = s
        .iter()
        .position(|x| x.t_s >= cruise.start_s)
        .expect("a sample in the cruise");
    let (a, b) = (s[i - 1].controls.surfaces, s[i].controls.surfaces);
    let jumps = [
        (a.delta_ht_rad - b.delta_ht_rad).abs(),
        (a.delta_vt_rad - b.delta_vt_rad).abs(),
        (a.delta_s_rad - b.delta_s_rad).abs(),
    ];
    let m = &f.metrics;
    let h = some(m.cruise_altitude_m, "cruise");
    let v = some(m.cruise_airspeed_mps, "cruise");
    eprintln!(
        "hand-over at {:.2} s: surface steps {:.4} / {:.4} / {:.4} rad; cruise within {h:.3} m and {v:.3} m/s",
        cruise.start_s, jumps[0], jumps[1], jumps[2]
    );
    assert!(jumps.iter().all(|j| *j < 0.02), "{jumps:?}");
    assert!(h < 0.3, "{h} m");
    assert!(v < 0.5, "{v} m/s");
}

/// The counter-rotating variant flies on the preset's own stators: without the motor torque
/// they only steer (within 0.05 rad of neutral, under a third of their travel); in calm air
/// the thrust stays within the preset's 6 N (the variant's 8 N are for the wind).
#[test]
fn req_vtol_mission_stays_within_the_variant_limits() {
    let m = &flight().metrics;
    eprintln!(
        "largest |delta_S| {:.3} rad, largest thrust {:.2} N",
        m.max_stator_rad, m.max_thrust_n
    );
    assert!(m.max_stator_rad <= 0.05, "{} rad", m.max_stator_rad);
    assert!(m.max_thrust_n <= 6.0 + 1e-12);
}

/// Requirement (docs/vtol.md, "The vertical mission"): the second variant, one fan with
/// stators of ±1.0 rad and 8 N, flies the same mission within the same bounds, its stators
/// beyond the thesis's 0.1745 rad (they hold the motor torque: 0.7913 rad in hover) and
/// within their travel.
#[test]
fn req_vtol_mission_on_the_wide_stator_variant() {
    let mission = VtolMission::for_variant(DesignVariant::WideStators).unwrap();
    let f = mission.fly().unwrap();
    let m = &f.metrics;
    let missed = m.shortfalls(&MissionBounds::DOCS);
    eprintln!(
        "wide stators: {missed:?}; largest |delta_S| {:.3} rad, thrust {:.2} N",
        m.max_stator_rad, m.max_thrust_n
    );
    assert!(missed.is_empty(), "{missed:?}");
    assert!(m.max_stator_rad > 0.7913 && m.max_stator_rad <= 1.0 + 1e-12);
    assert!(m.max_thrust_n <= 8.0 + 1e-12);
}

/// Requirement (docs/vtol.md, "In wind: a study"): the counter-rotating variant meets every
/// bound in each of the study's first 40 winds of seed 1 up to 3 m/s horizontal and
/// ±0.5 m/s vertical (the study's 500 all do).
#[test]
fn req_vtol_mission_counter_rotating_meets_every_bound_in_study_winds() {
    let mission = VtolMission::design_variant().unwrap();
    let setup = mission.setup().unwrap();
    for k in 0..40 {
        let w = study_wind(1, k, 3.0, 0.5);
        let f = mission.fly_in_constant_wind(&setup, w).unwrap();
        let missed = f.metrics.shortfalls(&MissionBounds::DOCS);
        assert!(missed.is_empty(), "run {k}, wind {w:?}: {missed:?}");
    }
}

/// Requirement (docs/vtol.md, "The vertical mission"): the mission's physics step (200 Hz,
/// RK4) is converged: at 1 kHz every phase starts within 0.05 s (five control periods) of
/// the 200 Hz flight's and the touchdown point is within 1 cm of it. The phase changes are
/// threshold crossings (the arrival over the landing point: within 0.25 m at under
/// 0.2 m/s), where a few millimetres of difference shift the crossing by a few periods.
#[test]
fn req_vtol_mission_at_200_hz_matches_1_khz() {
    let coarse = flight();
    let mut mission = VtolMission::design_variant().unwrap();
    mission.physics_dt_s = 0.001;
    let fine = mission.fly().unwrap();
    assert_eq!(fine.phases.len(), coarse.phases.len());
    let mut worst = 0.0f64;
    for (a, b) in fine.phases.iter().zip(&coarse.phases) {
        assert_eq!(a.phase, b.phase);
        worst = worst.max((a.start_s - b.start_s).abs());
        assert!((a.start_s - b.start_s).abs() <= 0.05 + 1e-9, "{a:?} {b:?}");
    }
    eprintln!("phase starts 1 kHz vs 200 Hz: at most {worst:.3} s apart");
    let td = |f: &VtolFlight| {
        let t = f.metrics.touchdown_s.expect("a touchdown");
        let x = f.recording.samples.iter().find(|x| x.t_s >= t).unwrap();
        [x.state.position_ned.north(), x.state.position_ned.east()]
    };
    let (a, b) = (td(&fine), td(coarse));
    let d = (a[0] - b[0]).hypot(a[1] - b[1]);
    eprintln!("touchdown points 1 kHz vs 200 Hz: {d:.2e} m apart");
    assert!(d < 0.01, "{d} m");
}

/// A non-finite measurement (a failed sensor) holds the last commands and the phase; a plan
/// the controller cannot fly is refused with the offending value.
#[test]
fn bad_input_vtol_controller_holds_on_non_finite_inputs_and_refuses_bad_plans() {
    use mav::control::{SampleTime, VtolController, VtolInputs};
    let mission = VtolMission::design_variant().unwrap();
    let setup = mission.setup().unwrap();
    let mut c = setup.controller.clone();
    let s = setup.start;
    let p = s.position_ned;
    let x = VtolInputs {
        attitude: s.attitude,
        rates_radps: [0.0; 3],
        position_ned_m: [p.north(), p.east(), p.down()],
        velocity_ned_mps: [0.0; 3],
        airspeed_mps: 0.0,
        alpha_rad: 0.0,
        on_ground: true,
    };
    let dt = SampleTime::from_hz(100.0).unwrap();
    // into the climb
    let mut last = c.update(dt, &x).unwrap();
    for _ in 0..150 {
        last = c.update(dt, &x).unwrap();
    }
    assert_eq!(last.phase, VtolPhase::Climb);
    for bad in [
        VtolInputs {
            airspeed_mps: f64::NAN,
            ..x
        },
        VtolInputs {
            position_ned_m: [0.0, f64::INFINITY, 0.0],
            ..x
        },
        VtolInputs {
            rates_radps: [f64::NAN; 3],
            ..x
        },
    ] {
        let step = c.update(dt, &bad).unwrap();
        assert_eq!(step.controls, last.controls);
        assert_eq!(step.phase, VtolPhase::Climb);
        assert!(!step.entered);
    }
    let mut plan = *c.plan();
    plan.descent_rate_mps = -0.4;
    let e = VtolController::new(
        plan,
        setup.controller.config(),
        *setup.controller.corridor(),
        setup.controller.cruise_laws().clone(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("descent rate"), "{e}");
    assert!(e.to_string().contains("-0.4"), "{e}");
}

/// Requirement (docs/vtol.md, "The vertical mission", in wind): in the thesis's wind (Fig
/// 4.16: 2 m/s towards north, 3.5 m/s towards east, 2.75 m/s down, constant) the mission still
/// meets the calm air's bounds: hover within 0.5 m and 0.3 m, the transitions within 3 m,
/// touchdown within 1 m at no more than 0.5 m/s. The trims and the corridor are of calm air;
/// the hover loops' integrators take the wind's steady push.
#[test]
fn req_vtol_mission_in_the_thesis_wind() {
    let mission = VtolMission::design_variant().unwrap();
    let setup = mission.setup().unwrap();
    let w = mav::sim::flights::THESIS_WIND_NED;
    let f = mission.fly_in_constant_wind(&setup, w).unwrap();
    let m = &f.metrics;
    eprintln!("in the thesis wind: {m:?}");
    assert!(m.completed);
    assert_eq!(m.extra_contacts, 0);
    assert!(some(m.hover_position_m, "hover") < 0.5);
    assert!(some(m.target_hover_position_m, "hover over the landing point") < 0.5);
    assert!(some(m.hover_altitude_m, "hover") < 0.3);
    assert!(some(m.target_hover_altitude_m, "hover over the landing point") < 0.3);
    assert!(some(m.pitch_over_altitude_m, "pitch-over") <= 3.0);
    assert!(some(m.back_transition_altitude_m, "back-transition") <= 3.0);
    assert!(some(m.touchdown_miss_m, "touchdown") < 1.0);
    assert!(some(m.touchdown_speed_mps, "touchdown").abs() <= 0.5);
    assert!(m.touchdown_within_limits, "{m:?}");
}

/// A plan whose descent is faster than its touchdown limit is refused, with both numbers.
#[test]
fn bad_input_vtol_plan_descending_faster_than_the_touchdown_limit() {
    let mut plan = mav::control::VtolPlan::THESIS_MAV;
    plan.descent_rate_mps = 0.7;
    let e = plan.validate().unwrap_err().to_string();
    assert!(
        e.contains("descent rate") && e.contains("0.7") && e.contains("0.5"),
        "{e}"
    );
}

/// The wind study's draws lie within their bounds (horizontal within the disc, vertical
/// within ±V), are reproducible from the seed and run index, and fill the disc (the mean
/// squared horizontal speed of a uniform disc of radius R is R²/2).
#[test]
fn prop_vtol_study_winds_lie_within_their_bounds() {
    use mav::sim::vtol::study_wind;
    let (h, v) = (3.0, 1.5);
    let n = 4000;
    let mut mean_sq = 0.0;
    for k in 0..n {
        let w = study_wind(7, k, h, v);
        assert!(w[0].hypot(w[1]) <= h + 1e-12, "{w:?}");
        assert!(w[2].abs() <= v, "{w:?}");
        assert_eq!(w, study_wind(7, k, h, v));
        mean_sq += (w[0] * w[0] + w[1] * w[1]) / n as f64;
    }
    // 4000 draws: the standard error of the mean of r² (variance R⁴/12) is 0.041 m²/s²
    assert!((mean_sq - h * h / 2.0).abs() < 0.2, "{mean_sq}");
}

/// A flight's shortfalls name each bound it misses with its number, and nothing for a bound
/// it meets.
#[test]
fn req_vtol_metrics_name_the_bounds_they_miss() {
    use mav::sim::vtol::{MissionBounds, VtolMetrics};
    let good = flight().metrics;
    assert!(good.shortfalls(&MissionBounds::DOCS).is_empty());
    let bad = VtolMetrics {
        hover_position_m: Some(0.6),
        touchdown_s: None,
        touchdown_miss_m: None,
        ..good
    };
    let missed = bad.shortfalls(&MissionBounds::DOCS);
    assert_eq!(missed.len(), 2, "{missed:?}");
    assert!(missed[0].contains("hover distance over the take-off point 0.600 m (bound 0.5 m)"));
    assert!(missed[1].contains("touchdown distance from the landing point: not reached"));
}
