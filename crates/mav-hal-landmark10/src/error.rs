//! The crate's single error type.

/// Everything that can go wrong in this crate: bad configuration, a frame that fails its
/// checks while the decoder is locked, and (with `std`) transport failures.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Lm10Error {
    /// A scale factor (LSB) or the gravity constant is not a finite positive number.
    #[error("{name} must be finite and positive, got {value}")]
    InvalidScale {
        /// Which configuration field.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A scale factor that is finite and positive but makes a raw reading unrepresentable:
    /// its SI value per count (after the degree and gravity conversions) overflows f64 for a
    /// full-scale reading, or underflows to zero or a subnormal.
    #[error(
        "{name} = {value:e} gives {per_count:e} SI units per count: readings up to 32768 counts are not representable"
    )]
    UnrepresentableScale {
        /// Which configuration field.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The SI value of one count it gives.
        per_count: f64,
    },
    /// The mounting matrix is not a proper rotation (orthonormal with determinant +1).
    #[error(
        "mounting matrix is not a proper rotation: max |M Mᵀ - I| = {orthogonality_error}, det = {determinant}"
    )]
    InvalidMounting {
        /// Largest entry of `|M Mᵀ − I|`.
        orthogonality_error: f64,
        /// Determinant of the matrix.
        determinant: f64,
    },
    /// The simulator's output rate is not a finite positive number.
    #[error("output rate must be finite and positive, got {rate_hz} Hz")]
    InvalidRate {
        /// The offending rate.
        rate_hz: f64,
    },
    /// The baud rate is zero.
    #[error("baud rate must be positive, got {baud}")]
    InvalidBaud {
        /// The offending baud rate.
        baud: u32,
    },
    /// While locked, the frame at the expected position has the right start byte but its bytes
    /// do not sum to 0 mod 256. The decoder drops lock and hunts again from the next byte.
    #[error(
        "checksum mismatch in frame with counter {counter}: bytes sum to {sum} mod 256, expected 0"
    )]
    ChecksumMismatch {
        /// The counter byte of the rejected frame (unreliable: the frame is corrupt).
        counter: u8,
        /// The byte sum mod 256 of the 18 bytes.
        sum: u8,
    },
    /// While locked, the byte where the next start byte should be is something else (bytes were
    /// dropped or inserted). The decoder drops lock and hunts again from the next byte.
    #[error("lost sync: expected start byte {expected:#04x}, got {got:#04x}")]
    StartByteMismatch {
        /// The configured start byte.
        expected: u8,
        /// The byte found instead.
        got: u8,
    },
    /// No valid sample arrived within the transport's sample timeout.
    #[cfg(feature = "std")]
    #[error("no valid sample within {waited_ms} ms")]
    Timeout {
        /// How long the transport waited, in milliseconds.
        waited_ms: u64,
    },
    /// The port reached end of file or hung up: the device or cable is gone.
    #[cfg(feature = "std")]
    #[error("serial port disconnected ({kind})")]
    Disconnected {
        /// The I/O error kind that signalled it (`UnexpectedEof` for a zero-length read).
        kind: std::io::ErrorKind,
    },
    /// Any other I/O error from the port.
    #[cfg(feature = "std")]
    #[error("serial i/o error: {0}")]
    Io(#[from] std::io::Error),
    /// Opening or configuring a real serial port failed.
    #[cfg(feature = "std")]
    #[error("cannot open serial port {path}: {message}")]
    Open {
        /// The port path.
        path: std::string::String,
        /// The message from `serialport`.
        message: std::string::String,
    },
}
