//! The physics rate of the flight examples: the combined profile (thesis ch.4 §8.4) flown with
//! RK4 physics at 1 kHz and at the 100 Hz control rate gives the same trajectory within 1 cm
//! (the project's accuracy goal for the physics rate, docs/performance.md), so the examples and the bench integrate at 100 Hz. The controller runs at
//! 100 Hz with a zero-order hold in both runs, so the samples line up one for one.

use mav::dynamics::frames::Vec3;
use mav::dynamics::simulation::SimOptions;
use mav::sim::flights::{
    Flight, ProfileMode, combined_schedule, fly, profile_trims, thesis_aircraft,
};

fn profile(physics_dt_s: f64) -> Flight<ProfileMode> {
    let aircraft = thesis_aircraft();
    let trims = profile_trims(&aircraft, 100.0).unwrap();
    let mut start = trims.climb.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let options = SimOptions {
        duration_s: 400.0,
        physics_dt_s,
        ..Default::default()
    };
    fly(
        &aircraft,
        &start,
        combined_schedule(&trims, 150.0, 30.0, 60.0),
        ProfileMode::Climb,
        Some(ProfileMode::Done),
        &options,
    )
    .unwrap()
}

#[test]
fn req_physics_at_100_hz_matches_1_khz_within_1_cm() {
    let fine = profile(0.001);
    let coarse = profile(0.01);
    let (a, b) = (&fine.recording.samples, &coarse.recording.samples);
    assert_eq!(a.len(), b.len(), "the runs end at different control ticks");
    assert_eq!(fine.modes, coarse.modes, "the mode sequences differ");
    let mut worst = (0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        assert!((x.t_s - y.t_s).abs() < 1e-9);
        let d = (x.state.position_ned.vector() - y.state.position_ned.vector()).norm();
        if d > worst.0 {
            worst = (d, x.t_s);
        }
    }
    assert!(
        worst.0 < 0.01,
        "100 Hz and 1 kHz physics differ by {:.3e} m at t = {:.2} s",
        worst.0,
        worst.1
    );
    // The profile is long enough to matter: about 150 s of flight and 2 km of track.
    let last = a.last().unwrap();
    assert!(last.t_s > 120.0, "profile ended at {} s", last.t_s);
}
