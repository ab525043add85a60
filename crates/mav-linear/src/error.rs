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
    /// A size given by the caller is above the crate's documented cap for it (the memory or
    /// the work it would take): [`crate::time::MAX_SAMPLES`] samples of a time response,
    /// [`crate::MAX_ORDER`] for a dense matrix built from a polynomial or a system,
    /// [`crate::root_locus::MAX_LOCUS_POINTS`] gain samples of a root locus.
    #[error("{name} = {size} is above the cap of {cap}")]
    TooLarge {
        /// Which size.
        name: &'static str,
        /// The size asked for.
        size: usize,
        /// The largest size accepted.
        cap: usize,
    },
    /// The matrix exponential leaves the range of f64 (an eigenvalue with a large positive
    /// real part): entry `(row, col)` of the result reached an infinity or NaN.
    #[error(
        "the matrix exponential overflows f64 at ({row}, {col}); the argument's largest entry is {largest:e}"
    )]
    ExpmOverflow {
        /// Row of the first entry (column by column) that overflowed.
        row: usize,
        /// Its column.
        col: usize,
        /// The largest magnitude of an entry of the argument.
        largest: f64,
    },
    /// A time response leaves the range of f64 (an unstable system over a long time).
    #[error(
        "the {kind} response overflows f64: output {output} at sample {sample} (t = {time_s} s)"
    )]
    ResponseOverflow {
        /// `"step"` or `"impulse"`.
        kind: &'static str,
        /// The output that overflowed first.
        output: usize,
        /// Its first non-finite sample.
        sample: usize,
        /// The time of that sample, s.
        time_s: f64,
    },
    /// A loop transfer function with more zeros than poles (its root locus has branches
    /// that start at infinity, which the tracer does not follow).
    #[error(
        "the loop is improper: {zeros} zeros and {poles} poles (a root locus needs zeros <= poles)"
    )]
    Improper {
        /// Zeros of the loop.
        zeros: usize,
        /// Poles of the loop.
        poles: usize,
    },
    /// An open loop with more zeros than poles given to
    /// [`TransferFunction::margins`](crate::TransferFunction::margins): `|L(j w)|` grows
    /// without bound, so its margins are not those of a finite frequency search.
    #[error("margins need a proper loop (zeros <= poles), got {zeros} zeros and {poles} poles")]
    ImproperLoop {
        /// Zeros of the loop.
        zeros: usize,
        /// Poles of the loop.
        poles: usize,
    },
    /// The root locus used its `max_points` gain samples before reaching `k_max`.
    #[error(
        "the root locus reached K = {gain} of k_max = {k_max} within max_points = {max_points}"
    )]
    LocusPointLimit {
        /// The sample bound ([`crate::root_locus::RootLocusOptions::max_points`]).
        max_points: usize,
        /// The largest gain reached.
        gain: f64,
        /// The gain the locus was to reach.
        k_max: f64,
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

/// Checks a caller-given size against its cap.
pub(crate) fn at_most(name: &'static str, size: usize, cap: usize) -> Result<usize> {
    if size <= cap {
        Ok(size)
    } else {
        Err(LinearError::TooLarge { name, size, cap })
    }
}
