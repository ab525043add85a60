#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod calibration;
pub mod command;
mod error;
pub mod mini_ssc;
pub mod pololu_mode;
#[cfg(feature = "std")]
pub mod simulator;
#[cfg(feature = "std")]
pub mod transport;

pub use calibration::{
    Addressing, ChannelCalibration, Direction, MiniSscSpan, Pulse, PulseUs, ServoChannel,
};
pub use command::{Command, CommandDecoder, Packet, Protocol};
pub use error::PololuError;
pub use mini_ssc::{MiniSscCommand, MiniSscRange};
pub use pololu_mode::PololuCommand;
#[cfg(feature = "std")]
pub use simulator::{PulseEvent, SimulatedBoard};
#[cfg(feature = "std")]
pub use transport::ServoLink;
