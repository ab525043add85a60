#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]

pub mod interrupt;
pub mod io;
pub mod log;
pub mod replay;
pub mod runner;
pub mod telemetry;

pub use interrupt::stop_on_interrupt;
pub use io::{ComputerIo, IoStep};
pub use log::{LogError, LogReader, LogWriter, Record, StepRecord};
pub use replay::{ReplayReport, replay};
pub use runner::{AirData, Reopening, RunEnd, RunOptions, RunSummary, run};
pub use telemetry::{Telemetry, TelemetryConfig, TelemetryError, TelemetryRates};
