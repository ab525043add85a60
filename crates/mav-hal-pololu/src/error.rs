//! The crate's single error type.

/// Everything that can go wrong: a field outside what the board accepts (nothing invalid is
/// ever written, because the board only shows errors on its LEDs and then needs a power
/// cycle), a bad calibration, a malformed byte stream (simulated board), and with `std` the
/// transport.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PololuError {
    /// A command field is outside its valid range.
    #[error("{field} {value} is outside {min}..={max}")]
    OutOfRange {
        /// Which field (`"servo"`, `"position"`, `"speed"`, `"range"`, `"bank"`, …).
        field: &'static str,
        /// The offending value.
        value: u32,
        /// Smallest valid value.
        min: u32,
        /// Largest valid value.
        max: u32,
    },
    /// A number that must be finite is not.
    #[error("{field} must be finite, got {value}")]
    NotFinite {
        /// Which quantity.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A pulse width cannot be expressed in the protocol's units.
    #[error("pulse {pulse_us} µs is outside {min_us}..={max_us} µs")]
    PulseOutOfRange {
        /// The pulse width, µs.
        pulse_us: f64,
        /// Smallest representable pulse, µs.
        min_us: f64,
        /// Largest representable pulse, µs.
        max_us: f64,
    },
    /// Calibration travel limits are inverted or outside what the board can produce.
    #[error(
        "travel limits {min_us}..{max_us} µs must be increasing and within {hw_min_us}..={hw_max_us} µs"
    )]
    InvalidTravel {
        /// Lower limit, µs.
        min_us: f64,
        /// Upper limit, µs.
        max_us: f64,
        /// The board's shortest pulse, µs.
        hw_min_us: f64,
        /// The board's longest pulse, µs.
        hw_max_us: f64,
    },
    /// The neutral pulse lies outside the travel limits.
    #[error("neutral {neutral_us} µs is outside the travel {min_us}..={max_us} µs")]
    NeutralOutsideTravel {
        /// Neutral, µs.
        neutral_us: f64,
        /// Lower limit, µs.
        min_us: f64,
        /// Upper limit, µs.
        max_us: f64,
    },
    /// µs per radian must be finite and non-zero.
    #[error("gain must be finite and non-zero, got {us_per_rad} µs/rad")]
    InvalidGain {
        /// The offending gain.
        us_per_rad: f64,
    },
    /// A malformed byte on the wire (the real board would enter its red-LED fatal state).
    #[error("unexpected byte {byte:#04x} at offset {offset} of a {mode} command")]
    UnexpectedByte {
        /// The byte.
        byte: u8,
        /// Its offset within the command.
        offset: u8,
        /// `"mini ssc"` or `"pololu"`.
        mode: &'static str,
    },
    /// An output buffer is too short for the encoded command.
    #[error("buffer of {got} bytes is too short, {needed} needed")]
    BufferTooSmall {
        /// Bytes needed.
        needed: usize,
        /// Bytes available.
        got: usize,
    },
    /// The baud rate is outside what the protocol accepts.
    #[error("baud {baud} is outside {min}..={max}")]
    BaudOutOfRange {
        /// The requested baud.
        baud: u32,
        /// Lowest accepted baud.
        min: u32,
        /// Highest accepted baud.
        max: u32,
    },
    /// The port failed earlier; the link sent the safe positions (best effort) and refuses
    /// further commands until `reattach`.
    #[cfg(feature = "std")]
    #[error("servo port lost ({kind}); safe positions {safe_sent}")]
    PortLost {
        /// The I/O error kind that lost the port.
        kind: std::io::ErrorKind,
        /// `"sent"` if writing the safe positions succeeded, `"not sent"` otherwise.
        safe_sent: &'static str,
    },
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

pub(crate) fn check(
    field: &'static str,
    value: u32,
    min: u32,
    max: u32,
) -> Result<(), PololuError> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(PololuError::OutOfRange {
            field,
            value,
            min,
            max,
        })
    }
}
