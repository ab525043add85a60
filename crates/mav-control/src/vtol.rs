//! The vertical mission, beyond the thesis: take-off from the tail, hover, the transition to
//! wing-borne cruise and back, and the vertical landing (the thesis's future work, ch.6
//! sec.2.3).
//!
//! [`VtolController`] flies the phases of a [`VtolPlan`] in order:
//!
//! ```text
//! OnGround        motor off for spool_up_s
//! Climb           altitude reference ramps up at climb_rate to hover_altitude (position held)
//! Hover           hover_s over the take-off point
//! PitchOver       pitch reference: the corridor's pitch at the measured airspeed plus
//!                 transition_lead (pitching over while the airspeed builds), moving at most
//!                 at transition_pitch_rate, down to the cruise trim's pitch; thrust and
//!                 surfaces fed forward from the corridor at the reference pitch, an altitude
//!                 loop on thrust; until the airspeed reaches handover_airspeed (or, after
//!                 handover_wait at the trim's pitch, handover_min_airspeed)
//! Cruise          the wing-borne autopilot (Table 4.7 loops, or the energy control), taken
//!                 over bumplessly from the transition's commands ([`Autopilot::take_over`]);
//!                 until back_transition_distance before the landing point along the heading
//! BackTransition  pitch reference: the corridor's pitch at the airspeed less transition_lead
//!                 (the pitch-up brakes), up to 90 deg
//! Approach        hover position hold on a point that moves to the landing point at
//!                 approach_speed; hover_over_target_s from the arrival within arrival_radius
//! Descent         altitude reference ramps down at descent_rate to the ground
//! Landed          motor off from the first contact
//! ```
//!
//! The hover and transition phases fly the tilt-safe [`AttitudeController`] (no Euler angle
//! is needed at 90 deg pitch), with the control powers and the feed-forward of the
//! [`CorridorSchedule`] at the reference pitch (a gain schedule along the corridor of steady
//! level flight from hover to cruise); thrust holds the altitude:
//!
//! ```text
//! a_up   = k_h (h_ref − h) + k_v (hdot_ref − hdot)                         m/s²
//! hover:       T = (T_ff + m a_up) / max(up, 0.3)     up: the vertical share of body x
//! transition:  T = T_ff(theta_ref) + m a_up / max(up, 0.3)
//! ```
//!
//! (in the transitions the corridor's steady thrust already carries the tilt; only the
//! correction is scaled). No heap, `Copy` data, bounded work per update.

use mav_frames::{Body, Controls, Euler321, Ned, Rot, Surfaces};

use crate::attitude::{AttitudeController, HoverHold};
use crate::autopilot::{Autopilot, LoopSet, Measurements, References};
use crate::block::Reset as _;
use crate::block::{Limits, SampleTime};
use crate::error::{ControlError, Result, finite, positive};
use crate::guidance::{Lateral, LateralGuidance, LateralInputs};
use crate::math::{atan2, sin_cos, sqrt};

/// The most rows a [`CorridorSchedule`] holds.
pub const MAX_CORRIDOR_ROWS: usize = 64;

const HALF_PI: f64 = core::f64::consts::FRAC_PI_2;

/// One steady state of the transition corridor: level flight at a pitch, with its controls
/// and the control power of each surface there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorridorRow {
    /// Pitch, rad (90 deg: hover).
    pub pitch_rad: f64,
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// The steady thrust and surfaces.
    pub controls: Controls,
    /// Control power `[stators about x, horizontal tail about y, vertical tail about z]`,
    /// N m per rad (signed; see [`AttitudeController::surfaces`]).
    pub control_power_nm_per_rad: [f64; 3],
}

impl CorridorRow {
    fn blend(&self, other: &Self, s: f64) -> Self {
        let l = |a: f64, b: f64| a + s * (b - a);
        let (a, b) = (self.controls, other.controls);
        Self {
            pitch_rad: l(self.pitch_rad, other.pitch_rad),
            airspeed_mps: l(self.airspeed_mps, other.airspeed_mps),
            controls: Controls {
                thrust_n: l(a.thrust_n, b.thrust_n),
                surfaces: Surfaces {
                    delta_ht_rad: l(a.surfaces.delta_ht_rad, b.surfaces.delta_ht_rad),
                    delta_vt_rad: l(a.surfaces.delta_vt_rad, b.surfaces.delta_vt_rad),
                    delta_s_rad: l(a.surfaces.delta_s_rad, b.surfaces.delta_s_rad),
                },
            },
            control_power_nm_per_rad: core::array::from_fn(|k| {
                l(
                    self.control_power_nm_per_rad[k],
                    other.control_power_nm_per_rad[k],
                )
            }),
        }
    }
}

/// The transition corridor as a schedule over pitch: the steady states from hover (the
/// first row, 90 deg) to cruise, the pitch falling strictly from row to row (the corridor of
/// `mav-trim` is traced in pitch through the stall fold, where the airspeed is not
/// monotonic, so the pitch is the one coordinate every point has once). Between rows the
/// values are interpolated linearly; outside, the end rows hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorridorSchedule {
    rows: [CorridorRow; MAX_CORRIDOR_ROWS],
    len: usize,
}

impl CorridorSchedule {
    /// A schedule of `rows`.
    ///
    /// # Errors
    /// Fewer than two rows or more than [`MAX_CORRIDOR_ROWS`]
    /// ([`ControlError::BadCorridor`]); a non-finite value; a control power of magnitude
    /// below 1e-9 N m per rad; pitches that do not fall strictly.
    pub fn new(rows: &[CorridorRow]) -> Result<Self> {
        if rows.len() < 2 || rows.len() > MAX_CORRIDOR_ROWS {
            return Err(ControlError::BadCorridor {
                row: rows.len(),
                reason: "a corridor schedule holds 2 to 64 rows",
            });
        }
        let mut out = Self {
            rows: [rows[0]; MAX_CORRIDOR_ROWS],
            len: rows.len(),
        };
        for (i, r) in rows.iter().enumerate() {
            let c = r.controls;
            let s = c.surfaces;
            let values = [
                r.pitch_rad,
                r.airspeed_mps,
                c.thrust_n,
                s.delta_ht_rad,
                s.delta_vt_rad,
                s.delta_s_rad,
            ];
            if values
                .iter()
                .chain(&r.control_power_nm_per_rad)
                .any(|v| !v.is_finite())
            {
                return Err(ControlError::BadCorridor {
                    row: i,
                    reason: "every value must be finite",
                });
            }
            if r.control_power_nm_per_rad.iter().any(|p| p.abs() < 1e-9) {
                return Err(ControlError::BadCorridor {
                    row: i,
                    reason: "a surface without control power (|power| < 1e-9 N m/rad)",
                });
            }
            if i > 0 && r.pitch_rad >= rows[i - 1].pitch_rad {
                return Err(ControlError::BadCorridor {
                    row: i,
                    reason: "the pitch must fall strictly from row to row",
                });
            }
            out.rows[i] = *r;
        }
        Ok(out)
    }

    /// The rows, hover first.
    #[must_use]
    pub fn rows(&self) -> &[CorridorRow] {
        &self.rows[..self.len]
    }

    /// The pitch the schedule flies at `airspeed_mps`: that of the first row, in the order
    /// traced from hover, whose airspeed reaches it (linear between it and the row before;
    /// the last row's beyond the corridor; hover at 0 or a non-finite speed). Through the
    /// stall fold, where the corridor's airspeed rises, falls and rises again, this is the
    /// branch from hover up to the fold's top and the wing-borne branch above it: a map that
    /// never rises with the airspeed, with one step down at the fold's top.
    #[must_use]
    pub fn pitch_for_airspeed(&self, airspeed_mps: f64) -> f64 {
        let rows = self.rows();
        if !airspeed_mps.is_finite() || airspeed_mps <= rows[0].airspeed_mps {
            return rows[0].pitch_rad;
        }
        match rows.iter().position(|r| r.airspeed_mps >= airspeed_mps) {
            None => rows[rows.len() - 1].pitch_rad,
            Some(0) => rows[0].pitch_rad,
            Some(i) => {
                let (a, b) = (rows[i - 1], rows[i]);
                let dv = b.airspeed_mps - a.airspeed_mps;
                if dv <= 0.0 {
                    b.pitch_rad
                } else {
                    a.pitch_rad + (b.pitch_rad - a.pitch_rad) * (airspeed_mps - a.airspeed_mps) / dv
                }
            }
        }
    }

    /// The schedule at `pitch_rad`: linear between the rows that bracket it, the end row's
    /// values outside (a non-finite pitch: the hover row).
    #[must_use]
    pub fn at_pitch(&self, pitch_rad: f64) -> CorridorRow {
        let rows = self.rows();
        let first = rows[0];
        let last = rows[rows.len() - 1];
        if !pitch_rad.is_finite() || pitch_rad >= first.pitch_rad {
            return first;
        }
        if pitch_rad <= last.pitch_rad {
            return last;
        }
        // rows[i].pitch > pitch >= rows[i + 1].pitch for exactly one i
        let i = rows
            .windows(2)
            .position(|w| pitch_rad >= w[1].pitch_rad)
            .unwrap_or(rows.len() - 2);
        let (a, b) = (rows[i], rows[i + 1]);
        a.blend(&b, (a.pitch_rad - pitch_rad) / (a.pitch_rad - b.pitch_rad))
    }
}

/// The mission's phases, in the order they are flown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VtolPhase {
    /// On the tail, motor off.
    OnGround,
    /// Vertical climb to the hover altitude.
    Climb,
    /// Hover over the take-off point.
    Hover,
    /// Pitch-over from hover to wing-borne flight.
    PitchOver,
    /// Wing-borne cruise on the cruise autopilot.
    Cruise,
    /// Pitch-up from cruise back to hover.
    BackTransition,
    /// Hover flight to the landing point and hover over it.
    Approach,
    /// Vertical descent to the ground.
    Descent,
    /// On the ground after the landing, motor off.
    Landed,
}

impl VtolPhase {
    /// Every phase, in mission order.
    pub const ALL: [Self; 9] = [
        Self::OnGround,
        Self::Climb,
        Self::Hover,
        Self::PitchOver,
        Self::Cruise,
        Self::BackTransition,
        Self::Approach,
        Self::Descent,
        Self::Landed,
    ];

    /// The phase in words.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::OnGround => "on the ground",
            Self::Climb => "vertical climb",
            Self::Hover => "hover",
            Self::PitchOver => "transition (pitch-over)",
            Self::Cruise => "cruise",
            Self::BackTransition => "back-transition (pitch-up)",
            Self::Approach => "approach and hover over the landing point",
            Self::Descent => "vertical descent",
            Self::Landed => "landed",
        }
    }
}

impl core::fmt::Display for VtolPhase {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// What the mission flies: where, how high, how fast and how long.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VtolPlan {
    /// Motor off on the ground before the climb, s.
    pub spool_up_s: f64,
    /// Climb rate of the vertical climb, m/s.
    pub climb_rate_mps: f64,
    /// Hover (and cruise) altitude, m.
    pub hover_altitude_m: f64,
    /// Hover over the take-off point before the pitch-over, s.
    pub hover_s: f64,
    /// The transitions' pitch reference is the corridor's pitch at the measured airspeed
    /// plus this lead (the pitch-over) or less it (the back-transition), m/s: the lead sets
    /// how hard the vehicle accelerates or brakes.
    pub transition_lead_mps: f64,
    /// The fastest the transitions' pitch reference moves, rad/s.
    pub transition_pitch_rate_rps: f64,
    /// The pitch-over hands over to the cruise autopilot once the pitch reference has reached
    /// the cruise trim's and the airspeed this, m/s.
    pub handover_airspeed_mps: f64,
    /// or, once the pitch reference has held the cruise trim's for `handover_wait_s`, this
    /// lower airspeed, m/s (in an updraft the altitude hold takes the thrust the
    /// acceleration needs: the cruise autopilot's energy control then trades height for
    /// speed with the pitch)
    pub handover_min_airspeed_mps: f64,
    /// See [`handover_min_airspeed_mps`](Self::handover_min_airspeed_mps), s.
    pub handover_wait_s: f64,
    /// Heading of the transition, cruise and back-transition, rad.
    pub heading_rad: f64,
    /// Cruise airspeed, m/s.
    pub cruise_airspeed_mps: f64,
    /// The landing point, north and east of the NED origin, m.
    pub landing_ne_m: [f64; 2],
    /// The back-transition starts when the landing point is this far ahead along the
    /// heading, m (the distance the pitch-up and the braking take).
    pub back_transition_distance_m: f64,
    /// Speed of the hover approach to the landing point, m/s.
    pub approach_speed_mps: f64,
    /// The climb's and the approach's references brake to their end at this deceleration,
    /// m/s² (their speed `min(v, sqrt(2 a d))` at a distance `d` from the end).
    pub braking_deceleration_mps2: f64,
    /// The vehicle has arrived over the landing point within this horizontal distance, m,
    pub arrival_radius_m: f64,
    /// and below this ground speed, m/s.
    pub arrival_speed_mps: f64,
    /// Hover over the landing point, from the arrival, before the descent, s.
    pub hover_over_target_s: f64,
    /// Descent rate of the vertical landing, m/s (at most the touchdown limit).
    pub descent_rate_mps: f64,
    /// The fastest the vehicle may touch down, m/s (the landing gear's limit).
    pub touchdown_limit_mps: f64,
}

impl VtolPlan {
    /// The mission of docs/vtol.md: 1 s on the ground, a 1 m/s climb to 10 m, 10 s of hover,
    /// the pitch-over heading north with the pitch reference 3 m/s of airspeed ahead (at most
    /// 0.3 rad/s) and the hand-over at 14 m/s (12 m/s after 3 s at the trim pitch) to the 15 m/s cruise, cruise until 75 m before
    /// the landing point 700 m north, the pitch-up 3 m/s of airspeed behind, the approach at
    /// 2 m/s, 5 s of hover within 0.25 m of the point and a 0.4 m/s descent.
    pub const THESIS_MAV: Self = Self {
        spool_up_s: 1.0,
        climb_rate_mps: 1.0,
        hover_altitude_m: 10.0,
        hover_s: 10.0,
        transition_lead_mps: 3.0,
        transition_pitch_rate_rps: 0.3,
        handover_airspeed_mps: 14.0,
        handover_min_airspeed_mps: 12.0,
        handover_wait_s: 3.0,
        heading_rad: 0.0,
        cruise_airspeed_mps: 15.0,
        landing_ne_m: [700.0, 0.0],
        back_transition_distance_m: 75.0,
        approach_speed_mps: 2.0,
        braking_deceleration_mps2: 0.5,
        arrival_radius_m: 0.25,
        arrival_speed_mps: 0.2,
        hover_over_target_s: 5.0,
        descent_rate_mps: 0.4,
        touchdown_limit_mps: 0.5,
    };

    /// # Errors
    /// A non-finite value; a duration below zero; a rate, speed, altitude or lead not > 0; a
    /// descent rate above the touchdown limit ([`ControlError::OutOfRange`]).
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("spool-up time", self.spool_up_s),
            ("hand-over wait", self.handover_wait_s),
            ("hover time", self.hover_s),
            (
                "hover time over the landing point",
                self.hover_over_target_s,
            ),
        ] {
            crate::error::time_constant(name, v)?;
        }
        for (name, v) in [
            ("climb rate", self.climb_rate_mps),
            ("hover altitude", self.hover_altitude_m),
            ("transition lead", self.transition_lead_mps),
            ("transition pitch rate", self.transition_pitch_rate_rps),
            ("hand-over airspeed", self.handover_airspeed_mps),
            ("lowest hand-over airspeed", self.handover_min_airspeed_mps),
            ("cruise airspeed", self.cruise_airspeed_mps),
            ("back-transition distance", self.back_transition_distance_m),
            ("approach speed", self.approach_speed_mps),
            ("braking deceleration", self.braking_deceleration_mps2),
            ("arrival radius", self.arrival_radius_m),
            ("arrival speed", self.arrival_speed_mps),
            ("descent rate", self.descent_rate_mps),
            ("touchdown limit", self.touchdown_limit_mps),
        ] {
            positive(name, v)?;
        }
        if self.descent_rate_mps > self.touchdown_limit_mps {
            return Err(ControlError::OutOfRange {
                name: "descent rate (m/s; at most the touchdown limit)",
                value: self.descent_rate_mps,
                lo: 0.0,
                hi: self.touchdown_limit_mps,
            });
        }
        finite("heading", self.heading_rad)?;
        finite("landing point north", self.landing_ne_m[0])?;
        finite("landing point east", self.landing_ne_m[1])?;
        Ok(())
    }
}

/// The altitude loop on thrust: `a_up = k_h (h_ref − h) + k_v (hdot_ref − hdot)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClimbLoop {
    /// Height error to upward acceleration `k_h`, 1/s².
    pub height_per_s2: f64,
    /// Climb-rate error to upward acceleration `k_v`, 1/s.
    pub rate_per_s: f64,
}

impl ClimbLoop {
    /// The gains of docs/vtol.md: 2 1/s² and 2 1/s (natural frequency 1.41 rad/s, damping
    /// 0.71), slower than the attitude loop.
    pub const DESIGN: Self = Self {
        height_per_s2: 2.0,
        rate_per_s: 2.0,
    };

    /// # Errors
    /// A gain not finite and > 0.
    pub fn validate(&self) -> Result<()> {
        positive("climb loop height gain", self.height_per_s2)?;
        positive("climb loop rate gain", self.rate_per_s)?;
        Ok(())
    }
}

/// Integral action of the hover loops (zero steady offset in a steady wind): the position
/// loop's acceleration gains `k_i ∫(p_ref − p) dt` (added as the position error
/// `(k_i / k_p) ∫ e dt` to [`HoverHold`]'s), the altitude loop's `k_ih ∫(h_ref − h) dt`; each
/// integral's contribution within `max_accel`. The position integral runs in every hover
/// phase (reset at the climb's and the approach's start), the height integral while the
/// vehicle holds or descends (not in the climb, whose ramp would wind it up; reset at the
/// hover's and the approach's start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoverIntegral {
    /// Position integral gain `k_i`, 1/s³ (0: none).
    pub position_per_s3: f64,
    /// Height integral gain `k_ih`, 1/s³ (0: none).
    pub height_per_s3: f64,
    /// Largest acceleration of each integral, m/s².
    pub max_accel_mps2: f64,
}

impl HoverIntegral {
    /// The gains of docs/vtol.md: `k_i = 0.2` 1/s³ under the position loop's `k_p = 0.64`,
    /// `k_v = 1.44` (the third-order loop `s³ + k_v s² + k_p s + k_i` is stable for
    /// `k_i < k_v k_p = 0.92`), `k_ih = 0.5` under the altitude loop's 2 and 2 (stable for
    /// `k_ih < 4`), each within 2.5 m/s² (the position loop's whole demand is limited by
    /// its 0.3 rad of tilt, 3.0 m/s²).
    pub const DESIGN: Self = Self {
        position_per_s3: 0.2,
        height_per_s3: 0.5,
        max_accel_mps2: 2.5,
    };

    /// # Errors
    /// A gain not finite or below zero; a limit not finite and > 0.
    pub fn validate(&self) -> Result<()> {
        crate::error::time_constant_like("hover position integral gain", self.position_per_s3)?;
        crate::error::time_constant_like("hover height integral gain", self.height_per_s3)?;
        positive("hover integral limit", self.max_accel_mps2)?;
        Ok(())
    }
}

/// The vehicle and the loops of a [`VtolController`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VtolConfig {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Gravity, m/s².
    pub gravity_mps2: f64,
    /// Surface travel `[delta_S, delta_HT, delta_VT]`, rad (the hover and transition phases;
    /// the cruise autopilot has its own limits).
    pub surface_limits: [Limits; 3],
    /// Thrust range, N.
    pub thrust_limits: Limits,
    /// The attitude controller.
    pub attitude: AttitudeController,
    /// The hover position hold.
    pub hold: HoverHold,
    /// The altitude loop on thrust.
    pub climb: ClimbLoop,
    /// The hover loops' integral action.
    pub integral: HoverIntegral,
}

/// The cruise autopilot and the mode it takes over in.
#[derive(Debug, Clone, PartialEq)]
pub struct CruiseLaws {
    /// The autopilot (its gains, limits and laws as built).
    pub autopilot: Autopilot,
    /// The cruise trim at the plan's airspeed.
    pub trim: Controls,
    /// The trim's pitch, rad: where the pitch-over ends.
    pub trim_pitch_rad: f64,
    /// The loops of the cruise mode (altitude or energy, heading, bank).
    pub loops: LoopSet,
    /// How the heading loop's reference is formed from the plan's heading, read as the
    /// course of the cruise leg ([`Lateral::Track`]: the leg's track through the hand-over
    /// point is held against a crosswind).
    pub lateral: Lateral,
}

/// What the vehicle measures, each update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VtolInputs {
    /// Attitude.
    pub attitude: Rot<Body, Ned>,
    /// Body rates `[p, q, r]`, rad/s.
    pub rates_radps: [f64; 3],
    /// Position, NED, m.
    pub position_ned_m: [f64; 3],
    /// Velocity over the ground, NED, m/s.
    pub velocity_ned_mps: [f64; 3],
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Angle of attack, rad (the cruise autopilot's alpha limiter; NaN: none).
    pub alpha_rad: f64,
    /// Whether the vehicle touches the ground.
    pub on_ground: bool,
}

impl VtolInputs {
    fn is_finite(&self) -> bool {
        let q = self.attitude.quaternion();
        [q.w, q.i, q.j, q.k, self.airspeed_mps]
            .iter()
            .chain(&self.rates_radps)
            .chain(&self.position_ned_m)
            .chain(&self.velocity_ned_mps)
            .all(|v| v.is_finite())
    }
}

/// One update's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VtolStep {
    /// The phase flown in this update.
    pub phase: VtolPhase,
    /// Whether this update entered it.
    pub entered: bool,
    /// The commands.
    pub controls: Controls,
    /// The attitude reference of the hover and transition phases (the cruise autopilot
    /// flies Euler-angle references of its own: then the measured attitude).
    pub attitude_reference: Rot<Body, Ned>,
}

/// The vertical mission's controller; see the [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct VtolController {
    plan: VtolPlan,
    config: VtolConfig,
    corridor: CorridorSchedule,
    cruise: CruiseLaws,
    guidance: LateralGuidance,
    phase: VtolPhase,
    entered: bool,
    /// Time since the first update, s.
    t_s: f64,
    /// When the phase was entered, s.
    phase_start_s: f64,
    /// Altitude of the c.g. on the ground at the first update, m.
    ground_altitude_m: f64,
    /// The take-off point, north and east, m.
    origin_ne_m: [f64; 2],
    /// The transitions' pitch reference, rad.
    pitch_ref_rad: f64,
    /// When the pitch-over's reference reached the cruise trim's pitch, s (NaN: not yet).
    at_trim_pitch_since_s: f64,
    /// The approach's moving position reference, north and east, m.
    carrot_ne_m: [f64; 2],
    /// When the approach's reference reached the landing point, s (NaN: not yet).
    over_target_since_s: f64,
    /// The climb's altitude reference, m.
    climb_ref_m: f64,
    /// `∫(p_ref − p) dt` of the hover phases, north and east, m s.
    position_integral_ms: [f64; 2],
    /// `∫(h_ref − h) dt` of the hover phases, m s.
    height_integral_ms: f64,
    last: Controls,
    started: bool,
}

impl VtolController {
    /// A controller for `plan` on `config`, with the `corridor` (hover first) and the
    /// `cruise` laws.
    ///
    /// # Errors
    /// As [`VtolPlan::validate`], [`ClimbLoop::validate`], [`HoverHold::validate`]; a mass or
    /// gravity not finite and > 0; a cruise trim pitch not finite or not below the
    /// corridor's hover pitch.
    pub fn new(
        plan: VtolPlan,
        config: VtolConfig,
        corridor: CorridorSchedule,
        cruise: CruiseLaws,
    ) -> Result<Self> {
        plan.validate()?;
        config.climb.validate()?;
        config.hold.validate()?;
        config.integral.validate()?;
        positive("mass", config.mass_kg)?;
        positive("gravity", config.gravity_mps2)?;
        finite("cruise trim pitch", cruise.trim_pitch_rad)?;
        let hover = corridor.rows()[0];
        if cruise.trim_pitch_rad >= hover.pitch_rad {
            return Err(ControlError::OutOfRange {
                name: "cruise trim pitch",
                value: cruise.trim_pitch_rad,
                lo: -HALF_PI,
                hi: hover.pitch_rad,
            });
        }
        let last = Controls {
            thrust_n: 0.0,
            surfaces: hover.controls.surfaces,
        };
        Ok(Self {
            plan,
            config,
            corridor,
            guidance: LateralGuidance::new(cruise.lateral),
            cruise,
            phase: VtolPhase::OnGround,
            entered: true,
            t_s: 0.0,
            phase_start_s: 0.0,
            ground_altitude_m: 0.0,
            origin_ne_m: [0.0; 2],
            pitch_ref_rad: 0.0,
            at_trim_pitch_since_s: f64::NAN,
            carrot_ne_m: [0.0; 2],
            over_target_since_s: f64::NAN,
            climb_ref_m: 0.0,
            position_integral_ms: [0.0; 2],
            height_integral_ms: 0.0,
            last,
            started: false,
        })
    }

    /// The phase now.
    #[must_use]
    pub fn phase(&self) -> VtolPhase {
        self.phase
    }

    /// The plan.
    #[must_use]
    pub fn plan(&self) -> &VtolPlan {
        &self.plan
    }

    /// The corridor schedule.
    #[must_use]
    pub fn corridor(&self) -> &CorridorSchedule {
        &self.corridor
    }

    /// The cruise autopilot.
    #[must_use]
    pub fn cruise_autopilot(&self) -> &Autopilot {
        &self.cruise.autopilot
    }

    /// The vehicle and loops.
    #[must_use]
    pub fn config(&self) -> VtolConfig {
        self.config
    }

    /// The cruise laws (as built, before the cruise).
    #[must_use]
    pub fn cruise_laws(&self) -> &CruiseLaws {
        &self.cruise
    }

    fn enter(&mut self, phase: VtolPhase) {
        if matches!(phase, VtolPhase::Climb | VtolPhase::Approach) {
            self.position_integral_ms = [0.0; 2];
        }
        if matches!(phase, VtolPhase::Hover | VtolPhase::Approach) {
            self.height_integral_ms = 0.0;
        }
        self.phase = phase;
        self.phase_start_s = self.t_s;
        self.entered = true;
    }

    /// The hover attitude at the plan's heading (body x up, belly towards the heading).
    fn hover_attitude(&self) -> Rot<Body, Ned> {
        self.pitched(self.corridor.rows()[0].pitch_rad)
    }

    fn pitched(&self, pitch_rad: f64) -> Rot<Body, Ned> {
        Rot::from_euler(Euler321 {
            roll_rad: 0.0,
            pitch_rad,
            yaw_rad: self.plan.heading_rad,
        })
    }

    /// One update at `dt`: the phase's exits first (at most one phase change), then its
    /// commands. Non-finite inputs hold the last commands and the phase.
    ///
    /// # Errors
    /// The cruise autopilot refusing the take-over (a non-finite command; cannot happen with
    /// the finite commands this controller makes).
    pub fn update(&mut self, dt: SampleTime, x: &VtolInputs) -> Result<VtolStep> {
        if !x.is_finite() {
            return Ok(VtolStep {
                phase: self.phase,
                entered: false,
                controls: self.last,
                attitude_reference: x.attitude,
            });
        }
        let p = x.position_ned_m;
        let h = -p[2];
        if self.started {
            self.t_s += dt.seconds();
        } else {
            self.started = true;
            self.ground_altitude_m = h;
            self.origin_ne_m = [p[0], p[1]];
        }
        let plan = self.plan;
        let tau = self.t_s - self.phase_start_s;
        let (s_psi, c_psi) = sin_cos(plan.heading_rad);
        let ahead = (plan.landing_ne_m[0] - p[0]) * c_psi + (plan.landing_ne_m[1] - p[1]) * s_psi;
        match self.phase {
            VtolPhase::OnGround if tau >= plan.spool_up_s => {
                self.climb_ref_m = self.ground_altitude_m;
                self.enter(VtolPhase::Climb);
            }
            VtolPhase::Climb if self.climb_ref_m >= plan.hover_altitude_m => {
                self.enter(VtolPhase::Hover);
            }
            VtolPhase::Hover if tau >= plan.hover_s => {
                self.pitch_ref_rad = self.corridor.rows()[0].pitch_rad;
                self.enter(VtolPhase::PitchOver);
            }
            VtolPhase::PitchOver
                if self.pitch_ref_rad <= self.cruise.trim_pitch_rad
                    && (x.airspeed_mps >= plan.handover_airspeed_mps
                        || (self.t_s - self.at_trim_pitch_since_s >= plan.handover_wait_s
                            && x.airspeed_mps >= plan.handover_min_airspeed_mps)) =>
            {
                let c = &mut self.cruise;
                c.autopilot.take_over(c.trim, c.loops, self.last)?;
                self.guidance.reset();
                self.enter(VtolPhase::Cruise);
            }
            VtolPhase::Cruise if ahead <= plan.back_transition_distance_m => {
                self.pitch_ref_rad = x.attitude.to_euler().pitch_rad;
                self.enter(VtolPhase::BackTransition);
            }
            VtolPhase::BackTransition
                if self.pitch_ref_rad >= self.corridor.rows()[0].pitch_rad =>
            {
                self.carrot_ne_m = [p[0], p[1]];
                self.over_target_since_s = f64::NAN;
                self.enter(VtolPhase::Approach);
            }
            VtolPhase::Approach
                if self.over_target_since_s.is_finite()
                    && self.t_s - self.over_target_since_s >= plan.hover_over_target_s =>
            {
                self.enter(VtolPhase::Descent);
            }
            VtolPhase::Descent if x.on_ground => self.enter(VtolPhase::Landed),
            _ => {}
        }
        let tau = self.t_s - self.phase_start_s;
        let entered = core::mem::take(&mut self.entered);
        let hover_row = self.corridor.rows()[0];
        let (controls, reference) = match self.phase {
            VtolPhase::OnGround | VtolPhase::Landed => (
                Controls {
                    thrust_n: 0.0,
                    surfaces: hover_row.controls.surfaces,
                },
                self.hover_attitude(),
            ),
            VtolPhase::Climb => {
                let rate = self.climb_rate(dt);
                let h_ref = self.climb_ref_m;
                self.hover_commands(x, (self.origin_ne_m, [0.0; 2]), h_ref, rate, dt)
            }
            VtolPhase::Hover => {
                let h = plan.hover_altitude_m;
                self.hover_commands(x, (self.origin_ne_m, [0.0; 2]), h, 0.0, dt)
            }
            VtolPhase::PitchOver => {
                let target = self
                    .corridor
                    .pitch_for_airspeed(x.airspeed_mps + plan.transition_lead_mps)
                    .max(self.cruise.trim_pitch_rad);
                self.move_pitch_reference(target, dt);
                if self.pitch_ref_rad <= self.cruise.trim_pitch_rad
                    && !self.at_trim_pitch_since_s.is_finite()
                {
                    self.at_trim_pitch_since_s = self.t_s;
                }
                self.transition_commands(x, self.pitch_ref_rad)
            }
            VtolPhase::BackTransition => {
                let target = self
                    .corridor
                    .pitch_for_airspeed(x.airspeed_mps - plan.transition_lead_mps);
                self.move_pitch_reference(target, dt);
                self.transition_commands(x, self.pitch_ref_rad)
            }
            VtolPhase::Approach => {
                let [n, e] = self.carrot_ne_m;
                let d = [plan.landing_ne_m[0] - n, plan.landing_ne_m[1] - e];
                let dist = sqrt(d[0] * d[0] + d[1] * d[1]);
                let speed = plan
                    .approach_speed_mps
                    .min(sqrt(2.0 * plan.braking_deceleration_mps2 * dist));
                let step = speed * dt.seconds();
                let v = if dist <= step {
                    self.carrot_ne_m = plan.landing_ne_m;
                    let off = [plan.landing_ne_m[0] - p[0], plan.landing_ne_m[1] - p[1]];
                    let v = x.velocity_ned_mps;
                    if !self.over_target_since_s.is_finite()
                        && sqrt(off[0] * off[0] + off[1] * off[1]) <= plan.arrival_radius_m
                        && sqrt(v[0] * v[0] + v[1] * v[1]) <= plan.arrival_speed_mps
                    {
                        self.over_target_since_s = self.t_s;
                    }
                    [0.0; 2]
                } else {
                    self.carrot_ne_m = [n + d[0] * step / dist, e + d[1] * step / dist];
                    [d[0] / dist * speed, d[1] / dist * speed]
                };
                self.hover_commands(x, (self.carrot_ne_m, v), plan.hover_altitude_m, 0.0, dt)
            }
            VtolPhase::Descent => {
                // down past the ground: the first contact ends the descent
                let h_ref = (plan.hover_altitude_m - plan.descent_rate_mps * tau)
                    .max(self.ground_altitude_m - 1.0);
                self.hover_commands(
                    x,
                    (plan.landing_ne_m, [0.0; 2]),
                    h_ref,
                    -plan.descent_rate_mps,
                    dt,
                )
            }
            VtolPhase::Cruise => {
                let e = x.attitude.to_euler();
                let v = x.velocity_ned_mps;
                let mut heading_ref = plan.heading_rad;
                self.guidance.update(
                    dt,
                    true,
                    &mut heading_ref,
                    &LateralInputs {
                        north_m: p[0],
                        east_m: p[1],
                        heading_rad: e.yaw_rad,
                        course_rad: atan2(v[1], v[0]),
                    },
                );
                let r = References {
                    altitude_m: plan.hover_altitude_m,
                    heading_rad: heading_ref,
                    airspeed_mps: plan.cruise_airspeed_mps,
                    ..References::default()
                };
                let y = Measurements {
                    altitude_m: h,
                    pitch_rad: e.pitch_rad,
                    heading_rad: e.yaw_rad,
                    bank_rad: e.roll_rad,
                    airspeed_mps: x.airspeed_mps,
                    climb_rate_mps: -x.velocity_ned_mps[2],
                    alpha_rad: x.alpha_rad,
                };
                (self.cruise.autopilot.update(dt, &r, &y), x.attitude)
            }
        };
        self.last = controls;
        Ok(VtolStep {
            phase: self.phase,
            entered,
            controls,
            attitude_reference: reference,
        })
    }

    /// Moves the transitions' pitch reference towards `target_rad` at most at the plan's
    /// pitch rate.
    fn move_pitch_reference(&mut self, target_rad: f64, dt: SampleTime) {
        let step = self.plan.transition_pitch_rate_rps * dt.seconds();
        let p = self.pitch_ref_rad;
        self.pitch_ref_rad = target_rad.clamp(p - step, p + step);
    }

    /// Moves the climb's altitude reference on by one update and returns its rate, m/s: the
    /// plan's climb rate, braking to the hover altitude at the braking deceleration.
    fn climb_rate(&mut self, dt: SampleTime) -> f64 {
        let plan = &self.plan;
        let left = plan.hover_altitude_m - self.climb_ref_m;
        let rate = plan
            .climb_rate_mps
            .min(sqrt(2.0 * plan.braking_deceleration_mps2 * left.max(0.0)));
        let step = rate * dt.seconds();
        if step >= left {
            self.climb_ref_m = plan.hover_altitude_m;
            0.0
        } else {
            self.climb_ref_m += step;
            rate
        }
    }

    /// The upward acceleration the altitude loop asks, m/s², and the vertical share of the
    /// thrust axis (at least 0.3).
    fn climb_demand(&self, x: &VtolInputs, h_ref: f64, rate_ref: f64) -> (f64, f64) {
        let c = self.config.climb;
        let a_up = c.height_per_s2 * (h_ref + x.position_ned_m[2])
            + c.rate_per_s * (rate_ref + x.velocity_ned_mps[2]);
        let up = (-x.attitude.dcm()[(2, 0)]).max(0.3);
        (a_up, up)
    }

    /// Surfaces for the attitude `reference` about the feed-forward `row`.
    fn surfaces(&self, x: &VtolInputs, reference: &Rot<Body, Ned>, row: &CorridorRow) -> Surfaces {
        let ff = row.controls.surfaces;
        let ffs = [ff.delta_s_rad, ff.delta_ht_rad, ff.delta_vt_rad];
        let lim = self.config.surface_limits;
        let m = self
            .config
            .attitude
            .moment(&x.attitude, reference, x.rates_radps);
        let limits: [Limits; 3] = core::array::from_fn(|k| lim[k].shifted(-ffs[k]));
        // the schedule's powers are validated non-zero and finite
        let d = AttitudeController::surfaces(m, row.control_power_nm_per_rad, limits)
            .unwrap_or_default();
        Surfaces {
            delta_s_rad: lim[0].clamp(ff.delta_s_rad + d.delta_s_rad),
            delta_ht_rad: lim[1].clamp(ff.delta_ht_rad + d.delta_ht_rad),
            delta_vt_rad: lim[2].clamp(ff.delta_vt_rad + d.delta_vt_rad),
        }
    }

    /// Hover: position hold on `target_ne` moving at `target_v_ne`, the altitude loop on
    /// thrust.
    fn hover_commands(
        &mut self,
        x: &VtolInputs,
        target: ([f64; 2], [f64; 2]),
        h_ref: f64,
        rate_ref: f64,
        dt: SampleTime,
    ) -> (Controls, Rot<Body, Ned>) {
        let (target_ne, target_v_ne) = target;
        let p = x.position_ned_m;
        let v = x.velocity_ned_mps;
        let e = [target_ne[0] - p[0], target_ne[1] - p[1]];
        let i = self.config.integral;
        let hold = self.config.hold;
        // the integrals, each within its acceleration limit
        let bound = |k: f64| if k > 0.0 { i.max_accel_mps2 / k } else { 0.0 };
        let (bp, bh) = (bound(i.position_per_s3), bound(i.height_per_s3));
        for (s, e) in self.position_integral_ms.iter_mut().zip(e) {
            *s = (*s + e * dt.seconds()).clamp(-bp, bp);
        }
        if self.phase != VtolPhase::Climb {
            self.height_integral_ms =
                (self.height_integral_ms + (h_ref + p[2]) * dt.seconds()).clamp(-bh, bh);
        }
        let lift = i.position_per_s3 / hold.position_per_s2;
        let (reference, _) = hold.reference(
            &self.hover_attitude(),
            [
                e[0] + lift * self.position_integral_ms[0],
                e[1] + lift * self.position_integral_ms[1],
            ],
            [v[0] - target_v_ne[0], v[1] - target_v_ne[1]],
            self.config.gravity_mps2,
        );
        let row = self.corridor.rows()[0];
        let (a_up, up) = self.climb_demand(x, h_ref, rate_ref);
        let a_up = a_up + i.height_per_s3 * self.height_integral_ms;
        let thrust = (row.controls.thrust_n + self.config.mass_kg * a_up) / up;
        (
            Controls {
                thrust_n: self.config.thrust_limits.clamp(thrust),
                surfaces: self.surfaces(x, &reference, &row),
            },
            reference,
        )
    }

    /// A transition at the reference pitch `pitch_rad`: the corridor's feed-forward there,
    /// the attitude controller on the pitched attitude, the altitude loop's correction on
    /// thrust.
    fn transition_commands(&self, x: &VtolInputs, pitch_rad: f64) -> (Controls, Rot<Body, Ned>) {
        let reference = self.pitched(pitch_rad);
        let row = self.corridor.at_pitch(pitch_rad);
        let (a_up, up) = self.climb_demand(x, self.plan.hover_altitude_m, 0.0);
        let thrust = row.controls.thrust_n + self.config.mass_kg * a_up / up;
        (
            Controls {
                thrust_n: self.config.thrust_limits.clamp(thrust),
                surfaces: self.surfaces(x, &reference, &row),
            },
            reference,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(pitch_rad: f64, thrust_n: f64) -> CorridorRow {
        CorridorRow {
            pitch_rad,
            airspeed_mps: 10.0 * (HALF_PI - pitch_rad),
            controls: Controls {
                thrust_n,
                surfaces: Surfaces::default(),
            },
            control_power_nm_per_rad: [1.0, -1.0, 1.0],
        }
    }

    #[test]
    fn analytic_corridor_interpolates_between_rows_and_holds_the_ends() {
        let s = CorridorSchedule::new(&[row(1.5, 6.0), row(1.0, 4.0), row(0.2, 2.0)]).unwrap();
        assert_eq!(s.at_pitch(1.6).controls.thrust_n, 6.0);
        assert_eq!(s.at_pitch(0.0).controls.thrust_n, 2.0);
        assert!((s.at_pitch(1.25).controls.thrust_n - 5.0).abs() < 1e-12);
        assert!((s.at_pitch(0.6).controls.thrust_n - 3.0).abs() < 1e-12);
        assert_eq!(s.at_pitch(f64::NAN).controls.thrust_n, 6.0);
    }

    /// The pitch for an airspeed through a stall fold: the corridor's speed rises to 13,
    /// falls to 10 and rises again as the pitch falls; the map follows the branch from hover
    /// up to 13 m/s and the wing-borne branch above (hand interpolation of the rows).
    #[test]
    fn analytic_pitch_for_airspeed_steps_over_the_fold() {
        let r = |pitch_rad: f64, v: f64| CorridorRow {
            airspeed_mps: v,
            ..row(pitch_rad, 1.0)
        };
        let s = CorridorSchedule::new(&[
            r(1.5, 0.0),
            r(1.0, 5.0),
            r(0.5, 13.0),
            r(0.4, 10.0),
            r(0.3, 11.0),
            r(0.1, 15.0),
        ])
        .unwrap();
        assert_eq!(s.pitch_for_airspeed(0.0), 1.5);
        assert_eq!(s.pitch_for_airspeed(f64::NAN), 1.5);
        assert!((s.pitch_for_airspeed(2.5) - 1.25).abs() < 1e-12);
        // 12 m/s: between the 5 and 13 m/s rows of the branch from hover, not the fold's
        assert!((s.pitch_for_airspeed(12.0) - (1.0 - 0.5 * 7.0 / 8.0)).abs() < 1e-12);
        // 14 m/s: above the fold's top, between the 11 and 15 m/s wing-borne rows
        assert!((s.pitch_for_airspeed(14.0) - (0.3 - 0.2 * 3.0 / 4.0)).abs() < 1e-12);
        assert_eq!(s.pitch_for_airspeed(40.0), 0.1);
    }

    #[test]
    fn bad_input_corridor_refuses_bad_rows() {
        assert!(CorridorSchedule::new(&[row(1.5, 6.0)]).is_err());
        assert!(CorridorSchedule::new(&[row(1.0, 6.0), row(1.5, 4.0)]).is_err());
        let mut r = row(1.0, 4.0);
        r.control_power_nm_per_rad[1] = 0.0;
        assert!(CorridorSchedule::new(&[row(1.5, 6.0), r]).is_err());
        let mut r = row(1.0, f64::NAN);
        r.pitch_rad = 1.0;
        assert!(CorridorSchedule::new(&[row(1.5, 6.0), r]).is_err());
    }

    #[test]
    fn bad_input_plan_is_validated() {
        assert!(VtolPlan::THESIS_MAV.validate().is_ok());
        let mut p = VtolPlan::THESIS_MAV;
        p.descent_rate_mps = 0.0;
        assert!(p.validate().is_err());
        let mut p = VtolPlan::THESIS_MAV;
        p.landing_ne_m[1] = f64::INFINITY;
        assert!(p.validate().is_err());
    }
}
