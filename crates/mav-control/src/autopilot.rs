//! The autopilot: the thesis's loops around a trim point.
//!
//! ```text
//! delta_HT = delta_HT,trim + (altitude PD  or  pitch PID)      (never both: ConflictingLoops)
//! delta_VT = delta_VT,trim + heading PID        (wrapped error)
//! delta_S  = delta_S,trim  + bank PID
//! T        = T_trim        + airspeed PID       (beyond the thesis; K > 0, N per m/s)
//! delta_S += k_TS (T − T_trim)                  (beyond the thesis: motor-torque cross-feed,
//!                                                off by default, k_TS = 0)
//!
//! energy control (beyond the thesis, LoopSet::energy, in place of altitude, pitch and
//! airspeed):
//! (T, theta_dem) = TECS(h_ref, hdot_ff, V_ref; h, hdot, V, theta, alpha)   (crate::energy)
//! delta_HT = delta_HT,trim + pitch PID(theta_dem − theta)
//! ```
//! With a [`TurnCoordination`] ([`Autopilot::set_turn_coordination`], beyond the thesis) the
//! heading error also banks the vehicle into the turn it asks for:
//! ```text
//! psi_dot_dem = clamp(k_psi wrap(psi_ref − psi_c), −r_max, r_max)
//! psi_c      += psi_dot_dem dt                 (the heading loop's reference: it turns at the
//!                                               demanded rate from the heading at engagement)
//! bank_ref   += atan(V psi_dot_dem / g)        (the coordinated turn's bank, eq 3.46's relation)
//! ```
//! so the rudder follows a heading that turns as the bank turns the vehicle, instead of
//! skidding it round towards a step.
//! With an [`Envelope`] ([`Autopilot::set_envelope`]) the bank reference is clipped to the
//! bank limit, and the energy control keeps the angle of attack and the airspeed inside it;
//! [`Autopilot::protections`] says what acted in the last update. With a
//! [`GainSchedule`] ([`Autopilot::set_gain_schedule`]) the pitch, bank, heading and altitude
//! gains follow the measured airspeed.
//! The cross-feed moves the stators with the thrust the airspeed loop adds, as the trims do
//! between level flight and climb (thesis Table 3.1: 0.0904 rad at 2.1941 N, 0.1001 rad at
//! 2.5663 N, i.e. k_TS = 0.026 rad/N), so the motor reaction torque `k_Q T` stays balanced
//! without waiting for the bank loop.
//! Every channel is clamped into its total limits; the loop's own output limits are those
//! limits shifted by the trim, so the anti-windup acts on the real saturation. An inactive
//! loop contributes 0 (the channel sits at trim).
//!
//! A non-finite measurement or reference of an active loop (a failed sensor) holds that
//! channel's last command for the sample; the other channels run on. The commands are
//! always finite.

use mav_frames::Surfaces;

use crate::block::{Controller, Limits, Reset, SampleTime};
use crate::energy::{EnergyInputs, Envelope, Protections, Tecs};
use crate::error::{ControlError, Result, finite};
use crate::gain_schedule::GainSchedule;
use crate::pid::{Pid, PidGains, PidOptions};
use crate::thesis;

/// Thrust and surfaces: the open-loop inputs of a trim point (from `mav-trim` or
/// Table 3.1) and the autopilot's output (trim plus loop increments, clamped). The one
/// control-input type of the workspace, the one `mav-dynamics` holds over a step.
pub use mav_frames::Controls;

/// Which loops run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LoopSet {
    /// Altitude via delta_HT.
    pub altitude: bool,
    /// Pitch via delta_HT.
    pub pitch: bool,
    /// Heading (or course) via delta_VT.
    pub heading: bool,
    /// Bank via delta_S.
    pub bank: bool,
    /// Airspeed via thrust.
    pub airspeed: bool,
    /// Altitude and airspeed together via thrust and pitch: the total-energy control
    /// ([`crate::energy`]; excludes altitude, pitch and airspeed; needs
    /// [`Autopilot::set_energy_control`]).
    pub energy: bool,
}

impl LoopSet {
    /// No loop: open-loop trim inputs.
    pub const NONE: Self = Self {
        altitude: false,
        pitch: false,
        heading: false,
        bank: false,
        airspeed: false,
        energy: false,
    };
}

/// Loop references (only those of active loops are read).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct References {
    /// Altitude, m (positive up).
    pub altitude_m: f64,
    /// Pitch angle, rad.
    pub pitch_rad: f64,
    /// Heading (or course), rad.
    pub heading_rad: f64,
    /// Bank angle, rad.
    pub bank_rad: f64,
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Climb-rate feed-forward, m/s (positive up): read by the energy control only; the
    /// scheduler sets it to the altitude ramp's rate while the ramp runs.
    pub climb_rate_mps: f64,
}

/// Measurements fed back (only those the active loops need are read).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurements {
    /// Altitude, m (positive up).
    pub altitude_m: f64,
    /// Pitch angle, rad.
    pub pitch_rad: f64,
    /// Heading (or course), rad.
    pub heading_rad: f64,
    /// Bank angle, rad.
    pub bank_rad: f64,
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Climb rate, m/s (positive up; the energy control).
    pub climb_rate_mps: f64,
    /// Angle of attack, rad (the energy control's alpha limiter; NaN: no limiting).
    pub alpha_rad: f64,
}

/// Bank-to-turn coordination (see the [module docs](self)): a heading error flown by the
/// rudder alone skids; with this, the bank loop banks into the turn too.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnCoordination {
    /// Heading error to turn-rate demand `k_psi`, 1/s.
    pub heading_to_turn_rate_per_s: f64,
    /// Largest turn-rate demand `r_max`, rad/s.
    pub max_turn_rate_rps: f64,
}

impl TurnCoordination {
    /// For the thesis MAV at 12-20 m/s: `k_psi` = 2 1/s (a 5 deg error asks 10 deg/s: the
    /// heading reference's time constant 0.5 s, fast against the track guidance's), `r_max` =
    /// 0.2 rad/s (the profile's turn, thesis sec.8.3: 0.30 rad of bank at 15 m/s). Our
    /// choice, not thesis data: 1 and 0.5 1/s let the track guidance's cross-track grow past
    /// the Monte Carlo's 20 m in 8 and 13 of 500 runs (docs/flights.md).
    pub const THESIS_MAV: Self = Self {
        heading_to_turn_rate_per_s: 2.0,
        max_turn_rate_rps: 0.2,
    };

    /// # Errors
    /// A gain or rate that is not finite and > 0.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("turn coordination gain", self.heading_to_turn_rate_per_s),
            ("turn coordination rate limit", self.max_turn_rate_rps),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ControlError::NotPositive { name, value: v });
            }
        }
        Ok(())
    }

    /// The turn rate the heading error asks for, rad/s (0 for a non-finite error).
    #[must_use]
    pub fn turn_rate_rps(&self, heading_error_rad: f64) -> f64 {
        if !heading_error_rad.is_finite() {
            return 0.0;
        }
        (self.heading_to_turn_rate_per_s * crate::block::wrap_angle(heading_error_rad))
            .clamp(-self.max_turn_rate_rps, self.max_turn_rate_rps)
    }

    /// The bank of the coordinated turn at `turn_rate_rps` and `airspeed_mps`, rad (0 for a
    /// non-finite airspeed).
    #[must_use]
    pub fn bank_rad(turn_rate_rps: f64, airspeed_mps: f64) -> f64 {
        if !(turn_rate_rps.is_finite() && airspeed_mps.is_finite()) {
            return 0.0;
        }
        crate::math::atan(airspeed_mps.max(0.0) * turn_rate_rps / G_MPS2)
    }
}

/// Standard gravity, m/s².
const G_MPS2: f64 = 9.806_65;

/// The five loops.
#[derive(Debug, Clone, PartialEq)]
pub struct AutopilotLoops {
    /// Altitude loop (output: delta_HT increment).
    pub altitude: Pid,
    /// Pitch loop (output: delta_HT increment).
    pub pitch: Pid,
    /// Heading loop (output: delta_VT increment).
    pub heading: Pid,
    /// Bank loop (output: delta_S increment).
    pub bank: Pid,
    /// Airspeed loop (output: thrust increment, N).
    pub airspeed: Pid,
}

/// Starting gains of the airspeed-on-thrust loop (not in the thesis): `kp = 0.3 N per m/s`,
/// `ki = 0.05 N per m`, about the vehicle's own drag slope `m |X_u| = 0.46 * 0.56`.
/// Untuned; design your own for demanding wind cases.
pub const AIRSPEED_GAINS: PidGains = PidGains {
    kp: 0.3,
    ki: 0.05,
    kd: 0.0,
};

impl AutopilotLoops {
    /// The thesis loops ([`thesis`] module) plus the airspeed loop with [`AIRSPEED_GAINS`].
    #[must_use]
    pub fn thesis() -> Self {
        Self {
            altitude: thesis::altitude_loop(),
            pitch: thesis::pitch_loop(),
            heading: thesis::heading_loop(),
            bank: thesis::bank_loop(),
            airspeed: Pid::from_valid(AIRSPEED_GAINS, PidOptions::default()),
        }
    }
}

impl Default for AutopilotLoops {
    fn default() -> Self {
        Self::thesis()
    }
}

/// Total limits per channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelLimits {
    /// delta_HT, rad.
    pub delta_ht: Limits,
    /// delta_VT, rad.
    pub delta_vt: Limits,
    /// delta_S, rad.
    pub delta_s: Limits,
    /// Thrust, N.
    pub thrust: Limits,
}

impl Default for ChannelLimits {
    /// ±0.349 rad (20 deg, the range of the CFD tables A.3) on every surface; thrust 0-5 N
    /// (a placeholder: the thesis gives no motor limit).
    fn default() -> Self {
        let s = Limits::from_valid(-0.349, 0.349);
        Self {
            delta_ht: s,
            delta_vt: s,
            delta_s: s,
            thrust: Limits::from_valid(0.0, 5.0),
        }
    }
}

/// How newly enabled loops start when the mode changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Transfer {
    /// Loops with integral action start bumplessly ([`Pid::engage`] with the previous channel
    /// command minus the new trim); loops without it (the altitude PD) start from zero state,
    /// because a PD has no integrator to absorb the difference and a bias would stay as a
    /// permanent offset.
    #[default]
    Bumpless,
    /// Every new loop starts bumplessly, PD included (its bias stays).
    BumplessAll,
    /// Every new loop starts from zero state (the output may jump).
    Reset,
}

/// The autopilot; see the [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct Autopilot {
    loops: AutopilotLoops,
    limits: ChannelLimits,
    trim: Controls,
    active: LoopSet,
    pending: LoopSet,
    transfer: Transfer,
    last: Controls,
    thrust_to_stator_rad_per_n: f64,
    energy: Option<Tecs>,
    envelope: Option<Envelope>,
    protections: Protections,
    schedule: Option<GainSchedule>,
    coordination: Option<TurnCoordination>,
    /// The coordinated heading reference `psi_c`, rad (NaN: starts at the measured heading).
    coordinated_heading_rad: f64,
    /// The energy control is held off: its modes fly the altitude and airspeed loops.
    energy_standby: bool,
    /// The energy control engages from the last commands whatever the transfer (the end of
    /// a standby).
    energy_handover: bool,
}

impl Autopilot {
    /// An autopilot around `trim` with `active` loops (started from zero state).
    ///
    /// # Errors
    /// [`ControlError::ConflictingLoops`] if altitude and pitch are both active,
    /// [`ControlError::NonFinite`] for a non-finite trim value.
    pub fn new(
        loops: AutopilotLoops,
        limits: ChannelLimits,
        trim: Controls,
        active: LoopSet,
    ) -> Result<Self> {
        let mut ap = Self {
            loops,
            limits,
            trim: Controls::default(),
            active: LoopSet::NONE,
            pending: LoopSet::NONE,
            transfer: Transfer::Reset,
            last: trim,
            thrust_to_stator_rad_per_n: 0.0,
            energy: None,
            envelope: None,
            protections: Protections::default(),
            schedule: None,
            coordination: None,
            coordinated_heading_rad: f64::NAN,
            energy_standby: false,
            energy_handover: false,
        };
        ap.set_mode(trim, active, Transfer::Reset)?;
        ap.last = ap.open_loop();
        Ok(ap)
    }

    /// The thesis loops with default limits.
    ///
    /// # Errors
    /// As [`Autopilot::new`].
    pub fn thesis(trim: Controls, active: LoopSet) -> Result<Self> {
        Self::new(
            AutopilotLoops::thesis(),
            ChannelLimits::default(),
            trim,
            active,
        )
    }

    /// Switch trim and active loops. Loops that stay active keep their state (the trim change
    /// passes straight through, as a feed-forward); newly active loops start as `transfer`
    /// says at the next [`update`](Self::update).
    ///
    /// # Errors
    /// [`ControlError::ConflictingLoops`] (mode index 0) if altitude and pitch are both
    /// active, [`ControlError::NonFinite`] for a non-finite trim value. Nothing changes then.
    pub fn set_mode(&mut self, trim: Controls, active: LoopSet, transfer: Transfer) -> Result<()> {
        check_mode(&trim, &active, 0, self.energy.is_some())?;
        self.switch(active, self.energy_standby);
        self.trim = trim;
        self.transfer = transfer;
        self.apply_limits();
        Ok(())
    }

    /// The loops that run: the mode's, with the energy control's replaced by the altitude
    /// and airspeed loops while it is on standby.
    fn running(active: LoopSet, standby: bool) -> LoopSet {
        if active.energy && standby {
            LoopSet {
                energy: false,
                altitude: true,
                airspeed: true,
                ..active
            }
        } else {
            active
        }
    }

    /// Moves to the mode's `active` loops and the `standby` state: loops that start to run
    /// are pending (they start at the next update).
    fn switch(&mut self, active: LoopSet, standby: bool) {
        let was = Self::running(self.active, self.energy_standby);
        let now = Self::running(active, standby);
        // Newly running, or still waiting for its first update after an earlier switch.
        let p = self.pending;
        self.pending = LoopSet {
            altitude: now.altitude && (!was.altitude || p.altitude),
            pitch: now.pitch && (!was.pitch || p.pitch),
            heading: now.heading && (!was.heading || p.heading),
            bank: now.bank && (!was.bank || p.bank),
            airspeed: now.airspeed && (!was.airspeed || p.airspeed),
            energy: now.energy && (!was.energy || p.energy),
        };
        if now.energy && !was.energy && self.energy_standby && !standby {
            self.energy_handover = true;
        }
        self.active = active;
        self.energy_standby = standby;
    }

    /// Takes the control over from another controller that has been flying `commands` (a
    /// hover or transition controller handing over to the wing-borne loops): the mode of
    /// `trim` and `active`, with every active loop started bumplessly from `commands`
    /// ([`Transfer::BumplessAll`]: the first update's commands equal them, clamped into the
    /// channel limits, whatever the loops' earlier state).
    ///
    /// # Errors
    /// As [`set_mode`](Self::set_mode); [`ControlError::NonFinite`] for a non-finite command.
    /// Nothing changes then.
    pub fn take_over(&mut self, trim: Controls, active: LoopSet, commands: Controls) -> Result<()> {
        finite("thrust command", commands.thrust_n)?;
        finite("delta_ht command", commands.surfaces.delta_ht_rad)?;
        finite("delta_vt command", commands.surfaces.delta_vt_rad)?;
        finite("delta_s command", commands.surfaces.delta_s_rad)?;
        check_mode(&trim, &active, 0, self.energy.is_some())?;
        // every loop of the mode starts anew
        self.active = LoopSet::NONE;
        self.pending = LoopSet::NONE;
        self.energy_handover = false;
        self.coordinated_heading_rad = f64::NAN;
        self.switch(active, self.energy_standby);
        self.trim = trim;
        self.transfer = Transfer::BumplessAll;
        self.apply_limits();
        let l = self.limits;
        self.last = Controls {
            thrust_n: l.thrust.clamp(commands.thrust_n),
            surfaces: Surfaces {
                delta_ht_rad: l.delta_ht.clamp(commands.surfaces.delta_ht_rad),
                delta_vt_rad: l.delta_vt.clamp(commands.surfaces.delta_vt_rad),
                delta_s_rad: l.delta_s.clamp(commands.surfaces.delta_s_rad),
            },
        };
        Ok(())
    }

    /// Holds the energy control off (`true`) or lets it fly (`false`, the default). On
    /// standby, modes with [`LoopSet::energy`] fly the separate loops in its place: altitude
    /// on the tail (with the altitude loop's gains) and airspeed on thrust (with the
    /// airspeed reference); they start as the mode's transfer says. When the standby ends,
    /// the energy control engages bumplessly from the last commands (its thrust and the
    /// measured pitch), whatever the transfer. A flight computer holds the energy control on
    /// standby until its attitude estimate has settled: the pitch loop under the energy
    /// control flies the estimated pitch, the altitude loop does not.
    pub fn set_energy_standby(&mut self, standby: bool) {
        if standby != self.energy_standby {
            self.switch(self.active, standby);
        }
    }

    /// Whether the energy control is on standby ([`set_energy_standby`](Self::set_energy_standby)).
    #[must_use]
    pub fn energy_standby(&self) -> bool {
        self.energy_standby
    }

    /// The loops' output limits: the channel limits about the trim.
    fn apply_limits(&mut self) {
        let trim = self.trim;
        let l = &mut self.loops;
        let s = trim.surfaces;
        l.altitude
            .set_output_limits(Some(self.limits.delta_ht.shifted(-s.delta_ht_rad)));
        l.pitch
            .set_output_limits(Some(self.limits.delta_ht.shifted(-s.delta_ht_rad)));
        l.heading
            .set_output_limits(Some(self.limits.delta_vt.shifted(-s.delta_vt_rad)));
        l.bank
            .set_output_limits(Some(self.limits.delta_s.shifted(-s.delta_s_rad)));
        l.airspeed
            .set_output_limits(Some(self.limits.thrust.shifted(-trim.thrust_n)));
    }

    /// Replaces the channel limits (surface travel, thrust range); the loops keep their state
    /// and the next commands are clamped into the new limits. [`Limits`] are validated when
    /// built (finite, lower not above upper), so this cannot fail.
    pub fn set_limits(&mut self, limits: ChannelLimits) {
        self.limits = limits;
        self.apply_limits();
    }

    /// Start every active loop again at the next [`update`](Self::update), as `transfer`
    /// says (not only the newly active ones, as [`set_mode`](Self::set_mode) does): a flight
    /// computer calls it when it takes the control back from a failsafe, whose commands the
    /// loops never saw. With [`Transfer::Reset`] the loops start from zero state; the bumpless
    /// transfers start from the autopilot's own last commands
    /// ([`last_commands`](Self::last_commands)), not the failsafe's.
    pub fn reengage(&mut self, transfer: Transfer) {
        self.pending = Self::running(self.active, self.energy_standby);
        self.transfer = transfer;
    }

    /// One control update: commands for `references` and `measurements`.
    ///
    /// A non-finite measurement or reference of an active loop holds that channel's last
    /// command (the loop's state is not touched, and a loop waiting to be engaged after a
    /// mode switch waits for its first finite sample); the other channels run as usual. The
    /// returned commands are always finite and within the channel limits.
    pub fn update(
        &mut self,
        dt: SampleTime,
        references: &References,
        measurements: &Measurements,
    ) -> Controls {
        let (r, y, t, last) = (references, measurements, self.trim, self.last);
        if let Some(schedule) = &self.schedule {
            // the gains at the measured airspeed (a non-finite one: the design speed's);
            // validated rows, so `set_gains` cannot fail; bumpless (Pid::set_gains)
            let g = schedule.gains_at(y.airspeed_mps);
            let l = &mut self.loops;
            let _ = l.pitch.set_gains(g.pitch);
            let _ = l.bank.set_gains(g.bank);
            let _ = l.heading.set_gains(g.heading);
            let _ = l.altitude.set_gains(g.altitude);
        }
        let ts = t.surfaces;
        let ls = last.surfaces;
        let transfer = self.transfer;
        let mut p = self.pending;
        let l = &mut self.loops;
        let mut protections = Protections::default();
        let envelope = self.envelope.as_ref();
        let act = Self::running(self.active, self.energy_standby);
        let handover = core::mem::take(&mut self.energy_handover);
        // The energy control: thrust, and the pitch demand of the pitch loop.
        let energy = match (&mut self.energy, act.energy) {
            (Some(tecs), true) => {
                if p.energy {
                    match transfer {
                        Transfer::Reset if !handover => tecs.reset(),
                        _ => tecs.engage(last.thrust_n),
                    }
                    // the pitch loop under it starts as a newly active loop
                    p.pitch = true;
                }
                let x = EnergyInputs {
                    altitude_ref_m: r.altitude_m,
                    climb_rate_ff_mps: r.climb_rate_mps,
                    airspeed_ref_mps: r.airspeed_mps,
                    altitude_m: y.altitude_m,
                    climb_rate_mps: y.climb_rate_mps,
                    airspeed_mps: y.airspeed_mps,
                    pitch_rad: y.pitch_rad,
                    alpha_rad: y.alpha_rad,
                    bank_rad: y.bank_rad,
                };
                let out = tecs.update(dt, &x, t.thrust_n, self.limits.thrust, envelope);
                if out.is_some() {
                    p.energy = false;
                }
                Some(out)
            }
            _ => None,
        };
        // `None`: the channel holds its last command.
        let ht = if let Some(out) = energy {
            out.and_then(|o| {
                protections = o.protections;
                run(
                    &mut l.pitch,
                    &mut p.pitch,
                    transfer,
                    dt,
                    o.pitch_rad,
                    y.pitch_rad,
                    ls.delta_ht_rad - ts.delta_ht_rad,
                )
            })
        } else if act.altitude {
            run(
                &mut l.altitude,
                &mut p.altitude,
                transfer,
                dt,
                r.altitude_m,
                y.altitude_m,
                ls.delta_ht_rad - ts.delta_ht_rad,
            )
        } else if act.pitch {
            run(
                &mut l.pitch,
                &mut p.pitch,
                transfer,
                dt,
                r.pitch_rad,
                y.pitch_rad,
                ls.delta_ht_rad - ts.delta_ht_rad,
            )
        } else {
            Some(0.0)
        };
        // bank-to-turn coordination: the heading reference turns at the demanded rate
        let (heading_ref, turn_bank) = match (&self.coordination, act.heading && act.bank) {
            (Some(c), true) if r.heading_rad.is_finite() && y.heading_rad.is_finite() => {
                if p.heading || !self.coordinated_heading_rad.is_finite() {
                    self.coordinated_heading_rad = y.heading_rad;
                }
                let rate = c.turn_rate_rps(r.heading_rad - self.coordinated_heading_rad);
                self.coordinated_heading_rad =
                    crate::block::wrap_angle(self.coordinated_heading_rad + rate * dt.seconds());
                (
                    self.coordinated_heading_rad,
                    TurnCoordination::bank_rad(rate, y.airspeed_mps),
                )
            }
            _ => {
                self.coordinated_heading_rad = f64::NAN;
                (r.heading_rad, 0.0)
            }
        };
        let vt = if act.heading {
            run(
                &mut l.heading,
                &mut p.heading,
                transfer,
                dt,
                heading_ref,
                y.heading_rad,
                ls.delta_vt_rad - ts.delta_vt_rad,
            )
        } else {
            Some(0.0)
        };
        let bank_ref = r.bank_rad + turn_bank;
        let bank_ref = match envelope {
            Some(e) if bank_ref.abs() > e.bank_max_rad => {
                protections.bank_limited = act.bank;
                bank_ref.clamp(-e.bank_max_rad, e.bank_max_rad)
            }
            _ => bank_ref,
        };
        let st = if act.bank {
            run(
                &mut l.bank,
                &mut p.bank,
                transfer,
                dt,
                bank_ref,
                y.bank_rad,
                ls.delta_s_rad
                    - ts.delta_s_rad
                    - self.thrust_to_stator_rad_per_n * (last.thrust_n - t.thrust_n),
            )
        } else {
            Some(0.0)
        };
        let th = if let Some(out) = energy {
            out.map(|o| o.thrust_n - t.thrust_n)
        } else if act.airspeed {
            run(
                &mut l.airspeed,
                &mut p.airspeed,
                transfer,
                dt,
                r.airspeed_mps,
                y.airspeed_mps,
                last.thrust_n - t.thrust_n,
            )
        } else {
            Some(0.0)
        };
        self.pending = p;
        // a handover that could not engage (a non-finite input) waits with the energy control
        self.energy_handover = handover && p.energy;
        self.protections = protections;
        let lim = self.limits;
        // A channel command that is held, or (for absurd trims and gains) not finite: the last.
        let channel = |total: Option<f64>, limits: Limits, last: f64| {
            total
                .map(|c| limits.clamp(c))
                .filter(|c| c.is_finite())
                .unwrap_or(last)
        };
        let thrust_n = channel(th.map(|u| t.thrust_n + u), lim.thrust, last.thrust_n);
        let cross = self.thrust_to_stator_rad_per_n * (thrust_n - t.thrust_n);
        self.last = Controls {
            thrust_n,
            surfaces: Surfaces {
                delta_ht_rad: channel(
                    ht.map(|u| ts.delta_ht_rad + u),
                    lim.delta_ht,
                    ls.delta_ht_rad,
                ),
                delta_vt_rad: channel(
                    vt.map(|u| ts.delta_vt_rad + u),
                    lim.delta_vt,
                    ls.delta_vt_rad,
                ),
                delta_s_rad: channel(
                    st.map(|u| ts.delta_s_rad + u + cross),
                    lim.delta_s,
                    ls.delta_s_rad,
                ),
            },
        };
        self.last
    }

    /// The commands with every loop output at zero (trim clamped into the limits).
    #[must_use]
    pub fn open_loop(&self) -> Controls {
        let (t, lim) = (self.trim, self.limits);
        Controls {
            thrust_n: lim.thrust.clamp(t.thrust_n),
            surfaces: Surfaces {
                delta_ht_rad: lim.delta_ht.clamp(t.surfaces.delta_ht_rad),
                delta_vt_rad: lim.delta_vt.clamp(t.surfaces.delta_vt_rad),
                delta_s_rad: lim.delta_s.clamp(t.surfaces.delta_s_rad),
            },
        }
    }

    /// The last commands (the trim before the first update).
    #[must_use]
    pub fn last_commands(&self) -> Controls {
        self.last
    }

    /// The current trim.
    #[must_use]
    pub fn trim(&self) -> Controls {
        self.trim
    }

    /// The active loops.
    #[must_use]
    pub fn active(&self) -> LoopSet {
        self.active
    }

    /// The loops (gains, integrator states).
    #[must_use]
    pub fn loops(&self) -> &AutopilotLoops {
        &self.loops
    }

    /// The loops, mutable (retune with [`Pid::set_gains`], e.g. the larger altitude P gain of
    /// thesis sec.8.1 (ii)).
    pub fn loops_mut(&mut self) -> &mut AutopilotLoops {
        &mut self.loops
    }

    /// The channel limits.
    #[must_use]
    pub fn limits(&self) -> ChannelLimits {
        self.limits
    }

    /// Sets the motor-torque cross-feed `k_TS`, rad of delta_S per N of thrust above the trim
    /// thrust (see the [module docs](self); 0 switches it off).
    ///
    /// # Errors
    /// [`ControlError::NonFinite`] for a non-finite gain; nothing changes then.
    pub fn set_thrust_to_stator(&mut self, rad_per_n: f64) -> Result<()> {
        self.thrust_to_stator_rad_per_n = crate::error::finite("thrust-to-stator gain", rad_per_n)?;
        Ok(())
    }

    /// The motor-torque cross-feed gain, rad per N.
    #[must_use]
    pub fn thrust_to_stator(&self) -> f64 {
        self.thrust_to_stator_rad_per_n
    }

    /// Installs the total-energy control ([`crate::energy`]) that [`LoopSet::energy`]
    /// switches on; it starts at the next update in a mode that uses it.
    pub fn set_energy_control(&mut self, tecs: Tecs) {
        self.energy = Some(tecs);
        self.pending.energy = Self::running(self.active, self.energy_standby).energy;
    }

    /// The total-energy control, if installed.
    #[must_use]
    pub fn energy_control(&self) -> Option<&Tecs> {
        self.energy.as_ref()
    }

    /// Protects `envelope` (`None`: no protection): the bank limit on the bank loop, the
    /// angle-of-attack and airspeed limits in the energy control.
    ///
    /// # Errors
    /// As [`Envelope::validate`]; nothing changes then.
    pub fn set_envelope(&mut self, envelope: Option<Envelope>) -> Result<()> {
        if let Some(e) = &envelope {
            e.validate()?;
        }
        self.envelope = envelope;
        Ok(())
    }

    /// The envelope protected, if any.
    #[must_use]
    pub fn envelope(&self) -> Option<&Envelope> {
        self.envelope.as_ref()
    }

    /// Schedules the pitch, bank, heading and altitude gains over the measured airspeed
    /// ([`GainSchedule`], e.g. [`GainSchedule::thesis`]; `None`: fixed gains). From the next
    /// update on, the schedule's gains replace those of these four loops at every update
    /// (gains set with [`loops_mut`](Self::loops_mut) are overwritten); the airspeed loop and
    /// the energy control keep theirs.
    pub fn set_gain_schedule(&mut self, schedule: Option<GainSchedule>) {
        self.schedule = schedule;
    }

    /// Bank-to-turn coordination (`None`, the default: the heading is flown by the rudder
    /// alone, at the mode's bank reference): from the next update, in modes with both the
    /// heading and the bank loop.
    ///
    /// # Errors
    /// As [`TurnCoordination::validate`]; nothing changes then.
    pub fn set_turn_coordination(&mut self, c: Option<TurnCoordination>) -> Result<()> {
        if let Some(c) = &c {
            c.validate()?;
        }
        self.coordination = c;
        Ok(())
    }

    /// The bank-to-turn coordination, if any.
    #[must_use]
    pub fn turn_coordination(&self) -> Option<&TurnCoordination> {
        self.coordination.as_ref()
    }

    /// The gain schedule, if any.
    #[must_use]
    pub fn gain_schedule(&self) -> Option<&GainSchedule> {
        self.schedule.as_ref()
    }

    /// What the protections and limits did in the last update.
    #[must_use]
    pub fn protections(&self) -> Protections {
        self.protections
    }
}

impl Reset for Autopilot {
    /// Every loop back to zero state, commands back to trim.
    fn reset(&mut self) {
        let l = &mut self.loops;
        l.altitude.reset();
        l.pitch.reset();
        l.heading.reset();
        l.bank.reset();
        l.airspeed.reset();
        if let Some(tecs) = &mut self.energy {
            tecs.reset();
        }
        self.protections = Protections::default();
        self.coordinated_heading_rad = f64::NAN;
        self.pending = LoopSet::NONE;
        self.last = self.open_loop();
    }
}

/// One loop's increment, `None` (hold the channel) for a non-finite reference or measurement;
/// a loop waiting to be engaged (`*newly`) is engaged on its first finite sample.
fn run(
    pid: &mut Pid,
    newly: &mut bool,
    transfer: Transfer,
    dt: SampleTime,
    r: f64,
    y: f64,
    previous: f64,
) -> Option<f64> {
    if !(r.is_finite() && y.is_finite()) {
        return None;
    }
    if *newly {
        match transfer {
            Transfer::Bumpless if pid.gains().ki != 0.0 => pid.engage(r, y, previous),
            Transfer::BumplessAll => pid.engage(r, y, previous),
            _ => pid.reset(),
        }
        *newly = false;
    }
    Some(pid.update(dt, r, y))
}

pub(crate) fn check_mode(
    trim: &Controls,
    active: &LoopSet,
    mode_index: usize,
    has_energy: bool,
) -> Result<()> {
    if (active.altitude && active.pitch)
        || (active.energy && (active.altitude || active.pitch || active.airspeed))
    {
        return Err(ControlError::ConflictingLoops { mode_index });
    }
    if active.energy && !has_energy {
        return Err(ControlError::EnergyControlMissing { mode_index });
    }
    crate::error::finite("trim thrust", trim.thrust_n)?;
    crate::error::finite("trim delta_ht", trim.surfaces.delta_ht_rad)?;
    crate::error::finite("trim delta_vt", trim.surfaces.delta_vt_rad)?;
    crate::error::finite("trim delta_s", trim.surfaces.delta_s_rad)?;
    Ok(())
}
