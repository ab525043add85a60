//! Integration tests of the thesis flights (ch.4 §8) on the nonlinear 6-DOF model: they
//! assert, not just run. Thesis claims: Figs 4.22-4.26 and sec.8.3-8.4 (75 m, 0.185 rad/s,
//! 34 s a circle; the combined profile climbs, cruises, turns back).

use mav::control::{ExitCondition, FlightMode, LoopSet, References};
use mav::dynamics::frames::Vec3;
use mav::dynamics::simulation::SimOptions;
use mav::sim::flights::{ProfileMode, combined_schedule, fly, profile_trims, thesis_aircraft};

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

/// Combined profile: completes every mode; heading reversed within 10 deg from the entry of
/// the return leg (0.5 deg 10 s later); altitude within 1 m of the commanded value in each
/// cruise segment from its entry on.
#[test]
fn req_combined_profile_completes_and_holds() {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let mut start = trims.climb.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let options = SimOptions {
        duration_s: 400.0,
        ..Default::default()
    };
    let f = fly(
        &ac,
        &start,
        combined_schedule(&trims, 150.0, 30.0, 60.0),
        ProfileMode::Climb,
        Some(ProfileMode::Done),
        &options,
    )
    .unwrap();
    let rec = &f.recording;
    for m in [
        ProfileMode::Climb,
        ProfileMode::Cruise,
        ProfileMode::Turn,
        ProfileMode::Return,
    ] {
        assert!(f.modes.contains(&m), "mode {m:?} never flown");
    }
    assert_eq!(
        rec.stop,
        mav::dynamics::simulation::StopReason::ControlLaw,
        "profile did not finish"
    );
    let entered = |m: ProfileMode| rec.samples[f.modes.iter().position(|x| *x == m).unwrap()].t_s;
    let seg_max = |seg: ProfileMode, from_s: f64, v: &dyn Fn(&mav::dynamics::State) -> f64| {
        rec.samples
            .iter()
            .zip(&f.modes)
            .filter(|(s, m)| **m == seg && s.t_s >= from_s)
            .map(|(s, _)| v(&s.state))
            .fold(0.0, f64::max)
    };
    // Altitude: within 1 m of 150 m from the entry of each cruise leg on (no transient
    // allowance needed: 0.47 m at most in the cruise, 0.15 m on the return).
    for seg in [ProfileMode::Cruise, ProfileMode::Return] {
        let err = seg_max(seg, entered(seg), &|x| (x.altitude_m() - 150.0).abs());
        eprintln!("{seg:?}: max |h - 150| from entry {err} m");
        assert!(err < 1.0, "{seg:?}: max |h - 150| {err} m");
    }
    // Heading: the turn hands over at 180 - 5.73 deg (TurnedThrough pi - 0.1 rad; 174.35 deg
    // at the return-leg entry), so within 10 deg of the reversal from the entry on, and
    // within 0.5 deg 10 s later.
    let t_ret = entered(ProfileMode::Return);
    let head = |from: f64| {
        seg_max(ProfileMode::Return, t_ret + from, &|x| {
            wrap(x.euler().yaw_rad - std::f64::consts::PI)
                .abs()
                .to_degrees()
        })
    };
    eprintln!(
        "return: heading error from entry {} deg, after 10 s {} deg",
        head(0.0),
        head(10.0)
    );
    assert!(head(0.0) < 10.0, "heading error {} deg", head(0.0));
    assert!(
        head(10.0) < 0.5,
        "heading error {} deg after 10 s",
        head(10.0)
    );
    // The climb reaches 150 m at about 1 m/s: 50 s (+-3 s for the ramp and capture).
    let climb_time = entered(ProfileMode::Cruise);
    assert!((climb_time - 50.0).abs() < 3.0, "climb took {climb_time} s");
}

/// Turn without wind (thesis sec.8.3, Fig 4.22: 75 m, 0.185 rad/s, 34 s a circle): radius
/// 75 m within 5 %, turn rate within 0.175-0.21 rad/s, successive circles within 2 m.
#[test]
fn val_thesis_fig_4_22_turning_flight_three_circles() {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let t = &trims.turn;
    let inputs = t.controls;
    let modes = vec![
        FlightMode::new(0u8, inputs)
            .with_loops(LoopSet {
                altitude: true,
                bank: true,
                ..LoopSet::NONE
            })
            .with_references(References {
                altitude_m: 100.0,
                bank_rad: t.bank_rad,
                ..Default::default()
            })
            .then(
                ExitCondition::TurnedThrough {
                    angle_rad: 6.0 * std::f64::consts::PI,
                },
                1u8,
            ),
        FlightMode::new(1u8, inputs),
    ];
    let options = SimOptions {
        duration_s: 200.0,
        ..Default::default()
    };
    let f = fly(&ac, &t.state, modes, 0u8, Some(1u8), &options).unwrap();
    let s = &f.recording.samples;
    let period = s.last().unwrap().t_s / 3.0;
    let rate = 2.0 * std::f64::consts::PI / period;
    assert!((0.175..=0.21).contains(&rate), "turn rate {rate}");
    // Centre: the mean position over the three whole circles; radius: mean distance to it.
    let n = s.len() as f64;
    let (cn, ce) = s.iter().fold((0.0, 0.0), |a, x| {
        (
            a.0 + x.state.position_ned.north() / n,
            a.1 + x.state.position_ned.east() / n,
        )
    });
    let r = s
        .iter()
        .map(|x| (x.state.position_ned.north() - cn).hypot(x.state.position_ned.east() - ce))
        .sum::<f64>()
        / n;
    assert!((r / 75.0 - 1.0).abs() < 0.05, "radius {r}");
    // Successive circles: the position one period later is within 2 m.
    let k = (period / 0.01).round() as usize;
    for i in (0..s.len() - k).step_by(50) {
        let (a, b) = (&s[i].state.position_ned, &s[i + k].state.position_ned);
        let d = (a.north() - b.north()).hypot(a.east() - b.east());
        assert!(d < 2.0, "circles differ by {d} m at t {}", s[i].t_s);
    }
    println!("turn: radius {r:.2} m, rate {rate:.4} rad/s, period {period:.2} s");
}
