#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]

pub mod io;
pub mod log;
pub mod replay;
pub mod runner;

pub use io::{ComputerIo, IoStep};
pub use log::{LogError, LogReader, LogWriter, Record, StepRecord};
pub use replay::{ReplayReport, replay};
pub use runner::{AirData, RunEnd, RunOptions, RunSummary, run};
