//! Property tests (CI-sized case counts).

use mav_control::{
    Actuator, ActuatorOptions, AntiWindup, Controller, Limits, Pid, PidGains, PidOptions,
    SampleTime, Siso, wrap_angle,
};
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn prop_wrap_angle_is_in_range_and_congruent(a in -100.0f64..100.0) {
        let w = wrap_angle(a);
        prop_assert!(w > -PI && w <= PI);
        let turns = (a - w) / TAU;
        prop_assert!((turns - turns.round()).abs() < 1e-9);
    }

    #[test]
    fn prop_actuator_respects_position_and_rate_limits(
        tau in 0.0f64..0.3,
        rate in 0.1f64..5.0,
        h in 0.001f64..0.05,
        commands in prop::collection::vec(-2.0f64..2.0, 1..60),
    ) {
        let lim = Limits::new(-0.35, 0.35).unwrap();
        let opts = ActuatorOptions { time_constant_s: tau, position_limits: Some(lim), rate_limit_per_s: Some(rate) };
        let mut a = Actuator::new(opts).unwrap();
        let dt = SampleTime::new(h).unwrap();
        let mut prev = a.position();
        for c in commands {
            let x = a.step(dt, c);
            prop_assert!((-0.35..=0.35).contains(&x));
            prop_assert!((x - prev).abs() <= rate * h * (1.0 + 1e-12) + 1e-15);
            prev = x;
        }
    }

    #[test]
    fn prop_pid_output_stays_within_limits_and_engage_is_bumpless(
        kp in -1.0f64..1.0, ki in -1.0f64..1.0, kd in -0.5f64..0.5,
        tt in 0.01f64..1.0,
        which in 0usize..3,
        samples in prop::collection::vec((-3.0f64..3.0, -3.0f64..3.0), 1..50),
        u_now in -0.5f64..0.5,
    ) {
        let anti_windup = [AntiWindup::None, AntiWindup::Clamping, AntiWindup::BackCalculation { tracking_time_s: tt }][which];
        let opts = PidOptions { anti_windup, output_limits: Some(Limits::symmetric(0.5).unwrap()), ..Default::default() };
        let mut pid = Pid::new(PidGains { kp, ki, kd }, opts).unwrap();
        let dt = SampleTime::new(0.01).unwrap();
        for &(r, y) in &samples {
            let u = pid.update(dt, r, y);
            prop_assert!((-0.5..=0.5).contains(&u));
        }
        let (r, y) = samples[samples.len() - 1];
        pid.engage(r, y, u_now);
        let u = pid.update(dt, r, y);
        prop_assert!((u - u_now).abs() <= 1e-12);
    }
}
