//! The crate's error type.

use mav_control::ControlError;
use mav_estimation::EstimationError;
use mav_hal_pololu::PololuError;

/// Everything that can go wrong when configuring or commanding the flight computer. The
/// step itself never fails: bad samples are rejected and counted, and a computer that cannot
/// trust its sensors enters FAILSAFE.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FcsError {
    /// A configuration value outside its valid set.
    #[error("configuration {name} = {value}: {reason}")]
    InvalidConfig {
        /// The field, as written in the TOML file.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// The loops or the schedule.
    #[error("control: {0}")]
    Control(#[from] ControlError),
    /// The estimator's options.
    #[error("estimator: {0}")]
    Estimation(#[from] EstimationError),
    /// A servo calibration the board cannot express.
    #[error("servo: {0}")]
    Servo(#[from] PololuError),
    /// A re-arm asked for before the sensors have been healthy long enough.
    #[error("re-arm refused: sensors healthy for {healthy_s:.3} s, {needed_s:.3} s needed")]
    RearmRefused {
        /// How long the sensors have been healthy, s.
        healthy_s: f64,
        /// How long they must be, s.
        needed_s: f64,
    },
    /// A re-arm asked for outside FAILSAFE.
    #[error("re-arm refused: the computer is not in FAILSAFE")]
    NotInFailsafe,
    /// A configuration file that does not parse.
    #[cfg(feature = "toml")]
    #[error("configuration file: {0}")]
    Toml(String),
}
