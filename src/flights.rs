//! Composition of the crates into the thesis's nonlinear flights (ch.4 §8): a trimmed start,
//! the autopilot and flight-mode scheduler of `mav-control` closing the loop on the 6-DOF model
//! of `mav-dynamics`. The examples and the integration tests both call this module.
//!
//! Sensors are unity feedback (thesis ch.4 §8): altitude, Euler angles and airspeed of the
//! true state. The controller runs at 100 Hz (zero-order hold), physics at 1 kHz (RK4).

use mav_aero::thesis::thesis_mav;
use mav_aero::{ComponentBuildUp, Surfaces};
use mav_control::{
    Autopilot, Condition as Exit, LoopSet, Measurements, Mode, References, SampleTime, Scheduler,
    SurfaceCommand, TrimInputs,
};
use mav_dynamics::environment::{Calm, ConstantDensity, WindField};
use mav_dynamics::sim::{Command, Recording, SimOptions, simulate};
use mav_dynamics::{Aircraft, Controls, Outputs, State};
use mav_trim::{Condition, TrimOptions, TrimPoint, trim};

/// Errors of a flight: any crate's error, as text with its numbers.
pub type FlightError = Box<dyn std::error::Error + Send + Sync>;

/// The modes of the thesis's combined profile (ch.4 §8.4, Figs 4.25-4.26).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileMode {
    /// Climb 100 -> 150 m at 1 m/s (climb trim of Table 3.1).
    Climb,
    /// Cruise at 150 m, heading north.
    Cruise,
    /// Half-circle turn at the turn trim (0.2 rad/s).
    Turn,
    /// Back towards the start, heading south.
    Return,
    /// End of the profile.
    Done,
}

/// The trims the profile flies from.
#[derive(Debug, Clone, Copy)]
pub struct ProfileTrims {
    /// Level flight at 15 m/s.
    pub level: TrimPoint,
    /// Climb at 1 m/s.
    pub climb: TrimPoint,
    /// Coordinated turn at 0.2 rad/s.
    pub turn: TrimPoint,
}

/// The thesis MAV in calm air at sea-level density.
pub fn thesis_aircraft() -> Aircraft<ComponentBuildUp, Calm, ConstantDensity> {
    let v = thesis_mav();
    Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL)
}

/// Level, climb and turn trims of the aircraft at 15 m/s (thesis Table 3.1, eq 3.46).
///
/// # Errors
/// A trim that fails.
pub fn profile_trims(
    aircraft: &Aircraft<ComponentBuildUp, Calm, ConstantDensity>,
    altitude_m: f64,
) -> Result<ProfileTrims, FlightError> {
    let o = TrimOptions::default();
    Ok(ProfileTrims {
        level: trim(aircraft, &Condition::level(15.0, altitude_m), &o)?,
        climb: trim(aircraft, &Condition::climb(15.0, altitude_m, 1.0), &o)?,
        turn: trim(aircraft, &Condition::turn(15.0, altitude_m, 0.2), &o)?,
    })
}

fn inputs(p: &TrimPoint) -> TrimInputs {
    let s = p.controls.surfaces;
    TrimInputs {
        thrust_n: p.controls.thrust_n,
        surfaces: SurfaceCommand {
            delta_ht_rad: s.delta_ht_rad,
            delta_vt_rad: s.delta_vt_rad,
            delta_s_rad: s.delta_s_rad,
        },
    }
}

/// Unity-feedback measurements of a state.
pub fn measure(state: &State, outputs: &Outputs) -> Measurements {
    let e = state.euler();
    Measurements {
        altitude_m: state.altitude_m(),
        pitch_rad: e.pitch_rad,
        heading_rad: e.yaw_rad,
        bank_rad: e.roll_rad,
        airspeed_mps: outputs.air.airspeed_mps,
    }
}

/// The combined profile's schedule: climb to `top_m`, cruise `cruise_s`, a half circle, and
/// `return_s` back towards the start.
pub fn combined_schedule(
    t: &ProfileTrims,
    top_m: f64,
    cruise_s: f64,
    return_s: f64,
) -> Vec<Mode<ProfileMode>> {
    let hold = LoopSet {
        altitude: true,
        heading: true,
        bank: true,
        ..LoopSet::NONE
    };
    let north = References {
        altitude_m: top_m,
        heading_rad: 0.0,
        ..Default::default()
    };
    vec![
        Mode::new(ProfileMode::Climb, inputs(&t.climb))
            .with_loops(hold)
            .with_references(north)
            .with_altitude_rate(1.0)
            .then(
                Exit::AltitudeAbove {
                    altitude_m: top_m - 0.05,
                },
                ProfileMode::Cruise,
            ),
        Mode::new(ProfileMode::Cruise, inputs(&t.level))
            .with_loops(hold)
            .with_references(north)
            .then(Exit::TimeInMode { seconds: cruise_s }, ProfileMode::Turn),
        Mode::new(ProfileMode::Turn, inputs(&t.turn))
            .with_loops(LoopSet {
                altitude: true,
                bank: true,
                ..LoopSet::NONE
            })
            .with_references(References {
                altitude_m: top_m,
                bank_rad: t.turn.bank_rad,
                ..Default::default()
            })
            .then(
                Exit::TurnedThrough {
                    angle_rad: core::f64::consts::PI - 0.1,
                },
                ProfileMode::Return,
            ),
        Mode::new(ProfileMode::Return, inputs(&t.level))
            .with_loops(hold)
            .with_references(References {
                heading_rad: core::f64::consts::PI,
                ..north
            })
            .then(Exit::TimeInMode { seconds: return_s }, ProfileMode::Done),
        Mode::new(ProfileMode::Done, inputs(&t.level))
            .with_loops(hold)
            .with_references(References {
                heading_rad: core::f64::consts::PI,
                ..north
            }),
    ]
}

/// A flight's time history with the mode of every recorded sample.
#[derive(Debug, Clone)]
pub struct Flight<M> {
    /// The 6-DOF time history.
    pub recording: Recording,
    /// The mode at each recorded sample.
    pub modes: Vec<M>,
}

/// Flies a mode schedule from a trim point on an aircraft in any wind.
///
/// # Errors
/// Bad schedules, bad options, a diverging state.
pub fn fly<W: WindField, M: Copy + PartialEq + core::fmt::Debug>(
    aircraft: &Aircraft<ComponentBuildUp, W, ConstantDensity>,
    start: &State,
    modes: Vec<Mode<M>>,
    first: M,
    last: Option<M>,
    options: &SimOptions,
) -> Result<Flight<M>, FlightError> {
    let first_trim = modes
        .iter()
        .find(|m| m.id == first)
        .map(|m| m.trim)
        .unwrap_or_default();
    let autopilot = Autopilot::thesis(first_trim, LoopSet::NONE)?;
    let mut scheduler = Scheduler::new(autopilot, modes, first)?;
    let dt = SampleTime::new(options.control_dt_s)?;
    let mut mode_log = Vec::new();
    let mut controller = |_t: f64, state: &State, outputs: &Outputs| {
        let step = scheduler.update(dt, &measure(state, outputs));
        mode_log.push(step.mode);
        if Some(step.mode) == last {
            return Command::Stop;
        }
        let c = step.commands;
        Command::Hold(Controls {
            thrust_n: c.thrust_n,
            surfaces: Surfaces {
                delta_ht_rad: c.surfaces.delta_ht_rad,
                delta_vt_rad: c.surfaces.delta_vt_rad,
                delta_s_rad: c.surfaces.delta_s_rad,
            },
        })
    };
    let recording = simulate(aircraft, start, &mut controller, options)?;
    let every = options.record_every.max(1);
    let mut modes: Vec<M> = mode_log.iter().step_by(every).copied().collect();
    modes.truncate(recording.samples.len());
    while modes.len() < recording.samples.len() {
        modes.push(*mode_log.last().unwrap_or(&first));
    }
    Ok(Flight { recording, modes })
}
