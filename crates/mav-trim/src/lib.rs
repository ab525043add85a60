#![doc = include_str!("../README.md")]

mod fixed_point;
mod newton;
mod solver;
mod transition;
mod wind;

pub use fixed_point::{FixedPointOptions, FixedPointReport, thesis_fixed_point};
pub use newton::NewtonReport;
pub use solver::{
    Climb, FlightPath, LateralConstraint, Level, MAX_ITERATIONS, RESIDUAL_NAMES, TrimCondition,
    TrimError, TrimLimits, TrimOptions, TrimPoint, TrimReport, Turn, UNKNOWN_NAMES, trim,
};
pub use transition::{
    CORRIDOR_LOWEST_PITCH_RAD, CORRIDOR_PITCH_STEP_RAD, Corridor, CorridorPoint, Hover,
    MAX_CORRIDOR_POINTS, StatorCrossing, SteadyLevel, SteadyTrim, TRANSITION_RESIDUAL_NAMES,
    TRANSITION_UNKNOWN_NAMES, TransitionOptions, TransitionReport, stator_limit_crossings,
    transition_corridor, trim_hover, trim_steady_level,
};
pub use wind::{trim_in_wind, trimmed_in_wind, trimmed_in_wind_on_course};
