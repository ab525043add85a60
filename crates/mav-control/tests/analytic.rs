//! Closed-form checks of the PID, the actuator and the displacement autopilot.

use approx::assert_abs_diff_eq;
use mav_control::{
    Actuator, ActuatorOptions, AntiWindup, Controller, DerivativeFilter, DisplacementAutopilot,
    ErrorKind, Limits, Pid, PidGains, PidOptions, Reset, SampleTime, Siso, wrap_angle,
};
use std::f64::consts::PI;

fn dt(s: f64) -> SampleTime {
    SampleTime::new(s).unwrap()
}

/// Exact ZOH step of the plant `T y' = −y + K u` over `h`.
fn plant_step(y: f64, u: f64, gain: f64, tau: f64, h: f64) -> f64 {
    let a = (-h / tau).exp();
    a * y + (1.0 - a) * gain * u
}

#[test]
fn analytic_p_control_of_first_order_plant_matches_discrete_closed_form() {
    // u_k = kp (r − y_k), y_{k+1} = a y_k + (1 − a) K u_k  =>  y_k = y_inf (1 − c^k),
    // c = a − (1 − a) K kp, y_inf = K kp r / (1 + K kp).
    let (gain, tau, kp, r, h): (f64, f64, f64, f64, f64) = (2.0, 0.5, 1.5, 1.0, 0.01);
    let mut pid = Pid::new(
        PidGains {
            kp,
            ..Default::default()
        },
        PidOptions::default(),
    )
    .unwrap();
    let a = (-h / tau).exp();
    let c = a - (1.0 - a) * gain * kp;
    let y_inf = gain * kp * r / (1.0 + gain * kp);
    let mut y = 0.0;
    for k in 0..300 {
        assert_abs_diff_eq!(y, y_inf * (1.0 - c.powi(k)), epsilon = 1e-12);
        let u = pid.update(dt(h), r, y);
        y = plant_step(y, u, gain, tau, h);
    }
}

#[test]
fn analytic_pi_step_response_of_first_order_plant_vs_continuous_closed_form() {
    // PI with T_i = T cancels the plant pole: L = kp K/(T s), so y(t) = r (1 − exp(−kp K t/T)).
    // Discretisation (ZOH, forward-Euler integrator) error is O(h): tolerance 2e-3 at h = 1 ms.
    let (gain, tau, kp, r, h) = (2.0, 0.5, 1.0, 1.0, 1e-3);
    let ki = kp / tau;
    let mut pid = Pid::new(PidGains { kp, ki, kd: 0.0 }, PidOptions::default()).unwrap();
    let mut y = 0.0;
    let mut worst: f64 = 0.0;
    for k in 0..3000 {
        let t = k as f64 * h;
        worst = worst.max((y - r * (1.0 - (-kp * gain * t / tau).exp())).abs());
        let u = pid.update(dt(h), r, y);
        y = plant_step(y, u, gain, tau, h);
    }
    assert!(worst < 2e-3, "max deviation from closed form {worst}");
}

#[test]
fn analytic_derivative_on_measurement_has_no_reference_kick_and_filters_a_ramp() {
    // D = −kd s/(T_f s + 1) y: a ramp y = v t gives D(t) = −kd v (1 − exp(−t/T_f)); the backward
    // Euler filter matches it to O(h/T_f).
    let (kd, tf, v, h) = (0.3, 0.05, 2.0, 1e-4);
    let opts = PidOptions {
        derivative_filter: DerivativeFilter::TimeConstant(tf),
        ..Default::default()
    };
    let mut pid = Pid::new(
        PidGains {
            kp: 0.0,
            ki: 0.0,
            kd,
        },
        opts,
    )
    .unwrap();
    // A reference step moves nothing: the output stays 0.
    assert_abs_diff_eq!(pid.update(dt(h), 0.0, 0.0), 0.0);
    assert_abs_diff_eq!(pid.update(dt(h), 5.0, 0.0), 0.0);
    pid.reset();
    let mut worst: f64 = 0.0;
    for k in 0..2000 {
        let t = k as f64 * h;
        let u = pid.update(dt(h), 0.0, v * t);
        worst = worst.max((u + kd * v * (1.0 - (-t / tf).exp())).abs());
    }
    assert!(worst < 2e-3 * kd * v, "derivative filter error {worst}");
}

fn saturating_pi(anti_windup: AntiWindup) -> Pid {
    let opts = PidOptions {
        anti_windup,
        output_limits: Some(Limits::new(-1.0, 1.0).unwrap()),
        ..Default::default()
    };
    Pid::new(
        PidGains {
            kp: 0.5,
            ki: 2.0,
            kd: 0.0,
        },
        opts,
    )
    .unwrap()
}

#[test]
fn analytic_integrator_windup_without_protection_grows_linearly() {
    let (e, h, n) = (4.0, 0.01, 500);
    let mut pid = saturating_pi(AntiWindup::None);
    for _ in 0..n {
        assert_abs_diff_eq!(pid.update(dt(h), e, 0.0), 1.0);
    }
    // I = ki e t.
    assert_abs_diff_eq!(pid.integrator(), 2.0 * e * h * n as f64, epsilon = 1e-9);
}

#[test]
fn analytic_clamping_stops_the_integrator_at_saturation() {
    // kp e = 2 already saturates (hi = 1): the integrator must not move at all.
    let (e, h) = (4.0, 0.01);
    let mut pid = saturating_pi(AntiWindup::Clamping);
    for _ in 0..500 {
        assert_abs_diff_eq!(pid.update(dt(h), e, 0.0), 1.0);
    }
    assert_abs_diff_eq!(pid.integrator(), 0.0);
    // Small error: integrates until v reaches hi, then stops within one increment ki e h.
    let mut pid = saturating_pi(AntiWindup::Clamping);
    let e = 0.5;
    for _ in 0..2000 {
        pid.update(dt(h), e, 0.0);
    }
    let bound = 1.0 - 0.5 * e + 2.0 * e * h;
    assert!(
        pid.integrator() <= bound + 1e-12,
        "integrator {} above {bound}",
        pid.integrator()
    );
    assert!(pid.integrator() >= 1.0 - 0.5 * e - 1e-12);
    // Recovery: error reversal brings the output off the limit at once.
    assert!(pid.update(dt(h), -0.5, 0.0) < 1.0);
}

#[test]
fn analytic_back_calculation_converges_to_its_fixed_point() {
    // Saturated with constant e: I_{k+1} = I_k + ki h e + beta (hi − kp e − I_k), beta = 1 − e^{−h/T_t},
    // fixed point I* = hi − kp e + ki h e / beta (→ hi − kp e + ki T_t e as h → 0).
    let (e, h, tt) = (4.0, 0.01, 0.2);
    let mut pid = saturating_pi(AntiWindup::BackCalculation {
        tracking_time_s: tt,
    });
    for _ in 0..2000 {
        assert_abs_diff_eq!(pid.update(dt(h), e, 0.0), 1.0);
    }
    let beta = 1.0 - (-h / tt).exp();
    let fixed = 1.0 - 0.5 * e + 2.0 * h * e / beta;
    assert_abs_diff_eq!(pid.integrator(), fixed, epsilon = 1e-9);
    // The tracking part ki h e / beta against ki T_t e: relative gap ~ h/(2 T_t) = 2.5 %.
    let tracking = pid.integrator() - (1.0 - 0.5 * e);
    let continuous = 2.0 * tt * e;
    assert_abs_diff_eq!(tracking, continuous, epsilon = h / tt * continuous);
}

#[test]
fn analytic_bumpless_engage_gives_no_output_jump() {
    let opts = PidOptions {
        output_limits: Some(Limits::symmetric(0.3).unwrap()),
        ..Default::default()
    };
    let mut pid = Pid::new(
        PidGains {
            kp: -0.05,
            ki: -0.25,
            kd: -0.05,
        },
        opts,
    )
    .unwrap();
    let (r, y, u_now) = (0.4, 0.1, 0.123);
    pid.engage(r, y, u_now);
    assert_abs_diff_eq!(pid.update(dt(0.01), r, y), u_now, epsilon = 1e-15);
    // Next samples move by O(dt) only.
    let u1 = pid.update(dt(0.01), r, y + 1e-4);
    assert!((u1 - u_now).abs() < 1e-3, "jump {}", u1 - u_now);
    // Engaging outside the limits clamps.
    pid.engage(r, y, 1.0);
    assert_abs_diff_eq!(pid.update(dt(0.01), r, y), 0.3, epsilon = 1e-15);
}

#[test]
fn analytic_actuator_step_is_one_minus_exp_at_sample_times() {
    let tau = 0.1;
    let mut act = Actuator::new(ActuatorOptions {
        time_constant_s: tau,
        ..Default::default()
    })
    .unwrap();
    for h in [0.001, 0.01, 0.037] {
        act.reset();
        for k in 1..=200 {
            let x = act.step(dt(h), 1.0);
            assert_abs_diff_eq!(x, 1.0 - (-(k as f64) * h / tau).exp(), epsilon = 1e-12);
        }
    }
}

#[test]
fn analytic_rate_limited_actuator_step_is_ramp_then_exponential() {
    // From 0 to 1 with R tau < 1: at rate R until t1 = (1 − R tau)/R, then 1 − R tau e^{−(t − t1)/tau}.
    let (tau, rate, h) = (0.1, 2.0, 0.01);
    let opts = ActuatorOptions {
        time_constant_s: tau,
        rate_limit_per_s: Some(rate),
        ..Default::default()
    };
    let mut act = Actuator::new(opts).unwrap();
    let t1 = (1.0 - rate * tau) / rate;
    let mut prev = 0.0;
    for k in 1..=150 {
        let t = k as f64 * h;
        let x = act.step(dt(h), 1.0);
        let expect = if t <= t1 {
            rate * t
        } else {
            1.0 - rate * tau * (-(t - t1) / tau).exp()
        };
        assert_abs_diff_eq!(x, expect, epsilon = 1e-12);
        assert!(x - prev <= rate * h + 1e-12);
        prev = x;
    }
}

#[test]
fn analytic_actuator_position_limit_holds() {
    let opts = ActuatorOptions {
        position_limits: Some(Limits::new(-0.2, 0.3).unwrap()),
        ..Default::default()
    };
    let mut act = Actuator::new(opts).unwrap();
    for _ in 0..500 {
        assert!(act.step(dt(0.01), 10.0) <= 0.3);
    }
    assert_abs_diff_eq!(act.position(), 0.3, epsilon = 1e-12);
    act.set_position(-5.0).unwrap();
    assert_abs_diff_eq!(act.position(), -0.2);
}

#[test]
fn analytic_heading_error_wraps_and_derivative_sees_no_spike_at_pi() {
    let opts = PidOptions {
        error_kind: ErrorKind::Angle,
        derivative_filter: DerivativeFilter::TimeConstant(0.0),
        ..Default::default()
    };
    let mut pid = Pid::new(
        PidGains {
            kp: 1.0,
            ki: 0.0,
            kd: 1.0,
        },
        opts,
    )
    .unwrap();
    // Reference just past +pi, measurement just below: the error is small and positive.
    assert_abs_diff_eq!(pid.error(PI - 0.05, -PI + 0.05), -0.1, epsilon = 1e-12);
    assert_abs_diff_eq!(pid.error(-PI + 0.05, PI - 0.05), 0.1, epsilon = 1e-12);
    // Measurement crosses +pi → −pi at 0.2 rad/s: the derivative term stays −kd * 0.2.
    let h = 0.01;
    let mut psi = PI - 0.01;
    pid.update(dt(h), PI, psi);
    for _ in 0..10 {
        psi = wrap_angle(psi + 0.2 * h);
        pid.update(dt(h), PI, psi);
        assert_abs_diff_eq!(pid.derivative_term(), -0.2, epsilon = 1e-9);
    }
}

#[test]
fn analytic_displacement_autopilot_step_matches_ka_over_s_plus_10() {
    // delta = −K_a/(s + 10) e, unit error step: delta(t) = −(K_a/10)(1 − e^{−10 t}); the ZOH
    // equivalent is exact at the samples, one sample late in the index (strictly proper).
    for ka in [0.3, 1.5, 3.0] {
        // thesis ch.4 sec.7.1 step-response gains
        let mut ap = DisplacementAutopilot::thesis(ka).unwrap();
        assert_abs_diff_eq!(ap.unity_servo_gain(), -ka / 10.0);
        let h = 0.01;
        for k in 0..300 {
            let d = ap.update(dt(h), 1.0, 0.0);
            let t = k as f64 * h;
            assert_abs_diff_eq!(d, -(ka / 10.0) * (1.0 - (-10.0 * t).exp()), epsilon = 1e-12);
        }
    }
}

#[test]
fn analytic_wrap_angle_range() {
    assert_abs_diff_eq!(wrap_angle(PI), PI);
    assert_abs_diff_eq!(wrap_angle(-PI), PI, epsilon = 1e-15);
    assert_abs_diff_eq!(wrap_angle(7.0 * PI / 2.0), -PI / 2.0, epsilon = 1e-12);
    assert_abs_diff_eq!(wrap_angle(0.0), 0.0);
}
