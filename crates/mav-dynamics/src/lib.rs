#![doc = include_str!("../README.md")]

mod aircraft;
pub mod contact;
pub mod environment;
mod error;
pub mod integrate;
pub mod simulation;
mod state;

/// The typed frames, [`mav_frames`] under its old path (`mav_dynamics::frames::Vec3`, ...).
pub use mav_frames as frames;

pub use aircraft::{Aircraft, Controls, Outputs, THESIS_GRAVITY_MPS2};
pub use contact::{ContactEvent, ContactEventKind, ContactParameters, GroundContact};
pub use environment::{
    Atmosphere, Calm, ConstantDensity, ConstantWind, DiscreteGust, Dryden, DrydenParameters, Isa,
    WindField, WindSample, WindStep,
};
pub use error::DynamicsError;
pub use integrate::{Integrator, System};
/// The plausibility limits of [`SimOptions::plausibility`] (from `mav-aero`, which checks the
/// vehicle's mass, inertia and arms against the same type).
pub use mav_aero::{Implausible, Plausibility, PlausibilityPolicy};
pub use simulation::{
    ControlAction, ControlLaw, Propulsion, RecordedSample, Recording, Schedule, SimOptions,
    SimWarning, StopReason, simulate,
};
pub use state::{AirRelative, State, StateVector};
