#![doc = include_str!("../README.md")]

mod fixed_point;
mod solver;

pub use fixed_point::{FixedPointOptions, FixedPointReport, thesis_fixed_point};
pub use solver::{
    Condition, LateralConstraint, RESIDUAL_NAMES, TrimError, TrimLimits, TrimOptions, TrimPoint,
    TrimReport, UNKNOWN_NAMES, trim,
};
