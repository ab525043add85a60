//! Hover and the transition corridor: steady level flight at any airspeed from 0 (hover) to
//! cruise, on an attitude parametrisation that is regular at a pitch of 90 deg.
//!
//! ```text
//! unknowns  z = [T, theta, d_HT, d_VT, d_S, mu]
//! attitude  R_body->NED = Rz(psi) Rx(mu) Ry(theta)        (a quaternion product, no Euler angles)
//! velocity  V_NED = V [cos psi, sin psi, 0]               (level, along the heading)
//! rates     0
//! residual  r = [u', v', w', p', q', r']                  (thesis eqs 3.17-3.22 at rest)
//! Newton    J dz = -r (J by forward differences), z += s dz, s halved until |r| decreases
//! ```
//!
//! The iteration is the crate's one damped Newton solver (`newton.rs`), shared with
//! [`crate::trim`].
//!
//! `theta` is the pitch (about the body y axis, after the heading), `mu` a lateral tilt about
//! the horizontal axis along the flight direction. With `psi = 0`, the body axes are
//! `x = (cos theta, 0, -sin theta)` rotated by `mu` about north: in cruise `mu` is a bank about
//! the velocity, in hover a sideways tilt of the vertical body x axis. The gravity seen by the
//! body is `g [-sin theta cos mu, sin mu, cos theta cos mu]`: each of its three components has a
//! non-zero derivative with respect to `theta` or `mu` at every pitch, 90 deg included, so the
//! Jacobian stays regular through hover. (The 3-2-1 Euler angles of [`crate::trim`] lose the
//! bank's sideways tilt at 90 deg: it becomes a heading change, which gravity does not see.)
//! The velocity is built in NED and turned into body axes, so the sideslip is zero and
//! `alpha = theta` in level flight; at `V = 0` the air data have no angle and the tails and
//! stators see the fan's flow alone, `q_exit = T / (2 A)` (docs/vtol.md, "The duct flow at any
//! airspeed").
//!
//! At `theta = 90 deg`, `mu = 0` the body z axis (the belly) points along the heading `psi`:
//! pitching the nose down from there flies off along `psi`.

use mav_aero::{AeroModel, EnvelopeFlags, Surfaces};
use mav_dynamics::environment::{Atmosphere, Calm};
use mav_dynamics::frames::{Rot, Vec3};
use mav_dynamics::{Aircraft, Controls, State};
use nalgebra::{SVector, UnitQuaternion, Vector3};

use crate::newton::{self, LineSearch, NewtonOptions, NewtonReport, UNBOUNDED};
use crate::solver::{TrimError, TrimLimits, check_limits, check_solver};

/// Names of the unknowns of the hover and corridor trims, in order.
pub const TRANSITION_UNKNOWN_NAMES: [&str; 6] = [
    "thrust_n",
    "pitch_rad",
    "delta_ht_rad",
    "delta_vt_rad",
    "delta_s_rad",
    "lateral_tilt_rad",
];

/// Names of the residual equations of the hover and corridor trims, in order.
pub const TRANSITION_RESIDUAL_NAMES: [&str; 6] =
    ["u_dot", "v_dot", "w_dot", "p_dot", "q_dot", "r_dot"];

const THRUST: usize = 0;
const PITCH: usize = 1;
const DELTA_HT: usize = 2;
const DELTA_VT: usize = 3;
const DELTA_S: usize = 4;
const TILT: usize = 5;

type Z = SVector<f64, 6>;

/// Hover: zero airspeed, pitch 90 deg nose up, at an altitude and a heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hover {
    /// Altitude, m.
    pub altitude_m: f64,
    /// Heading, rad: the horizontal direction of the belly (body z) in hover, which is the
    /// direction the vehicle flies off in when it pitches its nose down.
    pub heading_rad: f64,
}

/// Steady level flight at an airspeed (0 for hover), an altitude and a heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyLevel {
    /// Airspeed, m/s (0 = hover; non-negative).
    pub airspeed_mps: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Heading, rad (the direction of flight; see [`Hover::heading_rad`] at 0 m/s).
    pub heading_rad: f64,
}

impl From<Hover> for SteadyLevel {
    fn from(h: Hover) -> Self {
        SteadyLevel {
            airspeed_mps: 0.0,
            altitude_m: h.altitude_m,
            heading_rad: h.heading_rad,
        }
    }
}

/// Options of the hover and corridor trims.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransitionOptions {
    /// Converged when the residual norm (accelerations, m/s^2 and rad/s^2) is below this.
    pub tolerance: f64,
    /// Most Newton iterations per point (1 to [`MAX_ITERATIONS`](crate::MAX_ITERATIONS)).
    pub max_iterations: usize,
    /// Control limits (the preset's by default: [`TrimLimits::default`]).
    pub limits: TrimLimits,
    /// Relative finite-difference step of the Jacobian.
    pub jacobian_step: f64,
    /// Refuse results whose aerodynamics lie outside the model's envelope. Off by default:
    /// the corridor below cruise speed is outside the CFD's alpha range by construction (the
    /// post-stall model of docs/vtol.md acts there); each point reports its flags.
    pub require_envelope: bool,
}

impl Default for TransitionOptions {
    fn default() -> Self {
        TransitionOptions {
            tolerance: 1e-11,
            max_iterations: 50,
            limits: TrimLimits::default(),
            jacobian_step: 1e-7,
            require_envelope: false,
        }
    }
}

/// How a hover or corridor trim went: the residuals in the order of
/// [`TRANSITION_RESIDUAL_NAMES`].
pub type TransitionReport = NewtonReport<6>;

/// A steady level state at any airspeed (hover included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyTrim {
    /// The condition asked for.
    pub condition: SteadyLevel,
    /// The state (at the origin's north and east, at the altitude).
    pub state: State,
    /// The controls.
    pub controls: Controls,
    /// Pitch: the angle of the body x axis above the horizon, rad (90 deg in hover).
    pub pitch_rad: f64,
    /// Angle of attack, rad (equal to the pitch in level flight; 0, undefined, at rest).
    pub alpha_rad: f64,
    /// The lateral tilt `mu` about the flight direction, rad.
    pub lateral_tilt_rad: f64,
    /// The duct-exit flow factor `n = V_exit / V`; `None` at rest or without a duct.
    pub duct_factor_n: Option<f64>,
    /// The exit dynamic pressure the tails and stators see, Pa (`None` without a duct).
    pub exit_dynamic_pressure_pa: Option<f64>,
    /// The aerodynamic inputs outside the model's envelope at this state.
    pub envelope: EnvelopeFlags,
    /// The solver's report.
    pub report: TransitionReport,
}

fn check_options(o: &TransitionOptions) -> Result<(), TrimError> {
    check_solver(o.tolerance, o.jacobian_step, o.max_iterations)?;
    check_limits(&o.limits)
}

fn check_condition(c: &SteadyLevel) -> Result<(), TrimError> {
    for (name, value) in [
        ("airspeed_mps", c.airspeed_mps),
        ("altitude_m", c.altitude_m),
        ("heading_rad", c.heading_rad),
    ] {
        if !value.is_finite() {
            return Err(TrimError::InvalidCondition { name, value });
        }
    }
    if c.airspeed_mps < 0.0 {
        return Err(TrimError::InvalidCondition {
            name: "airspeed_mps",
            value: c.airspeed_mps,
        });
    }
    Ok(())
}

/// The attitude `Rz(psi) Rx(mu) Ry(theta)` (body to NED) as a quaternion product.
fn attitude(
    heading: f64,
    tilt: f64,
    pitch: f64,
) -> Rot<mav_dynamics::frames::Body, mav_dynamics::frames::Ned> {
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), tilt)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch);
    Rot::from_quaternion(q)
}

/// What the second unknown is: the pitch at a given airspeed, or the airspeed at a given pitch.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Parameter {
    /// The airspeed is given (the condition's); `z[PITCH]` is the pitch.
    Airspeed,
    /// The pitch is given; `z[PITCH]` holds the airspeed.
    Pitch(f64),
}

fn pitch_and_speed(c: &SteadyLevel, z: &Z, by: Parameter) -> (f64, f64) {
    match by {
        Parameter::Airspeed => (z[PITCH], c.airspeed_mps),
        Parameter::Pitch(theta) => (theta, z[PITCH].max(0.0)),
    }
}

fn build(c: &SteadyLevel, z: &Z, by: Parameter) -> (State, Controls) {
    let (pitch, v) = pitch_and_speed(c, z, by);
    let att = attitude(c.heading_rad, z[TILT], pitch);
    let v_ned = Vec3::new(v * c.heading_rad.cos(), v * c.heading_rad.sin(), 0.0);
    let state = State {
        position_ned: Vec3::new(0.0, 0.0, -c.altitude_m),
        velocity_body: att.inverse() * v_ned,
        attitude: att,
        rates_body: Vec3::ZERO,
    };
    let controls = Controls {
        surfaces: Surfaces {
            delta_ht_rad: z[DELTA_HT],
            delta_vt_rad: z[DELTA_VT],
            delta_s_rad: z[DELTA_S],
        },
        thrust_n: z[THRUST],
    };
    (state, controls)
}

fn residual<A: AeroModel, E: Atmosphere>(
    ac: &Aircraft<A, Calm, E>,
    c: &SteadyLevel,
    z: &Z,
    by: Parameter,
) -> Result<Z, TrimError> {
    let (state, controls) = build(c, z, by);
    let out = ac.outputs(0.0, &state, &controls)?;
    Ok(Z::from_column_slice(&out.accelerations))
}

/// Where the line search keeps the unknowns: the attitude physical, from nose down to beyond
/// vertical (or the airspeed, at a given pitch, between 0 and 100 m/s), and less than a
/// quarter turn of lateral tilt; the controls free (their limits are checked on the result).
fn search_bounds(by: Parameter) -> [[f64; 2]; 6] {
    let mut b = [UNBOUNDED; 6];
    b[PITCH] = match by {
        Parameter::Airspeed => [-1.5, 3.0],
        Parameter::Pitch(_) => [0.0, 100.0],
    };
    b[TILT] = [-1.5, 1.5];
    b
}

/// Newton from `z`, without limits: the model's equilibrium.
fn solve<A: AeroModel, E: Atmosphere>(
    ac: &Aircraft<A, Calm, E>,
    c: &SteadyLevel,
    o: &TransitionOptions,
    z: Z,
    by: Parameter,
) -> Result<(Z, TransitionReport), TrimError> {
    let newton = NewtonOptions {
        tolerance: o.tolerance,
        max_iterations: o.max_iterations,
        jacobian_step: o.jacobian_step,
        line_search: LineSearch::HALVING,
    };
    newton::solve(
        z,
        &search_bounds(by),
        &TRANSITION_RESIDUAL_NAMES,
        &newton,
        |z| residual(ac, c, z, by),
    )
}

fn point<A: AeroModel, E: Atmosphere>(
    ac: &Aircraft<A, Calm, E>,
    c: &SteadyLevel,
    z: &Z,
    report: TransitionReport,
    by: Parameter,
) -> Result<SteadyTrim, TrimError> {
    let (state, controls) = build(c, z, by);
    let (pitch, airspeed_mps) = pitch_and_speed(c, z, by);
    let out = ac.outputs(0.0, &state, &controls)?;
    let duct = ac.aero().duct_flow_at(&out.aero_input(&controls, [0.0; 3]));
    Ok(SteadyTrim {
        condition: SteadyLevel { airspeed_mps, ..*c },
        state,
        controls,
        pitch_rad: pitch,
        alpha_rad: out.air.alpha_rad,
        lateral_tilt_rad: z[TILT],
        duct_factor_n: duct.and_then(|d| d.n()),
        exit_dynamic_pressure_pa: duct.map(|d| d.dynamic_pressure_pa),
        envelope: out.aero.envelope,
        report,
    })
}

/// The control furthest beyond its limit, measured in widths of its range (a zero-width range
/// counts as 1): `None` if every control is within its limits. In hover the preset's stators
/// (4.5 times their travel) and its thrust (1 % over 6 N) are both beyond; the stators are the
/// one reported.
fn worst_violation(z: &Z, l: &TrimLimits) -> Option<TrimError> {
    let mut worst: Option<(f64, TrimError)> = None;
    for (k, [lo, hi]) in [
        (THRUST, l.thrust_n),
        (DELTA_HT, l.delta_ht_rad),
        (DELTA_VT, l.delta_vt_rad),
        (DELTA_S, l.delta_s_rad),
    ] {
        let width = if hi > lo { hi - lo } else { 1.0 };
        let (excess, limit) = if z[k] > hi {
            (z[k] - hi, hi)
        } else if z[k] < lo {
            (lo - z[k], lo)
        } else {
            continue;
        };
        let relative = excess / width;
        if worst.as_ref().is_none_or(|(w, _)| relative > *w) {
            worst = Some((
                relative,
                TrimError::Infeasible {
                    control: TRANSITION_UNKNOWN_NAMES[k],
                    required: z[k],
                    limit,
                },
            ));
        }
    }
    worst.map(|(_, e)| e)
}

/// The outcome of one steady level trim: the equilibrium of the model with the controls
/// unlimited, and whether it respects the limits.
fn steady_unlimited<A: AeroModel, E: Atmosphere>(
    ac: &Aircraft<A, Calm, E>,
    c: &SteadyLevel,
    o: &TransitionOptions,
    z0: Z,
    by: Parameter,
) -> Result<(Z, SteadyTrim), TrimError> {
    let (z, report) = solve(ac, c, o, z0, by)?;
    let p = point(ac, c, &z, report, by)?;
    Ok((z, p))
}

fn within_limits(z: &Z, p: SteadyTrim, o: &TransitionOptions) -> Result<SteadyTrim, TrimError> {
    if let Some(e) = worst_violation(z, &o.limits) {
        return Err(e);
    }
    if o.require_envelope && !p.envelope.is_inside() {
        return Err(TrimError::OutsideEnvelope {
            inputs: p.envelope.names().collect::<Vec<_>>().join(", "),
            alpha_rad: p.alpha_rad,
            beta_rad: 0.0,
        });
    }
    Ok(p)
}

/// A start for hover: thrust `m g`, pitch 90 deg, the stators' hover deflection of a typical
/// fan (0.5 rad), nothing else.
fn hover_guess<A, E>(ac: &Aircraft<A, Calm, E>) -> Z
where
    A: AeroModel,
    E: Atmosphere,
{
    let w = ac.mass().mass_kg() * ac.gravity_mps2();
    Z::from_column_slice(&[w, core::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.5, 0.0])
}

/// Trims the aircraft (in still air) for hover: pitch 90 deg, zero airspeed.
///
/// The balance (thesis eqs 3.17-3.22 at rest, tails and stators in the fan's exit flow
/// `q_exit = T / (2 A)`): thrust against the weight and the duct surfaces' drag, the tails'
/// pitch and yaw moments zero, the stators' roll moment against the motor torque `k_Q T`.
///
/// # Errors
/// Invalid options or condition; [`TrimError::Infeasible`] when the hover needs a control
/// beyond its limit (the one furthest beyond, in widths of its range: on the preset the
/// stators, `delta_s_rad`, required 0.7913 rad against 0.174533); no convergence; a result
/// outside the envelope when [`TransitionOptions::require_envelope`] is set.
///
/// ```
/// use mav_aero::thesis::thesis_mav;
/// use mav_dynamics::Aircraft;
/// use mav_dynamics::environment::{Calm, ConstantDensity};
/// use mav_trim::{Hover, TransitionOptions, TrimError, TrimLimits, trim_hover};
///
/// let v = thesis_mav();
/// let ac = Aircraft::new(v.aero, v.mass, Calm, ConstantDensity::SEA_LEVEL);
/// let hover = Hover { altitude_m: 10.0, heading_rad: 0.0 };
/// let e = trim_hover(&ac, &hover, &TransitionOptions::default()).unwrap_err();
/// assert!(matches!(e, TrimError::Infeasible { control: "delta_s_rad", .. }));
///
/// let wide = TransitionOptions {
///     limits: TrimLimits { thrust_n: [0.0, 8.0], delta_s_rad: [-0.8, 0.8], ..TrimLimits::default() },
///     ..TransitionOptions::default()
/// };
/// let p = trim_hover(&ac, &hover, &wide).unwrap();
/// assert!((p.controls.surfaces.delta_s_rad - 0.7913).abs() < 1e-4);
/// ```
pub fn trim_hover<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, Calm, E>,
    hover: &Hover,
    options: &TransitionOptions,
) -> Result<SteadyTrim, TrimError> {
    check_options(options)?;
    let c = SteadyLevel::from(*hover);
    check_condition(&c)?;
    let (z, p) = steady_unlimited(
        aircraft,
        &c,
        options,
        hover_guess(aircraft),
        Parameter::Airspeed,
    )?;
    within_limits(&z, p, options)
}

/// Trims steady level flight at any airspeed, hover (0 m/s) included, from a start
/// (`None`: the hover start; a previous [`SteadyTrim`] for continuation).
///
/// # Errors
/// As [`trim_hover`].
pub fn trim_steady_level<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, Calm, E>,
    condition: &SteadyLevel,
    options: &TransitionOptions,
    start: Option<&SteadyTrim>,
) -> Result<SteadyTrim, TrimError> {
    check_options(options)?;
    check_condition(condition)?;
    let z0 = start.map_or_else(|| hover_guess(aircraft), unknowns);
    let (z, p) = steady_unlimited(aircraft, condition, options, z0, Parameter::Airspeed)?;
    within_limits(&z, p, options)
}

fn unknowns(p: &SteadyTrim) -> Z {
    let s = &p.controls.surfaces;
    Z::from_column_slice(&[
        p.controls.thrust_n,
        p.pitch_rad,
        s.delta_ht_rad,
        s.delta_vt_rad,
        s.delta_s_rad,
        p.lateral_tilt_rad,
    ])
}

/// One airspeed of the transition corridor.
#[derive(Debug, Clone, PartialEq)]
pub struct CorridorPoint {
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// The trim within the limits, or why there is none (the control beyond its limit, with
    /// the value it would need, or the solver's failure).
    pub trim: Result<SteadyTrim, TrimError>,
    /// The model's steady state with the controls unlimited, where the solver found one: what
    /// the vehicle would need (`trim`'s value where that is `Ok`).
    pub unlimited: Option<SteadyTrim>,
}

/// The transition corridor: level flight at a constant altitude and heading.
#[derive(Debug, Clone, PartialEq)]
pub struct Corridor {
    /// Altitude, m.
    pub altitude_m: f64,
    /// Heading, rad.
    pub heading_rad: f64,
    /// Airspeeds, m/s, in the order they are traced (each non-negative; at most
    /// [`MAX_CORRIDOR_POINTS`]).
    pub airspeeds_mps: Vec<f64>,
}

/// The most airspeeds a [`Corridor`] may trace.
pub const MAX_CORRIDOR_POINTS: usize = 10_000;

impl Corridor {
    /// `0 < V <= top` every `step` m/s: `step, 2 step, ...` up to `top` (floating sums
    /// avoided: the k-th speed is `k step`).
    ///
    /// # Errors
    /// A non-finite or non-positive step or top, or more than [`MAX_CORRIDOR_POINTS`] speeds.
    pub fn every(
        step_mps: f64,
        top_mps: f64,
        altitude_m: f64,
        heading_rad: f64,
    ) -> Result<Self, TrimError> {
        for (name, value) in [("step_mps", step_mps), ("top_mps", top_mps)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(TrimError::InvalidCondition { name, value });
            }
        }
        let n = (top_mps / step_mps + 1e-9).floor();
        if n > MAX_CORRIDOR_POINTS as f64 {
            return Err(TrimError::InvalidCondition {
                name: "top_mps / step_mps",
                value: n,
            });
        }
        let airspeeds_mps = (1..=n as usize).map(|k| k as f64 * step_mps).collect();
        Ok(Corridor {
            altitude_m,
            heading_rad,
            airspeeds_mps,
        })
    }
}

/// The pitch step of the corridor's trace, rad (0.5 deg).
pub const CORRIDOR_PITCH_STEP_RAD: f64 = 0.5 * core::f64::consts::PI / 180.0;

/// The lowest pitch the corridor's trace goes to, rad (-45 deg): the trace stops there if it
/// has not passed the top airspeed before. Bounds the trace to 271 steps.
pub const CORRIDOR_LOWEST_PITCH_RAD: f64 = -core::f64::consts::FRAC_PI_4;

/// One step of the pitch trace: its pitch, the unknowns (airspeed in `z[PITCH]`).
#[derive(Clone, Copy)]
struct TracePoint {
    pitch: f64,
    z: Z,
}

/// The steady level states from hover (90 deg) down in pitch, by continuation in the pitch:
/// each step starts Newton from the previous one, with the airspeed an unknown. Ends past
/// `top_mps` or at [`CORRIDOR_LOWEST_PITCH_RAD`]; a failure ends it with the error.
fn trace<A: AeroModel, E: Atmosphere>(
    ac: &Aircraft<A, Calm, E>,
    c: &SteadyLevel,
    top_mps: f64,
    o: &TransitionOptions,
) -> (Vec<TracePoint>, Option<TrimError>) {
    let mut z = hover_guess(ac);
    z[PITCH] = 0.0;
    let mut out = Vec::new();
    let steps = ((core::f64::consts::FRAC_PI_2 - CORRIDOR_LOWEST_PITCH_RAD)
        / CORRIDOR_PITCH_STEP_RAD)
        .round() as usize;
    for k in 0..=steps {
        let pitch = core::f64::consts::FRAC_PI_2 - k as f64 * CORRIDOR_PITCH_STEP_RAD;
        match solve(ac, c, o, z, Parameter::Pitch(pitch)) {
            Ok((zk, _)) => {
                z = zk;
                out.push(TracePoint { pitch, z });
                if z[PITCH] > top_mps {
                    return (out, None);
                }
            }
            Err(e) => return (out, Some(e)),
        }
    }
    (out, None)
}

/// On the trace's segment from `a` to `b` (pitches), the state where `f` is zero, `f` of
/// opposite signs at the two ends: bisection in the pitch (60 halvings or 1e-13 rad).
fn bisect_segment<A: AeroModel, E: Atmosphere>(
    ac: &Aircraft<A, Calm, E>,
    c: &SteadyLevel,
    o: &TransitionOptions,
    (a, b): (TracePoint, TracePoint),
    f: impl Fn(&Z) -> f64,
) -> Result<TracePoint, TrimError> {
    let (mut a, mut b) = (a, b);
    let fa = f(&a.z);
    for _ in 0..60 {
        if (a.pitch - b.pitch).abs() < 1e-13 {
            break;
        }
        let pitch = 0.5 * (a.pitch + b.pitch);
        let (z, _) = solve(ac, c, o, a.z, Parameter::Pitch(pitch))?;
        let m = TracePoint { pitch, z };
        if f(&z).signum() == fa.signum() {
            a = m;
        } else {
            b = m;
        }
    }
    Ok(a)
}

/// Traces the transition corridor from hover to cruise and gives its steady states at the
/// corridor's airspeeds, in the order met from hover (90 deg of pitch) to cruise.
///
/// The method: continuation in the **pitch**, not the airspeed. The level-flight airspeed is
/// not monotonic in the pitch where the wing stalls (on the preset it rises to 13.03 m/s at
/// about 30 deg, falls to 10.02 m/s at 22 deg, then rises again: docs/vtol.md), so a
/// continuation in the airspeed ends at the first fold; the pitch runs monotonically along
/// the whole branch. The trace steps the pitch down from 90 deg by
/// [`CORRIDOR_PITCH_STEP_RAD`], each Newton solve (unknowns thrust, airspeed, d_HT, d_VT, d_S,
/// lateral tilt) starting from the previous step's state, until the airspeed passes the
/// largest asked for. Each asked airspeed is then found on every segment of the trace that
/// crosses it (by bisection in the pitch, then a Newton solve at the airspeed itself), so an
/// airspeed in a fold's range gives several points, one per branch. Each point reports its
/// trim within the limits, or the control beyond its limit with the value it needs. Every
/// solve is bounded by [`TransitionOptions::max_iterations`], the trace by
/// [`CORRIDOR_LOWEST_PITCH_RAD`], the bisections by 60 halvings.
///
/// # Errors
/// Only for invalid options or corridor fields; a speed the trace failed to reach is a point
/// with the trace's error.
pub fn transition_corridor<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, Calm, E>,
    corridor: &Corridor,
    options: &TransitionOptions,
) -> Result<Vec<CorridorPoint>, TrimError> {
    check_options(options)?;
    if corridor.airspeeds_mps.len() > MAX_CORRIDOR_POINTS {
        return Err(TrimError::InvalidCondition {
            name: "airspeeds_mps.len()",
            value: corridor.airspeeds_mps.len() as f64,
        });
    }
    let condition = |v: f64| SteadyLevel {
        airspeed_mps: v,
        altitude_m: corridor.altitude_m,
        heading_rad: corridor.heading_rad,
    };
    for &v in &corridor.airspeeds_mps {
        check_condition(&condition(v))?;
    }
    let top = corridor.airspeeds_mps.iter().fold(0.0f64, |m, &v| m.max(v));
    let c0 = condition(0.0);
    let (tr, failure) = trace(aircraft, &c0, top, options);
    let mut points = Vec::new();
    let mut reached = vec![false; corridor.airspeeds_mps.len()];
    let speed = |z: &Z| z[PITCH];
    for seg in tr.windows(2) {
        let (a, b) = (seg[0], seg[1]);
        let (va, vb) = (speed(&a.z), speed(&b.z));
        // The asked speeds this segment crosses (the lower end excluded, so that a speed at a
        // trace point is found once), in the direction of travel.
        let mut here: Vec<(usize, f64)> = corridor
            .airspeeds_mps
            .iter()
            .copied()
            .enumerate()
            .filter(|&(_, v)| (v > va.min(vb) && v <= va.max(vb)) && v != va)
            .collect();
        if vb < va {
            here.reverse();
        }
        for (k, v) in here {
            reached[k] = true;
            let c = condition(v);
            let outcome = bisect_segment(aircraft, &c0, options, (a, b), |z| speed(z) - v)
                .and_then(|m| {
                    let mut z0 = m.z;
                    z0[PITCH] = m.pitch;
                    steady_unlimited(aircraft, &c, options, z0, Parameter::Airspeed)
                });
            points.push(match outcome {
                Ok((z, p)) => CorridorPoint {
                    airspeed_mps: v,
                    trim: within_limits(&z, p, options),
                    unlimited: Some(p),
                },
                Err(e) => CorridorPoint {
                    airspeed_mps: v,
                    trim: Err(e),
                    unlimited: None,
                },
            });
        }
    }
    // Speeds the trace never reached: its failure, or (a trace that ended at its lowest
    // pitch) no convergence.
    let unreached = failure.unwrap_or(TrimError::NotConverged {
        iterations: 0,
        residual: f64::INFINITY,
        tolerance: options.tolerance,
        worst: "u_dot",
        worst_value: f64::INFINITY,
    });
    for (k, &v) in corridor.airspeeds_mps.iter().enumerate() {
        if !reached[k] {
            points.push(CorridorPoint {
                airspeed_mps: v,
                trim: Err(unreached.clone()),
                unlimited: None,
            });
        }
    }
    Ok(points)
}

/// Where the corridor's stator need crosses a deflection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatorCrossing {
    /// Airspeed, m/s.
    pub airspeed_mps: f64,
    /// Pitch (= angle of attack), rad.
    pub pitch_rad: f64,
    /// Thrust there, N.
    pub thrust_n: f64,
}

/// Every point of the corridor (traced as [`transition_corridor`] does, from hover up to
/// `top_mps`) where the stator need `delta_S` equals `delta_s_rad`, in order from hover; by
/// bisection in the pitch to 1e-13 rad.
///
/// # Errors
/// Invalid options or numbers; the trace's failure before `top_mps`.
pub fn stator_limit_crossings<A: AeroModel, E: Atmosphere>(
    aircraft: &Aircraft<A, Calm, E>,
    altitude_m: f64,
    delta_s_rad: f64,
    top_mps: f64,
    options: &TransitionOptions,
) -> Result<Vec<StatorCrossing>, TrimError> {
    check_options(options)?;
    let c = SteadyLevel {
        airspeed_mps: 0.0,
        altitude_m,
        heading_rad: 0.0,
    };
    check_condition(&c)?;
    for (name, value) in [("delta_s_rad", delta_s_rad), ("top_mps", top_mps)] {
        if !value.is_finite() {
            return Err(TrimError::InvalidCondition { name, value });
        }
    }
    let (tr, failure) = trace(aircraft, &c, top_mps, options);
    if let Some(e) = failure {
        return Err(e);
    }
    let f = |z: &Z| z[DELTA_S] - delta_s_rad;
    let mut out = Vec::new();
    for seg in tr.windows(2) {
        if f(&seg[0].z).signum() != f(&seg[1].z).signum() {
            let m = bisect_segment(aircraft, &c, options, (seg[0], seg[1]), f)?;
            out.push(StatorCrossing {
                airspeed_mps: m.z[PITCH],
                pitch_rad: m.pitch,
                thrust_n: m.z[THRUST],
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The index constants name the unknowns they index.
    #[test]
    fn analytic_unknown_indices_match_the_names() {
        for (k, name) in [
            (THRUST, "thrust_n"),
            (PITCH, "pitch_rad"),
            (DELTA_HT, "delta_ht_rad"),
            (DELTA_VT, "delta_vt_rad"),
            (DELTA_S, "delta_s_rad"),
            (TILT, "lateral_tilt_rad"),
        ] {
            assert_eq!(TRANSITION_UNKNOWN_NAMES[k], name);
        }
    }

    /// The attitude's body x axis in NED: `(cos theta, 0, -sin theta)` turned by mu about
    /// north, then by psi about down; at 90 deg of pitch it is straight up whatever the heading,
    /// and the belly points along the heading.
    #[test]
    fn analytic_attitude_axes() {
        use mav_dynamics::frames::Body;
        for psi in [0.0, 0.7, -2.0] {
            let r = attitude(psi, 0.0, core::f64::consts::FRAC_PI_2);
            let x = r * Vec3::<Body>::new(1.0, 0.0, 0.0);
            let z = r * Vec3::<Body>::new(0.0, 0.0, 1.0);
            assert!((x.down() + 1.0).abs() < 1e-15, "{x:?}");
            assert!((z.north() - psi.cos()).abs() < 1e-15 && (z.east() - psi.sin()).abs() < 1e-15);
        }
        let (theta, mu) = (0.3f64, 0.2f64);
        let x = attitude(0.0, mu, theta) * Vec3::<Body>::new(1.0, 0.0, 0.0);
        // Ry(theta) x = (c, 0, -s); Rx(mu) (a, b, c) = (a, b cos mu - c sin mu, b sin mu + c cos mu).
        let want = [theta.cos(), theta.sin() * mu.sin(), -theta.sin() * mu.cos()];
        for (got, want) in [x.north(), x.east(), x.down()].into_iter().zip(want) {
            assert!((got - want).abs() < 1e-15);
        }
    }
}
