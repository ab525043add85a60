//! The general trim: Newton's method with a backtracking line search on the full nonlinear
//! 6-DOF model (thesis eqs 3.23-3.28 = eqs 3.17-3.22 with every derivative zero).
//!
//! ```text
//! unknowns  z = [T, alpha, beta, d_HT, d_VT, d_S, phi, theta]
//! state     V_body = V [ca cb, sb, sa cb] (+ wind),  attitude (phi, theta, psi = 0),
//!           rates  = psi_dot [-sin theta, sin phi cos theta, cos phi cos theta]   (steady turn)
//! residual  r = [u', v', w', p', q', r', v_down + climb_rate, lateral constraint]
//! Newton    J dz = -r (J by forward differences), z += s dz, s halved until |r| decreases
//! ```
//!
//! The iteration is the crate's one damped Newton solver (`newton.rs`), shared with the hover
//! and corridor trims.

use mav_aero::{AeroModel, Surfaces};
use mav_dynamics::environment::Atmosphere;
use mav_dynamics::frames::{Euler321, Rot, Vec3};
use mav_dynamics::{Aircraft, Controls, DynamicsError, State};
use nalgebra::SVector;

use mav_dynamics::environment::Calm;

use crate::newton::{self, LineSearch, NewtonOptions, NewtonReport, UNBOUNDED};

/// Names of the unknowns, in order.
pub const UNKNOWN_NAMES: [&str; 8] = [
    "thrust_n",
    "alpha_rad",
    "beta_rad",
    "delta_ht_rad",
    "delta_vt_rad",
    "delta_s_rad",
    "bank_rad",
    "pitch_rad",
];

// Indices of the unknowns in `z` (the order of `UNKNOWN_NAMES` and
// `TrimOptions::initial_guess`).
const THRUST: usize = 0;
const ALPHA: usize = 1;
const BETA: usize = 2;
const DELTA_HT: usize = 3;
const DELTA_VT: usize = 4;
const DELTA_S: usize = 5;
const BANK: usize = 6;
const PITCH: usize = 7;

/// Where the line search keeps the unknowns: the angles (alpha, beta, bank, pitch) within
/// +-1.5 rad, to stay physical; the controls free (their limits are checked on the result).
const SEARCH_BOUNDS: [[f64; 2]; 8] = {
    let mut b = [UNBOUNDED; 8];
    b[ALPHA] = [-1.5, 1.5];
    b[BETA] = [-1.5, 1.5];
    b[BANK] = [-1.5, 1.5];
    b[PITCH] = [-1.5, 1.5];
    b
};

/// Names of the residual equations, in order.
pub const RESIDUAL_NAMES: [&str; 8] = [
    "u_dot",
    "v_dot",
    "w_dot",
    "p_dot",
    "q_dot",
    "r_dot",
    "climb_rate",
    "lateral_constraint",
];

/// The flight condition to trim for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimCondition {
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Climb rate (up positive), m/s.
    pub climb_rate_mps: f64,
    /// Turn rate (right positive), rad/s.
    pub turn_rate_radps: f64,
}

impl TrimCondition {
    /// Straight and level flight.
    ///
    /// ```
    /// use mav_trim::{Level, TrimCondition};
    /// let c = TrimCondition::level(Level { airspeed_mps: 15.0, altitude_m: 100.0 });
    /// assert_eq!((c.climb_rate_mps, c.turn_rate_radps), (0.0, 0.0));
    /// ```
    pub fn level(level: Level) -> Self {
        let Level {
            airspeed_mps,
            altitude_m,
        } = level;
        TrimCondition {
            airspeed_mps,
            altitude_m,
            climb_rate_mps: 0.0,
            turn_rate_radps: 0.0,
        }
    }
    /// A straight climb at a climb rate.
    pub fn climb(climb: Climb) -> Self {
        let Climb {
            airspeed_mps,
            altitude_m,
            climb_rate_mps,
        } = climb;
        TrimCondition {
            climb_rate_mps,
            ..Self::level(Level {
                airspeed_mps,
                altitude_m,
            })
        }
    }
    /// A level turn at a turn rate.
    pub fn turn(turn: Turn) -> Self {
        let Turn {
            airspeed_mps,
            altitude_m,
            turn_rate_radps,
        } = turn;
        TrimCondition {
            turn_rate_radps,
            ..Self::level(Level {
                airspeed_mps,
                altitude_m,
            })
        }
    }
    /// A straight climb given by its flight-path angle gamma (climb rate `V sin gamma`).
    pub fn with_flight_path(path: FlightPath) -> Self {
        let FlightPath {
            airspeed_mps,
            altitude_m,
            flight_path_rad,
        } = path;
        Self::climb(Climb {
            airspeed_mps,
            altitude_m,
            climb_rate_mps: airspeed_mps * flight_path_rad.sin(),
        })
    }
}

/// Straight and level flight, each quantity named: [`TrimCondition::level`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Altitude, m.
    pub altitude_m: f64,
}

/// A straight climb, each quantity named: [`TrimCondition::climb`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Climb {
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Climb rate (up positive), m/s.
    pub climb_rate_mps: f64,
}

/// A level turn, each quantity named: [`TrimCondition::turn`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turn {
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Turn rate (right positive), rad/s.
    pub turn_rate_radps: f64,
}

/// A straight climb by its flight-path angle, each quantity named:
/// [`TrimCondition::with_flight_path`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightPath {
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Flight-path angle gamma (up positive), rad.
    pub flight_path_rad: f64,
}

/// The eighth equation that closes the lateral problem.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum LateralConstraint {
    /// Zero sideslip (a coordinated turn).
    #[default]
    ZeroSideslip,
    /// A given bank angle, rad (the thesis fixed 0.3 rad for its turn, eq 3.47).
    Bank(f64),
}

/// Limits of the controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimLimits {
    /// Thrust range, N.
    pub thrust_n: [f64; 2],
    /// Horizontal-tail range, rad.
    pub delta_ht_rad: [f64; 2],
    /// Vertical-tail range, rad.
    pub delta_vt_rad: [f64; 2],
    /// Stator range, rad.
    pub delta_s_rad: [f64; 2],
}

impl Default for TrimLimits {
    /// The thesis MAV: the CFD range of the surfaces (App. A, +-20 deg tails, 0-10 deg stators)
    /// and 0-6 N of thrust (assumed; the motor cannot hover the real MAV, thesis ch.6).
    fn default() -> Self {
        TrimLimits {
            thrust_n: [0.0, 6.0],
            delta_ht_rad: [-0.349066, 0.349066],
            delta_vt_rad: [-0.349066, 0.349066],
            delta_s_rad: [0.0, 0.174533],
        }
    }
}

/// Options of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimOptions {
    /// Converged when the residual norm is below this (positive and finite).
    pub tolerance: f64,
    /// Most Newton iterations (1 to [`MAX_ITERATIONS`]).
    pub max_iterations: usize,
    /// Control limits.
    pub limits: TrimLimits,
    /// The closing lateral equation.
    pub lateral: LateralConstraint,
    /// Initial guess `[T, alpha, beta, d_HT, d_VT, d_S, phi, theta]`.
    pub initial_guess: [f64; 8],
    /// Relative finite-difference step of the Jacobian (positive and finite).
    pub jacobian_step: f64,
    /// Refuse results whose aerodynamics lie outside the model's envelope.
    pub require_envelope: bool,
}

impl Default for TrimOptions {
    fn default() -> Self {
        TrimOptions {
            tolerance: 1e-10,
            max_iterations: 50,
            limits: TrimLimits::default(),
            lateral: LateralConstraint::ZeroSideslip,
            initial_guess: [2.0, 0.15, 0.0, -0.05, 0.0, 0.09, 0.0, 0.15],
            jacobian_step: 1e-7,
            require_envelope: true,
        }
    }
}

/// How a trim went: the residuals in the order of [`RESIDUAL_NAMES`].
pub type TrimReport = NewtonReport<8>;

/// A trimmed flight condition: a state that `mav-dynamics` starts from directly, its
/// controls, and the report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimPoint {
    /// The condition asked for.
    pub condition: TrimCondition,
    /// The state (at the origin, heading north).
    pub state: State,
    /// The controls.
    pub controls: Controls,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Sideslip, rad.
    pub beta_rad: f64,
    /// Bank, rad.
    pub bank_rad: f64,
    /// Pitch, rad.
    pub pitch_rad: f64,
    /// The duct-exit flow factor `n = V_exit / V` of the trimmed state, as the aerodynamic
    /// model computes it ([`AeroModel::duct_flow_at`]; for the thesis law, eq 3.14,
    /// `n = cos(alpha) + sqrt(T / (rho A)) / V`); the tails and stators see `n^2` times the
    /// free-stream dynamic pressure. `None` for a model without a duct.
    pub duct_factor_n: Option<f64>,
    /// The solver's report.
    pub report: TrimReport,
}

/// The largest `max_iterations` a solver accepts ([`TrimOptions`], [`FixedPointOptions`](crate::FixedPointOptions)):
/// 10 000, far beyond what a converging Newton (a handful) or the thesis's fixed point (tens)
/// needs, and a bound on the work and on the fixed point's thrust history.
pub const MAX_ITERATIONS: usize = 10_000;

/// Names of the initial-guess entries, in the order of [`UNKNOWN_NAMES`].
const INITIAL_GUESS_NAMES: [&str; 8] = [
    "initial_guess.thrust_n",
    "initial_guess.alpha_rad",
    "initial_guess.beta_rad",
    "initial_guess.delta_ht_rad",
    "initial_guess.delta_vt_rad",
    "initial_guess.delta_s_rad",
    "initial_guess.bank_rad",
    "initial_guess.pitch_rad",
];

/// Why a trim failed. Every variant carries the numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrimError {
    /// The condition itself is not meaningful.
    #[error("invalid condition: {name} = {value}")]
    InvalidCondition {
        /// Which field.
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// An option of the solver that is not meaningful (a NaN or non-positive tolerance or
    /// Jacobian step, an iteration bound outside `1..=MAX_ITERATIONS`, a non-finite initial
    /// guess or bank).
    #[error("invalid option: {name} = {value:?}")]
    InvalidOption {
        /// Which option.
        name: &'static str,
        /// The value (an iteration count as a float).
        value: f64,
    },
    /// Control limits that are not a range.
    #[error("{control} limits [{min:?}, {max:?}]: {reason}")]
    BadLimits {
        /// Which control.
        control: &'static str,
        /// The lower limit.
        min: f64,
        /// The upper limit.
        max: f64,
        /// What is wrong: "min exceeds max" or "a limit is NaN".
        reason: &'static str,
    },
    /// Newton did not converge.
    #[error(
        "trim did not converge in {iterations} iterations: residual {residual} > tolerance {tolerance} (worst: {worst} = {worst_value})"
    )]
    NotConverged {
        /// Iterations taken.
        iterations: usize,
        /// Final residual norm.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
        /// The worst equation.
        worst: &'static str,
        /// Its residual.
        worst_value: f64,
    },
    /// The trim exists only with a control beyond its limit.
    #[error("infeasible: {control} would have to be {required}, beyond its limit {limit}")]
    Infeasible {
        /// Which control.
        control: &'static str,
        /// The value the trim needs.
        required: f64,
        /// The limit it exceeds.
        limit: f64,
    },
    /// The Jacobian is singular.
    #[error("singular Jacobian at iteration {iteration}")]
    SingularJacobian {
        /// Iteration.
        iteration: usize,
    },
    /// The trim lies outside the aerodynamic model's envelope.
    #[error(
        "trim outside the aerodynamic envelope ({inputs}): alpha = {alpha_rad}, beta = {beta_rad}"
    )]
    OutsideEnvelope {
        /// Names of the inputs outside.
        inputs: String,
        /// Angle of attack, rad.
        alpha_rad: f64,
        /// Sideslip, rad.
        beta_rad: f64,
    },
    /// A crosswind at least as fast as the horizontal airspeed: no heading holds the course.
    #[error(
        "crosswind {crosswind_mps} m/s is not below the horizontal airspeed \
         {horizontal_airspeed_mps} m/s: no heading holds the course"
    )]
    CrosswindTooStrong {
        /// The wind across the course, m/s (positive from the left).
        crosswind_mps: f64,
        /// The trim's horizontal airspeed, m/s.
        horizontal_airspeed_mps: f64,
    },
    /// A headwind at least as fast as the crabbed airspeed along the course: the ground
    /// track would run backwards.
    #[error(
        "headwind {headwind_mps} m/s is not below the airspeed along the course \
         {airspeed_along_course_mps} m/s: the ground track would run backwards"
    )]
    HeadwindTooStrong {
        /// The wind against the course, m/s.
        headwind_mps: f64,
        /// The crabbed airspeed's component along the course, m/s.
        airspeed_along_course_mps: f64,
    },
    /// The model failed to evaluate.
    #[error("model: {0}")]
    Model(#[from] DynamicsError),
}

type Z = SVector<f64, 8>;

/// An iteration bound in `1..=MAX_ITERATIONS`.
/// The Newton solver's options: a positive finite tolerance and Jacobian step, a bounded
/// iteration count (the general trim and the hover and corridor trims alike).
pub(crate) fn check_solver(
    tolerance: f64,
    jacobian_step: f64,
    max_iterations: usize,
) -> Result<(), TrimError> {
    for (name, value) in [("tolerance", tolerance), ("jacobian_step", jacobian_step)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(TrimError::InvalidOption { name, value });
        }
    }
    check_iterations(max_iterations)
}

pub(crate) fn check_iterations(max_iterations: usize) -> Result<(), TrimError> {
    if (1..=MAX_ITERATIONS).contains(&max_iterations) {
        Ok(())
    } else {
        Err(TrimError::InvalidOption {
            name: "max_iterations",
            value: max_iterations as f64,
        })
    }
}

/// The options make sense: positive finite tolerance and Jacobian step, a bounded iteration
/// count, a finite initial guess and bank, limits that are ranges.
fn check_options(o: &TrimOptions) -> Result<(), TrimError> {
    check_solver(o.tolerance, o.jacobian_step, o.max_iterations)?;
    for (name, value) in INITIAL_GUESS_NAMES.into_iter().zip(o.initial_guess) {
        if !value.is_finite() {
            return Err(TrimError::InvalidOption { name, value });
        }
    }
    if let LateralConstraint::Bank(phi) = o.lateral {
        if !phi.is_finite() {
            return Err(TrimError::InvalidOption {
                name: "lateral bank_rad",
                value: phi,
            });
        }
    }
    check_limits(&o.limits)
}

/// Limits that are ranges: no NaN, min not above max.
pub(crate) fn check_limits(l: &TrimLimits) -> Result<(), TrimError> {
    for (k, [min, max]) in [
        (THRUST, l.thrust_n),
        (DELTA_HT, l.delta_ht_rad),
        (DELTA_VT, l.delta_vt_rad),
        (DELTA_S, l.delta_s_rad),
    ] {
        let reason = if min.is_nan() || max.is_nan() {
            "a limit is NaN"
        } else if min > max {
            "min exceeds max"
        } else {
            continue;
        };
        return Err(TrimError::BadLimits {
            control: UNKNOWN_NAMES[k],
            min,
            max,
            reason,
        });
    }
    Ok(())
}

fn build(c: &TrimCondition, z: &Z) -> (State, Controls) {
    let (t, a, b) = (z[THRUST], z[ALPHA], z[BETA]);
    let (dht, dvt, ds) = (z[DELTA_HT], z[DELTA_VT], z[DELTA_S]);
    let (phi, theta) = (z[BANK], z[PITCH]);
    let v = c.airspeed_mps;
    let w = c.turn_rate_radps;
    let state = State {
        position_ned: Vec3::new(0.0, 0.0, -c.altitude_m),
        velocity_body: Vec3::new(v * a.cos() * b.cos(), v * b.sin(), v * a.sin() * b.cos()),
        attitude: Rot::from_euler(Euler321 {
            roll_rad: phi,
            pitch_rad: theta,
            yaw_rad: 0.0,
        }),
        rates_body: Vec3::new(
            -w * theta.sin(),
            w * phi.sin() * theta.cos(),
            w * phi.cos() * theta.cos(),
        ),
    };
    let controls = Controls {
        surfaces: Surfaces {
            delta_ht_rad: dht,
            delta_vt_rad: dvt,
            delta_s_rad: ds,
        },
        thrust_n: t,
    };
    (state, controls)
}

fn residual<A: AeroModel, E: Atmosphere>(
    ac: &Aircraft<A, Calm, E>,
    c: &TrimCondition,
    lateral: LateralConstraint,
    z: &Z,
) -> Result<Z, TrimError> {
    let (state, controls) = build(c, z);
    let out = ac.outputs(0.0, &state, &controls)?;
    let [u_dot, v_dot, w_dot, p_dot, q_dot, r_dot] = out.accelerations;
    let v_down = state.velocity_ned().down();
    let closing = match lateral {
        LateralConstraint::ZeroSideslip => z[BETA],
        LateralConstraint::Bank(phi) => z[BANK] - phi,
    };
    // In the order of RESIDUAL_NAMES.
    Ok(Z::from_column_slice(&[
        u_dot,
        v_dot,
        w_dot,
        p_dot,
        q_dot,
        r_dot,
        v_down + c.climb_rate_mps,
        closing,
    ]))
}

/// Trims the aircraft (in still air) for a condition.
///
/// # Errors
/// Invalid options ([`TrimError::InvalidOption`], [`TrimError::BadLimits`]), an invalid
/// condition, no convergence (with iterations and residual), a control beyond its limit, a
/// singular Jacobian, a result outside the aerodynamic envelope.
pub fn trim<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, Calm, E>,
    condition: &TrimCondition,
    options: &TrimOptions,
) -> Result<TrimPoint, TrimError> {
    check_options(options)?;
    for (name, value) in [
        ("airspeed_mps", condition.airspeed_mps),
        ("altitude_m", condition.altitude_m),
        ("climb_rate_mps", condition.climb_rate_mps),
        ("turn_rate_radps", condition.turn_rate_radps),
    ] {
        if !value.is_finite() {
            return Err(TrimError::InvalidCondition { name, value });
        }
    }
    if condition.airspeed_mps <= 0.0 {
        return Err(TrimError::InvalidCondition {
            name: "airspeed_mps",
            value: condition.airspeed_mps,
        });
    }
    if condition.climb_rate_mps.abs() >= condition.airspeed_mps {
        return Err(TrimError::InvalidCondition {
            name: "climb_rate_mps",
            value: condition.climb_rate_mps,
        });
    }
    let lateral = options.lateral;
    let mut z = Z::from_column_slice(&options.initial_guess);
    // Start from the kinematics: theta = alpha + gamma.
    z[PITCH] = z[ALPHA] + (condition.climb_rate_mps / condition.airspeed_mps).asin();
    if let LateralConstraint::Bank(phi) = lateral {
        z[BANK] = phi;
    } else {
        z[BANK] = (condition.turn_rate_radps * condition.airspeed_mps
            / mav_dynamics::THESIS_GRAVITY_MPS2)
            .atan();
    }
    let newton = NewtonOptions {
        tolerance: options.tolerance,
        max_iterations: options.max_iterations,
        jacobian_step: options.jacobian_step,
        line_search: LineSearch::HALVING,
    };
    let (z, report) = newton::solve(z, &SEARCH_BOUNDS, &RESIDUAL_NAMES, &newton, |z| {
        residual(aircraft, condition, lateral, z)
    })?;
    let l = &options.limits;
    for (k, range) in [
        (THRUST, l.thrust_n),
        (DELTA_HT, l.delta_ht_rad),
        (DELTA_VT, l.delta_vt_rad),
        (DELTA_S, l.delta_s_rad),
    ] {
        if z[k] < range[0] {
            return Err(TrimError::Infeasible {
                control: UNKNOWN_NAMES[k],
                required: z[k],
                limit: range[0],
            });
        }
        if z[k] > range[1] {
            return Err(TrimError::Infeasible {
                control: UNKNOWN_NAMES[k],
                required: z[k],
                limit: range[1],
            });
        }
    }
    let (state, controls) = build(condition, &z);
    let out = aircraft.outputs(0.0, &state, &controls)?;
    if options.require_envelope && !out.aero.envelope.is_inside() {
        return Err(TrimError::OutsideEnvelope {
            inputs: out.aero.envelope.names().collect::<Vec<_>>().join(", "),
            alpha_rad: z[ALPHA],
            beta_rad: z[BETA],
        });
    }
    // The aerodynamic model's own duct law at the trimmed air data (still air: the rates
    // relative to the air are the body rates).
    let w = state.rates_body;
    let duct = aircraft
        .aero()
        .duct_flow_at(&out.aero_input(&controls, [w.x(), w.y(), w.z()]));
    Ok(TrimPoint {
        condition: *condition,
        state,
        controls,
        alpha_rad: z[ALPHA],
        beta_rad: z[BETA],
        bank_rad: z[BANK],
        pitch_rad: z[PITCH],
        duct_factor_n: duct.and_then(|d| d.n()),
        report,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The index constants name the unknowns they index.
    #[test]
    fn analytic_unknown_indices_match_the_names() {
        for (k, name) in [
            (THRUST, "thrust_n"),
            (ALPHA, "alpha_rad"),
            (BETA, "beta_rad"),
            (DELTA_HT, "delta_ht_rad"),
            (DELTA_VT, "delta_vt_rad"),
            (DELTA_S, "delta_s_rad"),
            (BANK, "bank_rad"),
            (PITCH, "pitch_rad"),
        ] {
            assert_eq!(UNKNOWN_NAMES[k], name);
        }
    }
}
