#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]

pub mod csv;
pub mod emulator;
pub mod flights;
pub mod monte_carlo;
pub mod pitch_test;
pub mod plant;
pub mod plot;
pub mod pty;
pub mod report;
pub mod sitl;
pub mod vtol;
