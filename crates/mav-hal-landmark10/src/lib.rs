#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod config;
pub mod decoder;
mod error;
pub mod frame;
pub mod simulator;
pub mod thesis;
#[cfg(feature = "std")]
pub mod transport;

pub use config::{AccelSign, ByteOrder, Config, Mounting, Parity, SerialSettings, StopBits};
pub use decoder::{Decoder, Lm10Sample, Stats};
pub use error::Lm10Error;
pub use frame::{FRAME_LEN, RawFrame};
pub use simulator::{Encoder, Motion, SampleSource, SimulatedLm10};
#[cfg(feature = "std")]
pub use transport::{Lm10Port, PortOptions, Received};
