//! The control beyond the thesis (docs/flights.md, "Control beyond the thesis"): the
//! total-energy control with envelope protection against the separate altitude (tail) and
//! airspeed (thrust) loops, on the wind steps that separate them, and on the Monte Carlo runs
//! the separate loops lose.

use mav::control::LoopSet;
use mav::dynamics::Aircraft;
use mav::dynamics::environment::WindStep;
use mav::dynamics::frames::Vec3;
use mav::dynamics::simulation::{SimOptions, StopReason};
use mav::sim::flights::*;

/// Largest |h − h_ref| and |V − 15 m/s| from `from_s` on, m and m/s.
fn excursions<M>(f: &Flight<M>, from_s: f64) -> (f64, f64) {
    let s = &f.recording.samples;
    let mut worst = (0.0f64, 0.0f64);
    for (x, r) in s.iter().zip(&f.references).filter(|(x, _)| x.t_s >= from_s) {
        worst.0 = worst.0.max((x.state.altitude_m() - r.altitude_m).abs());
        worst.1 = worst.1.max((x.air.airspeed_mps - 15.0).abs());
    }
    worst
}

fn options(duration_s: f64) -> SimOptions {
    SimOptions {
        duration_s,
        ..Default::default()
    }
}

fn laws() -> [(&'static str, Laws); 2] {
    let w = weight_n(&mav::aero::thesis::thesis_mav());
    [
        ("separate loops", Laws::beyond_thesis()),
        ("energy control", Laws::energy(w)),
    ]
}

/// A 3 m/s downdraft steps in 10 s into the 1 m/s climb 100 -> 150 m (the climb of thesis
/// sec.8.2 from the level trim): the case in which the separate loops stall in the Monte
/// Carlo (the tail pitches up for height before the thrust has replaced the speed).
fn downdraft_in_the_climb(laws: &Laws) -> Flight<ClimbMode> {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let level_s = 5.0;
    let step = WindStep::new(level_s + 10.0, Vec3::new(0.0, 0.0, 3.0)).unwrap();
    let acw = Aircraft::new(
        mav::aero::thesis::thesis_mav().aero,
        mav::aero::thesis::thesis_mav().mass,
        step,
        mav::dynamics::environment::ConstantDensity::SEA_LEVEL,
    );
    let mut start = trims.level.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    fly_with(
        &acw,
        &start,
        climb_schedule(&trims, 100.0, 150.0, 1.0, level_s),
        ClimbMode::Level,
        None,
        &options(level_s + 50.0 + 30.0),
        laws,
    )
    .unwrap()
}

/// A 4 m/s updraft steps in at 10 s into the level cruise at 100 m (altitude, heading and
/// bank held).
fn updraft_in_the_cruise(laws: &Laws) -> Flight<HoldMode> {
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let step = WindStep::new(10.0, Vec3::new(0.0, 0.0, -4.0)).unwrap();
    let acw = ac.with_wind(step);
    let mut start = trims.level.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let loops = LoopSet {
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    fly_with(
        &acw,
        &start,
        hold_schedule(&trims.level, 100.0, loops, None),
        HoldMode::Hold,
        None,
        &options(70.0),
        laws,
    )
    .unwrap()
}

/// Requirement (docs/flights.md, "Control beyond the thesis"): on both wind steps the energy
/// control keeps the altitude error and the airspeed excursion smaller than the separate
/// loops, and both fly on to the end; the figures are printed side by side.
#[test]
fn req_energy_control_beats_the_separate_loops_on_wind_steps() {
    let mut rows = Vec::new();
    for (name, l) in laws() {
        let d = downdraft_in_the_climb(&l);
        assert_eq!(
            d.recording.stop,
            StopReason::Time,
            "{name}: downdraft run ended early"
        );
        let u = updraft_in_the_cruise(&l);
        assert_eq!(
            u.recording.stop,
            StopReason::Time,
            "{name}: updraft run ended early"
        );
        rows.push((name, excursions(&d, 15.0), excursions(&u, 10.0)));
    }
    for (name, (dh, dv), (uh, uv)) in &rows {
        eprintln!(
            "{name:<16} downdraft 3 m/s in the climb: |h - h_ref| {dh:.2} m, |V - 15| {dv:.2} m/s; \
             updraft 4 m/s in cruise: {uh:.2} m, {uv:.2} m/s"
        );
    }
    let (sep, tecs) = (&rows[0], &rows[1]);
    assert!(
        tecs.1.0 < sep.1.0,
        "downdraft altitude: {tecs:?} vs {sep:?}"
    );
    assert!(
        tecs.1.1 < sep.1.1,
        "downdraft airspeed: {tecs:?} vs {sep:?}"
    );
    assert!(tecs.2.0 < sep.2.0, "updraft altitude: {tecs:?} vs {sep:?}");
    assert!(tecs.2.1 < sep.2.1, "updraft airspeed: {tecs:?} vs {sep:?}");
}

/// The Monte Carlo (seed 1, the 500-run campaign of docs/flights.md): runs the separate loops
/// lose (10 and 42 stall in the climb under a downdraft, 54 and 73 leave the 3 m altitude
/// band under an updraft) succeed with the energy control, and in the two runs with the
/// largest angle of attack of that campaign (393 and 344, turbulence) alpha stays within
/// 0.06 rad of the limiter's 0.299 rad: the limiter bounds the quasi-steady alpha the
/// pitch demand asks for, a vertical gust adds to it faster than the pitch can follow
/// (sigma_w = 0.77 m/s at 15 m/s is 0.05 rad; the 500 runs' largest excess is 0.052 rad).
#[test]
fn req_energy_control_wins_the_monte_carlo_runs_the_separate_loops_lose() {
    use mav::sim::monte_carlo::Setup;
    let mut setup = Setup::new(SimOptions {
        duration_s: 400.0,
        physics_dt_s: 0.005,
        ..Default::default()
    })
    .unwrap();
    let limit = mav::control::Envelope::THESIS_MAV.alpha_max_rad;
    for run in [10, 42, 54, 73] {
        setup.set_laws("separate").unwrap();
        let sep = setup.run(1, run);
        setup.set_laws("energy").unwrap();
        let tecs = setup.run(1, run);
        eprintln!(
            "run {run}: separate {:?} in {:?}, energy success {} (altitude error {:.2} m, alpha max {:.3} rad)",
            sep.cause, sep.phase, tecs.success, tecs.altitude_error_m, tecs.alpha_max_rad
        );
        assert!(
            !sep.success,
            "run {run}: the separate loops were expected to fail"
        );
        assert!(tecs.success, "run {run}: {tecs:?}");
        assert!(
            tecs.alpha_max_rad < limit + 0.06,
            "run {run}: alpha {}",
            tecs.alpha_max_rad
        );
    }
    setup.set_laws("energy").unwrap();
    for run in [344, 393] {
        let o = setup.run(1, run);
        eprintln!(
            "run {run}: alpha max {:.3} rad, success {}",
            o.alpha_max_rad, o.success
        );
        assert!(o.success, "run {run}: {o:?}");
        assert!(
            o.alpha_max_rad < limit + 0.06,
            "run {run}: alpha {}",
            o.alpha_max_rad
        );
    }
}

/// A heading step of 0.5 rad (29 deg) at 10 s in the level cruise at 15 m/s, heading hold
/// (rudder) with the bank loop, the energy control on altitude and speed; without wind.
fn heading_step(coordination: Option<mav::control::TurnCoordination>) -> Flight<HoldMode> {
    use mav::control::{ExitCondition, FlightMode, Lateral, References};
    let ac = thesis_aircraft();
    let trims = profile_trims(&ac, 100.0).unwrap();
    let mut start = trims.level.state;
    start.position_ned = Vec3::new(0.0, 0.0, -100.0);
    let at = |psi| References {
        altitude_m: 100.0,
        heading_rad: psi,
        ..Default::default()
    };
    let modes = vec![
        FlightMode::new(HoldMode::Hold, trims.level.controls)
            .with_loops(ALTITUDE_HEADING_BANK)
            .with_references(at(0.0))
            .then(ExitCondition::AtTime { t_s: 10.0 }, HoldMode::Stepped),
        FlightMode::new(HoldMode::Stepped, trims.level.controls)
            .with_loops(ALTITUDE_HEADING_BANK)
            .with_references(at(0.5)),
    ];
    let laws = Laws {
        lateral: Lateral::Heading,
        turn_coordination: coordination,
        ..Laws::energy(weight_n(&mav::aero::thesis::thesis_mav()))
    };
    fly_with(
        &ac,
        &start,
        modes,
        HoldMode::Hold,
        None,
        &options(50.0),
        &laws,
    )
    .unwrap()
}

/// Requirement (docs/flights.md, "Control beyond the thesis"): bank-to-turn coordination
/// (`TurnCoordination::THESIS_MAV`) flies a 0.5 rad heading step with less sideslip than the
/// rudder alone (the largest |beta| at most a quarter: 0.031 against 0.194 rad when this was
/// written) and reaches the new heading (within 2 deg, to stay) sooner (5.1 against 8.9 s);
/// its bank stays within the envelope's 0.5 rad.
#[test]
fn req_turn_coordination_turns_with_less_sideslip() {
    let measure = |f: &Flight<HoldMode>| {
        let s = &f.recording.samples;
        let after = s.iter().filter(|x| x.t_s >= 10.0);
        let beta = after
            .clone()
            .map(|x| x.air.beta_rad.abs())
            .fold(0.0, f64::max);
        let bank = after
            .map(|x| x.state.euler().roll_rad.abs())
            .fold(0.0, f64::max);
        let off = |x: &mav::dynamics::simulation::RecordedSample| {
            mav::control::wrap_angle(x.state.euler().yaw_rad - 0.5).abs() > 2f64.to_radians()
        };
        let settled = s.iter().rev().find(|x| off(x)).map_or(0.0, |x| x.t_s) - 10.0;
        (beta, bank, settled)
    };
    let rudder = measure(&heading_step(None));
    let coordinated = measure(&heading_step(Some(
        mav::control::TurnCoordination::THESIS_MAV,
    )));
    eprintln!(
        "rudder alone: |beta| {:.4} rad, |bank| {:.3} rad, within 2 deg after {:.1} s; \
         coordinated: {:.4} rad, {:.3} rad, {:.1} s",
        rudder.0, rudder.1, rudder.2, coordinated.0, coordinated.1, coordinated.2
    );
    assert!(
        coordinated.0 <= 0.25 * rudder.0,
        "{rudder:?} {coordinated:?}"
    );
    assert!(coordinated.2 < rudder.2, "{rudder:?} {coordinated:?}");
    assert!(coordinated.1 <= 0.5 + 0.05, "{coordinated:?}");
}
