//! Monte Carlo campaigns of the combined profile (beyond the thesis): random constant wind,
//! light Dryden turbulence, ±10 % on the aerodynamic coefficients and the inertias, seeded;
//! run by the `monte_carlo` example in parallel, split into shards across machines and
//! merged back (`docs/monte-carlo.md`).
//!
//! ```text
//! a campaign = (scenario, dispersion spec, runs N, base seed S, success criteria)
//! run k in 0..N, seed s_k = S + k (rand's SmallRng, seed_from_u64):
//!   wind:        direction uniform on the sphere, speed uniform in [0, max_wind] m/s (NED,
//!                any direction: up- and downdrafts included)
//!   turbulence:  Dryden, MIL-F-8785C low altitude at 100 m, W20 (7.72 m/s = 15 kt, light),
//!                V = 15 m/s, the vehicle's span; its own seed; streamed (constant memory)
//!   aerodynamics: each coefficient curve of the aero spec scaled by an independent factor
//!                uniform in [1 - spread, 1 + spread] (14 factors, COEFFICIENTS): wing-body
//!                C_L, C_D, C_m, C_y, C_l, C_n; each tail's lift, drag and own moment; stator
//!                drag and roll. A polynomial's coefficients or a table's values are
//!                multiplied (`AeroSpec::scaled`); the motor torque k_Q T is not an
//!                aerodynamic coefficient and stays
//!   inertias:    Ixx, Iyy, Izz each scaled by a factor in [1 - spread, 1 + spread]; a draw
//!                that breaks the triangle inequality (Izz <= Ixx + Iyy is tight on the
//!                thesis MAV) is drawn again
//! shard K/M: the runs k = K (mod M); merging the M shard files gives the unsharded file
//! ```
//! The autopilot is not told the dispersion: it flies the nominal trims (feed-forward) with the
//! total-energy control and envelope protection ([`Laws::energy`]; [`Setup::set_laws`]
//! `separate` flies the altitude and airspeed loops of [`Laws::beyond_thesis`] instead). A
//! run succeeds when it completes every mode
//! and, in the cruise segments (10 s after entering them), keeps |h − h_ref| < 3 m and the
//! cross-track distance < 20 m ([`SuccessCriteria`]). A failed run has a cause
//! ([`FailureCause`]) and the mode it was in; [`Summary::sensitivity`] ranks the dispersed
//! parameters by their correlation with success.
//!
//! A run of the true-state scenario keeps no time history: its metrics are taken at every
//! control instant as it flies ([`crate::flights::fly_observed`]), so its memory does not
//! depend on the flight's length.

use core::fmt;
use std::fmt::Write as _;

use mav_aero::{ComponentBuildUp, Inertia, MassProperties, Vehicle};
use mav_control::{PidGains, References};
use mav_dynamics::Aircraft;
use mav_dynamics::environment::{ConstantDensity, ConstantWind, Dryden, DrydenParameters, Sum};
use mav_dynamics::frames::Vec3;
use mav_dynamics::simulation::{SimOptions, StopReason};
use mav_dynamics::{DynamicsError, State};
use mav_trim::trimmed_in_wind;
use rand::Rng as _;
use rand_distr::StandardNormal;

use crate::flights::{
    ControlTick, FlightError, Laws, ProfileMode, ProfileTrims, combined_schedule, fly_observed,
};

/// The dispersed aerodynamic coefficient curves, in the order of [`Dispersion::aero`]: every
/// coefficient curve of the spec ([`mav_aero::perturbation::COEFFICIENT_CURVES`]).
pub const COEFFICIENTS: [&str; N_COEFFICIENTS] = mav_aero::perturbation::COEFFICIENT_CURVES;

/// Number of dispersed coefficient curves.
pub const N_COEFFICIENTS: usize = mav_aero::perturbation::N_COEFFICIENT_CURVES;

/// The version of the results file format ([`write_results`]).
pub const RESULTS_FORMAT: u32 = 2;

/// What a campaign disperses, as data (the results file's header records it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DispersionSpec {
    /// Largest constant wind speed, m/s (uniform in [0, this], any direction).
    pub max_wind_mps: f64,
    /// Half-width of the relative dispersion of each aerodynamic coefficient curve.
    pub aero_spread: f64,
    /// Half-width of the relative dispersion of each principal inertia.
    pub inertia_spread: f64,
    /// Dryden wind speed at 20 ft, m/s (0: no turbulence).
    pub turbulence_w20_mps: f64,
}

/// Wind speed at 20 ft for light turbulence, m/s (MIL-F-8785C: 15 kt).
pub const LIGHT_W20_MPS: f64 = 7.72;

impl Default for DispersionSpec {
    /// Wind up to 5 m/s, ±10 % on the coefficients and inertias, light turbulence.
    fn default() -> Self {
        Self {
            max_wind_mps: 5.0,
            aero_spread: 0.10,
            inertia_spread: 0.10,
            turbulence_w20_mps: LIGHT_W20_MPS,
        }
    }
}

impl DispersionSpec {
    /// Checks the spec: finite, non-negative, spreads below 1.
    ///
    /// # Errors
    /// The first bad field, with its value.
    pub fn validate(&self) -> Result<(), FlightError> {
        for (name, v, max) in [
            ("max_wind_mps", self.max_wind_mps, f64::MAX),
            ("aero_spread", self.aero_spread, 0.99),
            ("inertia_spread", self.inertia_spread, 0.99),
            ("turbulence_w20_mps", self.turbulence_w20_mps, f64::MAX),
        ] {
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err(format!("dispersion {name} must be in [0, {max}], got {v}").into());
            }
        }
        Ok(())
    }
}

/// The random draw of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Dispersion {
    /// The run's seed.
    pub seed: u64,
    /// Constant wind, NED, m/s.
    pub wind_ned: [f64; 3],
    /// Factors of the aerodynamic coefficient curves, in the order of [`COEFFICIENTS`].
    pub aero: [f64; N_COEFFICIENTS],
    /// Inertia factors (Ixx, Iyy, Izz).
    pub inertia: [f64; 3],
}

impl Dispersion {
    /// The draw for `seed` (same seed, same draw) on a vehicle with these nominal inertias.
    #[must_use]
    pub fn draw(seed: u64, nominal: &Inertia, spec: &DispersionSpec) -> Self {
        let mut r = mav_estimation::rng::seeded(seed);
        // Uniform direction (normalised Gaussian vector), speed uniform in [0, MAX].
        let mut normal = || -> f64 { r.sample(StandardNormal) };
        let d = [normal(), normal(), normal()];
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-12);
        let speed = spec.max_wind_mps * r.random::<f64>();
        let wind_ned = [speed * d[0] / n, speed * d[1] / n, speed * d[2] / n];
        let (sa, si) = (spec.aero_spread, spec.inertia_spread);
        let aero = core::array::from_fn(|_| 1.0 - sa + 2.0 * sa * r.random::<f64>());
        let mut f = || 1.0 - si + 2.0 * si * r.random::<f64>();
        let mut inertia = [f(), f(), f()];
        for _ in 0..64 {
            if Inertia::new(
                nominal.ixx() * inertia[0],
                nominal.iyy() * inertia[1],
                nominal.izz() * inertia[2],
                nominal.ixz(),
            )
            .is_ok()
            {
                break;
            }
            inertia = [f(), f(), f()];
        }
        Self {
            seed,
            wind_ned,
            aero,
            inertia,
        }
    }

    /// The dispersed parameters by name, in the order of [`PARAMETERS`].
    #[must_use]
    pub fn parameters(&self) -> [f64; N_PARAMETERS] {
        let [n, e, d] = self.wind_ned;
        let mut p = [0.0; N_PARAMETERS];
        p[0] = n;
        p[1] = e;
        p[2] = d;
        p[3] = (n * n + e * e + d * d).sqrt();
        p[4] = d.abs();
        p[5..5 + N_COEFFICIENTS].copy_from_slice(&self.aero);
        p[5 + N_COEFFICIENTS..].copy_from_slice(&self.inertia);
        p
    }
}

/// Number of dispersed parameters the sensitivity ranks (wind N, E, D, speed, |D|: up- and
/// downdrafts alike; the coefficient factors; the inertia factors).
pub const N_PARAMETERS: usize = 5 + N_COEFFICIENTS + 3;

/// Names of the dispersed parameters, in the order of [`Dispersion::parameters`].
pub const PARAMETERS: [&str; N_PARAMETERS] = names(
    &[
        "wind north",
        "wind east",
        "wind down",
        "wind speed",
        "vertical wind |down|",
    ],
    &["Ixx", "Iyy", "Izz"],
);

/// `head`, the coefficient names ([`COEFFICIENTS`]) and `tail` as one array (the constant
/// tables of names).
const fn names<const N: usize>(head: &[&'static str], tail: &[&'static str]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut i = 0;
    while i < head.len() {
        out[i] = head[i];
        i += 1;
    }
    let mut j = 0;
    while j < N_COEFFICIENTS {
        out[head.len() + j] = COEFFICIENTS[j];
        j += 1;
    }
    let mut k = 0;
    while k < tail.len() {
        out[head.len() + N_COEFFICIENTS + k] = tail[k];
        k += 1;
    }
    out
}

/// What makes a run a success.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuccessCriteria {
    /// Largest |h − h_ref| in the cruise segments, m.
    pub altitude_error_m: f64,
    /// Largest cross-track distance in the cruise segments, m.
    pub cross_track_m: f64,
    /// Time after entering a cruise segment before it is judged, s.
    pub settle_s: f64,
}

impl Default for SuccessCriteria {
    /// 3 m and 20 m, 10 s: the constant-wind figures (1 m, 10 m) widened for the light
    /// turbulence (sigma_w = 0.77 m/s, sigma_u,v = 1.5 m/s at 100 m), which the Table 4.7 PD
    /// altitude loop follows by about a metre.
    fn default() -> Self {
        Self {
            altitude_error_m: 3.0,
            cross_track_m: 20.0,
            settle_s: 10.0,
        }
    }
}

/// Why a run failed, first that applies in this order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FailureCause {
    /// The angle of attack left the aerodynamic model's envelope (a stall).
    Stall,
    /// A plausibility limit (airspeed, a body rate, a commanded surface) was exceeded.
    Limit,
    /// The state diverged or the simulation failed otherwise (a departure from controlled
    /// flight).
    Departure,
    /// The vehicle hit the ground.
    GroundContact,
    /// The end time came before the profile was done.
    Unfinished,
    /// The profile was flown but the altitude or cross-track error exceeded the criteria.
    Tracking,
    /// The draw could not be built into a vehicle (an inertia or an aerodynamic spec refused).
    Setup,
}

impl FailureCause {
    /// Every cause, in the order of precedence.
    pub const ALL: [FailureCause; 7] = [
        FailureCause::Stall,
        FailureCause::Limit,
        FailureCause::Departure,
        FailureCause::GroundContact,
        FailureCause::Unfinished,
        FailureCause::Tracking,
        FailureCause::Setup,
    ];

    /// The name in the results file.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            FailureCause::Stall => "stall",
            FailureCause::Limit => "limit",
            FailureCause::Departure => "departure",
            FailureCause::GroundContact => "ground-contact",
            FailureCause::Unfinished => "unfinished",
            FailureCause::Tracking => "tracking",
            FailureCause::Setup => "setup",
        }
    }

    /// The cause of a results-file name.
    #[must_use]
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == s)
    }
}

impl fmt::Display for FailureCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FailureCause::Stall => "stall (angle of attack beyond the model's envelope)",
            FailureCause::Limit => {
                "limit (airspeed, body rate or surface beyond its plausible range)"
            }
            FailureCause::Departure => "departure (the state diverged)",
            FailureCause::GroundContact => "ground contact",
            FailureCause::Unfinished => "profile not finished in the time",
            FailureCause::Tracking => "altitude or cross-track error beyond the criteria",
            FailureCause::Setup => "the draw could not be built into a vehicle",
        })
    }
}

/// The name of a profile mode in the results file.
#[must_use]
pub fn mode_name(m: ProfileMode) -> &'static str {
    match m {
        ProfileMode::Climb => "climb",
        ProfileMode::Cruise => "cruise",
        ProfileMode::Turn => "turn",
        ProfileMode::Return => "return",
        ProfileMode::Done => "done",
    }
}

fn mode_from_name(s: &str) -> Option<ProfileMode> {
    [
        ProfileMode::Climb,
        ProfileMode::Cruise,
        ProfileMode::Turn,
        ProfileMode::Return,
        ProfileMode::Done,
    ]
    .into_iter()
    .find(|m| mode_name(*m) == s)
}

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The run's index in its campaign (its seed is the campaign's seed plus this).
    pub run: u64,
    /// The draw.
    pub dispersion: Dispersion,
    /// Every mode flown and the profile finished.
    pub completed: bool,
    /// Largest |h − h_ref| in the cruise segments (after the settling time), m (NaN if no
    /// cruise segment was reached; the same for the next two).
    pub altitude_error_m: f64,
    /// Largest |bank| in the cruise segments (after the settling time), rad.
    pub bank_rad: f64,
    /// Largest cross-track distance in the cruise segments (after the settling time), m.
    pub cross_track_m: f64,
    /// Flight time, s.
    pub duration_s: f64,
    /// Largest angle of attack of the whole flight, rad (NaN if the run did not fly).
    pub alpha_max_rad: f64,
    /// Time an envelope protection (alpha limiter, underspeed, bank limit) acted, s (0 in
    /// the SITL scenario, whose record does not carry it).
    pub protected_s: f64,
    /// Met the criteria.
    pub success: bool,
    /// Where it went wrong: the mode of the first stall (for [`FailureCause::Stall`]), of
    /// the first excess over the criteria (for [`FailureCause::Tracking`]), else the mode
    /// the run ended in.
    pub phase: ProfileMode,
    /// Why it failed (`None` for a success).
    pub cause: Option<FailureCause>,
    /// The error, if the run failed to simulate (a diverging state, a limit).
    pub error: Option<String>,
}

/// The name of a campaign's control laws in its spec line: `energy` (total-energy control,
/// [`Laws::energy`]), `thesis` ([`Laws::THESIS`]) or `separate` (the separate altitude and
/// airspeed loops of [`Laws::beyond_thesis`], or any other set of them).
#[must_use]
pub fn laws_name(laws: &Laws) -> &'static str {
    if laws.energy.is_some() {
        "energy"
    } else if *laws == Laws::THESIS {
        "thesis"
    } else {
        "separate"
    }
}

/// Which flight a campaign flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scenario {
    /// The combined profile on true states (unity feedback), no time history kept.
    #[default]
    Profile,
    /// The same profile through the whole software path ([`crate::sitl`]: IMU bytes,
    /// decoder, flight computer, servo bytes, servo model), each run's sensors seeded with
    /// its seed.
    Sitl,
}

impl Scenario {
    /// The name on the command line and in the results file.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Profile => "profile",
            Scenario::Sitl => "sitl",
        }
    }

    /// The scenario of a name.
    ///
    /// # Errors
    /// An unknown name, with the known ones.
    pub fn from_name(s: &str) -> Result<Self, FlightError> {
        match s {
            "profile" => Ok(Scenario::Profile),
            "sitl" => Ok(Scenario::Sitl),
            _ => Err(format!("unknown scenario {s:?} (profile or sitl)").into()),
        }
    }
}

/// The profile of the Monte Carlo: climb 100 -> 150 m, cruise 30 s, half turn, 60 s back.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The scenario.
    pub scenario: Scenario,
    /// What is dispersed.
    pub dispersion: DispersionSpec,
    /// Nominal trims (the autopilot's feed-forward), computed once for every run.
    pub trims: ProfileTrims,
    /// Simulation options (`record_every` is ignored by the true-state scenario, which keeps
    /// no time history).
    pub options: SimOptions,
    /// Success criteria.
    pub criteria: SuccessCriteria,
    /// Control laws ([`Laws::energy`] by default: total-energy control with envelope
    /// protection).
    pub laws: Laws,
    /// The mode that ends a run (`None`: fly on in the last mode until the end time).
    pub last_mode: Option<ProfileMode>,
    /// The nominal vehicle (the thesis MAV), built once.
    pub vehicle: Vehicle,
    /// The flight computer's configuration in the SITL scenario
    /// ([`crate::sitl::fcs_config_for`] the nominal vehicle: the flight computer does not
    /// know the run's dispersed aerodynamics).
    pub fcs: mav_fcs::FcsConfig,
}

impl Setup {
    /// The thesis MAV's trims at 100 m and `options`, the default dispersion, the true-state
    /// scenario.
    ///
    /// # Errors
    /// A failing trim.
    pub fn new(options: SimOptions) -> Result<Self, FlightError> {
        let ac = crate::flights::thesis_aircraft();
        let vehicle = mav_aero::thesis::thesis_mav();
        let fcs = crate::sitl::fcs_config_for(&ac)?;
        Ok(Self {
            scenario: Scenario::Profile,
            dispersion: DispersionSpec::default(),
            trims: crate::flights::profile_trims(&ac, 100.0)?,
            options,
            criteria: SuccessCriteria::default(),
            laws: Laws::energy_for(&vehicle)?,
            last_mode: Some(ProfileMode::Done),
            vehicle,
            fcs,
        })
    }

    /// Sets the control laws by name ([`laws_name`]): `energy`, `separate` or `thesis`.
    ///
    /// # Errors
    /// An unknown name, with the known ones.
    pub fn set_laws(&mut self, name: &str) -> Result<(), FlightError> {
        self.laws = Laws::named(name, &self.vehicle)?;
        Ok(())
    }

    /// The campaign's spec as one line of `key=value` pairs (numbers that read back to the
    /// same bits): what a results file's header records and what shards must share.
    #[must_use]
    pub fn spec_line(&self, runs: u64, seed: u64) -> String {
        let (o, d, c) = (&self.options, &self.dispersion, &self.criteria);
        let gains = |g: Option<PidGains>| {
            g.map_or("default".to_owned(), |g| {
                format!("{}/{}/{}", g.kp, g.ki, g.kd)
            })
        };
        let mut s = String::new();
        let _ = write!(
            s,
            "scenario={} runs={runs} seed={seed} physics_dt_s={} control_dt_s={} duration_s={} \
             max_wind_mps={} aero_spread={} inertia_spread={} turbulence_w20_mps={} \
             altitude_error_m={} cross_track_m={} settle_s={} laws={} airspeed_gains={} \
             last_mode={}",
            self.scenario.name(),
            o.physics_dt_s,
            o.control_dt_s,
            o.duration_s,
            d.max_wind_mps,
            d.aero_spread,
            d.inertia_spread,
            d.turbulence_w20_mps,
            c.altitude_error_m,
            c.cross_track_m,
            c.settle_s,
            laws_name(&self.laws),
            gains(self.laws.airspeed_gains),
            self.last_mode.map_or("none", mode_name),
        );
        s
    }

    /// Flies run `run` of a campaign whose first seed is `base_seed` (seed `base_seed + run`,
    /// wrapping).
    #[must_use]
    pub fn run(&self, base_seed: u64, run: u64) -> Outcome {
        let seed = base_seed.wrapping_add(run);
        let v = &self.vehicle;
        let d = Dispersion::draw(seed, v.mass.inertia(), &self.dispersion);
        let fail = |d: Dispersion, cause: FailureCause, phase: ProfileMode, e: String| Outcome {
            run,
            dispersion: d,
            completed: false,
            altitude_error_m: f64::NAN,
            bank_rad: f64::NAN,
            cross_track_m: f64::NAN,
            duration_s: 0.0,
            alpha_max_rad: f64::NAN,
            protected_s: 0.0,
            success: false,
            phase,
            cause: Some(cause),
            error: Some(e),
        };
        let setup_failed = |d, e: String| fail(d, FailureCause::Setup, ProfileMode::Climb, e);
        let i = v.mass.inertia();
        let mass = Inertia::new(
            i.ixx() * d.inertia[0],
            i.iyy() * d.inertia[1],
            i.izz() * d.inertia[2],
            i.ixz(),
        )
        .and_then(|inertia| MassProperties::new(v.mass.mass_kg(), inertia));
        let mass = match mass {
            Ok(m) => m,
            Err(e) => return setup_failed(d, e.to_string()),
        };
        let span = v.aero.geometry().span_m;
        let turbulence = match Dryden::new(
            DrydenParameters::low_altitude(100.0, self.dispersion.turbulence_w20_mps, 15.0, span),
            self.options.duration_s + 1.0,
            0.01,
            seed ^ 0xD12D_E700,
        ) {
            Ok(t) => t,
            Err(e) => return setup_failed(d, e.to_string()),
        };
        let w = Vec3::new(d.wind_ned[0], d.wind_ned[1], d.wind_ned[2]);
        let aero = match v
            .aero
            .spec()
            .scaled(&d.aero)
            .and_then(ComponentBuildUp::new)
        {
            Ok(a) => a,
            Err(e) => return setup_failed(d, e.to_string()),
        };
        let ac = Aircraft::new(
            aero,
            mass,
            Sum(ConstantWind { velocity_ned: w }, turbulence),
            ConstantDensity::SEA_LEVEL,
        );
        let mut start = self.trims.climb.state;
        start.position_ned = Vec3::new(0.0, 0.0, -100.0);
        let start = trimmed_in_wind(&start, w);
        let modes = combined_schedule(&self.trims, 150.0, 30.0, 60.0);
        let alpha_envelope = v.aero.spec().envelope.alpha_rad;
        let mut judge = Judge::new(self.criteria, alpha_envelope);
        let flown = match self.scenario {
            Scenario::Profile => {
                // No time history: the first and the last sample only.
                let options = SimOptions {
                    record_every: usize::MAX,
                    ..self.options
                };
                fly_observed(
                    &ac,
                    &start,
                    modes,
                    ProfileMode::Climb,
                    self.last_mode,
                    &options,
                    &self.laws,
                    |t: &ControlTick<'_, ProfileMode>| {
                        judge.observe(&Instant {
                            t_s: t.t_s,
                            mode: t.mode,
                            state: t.state,
                            references: t.references,
                            cross_track_m: t.cross_track_m,
                            alpha_rad: t.outputs.air.alpha_rad,
                            protected: t.protections.any_envelope(),
                        });
                    },
                )
            }
            Scenario::Sitl => {
                let sitl = crate::sitl::SitlOptions {
                    seed,
                    fcs: self.fcs,
                    ..Default::default()
                };
                crate::sitl::fly_sitl(
                    &ac,
                    &start,
                    modes,
                    ProfileMode::Climb,
                    self.last_mode,
                    &self.options,
                    &self.laws,
                    &sitl,
                )
                .map(|f| {
                    let fl = &f.flight;
                    for (k, s) in fl.recording.samples.iter().enumerate() {
                        judge.observe(&Instant {
                            t_s: s.t_s,
                            mode: fl.modes[k],
                            state: &s.state,
                            references: &fl.references[k],
                            cross_track_m: fl.cross_track_m[k],
                            alpha_rad: s.air.alpha_rad,
                            // one SITL sample per control period, as the recording's
                            protected: f
                                .samples
                                .get(k)
                                .is_some_and(|x| x.protections.any_envelope()),
                        });
                    }
                    f.flight.recording
                })
            }
        };
        let recording = match flown {
            Ok(r) => r,
            Err(e) => {
                let cause = if judge.stalled {
                    FailureCause::Stall
                } else {
                    match e.downcast_ref::<DynamicsError>() {
                        Some(DynamicsError::Implausible { .. }) => FailureCause::Limit,
                        _ => FailureCause::Departure,
                    }
                };
                let phase = if cause == FailureCause::Stall {
                    judge.stalled_in
                } else {
                    judge.mode
                };
                let mut o = fail(d, cause, phase, e.to_string());
                o.duration_s = judge.last_t_s;
                o.alpha_max_rad = judge.alpha_max_rad;
                o.protected_s = judge.protected_s;
                (o.altitude_error_m, o.bank_rad, o.cross_track_m) = judge.figures();
                return o;
            }
        };
        let completed = recording.stop == StopReason::ControlLaw;
        let (alt, bank, xt) = judge.figures();
        let c = self.criteria;
        let success = completed && alt < c.altitude_error_m && xt < c.cross_track_m;
        let cause = if success {
            None
        } else if judge.stalled {
            Some(FailureCause::Stall)
        } else if recording.stop == StopReason::GroundContact {
            Some(FailureCause::GroundContact)
        } else if !completed {
            Some(FailureCause::Unfinished)
        } else {
            Some(FailureCause::Tracking)
        };
        let phase = match cause {
            Some(FailureCause::Stall) => judge.stalled_in,
            Some(FailureCause::Tracking) => judge.exceeded_in.unwrap_or(judge.mode),
            _ => judge.mode,
        };
        Outcome {
            run,
            dispersion: d,
            completed,
            altitude_error_m: alt,
            bank_rad: bank,
            cross_track_m: xt,
            duration_s: recording.final_time_s,
            alpha_max_rad: judge.alpha_max_rad,
            protected_s: judge.protected_s,
            success,
            phase,
            cause,
            error: None,
        }
    }
}

/// What the judge sees at one control instant.
#[derive(Debug, Clone, Copy)]
struct Instant<'a> {
    t_s: f64,
    mode: ProfileMode,
    state: &'a State,
    references: &'a References,
    cross_track_m: f64,
    alpha_rad: f64,
    /// An envelope protection acted.
    protected: bool,
}

/// The cruise metrics of a run, taken at every control instant (the same code for the
/// true-state and the SITL scenarios).
#[derive(Debug, Clone, Copy)]
struct Judge {
    criteria: SuccessCriteria,
    alpha_envelope: [f64; 2],
    entered: (ProfileMode, f64),
    mode: ProfileMode,
    alt: f64,
    bank: f64,
    xt: f64,
    judged: usize,
    stalled: bool,
    /// The mode of the first stall.
    stalled_in: ProfileMode,
    /// The mode of the first excess over the criteria in a judged segment.
    exceeded_in: Option<ProfileMode>,
    last_t_s: f64,
    alpha_max_rad: f64,
    protected_s: f64,
}

impl Judge {
    fn new(criteria: SuccessCriteria, alpha_envelope: [f64; 2]) -> Self {
        Self {
            criteria,
            alpha_envelope,
            entered: (ProfileMode::Climb, 0.0),
            mode: ProfileMode::Climb,
            alt: 0.0,
            bank: 0.0,
            xt: 0.0,
            judged: 0,
            stalled: false,
            stalled_in: ProfileMode::Climb,
            exceeded_in: None,
            last_t_s: 0.0,
            alpha_max_rad: f64::NEG_INFINITY,
            protected_s: 0.0,
        }
    }

    #[inline]
    fn observe(&mut self, x: &Instant<'_>) {
        let Instant {
            t_s,
            mode,
            state,
            references,
            cross_track_m,
            alpha_rad,
            protected,
        } = *x;
        if mode != self.entered.0 {
            self.entered = (mode, t_s);
        }
        self.mode = mode;
        if protected {
            self.protected_s += t_s - self.last_t_s;
        }
        self.last_t_s = t_s;
        if alpha_rad > self.alpha_max_rad {
            self.alpha_max_rad = alpha_rad;
        }
        let [lo, hi] = self.alpha_envelope;
        if !self.stalled && !(lo..=hi).contains(&alpha_rad) {
            self.stalled = true;
            self.stalled_in = mode;
        }
        let cruise = matches!(mode, ProfileMode::Cruise | ProfileMode::Return);
        if cruise && t_s >= self.entered.1 + self.criteria.settle_s {
            self.judged += 1;
            self.alt = self
                .alt
                .max((state.altitude_m() - references.altitude_m).abs());
            self.bank = self.bank.max(state.euler().roll_rad.abs());
            if cross_track_m.is_finite() {
                self.xt = self.xt.max(cross_track_m.abs());
            }
            let c = &self.criteria;
            if self.exceeded_in.is_none()
                && (self.alt >= c.altitude_error_m || self.xt >= c.cross_track_m)
            {
                self.exceeded_in = Some(mode);
            }
        }
    }

    /// Altitude error, bank, cross-track (NaN if no cruise segment was judged).
    fn figures(&self) -> (f64, f64, f64) {
        if self.judged == 0 {
            (f64::NAN, f64::NAN, f64::NAN)
        } else {
            (self.alt, self.bank, self.xt)
        }
    }
}

/// Which runs of a campaign one machine flies: the runs `k ≡ index (mod count)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0-based.
    pub index: u64,
    /// The number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`.
    ///
    /// # Errors
    /// No shards, or an index not below the count.
    pub fn new(index: u64, count: u64) -> Result<Self, FlightError> {
        if count == 0 || index >= count {
            return Err(format!(
                "shard {index}/{count}: the index must be below the count (0/1 to {}/{})",
                count.max(1) - 1,
                count.max(1)
            )
            .into());
        }
        Ok(Self { index, count })
    }

    /// `K/M`.
    ///
    /// # Errors
    /// Not two whole numbers, or as [`Shard::new`].
    pub fn parse(s: &str) -> Result<Self, FlightError> {
        let bad = || format!("shard {s:?}: expected K/M with whole numbers, 0 <= K < M");
        let (k, m) = s.split_once('/').ok_or_else(bad)?;
        let k = k.trim().parse().map_err(|_| bad())?;
        let m = m.trim().parse().map_err(|_| bad())?;
        Self::new(k, m)
    }

    /// The runs of this shard among `runs`.
    pub fn runs(self, runs: u64) -> impl Iterator<Item = u64> {
        (self.index..runs).step_by(usize::try_from(self.count).unwrap_or(usize::MAX))
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The columns of a results file, after the header lines.
pub const RESULT_COLUMNS: [&str; 15 + N_COEFFICIENTS + 3] = names(
    &["run", "seed", "wind_n_mps", "wind_e_mps", "wind_d_mps"],
    &[
        "ixx_factor",
        "iyy_factor",
        "izz_factor",
        "completed",
        "success",
        "altitude_error_m",
        "bank_rad",
        "cross_track_m",
        "duration_s",
        "alpha_max_rad",
        "protected_s",
        "phase",
        "cause",
    ],
);

/// Writes a results file: two header lines (`# mav monte_carlo results format 1, mav <ver>`,
/// `# spec <spec line>`), the shard line (`# shard K/M`), then one CSV row per run (in the
/// order given) with the draw, the metrics (empty where not reached), the phase and the
/// cause. Numbers read back to the same bits, so [`merge_results`] of the shards of a
/// campaign is byte-identical to the unsharded file.
///
/// # Errors
/// The writer's.
pub fn write_results<W: std::io::Write>(
    spec_line: &str,
    shard: Shard,
    outcomes: &[Outcome],
    mut w: W,
) -> std::io::Result<()> {
    use crate::csv::{Cell, CsvWriter};
    write!(w, "{}", header_lines(spec_line, shard))?;
    let mut csv = CsvWriter::new(w, &RESULT_COLUMNS)?;
    let num = |v: f64| {
        if v.is_finite() {
            Cell::Number(v)
        } else {
            Cell::Empty
        }
    };
    let mut cells: Vec<Cell<'_>> = Vec::with_capacity(RESULT_COLUMNS.len());
    for o in outcomes {
        cells.clear();
        let d = &o.dispersion;
        cells.push(Cell::Unsigned(o.run));
        cells.push(Cell::Unsigned(d.seed));
        cells.extend(d.wind_ned.iter().map(|v| Cell::Number(*v)));
        cells.extend(d.aero.iter().map(|v| Cell::Number(*v)));
        cells.extend(d.inertia.iter().map(|v| Cell::Number(*v)));
        cells.push(Cell::Flag(o.completed));
        cells.push(Cell::Flag(o.success));
        cells.push(num(o.altitude_error_m));
        cells.push(num(o.bank_rad));
        cells.push(num(o.cross_track_m));
        cells.push(Cell::Number(o.duration_s));
        cells.push(num(o.alpha_max_rad));
        cells.push(Cell::Number(o.protected_s));
        cells.push(Cell::Text(mode_name(o.phase)));
        cells.push(o.cause.map_or(Cell::Empty, |c| Cell::Text(c.name())));
        csv.row(&cells)?;
    }
    csv.finish().map(drop)
}

fn header_lines(spec_line: &str, shard: Shard) -> String {
    format!(
        "# mav monte_carlo results format {RESULTS_FORMAT}, mav {}\n# spec {spec_line}\n# shard {shard}\n",
        env!("CARGO_PKG_VERSION")
    )
}

/// A results file read back.
#[derive(Debug, Clone)]
pub struct Results {
    /// The campaign's spec line ([`Setup::spec_line`]).
    pub spec_line: String,
    /// Which shard the file holds.
    pub shard: Shard,
    /// The runs, in file order.
    pub outcomes: Vec<Outcome>,
    /// The rows as written, in file order (what [`merge_results`] copies).
    rows: Vec<String>,
}

/// A line of a file for a message: quoted, control characters escaped, cut after 60
/// characters ("…").
fn shown(line: &str) -> String {
    let mut out = String::from("\"");
    for (n, c) in line.chars().enumerate() {
        if n == 60 {
            out.push('…');
            break;
        }
        out.extend(c.escape_debug());
    }
    out.push('"');
    out
}

/// Where two spec lines differ, for people: the first `key=value` that is not the same
/// ("its laws=separate, file 1's laws=energy").
fn spec_difference(a: &str, b: &str) -> String {
    let (mut x, mut y) = (a.split(' '), b.split(' '));
    loop {
        match (x.next(), y.next()) {
            (Some(p), Some(q)) if p == q => continue,
            (Some(p), Some(q)) => return format!("its {}, file 1's {}", shown(p), shown(q)),
            (Some(p), None) => return format!("its spec has {} more", shown(p)),
            (None, Some(q)) => return format!("file 1's spec has {} more", shown(q)),
            (None, None) => return "the spec lines differ in spacing".into(),
        }
    }
}

/// Reads a results file ([`write_results`]).
///
/// # Errors
/// A header of another format or version, a row of the wrong length or with a value that
/// does not parse (with its line number).
pub fn read_results(text: &str) -> Result<Results, FlightError> {
    let mut lines = text.lines().enumerate();
    let mut next = |what: &str| {
        lines
            .next()
            .ok_or_else(|| format!("results file ends before its {what}"))
    };
    let (_, first) = next("first line")?;
    let want = header_lines("", Shard::ALL);
    let want_first = want.lines().next().unwrap_or_default();
    if first != want_first {
        return Err(format!(
            "not a results file of this version: first line {}, expected {}",
            shown(first),
            shown(want_first)
        )
        .into());
    }
    let (_, spec) = next("spec line")?;
    let spec_line = spec
        .strip_prefix("# spec ")
        .ok_or_else(|| format!("second line {} is not '# spec ...'", shown(spec)))?
        .to_owned();
    let (_, shard) = next("shard line")?;
    let shard = Shard::parse(
        shard
            .strip_prefix("# shard ")
            .ok_or_else(|| format!("third line {} is not '# shard K/M'", shown(shard)))?,
    )?;
    let (_, columns) = next("column names")?;
    if columns != RESULT_COLUMNS.join(",") {
        return Err(format!("column names {columns:?} are not this version's").into());
    }
    let mut outcomes = Vec::new();
    let mut rows = Vec::new();
    for (n, line) in lines {
        let o = parse_row(line).map_err(|e| format!("line {}: {e}", n + 1))?;
        outcomes.push(o);
        rows.push(line.to_owned());
    }
    Ok(Results {
        spec_line,
        shard,
        outcomes,
        rows,
    })
}

fn parse_row(line: &str) -> Result<Outcome, String> {
    let cells: Vec<&str> = line.split(',').collect();
    if cells.len() != RESULT_COLUMNS.len() {
        return Err(format!(
            "{} cells, expected {}",
            cells.len(),
            RESULT_COLUMNS.len()
        ));
    }
    let mut it = cells.into_iter().zip(RESULT_COLUMNS);
    let mut cell = || it.next().unwrap_or(("", ""));
    let uint = |(s, name): (&str, &str)| {
        s.parse::<u64>()
            .map_err(|_| format!("{name} {s:?} is not a whole number"))
    };
    let num = |(s, name): (&str, &str)| {
        if s.is_empty() {
            Ok(f64::NAN)
        } else {
            s.parse::<f64>()
                .map_err(|_| format!("{name} {s:?} is not a number"))
        }
    };
    let flag = |(s, name): (&str, &str)| match s {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(format!("{name} {s:?} is not true or false")),
    };
    let run = uint(cell())?;
    let seed = uint(cell())?;
    let mut wind_ned = [0.0; 3];
    for w in &mut wind_ned {
        *w = num(cell())?;
    }
    let mut aero = [0.0; N_COEFFICIENTS];
    for a in &mut aero {
        *a = num(cell())?;
    }
    let mut inertia = [0.0; 3];
    for i in &mut inertia {
        *i = num(cell())?;
    }
    let completed = flag(cell())?;
    let success = flag(cell())?;
    let altitude_error_m = num(cell())?;
    let bank_rad = num(cell())?;
    let cross_track_m = num(cell())?;
    let duration_s = num(cell())?;
    let alpha_max_rad = num(cell())?;
    let protected_s = num(cell())?;
    let (p, _) = cell();
    let phase = mode_from_name(p).ok_or_else(|| format!("phase {p:?} is not a profile mode"))?;
    let (c, _) = cell();
    let cause = match c {
        "" => None,
        c => Some(FailureCause::from_name(c).ok_or_else(|| format!("cause {c:?} is not known"))?),
    };
    Ok(Outcome {
        run,
        dispersion: Dispersion {
            seed,
            wind_ned,
            aero,
            inertia,
        },
        completed,
        altitude_error_m,
        bank_rad,
        cross_track_m,
        duration_s,
        alpha_max_rad,
        protected_s,
        success,
        phase,
        cause,
        error: None,
    })
}

/// Merges the shard files of one campaign into the unsharded results file (byte for byte
/// what one machine would have written) and its outcomes.
///
/// # Errors
/// Files of different campaigns (spec lines that differ), of different shard counts, a shard
/// missing or given twice, a run missing or given twice, and [`read_results`]'s errors.
pub fn merge_results(files: &[&str]) -> Result<(String, Vec<Outcome>), FlightError> {
    let parsed: Vec<Results> = files
        .iter()
        .enumerate()
        .map(|(i, t)| read_results(t).map_err(|e| format!("file {}: {e}", i + 1)))
        .collect::<Result<_, _>>()?;
    let Some(first) = parsed.first() else {
        return Err("no results files to merge".into());
    };
    let count = first.shard.count;
    let mut seen = vec![false; usize::try_from(count).unwrap_or(usize::MAX).min(1 << 20)];
    if seen.len() as u64 != count {
        return Err(format!("{count} shards is more than merge accepts (1048576)").into());
    }
    for (i, r) in parsed.iter().enumerate() {
        if r.spec_line != first.spec_line {
            return Err(format!(
                "file {} is another campaign: {}",
                i + 1,
                spec_difference(&r.spec_line, &first.spec_line)
            )
            .into());
        }
        if r.shard.count != count {
            return Err(format!(
                "file {} is shard {} but file 1 is of {count} shards",
                i + 1,
                r.shard
            )
            .into());
        }
        let s = &mut seen[r.shard.index as usize];
        if *s {
            return Err(format!("shard {} is given twice", r.shard).into());
        }
        *s = true;
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(format!("shard {k}/{count} is missing").into());
    }
    let runs = spec_runs(&first.spec_line)?;
    let mut rows: Vec<(u64, &str, &Outcome)> =
        Vec::with_capacity(usize::try_from(runs).unwrap_or(0));
    for r in &parsed {
        for (o, row) in r.outcomes.iter().zip(&r.rows) {
            if o.run % count != r.shard.index {
                return Err(format!("run {} is not of shard {}", o.run, r.shard).into());
            }
            rows.push((o.run, row, o));
        }
    }
    rows.sort_by_key(|r| r.0);
    for (k, r) in rows.iter().enumerate() {
        if r.0 != k as u64 {
            return Err(if r.0 < k as u64 {
                format!("run {} is given twice", r.0)
            } else {
                format!("run {k} is missing")
            }
            .into());
        }
    }
    if rows.len() as u64 != runs {
        return Err(format!("{} runs in the files, the campaign has {runs}", rows.len()).into());
    }
    let mut text = header_lines(&first.spec_line, Shard::ALL);
    text.push_str(&RESULT_COLUMNS.join(","));
    text.push('\n');
    for (_, row, _) in &rows {
        text.push_str(row);
        text.push('\n');
    }
    Ok((text, rows.into_iter().map(|r| r.2.clone()).collect()))
}

/// The `runs=` of a spec line.
fn spec_runs(spec_line: &str) -> Result<u64, FlightError> {
    spec_line
        .split(' ')
        .find_map(|kv| kv.strip_prefix("runs="))
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| format!("spec {spec_line:?} has no runs=N").into())
}

/// How strongly a dispersed parameter goes with success.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensitivity {
    /// The parameter ([`PARAMETERS`]).
    pub parameter: &'static str,
    /// Point-biserial correlation of the parameter with success (1) / failure (0), in
    /// [-1, 1]: negative when larger values fail more often.
    pub correlation: f64,
}

/// The statistics of a campaign (the same from the runs in memory and from the merged file).
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Runs.
    pub runs: usize,
    /// Successful runs.
    pub successes: usize,
    /// Runs that completed every mode.
    pub completed: usize,
    /// Flight time of all runs, s.
    pub flown_s: f64,
    /// (min, median, p95, max) of the cruise altitude error (m), bank (deg) and cross-track
    /// (m), over the runs that reached a cruise segment.
    pub quantiles: [(f64, f64, f64, f64); 3],
    /// Failed runs by cause, with the runs per phase (climb, cruise, turn, return, done:
    /// where each went wrong, [`Outcome::phase`]).
    pub causes: Vec<(FailureCause, usize, [usize; 5])>,
    /// The dispersed parameters, most correlated with success first (by |correlation|);
    /// empty when every run succeeded or every run failed.
    pub sensitivity: Vec<Sensitivity>,
}

/// The statistics of a campaign's outcomes.
#[must_use]
pub fn summarize(outcomes: &[Outcome]) -> Summary {
    let col = |f: fn(&Outcome) -> f64| outcomes.iter().map(f).collect::<Vec<f64>>();
    let q = crate::report::quantiles;
    let quantiles = [
        q(&col(|o| o.altitude_error_m)),
        q(&col(|o| o.bank_rad.to_degrees())),
        q(&col(|o| o.cross_track_m)),
    ];
    let mut causes = Vec::new();
    for c in FailureCause::ALL {
        let mut phases = [0usize; 5];
        let mut n = 0;
        for o in outcomes.iter().filter(|o| o.cause == Some(c)) {
            n += 1;
            phases[o.phase as usize] += 1;
        }
        if n > 0 {
            causes.push((c, n, phases));
        }
    }
    Summary {
        runs: outcomes.len(),
        successes: outcomes.iter().filter(|o| o.success).count(),
        completed: outcomes.iter().filter(|o| o.completed).count(),
        flown_s: outcomes.iter().map(|o| o.duration_s).sum(),
        quantiles,
        causes,
        sensitivity: sensitivity(outcomes),
    }
}

/// Point-biserial correlations of every dispersed parameter with success, ranked.
fn sensitivity(outcomes: &[Outcome]) -> Vec<Sensitivity> {
    let n = outcomes.len() as f64;
    let ok = outcomes.iter().filter(|o| o.success).count() as f64;
    if ok == 0.0 || ok == n {
        return Vec::new();
    }
    let ys = ok / n;
    let sy = (ys * (1.0 - ys)).sqrt();
    let params: Vec<[f64; N_PARAMETERS]> =
        outcomes.iter().map(|o| o.dispersion.parameters()).collect();
    let mut out: Vec<Sensitivity> = (0..N_PARAMETERS)
        .map(|i| {
            let mean = params.iter().map(|p| p[i]).sum::<f64>() / n;
            let (mut sxx, mut sxy) = (0.0, 0.0);
            for (p, o) in params.iter().zip(outcomes) {
                let dx = p[i] - mean;
                sxx += dx * dx;
                sxy += dx * (f64::from(u8::from(o.success)) - ys);
            }
            let sx = (sxx / n).sqrt();
            let correlation = if sx > 0.0 { sxy / n / (sx * sy) } else { 0.0 };
            Sensitivity {
                parameter: PARAMETERS[i],
                correlation,
            }
        })
        .collect();
    // by |r|, ties in PARAMETERS order (the sort is stable)
    out.sort_by(|a, b| b.correlation.abs().total_cmp(&a.correlation.abs()));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_draw_is_seeded_and_in_range() {
        let v = mav_aero::thesis::thesis_mav();
        let i = v.mass.inertia();
        let spec = DispersionSpec::default();
        for seed in 0..200 {
            let a = Dispersion::draw(seed, i, &spec);
            assert_eq!(a, Dispersion::draw(seed, i, &spec));
            let s = a.wind_ned.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!(s <= spec.max_wind_mps + 1e-12);
            for k in a.aero.iter().chain(&a.inertia) {
                assert!((0.9..=1.1).contains(k), "{k}");
            }
            assert!(
                Inertia::new(
                    i.ixx() * a.inertia[0],
                    i.iyy() * a.inertia[1],
                    i.izz() * a.inertia[2],
                    i.ixz()
                )
                .is_ok()
            );
        }
    }

    #[test]
    fn analytic_shards_partition_the_runs() {
        let mut all: Vec<u64> = (0..3)
            .flat_map(|k| Shard::new(k, 3).unwrap().runs(10))
            .collect();
        all.sort_unstable();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
        assert_eq!(Shard::parse("2/5").unwrap(), Shard { index: 2, count: 5 });
    }

    #[test]
    fn bad_input_shards() {
        for s in ["3/3", "0/0", "a/2", "1", "-1/2"] {
            let e = Shard::parse(s).unwrap_err().to_string();
            assert!(e.contains("shard"), "{s}: {e}");
        }
        assert!(Shard::parse("3/3").unwrap_err().to_string().contains("3/3"));
    }

    /// The point-biserial correlation against a case worked by hand: parameter x = 0, 1, 2,
    /// 3 with success 1, 1, 0, 0: mean x 1.5, sd_x sqrt(1.25), p = 0.5, sd_y 0.5,
    /// cov = mean((x - 1.5)(y - 0.5)) = (-1.5 * 0.5 - 0.5 * 0.5 + 0.5 * -0.5 + 1.5 * -0.5) / 4
    /// = -0.5, r = -0.5 / (sqrt(1.25) * 0.5) = -0.894427191.
    #[test]
    fn analytic_sensitivity_worked_case() {
        let v = mav_aero::thesis::thesis_mav();
        let base = Dispersion::draw(0, v.mass.inertia(), &DispersionSpec::default());
        let outcomes: Vec<Outcome> = (0..4)
            .map(|k| {
                let mut d = base.clone();
                d.inertia[0] = k as f64;
                Outcome {
                    run: k,
                    dispersion: d,
                    completed: true,
                    altitude_error_m: 0.0,
                    bank_rad: 0.0,
                    cross_track_m: 0.0,
                    duration_s: 1.0,
                    alpha_max_rad: 0.2,
                    protected_s: 0.0,
                    success: k < 2,
                    phase: ProfileMode::Done,
                    cause: None,
                    error: None,
                }
            })
            .collect();
        let s = sensitivity(&outcomes);
        assert_eq!(s[0].parameter, "Ixx");
        assert!((s[0].correlation + 0.894_427_191).abs() < 1e-9, "{s:?}");
        // every other parameter is the same in every run: no correlation
        assert!(s[1..].iter().all(|x| x.correlation == 0.0));
    }
}
