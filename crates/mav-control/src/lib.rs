#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod actuator;
pub mod attitude;
pub mod autopilot;
pub mod block;
pub mod displacement;
pub mod energy;
pub mod error;
pub mod excitation;
pub mod gain_schedule;
pub mod guidance;
mod math;
pub mod pid;
pub mod scheduler;
pub mod thesis;
pub mod vtol;

pub use crate::actuator::{Actuator, ActuatorOptions, THESIS_SERVO_TIME_CONSTANT_S};
pub use crate::attitude::{AttitudeController, AttitudeGains, HoverHold};
pub use crate::autopilot::{
    Autopilot, AutopilotLoops, ChannelLimits, Controls, LoopSet, Measurements, References,
    Transfer, TurnCoordination,
};
pub use crate::block::{Controller, Limits, Reset, SampleTime, Siso, wrap_angle};
pub use crate::displacement::DisplacementAutopilot;
pub use crate::energy::{
    EnergyConfig, EnergyGains, EnergyInputs, EnergyLimits, EnergyOutput, Envelope, Protections,
    Tecs,
};
pub use crate::error::ControlError;
pub use crate::excitation::{Excitation, ReferenceChannel, SignalShape};
pub use crate::gain_schedule::{GainRow, GainSchedule, LoopGains};
pub use crate::guidance::{
    CourseHold, Lateral, LateralGuidance, LateralInputs, Track, TrackGuidance, TrackGuidanceOptions,
};
pub use crate::pid::{AntiWindup, DerivativeFilter, ErrorKind, Pid, PidGains, PidOptions};
pub use crate::scheduler::{ExitCondition, FlightMode, Scheduler, Step, Transition};
pub use crate::vtol::{
    ClimbLoop, CorridorRow, CorridorSchedule, CruiseLaws, HoverIntegral, VtolConfig,
    VtolController, VtolInputs, VtolPhase, VtolPlan, VtolStep,
};
/// The surface deflections the autopilot commands (`mav_frames::Surfaces`, one type for the
/// workspace: what `mav_aero` and `mav_dynamics::Controls` take).
pub use mav_frames::Surfaces;
