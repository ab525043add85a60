//! The components beyond the thesis: the motor-torque cross-feed, the scheduler's outer-loop
//! hook, and course hold with track guidance closed around a kinematic model in a crosswind.

use mav_control::{
    Autopilot, ControlError, Controls, CourseHold, FlightMode, LoopSet, Measurements, References,
    SampleTime, Scheduler, Surfaces, Track, TrackGuidance, TrackGuidanceOptions,
};
use proptest::prelude::*;

// thesis Table 3.1, level flight.
const LEVEL: Controls = Controls {
    thrust_n: 2.1941,
    surfaces: Surfaces {
        delta_ht_rad: -0.052,
        delta_vt_rad: 0.0,
        delta_s_rad: 0.0904,
    },
};

fn dt() -> SampleTime {
    SampleTime::from_hz(100.0).unwrap()
}

/// The cross-feed adds k (T - T_trim) to delta_S, exactly, on top of the bank loop.
#[test]
fn analytic_thrust_to_stator_cross_feed() {
    let active = LoopSet {
        airspeed: true,
        ..LoopSet::NONE
    };
    let mut ap = Autopilot::thesis(LEVEL, active).unwrap();
    ap.set_thrust_to_stator(0.026).unwrap();
    assert_eq!(ap.thrust_to_stator(), 0.026);
    let r = References {
        airspeed_mps: 15.0,
        ..Default::default()
    };
    let y = Measurements {
        airspeed_mps: 14.0,
        ..Default::default()
    };
    let c = ap.update(dt(), &r, &y);
    let extra = c.thrust_n - LEVEL.thrust_n;
    assert!(extra > 0.0);
    let want = LEVEL.surfaces.delta_s_rad + 0.026 * extra;
    assert!((c.surfaces.delta_s_rad - want).abs() < 1e-15);
    // Bad gain: an error carrying the value, nothing changed.
    let e = ap.set_thrust_to_stator(f64::NAN).unwrap_err();
    assert!(matches!(e, ControlError::NonFinite { value, .. } if value.is_nan()));
    assert_eq!(ap.thrust_to_stator(), 0.026);
}

/// `update_with` hands the references to the caller after the ramp and uses what it returns.
#[test]
fn analytic_update_with_overrides_the_reference() {
    let hold = LoopSet {
        heading: true,
        ..LoopSet::NONE
    };
    let modes = vec![FlightMode::new(0u8, LEVEL).with_loops(hold)];
    let mut a = Scheduler::new(Autopilot::thesis(LEVEL, hold).unwrap(), &modes, 0).unwrap();
    let mut b = Scheduler::new(Autopilot::thesis(LEVEL, hold).unwrap(), &modes, 0).unwrap();
    let y = Measurements::default();
    let sa = a.update_with(dt(), &y, |m, r| {
        assert_eq!(m.id, 0);
        assert!(m.loops.heading);
        r.heading_rad = 0.3;
    });
    // The same as a mode whose reference is 0.3.
    let modes = vec![
        FlightMode::new(0u8, LEVEL)
            .with_loops(hold)
            .with_references(References {
                heading_rad: 0.3,
                ..Default::default()
            }),
    ];
    let mut c = Scheduler::new(Autopilot::thesis(LEVEL, hold).unwrap(), &modes, 0).unwrap();
    let sc = c.update(dt(), &y);
    assert_eq!(sa.commands, sc.commands);
    assert_eq!(sa.references.heading_rad, 0.3);
    // Without the hook: the mode's own reference.
    assert_eq!(b.update(dt(), &y).references.heading_rad, 0.0);
}

/// Kinematic check of course hold + track guidance: a vehicle that flies its heading at
/// airspeed V with a first-order heading response (tau 1 s) in a crosswind. Heading hold
/// drifts at the wind speed; course hold with track guidance converges to the track.
fn fly_kinematic(
    wind_east: f64,
    heading_hold: bool,
    guide: TrackGuidance,
    seconds: f64,
) -> (f64, f64) {
    let (v, tau) = (15.0, 1.0);
    let track = Track::new(0.0, 0.0, 0.0).unwrap();
    let mut hold = CourseHold::default();
    let (mut n, mut e, mut psi) = (0.0, 0.0, 0.0f64);
    let h = dt().seconds();
    let mut worst: f64 = 0.0;
    for _ in 0..(seconds / h) as usize {
        let (vn, ve) = (v * psi.cos(), v * psi.sin() + wind_east);
        let course = ve.atan2(vn);
        let psi_ref = if heading_hold {
            0.0
        } else {
            let chi = guide.course_command(&track, n, e);
            hold.heading_reference(dt(), chi, psi, course)
        };
        psi += h / tau * mav_control::wrap_angle(psi_ref - psi);
        n += h * vn;
        e += h * ve;
        worst = worst.max(track.cross_track_m(n, e).abs());
    }
    (track.cross_track_m(n, e), worst)
}

#[test]
fn analytic_heading_hold_drifts_with_the_crosswind() {
    let (d, _) = fly_kinematic(3.5, true, TrackGuidance::default(), 100.0);
    assert!((d - 350.0).abs() < 1e-6, "{d}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Any crosswind up to 5 m/s, lookahead 100-800 m: the track error decays (below 2 % of
    /// the worst excursion after 10 lookahead times) and the worst excursion stays below
    /// the wind's drift over one filter time constant plus one lookahead time.
    #[test]
    fn prop_track_guidance_converges(w in -5.0..5.0f64, l in 100.0..800.0f64) {
        let g = TrackGuidance::new(TrackGuidanceOptions { lookahead_m: l, max_intercept_rad: 0.5 }).unwrap();
        let t = 10.0 * l / 15.0;
        let (d, worst) = fly_kinematic(w, false, g, t);
        prop_assert!(d.abs() <= 0.02 * worst + 1e-3, "end {} worst {}", d, worst);
        prop_assert!(worst <= w.abs() * (5.0 + l / 15.0), "worst {} for w {}", worst, w);
    }
}
