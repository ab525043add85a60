#![doc = include_str!("../README.md")]

mod aircraft;
pub mod environment;
mod error;
pub mod frames;
pub mod integrate;
pub mod rng;
pub mod sim;
mod state;

pub use aircraft::{Aircraft, Controls, Outputs, THESIS_GRAVITY_MPS2};
pub use error::DynamicsError;
pub use integrate::{Integrator, System};
pub use state::{AirRelative, State, StateVector};
