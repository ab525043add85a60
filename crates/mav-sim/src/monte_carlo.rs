//! Monte Carlo of the combined profile (beyond the thesis): random constant wind, light
//! Dryden turbulence, ±10 % on the aerodynamic coefficients and the inertias, seeded; the
//! `monte_carlo` example runs it in parallel.
//!
//! ```text
//! run k, seed s_k = base + k (mav_dynamics::rng::Rng, SplitMix64):
//!   wind:        direction uniform on the sphere, speed uniform in [0, 5] m/s (NED, any
//!                direction: up- and downdrafts included)
//!   turbulence:  Dryden, MIL-F-8785C low altitude at 100 m, W20 = 7.72 m/s (15 kt, light),
//!                V = 15 m/s, the vehicle's span; its own seed
//!   aerodynamics: each coefficient curve of the aero spec scaled by an independent factor
//!                uniform in [0.9, 1.1] (14 factors, COEFFICIENTS): wing-body C_L, C_D, C_m,
//!                C_y, C_l, C_n; each tail's lift, drag and own moment; stator drag and roll.
//!                A polynomial's coefficients or a table's values are multiplied
//!                (`AeroSpec::scaled`); the motor torque k_Q T is not an aerodynamic coefficient
//!                and stays
//!   inertias:    Ixx, Iyy, Izz each scaled by a factor in [0.9, 1.1]; a draw that breaks the
//!                triangle inequality (Izz <= Ixx + Iyy is tight on the thesis MAV) is drawn
//!                again
//! ```
//! The autopilot is not told the dispersion: it flies the nominal trims (feed-forward) with the
//! beyond-thesis laws ([`Laws::beyond_thesis`]). A run succeeds when it completes every mode
//! and, in the cruise segments (10 s after entering them), keeps |h − h_ref| < 3 m and the
//! cross-track distance < 20 m ([`SuccessCriteria`]).

use mav_aero::{ComponentBuildUp, Inertia, MassProperties};
use mav_dynamics::Aircraft;
use mav_dynamics::environment::{ConstantDensity, ConstantWind, Dryden, DrydenParameters, Sum};
use mav_dynamics::frames::Vec3;
use mav_dynamics::rng::Rng;
use mav_dynamics::simulation::{SimOptions, StopReason};

use mav_trim::trimmed_in_wind;

use crate::flights::{
    FlightError, Laws, ProfileMode, ProfileTrims, combined_schedule, fly_with, thesis_aircraft,
};

/// The dispersed aerodynamic coefficient curves, in the order of [`Dispersion::aero`]: every
/// coefficient curve of the spec ([`mav_aero::perturbation::COEFFICIENT_CURVES`]).
pub const COEFFICIENTS: [&str; N_COEFFICIENTS] = mav_aero::perturbation::COEFFICIENT_CURVES;

/// Number of dispersed coefficient curves.
pub const N_COEFFICIENTS: usize = mav_aero::perturbation::N_COEFFICIENT_CURVES;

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

/// The largest constant wind speed of the draw, m/s.
pub const MAX_WIND_MPS: f64 = 5.0;
/// Half-width of the relative dispersion of coefficients and inertias.
pub const SPREAD: f64 = 0.10;
/// Wind speed at 20 ft for light turbulence, m/s (MIL-F-8785C: 15 kt).
pub const LIGHT_W20_MPS: f64 = 7.72;

impl Dispersion {
    /// The draw for `seed` (same seed, same draw) on a vehicle with these nominal inertias.
    #[must_use]
    pub fn draw(seed: u64, nominal: &Inertia) -> Self {
        let mut r = Rng::seed(seed);
        // Uniform direction (normalised Gaussian vector), speed uniform in [0, MAX].
        let d = [r.normal(), r.normal(), r.normal()];
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-12);
        let speed = r.uniform_in(0.0, MAX_WIND_MPS);
        let wind_ned = [speed * d[0] / n, speed * d[1] / n, speed * d[2] / n];
        let mut f = || r.uniform_in(1.0 - SPREAD, 1.0 + SPREAD);
        let aero = core::array::from_fn(|_| f());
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

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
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
    /// Met the criteria.
    pub success: bool,
    /// The error, if the run failed to simulate (a diverging state).
    pub error: Option<String>,
}

/// The profile of the Monte Carlo: climb 100 -> 150 m, cruise 30 s, half turn, 60 s back.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Nominal trims (the autopilot's feed-forward).
    pub trims: ProfileTrims,
    /// Simulation options (the example uses a 5 ms physics step; see the docs).
    pub options: SimOptions,
    /// Success criteria.
    pub criteria: SuccessCriteria,
    /// Control laws ([`Laws::beyond_thesis`] by default).
    pub laws: Laws,
}

impl Setup {
    /// The thesis MAV's trims at 100 m and `options`.
    ///
    /// # Errors
    /// A failing trim.
    pub fn new(options: SimOptions) -> Result<Self, FlightError> {
        let ac = thesis_aircraft();
        Ok(Self {
            trims: crate::flights::profile_trims(&ac, 100.0)?,
            options,
            criteria: SuccessCriteria::default(),
            laws: Laws::beyond_thesis(),
        })
    }

    /// Flies run `seed`.
    #[must_use]
    pub fn run(&self, seed: u64) -> Outcome {
        let v = mav_aero::thesis::thesis_mav();
        let d = Dispersion::draw(seed, v.mass.inertia());
        let fail = |d: Dispersion, e: String| Outcome {
            dispersion: d,
            completed: false,
            altitude_error_m: f64::NAN,
            bank_rad: f64::NAN,
            cross_track_m: f64::NAN,
            duration_s: 0.0,
            success: false,
            error: Some(e),
        };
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
            Err(e) => return fail(d, e.to_string()),
        };
        let span = v.aero.geometry().span_m;
        let turbulence = match Dryden::new(
            DrydenParameters::low_altitude(100.0, LIGHT_W20_MPS, 15.0, span),
            self.options.duration_s + 1.0,
            0.01,
            seed ^ 0xD12D_E700,
        ) {
            Ok(t) => t,
            Err(e) => return fail(d, e.to_string()),
        };
        let w = Vec3::new(d.wind_ned[0], d.wind_ned[1], d.wind_ned[2]);
        let aero = match v
            .aero
            .spec()
            .scaled(&d.aero)
            .and_then(ComponentBuildUp::new)
        {
            Ok(a) => a,
            Err(e) => return fail(d, e.to_string()),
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
        let flight = match fly_with(
            &ac,
            &start,
            combined_schedule(&self.trims, 150.0, 30.0, 60.0),
            ProfileMode::Climb,
            Some(ProfileMode::Done),
            &self.options,
            &self.laws,
        ) {
            Ok(f) => f,
            Err(e) => return fail(d, e.to_string()),
        };
        let rec = &flight.recording;
        let completed = rec.stop == StopReason::ControlLaw;
        let c = self.criteria;
        let (mut alt, mut bank, mut xt) = (0.0f64, 0.0f64, 0.0f64);
        let mut judged = 0usize;
        let mut entered = (ProfileMode::Climb, 0.0);
        for (k, s) in rec.samples.iter().enumerate() {
            let m = flight.modes[k];
            if m != entered.0 {
                entered = (m, s.t_s);
            }
            let cruise = matches!(m, ProfileMode::Cruise | ProfileMode::Return);
            if cruise && s.t_s >= entered.1 + c.settle_s {
                judged += 1;
                alt = alt.max((s.state.altitude_m() - flight.references[k].altitude_m).abs());
                bank = bank.max(s.state.euler().roll_rad.abs());
                if flight.cross_track_m[k].is_finite() {
                    xt = xt.max(flight.cross_track_m[k].abs());
                }
            }
        }
        if judged == 0 {
            // Never reached a cruise segment: no cruise figures.
            (alt, bank, xt) = (f64::NAN, f64::NAN, f64::NAN);
        }
        Outcome {
            dispersion: d,
            completed,
            altitude_error_m: alt,
            bank_rad: bank,
            cross_track_m: xt,
            duration_s: rec.final_time_s,
            success: completed && alt < c.altitude_error_m && xt < c.cross_track_m,
            error: None,
        }
    }
}

/// Writes one CSV row per run ([`crate::csv`]): seed, wind, whether it completed and
/// succeeded, and its cruise metrics.
///
/// # Errors
/// The writer's.
pub fn write_outcomes_csv<W: std::io::Write>(outcomes: &[Outcome], w: W) -> std::io::Result<()> {
    use crate::csv::{Cell, CsvWriter};
    let mut csv = CsvWriter::new(
        w,
        &[
            "seed",
            "wind_n_mps",
            "wind_e_mps",
            "wind_d_mps",
            "completed",
            "success",
            "altitude_error_m",
            "bank_rad",
            "cross_track_m",
            "duration_s",
        ],
    )?;
    for o in outcomes {
        let w = o.dispersion.wind_ned;
        csv.row(&[
            Cell::Unsigned(o.dispersion.seed),
            w[0].into(),
            w[1].into(),
            w[2].into(),
            Cell::Flag(o.completed),
            Cell::Flag(o.success),
            o.altitude_error_m.into(),
            o.bank_rad.into(),
            o.cross_track_m.into(),
            o.duration_s.into(),
        ])?;
    }
    csv.finish().map(drop)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_draw_is_seeded_and_in_range() {
        let v = mav_aero::thesis::thesis_mav();
        let i = v.mass.inertia();
        for seed in 0..200 {
            let a = Dispersion::draw(seed, i);
            assert_eq!(a, Dispersion::draw(seed, i));
            let s = a.wind_ned.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!(s <= MAX_WIND_MPS + 1e-12);
            for k in a.aero.iter().chain(&a.inertia) {
                assert!((1.0 - SPREAD..=1.0 + SPREAD).contains(k), "{k}");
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
}
