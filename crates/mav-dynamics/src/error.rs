//! The crate's error type.

/// Everything that can go wrong in `mav-dynamics`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// The state became NaN or infinite.
    #[error("non-finite state at t = {time_s} s: {field} = {value}")]
    NonFiniteState {
        /// Simulation time, s.
        time_s: f64,
        /// Name of the state field (see [`State::FIELD_NAMES`](crate::State::FIELD_NAMES)).
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// A step size that is zero, negative or not finite.
    #[error("step size must be positive and finite, got {dt_s} s")]
    BadStep {
        /// The step asked for, s.
        dt_s: f64,
    },
    /// A parameter that must be positive and finite.
    #[error("{name} must be positive and finite, got {value}")]
    BadParameter {
        /// Which parameter.
        name: &'static str,
        /// The value found.
        value: f64,
    },
    /// The control period is not a whole multiple of the physics step.
    #[error(
        "control period {control_dt_s} s is not a whole multiple of the physics step {physics_dt_s} s"
    )]
    RateMismatch {
        /// Physics step, s.
        physics_dt_s: f64,
        /// Control period, s.
        control_dt_s: f64,
    },
    /// The adaptive integrator could not meet its tolerance.
    #[error("adaptive step fell to {dt_s} s (minimum {min_dt_s} s) at t = {time_s} s")]
    StepSizeUnderflow {
        /// Time, s.
        time_s: f64,
        /// Step at which it gave up, s.
        dt_s: f64,
        /// Minimum step, s.
        min_dt_s: f64,
    },
    /// The adaptive integrator took too many steps.
    #[error("adaptive integration took more than {max_steps} steps before t = {time_s} s")]
    TooManySteps {
        /// The limit.
        max_steps: usize,
        /// Time reached, s.
        time_s: f64,
    },
    /// The aerodynamic model refused an evaluation.
    #[error("aerodynamics at t = {time_s} s: {source}")]
    Aero {
        /// Time, s.
        time_s: f64,
        /// The aero error.
        source: mav_aero::AeroError,
    },
    /// A matrix that is not a rotation (from the frames, [`mav_frames::FrameError`]).
    #[error(transparent)]
    Frame(#[from] mav_frames::FrameError),
    /// A schedule of inputs that is empty, not in time order or not finite.
    #[error("schedule point {index}: {reason} (t = {time_s} s, value {value})")]
    BadSchedule {
        /// Index of the offending point.
        index: usize,
        /// What is wrong.
        reason: &'static str,
        /// Its time, s.
        time_s: f64,
        /// The offending value (the time itself for time errors).
        value: f64,
    },
}
