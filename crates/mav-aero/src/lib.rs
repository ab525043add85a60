#![doc = include_str!("../README.md")]

mod axes;
mod build_up;
mod compiled;
mod curve;
mod error;
mod input;
mod model;
pub mod perturbation;
mod plausibility;
mod spec;
pub mod thesis;
mod trig;
mod vehicle;
mod vehicle_file;

pub use axes::{Wrench, body_to_stability, body_to_wind, stability_to_body, wind_to_body};
pub use build_up::{Breakdown, ComponentBuildUp, DuctFlow};
pub use curve::{
    Curve, CurveValue, MAX_FIT_UNKNOWNS, OutOfRange, Polynomial, RangeError, Table1D,
    fit_least_squares,
};
pub use error::AeroError;
pub use input::{AeroInput, AirAngles, AirData, EnvelopeFlags, FlowAngles};
/// The surface deflections (`mav_frames::Surfaces`, one type for the workspace).
pub use mav_frames::Surfaces;
pub use model::{AeroModel, AeroOutput};
pub use plausibility::{Implausible, Plausibility, PlausibilityPolicy, REPRESENTABLE_RANGE};
pub use spec::{
    AeroSpec, DuctFlowLaw, DuctSurface, Envelope, Motor, PostStall, ReferenceGeometry, Stators,
    WingBody,
};
pub use vehicle::{Inertia, MassProperties, Vehicle};
