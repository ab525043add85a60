#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]

#[cfg(feature = "nonlinear")]
pub mod aero_derivatives;
pub mod derivatives;
mod error;
pub mod formulas;
mod linalg;
pub mod margins;
pub mod models;
pub mod modes;
#[cfg(feature = "nonlinear")]
pub mod nonlinear;
pub mod quality;
pub mod root_locus;
mod small;
mod state_space;
#[cfg(test)]
mod test_rng;
pub mod tf;
pub mod thesis;
pub mod time;

pub use derivatives::{
    Axes, AxisSystem, Body, LateralDerivatives, LongitudinalDerivatives, MuConvention,
    ReferenceCondition, Stability,
};
pub use error::LinearError;
pub use formulas::DerivativeInputs;
pub use linalg::C64;
pub use margins::{GainMargin, Margins, PhaseMargin};
pub use models::LongitudinalOptions;
#[cfg(feature = "nonlinear")]
pub use modes::hover_modes;
pub use modes::{DynamicMode, ModeKind, Modes, lateral_modes, longitudinal_modes};
#[cfg(feature = "nonlinear")]
pub use nonlinear::{
    Linearization, LinearizeOptions, RotationLinearization, linearize, linearize_hover,
    linearize_lateral, linearize_rotation, linearize_trim,
};
pub use state_space::{Eigen, StateSpace};
pub use tf::{BodePoint, TransferFunction};

/// The largest order of a dense matrix the crate builds from a smaller input: the degree of
/// a polynomial whose roots are asked for (its companion matrix), the order of a
/// transfer-function realisation, and `n + m` of the zero-order-hold discretisation of a
/// system with n states and m inputs. Above it the crate returns
/// [`LinearError::TooLarge`] instead of allocating `order^2` entries (32 MiB at the cap).
pub const MAX_ORDER: usize = 2048;
