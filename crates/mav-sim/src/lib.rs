#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]

pub mod csv;
pub mod emulator;
pub mod flights;
pub mod monte_carlo;
pub mod plant;
pub mod plot;
pub mod report;
pub mod sitl;
