//! Design checks on OUR model: the pitch and altitude loops of thesis ch.4 sec.7.1-7.2 and
//! Table 4.7 closed around the linearisation of our nonlinear 6-DOF model
//! (`mav_linear::nonlinear::linearize_trim` at the `mav-trim` level trim, 15 m/s, 100 m,
//! longitudinal cut `u, w, q, theta (, h)`, input delta_HT). Our model is consistent (tail and
//! stator authority with n^2 from the trim) where the thesis's derivatives used a smaller
//! constant N_d (docs/model.md#i2).
//!
//! Checks, as on the thesis's model (tests/design_linear.rs): closed-loop poles (mav-linear,
//! continuous), and the step response of the discrete loop as implemented here (100 Hz, servo
//! 1/(0.1 s + 1) at 1 kHz, exact ZOH of the linear plant): stable, settled, overshoot.

use mav_aero::thesis::thesis_mav;
use mav_control::{Actuator, ActuatorOptions, Controller, PidGains, SampleTime, thesis};
use mav_dynamics::Aircraft;
use mav_dynamics::environment::{Calm, ConstantDensity};
use mav_linear::models::LongitudinalOptions;
use mav_linear::nonlinear::{LinearizeOptions, linearize_trim};
use mav_linear::root_locus::{
    closed_loop, closed_loop_poles, imaginary_axis_crossings, thesis_loop,
};
use mav_linear::{C64, StateSpace, TransferFunction};
use mav_trim::{TrimCondition, TrimOptions, trim};

mod common;
use common::{H, THETA, continuous_step, max_re, simulate, worst_gap};

/// Our model's longitudinal linearisation at the level trim (with or without `h`).
fn our_model(altitude: bool) -> StateSpace {
    let v = thesis_mav();
    let ac = Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL);
    let p = trim(
        &ac,
        &TrimCondition::level(mav_trim::Level {
            airspeed_mps: 15.0,
            altitude_m: 100.0,
        }),
        &TrimOptions::default(),
    )
    .unwrap();
    linearize_trim(&ac, &p, &LinearizeOptions::default())
        .unwrap()
        .longitudinal(LongitudinalOptions { altitude })
        .unwrap()
}

fn plant_tf(output: &str) -> TransferFunction {
    our_model(output == "h")
        .transfer_function_by_label("delta_ht", output)
        .unwrap()
}

/// Step figures: (settling time to `band` of the target, overshoot fraction, final value).
fn figures(y: &[(f64, f64)], target: f64, band: f64) -> (f64, f64, f64) {
    let ts = y
        .iter()
        .rev()
        .find(|p| (p.1 - target).abs() > band * target.abs())
        .map_or(0.0, |p| p.0);
    let peak = y
        .iter()
        .map(|p| p.1 / target)
        .fold(f64::NEG_INFINITY, f64::max);
    (ts, (peak - 1.0).max(0.0), y[y.len() - 1].1)
}

/// PD `kp + kd s` (PidGains, rad per m) in the `K_a` convention of `thesis_loop`
/// (`C_ka = -10 (kp + kd s)`), and the derivative-on-measurement prefilter `kp/(kp + kd s)`.
fn pd_ka(g: PidGains) -> (TransferFunction, TransferFunction) {
    let (kp, kd) = (-10.0 * g.kp, -10.0 * g.kd);
    let c = TransferFunction::new(kd, vec![C64::new(-kp / kd, 0.0)], vec![]).unwrap();
    let pre = TransferFunction::new(kp / kd, vec![], vec![C64::new(-kp / kd, 0.0)]).unwrap();
    (c, pre)
}

/// Altitude PD gains designed on our model (root locus of the PD shape `kd (s + z)` on
/// `K_a/(s + 10) (-G_h)`): zero at z = 1.2 rad/s, kd = 0.08 (K_a convention), i.e.
/// kp = -0.0096 rad/m, kd = -0.008 rad s/m. Chosen for a 2 % settling near the thesis
/// model's with Table 4.7 (17.7 s) while keeping a gain margin above 5 (14 dB).
const OUR_ALTITUDE_GAINS: PidGains = PidGains {
    kp: -0.0096,
    ki: 0.0,
    kd: -0.008,
};

/// The pitch loop on our model: the displacement autopilot's short-period crossing, the
/// sec.7.1 PID (P 1.5 chosen, I 0.4, D 0.1 in the K_a convention) closed-loop poles and its
/// discrete 0.1 rad step: stable, no RHP crossing at any loop gain, settles to 2 % within
/// 30 s, overshoot < 5 %, no steady-state error.
#[test]
fn req_our_model_pitch_loop_poles_and_step() {
    let l = thesis_loop(&plant_tf("theta"));
    // The short period enters the RHP at K_a = 6.14 on our model (thesis model: 6.54).
    let crossing = imaginary_axis_crossings(&l).unwrap()[0].gain;
    eprintln!("our model: pitch K_a crossing {crossing}");
    assert!(crossing > 5.0 && crossing < 7.0, "{crossing}");
    let c = TransferFunction::from_coefficients(&[0.1, 1.5, 0.4], &[1.0, 0.0]).unwrap();
    let lc = l.series(&c);
    let poles = closed_loop_poles(&lc, 1.0).unwrap();
    eprintln!("our model: pitch PID closed-loop poles {poles:?}");
    assert_eq!(poles.len(), 6);
    assert!(max_re(&poles) < -0.1, "slowest {}", max_re(&poles));
    // No crossing at any loop-gain multiple: the PID keeps its margin on our model.
    assert!(imaginary_axis_crossings(&lc).unwrap().is_empty());
    let pre = TransferFunction::from_coefficients(&[1.5, 0.4], &[0.1, 1.5, 0.4]).unwrap();
    let reference_tf = closed_loop(&lc, 1.0).unwrap().series(&pre);
    let mut pid = thesis::pitch_loop();
    let mut servo = Actuator::new(ActuatorOptions::default()).unwrap();
    let dt = SampleTime::from_hz(100.0).unwrap();
    let step = 0.1;
    let y = simulate(
        &our_model(true),
        THETA,
        40.0,
        |y| pid.update(dt, step, y),
        Some(&mut servo),
    );
    let reference: Vec<f64> = continuous_step(&reference_tf, &y)
        .iter()
        .map(|v| v * step)
        .collect();
    let gap = worst_gap(&y, 1.0, &reference) / step;
    let (ts, overshoot, fin) = figures(&y, step, 0.02);
    eprintln!(
        "our model: pitch PID step: ts {ts} s, overshoot {overshoot}, final {fin}, gap {gap}"
    );
    assert!(gap < 0.03, "discrete vs continuous: {gap} of the step"); // 100 Hz, T_f: 3 %
    assert!(ts < 30.0, "settling {ts} s");
    assert!(overshoot < 0.05, "overshoot {overshoot}");
    assert!((fin - step).abs() < 0.01 * step, "final {fin}");
}

/// The altitude loop on our model: the displacement autopilot's phugoid crossing, the Table
/// 4.7 PD's closed-loop poles, gain margin and discrete 1 m step, then the same for the PD
/// designed on our model ([`OUR_ALTITUDE_GAINS`]). Table 4.7 stays stable with a wide margin
/// but settles about twice as slowly as on the thesis's model (35.6 s against 17.7 s).
#[test]
fn req_our_model_altitude_loop_table_4_7_and_our_design() {
    let l = thesis_loop(&plant_tf("h"));
    // The phugoid goes unstable at K_a = 0.087 on our model (thesis model: 0.0604).
    let crossing = imaginary_axis_crossings(&l).unwrap()[0].gain;
    eprintln!("our model: altitude K_a crossing {crossing}");
    assert!(crossing > 0.0604, "{crossing}");
    let dt = SampleTime::from_hz(100.0).unwrap();
    let mut results = Vec::new();
    for (name, gains) in [
        ("Table 4.7", thesis::ALTITUDE_GAINS),
        ("ours", OUR_ALTITUDE_GAINS),
    ] {
        let (c, pre) = pd_ka(gains);
        let lc = l.series(&c);
        let poles = closed_loop_poles(&lc, 1.0).unwrap();
        let margin = imaginary_axis_crossings(&lc).unwrap()[0].gain;
        let reference_tf = closed_loop(&lc, 1.0).unwrap().series(&pre);
        let mut pid = thesis::altitude_loop();
        pid.set_gains(gains).unwrap();
        let mut servo = Actuator::new(ActuatorOptions::default()).unwrap();
        let y = simulate(
            &our_model(true),
            H,
            60.0,
            |y| pid.update(dt, 1.0, y),
            Some(&mut servo),
        );
        let gap = worst_gap(&y, 1.0, &continuous_step(&reference_tf, &y));
        let (ts, overshoot, fin) = figures(&y, 1.0, 0.02);
        eprintln!(
            "our model, altitude PD {name}: poles {poles:?}\n  gain margin {margin}, ts {ts} s, \
             overshoot {overshoot}, final {fin}, gap {gap} m"
        );
        assert!(max_re(&poles) < 0.0, "{name}: unstable {poles:?}");
        assert!(margin > 4.0, "{name}: gain margin {margin}");
        assert!(gap < 0.02, "{name}: discrete vs continuous {gap} m"); // 100 Hz, T_f: 2 %
        assert!(overshoot < 0.05, "{name}: overshoot {overshoot}");
        assert!((fin - 1.0).abs() < 0.01, "{name}: final {fin}");
        results.push((max_re(&poles), ts));
    }
    let ((re_t47, ts_t47), (re_ours, ts_ours)) = (results[0], results[1]);
    // Table 4.7: slowest pole -0.089 (ours), 2 % settling 35.6 s (1 s: sampled at 100 Hz).
    assert!((re_t47 + 0.0887).abs() < 0.002, "{re_t47}");
    assert!((ts_t47 - 35.6).abs() < 1.0, "{ts_t47}");
    // Our design: faster (slowest pole below -0.11) and settles within 25 s.
    assert!(re_ours < -0.11, "{re_ours}");
    assert!(ts_ours < 25.0, "{ts_ours}");
}
