//! Composition of the crates into the thesis's nonlinear flights (ch.4 §8): a trimmed start,
//! the autopilot and flight-mode scheduler of `mav-control` closing the loop on the 6-DOF model
//! of `mav-dynamics`. The examples and the integration tests both call this module.
//!
//! Sensors are unity feedback (thesis ch.4 §8): altitude, Euler angles and airspeed of the
//! true state. The controller runs at 100 Hz (zero-order hold), physics at 1 kHz (RK4).
//!
//! Beyond the thesis ([`Laws::beyond_thesis`]): an airspeed-on-thrust loop in every mode
//! ([`with_airspeed_hold`]) and, in place of the heading hold, a course hold with track
//! guidance ([`Lateral::Track`]). Wind frame and sign: NED, the velocity of the air over the
//! ground; the thesis's "2, 3.5, 2.75 m/s along X, Y, Z" (Fig 4.16) is [`THESIS_WIND_NED`]:
//! 2 m/s towards north (a tailwind on the northbound legs), 3.5 m/s towards east (a crosswind
//! from the left) and 2.75 m/s down (a downdraft).

use mav_aero::thesis::thesis_mav;
use mav_aero::{AeroModel, ComponentBuildUp};
use mav_control::{
    Autopilot, CourseHold, EnergyConfig, Envelope, ExitCondition, FlightMode, GainSchedule,
    Lateral, LateralGuidance, LateralInputs, LoopSet, Measurements, PidGains, Protections,
    References, SampleTime, Scheduler, Tecs, TrackGuidance,
};
use mav_dynamics::environment::{Atmosphere, Calm, ConstantDensity, ConstantWind, WindField};
use mav_dynamics::frames::{Ned, Vec3};
use mav_dynamics::simulation::{ControlAction, Recording, SimOptions, simulate};
use mav_dynamics::{Aircraft, Outputs, State};
use mav_trim::{TrimCondition, TrimOptions, TrimPoint, trim, trim_in_wind, trimmed_in_wind};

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

/// A vehicle's weight `m g`, N (standard gravity), the scale of the energy control's thrust.
#[must_use]
pub fn weight_n(vehicle: &mav_aero::Vehicle) -> f64 {
    vehicle.mass.mass_kg() * 9.806_65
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
pub fn profile_trims<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, Calm, E>,
    altitude_m: f64,
) -> Result<ProfileTrims, FlightError> {
    let o = TrimOptions::default();
    Ok(ProfileTrims {
        level: trim(
            aircraft,
            &TrimCondition::level(mav_trim::Level {
                airspeed_mps: 15.0,
                altitude_m,
            }),
            &o,
        )?,
        climb: trim(
            aircraft,
            &TrimCondition::climb(mav_trim::Climb {
                airspeed_mps: 15.0,
                altitude_m,
                climb_rate_mps: 1.0,
            }),
            &o,
        )?,
        turn: trim(
            aircraft,
            &TrimCondition::turn(mav_trim::Turn {
                airspeed_mps: 15.0,
                altitude_m,
                turn_rate_radps: 0.2,
            }),
            &o,
        )?,
    })
}

/// The profile's trims flown in a constant wind ([`mav_trim::trim_in_wind`]): each climb
/// rate is over the ground (a downdraft `w_d` asks `w_d` more climb through the air); the
/// straight trims crab along `course_rad` over the ground. In calm air this is
/// [`profile_trims`]. A turn in a horizontal wind has no steady state, so the turn trim only
/// carries the vertical part and is moved into the air mass.
///
/// # Errors
/// A trim that fails (a downdraft that needs more thrust or angle of attack than the
/// aircraft has, a crosswind faster than the airspeed).
pub fn profile_trims_in_wind<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, Calm, E>,
    altitude_m: f64,
    wind_ned: Vec3<Ned>,
    course_rad: f64,
) -> Result<ProfileTrims, FlightError> {
    let o = TrimOptions::default();
    let on_course = |c: TrimCondition| trim_in_wind(aircraft, &c, wind_ned, Some(course_rad), &o);
    Ok(ProfileTrims {
        level: on_course(TrimCondition::level(mav_trim::Level {
            airspeed_mps: 15.0,
            altitude_m,
        }))?,
        climb: on_course(TrimCondition::climb(mav_trim::Climb {
            airspeed_mps: 15.0,
            altitude_m,
            climb_rate_mps: 1.0,
        }))?,
        turn: trim_in_wind(
            aircraft,
            &TrimCondition::turn(mav_trim::Turn {
                airspeed_mps: 15.0,
                altitude_m,
                turn_rate_radps: 0.2,
            }),
            wind_ned,
            None,
            &o,
        )?,
    })
}

/// Unity-feedback measurements of a state (the climb rate over the ground, the angle of
/// attack of the air data).
pub fn measure(state: &State, outputs: &Outputs) -> Measurements {
    let e = state.euler();
    Measurements {
        altitude_m: state.altitude_m(),
        pitch_rad: e.pitch_rad,
        heading_rad: e.yaw_rad,
        bank_rad: e.roll_rad,
        airspeed_mps: outputs.air.airspeed_mps,
        climb_rate_mps: -state.velocity_ned().down(),
        alpha_rad: outputs.air.alpha_rad,
    }
}

/// The loops of the thesis's straight-flight modes (sec.8): altitude via delta_HT, heading via
/// delta_VT and bank via delta_S.
pub const ALTITUDE_HEADING_BANK: LoopSet = LoopSet {
    altitude: true,
    heading: true,
    bank: true,
    ..LoopSet::NONE
};

/// The combined profile as the examples, tests and benchmarks fly it (ch.4 §8.4, Figs
/// 4.25-4.26): the thesis MAV's trims at 100 m, the start at the climb trim 100 m above the
/// origin, and the schedule (climb 100 -> 150 m at 1 m/s, 30 s cruise north, a half circle,
/// 60 s back south), flown from [`ProfileMode::Climb`] until [`ProfileMode::Done`].
#[derive(Debug, Clone)]
pub struct CombinedProfile {
    /// The trims at 100 m.
    pub trims: ProfileTrims,
    /// The start: the climb trim at 100 m over the origin.
    pub start: State,
    /// The schedule.
    pub modes: Vec<FlightMode<ProfileMode>>,
}

impl CombinedProfile {
    /// The first mode.
    pub const FIRST: ProfileMode = ProfileMode::Climb;
    /// The mode that ends the flight.
    pub const LAST: Option<ProfileMode> = Some(ProfileMode::Done);

    /// The profile of `aircraft` (calm air: the trims are still-air trims).
    ///
    /// # Errors
    /// A trim that fails.
    pub fn new<A: AeroModel, E: Atmosphere>(
        aircraft: &Aircraft<A, Calm, E>,
    ) -> Result<Self, FlightError> {
        let trims = profile_trims(aircraft, 100.0)?;
        let mut start = trims.climb.state;
        start.position_ned = Vec3::new(0.0, 0.0, -100.0);
        let modes = combined_schedule(&trims, 150.0, 30.0, 60.0);
        Ok(Self {
            trims,
            start,
            modes,
        })
    }
}

/// The combined profile's schedule: climb to `top_m`, cruise `cruise_s`, a half circle, and
/// `return_s` back towards the start.
pub fn combined_schedule(
    t: &ProfileTrims,
    top_m: f64,
    cruise_s: f64,
    return_s: f64,
) -> Vec<FlightMode<ProfileMode>> {
    let hold = ALTITUDE_HEADING_BANK;
    let north = References {
        altitude_m: top_m,
        heading_rad: 0.0,
        ..Default::default()
    };
    vec![
        FlightMode::new(ProfileMode::Climb, t.climb.controls)
            .with_loops(hold)
            .with_references(north)
            .with_altitude_rate(1.0)
            .then(
                ExitCondition::AltitudeAbove {
                    altitude_m: top_m - 0.05,
                },
                ProfileMode::Cruise,
            ),
        FlightMode::new(ProfileMode::Cruise, t.level.controls)
            .with_loops(hold)
            .with_references(north)
            .then(
                ExitCondition::TimeInMode { seconds: cruise_s },
                ProfileMode::Turn,
            ),
        FlightMode::new(ProfileMode::Turn, t.turn.controls)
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
                ExitCondition::TurnedThrough {
                    angle_rad: core::f64::consts::PI - 0.1,
                },
                ProfileMode::Return,
            ),
        FlightMode::new(ProfileMode::Return, t.level.controls)
            .with_loops(hold)
            .with_references(References {
                heading_rad: core::f64::consts::PI,
                ..north
            })
            .then(
                ExitCondition::TimeInMode { seconds: return_s },
                ProfileMode::Done,
            ),
        FlightMode::new(ProfileMode::Done, t.level.controls)
            .with_loops(hold)
            .with_references(References {
                heading_rad: core::f64::consts::PI,
                ..north
            }),
    ]
}

/// The thesis's constant wind (Fig 4.16: "2, 3.5, 2.75 m/s along X, Y, Z", |w| = 4.88 m/s),
/// read as NED air velocity over ground: 2 m/s north, 3.5 m/s east, 2.75 m/s down (a
/// downdraft). The sign is our choice; the thesis does not state its axes.
pub const THESIS_WIND_NED: [f64; 3] = [2.0, 3.5, 2.75];

/// Altitude gains beyond the thesis: Table 4.7's PD plus an integral term, which removes the
/// steady offset a PD leaves when the elevator must leave its trim (a climb through a
/// downdraft needs another delta_HT).
pub const BEYOND_ALTITUDE_GAINS: PidGains = PidGains {
    kp: -0.004,
    ki: -0.0004,
    kd: -0.005,
};

/// Motor-torque cross-feed of the beyond-thesis laws: the stator change per newton of thrust
/// between the level and climb trims of thesis Table 3.1, (0.1001 − 0.0904)/(2.5663 − 2.1941)
/// = 0.0261 rad/N.
pub const THRUST_TO_STATOR_RAD_PER_N: f64 = (0.1001 - 0.0904) / (2.5663 - 2.1941);

/// The control laws of a flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Laws {
    /// Heading, course or track hold.
    pub lateral: Lateral,
    /// Airspeed-on-thrust loop in every mode at this airspeed, m/s (`None`: thrust at trim,
    /// the thesis).
    pub airspeed_hold_mps: Option<f64>,
    /// Altitude-loop gains in place of Table 4.7's (`None`: the thesis PD).
    pub altitude_gains: Option<PidGains>,
    /// Airspeed-loop gains in place of [`mav_control::autopilot::AIRSPEED_GAINS`].
    pub airspeed_gains: Option<PidGains>,
    /// Motor-torque cross-feed, rad of delta_S per N of thrust above trim
    /// ([`mav_control::Autopilot::set_thrust_to_stator`]); 0 for none.
    pub thrust_to_stator_rad_per_n: f64,
    /// Total-energy control in place of the altitude and airspeed loops in every mode that
    /// has them ([`mav_control::energy`]; `None`: the separate loops).
    pub energy: Option<EnergyConfig>,
    /// Envelope protection ([`mav_control::Envelope`]; `None`: none).
    pub envelope: Option<Envelope>,
    /// Pitch, bank, heading and altitude gains scheduled over the airspeed
    /// ([`mav_control::GainSchedule`]; `None`: fixed gains).
    pub gain_schedule: Option<GainSchedule>,
    /// Bank-to-turn coordination ([`mav_control::TurnCoordination`]; `None`: the heading
    /// flown by the rudder alone at the mode's bank).
    pub turn_coordination: Option<mav_control::TurnCoordination>,
}

impl Laws {
    /// The thesis's set-up: heading hold, thrust fixed at each mode's trim value.
    pub const THESIS: Self = Self {
        lateral: Lateral::Heading,
        airspeed_hold_mps: None,
        altitude_gains: None,
        airspeed_gains: None,
        thrust_to_stator_rad_per_n: 0.0,
        energy: None,
        envelope: None,
        gain_schedule: None,
        turn_coordination: None,
    };

    /// Beyond the thesis: airspeed on thrust at 15 m/s, course hold with track guidance
    /// ([`TrackGuidance::default`]: lookahead 400 m).
    #[must_use]
    pub fn beyond_thesis() -> Self {
        Self {
            lateral: Lateral::Track(TrackGuidance::default(), CourseHold::default()),
            airspeed_hold_mps: Some(15.0),
            altitude_gains: Some(BEYOND_ALTITUDE_GAINS),
            airspeed_gains: None,
            thrust_to_stator_rad_per_n: THRUST_TO_STATOR_RAD_PER_N,
            energy: None,
            envelope: None,
            gain_schedule: None,
            turn_coordination: None,
        }
    }

    /// [`Laws::energy`] for a vehicle: its weight, and the envelope from its aerodynamic
    /// data's alpha range ([`Envelope::from_alpha_range`]; the thesis MAV's gives
    /// [`Envelope::THESIS_MAV`]).
    ///
    /// # Errors
    /// An alpha range narrower than the envelope's margins.
    pub fn energy_for(vehicle: &mav_aero::Vehicle) -> Result<Self, FlightError> {
        Ok(Self {
            envelope: Some(Envelope::from_alpha_range(
                vehicle.aero.spec().envelope.alpha_rad,
            )?),
            ..Self::energy(weight_n(vehicle))
        })
    }

    /// The names [`Laws::named`] knows, in the order the examples list them.
    pub const NAMES: [&'static str; 3] = ["energy", "separate", "thesis"];

    /// The laws of a name, for `vehicle`: `energy` ([`Laws::energy_for`]), `separate`
    /// ([`Laws::beyond_thesis`]) or `thesis` ([`Laws::THESIS`]).
    ///
    /// # Errors
    /// An unknown name (the message lists the known ones); as [`Laws::energy_for`].
    pub fn named(name: &str, vehicle: &mav_aero::Vehicle) -> Result<Self, FlightError> {
        match name {
            "energy" => Self::energy_for(vehicle),
            "separate" => Ok(Self::beyond_thesis()),
            "thesis" => Ok(Self::THESIS),
            _ => Err(format!(
                "unknown control laws \"{name}\" (one of: {})",
                Self::NAMES.join(", ")
            )
            .into()),
        }
    }

    /// Beyond the thesis with total-energy control: [`Laws::beyond_thesis`] with the
    /// altitude and airspeed loops replaced by TECS at 15 m/s ([`EnergyConfig::for_weight`]
    /// of the vehicle's weight, N), the thesis MAV's envelope protected
    /// ([`Envelope::THESIS_MAV`]) and the pitch, bank and heading gains scheduled over the
    /// airspeed ([`GainSchedule::thesis`], docs/gain-scheduling.md).
    #[must_use]
    pub fn energy(weight_n: f64) -> Self {
        Self {
            energy: Some(EnergyConfig::for_weight(weight_n)),
            envelope: Some(Envelope::THESIS_MAV),
            gain_schedule: Some(GainSchedule::thesis()),
            turn_coordination: Some(mav_control::TurnCoordination::THESIS_MAV),
            ..Self::beyond_thesis()
        }
    }

    /// The autopilot these laws fly `modes` (already [`apply`](Self::apply)'d) with, starting
    /// in `first`: the thesis loops (Table 4.7) around the first mode's trim with the laws'
    /// gains and cross-feed, and the lateral law. The true-state flights and the flight
    /// computer ([`crate::sitl`]) both start from it.
    ///
    /// # Errors
    /// A non-finite trim or gain.
    pub fn autopilot<M: PartialEq>(
        &self,
        modes: &[FlightMode<M>],
        first: M,
    ) -> Result<(Autopilot, Lateral), FlightError> {
        let first_trim = modes
            .iter()
            .find(|m| m.id == first)
            .map(|m| m.trim)
            .unwrap_or_default();
        let mut autopilot = Autopilot::thesis(first_trim, LoopSet::NONE)?;
        autopilot.set_thrust_to_stator(self.thrust_to_stator_rad_per_n)?;
        let loops = autopilot.loops_mut();
        if let Some(g) = self.altitude_gains {
            loops.altitude.set_gains(g)?;
        }
        if let Some(g) = self.airspeed_gains {
            loops.airspeed.set_gains(g)?;
        }
        if let Some(c) = self.energy {
            autopilot.set_energy_control(Tecs::new(c)?);
        }
        autopilot.set_envelope(self.envelope)?;
        autopilot.set_gain_schedule(self.gain_schedule);
        autopilot.set_turn_coordination(self.turn_coordination)?;
        Ok((autopilot, self.lateral))
    }

    /// Applies [`Laws::airspeed_hold_mps`] to a schedule (see [`with_airspeed_hold`]), and
    /// with [`Laws::energy`] replaces every mode's altitude and airspeed loops by the energy
    /// control.
    #[must_use]
    pub fn apply<M>(&self, modes: Vec<FlightMode<M>>) -> Vec<FlightMode<M>> {
        let modes = match self.airspeed_hold_mps {
            Some(v) => with_airspeed_hold(modes, v),
            None => modes,
        };
        if self.energy.is_none() {
            return modes;
        }
        modes
            .into_iter()
            .map(|mut m| {
                if m.loops.altitude {
                    m.loops.altitude = false;
                    m.loops.airspeed = false;
                    m.loops.energy = true;
                }
                m
            })
            .collect()
    }
}

/// Switches the airspeed-on-thrust loop on in every mode, with reference `airspeed_mps`
/// (beyond the thesis: the mode's trim thrust becomes a feed-forward).
#[must_use]
pub fn with_airspeed_hold<M>(modes: Vec<FlightMode<M>>, airspeed_mps: f64) -> Vec<FlightMode<M>> {
    modes
        .into_iter()
        .map(|mut m| {
            m.loops.airspeed = true;
            m.references.airspeed_mps = airspeed_mps;
            m
        })
        .collect()
}

/// The `aircraft` moved into the constant wind `wind_ned` and the trim `start` moved into the
/// same wind ([`mav_trim::trimmed_in_wind`]): the set-up of a flight that starts trimmed in
/// the air mass.
#[must_use]
pub fn in_constant_wind<A: AeroModel, W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<A, W, E>,
    start: &State,
    wind_ned: Vec3<Ned>,
) -> (Aircraft<A, ConstantWind, E>, State)
where
    Aircraft<A, W, E>: Clone,
{
    let windy = aircraft.clone().with_wind(ConstantWind {
        velocity_ned: wind_ned,
    });
    (windy, trimmed_in_wind(start, wind_ned))
}

/// A flight's time history with the mode, references and cross-track error of every
/// recorded sample.
#[derive(Debug, Clone)]
pub struct Flight<M> {
    /// The 6-DOF time history.
    pub recording: Recording,
    /// The mode at each recorded sample.
    pub modes: Vec<M>,
    /// The references the autopilot used at each recorded sample (after the altitude ramp
    /// and the track guidance).
    pub references: Vec<References>,
    /// Distance right of the mode's track at each recorded sample, m (NaN in modes without
    /// the heading loop). The track is the line along the mode's heading reference through
    /// the point where the aircraft entered the mode (kept from the previous mode if the
    /// course is the same), whatever [`Lateral`] law is used ([`LateralGuidance`]).
    pub cross_track_m: Vec<f64>,
}

/// Flies a mode schedule with the thesis's laws ([`Laws::THESIS`]); see [`fly_with`].
///
/// # Errors
/// Bad schedules, bad options, a diverging state.
pub fn fly<A: AeroModel, W: WindField, E: Atmosphere, M: Copy + PartialEq + core::fmt::Debug>(
    aircraft: &Aircraft<A, W, E>,
    start: &State,
    modes: Vec<FlightMode<M>>,
    first: M,
    last: Option<M>,
    options: &SimOptions,
) -> Result<Flight<M>, FlightError> {
    fly_with(aircraft, start, modes, first, last, options, &Laws::THESIS)
}

/// Flies a mode schedule from `start` on an aircraft in any wind with the control `laws`
/// (airspeed hold added to every mode, gains, lateral guidance), until the mode `last` (if
/// any) or the end of `options.duration_s`.
///
/// # Errors
/// Bad schedules, bad options, a diverging state.
pub fn fly_with<
    A: AeroModel,
    W: WindField,
    E: Atmosphere,
    M: Copy + PartialEq + core::fmt::Debug,
>(
    aircraft: &Aircraft<A, W, E>,
    start: &State,
    modes: Vec<FlightMode<M>>,
    first: M,
    last: Option<M>,
    options: &SimOptions,
    laws: &Laws,
) -> Result<Flight<M>, FlightError> {
    let every = options.record_every.max(1);
    let n_log = (options.duration_s / options.control_dt_s).ceil() as usize / every + 2;
    // at most the recording's own cap (validated by the simulation)
    let n_log = n_log.min(1 << 16);
    let mut mode_log = Vec::with_capacity(n_log);
    let mut ref_log = Vec::with_capacity(n_log);
    let mut xt_log = Vec::with_capacity(n_log);
    let mut k = 0usize;
    let recording = fly_observed(
        aircraft,
        start,
        modes,
        first,
        last,
        options,
        laws,
        |tick: &ControlTick<'_, M>| {
            if k % every == 0 {
                mode_log.push(tick.mode);
                ref_log.push(*tick.references);
                xt_log.push(tick.cross_track_m);
            }
            k += 1;
        },
    )?;
    let n = recording.samples.len();
    Ok(flight_from_logs(
        recording, mode_log, ref_log, xt_log, first, n,
    ))
}

/// What the autopilot saw and decided at one control instant of [`fly_observed`].
#[derive(Debug, Clone, Copy)]
pub struct ControlTick<'a, M> {
    /// Time, s.
    pub t_s: f64,
    /// The true state (unity feedback).
    pub state: &'a State,
    /// The model's outputs at the state (air data, wind, aerodynamics).
    pub outputs: &'a Outputs,
    /// The mode after the scheduler's update.
    pub mode: M,
    /// The references the autopilot used (after the altitude ramp and the track guidance).
    pub references: &'a References,
    /// Distance right of the mode's track, m (NaN in modes without the heading loop).
    pub cross_track_m: f64,
    /// What the envelope protections and limits did.
    pub protections: Protections,
}

/// [`fly_with`] without its logs: `observe` sees every control instant (what a metric needs)
/// and the recording is whatever `options.record_every` keeps (`usize::MAX`: the first and
/// the last sample, so memory does not grow with the flight).
///
/// # Errors
/// Bad schedules, bad options, a diverging state.
#[allow(clippy::too_many_arguments)]
pub fn fly_observed<A, W, E, M, O>(
    aircraft: &Aircraft<A, W, E>,
    start: &State,
    modes: Vec<FlightMode<M>>,
    first: M,
    last: Option<M>,
    options: &SimOptions,
    laws: &Laws,
    mut observe: O,
) -> Result<Recording, FlightError>
where
    A: AeroModel,
    W: WindField,
    E: Atmosphere,
    M: Copy + PartialEq + core::fmt::Debug,
    O: FnMut(&ControlTick<'_, M>),
{
    let modes = laws.apply(modes);
    let (autopilot, lateral) = laws.autopilot(&modes, first)?;
    let mut scheduler = Scheduler::new(autopilot, &modes, first)?;
    let dt = SampleTime::new(options.control_dt_s)?;
    let mut guidance = LateralGuidance::new(lateral);
    let mut controller = |t_s: f64, state: &State, outputs: &Outputs| {
        let y = measure(state, outputs);
        let lateral = LateralInputs {
            north_m: state.position_ned.north(),
            east_m: state.position_ned.east(),
            heading_rad: y.heading_rad,
            course_rad: state.ground_track_rad(),
        };
        let mut xt = None;
        let step = scheduler.update_with(dt, &y, |mode, r| {
            xt = guidance.update(dt, mode.loops.heading, &mut r.heading_rad, &lateral);
        });
        observe(&ControlTick {
            t_s,
            state,
            outputs,
            mode: step.mode,
            references: &step.references,
            cross_track_m: xt.unwrap_or(f64::NAN),
            protections: step.protections,
        });
        if Some(step.mode) == last {
            return ControlAction::Stop;
        }
        ControlAction::Hold(step.commands)
    };
    Ok(simulate(aircraft, start, &mut controller, options)?)
}

/// A [`Flight`] from a recording and the controller's logs (one entry per recorded sample,
/// cut or padded with the last entry to the recording's `n` samples).
pub(crate) fn flight_from_logs<M: Copy>(
    recording: Recording,
    mut mode_log: Vec<M>,
    mut ref_log: Vec<References>,
    mut xt_log: Vec<f64>,
    first: M,
    n: usize,
) -> Flight<M> {
    let last_mode = *mode_log.last().unwrap_or(&first);
    let last_ref = ref_log.last().copied().unwrap_or_default();
    let last_xt = xt_log.last().copied().unwrap_or(f64::NAN);
    pad(&mut mode_log, n, last_mode);
    pad(&mut ref_log, n, last_ref);
    pad(&mut xt_log, n, last_xt);
    Flight {
        recording,
        modes: mode_log,
        references: ref_log,
        cross_track_m: xt_log,
    }
}

/// `v` cut or padded with `fill` to `n` entries.
fn pad<T: Copy>(v: &mut Vec<T>, n: usize, fill: T) {
    v.truncate(n);
    v.resize(n, fill);
}

/// Modes of the altitude-hold flights (ch.4 sec.8.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HoldMode {
    /// Hold the initial altitude.
    Hold,
    /// Hold the stepped altitude.
    Stepped,
}

/// Altitude hold at `altitude_m` from the level trim with `loops` (the altitude loop is
/// switched on), heading north; with `step = Some((t_s, altitude_m))` the commanded altitude
/// steps at `t_s` (Figs 4.14-4.15).
#[must_use]
pub fn hold_schedule(
    level: &TrimPoint,
    altitude_m: f64,
    loops: LoopSet,
    step: Option<(f64, f64)>,
) -> Vec<FlightMode<HoldMode>> {
    let loops = LoopSet {
        altitude: true,
        ..loops
    };
    let at = |h| References {
        altitude_m: h,
        ..Default::default()
    };
    let hold = FlightMode::new(HoldMode::Hold, level.controls)
        .with_loops(loops)
        .with_references(at(altitude_m));
    match step {
        None => vec![hold],
        Some((t_s, h)) => vec![
            hold.then(ExitCondition::AtTime { t_s }, HoldMode::Stepped),
            FlightMode::new(HoldMode::Stepped, level.controls)
                .with_loops(loops)
                .with_references(at(h)),
        ],
    }
}

/// Modes of the climb flight (ch.4 sec.8.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClimbMode {
    /// Level at the start altitude.
    Level,
    /// Climb at the climb trim, the altitude reference ramping at the climb rate.
    Climb,
    /// Level at the top.
    Top,
}

/// The climb of sec.8.2: `level_s` level at `from_m`, a climb at `rate_mps` on the climb trim
/// to `to_m`, level at the top; altitude, heading (north) and bank (zero) loops on throughout.
#[must_use]
pub fn climb_schedule(
    t: &ProfileTrims,
    from_m: f64,
    to_m: f64,
    rate_mps: f64,
    level_s: f64,
) -> Vec<FlightMode<ClimbMode>> {
    let hold = ALTITUDE_HEADING_BANK;
    let at = |h| References {
        altitude_m: h,
        ..Default::default()
    };
    vec![
        FlightMode::new(ClimbMode::Level, t.level.controls)
            .with_loops(hold)
            .with_references(at(from_m))
            .then(
                ExitCondition::TimeInMode { seconds: level_s },
                ClimbMode::Climb,
            ),
        FlightMode::new(ClimbMode::Climb, t.climb.controls)
            .with_loops(hold)
            .with_references(at(to_m))
            .with_altitude_rate(rate_mps)
            .then(
                ExitCondition::AltitudeAbove {
                    altitude_m: to_m - 0.05,
                },
                ClimbMode::Top,
            ),
        FlightMode::new(ClimbMode::Top, t.level.controls)
            .with_loops(hold)
            .with_references(at(to_m)),
    ]
}

/// Modes of the turning flight (ch.4 sec.8.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TurnMode {
    /// Circling at the turn trim.
    Circling,
    /// The circles are complete.
    Done,
}

/// `circles` circles at the turn trim (eq 3.48 / our trim), altitude and bank loops on, the
/// bank reference at the trim bank.
#[must_use]
pub fn turn_schedule(turn: &TrimPoint, altitude_m: f64, circles: f64) -> Vec<FlightMode<TurnMode>> {
    let loops = LoopSet {
        altitude: true,
        bank: true,
        ..LoopSet::NONE
    };
    let refs = References {
        altitude_m,
        bank_rad: turn.bank_rad,
        ..Default::default()
    };
    vec![
        FlightMode::new(TurnMode::Circling, turn.controls)
            .with_loops(loops)
            .with_references(refs)
            .then(
                ExitCondition::TurnedThrough {
                    angle_rad: circles * core::f64::consts::TAU,
                },
                TurnMode::Done,
            ),
        FlightMode::new(TurnMode::Done, turn.controls)
            .with_loops(loops)
            .with_references(refs),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wind set-up: the aircraft carries the wind, the start keeps its attitude and
    /// air-relative velocity, its ground velocity is shifted by exactly the wind.
    #[test]
    fn analytic_in_constant_wind_shifts_the_ground_velocity_by_the_wind() {
        let ac = thesis_aircraft();
        let start = profile_trims(&ac, 100.0).unwrap().level.state;
        let w = Vec3::new(THESIS_WIND_NED[0], THESIS_WIND_NED[1], THESIS_WIND_NED[2]);
        let (windy, s0) = in_constant_wind(&ac, &start, w);
        assert_eq!(windy.wind().velocity_ned, w);
        assert_eq!(s0.attitude, start.attitude);
        let dv = s0.attitude * s0.velocity_body - start.attitude * start.velocity_body;
        for (got, want) in [
            (dv.north(), w.north()),
            (dv.east(), w.east()),
            (dv.down(), w.down()),
        ] {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }
}

/// `Display` of a mode enum: the mode's name in words, as the summaries, CSVs and plots
/// print it.
macro_rules! mode_names {
    ($($ty:ty { $($variant:ident => $name:literal),+ $(,)? })+) => {$(
        impl core::fmt::Display for $ty {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.pad(match self { $(Self::$variant => $name),+ })
            }
        }
    )+};
}

mode_names! {
    ProfileMode { Climb => "climb", Cruise => "cruise", Turn => "half turn", Return => "return", Done => "done" }
    HoldMode { Hold => "hold", Stepped => "stepped" }
    ClimbMode { Level => "level", Climb => "climb", Top => "level at top" }
    TurnMode { Circling => "circling", Done => "done" }
}
