#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod computer;
pub mod config;
mod error;
pub mod health;
mod math;
pub mod nav;
pub mod servo;

pub use computer::{FailsafeCause, FlightComputer, Inputs, Output, Status, StatusChange};
pub use config::{
    AirDataLimits, AlphaSource, ChannelConfig, EstimatorConfig, EstimatorKind, FailsafeConfig,
    FcsConfig, GainsConfig, ImuLimits, LimitsConfig, LoadAlpha, LoopGains, Range, ServoConfig,
    ServoProtocol,
};
pub use error::FcsError;
pub use health::{Counters, ImuReading, Rejection, SampleVerdict};
pub use nav::{Estimate, GnssFix};
pub use servo::{ServoOutput, Servos};
