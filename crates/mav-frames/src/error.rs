//! The crate's error type.

/// Everything that can go wrong in `mav-frames`: a matrix that is not a rotation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FrameError {
    /// A matrix given as a direction-cosine matrix has a non-finite entry.
    #[error("direction-cosine matrix entry ({row}, {col}) is not finite: {value}")]
    NonFiniteMatrix {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The value found.
        value: f64,
    },
    /// A matrix given as a direction-cosine matrix is not a proper rotation: not orthonormal
    /// within the tolerance (`max |C^T C - I|`), or a reflection (`det C < 0`).
    #[error(
        "not a rotation matrix: max |C^T C - I| = {orthonormality_error} (tolerance {tolerance}), det C = {determinant}"
    )]
    NotARotation {
        /// Largest entry of `|C^T C - I|`.
        orthonormality_error: f64,
        /// The tolerance it was held to.
        tolerance: f64,
        /// The determinant (+1 for a rotation).
        determinant: f64,
    },
}
