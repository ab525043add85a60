//! The vertical mission on the 6-DOF model (beyond the thesis; docs/vtol.md, "The vertical
//! mission"): take-off from the tail on the ground contact, hover, the transition to the
//! 15 m/s cruise trim, a cruise leg on the wing-borne autopilot, the back-transition, the
//! hover over the landing point and the vertical landing, flown by
//! [`mav_control::VtolController`]. The example `vtol_mission`, its test and the benchmark
//! all fly it through [`VtolMission`].
//!
//! The thesis MAV cannot hover (its stators hold only a quarter of the motor torque in hover:
//! docs/vtol.md, "Torque authority in hover"), so the mission flies a documented design
//! variant ([`DesignVariant`]): by default the thesis MAV with a counter-rotating fan pair
//! (no motor torque, every other datum the preset's), or the single fan with stators of
//! ±1.0 rad and a motor of 8 N.

use mav_aero::thesis::thesis_mav;
use mav_aero::{ComponentBuildUp, Vehicle};
use mav_control::{
    AttitudeController, AttitudeGains, ClimbLoop, CorridorRow, CorridorSchedule, CruiseLaws,
    FlightMode, HoverHold, HoverIntegral, Limits, SampleTime, VtolConfig, VtolController,
    VtolInputs, VtolPhase, VtolPlan,
};
use mav_dynamics::environment::{Atmosphere, Calm, ConstantDensity, WindField};
use mav_dynamics::frames::Vec3;
use mav_dynamics::simulation::{
    ControlAction, Propulsion, RecordedSample, Recording, SimOptions, simulate,
};
use mav_dynamics::{Aircraft, Controls, GroundContact, Outputs, State};
use mav_trim::{
    Corridor, Hover, SteadyLevel, SteadyTrim, TransitionOptions, transition_corridor, trim_hover,
    trim_steady_level,
};

use crate::flights::{ALTITUDE_HEADING_BANK, FlightError, Laws};

/// The wide-stator variant's limits (docs/vtol.md, "The vertical mission"): stators
/// ±1.0 rad (the CFD stator data stop at 10 deg and are extrapolated linearly, assumption
/// A7), thrust 0 to 8 N; the tails keep the CFD's ±0.349 rad (Table A.3).
#[must_use]
pub fn wide_stator_limits() -> TransitionOptions {
    let mut o = TransitionOptions::default();
    o.limits.delta_s_rad = [-1.0, 1.0];
    o.limits.thrust_n = [0.0, 8.0];
    o
}

/// The design variants the vertical mission flies (docs/vtol.md, "The vertical mission").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DesignVariant {
    /// The thesis MAV with a counter-rotating fan pair: the motor torque `k_Q T` cancelled
    /// (`torque_per_thrust_m` = 0), every other datum the preset's: the stators' 0.1745 rad
    /// of travel (mirrored to both sides, the CFD data being one-sided), the same mass and
    /// inertia (assumption M7); the pair's thrust to 8 N (the preset's 6 N hovers it in calm
    /// air, 5.73 N at most over the mission, but not in the thesis's 2.75 m/s downdraft).
    CounterRotating,
    /// The thesis MAV with stators of ±1.0 rad and a motor of 8 N ([`wide_stator_limits`]).
    WideStators,
}

impl DesignVariant {
    /// The names the example takes, in this order.
    pub const NAMES: [&'static str; 2] = ["counter-rotating", "wide-stators"];

    /// The variant of a name of [`NAMES`](Self::NAMES).
    ///
    /// # Errors
    /// An unknown name (the message lists the known ones).
    pub fn named(name: &str) -> Result<Self, FlightError> {
        match name {
            "counter-rotating" => Ok(Self::CounterRotating),
            "wide-stators" => Ok(Self::WideStators),
            _ => Err(format!(
                "unknown design variant \"{name}\" (one of: {})",
                Self::NAMES.join(", ")
            )
            .into()),
        }
    }

    /// The variant in words.
    #[must_use]
    pub fn describe(self) -> &'static str {
        match self {
            Self::CounterRotating => {
                "the thesis MAV with a counter-rotating fan pair (no motor torque), its stators (+-0.1745 rad), thrust to 8 N"
            }
            Self::WideStators => "the thesis MAV with stators of +-1.0 rad and thrust to 8 N",
        }
    }

    /// The vehicle.
    ///
    /// # Errors
    /// The changed aerodynamic data refused (cannot happen with the preset's).
    pub fn vehicle(self) -> Result<Vehicle, FlightError> {
        let mut v = thesis_mav();
        if self == Self::CounterRotating {
            let mut spec = v.aero.spec().clone();
            spec.motor.torque_per_thrust_m = 0.0;
            v.aero = ComponentBuildUp::new(spec)?;
            v.name = format!("{} with a counter-rotating fan pair", v.name);
        }
        Ok(v)
    }

    /// The hover loops' integral action: [`HoverIntegral::DESIGN`], the wide stators with
    /// half its position gain (0.1 1/s³: near their travel in a wind, the faster integral's
    /// tilt demands saturate them; with 0.2 the thesis's wind pushes their first hover 1.09 m
    /// off the take-off point, docs/vtol.md).
    #[must_use]
    pub fn hover_integral(self) -> HoverIntegral {
        match self {
            Self::CounterRotating => HoverIntegral::DESIGN,
            Self::WideStators => HoverIntegral {
                position_per_s3: 0.1,
                ..HoverIntegral::DESIGN
            },
        }
    }

    /// The hover and transition limits.
    #[must_use]
    pub fn limits(self) -> TransitionOptions {
        match self {
            Self::CounterRotating => {
                // the CFD stator data cover 0 to 10 deg (Table A.4): mirrored for the negative
                // side (the vanes are symmetric, assumption M7)
                let mut o = TransitionOptions::default();
                let travel = o.limits.delta_s_rad[1];
                o.limits.delta_s_rad = [-travel, travel];
                o.limits.thrust_n = [0.0, 8.0];
                o
            }
            Self::WideStators => wide_stator_limits(),
        }
    }
}

/// The tails' travel in hover and transition, rad (the CFD range of Table A.3).
pub const TAIL_TRAVEL_RAD: f64 = 0.349;

/// The motor's thrust time constant of the mission, s (assumption: the thesis gives none; a
/// 0.2 m fan spools in a few hundredths of a second).
pub const THRUST_TIME_CONSTANT_S: f64 = 0.05;

/// The control power of each surface at a state, N m per rad: `J (d omega_dot / d delta)` by
/// central differences of the model (`[stators about x, tail about y, fin about z]`; the
/// principal inertias `J`).
///
/// # Errors
/// A model evaluation that fails.
pub fn control_power<A, W, E>(
    aircraft: &Aircraft<A, W, E>,
    state: &State,
    controls: &Controls,
) -> Result<[f64; 3], FlightError>
where
    A: mav_aero::AeroModel,
    W: WindField,
    E: Atmosphere,
{
    let i = aircraft.mass().inertia();
    let j = [i.ixx(), i.iyy(), i.izz()];
    let x = state.to_vector();
    let h = 1e-4;
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let set = |v: f64| {
            let mut c = *controls;
            match k {
                0 => c.surfaces.delta_s_rad += v,
                1 => c.surfaces.delta_ht_rad += v,
                _ => c.surfaces.delta_vt_rad += v,
            }
            c
        };
        let (up, _) = aircraft.evaluate(0.0, &x, &set(h))?;
        let (down, _) = aircraft.evaluate(0.0, &x, &set(-h))?;
        *o = j[k] * (up[State::RATES + k] - down[State::RATES + k]) / (2.0 * h);
    }
    Ok(out)
}

/// The corridor schedule of `aircraft` within `options`' limits: the hover trim, then the
/// steady level states traced from 1 m/s to `top_mps` every 1 m/s (through the stall fold),
/// each with its control powers, in falling pitch; and the trims it was built from.
///
/// # Errors
/// A trim that fails, a corridor point without a trim below the cruise speed, a schedule the
/// controller refuses.
pub fn corridor_schedule<A, E>(
    aircraft: &Aircraft<A, Calm, E>,
    altitude_m: f64,
    heading_rad: f64,
    top_mps: f64,
    options: &TransitionOptions,
) -> Result<(CorridorSchedule, Vec<SteadyTrim>), FlightError>
where
    A: mav_aero::AeroModel,
    E: Atmosphere,
{
    let hover = trim_hover(
        aircraft,
        &Hover {
            altitude_m,
            heading_rad,
        },
        options,
    )?;
    let corridor = Corridor::every(1.0, top_mps, altitude_m, heading_rad)?;
    let mut trims = vec![hover];
    for p in transition_corridor(aircraft, &corridor, options)? {
        let t = p.trim.map_err(|e| {
            format!(
                "no steady level flight at {} m/s within the limits: {e}",
                p.airspeed_mps
            )
        })?;
        trims.push(t);
    }
    let mut rows: Vec<CorridorRow> = Vec::with_capacity(trims.len());
    for t in &trims {
        if rows.last().is_some_and(|r| t.pitch_rad >= r.pitch_rad) {
            continue;
        }
        rows.push(CorridorRow {
            pitch_rad: t.pitch_rad,
            airspeed_mps: t.condition.airspeed_mps,
            controls: t.controls,
            control_power_nm_per_rad: control_power(aircraft, &t.state, &t.controls)?,
        });
    }
    Ok((CorridorSchedule::new(&rows)?, trims))
}

/// The mission: the plan, the vehicle, the cruise laws and the simulation's steps.
#[derive(Debug, Clone)]
pub struct VtolMission {
    /// The design variant flown.
    pub variant: DesignVariant,
    /// What to fly.
    pub plan: VtolPlan,
    /// The vehicle (aerodynamics, mass and inertia).
    pub vehicle: Vehicle,
    /// The hover and transition limits ([`DesignVariant::limits`]).
    pub limits: TransitionOptions,
    /// The cruise laws (energy control by default: [`Laws::energy_for`], with its track
    /// guidance on the plan's heading through the hand-over point).
    pub laws: Laws,
    /// Physics step, s (RK4).
    pub physics_dt_s: f64,
    /// Control period, s.
    pub control_dt_s: f64,
    /// The flight ends this long after the landing, s (or at `max_duration_s`).
    pub after_landing_s: f64,
    /// The longest the flight may take, s.
    pub max_duration_s: f64,
}

impl VtolMission {
    /// The mission of docs/vtol.md on the default design variant,
    /// [`DesignVariant::CounterRotating`]: see [`for_variant`](Self::for_variant).
    ///
    /// # Errors
    /// As [`for_variant`](Self::for_variant).
    pub fn design_variant() -> Result<Self, FlightError> {
        Self::for_variant(DesignVariant::CounterRotating)
    }

    /// The mission of docs/vtol.md on `variant`: [`VtolPlan::THESIS_MAV`], the energy laws
    /// (with their track guidance), physics at 200 Hz and control at 100 Hz.
    ///
    /// # Errors
    /// The vehicle's envelope refused by the energy laws.
    pub fn for_variant(variant: DesignVariant) -> Result<Self, FlightError> {
        let vehicle = variant.vehicle()?;
        let laws = Laws::energy_for(&vehicle)?;
        Ok(Self {
            variant,
            plan: VtolPlan::THESIS_MAV,
            vehicle,
            limits: variant.limits(),
            laws,
            physics_dt_s: 0.005,
            control_dt_s: 0.01,
            after_landing_s: 2.0,
            max_duration_s: 400.0,
        })
    }

    /// The aircraft in calm air (what the trims are of).
    #[must_use]
    pub fn aircraft(&self) -> Aircraft<ComponentBuildUp, Calm, ConstantDensity> {
        let v = &self.vehicle;
        Aircraft::new(v.aero.clone(), v.mass, Calm, ConstantDensity::SEA_LEVEL)
    }

    /// Trims, schedule and controller, and the start at rest on the ground.
    ///
    /// # Errors
    /// A trim that fails; a plan or gain the controller refuses.
    pub fn setup(&self) -> Result<VtolSetup, FlightError> {
        let plan = &self.plan;
        let air = self.aircraft();
        let (corridor, trims) = corridor_schedule(
            &air,
            plan.hover_altitude_m,
            plan.heading_rad,
            plan.cruise_airspeed_mps + 5.0,
            &self.limits,
        )?;
        let cruise = trim_steady_level(
            &air,
            &SteadyLevel {
                airspeed_mps: plan.cruise_airspeed_mps,
                altitude_m: plan.hover_altitude_m,
                heading_rad: plan.heading_rad,
            },
            &self.limits,
            // from the wing-borne corridor point nearest the cruise speed (the last traced)
            trims.iter().rev().min_by(|a, b| {
                let d =
                    |t: &SteadyTrim| (t.condition.airspeed_mps - plan.cruise_airspeed_mps).abs();
                d(a).total_cmp(&d(b))
            }),
        )?;
        let modes = self.laws.apply(vec![
            FlightMode::new((), cruise.controls).with_loops(ALTITUDE_HEADING_BANK),
        ]);
        let (autopilot, lateral) = self.laws.autopilot(&modes, ())?;
        let i = air.mass().inertia();
        let m = self.vehicle.mass.mass_kg();
        let g = air.gravity_mps2();
        let l = &self.limits.limits;
        let config = VtolConfig {
            mass_kg: m,
            gravity_mps2: g,
            surface_limits: [
                Limits::new(l.delta_s_rad[0], l.delta_s_rad[1])?,
                Limits::new(-TAIL_TRAVEL_RAD, TAIL_TRAVEL_RAD)?,
                Limits::new(-TAIL_TRAVEL_RAD, TAIL_TRAVEL_RAD)?,
            ],
            thrust_limits: Limits::new(l.thrust_n[0], l.thrust_n[1])?,
            attitude: AttitudeController::new(
                AttitudeGains::uniform(20.0, 4.0, 1.0)?,
                [i.ixx(), i.iyy(), i.izz()],
            )?,
            hold: HoverHold::second_order(0.8, 0.9, 0.3)?,
            climb: ClimbLoop::DESIGN,
            integral: self.variant.hover_integral(),
        };
        let controller = VtolController::new(
            *plan,
            config,
            corridor,
            CruiseLaws {
                autopilot,
                trim: cruise.controls,
                trim_pitch_rad: cruise.pitch_rad,
                loops: modes[0].loops,
                lateral,
            },
        )?;
        let ground = GroundContact::thesis_tail_sitter();
        // at rest on the tail's points: the c.g. their height above the ground less the
        // static deflection
        let mut start = trims[0].state;
        start.position_ned = Vec3::new(0.0, 0.0, 0.0);
        let low = ground.lowest_point(&start);
        let sink = ground.static_deflection_m(m, g);
        start.position_ned = Vec3::new(0.0, 0.0, low.height_m + sink);
        Ok(VtolSetup {
            controller,
            ground,
            start,
            hover: trims[0],
            cruise,
            corridor: trims,
        })
    }

    /// Flies the mission in calm air.
    ///
    /// # Errors
    /// As [`setup`](Self::setup) and [`fly_in`](Self::fly_in).
    pub fn fly(&self) -> Result<VtolFlight, FlightError> {
        let setup = self.setup()?;
        self.fly_in(&setup, Calm)
    }

    /// Flies the mission of `setup` in a constant wind, NED, m/s (the air's velocity over the
    /// ground: `[2.0, 3.5, 2.75]` is the thesis's wind of Fig 4.16).
    ///
    /// # Errors
    /// As [`fly_in`](Self::fly_in).
    pub fn fly_in_constant_wind(
        &self,
        setup: &VtolSetup,
        wind_ned_mps: [f64; 3],
    ) -> Result<VtolFlight, FlightError> {
        let [n, e, d] = wind_ned_mps;
        self.fly_in(
            setup,
            mav_dynamics::environment::ConstantWind {
                velocity_ned: Vec3::new(n, e, d),
            },
        )
    }

    /// Flies the mission of `setup` in `wind`.
    ///
    /// # Errors
    /// A simulation that fails (an implausible state), the controller's take-over refused.
    pub fn fly_in<W: WindField>(
        &self,
        setup: &VtolSetup,
        wind: W,
    ) -> Result<VtolFlight, FlightError> {
        let v = &self.vehicle;
        let ac = Aircraft::new(v.aero.clone(), v.mass, wind, ConstantDensity::SEA_LEVEL)
            .with_ground_contact(setup.ground);
        let mut controller = setup.controller.clone();
        let ground = setup.ground;
        let dt = SampleTime::new(self.control_dt_s)?;
        let mut phases: Vec<PhaseSpan> = Vec::with_capacity(VtolPhase::ALL.len());
        let mut failure: Option<mav_control::ControlError> = None;
        let mut landed_at = f64::NAN;
        let after = self.after_landing_s;
        let mut law = |t: f64, s: &State, o: &Outputs| {
            let w = s.rates_body;
            let p = s.position_ned;
            let vel = s.velocity_ned();
            let x = VtolInputs {
                attitude: s.attitude,
                rates_radps: [w.x(), w.y(), w.z()],
                position_ned_m: [p.north(), p.east(), p.down()],
                velocity_ned_mps: [vel.north(), vel.east(), vel.down()],
                airspeed_mps: o.air.airspeed_mps,
                alpha_rad: o.air.alpha_rad,
                on_ground: ground.lowest_point(s).height_m <= 0.0,
            };
            match controller.update(dt, &x) {
                Ok(step) => {
                    if step.entered {
                        if let Some(last) = phases.last_mut() {
                            last.end_s = t;
                        }
                        phases.push(PhaseSpan {
                            phase: step.phase,
                            start_s: t,
                            end_s: f64::NAN,
                        });
                        if step.phase == VtolPhase::Landed {
                            landed_at = t;
                        }
                    }
                    if t - landed_at >= after {
                        ControlAction::Stop
                    } else {
                        ControlAction::Hold(step.controls)
                    }
                }
                Err(e) => {
                    failure = Some(e);
                    ControlAction::Stop
                }
            }
        };
        let l = &self.limits.limits;
        let recording = simulate(
            &ac,
            &setup.start,
            &mut law,
            &SimOptions {
                physics_dt_s: self.physics_dt_s,
                control_dt_s: self.control_dt_s,
                duration_s: self.max_duration_s,
                ground_altitude_m: None,
                propulsion: Propulsion {
                    time_constant_s: Some(THRUST_TIME_CONSTANT_S),
                    min_thrust_n: l.thrust_n[0],
                    max_thrust_n: l.thrust_n[1],
                },
                ..SimOptions::default()
            },
        )?;
        if let Some(e) = failure {
            return Err(e.into());
        }
        if let Some(last) = phases.last_mut() {
            last.end_s = recording.final_time_s;
        }
        let metrics = VtolMetrics::of(&self.plan, &recording, &phases, &setup.start);
        Ok(VtolFlight {
            recording,
            phases,
            metrics,
        })
    }
}

/// What [`VtolMission::setup`] builds.
#[derive(Debug, Clone)]
pub struct VtolSetup {
    /// The controller, before its first update.
    pub controller: VtolController,
    /// The ground contact (the tail's four points, docs/vtol.md).
    pub ground: GroundContact,
    /// The start: at rest on the tail over the origin.
    pub start: State,
    /// The hover trim at the plan's altitude.
    pub hover: SteadyTrim,
    /// The cruise trim.
    pub cruise: SteadyTrim,
    /// The corridor's trims, hover first, in the order traced.
    pub corridor: Vec<SteadyTrim>,
}

/// When a phase was flown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseSpan {
    /// The phase.
    pub phase: VtolPhase,
    /// Entered at, s.
    pub start_s: f64,
    /// Left at (or the end of the flight), s.
    pub end_s: f64,
}

/// A flown mission.
#[derive(Debug, Clone)]
pub struct VtolFlight {
    /// The time history (every control period).
    pub recording: Recording,
    /// The phases flown, in order.
    pub phases: Vec<PhaseSpan>,
    /// The figures of docs/vtol.md.
    pub metrics: VtolMetrics,
}

impl VtolFlight {
    /// The span of `phase`, if it was flown.
    #[must_use]
    pub fn span(&self, phase: VtolPhase) -> Option<PhaseSpan> {
        self.phases.iter().copied().find(|p| p.phase == phase)
    }

    /// The phase flown at `t_s` (the first phase before the first update).
    #[must_use]
    pub fn phase_at(&self, t_s: f64) -> VtolPhase {
        self.phases
            .iter()
            .rev()
            .find(|p| p.start_s <= t_s)
            .map_or(VtolPhase::OnGround, |p| p.phase)
    }
}

/// The mission's figures. Each is `None` where its phase was not reached.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VtolMetrics {
    /// Whether the mission reached the ground again after its cruise.
    pub completed: bool,
    /// Lift-off time, s.
    pub lift_off_s: Option<f64>,
    /// Hover over the take-off point, from [`HOVER_SETTLE_S`] after its start: the largest
    /// horizontal distance from the take-off point and |h − h_hover|, m.
    pub hover_position_m: Option<f64>,
    /// See [`hover_position_m`](Self::hover_position_m).
    pub hover_altitude_m: Option<f64>,
    /// The pitch-over: its duration, s; the largest |h − h_hover| in it, m; the airspeed at
    /// its end, m/s.
    pub pitch_over_s: Option<f64>,
    /// See [`pitch_over_s`](Self::pitch_over_s).
    pub pitch_over_altitude_m: Option<f64>,
    /// See [`pitch_over_s`](Self::pitch_over_s).
    pub pitch_over_end_airspeed_mps: Option<f64>,
    /// Cruise: distance flown on the cruise autopilot, m; its largest |h − h_hover| and
    /// |V − V_cruise| from [`CRUISE_SETTLE_S`] after the take-over, m and m/s.
    pub cruise_distance_m: Option<f64>,
    /// See [`cruise_distance_m`](Self::cruise_distance_m).
    pub cruise_altitude_m: Option<f64>,
    /// See [`cruise_distance_m`](Self::cruise_distance_m).
    pub cruise_airspeed_mps: Option<f64>,
    /// The back-transition: its largest |h − h_hover|, m, and the ground speed at its end,
    /// m/s.
    pub back_transition_altitude_m: Option<f64>,
    /// See [`back_transition_altitude_m`](Self::back_transition_altitude_m).
    pub back_transition_end_speed_mps: Option<f64>,
    /// Hover over the landing point (the approach once its reference is there): the largest
    /// horizontal distance from the point and |h − h_hover|, m.
    pub target_hover_position_m: Option<f64>,
    /// See [`target_hover_position_m`](Self::target_hover_position_m).
    pub target_hover_altitude_m: Option<f64>,
    /// Touchdown: time, s; vertical speed, m/s (down); distance from the landing point, m;
    /// pitch, rad.
    pub touchdown_s: Option<f64>,
    /// See [`touchdown_s`](Self::touchdown_s).
    pub touchdown_speed_mps: Option<f64>,
    /// See [`touchdown_s`](Self::touchdown_s).
    pub touchdown_miss_m: Option<f64>,
    /// See [`touchdown_s`](Self::touchdown_s).
    pub touchdown_pitch_rad: Option<f64>,
    /// The tilt of body x from the vertical at the touchdown, rad.
    pub touchdown_tilt_rad: Option<f64>,
    /// Touchdowns after the first (a bounce), and lift-offs after the first.
    pub extra_contacts: usize,
    /// Whether the touchdown was within the plan's limit
    /// ([`VtolPlan::touchdown_limit_mps`]), upright within [`TOUCHDOWN_TILT_LIMIT_RAD`],
    /// without a bounce.
    pub touchdown_within_limits: bool,
    /// The largest thrust, N, and |delta_S|, rad, of the flight.
    pub max_thrust_n: f64,
    /// See [`max_thrust_n`](Self::max_thrust_n).
    pub max_stator_rad: f64,
}

/// The largest tilt from the vertical at a touchdown within limits, rad: 15 deg, half the
/// angle at which the c.g. leaves the support of the tail's four points (0.1 m off the axis,
/// 0.17 m behind the c.g.: `atan(0.1 / 0.17)` = 30.5 deg).
pub const TOUCHDOWN_TILT_LIMIT_RAD: f64 = 0.2618;

/// The hover is judged from this long after it begins, s: the end of the 1 m/s climb
/// overshoots by 0.28 m at most, 2 s after it (docs/vtol.md).
pub const HOVER_SETTLE_S: f64 = 3.0;

/// The cruise is judged from this long after the take-over, s (the transition's end
/// settling on the cruise autopilot).
pub const CRUISE_SETTLE_S: f64 = 10.0;

fn max_over<'a>(
    samples: impl Iterator<Item = &'a RecordedSample>,
    f: impl Fn(&RecordedSample) -> f64,
) -> Option<f64> {
    samples.map(f).reduce(f64::max)
}

impl VtolMetrics {
    fn of(plan: &VtolPlan, rec: &Recording, phases: &[PhaseSpan], start: &State) -> Self {
        let span = |ph: VtolPhase| phases.iter().copied().find(|p| p.phase == ph);
        let within = |from: f64, to: f64| {
            rec.samples
                .iter()
                .filter(move |x| x.t_s >= from && x.t_s < to)
        };
        let h0 = plan.hover_altitude_m;
        let dh = |x: &RecordedSample| (x.state.altitude_m() - h0).abs();
        let from = |ne: [f64; 2]| {
            move |x: &RecordedSample| {
                let p = x.state.position_ned;
                (p.north() - ne[0]).hypot(p.east() - ne[1])
            }
        };
        let at = |t: f64| rec.samples.iter().find(|x| x.t_s >= t);
        let origin = [start.position_ned.north(), start.position_ned.east()];
        let mut m = Self {
            max_thrust_n: max_over(rec.samples.iter(), |x| x.controls.thrust_n).unwrap_or(0.0),
            max_stator_rad: max_over(rec.samples.iter(), |x| {
                x.controls.surfaces.delta_s_rad.abs()
            })
            .unwrap_or(0.0),
            ..Self::default()
        };
        m.lift_off_s = rec.lift_offs().next().map(|e| e.time_s);
        if let Some(s) = span(VtolPhase::Hover) {
            m.hover_position_m =
                max_over(within(s.start_s + HOVER_SETTLE_S, s.end_s), from(origin));
            m.hover_altitude_m = max_over(within(s.start_s + HOVER_SETTLE_S, s.end_s), dh);
        }
        if let Some(s) = span(VtolPhase::PitchOver) {
            m.pitch_over_s = Some(s.end_s - s.start_s);
            m.pitch_over_altitude_m = max_over(within(s.start_s, s.end_s), dh);
            m.pitch_over_end_airspeed_mps = at(s.end_s).map(|x| x.air.airspeed_mps);
        }
        if let Some(s) = span(VtolPhase::Cruise) {
            if let (Some(a), Some(b)) = (at(s.start_s), at(s.end_s)) {
                let (pa, pb) = (a.state.position_ned, b.state.position_ned);
                m.cruise_distance_m = Some((pb.north() - pa.north()).hypot(pb.east() - pa.east()));
            }
            m.cruise_altitude_m = max_over(within(s.start_s + CRUISE_SETTLE_S, s.end_s), dh);
            m.cruise_airspeed_mps = max_over(within(s.start_s + CRUISE_SETTLE_S, s.end_s), |x| {
                (x.air.airspeed_mps - plan.cruise_airspeed_mps).abs()
            });
        }
        if let Some(s) = span(VtolPhase::BackTransition) {
            m.back_transition_altitude_m = max_over(within(s.start_s, s.end_s), dh);
            m.back_transition_end_speed_mps = at(s.end_s).map(|x| {
                let v = x.state.velocity_ned();
                v.north().hypot(v.east())
            });
        }
        if let Some(s) = span(VtolPhase::Approach) {
            // over the point for the plan's hover time before the descent
            let from_s = s.end_s - plan.hover_over_target_s;
            m.target_hover_position_m = max_over(within(from_s, s.end_s), from(plan.landing_ne_m));
            m.target_hover_altitude_m = max_over(within(from_s, s.end_s), dh);
        }
        let descent = span(VtolPhase::Descent);
        if let Some(td) = descent.and_then(|d| rec.touchdowns().find(|e| e.time_s >= d.start_s)) {
            m.touchdown_s = Some(td.time_s);
            m.touchdown_speed_mps = Some(td.vertical_speed_mps);
            m.touchdown_pitch_rad = Some(td.pitch_rad);
            m.touchdown_miss_m = at(td.time_s).map(from(plan.landing_ne_m));
            m.touchdown_tilt_rad =
                at(td.time_s).map(|x| (-x.state.attitude.dcm()[(2, 0)]).clamp(-1.0, 1.0).acos());
            m.completed = true;
        }
        m.extra_contacts =
            rec.touchdowns().count().saturating_sub(1) + rec.lift_offs().count().saturating_sub(1);
        m.touchdown_within_limits = m.extra_contacts == 0
            && m.touchdown_speed_mps
                .is_some_and(|v| v.abs() <= plan.touchdown_limit_mps)
            && m.touchdown_tilt_rad
                .is_some_and(|t| t <= TOUCHDOWN_TILT_LIMIT_RAD);
        m
    }
}

/// The bounds a flown mission is held to (docs/vtol.md, "The vertical mission").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissionBounds {
    /// Hover over the take-off and the landing point: largest horizontal distance, m.
    pub hover_position_m: f64,
    /// Hover: largest |h − h_hover|, m.
    pub hover_altitude_m: f64,
    /// Pitch-over and back-transition: largest |h − h_hover|, m.
    pub transition_altitude_m: f64,
    /// Pitch-over: longest time from hover to the hand-over, s.
    pub pitch_over_s: f64,
    /// Shortest cruise leg on the cruise autopilot, m.
    pub cruise_leg_m: f64,
    /// Touchdown: largest distance from the landing point, m (its speed and tilt: the
    /// plan's touchdown limits, [`VtolMetrics::touchdown_within_limits`]).
    pub touchdown_miss_m: f64,
}

impl MissionBounds {
    /// The bounds of docs/vtol.md: 0.5 m and 0.3 m in hover, 3 m in the transitions, 15 s of
    /// pitch-over, 500 m of cruise, touchdown within 1 m.
    pub const DOCS: Self = Self {
        hover_position_m: 0.5,
        hover_altitude_m: 0.3,
        transition_altitude_m: 3.0,
        pitch_over_s: 15.0,
        cruise_leg_m: 500.0,
        touchdown_miss_m: 1.0,
    };
}

impl VtolMetrics {
    /// The bounds this flight misses, in words with its numbers (empty: it met every one).
    #[must_use]
    pub fn shortfalls(&self, b: &MissionBounds) -> Vec<String> {
        let mut out = Vec::new();
        let mut above = |what: &str, value: Option<f64>, bound: f64, unit: &str| match value {
            None => out.push(format!("{what}: not reached")),
            Some(v) if v.is_nan() || v > bound => {
                out.push(format!("{what} {v:.3} {unit} (bound {bound} {unit})"));
            }
            Some(_) => {}
        };
        above(
            "hover distance over the take-off point",
            self.hover_position_m,
            b.hover_position_m,
            "m",
        );
        above(
            "hover altitude error over the take-off point",
            self.hover_altitude_m,
            b.hover_altitude_m,
            "m",
        );
        above(
            "pitch-over altitude change",
            self.pitch_over_altitude_m,
            b.transition_altitude_m,
            "m",
        );
        above("pitch-over time", self.pitch_over_s, b.pitch_over_s, "s");
        above(
            "back-transition altitude change",
            self.back_transition_altitude_m,
            b.transition_altitude_m,
            "m",
        );
        above(
            "hover distance over the landing point",
            self.target_hover_position_m,
            b.hover_position_m,
            "m",
        );
        above(
            "hover altitude error over the landing point",
            self.target_hover_altitude_m,
            b.hover_altitude_m,
            "m",
        );
        above(
            "touchdown distance from the landing point",
            self.touchdown_miss_m,
            b.touchdown_miss_m,
            "m",
        );
        match self.cruise_distance_m {
            None => out.push("cruise: not reached".to_string()),
            Some(d) if d.is_nan() || d < b.cruise_leg_m => {
                out.push(format!(
                    "cruise leg {d:.1} m (at least {} m)",
                    b.cruise_leg_m
                ));
            }
            Some(_) => {}
        }
        if self.touchdown_s.is_some() && !self.touchdown_within_limits {
            out.push(format!(
                "touchdown beyond its limits: {} m/s down, {} deg of tilt, {} bounces",
                self.touchdown_speed_mps
                    .map_or("-".into(), |v| format!("{v:.3}")),
                self.touchdown_tilt_rad
                    .map_or("-".into(), |t| format!("{:.1}", t.to_degrees())),
                self.extra_contacts
            ));
        }
        out
    }
}

/// The `k`-th wind of a seeded wind study, NED, m/s: horizontal uniform over the disc of
/// radius `max_horizontal_mps` (any direction), vertical uniform in `±max_vertical_mps`
/// (rand's `SmallRng` seeded with `seed + k`, so any run can be flown again alone).
#[must_use]
pub fn study_wind(seed: u64, k: u64, max_horizontal_mps: f64, max_vertical_mps: f64) -> [f64; 3] {
    use rand::{Rng as _, SeedableRng as _};
    let mut rng = rand::rngs::SmallRng::seed_from_u64(seed.wrapping_add(k));
    let r = max_horizontal_mps * rng.random::<f64>().sqrt();
    let (s, c) = (core::f64::consts::TAU * rng.random::<f64>()).sin_cos();
    let d = max_vertical_mps * (2.0 * rng.random::<f64>() - 1.0);
    [r * c, r * s, d]
}
