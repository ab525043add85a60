//! Ground contact of the tail-sitter (docs/vtol.md, "Ground contact"): the drop requirement,
//! closed forms of the contact (static deflection, the damped and the elastic impact, the
//! wrench at one state, free fall to the touchdown), the energy balance, bad input.

mod common;

use common::{NoAero, level_trim_state, thesis_aircraft};
use mav_aero::{AeroModel, MassProperties};
use mav_dynamics::contact::{
    ContactEvent, ContactEventKind, ContactParameters, GroundContact, MAX_CONTACT_POINTS,
    THESIS_CONTACT,
};
use mav_dynamics::environment::{Atmosphere, Calm, ConstantDensity, WindField};
use mav_dynamics::frames::{Body, Euler321, Rot, Vec3};
use mav_dynamics::simulation::{ControlAction, Recording, SimOptions, StopReason, simulate};
use mav_dynamics::{Aircraft, Controls, DynamicsError, Outputs, State};
use proptest::prelude::*;

const G: f64 = 9.81; // thesis ch.3 sec.2.1
const MASS_KG: f64 = 0.4587; // the preset's mass (mav-aero data/thesis_mav.toml)

/// Tail down: pitch exactly 90 deg (body x up), set by the quaternion (Euler angles are
/// singular there): a rotation of 90 deg about NED y.
fn tail_down() -> Rot<Body, Ned> {
    let h = 0.5f64.sqrt();
    Rot::from_wxyz(h, 0.0, h, 0.0)
}
use mav_dynamics::frames::Ned;

fn tilted(pitch_deg: f64, roll_deg: f64) -> Rot<Body, Ned> {
    Rot::from_euler(Euler321 {
        roll_rad: roll_deg.to_radians(),
        pitch_rad: pitch_deg.to_radians(),
        yaw_rad: 0.0,
    })
}

fn thesis_mass() -> MassProperties {
    *thesis_aircraft().mass()
}

/// The thesis MAV's mass and inertia with no aerodynamics, on the given contact.
fn inert(ground: GroundContact) -> Aircraft<NoAero, Calm, ConstantDensity> {
    Aircraft::new(NoAero, thesis_mass(), Calm, ConstantDensity::SEA_LEVEL)
        .with_ground_contact(ground)
}

/// At rest at `attitude`, the lowest contact point `height_m` above the ground.
fn released<A: AeroModel, W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<A, W, E>,
    attitude: Rot<Body, Ned>,
    height_m: f64,
) -> State {
    let mut s = State {
        position_ned: Vec3::zeros(),
        velocity_body: Vec3::zeros(),
        attitude,
        rates_body: Vec3::zeros(),
    };
    let lowest = aircraft.ground_contact().unwrap().lowest_point(&s);
    s.position_ned = Vec3::new(0.0, 0.0, lowest.height_m - height_m);
    s
}

/// Motor off, surfaces neutral, every control period recorded.
fn drop<A: AeroModel, W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<A, W, E>,
    start: &State,
    duration_s: f64,
    physics_dt_s: f64,
    control_dt_s: f64,
) -> Recording {
    let o = SimOptions {
        duration_s,
        physics_dt_s,
        control_dt_s,
        ..Default::default()
    };
    simulate(
        aircraft,
        start,
        &mut |_: f64, _: &State, _: &Outputs| ControlAction::Hold(Controls::default()),
        &o,
    )
    .unwrap()
}

/// Kinetic (translation and rotation) + potential + the springs' stored energy, J.
fn energy<A: AeroModel, W: WindField, E: Atmosphere>(a: &Aircraft<A, W, E>, s: &State) -> f64 {
    let m = a.mass().mass_kg();
    let i = a.mass().inertia().matrix();
    let w = s.rates_body.to_array();
    let mut rotation = 0.0;
    for r in 0..3 {
        for c in 0..3 {
            rotation += 0.5 * w[r] * i[r][c] * w[c];
        }
    }
    let v = s.velocity_body.norm();
    0.5 * m * v * v
        + rotation
        + m * G * s.altitude_m()
        + a.ground_contact().unwrap().stored_energy_j(s)
}

/// Requirement (docs/vtol.md, "Ground contact"): the thesis MAV, with its aerodynamics,
/// dropped tail down from 0.5 m (lowest tail tip 0.5 m above the ground) at pitch 88 deg,
/// roll 1 deg, motor off, lands without bouncing off and comes to rest on its tail:
///
/// * one contact event, the touchdown: no lift-off (no sample, at 1 kHz, with every point
///   out of the ground after it), and the c.g. never more than 5 mm above its altitude at
///   the touchdown afterwards;
/// * the tips sink at most 30 mm at the impact (3.13 m/s), and rest at the 3.0 mm static
///   deflection of G2 to within 0.1 mm;
/// * at rest from 2 s on: speed below 1 mm/s, rates below 0.01 rad/s, pitch within 0.1 deg of
///   90 deg.
#[test]
fn req_drop_from_half_a_metre_comes_to_rest_on_its_tail() {
    let aircraft = thesis_aircraft().with_ground_contact(GroundContact::thesis_tail_sitter());
    let ground = *aircraft.ground_contact().unwrap();
    let start = released(&aircraft, tilted(88.0, 1.0), 0.5);
    let rec = drop(&aircraft, &start, 3.0, 0.001, 0.001);
    assert_eq!(rec.stop, StopReason::Time);
    assert_eq!(rec.contact_events.len(), 1, "{:?}", rec.contact_events);
    let touchdown = rec.contact_events[0];
    assert_eq!(touchdown.kind, ContactEventKind::Touchdown);
    let at_touchdown = rec
        .samples
        .iter()
        .find(|s| s.t_s >= touchdown.time_s)
        .unwrap()
        .state
        .altitude_m();
    let mut deepest: f64 = 0.0;
    for s in rec.samples.iter().filter(|s| s.t_s > touchdown.time_s) {
        let lowest = ground.lowest_point(&s.state);
        assert!(lowest.height_m < 0.0, "off the ground at {} s", s.t_s);
        assert!(
            s.state.altitude_m() <= at_touchdown + 0.005,
            "c.g. {} m at {} s, {} m at the touchdown",
            s.state.altitude_m(),
            s.t_s,
            at_touchdown
        );
        deepest = deepest.max(-lowest.height_m);
        if s.t_s >= 2.0 {
            let e = s.state.euler();
            assert!(s.state.velocity_body.norm() < 1e-3, "{:?}", s.state);
            assert!(s.state.rates_body.norm() < 0.01, "{:?}", s.state);
            assert!((e.pitch_rad.to_degrees() - 90.0).abs() < 0.1, "{e:?}");
            assert!((-lowest.height_m - 0.0030).abs() < 1e-4, "{lowest:?}");
        }
    }
    assert!(deepest <= 0.030, "sank {deepest} m");
    println!("{touchdown}; deepest {:.1} mm", deepest * 1e3);
}

/// At rest on `n` springs of stiffness `k` (critically damped, pitch exactly 90 deg, no
/// aerodynamics) each tip sinks by `m g / (n k)` (hand formula from the preset's numbers).
/// Tolerance 1e-9 m: after 3 s the slowest vertical mode (omega = sqrt(3 * 300 / 0.4587) =
/// 44 rad/s) has decayed by exp(-132), so only rounding is left; a wrong count or factor
/// would be off by millimetres.
#[test]
fn analytic_static_deflection_is_the_weight_over_the_springs() {
    for (n, k) in [(3usize, 300.0), (4, 375.0), (6, 800.0)] {
        let params = ContactParameters {
            stiffness_npm: k,
            damping_nspm: 2.0 * (k * MASS_KG / n as f64).sqrt(),
            ..THESIS_CONTACT
        };
        let ground = GroundContact::ring(n, 0.1, -0.17, params, 0.0).unwrap();
        let aircraft = inert(ground);
        let start = released(&aircraft, tail_down(), 0.001);
        let rec = drop(&aircraft, &start, 3.0, 0.001, 0.01);
        let want = MASS_KG * G / (n as f64 * k);
        let got = -ground.lowest_point(&rec.final_state).height_m;
        assert!((got - want).abs() < 1e-9, "n {n}, k {k}: {got} vs {want}");
        assert!((ground.static_deflection_m(MASS_KG, G) - want).abs() < 1e-15);
        assert!(rec.contact_events.len() == 1, "{:?}", rec.contact_events);
    }
    // The preset: 4 points of 375 N/m under 0.4587 kg: 3.0 mm (assumption G2).
    let preset = GroundContact::thesis_tail_sitter();
    assert!((preset.static_deflection_m(MASS_KG, G) - 0.4587 * 9.81 / 1500.0).abs() < 1e-15);
    assert!((preset.static_deflection_m(MASS_KG, G) - 0.003).abs() < 1e-6);
}

/// A level drop (pitch exactly 90 deg: all 4 tips meet the ground together, no moment) is the
/// 1-D oscillator `m x'' = m g - K x - C x'` (K = 4 k, C = 4 c) from x = 0, x' = v0 =
/// sqrt(2 g h): its deepest point from the closed form (y = x - m g / K,
/// y = e^{-zeta w t} (A cos w_d t + B sin w_d t), zeta = C / (2 sqrt(K m)) = 0.9988 with the
/// preset's rounded damping), scanned every microsecond, against the simulation at 100 kHz.
/// Tolerance 8 um: the damping's jump `C v0 / m` at the touchdown inside an RK4 step leaves a
/// velocity error of at most a third of `C v0 h / m` (the stage weights 1/6, 1/3, 1/3, 1/6,
/// the jump just after mid-step), 1.2e-3 m/s at h = 10 us, and the peak moves by
/// `dv / (e w) = dv * 6.4e-3 s`: 7.7 um; the samples miss the peak by `x'' (h/2)^2 / 2 < 1 nm`.
/// A damping off by 10 % moves the peak by 0.7 mm.
#[test]
fn analytic_level_drop_peak_depth_is_the_damped_oscillator() {
    let aircraft = inert(GroundContact::thesis_tail_sitter());
    let h = 0.5;
    let start = released(&aircraft, tail_down(), h);
    let rec = drop(&aircraft, &start, 0.5, 1e-5, 1e-5);
    let ground = aircraft.ground_contact().unwrap();
    let got = rec
        .samples
        .iter()
        .map(|s| -ground.lowest_point(&s.state).height_m)
        .fold(0.0f64, f64::max);
    // The closed form, from the preset's numbers (thesis mass, G2, G3).
    let (k, c) = (4.0 * 375.0, 4.0 * 13.1);
    let omega = (k / MASS_KG).sqrt();
    let zeta = c / (2.0 * (k * MASS_KG).sqrt());
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let static_m = MASS_KG * G / k;
    let v0 = (2.0 * G * h).sqrt();
    let (a, b) = (-static_m, (v0 - zeta * omega * static_m) / wd);
    let x =
        |t: f64| static_m + (-zeta * omega * t).exp() * (a * (wd * t).cos() + b * (wd * t).sin());
    let want = (0..100_000)
        .map(|i| x(i as f64 * 1e-6))
        .fold(0.0f64, f64::max);
    assert!((got - want).abs() < 8e-6, "{got} vs {want}");
    assert!(want > 0.015 && want < 0.030, "{want}"); // about v0 / (e omega) + mg/K: 23 mm
}

/// Free fall to the touchdown: the c.g. meets the ground at sqrt(2 g h) (3.13 m/s from
/// 0.5 m) at t = sqrt(2 h / g), with the attitude it was released at (no aerodynamics, no
/// rates: pitch and roll do not change, also at pitch exactly 90 deg). Tolerances: the
/// touchdown time is interpolated linearly in the tip's height over the 1 ms step, whose end
/// the contact has already slowed by at most `C v0 (dt - tau)^2 / (2 m)`; that delays the
/// crossing by at most `C dt^2 / (2 m) = 52.4e-6 / 0.917 = 5.7e-5 s` and so the speed (g
/// times it) by 5.6e-4 m/s; a speed one step late would be off by g dt = 9.8e-3 m/s.
#[test]
fn analytic_touchdown_speed_and_attitude_of_a_drop() {
    let aircraft = inert(GroundContact::thesis_tail_sitter());
    let cases: [(f64, f64, f64, _); 5] = [
        (0.5, 90.0, 0.0, tail_down()),
        (0.2, 90.0, 0.0, tail_down()),
        (1.0, 90.0, 0.0, tail_down()),
        (0.5, 88.0, 1.0, tilted(88.0, 1.0)),
        (0.5, 80.0, -5.0, tilted(80.0, -5.0)),
    ];
    for (h, pitch_deg, roll_deg, attitude) in cases {
        let start = released(&aircraft, attitude, h);
        let rec = drop(&aircraft, &start, 0.6, 0.001, 0.01);
        let e = rec.touchdowns().next().copied().unwrap();
        let (v, t) = ((2.0 * G * h).sqrt(), (2.0 * h / G).sqrt());
        assert!(
            (e.vertical_speed_mps - v).abs() < 5.6e-4,
            "{h}: {e:?} vs {v}"
        );
        assert!((e.time_s - t).abs() < 5.7e-5, "{h}: {e:?} vs {t}");
        assert!((e.pitch_rad - pitch_deg.to_radians()).abs() < 1e-9, "{e:?}");
        assert!((e.roll_rad - roll_deg.to_radians()).abs() < 1e-9, "{e:?}");
        if h == 0.5 && pitch_deg == 90.0 {
            // sqrt(2 * 9.81 * 0.5) = 3.132 m/s at sqrt(1 / 9.81) = 0.319 s.
            let text = e.to_string();
            assert!(
                text.starts_with(
                    "touchdown at 0.32 s: 3.13 m/s down, pitch 90.0 deg, roll 0.0 deg"
                ),
                "{text}"
            );
        }
    }
    let lift_off = ContactEvent {
        kind: ContactEventKind::LiftOff,
        time_s: 12.3,
        point: 2,
        vertical_speed_mps: -0.42,
        pitch_rad: 88.1f64.to_radians(),
        roll_rad: 0.3f64.to_radians(),
    };
    assert_eq!(
        lift_off.to_string(),
        "lift-off at 12.30 s: 0.42 m/s up, pitch 88.1 deg, roll 0.3 deg (point 2)"
    );
}

/// Without damping or friction a level drop bounces elastically: the contact is the
/// oscillator `y'' + w^2 y = 0` about the static deflection (y = x - delta, w = sqrt(K/m),
/// delta = m g / K), entered at y = -delta with y' = v0, left at y = -delta with y' = -v0
/// after `(pi + 2 atan(delta w / v0)) / w`. Tolerances, at a physics step h = 0.1 ms: the
/// spring force is continuous but its rate jumps by `J = K v0 / m` at each crossing, where an
/// RK4 step errs in velocity by at most `0.042 J h^2` (the worst crossing, mid-step), 2.7e-6
/// m/s for each of the two: 1e-5 m/s on the speeds (taken from the free side of the step,
/// exact in free fall); the crossings' linear interpolation errs by the height's curvature,
/// `g h^2 / (8 v0) < 1e-9 s`: 1e-7 s on the contact's duration.
#[test]
fn analytic_elastic_bounce_lifts_off_at_the_touchdown_speed() {
    let params = ContactParameters {
        damping_nspm: 0.0,
        friction_coefficient: 0.0,
        ..THESIS_CONTACT
    };
    let ground = GroundContact::ring(4, 0.1, -0.17, params, 0.0).unwrap();
    let aircraft = inert(ground);
    let h = 0.2;
    let rec = drop(
        &aircraft,
        &released(&aircraft, tail_down(), h),
        0.6,
        1e-4,
        0.01,
    );
    let (down, up) = (rec.contact_events[0], rec.contact_events[1]);
    assert_eq!(
        (down.kind, up.kind),
        (ContactEventKind::Touchdown, ContactEventKind::LiftOff)
    );
    let v0 = (2.0 * G * h).sqrt();
    let k = 4.0 * 375.0;
    let (w, delta) = ((k / MASS_KG).sqrt(), MASS_KG * G / k);
    let duration = (std::f64::consts::PI + 2.0 * (delta * w / v0).atan()) / w;
    assert!((up.vertical_speed_mps + v0).abs() < 1e-5, "{up:?} vs -{v0}");
    assert!(
        (down.vertical_speed_mps - v0).abs() < 1e-5,
        "{down:?} vs {v0}"
    );
    assert!(
        (up.time_s - down.time_s - duration).abs() < 1e-7,
        "{} vs {duration}",
        up.time_s - down.time_s
    );
    // Back up to 0.2 m and down again at 0.26 + 2 * 0.202 = 0.66 s, after the run's end.
    assert_eq!((rec.touchdowns().count(), rec.lift_offs().count()), (1, 1));
    assert!(up.to_string().starts_with("lift-off at"), "{up}");
}

/// The wrench at one state against the module's equations worked by hand: tip 2 of the
/// preset (r = [-0.17, 0, 0.1] m) at pitch exactly 90 deg, where C_nb takes body [x, y, z] to
/// NED [z, y, -x]; c.g. at 0.169 m, so the tip (0.17 m below it) is 1 mm in the ground and
/// the others (also 0.17 m below) too: each tip moves with v + w x r.
#[test]
fn analytic_contact_wrench_at_a_sliding_state() {
    let ground = GroundContact::thesis_tail_sitter();
    let (k, c, mu, vs) = (375.0, 13.1, 0.5, 0.1); // G2-G4
    let v_body = [-0.2, 0.3, 0.4]; // u (up), v (east), w (north), m/s
    let w_body = [0.0, 0.5, 0.2]; // p, q, r, rad/s
    let state = State {
        position_ned: Vec3::new(0.0, 0.0, -0.169),
        velocity_body: Vec3::new(v_body[0], v_body[1], v_body[2]),
        attitude: tail_down(),
        rates_body: Vec3::new(w_body[0], w_body[1], w_body[2]),
    };
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let mut force = [0.0; 3];
    let mut moment = [0.0; 3];
    for r in [
        [-0.17, 0.1, 0.0],
        [-0.17, 0.0, 0.1],
        [-0.17, -0.1, 0.0],
        [-0.17, 0.0, -0.1],
    ] {
        let wr = cross(w_body, r);
        let vb = [v_body[0] + wr[0], v_body[1] + wr[1], v_body[2] + wr[2]];
        let v_ned = [vb[2], vb[1], -vb[0]]; // body z -> north, y -> east, x -> up
        let depth = 0.001;
        let normal = k * depth + c * v_ned[2];
        assert!(normal > 0.0);
        let slide = mu * normal / (v_ned[0].powi(2) + v_ned[1].powi(2) + vs * vs).sqrt();
        let f_ned = [-slide * v_ned[0], -slide * v_ned[1], -normal];
        let f_body = [-f_ned[2], f_ned[1], f_ned[0]]; // NED [n, e, d] -> body [-d, e, n]
        let m = cross(r, f_body);
        for i in 0..3 {
            force[i] += f_body[i];
            moment[i] += m[i];
        }
    }
    let got = ground.wrench_at(&state);
    assert_eq!(got.points_in_contact, 4);
    for i in 0..3 {
        // Rounding of sums of terms of ~5 N (the quaternion's sqrt(1/2) puts 1e-16 into C_nb).
        assert!(
            (got.force_n.to_array()[i] - force[i]).abs() < 1e-12,
            "{got:?} vs {force:?}"
        );
        assert!(
            (got.moment_nm.to_array()[i] - moment[i]).abs() < 1e-12,
            "{got:?} vs {moment:?}"
        );
    }
    // The same through the aircraft: Outputs::contact, and u' carries F_x / m.
    let aircraft = inert(ground);
    let o = aircraft.outputs(0.0, &state, &Controls::default()).unwrap();
    assert_eq!(o.contact.points_in_contact, 4);
    assert!((o.contact.force_n - got.force_n).norm() < 1e-12, "{o:?}");
    assert!(
        (o.contact.moment_nm - got.moment_nm).norm() < 1e-12,
        "{o:?}"
    );
    // u' = F_x / m - g (gravity along -x, tail down) - (w x v)_x = -(q w - r v).
    let u_dot = o.accelerations[0];
    let w_cross_v = w_body[1] * v_body[2] - w_body[2] * v_body[1];
    assert!(
        (u_dot - (got.force_n.x() / MASS_KG - G - w_cross_v)).abs() < 1e-9,
        "{u_dot}"
    );
    // Rising out of the ground faster than k d / c = 375 * 0.001 / 13.1 = 0.029 m/s: the
    // damper would pull, the clamp holds the force at zero (N = max(0, k d + c d')).
    let rising = State {
        velocity_body: Vec3::new(0.05, 0.0, 0.0),
        rates_body: Vec3::zeros(),
        ..state
    };
    let w = ground.wrench_at(&rising);
    assert_eq!(w.points_in_contact, 4);
    assert!(
        w.force_n.norm() < 1e-12 && w.moment_nm.norm() < 1e-12,
        "{w:?}"
    );
    // Out of the ground, nothing.
    let high = State {
        position_ned: Vec3::new(0.0, 0.0, -0.171),
        ..state
    };
    assert_eq!(ground.wrench_at(&high).points_in_contact, 0);
    assert_eq!(ground.wrench_at(&high).force_n, Vec3::zeros());
}

/// In the air the contact changes nothing, bit for bit: 2 s of the thesis level trim at
/// 100 m with and without the preset contact give the same recording (the contact adds
/// exact zeros to the wrench), and no event.
#[test]
fn analytic_in_the_air_the_contact_changes_nothing() {
    let (state, controls) = level_trim_state(100.0);
    let plain = thesis_aircraft();
    let with = thesis_aircraft().with_ground_contact(GroundContact::thesis_tail_sitter());
    let o = SimOptions {
        duration_s: 2.0,
        ..Default::default()
    };
    let run = |a: &Aircraft<_, _, _>| {
        simulate(
            a,
            &state,
            &mut |_: f64, _: &State, _: &Outputs| ControlAction::Hold(controls),
            &o,
        )
        .unwrap()
    };
    let (a, b) = (run(&plain), run(&with));
    assert_eq!(a.samples, b.samples);
    assert_eq!(a.final_state, b.final_state);
    assert!(b.contact_events.is_empty() && b.contact_events_dropped == 0);
    assert!(with.without_ground_contact().ground_contact().is_none());
}

/// `SimOptions::ground_altitude_m` stops a run without a contact model (as before) and is
/// ignored with one: the ground is then part of the model. A drop with the stop set at
/// 0.5 m (above the c.g.'s rest altitude, 0.167 m) ends there without the contact at
/// sqrt(2 (h0 - 0.5) / g) (next control instant), and runs to the end time with it.
#[test]
fn analytic_contact_model_replaces_the_ground_stop() {
    let with = inert(GroundContact::thesis_tail_sitter());
    let start = released(&with, tail_down(), 0.5); // c.g. at 0.67 m
    let o = SimOptions {
        duration_s: 1.0,
        ground_altitude_m: Some(0.5),
        ..Default::default()
    };
    let hold = &mut |_: f64, _: &State, _: &Outputs| ControlAction::Hold(Controls::default());
    let rec = simulate(&with, &start, hold, &o).unwrap();
    assert_eq!(rec.stop, StopReason::Time);
    assert_eq!(rec.touchdowns().count(), 1);
    let plain = with.clone().without_ground_contact();
    let rec = simulate(&plain, &start, hold, &o).unwrap();
    assert_eq!(rec.stop, StopReason::GroundContact);
    let t = (2.0 * (start.altitude_m() - 0.5) / G).sqrt();
    assert!(
        rec.final_time_s >= t && rec.final_time_s < t + 0.0101,
        "{}",
        rec.final_time_s
    );
    assert!(rec.contact_events.is_empty());
    // A run that starts at rest in contact starts without an event and stays there.
    let resting = State {
        position_ned: Vec3::new(0.0, 0.0, -(0.17 - 0.003)),
        ..start
    };
    let rec = simulate(&with, &resting, hold, &o).unwrap();
    assert!(rec.contact_events.is_empty(), "{:?}", rec.contact_events);
}

/// Invalid contact data is a named error carrying the numbers, never a panic.
#[test]
fn bad_input_contact_data_is_a_named_error_with_the_numbers() {
    let ring = |p: [[f64; 3]; 3]| p.map(|q| Vec3::<Body>::new(q[0], q[1], q[2]));
    let good = ring([
        [-0.17, 0.1, 0.0],
        [-0.17, -0.05, 0.087],
        [-0.17, -0.05, -0.087],
    ]);
    let with = |f: fn(&mut ContactParameters)| {
        let mut p = THESIS_CONTACT;
        f(&mut p);
        GroundContact::new(&good, p, 0.0)
    };
    let param = |e: Result<GroundContact, DynamicsError>, name: &str, value: f64| match e {
        Err(DynamicsError::ContactParameter {
            name: n, value: v, ..
        }) => {
            assert_eq!(n, name);
            assert!(
                v == value || (v.is_nan() && value.is_nan()),
                "{v} vs {value}"
            );
            let text = DynamicsError::ContactParameter {
                name: n,
                value: v,
                valid: "",
            }
            .to_string();
            assert!(
                text.contains(name) && text.contains(&format!("{value:?}")),
                "{text}"
            );
        }
        other => panic!("{name}: {other:?}"),
    };
    param(with(|p| p.stiffness_npm = -375.0), "stiffness_npm", -375.0);
    param(with(|p| p.stiffness_npm = 0.0), "stiffness_npm", 0.0);
    param(
        with(|p| p.damping_nspm = f64::NAN),
        "damping_nspm",
        f64::NAN,
    );
    param(with(|p| p.damping_nspm = -1.0), "damping_nspm", -1.0);
    param(
        with(|p| p.friction_coefficient = -0.5),
        "friction_coefficient",
        -0.5,
    );
    param(
        with(|p| p.friction_velocity_mps = 0.0),
        "friction_velocity_mps",
        0.0,
    );
    param(
        GroundContact::new(&good, THESIS_CONTACT, f64::INFINITY),
        "ground_altitude_m",
        f64::INFINITY,
    );
    param(
        GroundContact::thesis_tail_sitter().with_ground_altitude(f64::NAN),
        "ground_altitude_m",
        f64::NAN,
    );
    // A NaN coordinate: the point's index and its coordinates.
    let mut bad = good;
    bad[2] = Vec3::new(-0.17, f64::NAN, 0.1);
    let e = GroundContact::new(&bad, THESIS_CONTACT, 0.0).unwrap_err();
    match e {
        DynamicsError::ContactPoint {
            index: 2,
            position_m,
        } => {
            assert_eq!(position_m[0], -0.17);
            assert!(position_m[1].is_nan());
            assert_eq!(position_m[2], 0.1);
        }
        ref other => panic!("{other:?}"),
    }
    assert!(
        e.to_string().contains("point 2") && e.to_string().contains("NaN"),
        "{e}"
    );
    let e = GroundContact::ring(4, f64::INFINITY, -0.17, THESIS_CONTACT, 0.0).unwrap_err();
    assert!(
        matches!(e, DynamicsError::ContactPoint { index: 0, .. }),
        "{e:?}"
    );
    // No points, too many.
    for count in [0, MAX_CONTACT_POINTS + 1] {
        let points = vec![Vec3::<Body>::new(-0.17, 0.0, 0.0); count];
        for e in [
            GroundContact::new(&points, THESIS_CONTACT, 0.0).unwrap_err(),
            GroundContact::ring(count, 0.1, -0.17, THESIS_CONTACT, 0.0).unwrap_err(),
        ] {
            assert_eq!(
                e,
                DynamicsError::ContactPointCount {
                    count,
                    max: MAX_CONTACT_POINTS
                }
            );
            assert!(e.to_string().contains(&format!("got {count}")), "{e}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Energy (kinetic + potential + the springs') never increases over a physics step of a
    /// drop with no aerodynamics and the motor off: the contact's dissipation is
    /// `c d'^2 + mu N |v_t|^2 / sqrt(|v_t|^2 + v_s^2) >= 0` (module docs of `contact`).
    /// Releases from up to 0.5 m at pitch 75-90 deg, any roll within 10 deg and yaw, drifting
    /// and turning (0.5 m/s, 0.5 rad/s). Tolerance 1e-9 J a step (1e-9 of the 0.76 J at rest):
    /// RK4 damps an oscillator (|R(i w h)| = 1 - (w h)^6 / 144 at w h = 0.057 for the
    /// contact's 57 rad/s at 1 ms), and the touchdown's and the clamp's kinks inside a step
    /// leave rounding (measured below 2e-12 J); a damping or friction of the wrong sign would
    /// give 1e-4 to 0.1 J a step.
    #[test]
    fn prop_energy_never_increases_on_the_ground(
        h in 0.0..0.5f64, pitch in 75.0..90.0f64, roll in -10.0..10.0f64, yaw in -180.0..180.0f64,
        v in prop::array::uniform3(-0.5..0.5f64), w in prop::array::uniform3(-0.5..0.5f64),
    ) {
        let aircraft = inert(GroundContact::thesis_tail_sitter());
        let attitude = Rot::from_euler(Euler321 {
            roll_rad: roll.to_radians(),
            pitch_rad: pitch.to_radians(),
            yaw_rad: yaw.to_radians(),
        });
        let mut start = released(&aircraft, attitude, h);
        start.velocity_body = Vec3::new(v[0], v[1], v[2]);
        start.rates_body = Vec3::new(w[0], w[1], w[2]);
        let rec = drop(&aircraft, &start, 1.5, 0.001, 0.001);
        prop_assert!(!rec.contact_events.is_empty());
        let mut last = energy(&aircraft, &start);
        for s in &rec.samples {
            let e = energy(&aircraft, &s.state);
            prop_assert!(e <= last + 1e-9, "t {}: {} -> {} J", s.t_s, last, e);
            last = e;
        }
        prop_assert!(last < energy(&aircraft, &start));
    }
}
