//! Shared by the design checks on the thesis's linear model (tests/design_linear.rs) and on
//! our model's linearisation (tests/design_nonlinear.rs): the discrete loop as implemented
//! here (controller at 100 Hz, optional servo at 1 kHz, exact ZOH of the linear plant at
//! 1 kHz) and its comparison with the continuous closed loop of `mav-linear`.

use mav_control::{Actuator, SampleTime, Siso};
use mav_linear::time::Discrete;
use mav_linear::{C64, StateSpace, TransferFunction};

/// Index of theta in the longitudinal state `u, w, q, theta (, h)`.
pub(crate) const THETA: usize = 3;
/// Index of h in the longitudinal state with altitude.
pub(crate) const H: usize = 4;
/// Plant step, s (exact ZOH of the linear model).
pub(crate) const PHYSICS_DT: f64 = 1e-3;
/// Plant steps per controller sample: the controller runs at 100 Hz.
pub(crate) const CONTROL_EVERY: usize = 10;

/// The largest real part of `p` (the slowest pole).
pub(crate) fn max_re(p: &[C64]) -> f64 {
    p.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
}

/// Run the discrete loop on `sys`: `control(y_k)` every 10 ms gives a surface command;
/// `servo` (if any) turns it into the deflection at 1 kHz; the plant is the exact ZOH of
/// `sys` at 1 kHz. Returns (t, y) of state `output` at the controller's samples.
pub(crate) fn simulate(
    sys: &StateSpace,
    output: usize,
    t_final: f64,
    mut control: impl FnMut(f64) -> f64,
    mut servo: Option<&mut Actuator>,
) -> Vec<(f64, f64)> {
    let disc = Discrete::zoh(sys, PHYSICS_DT).unwrap();
    let n = sys.n_states();
    let mut x = vec![0.0; n];
    let mut next = vec![0.0; n];
    let mut cmd = 0.0;
    let dt_phys = SampleTime::new(PHYSICS_DT).unwrap();
    let steps = (t_final / PHYSICS_DT).round() as usize;
    let mut out = Vec::with_capacity(steps / CONTROL_EVERY + 1);
    for k in 0..=steps {
        let y = x[output];
        if k % CONTROL_EVERY == 0 {
            out.push((k as f64 * PHYSICS_DT, y));
            cmd = control(y);
        }
        let delta = match servo.as_deref_mut() {
            Some(s) => s.step(dt_phys, cmd),
            None => cmd,
        };
        for (i, ni) in next.iter_mut().enumerate() {
            *ni = (0..n).map(|j| disc.phi[(i, j)] * x[j]).sum::<f64>() + disc.gamma[(i, 0)] * delta;
        }
        std::mem::swap(&mut x, &mut next);
    }
    out
}

/// Continuous step response of `tf` sampled at the times of `ours`.
pub(crate) fn continuous_step(tf: &TransferFunction, ours: &[(f64, f64)]) -> Vec<f64> {
    let t_final = ours[ours.len() - 1].0;
    tf.to_state_space()
        .unwrap()
        .step(0, t_final, ours.len())
        .unwrap()
        .y[0]
        .clone()
}

/// Largest `|amplitude (y - r)|` between our samples and the `reference` at the same times
/// (computed as `|y amplitude - r amplitude|`).
pub(crate) fn worst_gap(ours: &[(f64, f64)], amplitude: f64, reference: &[f64]) -> f64 {
    ours.iter()
        .zip(reference)
        .map(|(&(_, y), &r)| (y * amplitude - r * amplitude).abs())
        .fold(0.0, f64::max)
}
