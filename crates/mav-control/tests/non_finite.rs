//! Non-finite input (a NaN or an infinity from a failed sensor) never reaches a controller's
//! state: each block skips the bad sample and holds its output (the rule of each type's docs),
//! and after it continues exactly as a twin that never saw the sample (bit for bit).

use mav_control::{
    Actuator, ActuatorOptions, AntiWindup, Autopilot, Controller, Controls, CourseHold,
    DisplacementAutopilot, ErrorKind, ExitCondition, FlightMode, Lateral, LateralGuidance,
    LateralInputs, Limits, LoopSet, Measurements, Pid, PidGains, PidOptions, References,
    SampleTime, Scheduler, Siso, Surfaces, Track, TrackGuidance, Transfer,
};
use proptest::prelude::*;

/// The bad values a failed sensor or a broken computation hands over.
const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// The sample index at which the bad value arrives.
const K_BAD: usize = 40;
/// Samples in a run.
const N: usize = 120;

// thesis Table 3.1, level flight; the climb trim for the mode switches.
const LEVEL: Controls = Controls {
    thrust_n: 2.1941,
    surfaces: Surfaces {
        delta_ht_rad: -0.052,
        delta_vt_rad: 0.0,
        delta_s_rad: 0.0904,
    },
};
const CLIMB: Controls = Controls {
    thrust_n: 2.5663,
    surfaces: Surfaces {
        delta_ht_rad: -0.0486,
        delta_vt_rad: 0.0,
        delta_s_rad: 0.1001,
    },
};

fn dt() -> SampleTime {
    SampleTime::from_hz(100.0).unwrap()
}

fn bits(c: Controls) -> [u64; 4] {
    let s = c.surfaces;
    [
        c.thrust_n.to_bits(),
        s.delta_ht_rad.to_bits(),
        s.delta_vt_rad.to_bits(),
        s.delta_s_rad.to_bits(),
    ]
}

fn all_finite(c: Controls) -> bool {
    bits(c).iter().all(|&b| f64::from_bits(b).is_finite())
}

/// A smooth, non-trivial measurement history.
fn signal(k: usize) -> f64 {
    let t = k as f64 * 0.01;
    0.3 * (1.7 * t).sin() + 0.05 * t
}

fn pids() -> Vec<Pid> {
    let gains = PidGains {
        kp: -0.05,
        ki: -0.25,
        kd: -0.05,
    };
    let lim = Some(Limits::symmetric(0.3).unwrap());
    [
        PidOptions::default(),
        PidOptions {
            output_limits: lim,
            ..Default::default()
        },
        PidOptions {
            output_limits: lim,
            anti_windup: AntiWindup::None,
            ..Default::default()
        },
        PidOptions {
            output_limits: lim,
            anti_windup: AntiWindup::BackCalculation {
                tracking_time_s: 0.5,
            },
            ..Default::default()
        },
        PidOptions {
            error_kind: ErrorKind::Angle,
            ..Default::default()
        },
    ]
    .into_iter()
    .map(|o| Pid::new(gains, o).unwrap())
    .collect()
}

fn pid_state(p: &Pid) -> [f64; 3] {
    [p.integrator(), p.derivative_term(), p.last_output()]
}

/// A non-finite measurement or reference (or a finite pair whose error overflows) at sample
/// `K_BAD`: the update returns the last output, changes no state, and the following outputs
/// are those of a twin that never saw the sample, bit for bit.
#[test]
fn bad_input_pid_nan_measurement_or_reference_is_skipped_and_held() {
    let bad_pairs = BAD
        .iter()
        .flat_map(|&b| [(1.0, b), (b, signal(K_BAD))])
        // finite, but r - y overflows to -inf
        .chain([(-f64::MAX, f64::MAX)]);
    for (r_bad, y_bad) in bad_pairs {
        for (a0, b0) in pids().into_iter().zip(pids()) {
            let (mut a, mut twin) = (a0, b0);
            let mut twin_out = Vec::new();
            let mut a_out = Vec::new();
            for k in 0..N {
                let (r, y) = (1.0, signal(k));
                if k == K_BAD {
                    let before = a.clone();
                    let u = a.update(dt(), r_bad, y_bad);
                    assert_eq!(u.to_bits(), before.last_output().to_bits(), "held output");
                    assert_eq!(a, before, "state changed by ({r_bad}, {y_bad})");
                    for s in pid_state(&a) {
                        assert!(s.is_finite());
                    }
                    continue;
                }
                a_out.push(a.update(dt(), r, y).to_bits());
                twin_out.push(twin.update(dt(), r, y).to_bits());
            }
            assert_eq!(a_out, twin_out, "({r_bad}, {y_bad}) {:?}", a.options());
            assert_eq!(a, twin);
        }
    }
}

/// A bad sample as the very first one: nothing is primed, the output is the initial 0, and the
/// first finite sample starts the loop as if it were the first.
#[test]
fn bad_input_pid_nan_first_sample_primes_nothing() {
    for (mut a, mut twin) in pids().into_iter().zip(pids()) {
        for b in BAD {
            assert_eq!(a.update(dt(), 1.0, b).to_bits(), 0.0f64.to_bits());
        }
        for k in 0..N {
            let (r, y) = (1.0, signal(k) + 0.2);
            assert_eq!(
                a.update(dt(), r, y).to_bits(),
                twin.update(dt(), r, y).to_bits()
            );
        }
    }
}

/// `engage` with any non-finite argument (or an output whose integrator would overflow)
/// changes nothing.
#[test]
fn bad_input_pid_nan_engage_changes_nothing() {
    for mut p in pids() {
        for k in 0..10 {
            p.update(dt(), 1.0, signal(k));
        }
        let before = p.clone();
        for b in BAD {
            p.engage(b, 0.1, 0.05);
            p.engage(0.2, b, 0.05);
            p.engage(0.2, 0.1, b);
            assert_eq!(p, before, "engage with {b} changed the state");
        }
        // kp e overflows: -0.05 * (MAX - (-MAX)) = -0.05 * inf.
        p.engage(f64::MAX, -f64::MAX, 0.05);
        assert_eq!(p, before);
    }
}

fn servos() -> Vec<Actuator> {
    let lim = Some(Limits::symmetric(0.35).unwrap());
    [
        ActuatorOptions::default(),
        ActuatorOptions {
            position_limits: lim,
            ..Default::default()
        },
        ActuatorOptions {
            position_limits: lim,
            rate_limit_per_s: Some(2.0),
            ..Default::default()
        },
        ActuatorOptions {
            time_constant_s: 0.0,
            rate_limit_per_s: Some(2.0),
            position_limits: None,
        },
    ]
    .into_iter()
    .map(|o| Actuator::new(o).unwrap())
    .collect()
}

/// A non-finite command holds the position for that sample (with or without position limits:
/// an infinite command is not read as full deflection); the following positions are the
/// twin's that never saw the sample, one sample later, bit for bit.
#[test]
fn bad_input_actuator_nan_command_holds_the_position() {
    for b in BAD {
        for (mut a, mut twin) in servos().into_iter().zip(servos()) {
            let (mut a_out, mut twin_out) = (Vec::new(), Vec::new());
            for k in 0..N {
                let c = 2.0 * signal(k);
                if k == K_BAD {
                    let before = a.clone();
                    let x = a.step(dt(), b);
                    assert_eq!(x.to_bits(), before.position().to_bits());
                    assert_eq!(a.position().to_bits(), before.position().to_bits());
                    assert!(a.position().is_finite());
                    continue;
                }
                a_out.push(a.step(dt(), c).to_bits());
                twin_out.push(twin.step(dt(), c).to_bits());
            }
            assert_eq!(a_out, twin_out, "command {b}");
        }
    }
}

/// The displacement autopilot (strictly proper: its output is its state) skips a bad sample:
/// the output is held and the state is not advanced.
#[test]
fn bad_input_displacement_autopilot_nan_sample_is_skipped() {
    for b in BAD {
        let mut a = DisplacementAutopilot::thesis(1.5).unwrap();
        let mut twin = a.clone();
        let (mut a_out, mut twin_out) = (Vec::new(), Vec::new());
        for k in 0..N {
            let y = signal(k);
            if k == K_BAD {
                let before = a.clone();
                let u = a.update(dt(), b, y);
                assert!(u.is_finite());
                assert_eq!(a, before);
                assert_eq!(a.update(dt(), 0.0, b).to_bits(), u.to_bits());
                a.engage(b);
                assert_eq!(a, before);
                continue;
            }
            a_out.push(a.update(dt(), 0.1, y).to_bits());
            twin_out.push(twin.update(dt(), 0.1, y).to_bits());
        }
        assert_eq!(a_out, twin_out);
    }
}

const FOUR_LOOPS: LoopSet = LoopSet {
    altitude: true,
    heading: true,
    bank: true,
    airspeed: true,
    pitch: false,
    energy: false,
};

fn references() -> References {
    References {
        altitude_m: 100.0,
        pitch_rad: 0.0,
        heading_rad: 0.1,
        bank_rad: 0.0,
        airspeed_mps: 15.0,
        ..Default::default()
    }
}

fn measured(k: usize) -> Measurements {
    let e = signal(k);
    Measurements {
        altitude_m: 100.0 + 3.0 * e,
        pitch_rad: 0.5 * e,
        heading_rad: e,
        bank_rad: -0.5 * e,
        airspeed_mps: 15.0 - e,
        ..Default::default()
    }
}

/// [`with_bad`] on the references.
fn with_bad_reference(r: &References, field: usize, b: f64) -> References {
    let mut r = *r;
    match field {
        0 => r.altitude_m = b,
        1 => r.heading_rad = b,
        2 => r.bank_rad = b,
        _ => r.airspeed_mps = b,
    }
    r
}

/// Which channel each loop drives: index into [`bits`] (thrust, ht, vt, s).
fn with_bad(y: &Measurements, field: usize, b: f64) -> (Measurements, usize) {
    let mut y = *y;
    let channel = match field {
        0 => {
            y.altitude_m = b;
            1
        }
        1 => {
            y.heading_rad = b;
            2
        }
        2 => {
            y.bank_rad = b;
            3
        }
        _ => {
            y.airspeed_mps = b;
            0
        }
    };
    (y, channel)
}

/// A non-finite measurement (or reference) of an active loop: that channel holds its last
/// command, the others run as usual (as a twin given a finite value in that field), every
/// command stays finite; afterwards the held channel continues as a twin that never saw the
/// sample, bit for bit. A bad value in an inactive loop's field (pitch) changes nothing.
#[test]
fn bad_input_autopilot_nan_measurement_holds_its_channel() {
    let r = references();
    for b in BAD {
        for field in 0..4 {
            for bad_reference in [false, true] {
                let mut a = Autopilot::thesis(LEVEL, FOUR_LOOPS).unwrap();
                let mut skip = a.clone(); // never sees sample K_BAD
                let mut fine = a.clone(); // sees sample K_BAD with finite values
                let (_, ch) = with_bad(&measured(0), field, b);
                for k in 0..N {
                    let y = measured(k);
                    let f = bits(fine.update(dt(), &r, &y));
                    if k == K_BAD {
                        let last = bits(a.last_commands());
                        let c = if bad_reference {
                            a.update(dt(), &with_bad_reference(&r, field, b), &y)
                        } else {
                            a.update(dt(), &r, &with_bad(&y, field, b).0)
                        };
                        assert!(all_finite(c), "{c:?}");
                        assert_eq!(bits(c)[ch], last[ch], "held, bad field {field} = {b}");
                        for i in (0..4).filter(|&i| i != ch) {
                            assert_eq!(bits(c)[i], f[i], "channel {i}, bad field {field} = {b}");
                        }
                        continue;
                    }
                    let c = bits(a.update(dt(), &r, &y));
                    let s = bits(skip.update(dt(), &r, &y));
                    assert_eq!(c[ch], s[ch], "k {k}: held channel vs the twin that skipped");
                    for i in (0..4).filter(|&i| i != ch) {
                        assert_eq!(c[i], f[i], "k {k}: channel {i} vs the finite twin");
                    }
                }
                let l = a.loops();
                for p in [&l.altitude, &l.heading, &l.bank, &l.airspeed] {
                    assert!(pid_state(p).iter().all(|s| s.is_finite()));
                }
            }
        }
        // Inactive loop: nothing to hold.
        let mut a = Autopilot::thesis(LEVEL, FOUR_LOOPS).unwrap();
        let mut twin = a.clone();
        let y = measured(3);
        let yb = Measurements { pitch_rad: b, ..y };
        assert_eq!(
            bits(a.update(dt(), &r, &yb)),
            bits(twin.update(dt(), &r, &y))
        );
    }
}

/// A loop switched on by a mode change whose first sample is bad: the channel holds, and the
/// bumpless engagement waits for the first finite sample (the same commands as a twin that
/// switched and got that finite sample at once).
#[test]
fn bad_input_autopilot_nan_first_sample_of_a_new_loop_defers_the_engagement() {
    let r = references();
    let lateral = LoopSet {
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    for b in BAD {
        let mut a = Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap();
        for k in 0..10 {
            a.update(dt(), &r, &measured(k));
        }
        a.set_mode(CLIMB, lateral, Transfer::Bumpless).unwrap();
        let mut twin = a.clone();
        let last = a.last_commands();
        let y = Measurements {
            heading_rad: b,
            ..measured(10)
        };
        let c = a.update(dt(), &r, &y);
        assert!(all_finite(c));
        assert_eq!(bits(c)[2], bits(last)[2], "delta_VT held");
        for k in 11..N {
            let y = measured(k);
            assert_eq!(
                bits(a.update(dt(), &r, &y))[2],
                bits(twin.update(dt(), &r, &y))[2]
            );
        }
    }
}

fn modes_turn_and_climb() -> Vec<FlightMode<u8>> {
    let hold = LoopSet {
        altitude: true,
        heading: true,
        ..LoopSet::NONE
    };
    vec![
        FlightMode::new(0u8, LEVEL)
            .with_loops(hold)
            .with_references(References {
                altitude_m: 100.0,
                ..Default::default()
            })
            .then(ExitCondition::AltitudeAbove { altitude_m: 150.0 }, 2)
            .then(
                ExitCondition::AltitudeWithin {
                    altitude_m: 160.0,
                    tolerance_m: 1.0,
                },
                2,
            )
            .then(
                ExitCondition::HeadingWithin {
                    heading_rad: 3.0,
                    tolerance_rad: 0.01,
                },
                2,
            )
            .then(ExitCondition::TimeInMode { seconds: 0.5 }, 1),
        FlightMode::new(1u8, CLIMB)
            .with_loops(hold)
            .with_references(References {
                altitude_m: 150.0,
                ..Default::default()
            })
            .with_altitude_rate(1.0)
            .then(ExitCondition::TurnedThrough { angle_rad: 10.0 }, 2)
            .then(ExitCondition::AltitudeBelow { altitude_m: 50.0 }, 2),
        FlightMode::new(2u8, LEVEL),
    ]
}

fn scheduler(modes: &[FlightMode<u8>]) -> Scheduler<u8> {
    Scheduler::new(Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap(), modes, 0).unwrap()
}

/// Headings turning at 0.02 rad per sample, altitude 100 m.
fn turning(k: usize) -> Measurements {
    Measurements {
        altitude_m: 100.0,
        heading_rad: mav_control::wrap_angle(0.02 * k as f64),
        ..Default::default()
    }
}

/// Bad altitudes and headings: no exit fires on them (an infinite altitude is not "above
/// 150 m"), the heading they lack adds no turn this update (the next finite heading adds the
/// whole change since the last finite one), the altitude ramp of a mode entered on a bad
/// altitude starts from the last finite altitude, and the commands stay finite.
#[test]
fn bad_input_scheduler_nan_measurements_trigger_nothing_and_corrupt_nothing() {
    let modes = modes_turn_and_climb();
    for b in BAD {
        let mut s = scheduler(&modes);
        // 0.5 s in mode 0 (50 samples), bad altitude and heading from 45 to 55: the switch to
        // mode 1 happens on a bad sample.
        let mut switched_at = None;
        for k in 0..N {
            let mut y = turning(k);
            let bad = (45..=55).contains(&k);
            if bad {
                y.altitude_m = b;
                y.heading_rad = b;
            }
            let step = s.update(dt(), &y);
            assert!(all_finite(step.commands), "k {k}: {:?}", step.commands);
            assert!(step.references.altitude_m.is_finite());
            assert_ne!(step.mode, 2, "k {k}: an exit fired on {b}");
            assert!(s.turned_rad().is_finite());
            if step.switched == Some((0, 1)) {
                switched_at = Some(k);
                // Entered on a bad altitude: the ramp starts at the last finite one, 100 m.
                assert_eq!(step.references.altitude_m, 100.0);
            }
            if bad && switched_at.is_some() {
                // No finite heading since the entry: no turn counted.
                assert_eq!(s.turned_rad(), 0.0);
            }
            if k == 56 {
                // The first finite heading in mode 1: the change since the last finite
                // heading (sample 44, before the entry) counts, 12 samples of 0.02 rad.
                assert!(
                    (s.turned_rad() - 12.0 * 0.02).abs() < 1e-12,
                    "{}",
                    s.turned_rad()
                );
            }
            if k == N - 1 {
                // The turn since: 0.02 rad a sample.
                let want = 0.02 * (k - 44) as f64;
                assert!((s.turned_rad() - want).abs() < 1e-12, "{}", s.turned_rad());
            }
        }
        assert!(
            switched_at.is_some_and(|k| (45..=55).contains(&k)),
            "{switched_at:?}"
        );
    }
}

/// A bad heading in the middle of a mode: this update adds no turn, the next finite heading
/// adds the change since the last finite one, so the total turn is the twin's that never saw
/// the sample, bit for bit.
#[test]
fn bad_input_scheduler_nan_heading_skips_the_turn_accumulation() {
    let modes = vec![
        FlightMode::new(0u8, LEVEL).then(ExitCondition::TurnedThrough { angle_rad: 100.0 }, 1),
        FlightMode::new(1u8, LEVEL),
    ];
    for b in BAD {
        let mut s = scheduler(&modes);
        let mut twin = scheduler(&modes);
        for k in 0..N {
            let mut y = turning(k);
            if k == K_BAD {
                let before = s.turned_rad();
                y.heading_rad = b;
                s.update(dt(), &y);
                assert_eq!(s.turned_rad().to_bits(), before.to_bits());
                continue;
            }
            s.update(dt(), &y);
            twin.update(dt(), &y);
            assert_eq!(s.turned_rad().to_bits(), twin.turned_rad().to_bits());
        }
        assert!(s.turned_rad() > 2.0);
    }
}

/// The crab filter skips a bad heading, course or course command: the reference is held,
/// the crab angle unchanged, and the following references are the twin's, bit for bit.
#[test]
fn bad_input_course_hold_nan_sample_is_skipped_and_held() {
    for b in BAD {
        for which in 0..3 {
            let mut h = CourseHold::new(2.0).unwrap();
            let mut twin = h;
            let (mut h_out, mut twin_out) = (Vec::new(), Vec::new());
            let mut last = f64::NAN;
            for k in 0..N {
                let mut x = [0.3, 0.1 + signal(k), 0.05 - signal(k)];
                if k == K_BAD {
                    x[which] = b;
                    let before = h;
                    let r = h.heading_reference(dt(), x[0], x[1], x[2]);
                    assert_eq!(r.to_bits(), last.to_bits(), "held reference");
                    assert_eq!(h, before);
                    assert!(h.crab_rad().is_finite());
                    continue;
                }
                last = h.heading_reference(dt(), x[0], x[1], x[2]);
                h_out.push(last.to_bits());
                twin_out.push(twin.heading_reference(dt(), x[0], x[1], x[2]).to_bits());
            }
            assert_eq!(h_out, twin_out);
        }
    }
}

/// Track guidance at a non-finite position: the track's own course (no intercept correction).
#[test]
fn bad_input_track_guidance_nan_position_gives_the_track_course() {
    let g = TrackGuidance::default();
    let t = Track::new(10.0, -5.0, 0.7).unwrap();
    for b in BAD {
        for (n, e) in [(b, 0.0), (0.0, b), (b, b)] {
            let c = g.course_command(&t, n, e);
            assert_eq!(c.to_bits(), t.course_rad().to_bits(), "({n}, {e})");
        }
    }
}

fn lateral_at(k: usize) -> LateralInputs {
    LateralInputs {
        north_m: 15.0 * k as f64 * 0.01,
        east_m: 3.0 + signal(k),
        heading_rad: 0.1 + signal(k),
        course_rad: 0.05 + 0.5 * signal(k),
    }
}

/// The lateral outer loop (track law): a bad heading or course skips the sample (reference
/// held, then the twin's references bit for bit); a bad position keeps the leg's track,
/// reports no cross-track error and gives a finite reference.
#[test]
fn bad_input_lateral_guidance_nan_inputs_keep_the_track_and_hold() {
    let law = Lateral::Track(TrackGuidance::default(), CourseHold::default());
    for b in BAD {
        for field in 0..4 {
            let mut g = LateralGuidance::new(law);
            let mut twin = g;
            let (mut g_out, mut twin_out) = (Vec::new(), Vec::new());
            let mut last = f64::NAN;
            for k in 0..N {
                let y = lateral_at(k);
                if k == K_BAD {
                    let mut yb = y;
                    match field {
                        0 => yb.north_m = b,
                        1 => yb.east_m = b,
                        2 => yb.heading_rad = b,
                        _ => yb.course_rad = b,
                    }
                    let track = g.track();
                    let mut r = 0.2;
                    let xt = g.update(dt(), true, &mut r, &yb);
                    assert!(r.is_finite(), "field {field} = {b}: reference {r}");
                    if field < 2 {
                        assert_eq!(xt, None, "no cross-track error without a position");
                    } else {
                        assert!(xt.is_some_and(f64::is_finite));
                    }
                    assert_eq!(g.track(), track, "the leg's track is kept");
                    if field >= 2 {
                        assert_eq!(r.to_bits(), last.to_bits(), "held reference");
                    }
                    continue;
                }
                let (mut r, mut rt) = (0.2, 0.2);
                let xt = g.update(dt(), true, &mut r, &y);
                assert!(xt.is_some_and(f64::is_finite));
                twin.update(dt(), true, &mut rt, &y);
                last = r;
                if field >= 2 {
                    g_out.push(r.to_bits());
                    twin_out.push(rt.to_bits());
                }
            }
            assert_eq!(g_out, twin_out, "field {field} = {b}");
        }
    }
}

fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -200.0f64..200.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(f64::MAX),
        1 => Just(-f64::MAX),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any mix of finite, huge, infinite and NaN measurements and references through the
    /// scheduler: the commands and every loop state stay finite.
    #[test]
    fn prop_scheduler_commands_and_states_stay_finite(
        samples in prop::collection::vec(prop::array::uniform6(any_value()), 1..80),
    ) {
        let modes = modes_turn_and_climb();
        let mut s = scheduler(&modes);
        for x in samples {
            let y = Measurements {
                altitude_m: x[0],
                pitch_rad: x[1],
                heading_rad: x[2],
                bank_rad: x[3],
                airspeed_mps: x[4],..Default::default()
            };
            let step = s.update_with(dt(), &y, |_, r| r.heading_rad = x[5]);
            prop_assert!(all_finite(step.commands), "{:?}", step.commands);
            prop_assert!(s.turned_rad().is_finite());
            let l = s.autopilot().loops();
            for p in [&l.altitude, &l.pitch, &l.heading, &l.bank, &l.airspeed] {
                prop_assert!(pid_state(p).iter().all(|v| v.is_finite()));
            }
        }
    }
}
