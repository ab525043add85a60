//! The simulation driver: fixed-step physics, a discrete controller at a lower rate with a
//! zero-order hold, a thrust lag, stop conditions, a recorder and a CSV writer.
//!
//! ```text
//! every control period (e.g. 10 ms):  controls = controller(t, state, outputs)   (held)
//! every physics step (e.g. 1 ms):     thrust += (T_cmd - thrust)(1 - exp(-dt/tau))  (exact lag)
//!                                     x = integrator.step(aircraft, t, x, controls, dt)
//!                                     renormalise the quaternion (option); check finiteness
//! ```
//!
//! Scheduled inputs: [`Schedule`] (piecewise-constant or piecewise-linear controls over
//! time, e.g. [`Schedule::doublet`]) is a [`ControlLaw`].
//!
//! Bounds (checked by [`validate_options`] before anything runs): a run takes at most
//! [`MAX_PHYSICS_STEPS`] physics steps and records at most [`MAX_RECORDED_SAMPLES`] samples;
//! the airspeed, the body rates and the commanded surfaces are checked against
//! [`SimOptions::plausibility`] at every control period (refused, or reported once per
//! quantity in [`Recording::warnings`]).
//!
//! Ground contact: with an [`Aircraft::with_ground_contact`], the ground is part of the model
//! ([`crate::contact`]): [`SimOptions::ground_altitude_m`] does not stop the run, and every
//! change between no point and some point in the ground over a physics step is a
//! [`ContactEvent`] in [`Recording::contact_events`] (at most
//! [`MAX_CONTACT_EVENTS`], the rest counted).

use mav_aero::{AeroModel, Implausible, Plausibility};

use crate::DynamicsError;
use crate::aircraft::{Aircraft, Controls, Outputs};
use crate::contact::{
    ContactEvent, ContactEventKind, GroundContact, MAX_CONTACT_EVENTS, pitch_roll_rad,
};
use crate::environment::{Atmosphere, WindField};
use crate::integrate::Integrator;
use crate::state::{AirRelative, State, StateVector};

/// What the controller decides at each control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControlAction {
    /// Hold these controls until the next control period.
    Hold(Controls),
    /// End the run (the controller's own stop condition, a mode schedule that is done).
    Stop,
}

/// A discrete controller called at the control rate.
pub trait ControlLaw {
    /// The controls for the next control period, from the time, state and outputs.
    fn command(&mut self, t_s: f64, state: &State, outputs: &Outputs) -> ControlAction;
}

impl<F: FnMut(f64, &State, &Outputs) -> ControlAction> ControlLaw for F {
    fn command(&mut self, t_s: f64, state: &State, outputs: &Outputs) -> ControlAction {
        self(t_s, state, outputs)
    }
}

/// The propulsion model: commanded thrust with an optional first-order lag and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propulsion {
    /// Time constant of the thrust response, s (`None`: thrust follows the command at once).
    pub time_constant_s: Option<f64>,
    /// Smallest thrust, N.
    pub min_thrust_n: f64,
    /// Largest thrust, N.
    pub max_thrust_n: f64,
}

impl Default for Propulsion {
    fn default() -> Self {
        Propulsion {
            time_constant_s: None,
            min_thrust_n: 0.0,
            max_thrust_n: f64::INFINITY,
        }
    }
}

/// Options of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Physics step, s.
    pub physics_dt_s: f64,
    /// Control period, s (a whole multiple of the physics step).
    pub control_dt_s: f64,
    /// End time, s.
    pub duration_s: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// Renormalise the attitude quaternion after every step.
    pub renormalize_quaternion: bool,
    /// Stop when the altitude falls below this, m (`None`: no ground). Ignored when the
    /// aircraft has a ground contact ([`Aircraft::with_ground_contact`]): then the ground is
    /// part of the model and the run goes on.
    pub ground_altitude_m: Option<f64>,
    /// Record every n-th control period (1: all).
    pub record_every: usize,
    /// Propulsion model.
    pub propulsion: Propulsion,
    /// Plausible ranges of the airspeed, of each body rate (`airspeed_mps`, `rate_radps`:
    /// checked at every control period) and of each commanded surface deflection
    /// (`surface_rad`: checked on every command), and the policy: `Error` ends the run with
    /// [`DynamicsError::Implausible`], `Warn` records the first finding of each quantity in
    /// [`Recording::warnings`]. Default: [`Plausibility::MICRO_AIR_VEHICLE`] (100 m/s,
    /// 100 rad/s, 90 deg), policy `Error`.
    pub plausibility: Plausibility,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            physics_dt_s: 0.001,
            control_dt_s: 0.01,
            duration_s: 10.0,
            integrator: Integrator::Rk4,
            renormalize_quaternion: true,
            ground_altitude_m: Some(0.0),
            record_every: 1,
            propulsion: Propulsion::default(),
            plausibility: Plausibility::MICRO_AIR_VEHICLE,
        }
    }
}

/// Most physics steps one run may take (`duration_s / physics_dt_s`): 1e9, 11.6 days of flight
/// at 1 kHz and minutes of computing. A longer run is refused by [`validate_options`] with
/// [`DynamicsError::CapExceeded`] before it starts.
pub const MAX_PHYSICS_STEPS: u64 = 1_000_000_000;

/// Most samples one [`Recording`] may hold (`duration_s / control_dt_s / record_every + 1`):
/// 1e7, about 1.9 GB (28 hours at 100 Hz). A run that would record more is refused by
/// [`validate_options`] with [`DynamicsError::CapExceeded`] before it starts; raise
/// [`SimOptions::record_every`] to fly it.
pub const MAX_RECORDED_SAMPLES: u64 = 10_000_000;

/// Samples reserved before a run (the recording grows past them as the run goes, so a run
/// that stops early on the ground does not hold memory for its whole duration).
const PREALLOCATED_SAMPLES: usize = 1 << 16;

/// A state or a command outside its plausible range under
/// [`PlausibilityPolicy::Warn`](mav_aero::PlausibilityPolicy::Warn): the first time it happened
/// to that quantity in a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimWarning {
    /// Simulation time, s.
    pub time_s: f64,
    /// The quantity, its value and its range (`airspeed_mps`, `rates_body.q`,
    /// `controls.delta_ht_rad`, ...).
    pub implausible: Implausible,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The end time was reached.
    Time,
    /// The altitude fell below the ground.
    GroundContact,
    /// The control law said stop (its schedule is done, say).
    ControlLaw,
}

impl core::fmt::Display for StopReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            StopReason::Time => "end time reached",
            StopReason::GroundContact => "ground contact",
            StopReason::ControlLaw => "the control law ended the run",
        })
    }
}

/// One recorded instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordedSample {
    /// Time, s.
    pub t_s: f64,
    /// State.
    pub state: State,
    /// Controls applied from this instant (thrust: the actual, lagged thrust).
    pub controls: Controls,
    /// Air-relative quantities.
    pub air: AirRelative,
}

/// A time history.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The samples in time order.
    pub samples: Vec<RecordedSample>,
    /// Why the run ended.
    pub stop: StopReason,
    /// The final state.
    pub final_state: State,
    /// The final time, s.
    pub final_time_s: f64,
    /// Under [`PlausibilityPolicy::Warn`](mav_aero::PlausibilityPolicy::Warn): the first
    /// implausible value of each checked quantity, in time order (at most seven: airspeed,
    /// p, q, r and the three surfaces). Empty under `Error` (the run would have ended).
    pub warnings: Vec<SimWarning>,
    /// With a ground contact: the touchdowns and lift-offs in time order, at most
    /// [`MAX_CONTACT_EVENTS`] (empty without one). A
    /// run that starts in contact starts without an event.
    pub contact_events: Vec<ContactEvent>,
    /// Contact events after the first [`MAX_CONTACT_EVENTS`],
    /// counted, not kept.
    pub contact_events_dropped: usize,
}

impl Recording {
    /// The touchdowns, in time order.
    pub fn touchdowns(&self) -> impl Iterator<Item = &ContactEvent> {
        self.contact_events
            .iter()
            .filter(|e| e.kind == ContactEventKind::Touchdown)
    }
    /// The lift-offs, in time order.
    pub fn lift_offs(&self) -> impl Iterator<Item = &ContactEvent> {
        self.contact_events
            .iter()
            .filter(|e| e.kind == ContactEventKind::LiftOff)
    }
}

/// The contact state of a run: whether some point is in the ground, and the events so far.
struct ContactTracker<'a> {
    ground: &'a GroundContact,
    in_contact: bool,
    events: Vec<ContactEvent>,
    dropped: usize,
}

impl<'a> ContactTracker<'a> {
    fn new(ground: &'a GroundContact, x: &StateVector) -> Self {
        ContactTracker {
            ground,
            in_contact: lowest(ground, x).height_m < 0.0,
            events: Vec::new(),
            dropped: 0,
        }
    }

    /// After the physics step from `x0` at `t0` to `x1` under `u`: an event if the contact
    /// changed over it.
    #[inline]
    fn step<A: AeroModel, W: WindField, E: Atmosphere>(
        &mut self,
        aircraft: &Aircraft<A, W, E>,
        t0: f64,
        dt: f64,
        x0: &StateVector,
        x1: &StateVector,
        u: &Controls,
    ) -> Result<(), DynamicsError> {
        let after = lowest(self.ground, x1);
        let now = after.height_m < 0.0;
        if now == self.in_contact {
            return Ok(());
        }
        self.in_contact = now;
        if self.events.len() >= MAX_CONTACT_EVENTS {
            self.dropped += 1;
            return Ok(());
        }
        // The crossing of the point that is lowest after the step (the first in at a
        // touchdown, the last out at a lift-off), linear in its height over the step.
        let r = self.ground.points().nth(after.index).unwrap_or_default();
        let height = |x: &StateVector| {
            let s = State::from_vector(x);
            self.ground.ground_altitude_m()
                - s.position_ned.down()
                - s.attitude.dcm().row(2).dot(&r.vector().transpose())
        };
        let (h0, h1) = (height(x0), after.height_m);
        let fraction = if h0 != h1 { h0 / (h0 - h1) } else { 0.0 };
        let tau = dt * fraction.clamp(0.0, 1.0);
        // The c.g.'s vertical velocity at the crossing from the end of the step that is off
        // the ground (before a touchdown, after a lift-off), v + a (t_cross - t_free), with
        // its inertial acceleration d(C_nb v)/dt = C_nb (v' + w x v): exact in free fall.
        let (t_free, x_free, offset) = if now {
            (t0, x0, tau)
        } else {
            (t0 + dt, x1, tau - dt)
        };
        let free = State::from_vector(x_free);
        let c_nb = free.attitude.dcm();
        let (dx, _) = aircraft.evaluate(t_free, x_free, u)?;
        let v = free.velocity_body.vector();
        let w = free.rates_body.vector();
        let v_dot = nalgebra::Vector3::new(
            dx[State::VELOCITY],
            dx[State::VELOCITY + 1],
            dx[State::VELOCITY + 2],
        );
        let v_down = c_nb.row(2).dot(&v.transpose());
        let a_down = c_nb.row(2).dot(&(v_dot + w.cross(v)).transpose());
        let (pitch_rad, roll_rad) = pitch_roll_rad(&c_nb);
        self.events.push(ContactEvent {
            kind: if now {
                ContactEventKind::Touchdown
            } else {
                ContactEventKind::LiftOff
            },
            time_s: t0 + tau,
            point: after.index,
            vertical_speed_mps: v_down + a_down * offset,
            pitch_rad,
            roll_rad,
        });
        Ok(())
    }
}

/// The lowest contact point of a state vector.
#[inline]
fn lowest(ground: &GroundContact, x: &StateVector) -> crate::contact::LowestPoint {
    ground.lowest_point(&State::from_vector(x))
}

/// Scales the quaternion (the four elements from [`State::ATTITUDE`]) to unit length. Within
/// 1e-8 of it (every step of a flight: one RK4 step moves `|q|^2` by ~1e-12), one Newton step
/// of `1 / sqrt(n2)`, `(3 - n2) / 2`, leaves `|q|^2 - 1` at `~3/4 (n2 - 1)^2 < 1e-16` (below
/// rounding) without a square root and a division on the integrator's critical path; farther
/// away, the exact quotient.
#[inline]
fn renormalize(x: &mut StateVector) {
    let q = State::ATTITUDE;
    let n2 = x[q] * x[q] + x[q + 1] * x[q + 1] + x[q + 2] * x[q + 2] + x[q + 3] * x[q + 3];
    let scale = if (n2 - 1.0).abs() <= 1e-8 {
        0.5 * (3.0 - n2)
    } else if n2 > 0.0 {
        1.0 / n2.sqrt()
    } else {
        return;
    };
    for i in q..q + 4 {
        x[i] *= scale;
    }
}

#[inline]
fn check_finite(t_s: f64, x: &StateVector) -> Result<(), DynamicsError> {
    // One branch for the whole state; the field is looked up only on failure.
    if x.iter().fold(true, |all, v| all & v.is_finite()) {
        return Ok(());
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(DynamicsError::NonFiniteState {
            time_s: t_s,
            field: State::FIELD_NAMES[i],
            value: x[i],
        }),
        None => Ok(()),
    }
}

/// Checks the options: positive finite steps and duration, a control period that is a whole
/// multiple of the physics step, no more than [`MAX_PHYSICS_STEPS`] physics steps and
/// [`MAX_RECORDED_SAMPLES`] recorded samples, ordered propulsion limits and plausibility
/// ranges. Returns the physics steps per control period.
///
/// # Errors
/// [`DynamicsError::BadStep`], [`DynamicsError::RateMismatch`], [`DynamicsError::BadParameter`],
/// [`DynamicsError::CapExceeded`], [`DynamicsError::BadRange`].
pub fn validate_options(o: &SimOptions) -> Result<usize, DynamicsError> {
    for dt in [o.physics_dt_s, o.control_dt_s] {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(DynamicsError::BadStep { dt_s: dt });
        }
    }
    if !(o.duration_s.is_finite() && o.duration_s >= 0.0) {
        return Err(DynamicsError::BadParameter {
            name: "duration_s",
            value: o.duration_s,
        });
    }
    let ratio = o.control_dt_s / o.physics_dt_s;
    let n = ratio.round();
    if !ratio.is_finite() || n < 1.0 || (ratio - n).abs() > 1e-9 * ratio {
        return Err(DynamicsError::RateMismatch {
            physics_dt_s: o.physics_dt_s,
            control_dt_s: o.control_dt_s,
        });
    }
    // The sizes, in floating point (they may exceed every integer type) and before any
    // allocation: the recording first (what a long run exhausts), then the work.
    let control_periods = control_periods(o);
    let samples = (control_periods / o.record_every.max(1) as f64).ceil() + 1.0;
    if !within_cap(samples, MAX_RECORDED_SAMPLES) {
        return Err(DynamicsError::CapExceeded {
            what: "recorded samples (duration_s / control_dt_s / record_every + 1)",
            size: samples,
            cap: MAX_RECORDED_SAMPLES,
        });
    }
    let steps = control_periods * n;
    if !within_cap(steps, MAX_PHYSICS_STEPS) {
        return Err(DynamicsError::CapExceeded {
            what: "physics steps (duration_s / physics_dt_s)",
            size: steps,
            cap: MAX_PHYSICS_STEPS,
        });
    }
    if let Some(tau) = o.propulsion.time_constant_s {
        if !(tau.is_finite() && tau > 0.0) {
            return Err(DynamicsError::BadParameter {
                name: "propulsion time_constant_s",
                value: tau,
            });
        }
    }
    let (min, max) = (o.propulsion.min_thrust_n, o.propulsion.max_thrust_n);
    check_range("propulsion thrust_n", min, max)?;
    if min == f64::INFINITY || max == f64::NEG_INFINITY {
        return Err(DynamicsError::BadRange {
            name: "propulsion thrust_n",
            min,
            max,
            reason: "no finite thrust lies in it",
        });
    }
    for (name, [lo, hi]) in o.plausibility.ranges() {
        check_range(name, lo, hi)?;
    }
    // A whole number of at most MAX_PHYSICS_STEPS (checked above when the run has a control
    // period; a run of zero duration takes no step).
    Ok(n.min(MAX_PHYSICS_STEPS as f64) as usize)
}

/// `size <= cap`, false for NaN (a size computed in floating point from user numbers).
pub(crate) fn within_cap(size: f64, cap: u64) -> bool {
    size <= cap as f64
}

/// Control periods of a run (the last one may be partial): `ceil(duration / control_dt)`.
fn control_periods(o: &SimOptions) -> f64 {
    (o.duration_s / o.control_dt_s - 1e-9).ceil().max(0.0)
}

/// A range with no NaN bound and `min <= max`.
fn check_range(name: &'static str, min: f64, max: f64) -> Result<(), DynamicsError> {
    let reason = if min.is_nan() || max.is_nan() {
        "a bound is NaN"
    } else if min > max {
        "min exceeds max"
    } else {
        return Ok(());
    };
    Err(DynamicsError::BadRange {
        name,
        min,
        max,
        reason,
    })
}

/// The plausibility checks of a run: under `Warn`, the first finding of each quantity (one bit
/// each in `warned`) goes to `warnings`, so they stay at most seven.
struct PlausibilityChecks<'a> {
    limits: &'a Plausibility,
    warned: u8,
    warnings: Vec<SimWarning>,
}

impl PlausibilityChecks<'_> {
    #[inline]
    fn check(
        &mut self,
        bit: u8,
        time_s: f64,
        field: &'static str,
        value: f64,
        range: [f64; 2],
    ) -> Result<(), DynamicsError> {
        match self.limits.check(field, value, range) {
            Ok(None) => Ok(()),
            Ok(Some(implausible)) => {
                if self.warned & bit == 0 {
                    self.warned |= bit;
                    self.warnings.push(SimWarning {
                        time_s,
                        implausible,
                    });
                }
                Ok(())
            }
            Err(implausible) => Err(DynamicsError::Implausible {
                time_s,
                implausible,
            }),
        }
    }

    /// The airspeed and the body rates at a control instant.
    #[inline]
    fn state(&mut self, t: f64, state: &State, air: &AirRelative) -> Result<(), DynamicsError> {
        let l = *self.limits;
        let w = &state.rates_body;
        self.check(1, t, "airspeed_mps", air.airspeed_mps, l.airspeed_mps)?;
        self.check(2, t, "rates_body.p", w.x(), l.rate_radps)?;
        self.check(4, t, "rates_body.q", w.y(), l.rate_radps)?;
        self.check(8, t, "rates_body.r", w.z(), l.rate_radps)
    }

    /// The surfaces the control law commands.
    #[inline]
    fn controls(&mut self, t: f64, c: &Controls) -> Result<(), DynamicsError> {
        let (range, d) = (self.limits.surface_rad, &c.surfaces);
        self.check(16, t, "controls.delta_ht_rad", d.delta_ht_rad, range)?;
        self.check(32, t, "controls.delta_vt_rad", d.delta_vt_rad, range)?;
        self.check(64, t, "controls.delta_s_rad", d.delta_s_rad, range)
    }
}

/// Runs a simulation from `initial` at t = 0 until `options.duration_s`, the ground, or the
/// controller's stop.
///
/// # Errors
/// Bad options, a non-finite state (naming the time and the field), or the model's errors.
pub fn simulate<A, W, E, C>(
    aircraft: &Aircraft<A, W, E>,
    initial: &State,
    controller: &mut C,
    options: &SimOptions,
) -> Result<Recording, DynamicsError>
where
    A: AeroModel,
    W: WindField,
    E: Atmosphere,
    C: ControlLaw + ?Sized,
{
    let substeps = validate_options(options)?;
    let dt = options.physics_dt_s;
    let mut x = initial.to_vector();
    check_finite(0.0, &x)?;
    // At most MAX_RECORDED_SAMPLES (validated), so the cast and the sum cannot overflow.
    let n_control = control_periods(options) as usize;
    let every = options.record_every.max(1);
    let mut samples = Vec::with_capacity((n_control / every + 2).min(PREALLOCATED_SAMPLES));
    let mut checks = PlausibilityChecks {
        limits: &options.plausibility,
        warned: 0,
        warnings: Vec::new(),
    };
    let mut thrust: Option<f64> = None;
    let lag = options
        .propulsion
        .time_constant_s
        .map(|tau| 1.0 - (-dt / tau).exp());
    let mut contact = aircraft
        .ground_contact()
        .map(|g| ContactTracker::new(g, &x));
    let mut stop = StopReason::Time;
    let mut t = 0.0;
    let mut k = 0usize;
    loop {
        let state = State::from_vector(&x);
        let mut probe = Controls {
            thrust_n: thrust.unwrap_or(0.0),
            ..Default::default()
        };
        let outputs = match aircraft.evaluate(t, &x, &probe) {
            Ok((_, o)) => o,
            Err(e) => return Err(e),
        };
        checks.state(t, &state, &outputs.air)?;
        if let (Some(ground), None) = (options.ground_altitude_m, &contact) {
            if state.altitude_m() < ground && k > 0 {
                stop = StopReason::GroundContact;
            }
        }
        if k >= n_control && stop == StopReason::Time {
            samples.push(RecordedSample {
                t_s: t,
                state,
                controls: probe,
                air: outputs.air,
            });
            break;
        }
        if stop != StopReason::Time {
            samples.push(RecordedSample {
                t_s: t,
                state,
                controls: probe,
                air: outputs.air,
            });
            break;
        }
        let commanded = match controller.command(t, &state, &outputs) {
            ControlAction::Hold(c) => {
                checks.controls(t, &c)?;
                c
            }
            ControlAction::Stop => {
                stop = StopReason::ControlLaw;
                samples.push(RecordedSample {
                    t_s: t,
                    state,
                    controls: probe,
                    air: outputs.air,
                });
                break;
            }
        };
        let p = &options.propulsion;
        let target = commanded.thrust_n.clamp(p.min_thrust_n, p.max_thrust_n);
        let mut current = match (thrust, lag) {
            (Some(t0), Some(_)) => t0,
            _ => target,
        };
        probe = Controls {
            surfaces: commanded.surfaces,
            thrust_n: current,
        };
        if k % every == 0 {
            samples.push(RecordedSample {
                t_s: t,
                state,
                controls: probe,
                air: outputs.air,
            });
        }
        for j in 0..substeps {
            if let Some(a) = lag {
                current += (target - current) * a;
            }
            let u = Controls {
                surfaces: commanded.surfaces,
                thrust_n: current,
            };
            let ts = t + j as f64 * dt;
            let x0 = x;
            x = options.integrator.step(aircraft, ts, &x, &u, dt)?;
            if options.renormalize_quaternion {
                renormalize(&mut x);
            }
            check_finite(ts + dt, &x)?;
            if let Some(tracker) = &mut contact {
                tracker.step(aircraft, ts, dt, &x0, &x, &u)?;
            }
        }
        thrust = Some(current);
        k += 1;
        t = k as f64 * options.control_dt_s;
    }
    let (contact_events, contact_events_dropped) =
        contact.map_or((Vec::new(), 0), |c| (c.events, c.dropped));
    Ok(Recording {
        final_state: State::from_vector(&x),
        final_time_s: t,
        samples,
        stop,
        warnings: checks.warnings,
        contact_events,
        contact_events_dropped,
    })
}

/// How a [`Schedule`] fills in between its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Piecewise constant: the value of the last point at or before `t` (a point applies from
    /// the first control tick at or after its time).
    #[default]
    Step,
    /// Piecewise linear between neighbouring points; two points at the same time make a jump
    /// (the later one applies from that instant).
    Linear,
}

/// One control channel, for the ready-made manoeuvres of [`Schedule`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Thrust, N.
    Thrust,
    /// Horizontal-tail deflection, rad.
    DeltaHt,
    /// Vertical-tail deflection, rad.
    DeltaVt,
    /// Stator deflection, rad.
    DeltaS,
}

impl Channel {
    fn add(self, c: &mut Controls, amount: f64) {
        match self {
            Channel::Thrust => c.thrust_n += amount,
            Channel::DeltaHt => c.surfaces.delta_ht_rad += amount,
            Channel::DeltaVt => c.surfaces.delta_vt_rad += amount,
            Channel::DeltaS => c.surfaces.delta_s_rad += amount,
        }
    }
}

/// A doublet on one control channel, each quantity named: [`Schedule::doublet`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Doublet {
    /// The channel.
    pub channel: Channel,
    /// When the first half starts, s.
    pub start_s: f64,
    /// The length of each half, s.
    pub width_s: f64,
    /// The deflection of the first half (the second is its negative), in the channel's unit
    /// (N for thrust, rad for a surface).
    pub amplitude: f64,
}

/// Scheduled inputs: [`Controls`] as a piecewise-constant or piecewise-linear function of time,
/// usable as the driver's [`ControlLaw`] (it never stops the run). Before the first point the
/// first value holds, after the last the last value.
///
/// ```text
/// Step:    u(t) = u_i            for t_i <= t < t_{i+1}
/// Linear:  u(t) = u_i + (t - t_i)/(t_{i+1} - t_i) (u_{i+1} - u_i)
/// ```
///
/// ```
/// use mav_dynamics::Controls;
/// use mav_dynamics::simulation::{Channel, Doublet, Schedule};
/// let trim = Controls { thrust_n: 2.19422, ..Default::default() };
/// // +0.05 rad on delta_HT from 1.0 s to 1.5 s, -0.05 rad to 2.0 s, then trim.
/// let s = Schedule::doublet(
///     trim,
///     Doublet { channel: Channel::DeltaHt, start_s: 1.0, width_s: 0.5, amplitude: 0.05 },
/// )?;
/// assert_eq!(s.at(1.2).surfaces.delta_ht_rad, 0.05);
/// assert_eq!(s.at(1.7).surfaces.delta_ht_rad, -0.05);
/// assert_eq!(s.at(2.5), trim);
/// # Ok::<(), mav_dynamics::DynamicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    times_s: Vec<f64>,
    controls: Vec<Controls>,
    interpolation: Interpolation,
}

fn controls_values(c: &Controls) -> [f64; 4] {
    [
        c.thrust_n,
        c.surfaces.delta_ht_rad,
        c.surfaces.delta_vt_rad,
        c.surfaces.delta_s_rad,
    ]
}

impl Schedule {
    /// A schedule of `(time_s, controls)` points.
    ///
    /// # Errors
    /// [`DynamicsError::BadSchedule`] for no points, a non-finite time, a time earlier than
    /// the one before it, or a non-finite control value (with the point's index and value).
    pub fn new(
        points: impl IntoIterator<Item = (f64, Controls)>,
        interpolation: Interpolation,
    ) -> Result<Self, DynamicsError> {
        let (times_s, controls): (Vec<f64>, Vec<Controls>) = points.into_iter().unzip();
        if times_s.is_empty() {
            return Err(DynamicsError::BadSchedule {
                index: 0,
                reason: "a schedule needs at least one point",
                time_s: f64::NAN,
                value: f64::NAN,
            });
        }
        for (index, (&t, c)) in times_s.iter().zip(&controls).enumerate() {
            let bad = |reason, value| DynamicsError::BadSchedule {
                index,
                reason,
                time_s: t,
                value,
            };
            if !t.is_finite() {
                return Err(bad("time is not finite", t));
            }
            if index > 0 && t < times_s[index - 1] {
                return Err(bad("time is earlier than the point before", t));
            }
            if let Some(v) = controls_values(c).into_iter().find(|v| !v.is_finite()) {
                return Err(bad("control value is not finite", v));
            }
        }
        Ok(Schedule {
            times_s,
            controls,
            interpolation,
        })
    }

    /// A doublet on one channel about `trim`: `+amplitude` from `start_s` for `width_s`, then
    /// `-amplitude` for `width_s`, then `trim` (piecewise constant).
    ///
    /// # Errors
    /// [`DynamicsError::BadParameter`] for a width that is not positive and finite;
    /// [`DynamicsError::BadSchedule`] for non-finite start, trim or amplitude.
    pub fn doublet(trim: Controls, doublet: Doublet) -> Result<Self, DynamicsError> {
        let Doublet {
            channel,
            start_s,
            width_s,
            amplitude,
        } = doublet;
        if !(width_s.is_finite() && width_s > 0.0) {
            return Err(DynamicsError::BadParameter {
                name: "doublet width_s",
                value: width_s,
            });
        }
        let mut up = trim;
        channel.add(&mut up, amplitude);
        let mut down = trim;
        channel.add(&mut down, -amplitude);
        Schedule::new(
            [
                (start_s, trim),
                (start_s, up),
                (start_s + width_s, down),
                (start_s + 2.0 * width_s, trim),
            ],
            Interpolation::Step,
        )
    }

    /// The controls at time `t_s` (no allocation: a binary search).
    pub fn at(&self, t_s: f64) -> Controls {
        // Number of points at or before t.
        let i = self.times_s.partition_point(|&ti| ti <= t_s);
        if i == 0 {
            return self.controls[0];
        }
        if i == self.times_s.len() || self.interpolation == Interpolation::Step {
            return self.controls[i - 1];
        }
        // t_{i-1} <= t < t_i, so the interval has positive length.
        let (t0, t1) = (self.times_s[i - 1], self.times_s[i]);
        let f = (t_s - t0) / (t1 - t0);
        let (a, b) = (&self.controls[i - 1], &self.controls[i]);
        let l = |x: f64, y: f64| x + f * (y - x);
        Controls {
            thrust_n: l(a.thrust_n, b.thrust_n),
            surfaces: mav_aero::Surfaces {
                delta_ht_rad: l(a.surfaces.delta_ht_rad, b.surfaces.delta_ht_rad),
                delta_vt_rad: l(a.surfaces.delta_vt_rad, b.surfaces.delta_vt_rad),
                delta_s_rad: l(a.surfaces.delta_s_rad, b.surfaces.delta_s_rad),
            },
        }
    }

    /// The points' times, s.
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }
}

impl ControlLaw for Schedule {
    fn command(&mut self, t_s: f64, _state: &State, _outputs: &Outputs) -> ControlAction {
        ControlAction::Hold(self.at(t_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quaternion_with_norm2(n2: f64) -> StateVector {
        let mut x = StateVector::zeros();
        let q = [0.5f64, -0.5, 0.7, 0.1];
        let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        for (i, c) in q.iter().enumerate() {
            x[State::ATTITUDE + i] = c / norm * n2.sqrt();
        }
        x
    }

    #[test]
    fn analytic_renormalisation_restores_unit_length() {
        // Near unit length (the Newton step) and far from it (the exact quotient).
        for n2 in [
            1.0 + 1e-12,
            1.0 - 1e-9,
            1.0 + 1e-8,
            1.0 - 1e-8,
            1.0 + 2e-8,
            4.0,
            1e-6,
        ] {
            let mut x = quaternion_with_norm2(n2);
            renormalize(&mut x);
            let q = State::ATTITUDE;
            let got: f64 = (q..q + 4).map(|i| x[i] * x[i]).sum();
            assert!((got - 1.0).abs() <= 1e-15, "|q|^2 = {n2} -> {got}");
        }
        let mut zero = StateVector::zeros();
        renormalize(&mut zero);
        assert_eq!(zero, StateVector::zeros());
    }
}
