//! Hover on the 6-DOF model (docs/vtol.md): the tilt-safe attitude controller of mav-control
//! holding the hover trim of mav-trim, on the wide-stator design variant of the vertical
//! mission (the preset's stators cannot hold the motor torque: stators widened to ±1.0 rad,
//! 8 N of thrust; docs/vtol.md, "The design variants it flies").

use mav::control::{AttitudeController, AttitudeGains, Limits};
use mav::dynamics::environment::{Calm, ConstantDensity};
use mav::dynamics::simulation::{ControlAction, SimOptions, StopReason, simulate};
use mav::dynamics::{Aircraft, Controls, State};
use mav::frames::{Body, Ned, Rot};
use mav::trim::{Hover, TransitionOptions, trim_hover};
use nalgebra::{UnitQuaternion, Vector3};

/// The wide-stator variant's limits: stators ±1.0 rad (the CFD stator data stop at 10 deg and
/// are extrapolated linearly, docs/vtol.md A7), thrust to 8 N.
fn variant() -> TransitionOptions {
    mav::sim::vtol::wide_stator_limits()
}

/// The hover controller of these flights, on the design variant's hover trim at `altitude_m`:
/// the tilt-safe attitude controller (rate loop 20 1/s, attitude 5 1/s, 1 rad/s) with the
/// control powers of the trim, and thrust from the trim's plus a climb-rate loop (2 1/s on
/// height, 2 1/s on rate) along the body's x, which a tilt turns away from the vertical.
struct HoverControl {
    hover: mav::trim::SteadyTrim,
    attitude: AttitudeController,
    power: [f64; 3],
    limits: [Limits; 3],
    mass_kg: f64,
    thrust_max_n: f64,
}

impl HoverControl {
    fn new<A, W, E>(ac: &Aircraft<A, W, E>, hover: mav::trim::SteadyTrim) -> Self
    where
        A: mav::aero::AeroModel,
        W: mav::dynamics::environment::WindField,
        E: mav::dynamics::environment::Atmosphere,
    {
        let i = ac.mass().inertia();
        let j = [i.ixx(), i.iyy(), i.izz()];
        let o = variant();
        let tc = hover.controls;
        let lim = |trim: f64, [lo, hi]: [f64; 2]| Limits::new(lo - trim, hi - trim).unwrap();
        Self {
            hover,
            attitude: AttitudeController::new(AttitudeGains::uniform(20.0, 4.0, 1.0).unwrap(), j)
                .unwrap(),
            power: mav::sim::vtol::control_power(ac, &hover.state, &tc).unwrap(),
            limits: [
                lim(tc.surfaces.delta_s_rad, o.limits.delta_s_rad),
                lim(tc.surfaces.delta_ht_rad, [-0.349, 0.349]),
                lim(tc.surfaces.delta_vt_rad, [-0.349, 0.349]),
            ],
            mass_kg: ac.mass().mass_kg(),
            thrust_max_n: o.limits.thrust_n[1],
        }
    }

    /// The commands at `s` for the attitude `reference`, the height `h_ref_m` and the climb
    /// rate `climb_ref_mps`.
    fn controls(
        &self,
        s: &State,
        reference: &Rot<Body, Ned>,
        h_ref_m: f64,
        climb_ref_mps: f64,
    ) -> Controls {
        let w = s.rates_body;
        let moment = self
            .attitude
            .moment(&s.attitude, reference, [w.x(), w.y(), w.z()]);
        let d = AttitudeController::surfaces(moment, self.power, self.limits).unwrap();
        let tc = self.hover.controls;
        let up_share = (-(s.attitude.dcm()[(2, 0)])).max(0.3);
        let a_up =
            2.0 * (h_ref_m - s.altitude_m()) + 2.0 * (climb_ref_mps + s.velocity_ned().down());
        let thrust = ((tc.thrust_n + self.mass_kg * a_up) / up_share).clamp(0.0, self.thrust_max_n);
        Controls {
            thrust_n: thrust,
            surfaces: mav::frames::Surfaces {
                delta_s_rad: tc.surfaces.delta_s_rad + d.delta_s_rad,
                delta_ht_rad: tc.surfaces.delta_ht_rad + d.delta_ht_rad,
                delta_vt_rad: tc.surfaces.delta_vt_rad + d.delta_vt_rad,
            },
        }
    }
}

/// What a hover flight did from `from_s` on.
struct Hovered {
    /// Largest angle from the hover trim's attitude, rad.
    angle_rad: f64,
    /// Largest |h − h0|, m.
    altitude_m: f64,
    /// Largest horizontal distance from the start, m.
    position_m: f64,
    /// Largest |delta_S| of the whole flight, rad.
    stator_rad: f64,
    /// Where it ended, north and east of the start, m.
    end_ne_m: [f64; 2],
}

/// 20 s of hover on the design variant from the hover trim at 10 m tilted 0.2 rad about an
/// axis between body y and z (the nose off the vertical, whatever Euler angles would call
/// it): the attitude controller on the trim attitude, or with `hold` on the attitude a hover
/// position hold asks for, and a climb-rate loop on thrust.
fn fly_hover(hold: Option<mav::control::HoverHold>, from_s: f64) -> Hovered {
    let v = mav::aero::thesis::thesis_mav();
    let ac = Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL);
    let g = ac.gravity_mps2();
    let hover = trim_hover(
        &ac,
        &Hover {
            altitude_m: 10.0,
            heading_rad: 0.0,
        },
        &variant(),
    )
    .unwrap();
    let control = HoverControl::new(&ac, hover);
    let trim_attitude: Rot<Body, Ned> = hover.state.attitude;
    let mut start = hover.state;
    let tilt = UnitQuaternion::from_axis_angle(
        &nalgebra::Unit::new_normalize(Vector3::new(0.0, 1.0, 1.0)),
        0.2,
    );
    start.attitude = Rot::from_quaternion(*hover.state.attitude.quaternion() * tilt);
    let h0 = start.altitude_m();
    let p0 = start.position_ned;
    let mut stator_rad = 0.0f64;
    let mut controller = |_t: f64, s: &State, _o: &mav::dynamics::Outputs| {
        let vel = s.velocity_ned();
        let reference = match &hold {
            Some(h) => {
                let e = [
                    p0.north() - s.position_ned.north(),
                    p0.east() - s.position_ned.east(),
                ];
                h.reference(&trim_attitude, e, [vel.north(), vel.east()], g)
                    .0
            }
            None => trim_attitude,
        };
        let c = control.controls(s, &reference, h0, 0.0);
        stator_rad = stator_rad.max(c.surfaces.delta_s_rad.abs());
        ControlAction::Hold(c)
    };
    let rec = simulate(
        &ac,
        &start,
        &mut controller,
        &SimOptions {
            duration_s: 20.0,
            physics_dt_s: 0.002,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(rec.stop, StopReason::Time);
    let mut out = Hovered {
        angle_rad: 0.0,
        altitude_m: 0.0,
        position_m: 0.0,
        stator_rad: 0.0,
        end_ne_m: [0.0; 2],
    };
    for x in rec.samples.iter().filter(|x| x.t_s >= from_s) {
        let p = x.state.position_ned;
        out.angle_rad = out.angle_rad.max(
            x.state
                .attitude
                .quaternion()
                .angle_to(trim_attitude.quaternion()),
        );
        out.altitude_m = out.altitude_m.max((x.state.altitude_m() - h0).abs());
        out.position_m = out
            .position_m
            .max((p.north() - p0.north()).hypot(p.east() - p0.east()));
        out.end_ne_m = [p.north() - p0.north(), p.east() - p0.east()];
    }
    out.stator_rad = stator_rad;
    out
}

/// Requirement (docs/vtol.md, "Attitude control at any attitude"): from the hover trim tilted
/// 0.2 rad, the attitude controller with a climb-rate loop on thrust brings the vehicle back
/// upright: within 0.01 rad of the trim attitude from 5 s to the end of 20 s, the altitude
/// within 0.3 m of its start, never the stators beyond their ±1.0 rad. Without a position
/// loop it drifts on the velocity the tilt gave it.
#[test]
fn req_hover_attitude_hold_on_the_design_variant() {
    let f = fly_hover(None, 5.0);
    eprintln!(
        "hover from a 0.2 rad tilt: attitude within {:.5} rad, altitude within {:.4} m after 5 s; largest |delta_S| {:.3} rad; drifted {:.1} m north, {:.1} m east in 20 s (no position hold)",
        f.angle_rad, f.altitude_m, f.stator_rad, f.end_ne_m[0], f.end_ne_m[1]
    );
    assert!(f.angle_rad < 0.01, "{} rad", f.angle_rad);
    assert!(f.altitude_m < 0.3, "{} m", f.altitude_m);
    assert!(f.stator_rad <= variant().limits.delta_s_rad[1] + 1e-12);
}

/// Requirement (docs/vtol.md; the vertical mission's "hover holds position within 0.5 m and
/// altitude within 0.3 m"): with the hover position hold (`HoverHold::second_order(0.8, 0.9,
/// 0.3)`: 0.8 rad/s, six times slower than the attitude loop) the same tilted start never
/// leaves 0.5 m around where it began, nor 0.3 m of its altitude, and is back within 5 cm
/// from 10 s on; the stators within their travel.
#[test]
fn req_hover_position_hold_on_the_design_variant() {
    let hold = mav::control::HoverHold::second_order(0.8, 0.9, 0.3).unwrap();
    let whole = fly_hover(Some(hold), 0.0);
    let settled = fly_hover(Some(hold), 10.0);
    eprintln!(
        "hover with position hold from a 0.2 rad tilt: within {:.3} m of the start and {:.4} m of its altitude over the flight, {:.4} m after 10 s; largest |delta_S| {:.3} rad",
        whole.position_m, whole.altitude_m, settled.position_m, whole.stator_rad
    );
    assert!(whole.position_m < 0.5, "{} m", whole.position_m);
    assert!(whole.altitude_m < 0.3, "{} m", whole.altitude_m);
    assert!(settled.position_m < 0.05, "{} m", settled.position_m);
    assert!(whole.stator_rad <= variant().limits.delta_s_rad[1] + 1e-12);
}

/// The hover is judged from this long after the climb reaches 10 m, s: the end of the 1 m/s
/// climb overshoots by 0.28 m at most, 2 s after it (a second-order altitude loop, 2 and
/// 2 1/s, leaving a ramp).
const HOVER_SETTLE_S: f64 = 3.0;

/// Requirement (docs/vtol.md, the vertical part of the mission): on the design variant, from
/// rest on its tail on the ground (`GroundContact::thesis_tail_sitter`), motor off for 1 s,
/// then a climb at 1 m/s to 10 m, 10 s of hover, a descent at 0.4 m/s and the motor off at
/// touchdown: one lift-off, one touchdown, no bounce; the hover within 0.3 m of 10 m and
/// 0.5 m of the take-off point; the touchdown at most 0.5 m/s down and within 1 m of the
/// take-off point.
#[test]
fn req_vertical_take_off_hover_and_landing_on_the_design_variant() {
    use mav::dynamics::GroundContact;
    let v = mav::aero::thesis::thesis_mav();
    let m = v.mass.mass_kg();
    let air = Aircraft::new(v.aero.clone(), v.mass, Calm, ConstantDensity::SEA_LEVEL);
    let g = air.gravity_mps2();
    let hover = trim_hover(
        &air,
        &Hover {
            altitude_m: 10.0,
            heading_rad: 0.0,
        },
        &variant(),
    )
    .unwrap();
    let ground = GroundContact::thesis_tail_sitter();
    let ac =
        Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL).with_ground_contact(ground);
    let trim_attitude: Rot<Body, Ned> = hover.state.attitude;
    let control = HoverControl::new(&air, hover);
    let hold = mav::control::HoverHold::second_order(0.8, 0.9, 0.3).unwrap();
    let tc = hover.controls;
    // at rest on the points: the c.g. their 0.17 m above the ground less the static deflection
    let mut start = hover.state;
    let low = ground.lowest_point(&start);
    let sink = ground.static_deflection_m(m, g);
    start.position_ned =
        mav::frames::Vec3::new(0.0, 0.0, start.position_ned.down() + low.height_m + sink);
    let h_ground = start.altitude_m();
    let (t_up, rate_up, top, t_hover, rate_down) = (1.0, 1.0, 10.0, 10.0, 0.4);
    let t_top = t_up + (top - h_ground) / rate_up;
    let t_down = t_top + t_hover;
    let reference = |t: f64| -> (f64, f64) {
        if t < t_up {
            (h_ground, 0.0)
        } else if t < t_top {
            (h_ground + rate_up * (t - t_up), rate_up)
        } else if t < t_down {
            (top, 0.0)
        } else {
            // down past the ground: the touchdown ends the descent
            (
                (top - rate_down * (t - t_down)).max(h_ground - 1.0),
                -rate_down,
            )
        }
    };
    let p0 = start.position_ned;
    let mut landed = false;
    let mut controller = |t: f64, s: &State, _o: &mav::dynamics::Outputs| {
        let on_ground = ground.lowest_point(s).height_m <= 0.0;
        if t >= t_down && on_ground {
            landed = true;
        }
        if t < t_up || landed {
            return ControlAction::Hold(Controls {
                thrust_n: 0.0,
                surfaces: tc.surfaces,
            });
        }
        let vel = s.velocity_ned();
        let e = [
            p0.north() - s.position_ned.north(),
            p0.east() - s.position_ned.east(),
        ];
        let r = hold
            .reference(&trim_attitude, e, [vel.north(), vel.east()], g)
            .0;
        let (h_ref, hdot_ref) = reference(t);
        ControlAction::Hold(control.controls(s, &r, h_ref, hdot_ref))
    };
    let rec = simulate(
        &ac,
        &start,
        &mut controller,
        &SimOptions {
            duration_s: t_down + (top - h_ground) / rate_down + 5.0,
            physics_dt_s: 0.002,
            ..Default::default()
        },
    )
    .unwrap();
    let lift_offs: Vec<_> = rec.lift_offs().collect();
    let touchdowns: Vec<_> = rec.touchdowns().collect();
    for e in &rec.contact_events {
        eprintln!("{e}");
    }
    assert_eq!(lift_offs.len(), 1, "{:?}", rec.contact_events);
    assert_eq!(touchdowns.len(), 1, "{:?}", rec.contact_events);
    assert!(lift_offs[0].time_s > t_up);
    let td = touchdowns[0];
    let at_td = rec
        .samples
        .iter()
        .find(|x| x.t_s >= td.time_s)
        .expect("a sample after the touchdown");
    let miss = (at_td.state.position_ned.north() - p0.north())
        .hypot(at_td.state.position_ned.east() - p0.east());
    let (mut alt, mut pos) = (0.0f64, 0.0f64);
    for x in rec
        .samples
        .iter()
        .filter(|x| x.t_s >= t_top + HOVER_SETTLE_S && x.t_s < t_down)
    {
        alt = alt.max((x.state.altitude_m() - top).abs());
        let p = x.state.position_ned;
        pos = pos.max((p.north() - p0.north()).hypot(p.east() - p0.east()));
    }
    // the descent weakens the exit flow: the torque balance needs 0.7913 / 0.937 = 0.844 rad
    // at 0.4 m/s (docs/vtol.md, "The design variants it flies"); on ±0.8 rad stators this
    // flight saturated them for the whole descent and spun up to 88 rad/s
    let travel = variant().limits.delta_s_rad[1];
    let descent = rec
        .samples
        .iter()
        .filter(|x| x.t_s >= t_down && x.t_s < td.time_s);
    let (mut saturated_s, mut spin) = (0.0, 0.0f64);
    for x in descent {
        if x.controls.surfaces.delta_s_rad >= travel - 1e-9 {
            saturated_s += 0.01;
        }
        spin = spin.max(x.state.rates_body.x().abs());
    }
    eprintln!(
        "vertical mission: lift-off at {:.2} s, hover within {alt:.3} m of 10 m and {pos:.3} m of the take-off point, touchdown at {:.2} s at {:.3} m/s, {miss:.3} m from the take-off point; in the descent the stators at their {travel} rad for {saturated_s:.1} s, the spin at most {spin:.3} rad/s",
        lift_offs[0].time_s, td.time_s, td.vertical_speed_mps
    );
    assert!(alt < 0.3, "{alt} m");
    assert!(pos < 0.5, "{pos} m");
    assert!(td.vertical_speed_mps.abs() <= 0.5, "{td}");
    assert!(miss < 1.0, "{miss} m");
    // the spin about the fan's axis held: within 0.1 rad/s (the attitude loop's rate limit is
    // 1 rad/s; a saturated stator lets it grow by tens of rad/s, docs/vtol.md)
    assert!(spin < 0.1, "{spin} rad/s");
    assert!(saturated_s < 0.5, "{saturated_s} s");
}
