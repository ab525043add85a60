#![doc = include_str!("../README.md")]

mod fixed_point;
mod solver;
mod wind;

pub use fixed_point::{FixedPointOptions, FixedPointReport, thesis_fixed_point};
pub use solver::{
    Climb, FlightPath, LateralConstraint, Level, MAX_ITERATIONS, RESIDUAL_NAMES, TrimCondition,
    TrimError, TrimLimits, TrimOptions, TrimPoint, TrimReport, Turn, UNKNOWN_NAMES, trim,
};
pub use wind::{trim_in_wind, trimmed_in_wind, trimmed_in_wind_on_course};
