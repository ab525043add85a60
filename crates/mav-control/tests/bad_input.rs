//! Bad input gives errors that carry the offending values.

use mav_control::{
    Actuator, ActuatorOptions, AntiWindup, Autopilot, ControlError, Controls, DerivativeFilter,
    DisplacementAutopilot, ExitCondition, FlightMode, Limits, LoopSet, Pid, PidGains, PidOptions,
    SampleTime, Scheduler,
};

#[test]
fn bad_input_non_finite_gains_are_rejected_with_their_value() {
    for (g, name) in [
        (
            PidGains {
                kp: f64::NAN,
                ..Default::default()
            },
            "kp",
        ),
        (
            PidGains {
                ki: f64::INFINITY,
                ..Default::default()
            },
            "ki",
        ),
        (
            PidGains {
                kd: f64::NEG_INFINITY,
                ..Default::default()
            },
            "kd",
        ),
    ] {
        match Pid::new(g, PidOptions::default()) {
            Err(ControlError::NonFinite { name: n, value }) => {
                assert_eq!(n, name);
                assert!(!value.is_finite());
            }
            other => panic!("expected NonFinite for {name}, got {other:?}"),
        }
    }
    assert!(matches!(
        DisplacementAutopilot::thesis(f64::NAN),
        Err(ControlError::NonFinite { name: "K_a", .. })
    ));
}

#[test]
fn bad_input_limits_are_rejected_with_their_values() {
    assert_eq!(
        Limits::new(0.5, -0.5),
        Err(ControlError::InvertedLimits {
            name: "limits",
            lo: 0.5,
            hi: -0.5
        })
    );
    assert!(matches!(
        Limits::new(f64::NAN, 1.0),
        Err(ControlError::NonFinite { name: "limits", .. })
    ));
    assert_eq!(
        Limits::new(-1.0, f64::INFINITY),
        Err(ControlError::NonFinite {
            name: "limits",
            value: f64::INFINITY
        })
    );
    assert!(
        matches!(Limits::symmetric(-0.1), Err(ControlError::InvertedLimits { lo, hi, .. }) if lo == 0.1 && hi == -0.1)
    );
    let msg = Limits::new(2.0, 1.0).unwrap_err().to_string();
    assert_eq!(msg, "limits: lower limit 2 is above upper limit 1");
}

#[test]
fn bad_input_sample_times_are_rejected_with_their_value() {
    for dt_s in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        match SampleTime::new(dt_s) {
            Err(ControlError::InvalidSampleTime { dt_s: got }) => {
                assert!(got.to_bits() == dt_s.to_bits())
            }
            other => panic!("expected InvalidSampleTime for {dt_s}, got {other:?}"),
        }
    }
    assert_eq!(
        SampleTime::from_hz(-100.0),
        Err(ControlError::InvalidSampleTime { dt_s: -0.01 })
    );
    assert_eq!(
        SampleTime::new(-0.01).unwrap_err().to_string(),
        "sample time must be finite and > 0 s, got -0.01 s"
    );
}

#[test]
fn bad_input_filter_and_tracking_parameters_are_rejected() {
    let g = PidGains {
        kp: 1.0,
        ki: 1.0,
        kd: 0.1,
    };
    let opts = |f| PidOptions {
        derivative_filter: f,
        ..Default::default()
    };
    assert_eq!(
        Pid::new(g, opts(DerivativeFilter::TimeConstant(-0.02))),
        Err(ControlError::NegativeTimeConstant {
            name: "derivative filter time constant",
            value: -0.02
        })
    );
    assert_eq!(
        Pid::new(g, opts(DerivativeFilter::Ratio(0.0))),
        Err(ControlError::NotPositive {
            name: "derivative filter ratio N",
            value: 0.0
        })
    );
    assert_eq!(
        Pid::new(
            PidGains { kp: 0.0, ..g },
            opts(DerivativeFilter::Ratio(10.0))
        ),
        Err(ControlError::FilterRatioUndefined { kp: 0.0, kd: 0.1 })
    );
    assert_eq!(
        Pid::new(
            PidGains { kp: -1.0, ..g },
            opts(DerivativeFilter::Ratio(10.0))
        ),
        Err(ControlError::FilterRatioUndefined { kp: -1.0, kd: 0.1 })
    );
    let aw = PidOptions {
        anti_windup: AntiWindup::BackCalculation {
            tracking_time_s: -1.0,
        },
        ..Default::default()
    };
    assert_eq!(
        Pid::new(g, aw),
        Err(ControlError::NotPositive {
            name: "tracking time",
            value: -1.0
        })
    );
}

#[test]
fn bad_input_servo_parameters_are_rejected_with_their_values() {
    let o = |tau, rate| ActuatorOptions {
        time_constant_s: tau,
        rate_limit_per_s: rate,
        position_limits: None,
    };
    assert_eq!(
        Actuator::new(o(-0.1, None)),
        Err(ControlError::NegativeTimeConstant {
            name: "servo time constant",
            value: -0.1
        })
    );
    assert!(matches!(
        Actuator::new(o(f64::NAN, None)),
        Err(ControlError::NonFinite {
            name: "servo time constant",
            ..
        })
    ));
    assert_eq!(
        Actuator::new(o(f64::INFINITY, None)),
        Err(ControlError::NonFinite {
            name: "servo time constant",
            value: f64::INFINITY
        })
    );
    assert_eq!(
        Actuator::new(o(0.1, Some(0.0))),
        Err(ControlError::NotPositive {
            name: "servo rate limit",
            value: 0.0
        })
    );
    assert_eq!(
        Actuator::new(o(-0.1, None)).unwrap_err().to_string(),
        "servo time constant must be >= 0 s, got -0.1 s"
    );
    let mut a = Actuator::new(o(0.1, None)).unwrap();
    assert!(matches!(
        a.set_position(f64::NAN),
        Err(ControlError::NonFinite { .. })
    ));
}

#[test]
fn bad_input_schedules_are_rejected() {
    let ap = || Autopilot::thesis(Controls::default(), LoopSet::NONE).unwrap();
    let both = LoopSet {
        altitude: true,
        pitch: true,
        ..LoopSet::NONE
    };
    assert_eq!(
        Autopilot::thesis(Controls::default(), both),
        Err(ControlError::ConflictingLoops { mode_index: 0 })
    );
    assert_eq!(
        Scheduler::<u8>::new(ap(), &[], 0).unwrap_err(),
        ControlError::EmptySchedule
    );
    let m = |id: u8| FlightMode::new(id, Controls::default());
    assert!(matches!(
        Scheduler::new(ap(), &[m(0), m(0)], 0),
        Err(ControlError::BadSchedule { mode_index: 1, .. })
    ));
    assert!(matches!(
        Scheduler::new(
            ap(),
            &[m(0).then(ExitCondition::TimeInMode { seconds: 1.0 }, 7)],
            0
        ),
        Err(ControlError::BadSchedule { mode_index: 0, .. })
    ));
    assert!(matches!(
        Scheduler::new(ap(), &[m(0)], 3),
        Err(ControlError::BadSchedule { .. })
    ));
    assert_eq!(
        Scheduler::new(ap(), &[m(0), m(1).with_loops(both)], 0).unwrap_err(),
        ControlError::ConflictingLoops { mode_index: 1 }
    );
    assert!(matches!(
        Scheduler::new(
            ap(),
            &[m(0).then(
                ExitCondition::AltitudeAbove {
                    altitude_m: f64::NAN
                },
                0
            )],
            0
        ),
        Err(ControlError::NonFinite {
            name: "transition altitude",
            ..
        })
    ));
    assert!(matches!(
        Scheduler::new(ap(), &[m(0).with_altitude_rate(-1.0)], 0),
        Err(ControlError::BadSchedule { mode_index: 0, .. })
    ));
    let bad_trim = Controls {
        thrust_n: f64::NAN,
        ..Default::default()
    };
    assert!(matches!(
        Scheduler::new(ap(), &[FlightMode::new(0u8, bad_trim)], 0),
        Err(ControlError::NonFinite {
            name: "trim thrust",
            ..
        })
    ));
}

/// Fixed capacity: more than `MAX_MODES` modes or `MAX_EXITS` exits in a mode are refused
/// with the numbers (the `then` builder itself cannot fail); exactly the maximum is accepted.
#[test]
fn bad_input_schedules_over_capacity_are_rejected_with_the_numbers() {
    use mav_control::scheduler::{MAX_EXITS, MAX_MODES};
    let ap = || Autopilot::thesis(Controls::default(), LoopSet::NONE).unwrap();
    let modes: Vec<_> = (0..=MAX_MODES as u8)
        .map(|id| FlightMode::new(id, Controls::default()))
        .collect();
    assert_eq!(
        Scheduler::new(ap(), &modes, 0).unwrap_err(),
        ControlError::TooManyModes {
            modes: MAX_MODES + 1,
            max: MAX_MODES
        }
    );
    assert!(Scheduler::new(ap(), &modes[..MAX_MODES], 0).is_ok());
    let exit = ExitCondition::TimeInMode { seconds: 1.0 };
    let full = (0..MAX_EXITS).fold(FlightMode::new(1u8, Controls::default()), |m, _| {
        m.then(exit, 0)
    });
    let over = full.then(exit, 0).then(exit, 0);
    assert_eq!(over.transitions().len(), MAX_EXITS);
    let zero = FlightMode::new(0u8, Controls::default());
    assert!(Scheduler::new(ap(), &[zero, full], 0).is_ok());
    let e = Scheduler::new(ap(), &[zero, over], 0).unwrap_err();
    assert_eq!(
        e,
        ControlError::TooManyExits {
            mode_index: 1,
            exits: MAX_EXITS + 2,
            max: MAX_EXITS
        }
    );
    assert_eq!(
        e.to_string(),
        "schedule mode 1: a mode holds at most 4 exits, got 6"
    );
}

#[test]
fn bad_input_gain_updates_are_rejected_and_leave_the_loop_unchanged() {
    let mut pid = mav_control::thesis::altitude_loop();
    let before = pid.clone();
    assert_eq!(
        pid.set_gains(PidGains {
            kp: f64::NAN,
            ..pid.gains()
        })
        .map_err(|e| matches!(e, ControlError::NonFinite { name: "kp", .. })),
        Err(true)
    );
    assert_eq!(pid, before);
    pid.set_gains(PidGains {
        kp: -0.008,
        ..pid.gains()
    })
    .unwrap();
    assert_eq!(pid.gains().kp, -0.008);
}
