//! The crate's single error type.

/// Everything that can go wrong in `mav-linear`.
///
/// Variants carry the offending numbers so that a caller can report them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LinearError {
    /// A matrix has the wrong shape.
    #[error("matrix {name} is {rows}x{cols}, expected {expected_rows}x{expected_cols}")]
    DimensionMismatch {
        /// Which matrix (`"A"`, `"B"`, ...).
        name: &'static str,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// Rows expected.
        expected_rows: usize,
        /// Columns expected.
        expected_cols: usize,
    },
    /// A matrix or parameter holds NaN or an infinity.
    #[error("{name} has a non-finite entry {value} at ({row}, {col})")]
    NonFinite {
        /// Which matrix or parameter.
        name: &'static str,
        /// Row of the entry (0 for scalars).
        row: usize,
        /// Column of the entry (0 for scalars).
        col: usize,
        /// The value found.
        value: f64,
    },
    /// The number of labels does not match the dimension.
    #[error("{kind} labels: got {got}, expected {expected}")]
    LabelCount {
        /// `"state"`, `"input"` or `"output"`.
        kind: &'static str,
        /// Labels given.
        got: usize,
        /// Dimension.
        expected: usize,
    },
    /// An index is out of range.
    #[error("{kind} index {index} out of range (count {count})")]
    IndexOutOfRange {
        /// `"state"`, `"input"` or `"output"`.
        kind: &'static str,
        /// Index given.
        index: usize,
        /// Number available.
        count: usize,
    },
    /// A label is not known.
    #[error("unknown {kind} label {label:?}")]
    UnknownLabel {
        /// `"state"`, `"input"` or `"output"`.
        kind: &'static str,
        /// The label asked for.
        label: String,
    },
    /// The system has no states (or no inputs/outputs) where some are needed.
    #[error("the system is empty: {states} states, {inputs} inputs, {outputs} outputs")]
    Empty {
        /// States.
        states: usize,
        /// Inputs.
        inputs: usize,
        /// Outputs.
        outputs: usize,
    },
    /// An eigen decomposition (QR/QZ iteration) did not converge.
    #[error("eigen decomposition of a {n}x{n} problem did not converge")]
    EigenNotConverged {
        /// Problem size.
        n: usize,
    },
    /// Transmission zeros need as many outputs as inputs.
    #[error("transmission zeros need a square system, got {outputs} outputs and {inputs} inputs")]
    NotSquare {
        /// Inputs.
        inputs: usize,
        /// Outputs.
        outputs: usize,
    },
    /// A scalar parameter is outside its valid range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Why it is rejected (the valid range).
        reason: &'static str,
    },
    /// A polynomial has a zero leading coefficient or no coefficients.
    #[error("polynomial {name} is degenerate: {reason}")]
    DegeneratePolynomial {
        /// Which polynomial.
        name: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// The nonlinear model refused an evaluation during a linearisation.
    #[cfg(feature = "nonlinear")]
    #[error("nonlinear model: {0}")]
    Model(#[from] mav_dynamics::DynamicsError),
    /// The aerodynamic model refused an evaluation or a curve lookup.
    #[cfg(feature = "nonlinear")]
    #[error("aerodynamic model: {0}")]
    Aero(#[from] mav_aero::AeroError),
}

/// Result alias of the crate.
pub(crate) type Result<T> = core::result::Result<T, LinearError>;

/// Checks that a scalar is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(LinearError::NonFinite {
            name,
            row: 0,
            col: 0,
            value,
        })
    }
}

/// Checks that a scalar is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(LinearError::InvalidParameter {
            name,
            value,
            reason: "must be > 0",
        })
    }
}
