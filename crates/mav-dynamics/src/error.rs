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
    /// A size that the options ask for is beyond its documented cap: the physics steps of a
    /// run ([`MAX_PHYSICS_STEPS`](crate::simulation::MAX_PHYSICS_STEPS)), its recorded samples
    /// ([`MAX_RECORDED_SAMPLES`](crate::simulation::MAX_RECORDED_SAMPLES)), the
    /// attempts of the adaptive integrator
    /// ([`MAX_ADAPTIVE_STEPS`](crate::integrate::MAX_ADAPTIVE_STEPS)).
    #[error("{what}: {size:?} is more than the cap of {cap}")]
    CapExceeded {
        /// What was counted, and from what.
        what: &'static str,
        /// The count the options ask for (a float: it may exceed every integer type).
        size: f64,
        /// The cap.
        cap: u64,
    },
    /// Dryden turbulence whose filters would need more steps than
    /// [`MAX_DRYDEN_FILTER_STEPS`](crate::environment::MAX_DRYDEN_FILTER_STEPS) (a span or
    /// scale length so small that the internal step, the shortest time constant over
    /// [`DRYDEN_STEPS_PER_TAU`](crate::environment::DRYDEN_STEPS_PER_TAU), is tiny; or a
    /// horizon so long).
    #[error(
        "Dryden turbulence needs {filter_steps:?} filter steps at its internal step of {internal_dt_s:?} s \
         (the shortest time constant / {per_tau}), more than the cap of {cap}",
        per_tau = crate::environment::DRYDEN_STEPS_PER_TAU
    )]
    DrydenTooCostly {
        /// Filter steps the series would take over its horizon (warm-up included).
        filter_steps: f64,
        /// The internal step, s.
        internal_dt_s: f64,
        /// The cap.
        cap: u64,
    },
    /// A range with a NaN bound or a minimum above its maximum (propulsion limits,
    /// plausibility ranges).
    #[error("{name} [{min:?}, {max:?}]: {reason}")]
    BadRange {
        /// Which range.
        name: &'static str,
        /// Its lower bound.
        min: f64,
        /// Its upper bound.
        max: f64,
        /// What is wrong: "min exceeds max" or "a bound is NaN".
        reason: &'static str,
    },
    /// A state or a commanded control outside its plausible range under
    /// [`PlausibilityPolicy::Error`](mav_aero::PlausibilityPolicy::Error) (see
    /// [`SimOptions::plausibility`](crate::SimOptions::plausibility)).
    #[error("at t = {time_s} s: {implausible}")]
    Implausible {
        /// Simulation time, s.
        time_s: f64,
        /// The value and its range.
        implausible: mav_aero::Implausible,
    },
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
    /// A ground contact with no points, or more than
    /// [`MAX_CONTACT_POINTS`](crate::contact::MAX_CONTACT_POINTS).
    #[error("ground contact needs 1 to {max} points, got {count}")]
    ContactPointCount {
        /// The points given.
        count: usize,
        /// The most a contact holds.
        max: usize,
    },
    /// A ground-contact point with a NaN or infinite coordinate.
    #[error("ground contact point {index} at {position_m:?} m (body axes) is not finite")]
    ContactPoint {
        /// Its index among the points given.
        index: usize,
        /// Its position, body axes from the c.g., m.
        position_m: [f64; 3],
    },
    /// A ground-contact parameter out of its range.
    #[error("ground contact {name} must be {valid}, got {value:?}")]
    ContactParameter {
        /// Which parameter (`stiffness_npm`, `damping_nspm`, `friction_coefficient`,
        /// `friction_velocity_mps`, `ground_altitude_m`).
        name: &'static str,
        /// The value found.
        value: f64,
        /// Its valid range, in words.
        valid: &'static str,
    },
}
