//! Flight-mode scheduler, generic over the caller's mode set (ch.4 sec.8 switches trim inputs
//! and active loops per flight mode).
//!
//! ```text
//! each update, at time t in mode m (entered at t_m with altitude h_m):
//!   1. the first transition of m whose condition holds switches to its target mode
//!      (one switch per update): trim and loops change, newly active loops start as the
//!      target mode's `transfer` says (bumpless by default)
//!   2. altitude reference: h_ref, or with a ramp rate r: h_m + sign(h_ref − h_m) min(r (t − t_m), |h_ref − h_m|)
//!   2b. the mode's test signal, if any, added to its reference ([`Excitation`], at t − t_m)
//!   3. optional outer loop (`update_with`): the caller may replace the references
//!   4. autopilot update (trim + loop increments)
//! ```
//!
//! Fixed capacity, no heap: a schedule holds at most [`MAX_MODES`] modes and a mode at most
//! [`MAX_EXITS`] exits (a flight computer builds it once, on the stack or in a `static`).
//!
//! Non-finite measurements (a failed sensor) corrupt nothing:
//! * an exit on the altitude or the heading does not hold on a non-finite value of it;
//! * a non-finite heading adds no turn in that update (the next finite heading adds the whole
//!   change since the last finite one, so [`ExitCondition::TurnedThrough`] still counts the
//!   turn, if it is below half a circle between finite samples);
//! * a mode entered on a non-finite altitude ramps its altitude reference from the last finite
//!   altitude measured (with none yet, from the first finite one; until then the reference
//!   is the mode's altitude, and the altitude loop holds its command);
//! * the autopilot holds the command of a channel whose measurement or reference is not
//!   finite ([`Autopilot::update`]).

use crate::autopilot::{
    Autopilot, Controls, LoopSet, Measurements, References, Transfer, check_mode,
};
use crate::block::{SampleTime, wrap_angle};
use crate::energy::Protections;
use crate::error::{ControlError, Result, finite};
use crate::excitation::Excitation;

/// The most modes a [`Scheduler`] holds.
pub const MAX_MODES: usize = 16;

/// The most exits a [`FlightMode`] holds.
pub const MAX_EXITS: usize = 4;

/// When to leave a mode.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ExitCondition {
    /// After this long in the mode, s.
    TimeInMode {
        /// Duration, s.
        seconds: f64,
    },
    /// At this scheduler time (since the first update), s.
    AtTime {
        /// Time, s.
        t_s: f64,
    },
    /// Altitude at or above this value, m.
    AltitudeAbove {
        /// Threshold, m.
        altitude_m: f64,
    },
    /// Altitude at or below this value, m.
    AltitudeBelow {
        /// Threshold, m.
        altitude_m: f64,
    },
    /// Altitude within `tolerance_m` of `altitude_m`.
    AltitudeWithin {
        /// Target, m.
        altitude_m: f64,
        /// Half-width, m.
        tolerance_m: f64,
    },
    /// Heading within `tolerance_rad` of `heading_rad` (wrapped difference).
    HeadingWithin {
        /// Target, rad.
        heading_rad: f64,
        /// Half-width, rad.
        tolerance_rad: f64,
    },
    /// Heading changed by at least `angle_rad` (unwrapped, either direction) since the mode
    /// was entered: `pi` is a half circle, `6 pi` three circles.
    TurnedThrough {
        /// Accumulated heading change, rad.
        angle_rad: f64,
    },
}

impl ExitCondition {
    fn validate(&self) -> Result<()> {
        match *self {
            Self::TimeInMode { seconds } => finite("transition time in mode", seconds).map(|_| ()),
            Self::AtTime { t_s } => finite("transition time", t_s).map(|_| ()),
            Self::AltitudeAbove { altitude_m } | Self::AltitudeBelow { altitude_m } => {
                finite("transition altitude", altitude_m).map(|_| ())
            }
            Self::AltitudeWithin {
                altitude_m,
                tolerance_m,
            } => {
                finite("transition altitude", altitude_m)?;
                crate::error::time_constant_like("altitude tolerance", tolerance_m)
            }
            Self::HeadingWithin {
                heading_rad,
                tolerance_rad,
            } => {
                finite("transition heading", heading_rad)?;
                crate::error::time_constant_like("heading tolerance", tolerance_rad)
            }
            Self::TurnedThrough { angle_rad } => finite("turn angle", angle_rad).map(|_| ()),
        }
    }
}

/// A transition: when `condition` holds, go to `next`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition<M> {
    /// When the mode ends.
    pub condition: ExitCondition,
    /// Target mode.
    pub next: M,
}

/// One flight mode: trim, loops, references, exits (at most [`MAX_EXITS`], in a fixed array:
/// the mode is `Copy` when `M` is).
#[derive(Clone, Copy)]
pub struct FlightMode<M> {
    /// The caller's name for the mode.
    pub id: M,
    /// Open-loop inputs (thrust and surfaces) of this mode's trim point.
    pub trim: Controls,
    /// Loops running in this mode.
    pub loops: LoopSet,
    /// References (only those of active loops matter).
    pub references: References,
    /// Altitude reference ramp, m/s (`None`: step to `references.altitude_m`).
    pub altitude_rate_mps: Option<f64>,
    /// How loops switched on by entering this mode start.
    pub transfer: Transfer,
    /// A test signal added to one reference (a flight test's step, sine or doublet).
    pub excitation: Option<Excitation>,
    /// The exits; entries from `exits_given` (capped at `MAX_EXITS`) on are unused fillers.
    exits: [Transition<M>; MAX_EXITS],
    /// Exits given to [`then`](Self::then), possibly more than `MAX_EXITS` (then the
    /// scheduler rejects the mode).
    exits_given: usize,
}

impl<M: Copy> FlightMode<M> {
    /// A mode with no loops, zero references, no ramp, bumpless transfer and no exits.
    pub fn new(id: M, trim: Controls) -> Self {
        let unused = Transition {
            condition: ExitCondition::TimeInMode { seconds: 0.0 },
            next: id,
        };
        Self {
            id,
            trim,
            loops: LoopSet::NONE,
            references: References::default(),
            altitude_rate_mps: None,
            transfer: Transfer::Bumpless,
            excitation: None,
            exits: [unused; MAX_EXITS],
            exits_given: 0,
        }
    }
}

impl<M> FlightMode<M> {
    /// Builder: active loops.
    #[must_use]
    pub fn with_loops(mut self, loops: LoopSet) -> Self {
        self.loops = loops;
        self
    }

    /// Builder: references.
    #[must_use]
    pub fn with_references(mut self, references: References) -> Self {
        self.references = references;
        self
    }

    /// Builder: altitude ramp rate, m/s.
    #[must_use]
    pub fn with_altitude_rate(mut self, rate_mps: f64) -> Self {
        self.altitude_rate_mps = Some(rate_mps);
        self
    }

    /// Builder: transfer on entry.
    #[must_use]
    pub fn with_transfer(mut self, transfer: Transfer) -> Self {
        self.transfer = transfer;
        self
    }

    /// Builder: a test signal on one reference ([`Excitation`]), timed from the mode's entry.
    #[must_use]
    pub fn with_excitation(mut self, excitation: Excitation) -> Self {
        self.excitation = Some(excitation);
        self
    }

    /// Builder: add an exit, checked after those added before. A mode holds [`MAX_EXITS`]
    /// exits: beyond that the exit is not stored, and [`Scheduler::new`] rejects the mode
    /// with [`ControlError::TooManyExits`] (the builder itself cannot fail).
    #[must_use]
    pub fn then(mut self, condition: ExitCondition, next: M) -> Self {
        if let Some(slot) = self.exits.get_mut(self.exits_given) {
            *slot = Transition { condition, next };
        }
        self.exits_given = self.exits_given.saturating_add(1);
        self
    }

    /// The exits, in the order they are checked.
    #[must_use]
    pub fn transitions(&self) -> &[Transition<M>] {
        &self.exits[..self.exits_given.min(MAX_EXITS)]
    }
}

impl<M: PartialEq> PartialEq for FlightMode<M> {
    /// Field by field and exit by exit (the unused exit slots do not count).
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
            && self.trim == other.trim
            && self.loops == other.loops
            && self.references == other.references
            && self.altitude_rate_mps == other.altitude_rate_mps
            && self.transfer == other.transfer
            && self.excitation == other.excitation
            && self.exits_given == other.exits_given
            && self.transitions() == other.transitions()
    }
}

impl<M: core::fmt::Debug> core::fmt::Debug for FlightMode<M> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let mut d = f.debug_struct("FlightMode");
        d.field("id", &self.id)
            .field("trim", &self.trim)
            .field("loops", &self.loops)
            .field("references", &self.references)
            .field("altitude_rate_mps", &self.altitude_rate_mps)
            .field("transfer", &self.transfer)
            .field("excitation", &self.excitation)
            .field("transitions", &self.transitions());
        if self.exits_given > MAX_EXITS {
            d.field("exits_given", &self.exits_given);
        }
        d.finish()
    }
}

/// What one scheduler update produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step<M> {
    /// The mode the commands belong to.
    pub mode: M,
    /// `Some((from, to))` if the mode changed in this update.
    pub switched: Option<(M, M)>,
    /// The references used (after the altitude ramp).
    pub references: References,
    /// Thrust and surface commands.
    pub commands: Controls,
    /// What the envelope protections and limits did ([`Autopilot::protections`]).
    pub protections: Protections,
}

/// The scheduler; see the [module docs](self). Fixed size (no heap): up to [`MAX_MODES`]
/// modes of up to [`MAX_EXITS`] exits each.
#[derive(Clone)]
pub struct Scheduler<M> {
    /// The modes; entries from `n_modes` on are unused copies of the first.
    modes: [FlightMode<M>; MAX_MODES],
    n_modes: usize,
    /// Index of the target mode of each exit (same layout as the modes' exits).
    targets: [[usize; MAX_EXITS]; MAX_MODES],
    current: usize,
    autopilot: Autopilot,
    t_s: f64,
    t_entry_s: f64,
    /// Start of the current mode's altitude ramp (`None`: no finite altitude measured yet).
    entry_altitude_m: Option<f64>,
    /// The last finite altitude measured.
    last_altitude_m: Option<f64>,
    turned_rad: f64,
    /// The last finite heading measured (the origin of the next turn increment).
    last_heading_rad: Option<f64>,
    started: bool,
}

impl<M: core::fmt::Debug> core::fmt::Debug for Scheduler<M> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Scheduler")
            .field("modes", &&self.modes[..self.n_modes])
            .field("current", &self.current)
            .field("autopilot", &self.autopilot)
            .field("t_s", &self.t_s)
            .field("t_entry_s", &self.t_entry_s)
            .field("entry_altitude_m", &self.entry_altitude_m)
            .field("last_altitude_m", &self.last_altitude_m)
            .field("turned_rad", &self.turned_rad)
            .field("last_heading_rad", &self.last_heading_rad)
            .field("started", &self.started)
            .finish()
    }
}

impl<M: Copy + PartialEq + core::fmt::Debug> Scheduler<M> {
    /// A scheduler over `modes` (copied in) that starts in `initial`, driving `autopilot`
    /// (its loops, gains and limits are kept; its trim and active loops are replaced by the
    /// mode's).
    ///
    /// # Errors
    /// [`ControlError::EmptySchedule`]; [`ControlError::TooManyModes`] for more than
    /// [`MAX_MODES`] modes; [`ControlError::TooManyExits`] for a mode given more than
    /// [`MAX_EXITS`] exits; [`ControlError::BadSchedule`] for a duplicate mode, a
    /// transition to an unknown mode, an unknown `initial` mode, or a ramp rate that is not
    /// finite and positive; [`ControlError::ConflictingLoops`] for a mode with altitude and
    /// pitch both on; [`ControlError::NonFinite`] for non-finite trims, references or
    /// thresholds.
    pub fn new(mut autopilot: Autopilot, modes: &[FlightMode<M>], initial: M) -> Result<Self> {
        let Some(&first) = modes.first() else {
            return Err(ControlError::EmptySchedule);
        };
        if modes.len() > MAX_MODES {
            return Err(ControlError::TooManyModes {
                modes: modes.len(),
                max: MAX_MODES,
            });
        }
        let index = |id: M| modes.iter().position(|m| m.id == id);
        let mut targets = [[0; MAX_EXITS]; MAX_MODES];
        for (i, m) in modes.iter().enumerate() {
            if index(m.id) != Some(i) {
                return Err(ControlError::BadSchedule {
                    mode_index: i,
                    reason: "duplicate mode id",
                });
            }
            check_mode(&m.trim, &m.loops, i, autopilot.energy_control().is_some())?;
            let r = &m.references;
            for (name, v) in [
                ("reference altitude", r.altitude_m),
                ("reference pitch", r.pitch_rad),
                ("reference heading", r.heading_rad),
                ("reference bank", r.bank_rad),
                ("reference airspeed", r.airspeed_mps),
                ("reference climb rate", r.climb_rate_mps),
            ] {
                finite(name, v)?;
            }
            if let Some(rate) = m.altitude_rate_mps {
                if !(rate.is_finite() && rate > 0.0) {
                    return Err(ControlError::BadSchedule {
                        mode_index: i,
                        reason: "altitude ramp rate must be finite and > 0",
                    });
                }
            }
            if m.exits_given > MAX_EXITS {
                return Err(ControlError::TooManyExits {
                    mode_index: i,
                    exits: m.exits_given,
                    max: MAX_EXITS,
                });
            }
            for (t, target) in m.transitions().iter().zip(&mut targets[i]) {
                t.condition.validate()?;
                *target = index(t.next).ok_or(ControlError::BadSchedule {
                    mode_index: i,
                    reason: "transition to a mode not in the schedule",
                })?;
            }
        }
        let current = index(initial).ok_or(ControlError::BadSchedule {
            mode_index: 0,
            reason: "initial mode not in the schedule",
        })?;
        let m = &modes[current];
        autopilot.set_mode(m.trim, m.loops, Transfer::Reset)?;
        let mut stored = [first; MAX_MODES];
        stored[..modes.len()].copy_from_slice(modes);
        Ok(Self {
            modes: stored,
            n_modes: modes.len(),
            targets,
            current,
            autopilot,
            t_s: 0.0,
            t_entry_s: 0.0,
            entry_altitude_m: None,
            last_altitude_m: None,
            turned_rad: 0.0,
            last_heading_rad: None,
            started: false,
        })
    }

    /// The current mode's id.
    #[must_use]
    pub fn mode(&self) -> M {
        self.modes[self.current].id
    }

    /// The current mode (its trim, loops, references and exits).
    #[must_use]
    pub fn current(&self) -> &FlightMode<M> {
        &self.modes[self.current]
    }

    /// The modes of the schedule, in the order given to [`new`](Self::new).
    #[must_use]
    pub fn modes(&self) -> &[FlightMode<M>] {
        &self.modes[..self.n_modes]
    }

    /// Time since the first update, s.
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.t_s
    }

    /// Time spent in the current mode, s.
    #[must_use]
    pub fn time_in_mode_s(&self) -> f64 {
        self.t_s - self.t_entry_s
    }

    /// Heading change accumulated in the current mode, rad (unwrapped, signed).
    #[must_use]
    pub fn turned_rad(&self) -> f64 {
        self.turned_rad
    }

    /// The autopilot (loop states, last commands).
    #[must_use]
    pub fn autopilot(&self) -> &Autopilot {
        &self.autopilot
    }

    /// The autopilot, mutable (to retune loops between runs or mid-flight).
    pub fn autopilot_mut(&mut self) -> &mut Autopilot {
        &mut self.autopilot
    }

    /// Hands the control back to the current mode: its trim and loops are applied to the
    /// autopilot again, and every loop of the mode starts at the next update as `transfer`
    /// says ([`Autopilot::reengage`]). A flight computer calls it when it leaves a failsafe
    /// (whose commands the loops never saw), usually with [`Transfer::Reset`]. The mode, its
    /// time, turn and altitude ramp go on unchanged.
    pub fn reengage(&mut self, transfer: Transfer) {
        let m = &self.modes[self.current];
        // Validated in `new`: cannot fail.
        let _ = self.autopilot.set_mode(m.trim, m.loops, transfer);
        self.autopilot.reengage(transfer);
    }

    /// Enter mode `index` (the measurements of this update already observed).
    fn enter(&mut self, index: usize) {
        self.current = index;
        self.t_entry_s = self.t_s;
        self.entry_altitude_m = self.last_altitude_m;
        self.turned_rad = 0.0;
    }

    fn holds(&self, c: &ExitCondition, y: &Measurements) -> bool {
        let h = y.altitude_m;
        let psi = y.heading_rad;
        match *c {
            ExitCondition::TimeInMode { seconds } => self.time_in_mode_s() >= seconds,
            ExitCondition::AtTime { t_s } => self.t_s >= t_s,
            ExitCondition::AltitudeAbove { altitude_m } => h.is_finite() && h >= altitude_m,
            ExitCondition::AltitudeBelow { altitude_m } => h.is_finite() && h <= altitude_m,
            ExitCondition::AltitudeWithin {
                altitude_m,
                tolerance_m,
            } => h.is_finite() && (h - altitude_m).abs() <= tolerance_m,
            ExitCondition::HeadingWithin {
                heading_rad,
                tolerance_rad,
            } => psi.is_finite() && wrap_angle(psi - heading_rad).abs() <= tolerance_rad,
            ExitCondition::TurnedThrough { angle_rad } => self.turned_rad.abs() >= angle_rad,
        }
    }

    /// One update at sample time `dt` with `measurements` (altitude positive up, angles in
    /// rad); the time advances by `dt` after the update. Allocates nothing.
    pub fn update(&mut self, dt: SampleTime, measurements: &Measurements) -> Step<M> {
        self.update_with(dt, measurements, |_, _| {})
    }

    /// As [`update`](Self::update), with an outer loop: `guide(mode, references)` may change
    /// the references after the mode switch and the altitude ramp, before the autopilot
    /// runs (a track-guidance course command in place of the mode's fixed heading, say;
    /// see [`LateralGuidance`](crate::LateralGuidance)). Allocates nothing.
    pub fn update_with<F: FnOnce(&FlightMode<M>, &mut References)>(
        &mut self,
        dt: SampleTime,
        measurements: &Measurements,
        guide: F,
    ) -> Step<M> {
        let y = measurements;
        if y.altitude_m.is_finite() {
            self.last_altitude_m = Some(y.altitude_m);
        }
        let heading = Some(y.heading_rad).filter(|h| h.is_finite());
        if !self.started {
            self.started = true;
            self.enter(self.current);
        } else if let (Some(h), Some(h0)) = (heading, self.last_heading_rad) {
            let mut d = wrap_angle(h - h0);
            if !d.is_finite() {
                // h - h0 overflowed (headings near ±f64::MAX): wrap each first.
                d = wrap_angle(wrap_angle(h) - wrap_angle(h0));
            }
            self.turned_rad += d;
        }
        if heading.is_some() {
            self.last_heading_rad = heading;
        }
        if self.entry_altitude_m.is_none() {
            // Entered before any finite altitude: the ramp starts at the first one.
            self.entry_altitude_m = self.last_altitude_m;
        }
        let mut switched = None;
        let from = self.current;
        let exits = self.modes[from].transitions();
        let next = exits
            .iter()
            .zip(self.targets[from])
            .find(|(t, _)| self.holds(&t.condition, y))
            .map(|(_, to)| to);
        if let Some(to) = next {
            self.enter(to);
            let m = &self.modes[to];
            // Validated in `new`: cannot fail.
            let _ = self.autopilot.set_mode(m.trim, m.loops, m.transfer);
            switched = Some((self.modes[from].id, m.id));
        }
        let m = &self.modes[self.current];
        let mut r = m.references;
        if let (Some(rate), Some(h_m)) = (m.altitude_rate_mps, self.entry_altitude_m) {
            let span = r.altitude_m - h_m;
            let climbed = rate * self.time_in_mode_s();
            r.altitude_m = h_m + span.signum() * climbed.min(span.abs());
            // the ramp's rate as the climb-rate feed-forward while it runs
            if climbed < span.abs() {
                r.climb_rate_mps = span.signum() * rate;
            }
        }
        if let Some(e) = &m.excitation {
            e.apply(self.time_in_mode_s(), &mut r);
        }
        guide(m, &mut r);
        let commands = self.autopilot.update(dt, &r, y);
        self.t_s += dt.seconds();
        Step {
            mode: m.id,
            switched,
            references: r,
            commands,
            protections: self.autopilot.protections(),
        }
    }
}
