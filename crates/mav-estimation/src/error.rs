//! The crate's error type.

/// Everything that can go wrong in `mav-estimation`.
///
/// Variants carry the offending numbers. Every fallible call leaves the
/// filter it was called on unchanged when it returns an error.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EstimationError {
    /// An input or a configuration value is NaN or infinite.
    #[error("{name} is not finite: {value}")]
    NonFinite {
        /// Which input.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A value that must be strictly positive is not.
    #[error("{name} must be positive, got {value}")]
    NotPositive {
        /// Which input.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A value that must be non-negative is negative.
    #[error("{name} must not be negative, got {value}")]
    Negative {
        /// Which input.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A covariance matrix is not symmetric.
    #[error(
        "{name} is not symmetric: entries ({row}, {col}) and ({col}, {row}) differ by {difference}"
    )]
    NotSymmetric {
        /// Which matrix.
        name: &'static str,
        /// Row of the first offending entry.
        row: usize,
        /// Column of the first offending entry.
        col: usize,
        /// `|M[row, col] - M[col, row]|`.
        difference: f64,
    },
    /// A covariance matrix is not positive definite (or, for process noise,
    /// not positive semi-definite): its Cholesky factorisation met a
    /// non-positive pivot.
    #[error("{name} is not positive definite: cholesky pivot {index} is {pivot}")]
    NotPositiveDefinite {
        /// Which matrix (`"innovation covariance"`, `"posterior covariance"`, ...).
        name: &'static str,
        /// Index of the failing pivot.
        index: usize,
        /// The pivot value (`<= 0` or NaN).
        pivot: f64,
    },
    /// A recording is too short for the requested statistic.
    #[error("not enough samples: need at least {needed}, got {got}")]
    TooFewSamples {
        /// Minimum number of samples.
        needed: usize,
        /// Number supplied.
        got: usize,
    },
    /// Waypoint times must increase strictly.
    #[error("waypoint times must increase strictly: t[{index}] = {t_s} s follows {previous_s} s")]
    NonIncreasingTime {
        /// Index of the offending waypoint.
        index: usize,
        /// Time of the previous waypoint, s.
        previous_s: f64,
        /// Time of the offending waypoint, s.
        t_s: f64,
    },
    /// The specific force is too small to define a tilt (free fall).
    #[error("specific force {norm_mps2} m/s² is too small to define a tilt (minimum {min_mps2})")]
    NoGravity {
        /// `|f|`, m/s².
        norm_mps2: f64,
        /// The smallest accepted norm, m/s².
        min_mps2: f64,
    },
    /// An iteration did not converge.
    #[error(
        "no convergence after {iterations} iterations (last change {change:e}, tolerance {tolerance:e})"
    )]
    NotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Size of the last change.
        change: f64,
        /// Requested tolerance.
        tolerance: f64,
    },
    /// A sensor asked to read faster than it is called: at most one reading per step.
    #[error("{name} {rate_hz} Hz is faster than one reading per step of {step_s} s")]
    RateAboveStepRate {
        /// Which sensor's rate.
        name: &'static str,
        /// The requested rate, Hz.
        rate_hz: f64,
        /// The caller's step, s.
        step_s: f64,
    },
    /// A sensor latency longer than its delay buffer holds at the sensor's rate.
    #[error(
        "{name} {latency_s} s is longer than the {max_s} s the delay buffer holds at {rate_hz} Hz"
    )]
    LatencyBeyondCapacity {
        /// Which sensor's latency.
        name: &'static str,
        /// The requested latency, s.
        latency_s: f64,
        /// The longest latency the buffer holds at this rate, s.
        max_s: f64,
        /// The sensor's rate, Hz.
        rate_hz: f64,
    },
}
