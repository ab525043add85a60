//! Integrators generic over a [`System`]: forward Euler, classic RK4, adaptive
//! Dormand-Prince 5(4). Every stage re-evaluates the model.

use nalgebra::SVector;

use crate::DynamicsError;

/// A continuous-time system `x' = f(t, x, u)` with the input held over a step.
pub trait System<const N: usize> {
    /// The input held constant over a step.
    type Input;
    /// The state derivative.
    ///
    /// # Errors
    /// Whatever the model refuses to evaluate.
    fn derivative(
        &self,
        t_s: f64,
        x: &SVector<f64, N>,
        u: &Self::Input,
    ) -> Result<SVector<f64, N>, DynamicsError>;
}

impl<S: System<N> + ?Sized, const N: usize> System<N> for &S {
    type Input = S::Input;
    #[inline(always)]
    fn derivative(
        &self,
        t_s: f64,
        x: &SVector<f64, N>,
        u: &Self::Input,
    ) -> Result<SVector<f64, N>, DynamicsError> {
        (**self).derivative(t_s, x, u)
    }
}

fn check_dt(dt_s: f64) -> Result<(), DynamicsError> {
    if dt_s.is_finite() && dt_s > 0.0 {
        Ok(())
    } else {
        Err(DynamicsError::BadStep { dt_s })
    }
}

/// The largest [`DormandPrinceOptions::max_steps`] accepted: 1e9 attempts (minutes of
/// computing), the bound on the work of one [`dormand_prince`] call.
pub const MAX_ADAPTIVE_STEPS: usize = 1_000_000_000;

/// Options of the adaptive Dormand-Prince 5(4) integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DormandPrinceOptions {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Smallest step before giving up, s.
    pub min_dt_s: f64,
    /// Largest step, s (positive and finite).
    pub max_dt_s: f64,
    /// Most steps (accepted and rejected) in one call, at most [`MAX_ADAPTIVE_STEPS`].
    pub max_steps: usize,
}

impl Default for DormandPrinceOptions {
    fn default() -> Self {
        DormandPrinceOptions {
            rtol: 1e-8,
            atol: 1e-10,
            min_dt_s: 1e-10,
            max_dt_s: 0.1,
            max_steps: 1_000_000,
        }
    }
}

/// Counts of one adaptive integration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AdaptiveStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// The step the controller would take next, s.
    pub next_dt_s: f64,
}

/// How to advance a system by one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Integrator {
    /// Forward Euler (first order).
    Euler,
    /// Classic fourth-order Runge-Kutta.
    #[default]
    Rk4,
    /// Adaptive Dormand-Prince 5(4) over each step (sub-steps as the tolerance needs).
    DormandPrince45(DormandPrinceOptions),
}

impl Integrator {
    /// Advances `x` from `t_s` by `dt_s` with the input `u` held.
    ///
    /// # Errors
    /// A bad step, the model's own errors, or an adaptive step that cannot meet its tolerance.
    pub fn step<S: System<N>, const N: usize>(
        &self,
        sys: &S,
        t_s: f64,
        x: &SVector<f64, N>,
        u: &S::Input,
        dt_s: f64,
    ) -> Result<SVector<f64, N>, DynamicsError> {
        check_dt(dt_s)?;
        match self {
            Integrator::Euler => Ok(x + sys.derivative(t_s, x, u)? * dt_s),
            Integrator::Rk4 => rk4(sys, t_s, x, u, dt_s),
            Integrator::DormandPrince45(o) => {
                dormand_prince(sys, t_s, x, u, t_s + dt_s, dt_s, o).map(|(x, _)| x)
            }
        }
    }
}

/// One classic RK4 step.
///
/// # Errors
/// The model's own errors.
#[inline]
pub fn rk4<S: System<N>, const N: usize>(
    sys: &S,
    t: f64,
    x: &SVector<f64, N>,
    u: &S::Input,
    h: f64,
) -> Result<SVector<f64, N>, DynamicsError> {
    let k1 = sys.derivative(t, x, u)?;
    let k2 = sys.derivative(t + 0.5 * h, &(x + k1 * (0.5 * h)), u)?;
    let k3 = sys.derivative(t + 0.5 * h, &(x + k2 * (0.5 * h)), u)?;
    let k4 = sys.derivative(t + h, &(x + k3 * h), u)?;
    Ok(x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0))
}

// Dormand-Prince 5(4) tableau (Dormand & Prince 1980; Hairer, Norsett & Wanner, Table 5.2).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// One Dormand-Prince attempt: the 5th-order solution and the RMS error norm scaled by
/// `atol + rtol |x|` (accept when <= 1).
///
/// # Errors
/// The model's own errors.
pub fn dormand_prince_attempt<S: System<N>, const N: usize>(
    sys: &S,
    t: f64,
    x: &SVector<f64, N>,
    u: &S::Input,
    h: f64,
    options: &DormandPrinceOptions,
) -> Result<(SVector<f64, N>, f64), DynamicsError> {
    let mut k = [SVector::<f64, N>::zeros(); 7];
    for s in 0..7 {
        let mut xs = *x;
        for (j, kj) in k.iter().enumerate().take(s) {
            xs += kj * (A[s][j] * h);
        }
        k[s] = sys.derivative(t + C[s] * h, &xs, u)?;
    }
    let mut x5 = *x;
    let mut err = SVector::<f64, N>::zeros();
    for s in 0..7 {
        x5 += k[s] * (B5[s] * h);
        err += k[s] * ((B5[s] - B4[s]) * h);
    }
    let mut sum = 0.0;
    for i in 0..N {
        let scale = options.atol + options.rtol * x[i].abs().max(x5[i].abs());
        sum += (err[i] / scale).powi(2);
    }
    Ok((x5, (sum / N as f64).sqrt()))
}

/// Adaptive Dormand-Prince 5(4) from `t0` to `t1`, starting with step `h0`; at most
/// `options.max_steps` attempts.
///
/// # Errors
/// A bad step, tolerance, step bound or interval (non-finite, or `t1 < t0`), `max_steps`
/// beyond [`MAX_ADAPTIVE_STEPS`] ([`DynamicsError::CapExceeded`]), the model's own errors,
/// step-size underflow, too many steps.
pub fn dormand_prince<S: System<N>, const N: usize>(
    sys: &S,
    t0: f64,
    x0: &SVector<f64, N>,
    u: &S::Input,
    t1: f64,
    h0: f64,
    options: &DormandPrinceOptions,
) -> Result<(SVector<f64, N>, AdaptiveStats), DynamicsError> {
    check_dt(h0)?;
    for (name, value) in [
        ("rtol", options.rtol),
        ("atol", options.atol),
        ("min_dt_s", options.min_dt_s),
        // Zero, negative or NaN: the steps would never reach t1.
        ("max_dt_s", options.max_dt_s),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(DynamicsError::BadParameter { name, value });
        }
    }
    if options.max_steps > MAX_ADAPTIVE_STEPS {
        return Err(DynamicsError::CapExceeded {
            what: "Dormand-Prince max_steps",
            size: options.max_steps as f64,
            cap: MAX_ADAPTIVE_STEPS as u64,
        });
    }
    if !(t0.is_finite() && t1.is_finite() && t1 >= t0) {
        return Err(DynamicsError::BadRange {
            name: "dormand_prince [t0, t1]",
            min: t0,
            max: t1,
            reason: "the interval must be finite with t1 >= t0",
        });
    }
    let mut stats = AdaptiveStats::default();
    let (mut t, mut x) = (t0, *x0);
    let mut h = h0.min(options.max_dt_s).min(t1 - t0);
    while t < t1 {
        if stats.accepted + stats.rejected >= options.max_steps {
            return Err(DynamicsError::TooManySteps {
                max_steps: options.max_steps,
                time_s: t,
            });
        }
        let last = t + h >= t1;
        let step = if last { t1 - t } else { h };
        let (xn, e) = dormand_prince_attempt(sys, t, &x, u, step, options)?;
        let factor = if e == 0.0 {
            5.0
        } else {
            (0.9 * e.powf(-0.2)).clamp(0.2, 5.0)
        };
        if e <= 1.0 {
            stats.accepted += 1;
            t = if last { t1 } else { t + step };
            x = xn;
            h = (step * factor).min(options.max_dt_s);
            stats.next_dt_s = h;
        } else {
            stats.rejected += 1;
            h = step * factor.min(1.0);
            if h < options.min_dt_s {
                return Err(DynamicsError::StepSizeUnderflow {
                    time_s: t,
                    dt_s: h,
                    min_dt_s: options.min_dt_s,
                });
            }
        }
    }
    Ok((x, stats))
}
