//! Design checks on the thesis's linear model (ch.4 sec.7, Figs 4.5-4.8, 4.11-4.12): the
//! thesis loops as implemented here (discrete, 100 Hz) closed around the linear model of
//! Table 4.2 (M_u as printed, eq. 4.37 with h' = V theta − w), against the continuous closed
//! loop computed independently by `mav-linear` (root locus, closed-loop poles, exact-ZOH step).

use mav_control::{
    Actuator, ActuatorOptions, Controller, DisplacementAutopilot, SampleTime, thesis,
};
use mav_linear::models::{LongitudinalOptions, longitudinal_model};
use mav_linear::root_locus::{
    closed_loop, closed_loop_poles, imaginary_axis_crossings, thesis_loop,
};
use mav_linear::{C64, MuConvention, StateSpace, TransferFunction};

mod common;
use common::{H, THETA, continuous_step, max_re, simulate, worst_gap};

fn model() -> StateSpace {
    let d = mav_linear::thesis::table_4_2(MuConvention::AsPrinted);
    longitudinal_model(
        &d,
        &mav_linear::thesis::reference_condition(),
        LongitudinalOptions { altitude: true },
    )
    .unwrap()
}

/// Plant transfer function to `output`; theta comes from the 4-state model (the altitude state
/// is unobservable from theta and would leave an uncancelled pole-zero pair at 0).
fn plant_tf(output: &str) -> TransferFunction {
    let d = mav_linear::thesis::table_4_2(MuConvention::AsPrinted);
    let opts = LongitudinalOptions {
        altitude: output == "h",
    };
    let sys = longitudinal_model(&d, &mav_linear::thesis::reference_condition(), opts).unwrap();
    sys.transfer_function_by_label("delta_ht", output).unwrap()
}

/// Last time `y` is outside 2 % of `target`.
fn settling_2pc(t: &[f64], y: &[f64], target: f64) -> f64 {
    t.iter()
        .zip(y)
        .rev()
        .find(|&(_, &v)| (v - target).abs() > 0.02 * target.abs())
        .map_or(0.0, |(&t, _)| t)
}

/// The loop `C_ka(s) (−G(s))/(s + 10)` for a controller `C_ka` in the `K_a` convention.
fn loop_with(plant: &TransferFunction, controller: &TransferFunction) -> TransferFunction {
    thesis_loop(plant).series(controller)
}

#[test]
fn val_thesis_pitch_displacement_autopilot_root_locus_and_steps() {
    let l = thesis_loop(&plant_tf("theta"));
    // thesis sec.7.1: the short period enters the RHP at K_a "about 6.5" (2 %: reproduced 6.541).
    let crossing = imaginary_axis_crossings(&l).unwrap()[0].gain;
    assert!(
        (crossing - 6.5).abs() < 0.02 * 6.5,
        "crossing at K_a = {crossing}"
    );
    // Figs 4.5-4.6: K_a = 0.3, 1.5, 3 are stable; our discrete block follows the continuous
    // closed loop. Tolerance 4 % of the step: the block runs at 100 Hz and holds its output
    // (half a sample of extra lag against a 10 rad/s short period).
    let step = 0.1; // rad, the thesis's simulated pitch step (ch.5 sec.3)
    for ka in [0.3, 1.5, 3.0] {
        assert!(max_re(&closed_loop_poles(&l, ka).unwrap()) < 0.0);
        let mut ap = DisplacementAutopilot::thesis(ka).unwrap();
        let dt = SampleTime::from_hz(100.0).unwrap();
        let ours = simulate(&model(), THETA, 10.0, |y| ap.update(dt, step, y), None);
        let reference = continuous_step(&closed_loop(&l, ka).unwrap(), &ours);
        let gap = worst_gap(
            &ours,
            1.0,
            &reference.iter().map(|v| v * step).collect::<Vec<_>>(),
        ) / step;
        eprintln!("K_a = {ka}: worst gap {gap} of the step");
        assert!(gap < 0.04, "K_a = {ka}: worst gap {gap} of the step");
    }
}

#[test]
fn val_thesis_altitude_loop_stability_limit_and_table_4_7_pd_step() {
    let g = plant_tf("h");
    // thesis sec.7.2: the phugoid goes unstable for K_a > 0.062 (5 %: reproduced 0.0604).
    let crossing = imaginary_axis_crossings(&thesis_loop(&g)).unwrap()[0].gain;
    assert!(
        (crossing - 0.062).abs() < 0.05 * 0.062,
        "crossing at K_a = {crossing}"
    );
    // Table 4.7 PD (-0.004, -0.005) = K_a-convention 0.04 + 0.05 s: stable on the thesis model.
    let pd = TransferFunction::new(0.05, vec![C64::new(-0.8, 0.0)], vec![]).unwrap();
    let l = loop_with(&g, &pd);
    assert!(max_re(&closed_loop_poles(&l, 1.0).unwrap()) < 0.0);
    // Derivative on measurement: y/r = [kp/(kp + kd s)] CL(s) = [0.8/(s + 0.8)] CL(s).
    let prefilter = TransferFunction::new(0.8, vec![], vec![C64::new(-0.8, 0.0)]).unwrap();
    let reference_tf = closed_loop(&l, 1.0).unwrap().series(&prefilter);
    // Our PD (derivative filter 0.01 s) + servo 1/(0.1 s + 1) at 1 kHz, 1 m altitude step.
    let mut pid = thesis::altitude_loop();
    let mut servo = Actuator::new(ActuatorOptions::default()).unwrap();
    let dt = SampleTime::from_hz(100.0).unwrap();
    let ours = simulate(
        &model(),
        H,
        40.0,
        |y| pid.update(dt, 1.0, y),
        Some(&mut servo),
    );
    let reference = continuous_step(&reference_tf, &ours);
    let gap = worst_gap(&ours, 1.0, &reference);
    eprintln!("altitude: worst gap {gap} m");
    assert!(gap < 0.02, "worst gap {gap} m of a 1 m step"); // 100 Hz sampling, T_f: 2 %
    // Settling to 2 %: docs/model.md#i15 reproduces 16 s for this PD on the linear model
    // (derivative on the error; the thesis says "about 10 s"). Check that with mav-linear
    // (1 s: the reproduction is quoted to 2 figures), then ours (derivative on the
    // measurement, slower by the prefilter) against its own continuous counterpart (0.5 s).
    let t: Vec<f64> = ours.iter().map(|p| p.0).collect();
    let on_error = continuous_step(&closed_loop(&l, 1.0).unwrap(), &ours);
    let ts_error = settling_2pc(&t, &on_error, 1.0);
    assert!(
        (ts_error - 16.0).abs() < 1.0,
        "derivative-on-error PD settles at {ts_error} s"
    );
    let y: Vec<f64> = ours.iter().map(|p| p.1).collect();
    let (ts_ours, ts_ref) = (settling_2pc(&t, &y, 1.0), settling_2pc(&t, &reference, 1.0));
    eprintln!(
        "settling: on error {ts_error} s, ours {ts_ours} s, continuous d-on-measurement {ts_ref} s"
    );
    assert!(
        (ts_ours - ts_ref).abs() < 0.5,
        "ours {ts_ours} s vs continuous {ts_ref} s"
    );
    assert!((ours[ours.len() - 1].1 - 1.0).abs() < 0.01); // free integrator in h: no offset
}

#[test]
fn val_thesis_pitch_pid_with_chosen_p_is_stable_and_tracks() {
    // thesis sec.7.1 PID: I 0.4, D 0.1 (K_a convention), P our K_a = 1.5:
    // C_ka = (0.1 s^2 + 1.5 s + 0.4)/s.
    let g = plant_tf("theta");
    let c = TransferFunction::from_coefficients(&[0.1, 1.5, 0.4], &[1.0, 0.0]).unwrap();
    let l = loop_with(&g, &c);
    let poles = closed_loop_poles(&l, 1.0).unwrap();
    assert!(
        max_re(&poles) < -0.1,
        "slowest closed-loop pole {}",
        max_re(&poles)
    );
    // y/r = [(kp s + ki)/(kd s^2 + kp s + ki)] CL(s) for derivative on measurement.
    let pre = TransferFunction::from_coefficients(&[1.5, 0.4], &[0.1, 1.5, 0.4]).unwrap();
    let reference_tf = closed_loop(&l, 1.0).unwrap().series(&pre);
    let mut pid = thesis::pitch_loop();
    let mut servo = Actuator::new(ActuatorOptions::default()).unwrap();
    let dt = SampleTime::from_hz(100.0).unwrap();
    let step = 0.1;
    let ours = simulate(
        &model(),
        THETA,
        40.0,
        |y| pid.update(dt, step, y),
        Some(&mut servo),
    );
    let reference = continuous_step(&reference_tf, &ours);
    let gap = worst_gap(
        &ours,
        1.0 / step,
        &reference.iter().map(|v| v * step).collect::<Vec<_>>(),
    );
    eprintln!("pitch PID: worst gap {gap} of the step, poles {poles:?}");
    assert!(gap < 0.03, "worst gap {gap} of the step"); // 100 Hz sampling, T_f: 3 %
    // Integral action: no steady-state error.
    assert!((ours[ours.len() - 1].1 - step).abs() < 0.01 * step);
}
