//! The crate's error type.

/// Everything that can go wrong when configuring a controller, an actuator or a schedule.
///
/// Each variant carries the offending numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A gain, limit or time constant is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A sample time that is not strictly positive (or not finite).
    #[error("sample time must be finite and > 0 s, got {dt_s} s")]
    InvalidSampleTime {
        /// The value given, s.
        dt_s: f64,
    },
    /// Lower limit above the upper one.
    #[error("{name}: lower limit {lo} is above upper limit {hi}")]
    InvertedLimits {
        /// Which limit pair.
        name: &'static str,
        /// Lower limit given.
        lo: f64,
        /// Upper limit given.
        hi: f64,
    },
    /// A time constant (derivative filter, servo, tracking) below zero.
    #[error("{name} must be >= 0 s, got {value} s")]
    NegativeTimeConstant {
        /// Which time constant.
        name: &'static str,
        /// The value given, s.
        value: f64,
    },
    /// A parameter that must be strictly positive (rate limit, tracking time, filter ratio N).
    #[error("{name} must be > 0, got {value}")]
    NotPositive {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The derivative filter was given as `N` (T_f = T_d / N) but T_d = kd / kp is not defined
    /// or negative.
    #[error("derivative filter ratio needs kd/kp >= 0 with kp != 0, got kp = {kp}, kd = {kd}")]
    FilterRatioUndefined {
        /// Proportional gain.
        kp: f64,
        /// Derivative gain.
        kd: f64,
    },
    /// Two loops that drive one channel were switched on together: altitude and pitch (both
    /// drive delta_ht), or the energy control with altitude, pitch or airspeed (it drives
    /// delta_ht and thrust).
    #[error(
        "two loops drive one channel (altitude and pitch both drive delta_ht; the energy \
         control drives delta_ht and thrust, in place of altitude, pitch and airspeed): \
         enable at most one (mode index {mode_index})"
    )]
    ConflictingLoops {
        /// Index of the offending mode in the schedule (0 for a direct `Autopilot` call).
        mode_index: usize,
    },
    /// A mode switches the energy control on but the autopilot has none installed.
    #[error(
        "mode index {mode_index} uses the energy control, but none is installed \
         (Autopilot::set_energy_control)"
    )]
    EnergyControlMissing {
        /// Index of the offending mode in the schedule (0 for a direct `Autopilot` call).
        mode_index: usize,
    },
    /// A parameter outside its valid interval.
    #[error("{name} must lie in ({lo}, {hi}], got {value}")]
    OutOfRange {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Lower bound (excluded).
        lo: f64,
        /// Upper bound (included).
        hi: f64,
    },
    /// A schedule with no modes.
    #[error("a schedule needs at least one mode")]
    EmptySchedule,
    /// A schedule with more modes than a scheduler holds
    /// ([`MAX_MODES`](crate::scheduler::MAX_MODES)).
    #[error("a schedule holds at most {max} modes, got {modes}")]
    TooManyModes {
        /// Modes given.
        modes: usize,
        /// The most a scheduler holds.
        max: usize,
    },
    /// A mode given more exits than a mode holds
    /// ([`MAX_EXITS`](crate::scheduler::MAX_EXITS)).
    #[error("schedule mode {mode_index}: a mode holds at most {max} exits, got {exits}")]
    TooManyExits {
        /// Index of the offending mode.
        mode_index: usize,
        /// Exits given (`FlightMode::then` calls).
        exits: usize,
        /// The most a mode holds.
        max: usize,
    },
    /// A transition points at a mode that is not in the schedule, or a mode appears twice.
    #[error("schedule mode {mode_index}: {reason}")]
    BadSchedule {
        /// Index of the offending mode.
        mode_index: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// A transition-corridor schedule that cannot be used
    /// ([`CorridorSchedule::new`](crate::vtol::CorridorSchedule::new)).
    #[error("corridor schedule row {row}: {reason}")]
    BadCorridor {
        /// Index of the offending row (the row count for a wrong count).
        row: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// A gain schedule with no rows.
    #[error("a gain schedule needs at least one row")]
    EmptyGainSchedule,
    /// A gain schedule with more rows than it holds
    /// ([`MAX_ROWS`](crate::gain_schedule::MAX_ROWS)).
    #[error("a gain schedule holds at most {max} rows, got {rows}")]
    TooManyGainRows {
        /// Rows given.
        rows: usize,
        /// The most a schedule holds.
        max: usize,
    },
    /// A gain-schedule row with a NaN or infinite airspeed or gain.
    #[error("gain schedule row {row}: {name} must be finite, got {value}")]
    NonFiniteGainRow {
        /// Index of the offending row.
        row: usize,
        /// `"airspeed"` or the gain (`"pitch kp"`, `"bank ki"`, ...).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// Gain-schedule airspeeds that do not increase strictly.
    #[error(
        "gain schedule row {row}: airspeed {airspeed_mps} m/s is not above the previous row's {previous_mps} m/s"
    )]
    AirspeedsNotIncreasing {
        /// Index of the offending row.
        row: usize,
        /// The airspeed of the row before, m/s.
        previous_mps: f64,
        /// The airspeed of the offending row, m/s.
        airspeed_mps: f64,
    },
}

/// Short for `Result<T, ControlError>`.
pub(crate) type Result<T> = core::result::Result<T, ControlError>;

pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ControlError::NonFinite { name, value })
    }
}

pub(crate) fn time_constant(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value < 0.0 {
        return Err(ControlError::NegativeTimeConstant { name, value });
    }
    Ok(value)
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value <= 0.0 {
        return Err(ControlError::NotPositive { name, value });
    }
    Ok(value)
}

/// Finite and `>= 0` (tolerances).
pub(crate) fn time_constant_like(name: &'static str, value: f64) -> Result<()> {
    finite(name, value)?;
    if value < 0.0 {
        return Err(ControlError::NotPositive { name, value });
    }
    Ok(())
}
