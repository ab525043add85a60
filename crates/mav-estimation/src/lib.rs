#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod attitude;
mod error;
pub mod imu;
pub mod kalman;
mod math;
pub mod noise;
pub mod pitch;
pub mod rng;
pub mod sensors;
pub mod tilt;

pub use attitude::{AttitudeEstimator, AttitudeOptions, AttitudeUpdate};
pub use error::EstimationError;
pub use imu::{
    EulerWaypoint, ImuErrorModel, ImuErrors, ImuRecord, ImuSample, ScriptedAttitude, Sinusoid,
    SyntheticImu, Trajectory, TrajectoryPoint,
};
pub use kalman::{CovarianceUpdate, KalmanFilter, KalmanOptions, LinearModel, UpdateReport};
pub use pitch::{PitchEstimate, PitchFilter, PitchFilterConfig, PitchForm, SteadyState};
pub use sensors::{
    Barometer, BarometerModel, Gnss, GnssFix, GnssModel, Pitot, PitotModel, SENSOR_DELAY_CAPACITY,
};

/// Result alias used inside this crate (not public: the workspace has one public name per
/// thing, and the public signatures spell `Result<T, EstimationError>` out).
pub(crate) type Result<T> = core::result::Result<T, EstimationError>;

/// Standard gravity used by the thesis (eqs 5.1–5.4 write `9.81`), m/s².
pub const GRAVITY_MPS2: f64 = 9.81;
