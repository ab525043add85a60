//! Autopilot and scheduler behaviour: trim + increments, limits, mode switching, bumpless
//! engagement, the thesis's combined profile (sec.8.4) expressed as a schedule.

use approx::assert_abs_diff_eq;
use mav_control::{
    Autopilot, Controller, Controls, ExitCondition, FlightMode, LoopSet, Measurements, Pid,
    PidOptions, References, SampleTime, Scheduler, Surfaces, Transfer, thesis,
};

// thesis Table 3.1 (altitude hold and climb) and eq. 3.48 (turn); delta_VT,trim of the level
// and climb cases is 0 (wing-level, symmetric).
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
const TURN: Controls = Controls {
    thrust_n: 2.3946,
    surfaces: Surfaces {
        delta_ht_rad: -0.0544,
        delta_vt_rad: -0.0002,
        delta_s_rad: 0.0956,
    },
};

fn dt() -> SampleTime {
    SampleTime::from_hz(100.0).unwrap()
}

#[test]
fn val_thesis_table_4_7_gains_and_constructors() {
    // thesis Table 4.7 (P, I, D), re-declared here; exact (printed values).
    let table = [
        ((-0.004, 0.0, -0.005), thesis::altitude_loop()),
        ((-0.05, -0.25, -0.05), thesis::heading_loop()),
        ((-0.1, -0.05, -0.01), thesis::bank_loop()),
    ];
    for ((p, i, d), pid) in table {
        let g = pid.gains();
        assert_eq!((g.kp, g.ki, g.kd), (p, i, d));
        // The ready-made loops pass the public validation.
        assert_eq!(Pid::new(g, pid.options()).unwrap(), pid);
    }
    // ch.4 sec.7.1: I 0.4, D 0.1 in the K_a convention of eq. 4.58 -> /10 with the sign.
    let g = thesis::pitch_loop().gains();
    assert_eq!((g.ki, g.kd), (-0.04, -0.01));
    assert!(
        g.kp < 0.0 && -g.kp * 10.0 <= 2.5,
        "pitch K_a must stay below the thesis's 2.5"
    );
    assert_eq!(
        Pid::new(
            g,
            PidOptions {
                ..thesis::pitch_loop().options()
            }
        )
        .unwrap(),
        thesis::pitch_loop()
    );
}

#[test]
fn analytic_autopilot_adds_increments_to_trim_and_sign_follows_thesis() {
    let active = LoopSet {
        altitude: true,
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    let mut ap = Autopilot::thesis(LEVEL, active).unwrap();
    let r = References {
        altitude_m: 101.0,
        heading_rad: 0.1,
        bank_rad: 0.0,
        ..Default::default()
    };
    let y = Measurements {
        altitude_m: 100.0,
        heading_rad: 0.0,
        bank_rad: 0.05,
        ..Default::default()
    };
    let c = ap.update(dt(), &r, &y);
    // First sample: no derivative (primed on it), integrators still at zero: pure P terms.
    assert_abs_diff_eq!(
        c.surfaces.delta_ht_rad,
        -0.052 + -0.004 * 1.0,
        epsilon = 1e-15
    );
    assert_abs_diff_eq!(c.surfaces.delta_vt_rad, -0.05 * 0.1, epsilon = 1e-15);
    assert_abs_diff_eq!(
        c.surfaces.delta_s_rad,
        0.0904 + -0.1 * -0.05,
        epsilon = 1e-15
    );
    assert_abs_diff_eq!(c.thrust_n, 2.1941); // airspeed loop off
    // Below the reference -> more negative delta_HT (nose up, M_delta < 0): Table 4.7 signs.
    assert!(c.surfaces.delta_ht_rad < LEVEL.surfaces.delta_ht_rad);
    // A huge error saturates at the channel limit (0.349 rad total), not at trim + 0.349.
    let far = References {
        altitude_m: 1e6,
        ..r
    };
    let c = ap.update(dt(), &far, &y);
    assert_abs_diff_eq!(c.surfaces.delta_ht_rad, -0.349);
}

#[test]
fn analytic_loops_switched_on_are_bumpless() {
    let mut ap = Autopilot::thesis(
        LEVEL,
        LoopSet {
            bank: true,
            ..LoopSet::NONE
        },
    )
    .unwrap();
    let r = References {
        heading_rad: 0.5,
        ..Default::default()
    };
    let y = Measurements {
        heading_rad: 0.2,
        bank_rad: 0.01,
        ..Default::default()
    };
    let before = ap.update(dt(), &r, &y);
    // Heading (integrating) switched on, trim changes to the turn trim: delta_VT continues.
    ap.set_mode(
        TURN,
        LoopSet {
            bank: true,
            heading: true,
            ..LoopSet::NONE
        },
        Transfer::Bumpless,
    )
    .unwrap();
    let after = ap.update(dt(), &r, &y);
    assert_abs_diff_eq!(
        after.surfaces.delta_vt_rad,
        before.surfaces.delta_vt_rad,
        epsilon = 1e-15
    );
    // With Transfer::Reset the same switch jumps by the P term plus the trim difference.
    let mut ap2 = Autopilot::thesis(
        LEVEL,
        LoopSet {
            bank: true,
            ..LoopSet::NONE
        },
    )
    .unwrap();
    let b2 = ap2.update(dt(), &r, &y);
    ap2.set_mode(
        TURN,
        LoopSet {
            bank: true,
            heading: true,
            ..LoopSet::NONE
        },
        Transfer::Reset,
    )
    .unwrap();
    let a2 = ap2.update(dt(), &r, &y);
    assert_abs_diff_eq!(
        a2.surfaces.delta_vt_rad - b2.surfaces.delta_vt_rad,
        -0.0002 + -0.05 * 0.3,
        epsilon = 1e-15
    );
    // The altitude PD (no integrator) starts from zero state under Transfer::Bumpless.
    let mut ap3 = Autopilot::thesis(CLIMB, LoopSet::NONE).unwrap();
    ap3.update(dt(), &r, &y);
    ap3.set_mode(
        LEVEL,
        LoopSet {
            altitude: true,
            ..LoopSet::NONE
        },
        Transfer::Bumpless,
    )
    .unwrap();
    let ry = References {
        altitude_m: 150.0,
        ..r
    };
    let yy = Measurements {
        altitude_m: 150.0,
        ..y
    };
    assert_abs_diff_eq!(ap3.update(dt(), &ry, &yy).surfaces.delta_ht_rad, -0.052);
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Climb,
    Cruise,
    Turn,
    Back,
}

/// thesis sec.8.4: climb, cruise, half-circle turn, back towards the start.
fn combined_profile() -> Vec<FlightMode<Phase>> {
    let lateral = LoopSet {
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    vec![
        FlightMode::new(Phase::Climb, CLIMB)
            .with_loops(lateral)
            .with_references(References {
                altitude_m: 150.0,
                ..Default::default()
            })
            .then(
                ExitCondition::AltitudeAbove { altitude_m: 150.0 },
                Phase::Cruise,
            ),
        FlightMode::new(Phase::Cruise, LEVEL)
            .with_loops(LoopSet {
                altitude: true,
                ..lateral
            })
            .with_references(References {
                altitude_m: 150.0,
                ..Default::default()
            })
            .then(ExitCondition::TimeInMode { seconds: 20.0 }, Phase::Turn),
        FlightMode::new(Phase::Turn, TURN)
            .with_loops(LoopSet {
                altitude: true,
                bank: true,
                ..LoopSet::NONE
            })
            .with_references(References {
                altitude_m: 150.0,
                bank_rad: 0.3,
                ..Default::default()
            })
            .then(
                ExitCondition::TurnedThrough {
                    angle_rad: std::f64::consts::PI,
                },
                Phase::Back,
            ),
        FlightMode::new(Phase::Back, LEVEL)
            .with_loops(LoopSet {
                altitude: true,
                ..lateral
            })
            .with_references(References {
                altitude_m: 150.0,
                heading_rad: std::f64::consts::PI,
                ..Default::default()
            }),
    ]
}

#[test]
fn analytic_combined_profile_schedule_runs_through_every_mode() {
    let ap = Autopilot::thesis(CLIMB, LoopSet::NONE).unwrap();
    let mut s = Scheduler::new(ap, &combined_profile(), Phase::Climb).unwrap();
    // Scripted measurements: climb at 1 m/s from 100 m, then level; turn at 0.185 rad/s.
    let (mut h, mut psi) = (100.0, 0.0);
    let mut switches = Vec::new();
    let mut prev = s.autopilot().last_commands();
    for k in 0usize..20_000 {
        let y = Measurements {
            altitude_m: h,
            heading_rad: mav_control::wrap_angle(psi),
            ..Default::default()
        };
        let step = s.update(dt(), &y);
        if let Some((from, to)) = step.switched {
            switches.push((k, from, to));
            // Lateral loops that stay on keep their state: delta_S changes by the trim change only
            // (plus the O(dt) loop motion).
            if (from, to) == (Phase::Climb, Phase::Cruise) {
                let jump = step.commands.surfaces.delta_s_rad - prev.surfaces.delta_s_rad;
                assert_abs_diff_eq!(jump, 0.0904 - 0.1001, epsilon = 1e-6);
                assert_abs_diff_eq!(step.commands.thrust_n, 2.1941);
            }
            // Heading re-engaged after the turn: no jump in delta_VT beyond the trim step.
            if to == Phase::Back {
                let jump = step.commands.surfaces.delta_vt_rad - prev.surfaces.delta_vt_rad;
                assert!(jump.abs() < 1e-12, "delta_VT jump {jump}");
            }
        }
        prev = step.commands;
        match step.mode {
            Phase::Climb => h += 0.01,
            Phase::Turn => psi += 0.185 * 0.01,
            _ => {}
        }
        if step.mode == Phase::Back && s.time_in_mode_s() > 1.0 {
            break;
        }
    }
    let seq: Vec<_> = switches.iter().map(|&(_, f, t)| (f, t)).collect();
    assert_eq!(
        seq,
        [
            (Phase::Climb, Phase::Cruise),
            (Phase::Cruise, Phase::Turn),
            (Phase::Turn, Phase::Back)
        ]
    );
    // Climb 100 -> 150 m at 1 m/s takes 50 s = 5000 samples; cruise 20 s; half turn pi/0.185 s.
    assert!((5000..=5001).contains(&switches[0].0));
    assert_eq!(switches[1].0 - switches[0].0, 2000);
    let turn_samples = (std::f64::consts::PI / 0.185 / 0.01).ceil() as usize;
    assert!((switches[2].0 - switches[1].0).abs_diff(turn_samples) <= 1);
}

#[test]
fn analytic_altitude_reference_ramps_at_the_mode_rate() {
    let modes = vec![
        FlightMode::new(0u8, CLIMB)
            .with_loops(LoopSet {
                altitude: true,
                ..LoopSet::NONE
            })
            .with_references(References {
                altitude_m: 150.0,
                ..Default::default()
            })
            .with_altitude_rate(1.0),
    ];
    let mut s =
        Scheduler::new(Autopilot::thesis(CLIMB, LoopSet::NONE).unwrap(), &modes, 0).unwrap();
    let y = Measurements {
        altitude_m: 100.0,
        ..Default::default()
    };
    for k in 0..7000 {
        let step = s.update(dt(), &y);
        let t = k as f64 * 0.01;
        assert_abs_diff_eq!(
            step.references.altitude_m,
            (100.0 + t).min(150.0),
            epsilon = 1e-9
        );
    }
}

/// A mode's test signal reaches the references (and so the loop) timed from the mode's
/// entry, and ends with the mode: the thesis's sinusoidal pitch command (ch.5 sec.3) in the
/// second mode of a schedule, closed form `0.05 + 0.5 sin(2π (t − 3 − 1)/4)`.
#[test]
fn analytic_excitation_is_timed_from_the_mode_entry() {
    use mav_control::{Excitation, ReferenceChannel, SignalShape};
    let pitch = LoopSet {
        pitch: true,
        ..LoopSet::NONE
    };
    let refs = References {
        pitch_rad: 0.05,
        ..Default::default()
    };
    let sine = SignalShape::Sine {
        period_s: 4.0,
        cycles: 1.0,
    };
    let modes = vec![
        FlightMode::new(0u8, LEVEL)
            .with_loops(pitch)
            .with_references(refs)
            .then(ExitCondition::TimeInMode { seconds: 3.0 }, 1),
        FlightMode::new(1u8, LEVEL)
            .with_loops(pitch)
            .with_references(refs)
            .with_excitation(Excitation::new(ReferenceChannel::Pitch, sine, 0.5, 1.0).unwrap())
            .then(ExitCondition::TimeInMode { seconds: 6.0 }, 0),
    ];
    let mut s = Scheduler::new(Autopilot::thesis(LEVEL, pitch).unwrap(), &modes, 0).unwrap();
    let y = Measurements {
        pitch_rad: 0.05,
        ..Default::default()
    };
    let mut entry_s = None;
    let mut switches = 0;
    for k in 0..1000 {
        let t = k as f64 * 0.01;
        let step = s.update(dt(), &y);
        if step.switched == Some((0, 1)) {
            entry_s = Some(t);
            switches += 1;
            // time in mode 0 reaches 3 s at t = 3 s (to one step of summation rounding)
            assert!((t - 3.0).abs() <= 0.01 + 1e-9, "entered mode 1 at {t} s");
        }
        let expected = match (step.mode, entry_s) {
            (1, Some(t1)) if (0.0..4.0).contains(&(t - t1 - 1.0)) => {
                0.05 + 0.5 * (std::f64::consts::TAU * (t - t1 - 1.0) / 4.0).sin()
            }
            _ => 0.05,
        };
        assert_abs_diff_eq!(step.references.pitch_rad, expected, epsilon = 1e-9);
    }
    assert_eq!(switches, 1);
}

#[test]
fn analytic_scheduler_heading_within_and_time_conditions() {
    let modes = vec![
        FlightMode::new('a', LEVEL).then(
            ExitCondition::HeadingWithin {
                heading_rad: -3.1,
                tolerance_rad: 0.05,
            },
            'b',
        ),
        FlightMode::new('b', LEVEL).then(ExitCondition::AtTime { t_s: 1.0 }, 'c'),
        FlightMode::new('c', LEVEL),
    ];
    let mut s = Scheduler::new(
        Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap(),
        &modes,
        'a',
    )
    .unwrap();
    // 3.15 rad is within 0.05 of -3.1 through the wrap (diff 2 pi - 6.25 = 0.0332).
    let y = Measurements {
        heading_rad: 3.15,
        ..Default::default()
    };
    assert_eq!(s.update(dt(), &y).switched, Some(('a', 'b')));
    let mut last = None;
    for _ in 0..200 {
        if let Some(sw) = s.update(dt(), &y).switched {
            last = Some((sw, s.time_s()));
        }
    }
    let ((f, t), at) = last.unwrap();
    assert_eq!((f, t), ('b', 'c'));
    assert_abs_diff_eq!(at, 1.01, epsilon = 1e-9); // switched in the update at t = 1.00 s
    // Open-loop modes give the trim exactly.
    assert_eq!(s.update(dt(), &y).commands, LEVEL);
    let _ = thesis::altitude_loop().update(dt(), 0.0, 0.0);
}

/// The current mode and its exits are readable; a mode is `Copy` (a flight computer keeps its
/// schedule in a `static` array), and the scheduler takes the schedule as a slice.
#[test]
fn analytic_scheduler_current_mode_and_exits() {
    fn copy<T: Copy>(t: T) -> T {
        t
    }
    let exits = [
        ExitCondition::TimeInMode { seconds: 1.0 },
        ExitCondition::AltitudeAbove { altitude_m: 150.0 },
        ExitCondition::TurnedThrough { angle_rad: 3.0 },
        ExitCondition::AtTime { t_s: 9.0 },
    ];
    let a = exits
        .iter()
        .enumerate()
        .fold(FlightMode::new(0u8, LEVEL), |m, (i, &c)| {
            m.then(c, [1, 0, 1, 0][i])
        });
    let modes = [copy(a), FlightMode::new(1u8, CLIMB)];
    assert_eq!(mav_control::scheduler::MAX_EXITS, 4);
    let t = modes[0].transitions();
    assert_eq!(t.len(), 4);
    for (i, c) in exits.iter().enumerate() {
        assert_eq!((t[i].condition, t[i].next), (*c, [1, 0, 1, 0][i]));
    }
    assert!(modes[1].transitions().is_empty());
    let mut s =
        Scheduler::new(Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap(), &modes, 0).unwrap();
    assert_eq!(s.current(), &modes[0]);
    assert_eq!(s.modes(), &modes);
    let y = Measurements::default();
    for _ in 0..101 {
        s.update(dt(), &y);
    }
    // TimeInMode 1 s, checked first: at the update at t = 1.00 s (the 101st).
    assert_eq!(s.mode(), 1);
    assert_eq!(s.current(), &modes[1]);
    assert_eq!(s.current().trim, CLIMB);
}

/// `reengage(Transfer::Reset)` after a failsafe: the mode's trim and loops are back on the
/// autopilot and every loop restarts from zero state, so the next commands are those of a
/// fresh autopilot on the mode's trim and loops, bit for bit. With `Transfer::Bumpless` the
/// integrating loops continue from the autopilot's last commands instead.
#[test]
fn analytic_scheduler_reengage_restarts_every_loop() {
    let loops = LoopSet {
        altitude: true,
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    let refs = References {
        altitude_m: 120.0,
        heading_rad: 0.3,
        ..Default::default()
    };
    let modes = [FlightMode::new(0u8, LEVEL)
        .with_loops(loops)
        .with_references(refs)];
    let y = |k: usize| Measurements {
        altitude_m: 100.0 + 0.01 * k as f64,
        heading_rad: 0.1,
        bank_rad: 0.02,
        ..Default::default()
    };
    let cases = [Transfer::Reset, Transfer::Bumpless]
        .into_iter()
        .flat_map(|t| [(t, false), (t, true)]);
    for (transfer, touched) in cases {
        let mut s =
            Scheduler::new(Autopilot::thesis(LEVEL, LoopSet::NONE).unwrap(), &modes, 0).unwrap();
        for k in 0..300 {
            s.update(dt(), &y(k));
        }
        let last = s.autopilot().last_commands();
        // A failsafe took over: it commanded the servos itself (the loops stayed on, their
        // state that of 300 samples ago) or, `touched`, it also switched the loops off and
        // put the autopilot on another trim.
        if touched {
            s.autopilot_mut()
                .set_mode(CLIMB, LoopSet::NONE, Transfer::Reset)
                .unwrap();
        }
        s.reengage(transfer);
        assert_eq!(s.autopilot().trim(), LEVEL);
        assert_eq!(s.autopilot().active(), loops);
        let c = s.update(dt(), &y(300)).commands;
        match transfer {
            Transfer::Reset => {
                let mut fresh = Autopilot::thesis(LEVEL, loops).unwrap();
                assert_eq!(c, fresh.update(dt(), &refs, &y(300)));
            }
            _ => {
                // Heading and bank integrate: bumpless from the last commands; the altitude
                // PD starts from zero state (Transfer::Bumpless).
                let (cs, ls) = (c.surfaces, last.surfaces);
                assert_abs_diff_eq!(cs.delta_vt_rad, ls.delta_vt_rad, epsilon = 1e-15);
                assert_abs_diff_eq!(cs.delta_s_rad, ls.delta_s_rad, epsilon = 1e-15);
                let pd = -0.004 * (120.0 - 103.0); // Table 4.7 kp; D = 0 on a first sample
                assert_abs_diff_eq!(cs.delta_ht_rad, -0.052 + pd, epsilon = 1e-12);
            }
        }
        // The mode's own clock was not reset.
        assert_abs_diff_eq!(s.time_in_mode_s(), 3.01, epsilon = 1e-9);
    }
}

/// `Autopilot::take_over`: a controller that flew other commands (the hover and transition
/// controller of `mav_control::vtol`) hands over; the first update's commands are the
/// handed-over ones on every channel with a loop, whatever the errors and the loops' earlier
/// state (the identity `u = u_given` of a bumpless engagement), and the loops then move on
/// from there (the second update differs by the loops' increments alone, finite).
#[test]
fn analytic_take_over_starts_every_loop_from_the_handed_over_commands() {
    let all = LoopSet {
        altitude: true,
        heading: true,
        bank: true,
        airspeed: true,
        ..LoopSet::NONE
    };
    let mut ap = Autopilot::thesis(LEVEL, all).unwrap();
    let r = References {
        altitude_m: 10.0,
        heading_rad: 0.0,
        airspeed_mps: 15.0,
        ..Default::default()
    };
    let y = Measurements {
        altitude_m: 9.2,
        heading_rad: 0.05,
        bank_rad: -0.02,
        airspeed_mps: 14.0,
        pitch_rad: 0.2,
        ..Default::default()
    };
    // the loops have history of their own
    for _ in 0..50 {
        ap.update(dt(), &r, &y);
    }
    let given = Controls {
        thrust_n: 3.7,
        surfaces: Surfaces {
            delta_ht_rad: -0.08,
            delta_vt_rad: 0.01,
            delta_s_rad: 0.13,
        },
    };
    ap.take_over(LEVEL, all, given).unwrap();
    let first = ap.update(dt(), &r, &y);
    assert_abs_diff_eq!(first.thrust_n, given.thrust_n, epsilon = 1e-12);
    assert_abs_diff_eq!(
        first.surfaces.delta_ht_rad,
        given.surfaces.delta_ht_rad,
        epsilon = 1e-12
    );
    assert_abs_diff_eq!(
        first.surfaces.delta_vt_rad,
        given.surfaces.delta_vt_rad,
        epsilon = 1e-12
    );
    assert_abs_diff_eq!(
        first.surfaces.delta_s_rad,
        given.surfaces.delta_s_rad,
        epsilon = 1e-12
    );
    let second = ap.update(dt(), &r, &y);
    assert!(
        second.thrust_n > first.thrust_n,
        "the airspeed loop acts on the 1 m/s error"
    );
}

/// `Autopilot::take_over` refuses a non-finite command with its name and changes nothing.
#[test]
fn bad_input_take_over_refuses_a_non_finite_command() {
    let loops = LoopSet {
        altitude: true,
        ..LoopSet::NONE
    };
    let mut ap = Autopilot::thesis(LEVEL, loops).unwrap();
    let mut twin = ap.clone();
    let mut bad = LEVEL;
    bad.surfaces.delta_vt_rad = f64::NAN;
    let e = ap.take_over(CLIMB, loops, bad).unwrap_err();
    assert!(e.to_string().contains("delta_vt command"), "{e}");
    // the same commands as an autopilot that was never asked
    let (r, y) = (
        References {
            altitude_m: 100.0,
            ..Default::default()
        },
        Measurements {
            altitude_m: 99.0,
            ..Default::default()
        },
    );
    for _ in 0..3 {
        assert_eq!(ap.update(dt(), &r, &y), twin.update(dt(), &r, &y));
    }
}
