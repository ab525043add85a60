#![doc = include_str!("../README.md")]

mod axes;
mod curve;
mod error;
mod model;
pub mod perturbation;
pub mod thesis;
mod trig;
mod vehicle;

pub use axes::{
    BodyVector, Wrench, body_to_stability, body_to_wind, stability_to_body, wind_to_body,
};
pub use curve::{
    Curve, CurveValue, OutOfRange, Polynomial, RangeError, Table1D, fit_least_squares,
};
pub use error::AeroError;
pub use model::{
    AeroInput, AeroModel, AeroOutput, AeroSpec, AirAngles, AirData, Breakdown, ComponentBuildUp,
    DuctFlow, DuctFlowLaw, DuctSurface, Envelope, EnvelopeFlags, FlowAngles, Motor,
    ReferenceGeometry, Stators, Surfaces, WingBody,
};
pub use vehicle::{Inertia, MassProperties, Vehicle};
