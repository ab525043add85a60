//! PID with derivative on measurement, filtered derivative, anti-windup and bumpless transfer.
//!
//! ```text
//! continuous law:  u = kp e + ki ∫ e dt − kd s/(T_f s + 1) y ,   e = r − y
//!                  (derivative on the measurement: a reference step gives no derivative kick)
//! discrete, sample k, dt held:
//!   D_k = (T_f D_{k−1} − kd (y_k − y_{k−1})) / (T_f + dt)      backward Euler (stable for all T_f ≥ 0)
//!   v_k = kp e_k + I_k + D_k ,   u_k = sat(v_k)
//!   I_{k+1} = I_k + ki dt e_k                                   (AntiWindup::None)
//!           = I_k + ki dt e_k, skipped while v_k is saturated and the step pushes further out
//!                                                               (AntiWindup::Clamping)
//!           = I_k + ki dt e_k + (1 − e^{−dt/T_t}) (u_k − v_k)   (AntiWindup::BackCalculation)
//! ```
//! The integrator `I` is kept in output units, so gains can change without a jump. The
//! back-calculation term is the exact decay of `I' = (u − v)/T_t` over one sample; its
//! steady state under saturation with a constant error is
//! `I* = hi − kp e − D + ki e dt / (1 − e^{−dt/T_t})` (→ `hi − kp e − D + ki T_t e` as dt → 0).
//!
//! In [`ErrorKind::Angle`] mode the error and the measurement increments are wrapped to
//! `(−pi, pi]` (heading loops), so crossing ±pi gives neither an error jump nor a derivative
//! spike.
//!
//! Non-finite input (a failed sensor's NaN or infinity) never reaches the state: an update
//! with a non-finite reference or measurement, or one whose new state or output would not be
//! finite, changes nothing and returns the last output (held). The following samples continue
//! as if the bad one had never come, bit for bit. [`Pid::engage`] with a non-finite argument
//! changes nothing either. Gains, filter constants and limits are validated finite when set,
//! so the state stays finite whatever the inputs.

use crate::block::{Controller, Limits, Reset, SampleTime, wrap_angle};
use crate::error::{ControlError, Result, finite, positive, time_constant};
use crate::math::exp_m1;

/// The three gains, in output units per unit of error (`delta = K (ref − y)`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidGains {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain, per second.
    pub ki: f64,
    /// Derivative gain, seconds.
    pub kd: f64,
}

/// How the derivative is low-pass filtered (first order, time constant `T_f`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DerivativeFilter {
    /// `T_f` in seconds (`0` = unfiltered backward difference).
    /// Simulink's PID block with filter coefficient `N = 100` is `T_f = 1/N = 0.01 s`.
    TimeConstant(f64),
    /// `T_f = T_d / N` with `T_d = kd / kp` (Åström & Hägglund's form; `N` typically 2-20).
    Ratio(f64),
}

impl Default for DerivativeFilter {
    /// `T_f = 0.01 s`, the Simulink PID block default (`N = 100`), the tool the thesis used.
    fn default() -> Self {
        Self::TimeConstant(0.01)
    }
}

/// Anti-windup scheme, active only when output limits are set.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum AntiWindup {
    /// No protection: the integrator keeps integrating while the output is saturated.
    None,
    /// Conditional integration: the integrator stops while the output is saturated and the
    /// next increment would push it further out.
    #[default]
    Clamping,
    /// Back-calculation: the integrator is driven back by `(u − v)/T_t` while saturated.
    BackCalculation {
        /// Tracking time constant `T_t`, s (> 0; Åström suggests `sqrt(T_i T_d)`).
        tracking_time_s: f64,
    },
}

/// How the error and measurement increments are formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ErrorKind {
    /// `e = r − y`.
    #[default]
    Linear,
    /// `e = wrap(r − y)`, `Δy = wrap(y_k − y_{k−1})`, wrap to `(−pi, pi]` (angles in rad).
    Angle,
}

/// Everything about a PID other than its gains.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidOptions {
    /// Derivative filter.
    pub derivative_filter: DerivativeFilter,
    /// Anti-windup scheme.
    pub anti_windup: AntiWindup,
    /// Output limits (`None`: unlimited).
    pub output_limits: Option<Limits>,
    /// Linear or angle error.
    pub error_kind: ErrorKind,
}

/// A discrete PID controller; see the [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    gains: PidGains,
    options: PidOptions,
    tf_s: f64,
    tt_s: f64,
    integrator: f64,
    derivative: f64,
    y_prev: f64,
    primed: bool,
    last_output: f64,
}

impl Pid {
    /// A PID with `gains` and `options`, state at zero.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`] for a non-finite gain, filter or tracking parameter;
    /// [`ControlError::NegativeTimeConstant`] for `T_f < 0`; [`ControlError::NotPositive`] for
    /// a filter ratio `N <= 0` or a tracking time `<= 0`; [`ControlError::FilterRatioUndefined`]
    /// when `N` is given but `kd / kp` is undefined or negative. (Limits are validated when the
    /// [`Limits`] value is built.)
    pub fn new(gains: PidGains, options: PidOptions) -> Result<Self> {
        finite("kp", gains.kp)?;
        finite("ki", gains.ki)?;
        finite("kd", gains.kd)?;
        let tf_s = match options.derivative_filter {
            DerivativeFilter::TimeConstant(tf) => {
                time_constant("derivative filter time constant", tf)?
            }
            DerivativeFilter::Ratio(n) => {
                positive("derivative filter ratio N", n)?;
                if gains.kd == 0.0 {
                    0.0
                } else {
                    let td = gains.kd / gains.kp;
                    if gains.kp == 0.0 || !td.is_finite() || td < 0.0 {
                        return Err(ControlError::FilterRatioUndefined {
                            kp: gains.kp,
                            kd: gains.kd,
                        });
                    }
                    // finite: a tiny N could still overflow T_d / N
                    finite("derivative filter time constant", td / n)?
                }
            }
        };
        let tt_s = match options.anti_windup {
            AntiWindup::BackCalculation { tracking_time_s } => {
                positive("tracking time", tracking_time_s)?
            }
            _ => f64::INFINITY,
        };
        Ok(Self {
            gains,
            options,
            tf_s,
            tt_s,
            integrator: 0.0,
            derivative: 0.0,
            y_prev: 0.0,
            primed: false,
            last_output: 0.0,
        })
    }

    /// The gains.
    #[must_use]
    pub fn gains(&self) -> PidGains {
        self.gains
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> PidOptions {
        self.options
    }

    /// The resolved derivative filter time constant `T_f`, s.
    #[must_use]
    pub fn derivative_time_constant_s(&self) -> f64 {
        self.tf_s
    }

    /// The integrator state (output units).
    #[must_use]
    pub fn integrator(&self) -> f64 {
        self.integrator
    }

    /// The filtered derivative term of the last update (output units).
    #[must_use]
    pub fn derivative_term(&self) -> f64 {
        self.derivative
    }

    /// The (limited) output of the last update that was not skipped (0 before the first):
    /// what an update with non-finite input returns.
    #[must_use]
    pub fn last_output(&self) -> f64 {
        self.last_output
    }

    /// Replace the gains, keeping the state (the integrator is in output units, so the output
    /// does not jump from the integral term). The derivative filter time constant is resolved
    /// again for the new gains.
    ///
    /// # Errors
    /// As [`Pid::new`]; on error nothing changes.
    pub fn set_gains(&mut self, gains: PidGains) -> Result<()> {
        let fresh = Self::new(gains, self.options)?;
        self.gains = gains;
        self.tf_s = fresh.tf_s;
        Ok(())
    }

    /// Replace the output limits (for instance when the trim the output is added to changes).
    pub fn set_output_limits(&mut self, limits: Option<Limits>) {
        self.options.output_limits = limits;
    }

    /// The error `r − y` (wrapped in angle mode).
    #[must_use]
    pub fn error(&self, reference: f64, measurement: f64) -> f64 {
        match self.options.error_kind {
            ErrorKind::Linear => reference - measurement,
            ErrorKind::Angle => wrap_angle(reference - measurement),
        }
    }

    /// Bumpless transfer: prepare the loop so that an [`update`](Controller::update) with this
    /// `reference` and `measurement` returns `current_output` (clamped into the output limits).
    ///
    /// The derivative filter restarts at zero with `measurement` as the previous sample and the
    /// integrator takes `current_output − kp e`. With `ki = 0` that integrator value is a
    /// constant bias (a "manual reset"), so a PD engaged away from its reference keeps an
    /// offset; call [`Reset::reset`] instead if that is not wanted.
    ///
    /// A non-finite argument (or an integrator value that would not be finite) changes
    /// nothing.
    pub fn engage(&mut self, reference: f64, measurement: f64, current_output: f64) {
        if !(reference.is_finite() && measurement.is_finite() && current_output.is_finite()) {
            return;
        }
        let u = self
            .options
            .output_limits
            .map_or(current_output, |l| l.clamp(current_output));
        let e = self.error(reference, measurement);
        let integrator = u - self.gains.kp * e;
        if !integrator.is_finite() {
            return;
        }
        self.integrator = integrator;
        self.derivative = 0.0;
        self.y_prev = measurement;
        self.primed = true;
        self.last_output = u;
    }
}

impl Controller for Pid {
    /// One update; see the [module docs](self). A non-finite `reference` or `measurement`
    /// (or a finite pair whose update would not be finite: an error that overflows) changes
    /// no state and returns [`last_output`](Pid::last_output), held; the next finite sample
    /// continues as if the bad one had never come.
    fn update(&mut self, dt: SampleTime, reference: f64, measurement: f64) -> f64 {
        if !(reference.is_finite() && measurement.is_finite()) {
            return self.last_output;
        }
        let dt = dt.seconds();
        let PidGains { kp, ki, kd } = self.gains;
        let e = self.error(reference, measurement);
        let y_prev = if self.primed {
            self.y_prev
        } else {
            measurement
        };
        let dy = match self.options.error_kind {
            ErrorKind::Linear => measurement - y_prev,
            ErrorKind::Angle => wrap_angle(measurement - y_prev),
        };
        let derivative = (self.tf_s * self.derivative - kd * dy) / (self.tf_s + dt);
        let v = kp * e + self.integrator + derivative;
        let inc = ki * dt * e;
        let mut integrator = self.integrator;
        let u = match self.options.output_limits {
            None => {
                integrator += inc;
                v
            }
            Some(lim) => {
                let u = lim.clamp(v);
                match self.options.anti_windup {
                    AntiWindup::None => integrator += inc,
                    AntiWindup::Clamping => {
                        let pushes_out = (v > lim.hi() && inc > 0.0) || (v < lim.lo() && inc < 0.0);
                        if !pushes_out {
                            integrator += inc;
                        }
                    }
                    AntiWindup::BackCalculation { .. } => {
                        let beta = -exp_m1(-dt / self.tt_s);
                        integrator += inc + beta * (u - v);
                    }
                }
                u
            }
        };
        // Commit all or nothing: no state ever becomes non-finite.
        if !(u.is_finite() && integrator.is_finite() && derivative.is_finite()) {
            return self.last_output;
        }
        self.integrator = integrator;
        self.derivative = derivative;
        self.y_prev = measurement;
        self.primed = true;
        self.last_output = u;
        u
    }
}

impl Reset for Pid {
    fn reset(&mut self) {
        self.integrator = 0.0;
        self.derivative = 0.0;
        self.y_prev = 0.0;
        self.primed = false;
        self.last_output = 0.0;
    }
}

impl Pid {
    /// Constructor for gains and options known to be valid (the thesis constants); the tests
    /// check that [`Pid::new`] accepts them.
    pub(crate) fn from_valid(gains: PidGains, options: PidOptions) -> Self {
        let tf_s = match options.derivative_filter {
            DerivativeFilter::TimeConstant(tf) => tf,
            DerivativeFilter::Ratio(n) => {
                if gains.kd == 0.0 {
                    0.0
                } else {
                    gains.kd / gains.kp / n
                }
            }
        };
        let tt_s = match options.anti_windup {
            AntiWindup::BackCalculation { tracking_time_s } => tracking_time_s,
            _ => f64::INFINITY,
        };
        Self {
            gains,
            options,
            tf_s,
            tt_s,
            integrator: 0.0,
            derivative: 0.0,
            y_prev: 0.0,
            primed: false,
            last_output: 0.0,
        }
    }
}
