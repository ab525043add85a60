//! Numerical linearisation of a nonlinear 6-DOF model of `mav-dynamics` about an operating
//! point (usually a `mav-trim` trim point), to the full state space and to the decoupled
//! longitudinal and lateral-directional models of eqs 4.37 / 4.38.
//!
//! ```text
//! minimal state (12)  x = [u, v, w, p, q, r, phi, theta, psi, north, east, h]
//!                     (body velocity, body rates, 3-2-1 Euler angles, NED position, h = -down;
//!                      the quaternion of the 13-state model is redundant and replaced by
//!                      the Euler angles)
//! inputs (4)          u = [thrust, delta_HT, delta_VT, delta_S]
//! f(x, u)             u', v', w', p', q', r' of the 13-state model, then
//!                     phi'   = p + (q sin phi + r cos phi) tan theta
//!                     theta' = q cos phi - r sin phi
//!                     psi'   = (q sin phi + r cos phi) / cos theta
//!                     [north', east', -h'] = C_nb [u, v, w]
//! Jacobian            A_ij = (f_i(x + h_j e_j) - f_i(x - h_j e_j)) / (2 h_j)    (same for B)
//! step rule           h_j = k max(|x_j|, s),  k = eps^(1/3) = 6.06e-6 (= (sqrt eps)^(2/3)),
//!                     s = 1 (m/s, rad, rad/s, m, N); h_j is then rounded so that x_j + h_j
//!                     is exact. Truncation O(h^2 f''') and rounding O(eps |f| / h) balance
//!                     at k ~ eps^(1/3): about 1e-10 relative for this model.
//! ```
//! Attitude-error state of [`linearize_rotation`] / [`linearize_hover`] (any attitude, hover
//! at 90 deg of pitch included; labels in [`rotation`]):
//! ```text
//! state (12)          x = [u, v, w, p, q, r, rot_x, rot_y, rot_z, north, east, h]
//! attitude            R = R0 Exp(delta), delta = [rot_x, rot_y, rot_z] (rad), a rotation
//!                     vector in the body axes of the operating point R0 (fixed)
//! kinematics          omega = 2 vec(conj(q) (x) q') / |q|^2   (the model's own q')
//!                     delta' = J_r^-1(delta) omega
//!                            = omega + delta x omega / 2 + c delta x (delta x omega),
//!                     c = 1/|delta|^2 - (1 + cos|delta|) / (2 |delta| sin|delta|)   (-> 1/12)
//! linearised at x0    d delta' = d omega - omega0 x d delta / 2   (omega0 = 0 in hover and
//!                     straight flight: d delta' = d omega exactly)
//! ```
//! (The chart is fixed at R0, so the linear model is time-invariant, like the Euler one; a
//! chart turning with the reference rate would read `delta' = omega - omega0 - omega0 x
//! delta` instead. Both agree where omega0 = 0.) At rest (`|v| <= h`) the velocity columns
//! are `2 D(h) - D(2h)` of the central differences `D`: the steps cross zero airspeed,
//! where the wing-body forces (homogeneous of degree 2 in the velocity, with flow angles
//! that jump by pi) give `D(h)` an `O(h)` error that this cancels exactly.
//!
//! Decoupled models (same state order and labels as [`crate::models`]):
//! ```text
//! longitudinal  x = [u, w, q, theta (, h)], input delta_HT: rows/columns of the full A, B
//! lateral       x = [beta, p, r, phi, psi], inputs [delta_VT, delta_S], with v = V beta
//!               (exact at beta_e = 0, V the reference airspeed): A' = T^-1 A T, B' = T^-1 B,
//!               T = diag(V, 1, 1, 1, 1)
//! ```
//! The decoupled models drop every coupling (the motor torque `k_Q T` into roll, `delta_S`
//! drag into `u'`, the thrust column). Their kinematic rows are exact, not the thesis's
//! approximations: `h' = sin(Theta_e) u - cos(Theta_e) w + V theta` at level flight
//! (the thesis: `V theta - w`), `phi' = p + tan(Theta_e) r`, `psi' = r / cos(Theta_e)` (the
//! thesis: `p` and `r`). [`crate::models::longitudinal_derivatives`] and
//! [`crate::models::lateral_derivatives`] read named derivatives back from them; that
//! read-back assumes straight flight (zero body rates at the operating point): in a turn the
//! `w x v` and gyroscopic terms also enter the velocity and rate columns. The full 12-state
//! system is exact in any case.

use mav_aero::AeroModel;
use mav_dynamics::environment::{Atmosphere, WindField};
use mav_dynamics::frames::{Body, Euler321, Ned, Rot, Vec3};
use mav_dynamics::{Aircraft, Controls, State, StateVector, System};
use mav_trim::{SteadyTrim, TrimPoint};
use nalgebra::{DMatrix, Vector3};

use crate::derivatives::ReferenceCondition;
use crate::derivatives::{Axes, LateralDerivatives, LongitudinalDerivatives};
use crate::error::{LinearError, Result, finite, positive};
use crate::models::{self, LongitudinalOptions};
use crate::state_space::StateSpace;

/// Index constants of the minimal (12-element) state and the 4 inputs of the full model.
pub mod full {
    /// `u` (m/s), body-x velocity.
    pub const U: usize = 0;
    /// `v` (m/s), body-y velocity.
    pub const V: usize = 1;
    /// `w` (m/s), body-z velocity.
    pub const W: usize = 2;
    /// `p` (rad/s), roll rate.
    pub const P: usize = 3;
    /// `q` (rad/s), pitch rate.
    pub const Q: usize = 4;
    /// `r` (rad/s), yaw rate.
    pub const R: usize = 5;
    /// `phi` (rad), bank.
    pub const PHI: usize = 6;
    /// `theta` (rad), pitch attitude.
    pub const THETA: usize = 7;
    /// `psi` (rad), heading.
    pub const PSI: usize = 8;
    /// North position (m).
    pub const NORTH: usize = 9;
    /// East position (m).
    pub const EAST: usize = 10;
    /// Altitude `h = -down` (m).
    pub const H: usize = 11;
    /// Number of states.
    pub const N_STATES: usize = 12;
    /// Input index of the thrust (N).
    pub const THRUST: usize = 0;
    /// Input index of `delta_HT` (rad).
    pub const DELTA_HT: usize = 1;
    /// Input index of `delta_VT` (rad).
    pub const DELTA_VT: usize = 2;
    /// Input index of `delta_S` (rad).
    pub const DELTA_S: usize = 3;
    /// Number of inputs.
    pub const N_INPUTS: usize = 4;
    /// State labels, in index order.
    pub const STATES: [&str; N_STATES] = [
        "u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "h",
    ];
    /// Input labels, in index order.
    pub const INPUTS: [&str; N_INPUTS] = ["thrust", "delta_ht", "delta_vt", "delta_s"];
}

/// Options of [`linearize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearizeOptions {
    /// `k` of the step rule `h_j = k max(|x_j|, min_scale)` (default `eps^(1/3)`).
    pub step_factor: f64,
    /// `s` of the step rule: the magnitude below which the step is absolute (default 1).
    pub min_scale: f64,
    /// Time at which the model is evaluated (s; matters only for time-varying winds).
    pub time_s: f64,
}

impl Default for LinearizeOptions {
    fn default() -> Self {
        LinearizeOptions {
            step_factor: f64::EPSILON.cbrt(),
            min_scale: 1.0,
            time_s: 0.0,
        }
    }
}

/// A numerical linearisation: the full 12-state model and the reference condition of the
/// decoupled models.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// `x' = A x + B u`, `y = x` on the states and inputs of [`full`] (labelled).
    pub system: StateSpace,
    /// The operating point as a reference condition (`U_e`, `W_e` = body velocities,
    /// `Theta_e` = pitch, `V` = airspeed; `I_xz` from the aircraft in [`linearize_trim`],
    /// 0 in [`linearize`]).
    pub reference: ReferenceCondition,
    /// `f(x0, u0)`: the minimal-state derivative at the operating point, in the order of
    /// [`full::STATES`]. It is not zero at a trim: at a trim of `mav-trim` (still air,
    /// heading north) it holds
    ///
    /// ```text
    /// u' v' w' p' q' r' phi' theta'   0, to the trim's tolerance
    /// psi'                            the turn rate (0 in straight flight)
    /// north', east'                   the ground velocity, of magnitude V cos(gamma); east' is 0
    ///                                 in straight flight, -V sin(alpha) sin(phi) in a banked
    ///                                 turn (beta = 0: the velocity is off the heading)
    /// h'                              the climb rate
    /// ```
    ///
    /// Only the first eight entries measure how well the point is trimmed.
    pub residual: [f64; full::N_STATES],
    /// Model evaluations used (`2 (12 + 4) + 1`; 6 more at rest, where the velocity columns
    /// take two steps: module docs).
    pub evaluations: usize,
}

fn controls_of(u: &[f64; full::N_INPUTS]) -> Controls {
    Controls {
        surfaces: mav_aero::Surfaces {
            delta_ht_rad: u[full::DELTA_HT],
            delta_vt_rad: u[full::DELTA_VT],
            delta_s_rad: u[full::DELTA_S],
        },
        thrust_n: u[full::THRUST],
    }
}

/// The attitude coordinates of the minimal state (its entries 6, 7, 8): how they set the
/// model's quaternion, and how the model's derivative reads back as their rates. The rest of
/// the minimal state (velocities, rates, position) and the whole finite-difference machinery
/// are the same for every chart: the 3-2-1 Euler angles of [`linearize`] ([`EulerChart`])
/// and the rotation vector of [`linearize_rotation`] ([`RotationChart`]).
trait Chart {
    /// What [`Chart::rates`] needs of a point besides its states (sines and cosines), found
    /// once per point.
    type Cache: Copy;
    /// The attitude of the coordinates `a`, and the cache.
    fn attitude(&self, a: [f64; 3]) -> Result<(Rot<Body, Ned>, Self::Cache)>;
    /// The rates of the coordinates at the minimal state `x` (its coordinates `x[6..9]`),
    /// from the model state `model` and its derivative `dx`.
    fn rates(
        &self,
        x: &[f64; full::N_STATES],
        cache: &Self::Cache,
        model: &StateVector,
        dx: &StateVector,
    ) -> [f64; 3];
}

/// The 3-2-1 Euler angles `phi, theta, psi` (module docs), singular at `|theta| = pi/2`.
#[derive(Clone, Copy)]
struct EulerChart;

/// The sines and cosines of `phi` and `theta`: `[sin phi, cos phi, sin theta, cos theta]`.
type EulerTrig = [f64; 4];

impl Chart for EulerChart {
    type Cache = EulerTrig;

    fn attitude(&self, a: [f64; 3]) -> Result<(Rot<Body, Ned>, EulerTrig)> {
        let (sin_phi, cos_phi) = a[0].sin_cos();
        let (sin_theta, cos_theta) = a[1].sin_cos();
        if cos_theta.abs() < 1e-6 {
            return Err(LinearError::InvalidParameter {
                name: "theta",
                value: a[1],
                reason: "Euler angles are singular at |theta| = pi/2",
            });
        }
        let attitude = Rot::from_euler(Euler321 {
            roll_rad: a[0],
            pitch_rad: a[1],
            yaw_rad: a[2],
        });
        Ok((attitude, [sin_phi, cos_phi, sin_theta, cos_theta]))
    }

    fn rates(
        &self,
        x: &[f64; full::N_STATES],
        trig: &EulerTrig,
        _model: &StateVector,
        _dx: &StateVector,
    ) -> [f64; 3] {
        let [sf, cf, st, ct] = *trig;
        let (p, q, r) = (x[full::P], x[full::Q], x[full::R]);
        let qr = q * sf + r * cf;
        [p + qr * st / ct, q * cf - r * sf, qr / ct]
    }
}

/// The rotation vector `delta` about a fixed reference attitude `R0`: `R = R0 Exp(delta)`
/// (module docs), regular for `|delta| < pi` at any `R0`.
#[derive(Clone, Copy)]
struct RotationChart {
    reference: Rot<Body, Ned>,
}

impl Chart for RotationChart {
    type Cache = ();

    fn attitude(&self, a: [f64; 3]) -> Result<(Rot<Body, Ned>, ())> {
        let angle = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if angle >= MAX_ROTATION_RAD {
            return Err(LinearError::InvalidParameter {
                name: "|delta| (rotation vector)",
                value: angle,
                reason: "the rotation-vector chart is singular at |delta| = pi",
            });
        }
        // Exp(delta) = [cos(|delta|/2), sin(|delta|/2) delta/|delta|]
        let (s, c) = (0.5 * angle).sin_cos();
        let k = if angle > 0.0 { s / angle } else { 0.5 };
        let exp = Rot::<Body, Body>::from_wxyz(c, k * a[0], k * a[1], k * a[2]);
        Ok((self.reference * exp, ()))
    }

    fn rates(
        &self,
        x: &[f64; full::N_STATES],
        _cache: &(),
        model: &StateVector,
        dx: &StateVector,
    ) -> [f64; 3] {
        let k = State::ATTITUDE;
        let omega = body_rate(
            [model[k], model[k + 1], model[k + 2], model[k + 3]],
            [dx[k], dx[k + 1], dx[k + 2], dx[k + 3]],
        );
        let d = Vector3::new(x[rotation::ROT_X], x[rotation::ROT_Y], x[rotation::ROT_Z]);
        let rates = right_jacobian_inverse(&d, &Vector3::from(omega));
        [rates.x, rates.y, rates.z]
    }
}

/// The rotation vector's angle beyond which [`RotationChart`] refuses a point (rad): its
/// kinematics (the inverse right Jacobian) are singular at pi.
const MAX_ROTATION_RAD: f64 = 3.0;

/// The body rate of a quaternion derivative: `omega = 2 vec(conj(q) (x) q') / |q|^2`, the
/// inverse of the model's `q' = q (x) [0, omega] / 2` (`q` scalar first).
fn body_rate(q: [f64; 4], dq: [f64; 4]) -> [f64; 3] {
    let (w, v) = (q[0], Vector3::new(q[1], q[2], q[3]));
    let (dw, dv) = (dq[0], Vector3::new(dq[1], dq[2], dq[3]));
    let n2 = w * w + v.norm_squared();
    let s = if n2 > 0.0 { 2.0 / n2 } else { 2.0 };
    let omega = (dv * w - v * dw - v.cross(&dv)) * s;
    [omega.x, omega.y, omega.z]
}

/// `delta' = J_r^-1(delta) omega = omega + delta x omega / 2 + c delta x (delta x omega)`,
/// `c = 1/theta^2 - (1 + cos theta) / (2 theta sin theta)`, `theta = |delta|` (the rate of the
/// rotation vector of `R = R0 Exp(delta)` with `R0` fixed and `R' = R [omega]x`). For
/// `theta < 1e-2`, `c = 1/12 + theta^2/720 + theta^4/30240` (the series; its next term is
/// below 1e-14 of `c` there).
fn right_jacobian_inverse(d: &Vector3<f64>, omega: &Vector3<f64>) -> Vector3<f64> {
    let t2 = d.norm_squared();
    let c = if t2 < 1e-4 {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let t = t2.sqrt();
        1.0 / t2 - (1.0 + t.cos()) / (2.0 * t * t.sin())
    };
    let dxw = d.cross(omega);
    omega + dxw * 0.5 + d.cross(&dxw) * c
}

/// A minimal state with its 13-element model state and what its chart's kinematics need.
#[derive(Clone, Copy)]
struct Point<K: Copy> {
    x: [f64; full::N_STATES],
    model: StateVector,
    cache: K,
}

impl<K: Copy> Point<K> {
    /// Builds the point from scratch (the chart's attitude, its cache).
    fn new<C: Chart<Cache = K>>(chart: &C, x: [f64; full::N_STATES]) -> Result<Self> {
        let (attitude, cache) = chart.attitude([x[6], x[7], x[8]])?;
        let state = State {
            position_ned: Vec3::new(x[full::NORTH], x[full::EAST], -x[full::H]),
            velocity_body: Vec3::new(x[full::U], x[full::V], x[full::W]),
            attitude,
            rates_body: Vec3::new(x[full::P], x[full::Q], x[full::R]),
        };
        Ok(Self {
            x,
            model: state.to_vector(),
            cache,
        })
    }

    /// The point with state `j` set to `value`. A velocity, rate or position moves one
    /// element of the model state (the same numbers [`Point::new`] would give); an attitude
    /// coordinate rebuilds the attitude.
    fn with<C: Chart<Cache = K>>(&self, chart: &C, j: usize, value: f64) -> Result<Self> {
        let mut x = self.x;
        x[j] = value;
        let k = match j {
            full::U | full::V | full::W => State::VELOCITY + j - full::U,
            full::P | full::Q | full::R => State::RATES + j - full::P,
            full::NORTH | full::EAST => State::POSITION + j - full::NORTH,
            full::H => State::POSITION + 2,
            _ => return Self::new(chart, x),
        };
        let mut p = Self { x, ..*self };
        p.model[k] = if j == full::H { -value } else { value };
        Ok(p)
    }
}

/// The minimal-state derivative `f(x, u)` (module docs): the model's velocity, rate and
/// position derivatives, the chart's attitude rates.
fn reduced<S: System<13, Input = Controls>, C: Chart>(
    model: &S,
    chart: &C,
    t_s: f64,
    pt: &Point<C::Cache>,
    u: &[f64; full::N_INPUTS],
) -> Result<[f64; full::N_STATES]> {
    let dx = model.derivative(t_s, &pt.model, &controls_of(u))?;
    let attitude = chart.rates(&pt.x, &pt.cache, &pt.model, &dx);
    let mut f = [0.0; full::N_STATES];
    f[full::U] = dx[State::VELOCITY];
    f[full::V] = dx[State::VELOCITY + 1];
    f[full::W] = dx[State::VELOCITY + 2];
    f[full::P] = dx[State::RATES];
    f[full::Q] = dx[State::RATES + 1];
    f[full::R] = dx[State::RATES + 2];
    f[6..9].copy_from_slice(&attitude);
    f[full::NORTH] = dx[State::POSITION];
    f[full::EAST] = dx[State::POSITION + 1];
    f[full::H] = -dx[State::POSITION + 2];
    Ok(f)
}

/// The step `h` of the rule, rounded so that `x + h` is exact.
fn step(x: f64, o: &LinearizeOptions) -> f64 {
    let h = o.step_factor * x.abs().max(o.min_scale);
    (x + h) - x
}

/// The operating point as minimal state (with the attitude coordinates `attitude`) and
/// inputs (checked finite), after checking the options.
fn operating_point(
    state: &State,
    controls: &Controls,
    attitude: [f64; 3],
    options: &LinearizeOptions,
) -> Result<([f64; full::N_STATES], [f64; full::N_INPUTS])> {
    positive("step_factor", options.step_factor)?;
    positive("min_scale", options.min_scale)?;
    finite("time_s", options.time_s)?;
    let (v, w) = (state.velocity_body, state.rates_body);
    let p = state.position_ned;
    let x0 = [
        v.x(),
        v.y(),
        v.z(),
        w.x(),
        w.y(),
        w.z(),
        attitude[0],
        attitude[1],
        attitude[2],
        p.north(),
        p.east(),
        -p.down(),
    ];
    let s = controls.surfaces;
    let u0 = [
        controls.thrust_n,
        s.delta_ht_rad,
        s.delta_vt_rad,
        s.delta_s_rad,
    ];
    for (k, value) in x0.iter().chain(u0.iter()).enumerate() {
        if !value.is_finite() {
            return Err(LinearError::NonFinite {
                name: "operating point (states, then inputs)",
                row: k,
                col: 0,
                value: *value,
            });
        }
    }
    Ok((x0, u0))
}

/// `(f(+h) - f(-h)) / (2 h)`: a central difference of a model evaluated at a perturbation.
fn central<F>(h: f64, mut f: F) -> Result<[f64; full::N_STATES]>
where
    F: FnMut(f64) -> Result<[f64; full::N_STATES]>,
{
    let (fp, fm) = (f(h)?, f(-h)?);
    Ok(core::array::from_fn(|i| (fp[i] - fm[i]) / (2.0 * h)))
}

/// `true` if the operating point is at rest (`|v| <= h` for the steps `h` of the velocity
/// columns): the velocity columns then take [`rest_column`]'s two-step form.
fn at_rest<K: Copy>(base: &Point<K>, options: &LinearizeOptions) -> bool {
    let v = [base.x[full::U], base.x[full::V], base.x[full::W]];
    let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.iter().all(|&x| speed <= step(x, options))
}

/// Column `j` of `A`: `D(h) = (f(x0 + h e_j) - f(x0 - h e_j)) / (2 h)` (two model
/// evaluations), or for a velocity column at rest ([`at_rest`]) `2 D(h) - D(2 h)` (four).
///
/// At rest the steps cross zero airspeed, where the flow angles jump by pi: the wing-body
/// forces `qbar S C(alpha, beta)` are homogeneous of degree 2 in the velocity, so their
/// central difference is `h (C(+) - C(-)) / 2`, first order in `h` where their derivative is
/// 0. `2 D(h) - D(2 h)` cancels that term exactly and keeps the `O(h^2)` error of the smooth
/// rest (the duct flow, linear in `u`).
fn state_column<S: System<13, Input = Controls>, C: Chart>(
    model: &S,
    chart: &C,
    t_s: f64,
    base: &Point<C::Cache>,
    u0: &[f64; full::N_INPUTS],
    j: usize,
    options: &LinearizeOptions,
) -> Result<[f64; full::N_STATES]> {
    let xj = base.x[j];
    let h = step(xj, options);
    let column = |h: f64| {
        central(h, |d| {
            reduced(model, chart, t_s, &base.with(chart, j, xj + d)?, u0)
        })
    };
    let d1 = column(h)?;
    if !(VELOCITIES.contains(&j) && at_rest(base, options)) {
        return Ok(d1);
    }
    let d2 = column(2.0 * h)?;
    Ok(core::array::from_fn(|i| 2.0 * d1[i] - d2[i]))
}

/// The velocity states `u, v, w`.
const VELOCITIES: [usize; 3] = [full::U, full::V, full::W];

/// Column `j` of `B` (two model evaluations).
fn input_column<S: System<13, Input = Controls>, C: Chart>(
    model: &S,
    chart: &C,
    t_s: f64,
    base: &Point<C::Cache>,
    u0: &[f64; full::N_INPUTS],
    j: usize,
    options: &LinearizeOptions,
) -> Result<[f64; full::N_STATES]> {
    central(step(u0[j], options), |d| {
        let mut u = *u0;
        u[j] += d;
        reduced(model, chart, t_s, base, &u)
    })
}

/// The full Jacobian on a chart, labelled with `states`: `(system, residual, evaluations)`
/// (the derivative at the operating point; `2 (12 + 4) + 1` model evaluations, 6 more at
/// rest, [`state_column`]).
fn jacobian<S: System<13, Input = Controls>, C: Chart>(
    model: &S,
    chart: &C,
    x0: [f64; full::N_STATES],
    u0: &[f64; full::N_INPUTS],
    options: &LinearizeOptions,
    states: &[&str; full::N_STATES],
) -> Result<(StateSpace, [f64; full::N_STATES], usize)> {
    let t = options.time_s;
    let base = Point::new(chart, x0)?;
    let evaluations = if at_rest(&base, options) {
        FULL_EVALUATIONS + 2 * VELOCITIES.len()
    } else {
        FULL_EVALUATIONS
    };
    let residual = reduced(model, chart, t, &base, u0)?;
    let mut a = DMatrix::zeros(full::N_STATES, full::N_STATES);
    let mut b = DMatrix::zeros(full::N_STATES, full::N_INPUTS);
    for j in 0..full::N_STATES {
        let col = state_column(model, chart, t, &base, u0, j, options)?;
        a.column_mut(j).copy_from_slice(&col);
    }
    for j in 0..full::N_INPUTS {
        let col = input_column(model, chart, t, &base, u0, j, options)?;
        b.column_mut(j).copy_from_slice(&col);
    }
    let n = full::N_STATES;
    let system = StateSpace::labelled(
        a,
        b,
        DMatrix::identity(n, n),
        DMatrix::zeros(n, full::N_INPUTS),
        states,
        &full::INPUTS,
        states,
    )?;
    Ok((system, residual, evaluations))
}

/// Model evaluations of a full linearisation: `2 (12 + 4)` for the columns, 1 for the
/// residual.
const FULL_EVALUATIONS: usize = 2 * (full::N_STATES + full::N_INPUTS) + 1;

/// Linearises any 13-state model of `mav-dynamics` with [`Controls`] input (an
/// [`Aircraft`], or a wrapper of one) about `state`, `controls` by central differences on
/// the minimal state (module docs). The reference condition assumes still air
/// (airspeed = |body velocity|) and `I_xz = 0`; [`linearize_trim`] fills both from the
/// aircraft.
///
/// # Errors
/// [`LinearError::InvalidParameter`] for a bad step rule or `|theta|` at pi/2,
/// [`LinearError::NonFinite`] for a non-finite operating point or Jacobian entry,
/// [`LinearError::Model`] if the model refuses an evaluation (for example a curve with the
/// `Error` policy pushed out of its range by a step).
pub fn linearize<S: System<13, Input = Controls>>(
    model: &S,
    state: &State,
    controls: &Controls,
    options: &LinearizeOptions,
) -> Result<Linearization> {
    let e = state.euler();
    let euler = [e.roll_rad, e.pitch_rad, e.yaw_rad];
    let (x0, u0) = operating_point(state, controls, euler, options)?;
    let (system, residual, evaluations) =
        jacobian(model, &EulerChart, x0, &u0, options, &full::STATES)?;
    let reference = still_air_reference(&x0)?;
    Ok(Linearization {
        system,
        reference,
        residual,
        evaluations,
    })
}

/// Linearises an aircraft about a trim point of `mav-trim`: [`linearize`] with the reference
/// condition's airspeed taken from the air-relative velocity, gravity from the aircraft and
/// `I_xz` from its inertia.
///
/// # Errors
/// As [`linearize`].
pub fn linearize_trim<A: AeroModel, W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<A, W, E>,
    trim: &TrimPoint,
    options: &LinearizeOptions,
) -> Result<Linearization> {
    let mut lin = linearize(aircraft, &trim.state, &trim.controls, options)?;
    lin.reference = trim_reference(aircraft, trim, options, lin.reference)?;
    Ok(lin)
}

/// Index constants of the attitude-error state of [`linearize_rotation`]: the minimal state
/// of [`full`] with the Euler angles replaced by a rotation vector (the other indices and
/// the inputs are those of [`full`]).
pub mod rotation {
    pub use super::full::{
        DELTA_HT, DELTA_S, DELTA_VT, EAST, H, INPUTS, N_INPUTS, N_STATES, NORTH, P, Q, R, THRUST,
        U, V, W,
    };
    /// `rot_x` (rad): the body-x component of the rotation vector `delta` of
    /// `R = R0 Exp(delta)` (a small rotation about the operating point's body x axis, the
    /// fan axis).
    pub const ROT_X: usize = 6;
    /// `rot_y` (rad): the body-y component of `delta`.
    pub const ROT_Y: usize = 7;
    /// `rot_z` (rad): the body-z component of `delta`.
    pub const ROT_Z: usize = 8;
    /// State labels, in index order.
    pub const STATES: [&str; N_STATES] = [
        "u", "v", "w", "p", "q", "r", "rot_x", "rot_y", "rot_z", "north", "east", "h",
    ];
}

/// A numerical linearisation on the attitude-error state of [`rotation`], valid at any
/// attitude (hover included).
#[derive(Debug, Clone, PartialEq)]
pub struct RotationLinearization {
    /// `x' = A x + B u`, `y = x` on the states of [`rotation::STATES`] and the inputs of
    /// [`full::INPUTS`] (labelled).
    pub system: StateSpace,
    /// The reference attitude `R0` (body -> NED) about which the rotation vector is measured.
    pub attitude: Rot<Body, Ned>,
    /// `f(x0, u0)`: the derivative at the operating point, in the order of
    /// [`rotation::STATES`]. At a trim the velocity and rate entries are zero (to the trim's
    /// tolerance); the rotation-vector entries are the body rates of the point (`delta' =
    /// omega0`: zero in hover and straight flight, the turn rate in body axes in a turn); the
    /// position entries are the ground velocity and the climb rate.
    pub residual: [f64; full::N_STATES],
    /// Model evaluations used (`2 (12 + 4) + 1`, and 6 more at rest: the velocity columns
    /// through zero airspeed take two steps, module docs).
    pub evaluations: usize,
}

/// Linearises any 13-state model of `mav-dynamics` with [`Controls`] input about `state`,
/// `controls` by central differences on the attitude-error state of [`rotation`]: the
/// attitude is `R = R0 Exp(delta)` with `R0` the attitude of `state` and `delta` (rad) a
/// rotation vector in the operating point's body axes (module docs). Unlike [`linearize`]
/// it holds at any attitude, `|theta| = 90 deg` (a tail-sitter's hover) included, and needs
/// no airspeed (no reference condition is formed). Same step rule and options as
/// [`linearize`].
///
/// # Errors
/// [`LinearError::InvalidParameter`] for a bad step rule (or a step that takes `|delta|` to
/// 3 rad, where the chart nears its singularity at pi),
/// [`LinearError::NonFinite`] for a non-finite operating point (velocities, rates, position,
/// inputs; a non-finite attitude quaternion is reported as the entry `6 + k` of its
/// component `k = w, x, y, z`) or Jacobian entry,
/// [`LinearError::Model`] if the model refuses an evaluation.
pub fn linearize_rotation<S: System<13, Input = Controls>>(
    model: &S,
    state: &State,
    controls: &Controls,
    options: &LinearizeOptions,
) -> Result<RotationLinearization> {
    let q = state.attitude.quaternion().quaternion();
    for (k, value) in [q.w, q.i, q.j, q.k].into_iter().enumerate() {
        if !value.is_finite() {
            return Err(LinearError::NonFinite {
                name: "operating point attitude quaternion (w, x, y, z at 6 + k)",
                row: rotation::ROT_X + k,
                col: 0,
                value,
            });
        }
    }
    let (x0, u0) = operating_point(state, controls, [0.0; 3], options)?;
    let chart = RotationChart {
        reference: state.attitude,
    };
    let (system, residual, evaluations) =
        jacobian(model, &chart, x0, &u0, options, &rotation::STATES)?;
    Ok(RotationLinearization {
        system,
        attitude: state.attitude,
        residual,
        evaluations,
    })
}

/// Linearises an aircraft about a hover trim of `mav-trim` (`trim_hover`, or any
/// [`SteadyTrim`] of `trim_steady_level`): [`linearize_rotation`] at the trim's state and
/// controls. Its modes are [`crate::modes::hover_modes`].
///
/// # Errors
/// As [`linearize_rotation`].
pub fn linearize_hover<A: AeroModel, W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<A, W, E>,
    hover: &SteadyTrim,
    options: &LinearizeOptions,
) -> Result<RotationLinearization> {
    linearize_rotation(aircraft, &hover.state, &hover.controls, options)
}

/// The reference condition of [`linearize`]: still air, thesis gravity, `I_xz = 0`.
fn still_air_reference(x0: &[f64; full::N_STATES]) -> Result<ReferenceCondition> {
    let airspeed = (x0[0] * x0[0] + x0[1] * x0[1] + x0[2] * x0[2]).sqrt();
    let reference = ReferenceCondition {
        airspeed_mps: airspeed,
        u_e_mps: x0[full::U],
        w_e_mps: x0[full::W],
        theta_e_rad: x0[full::THETA],
        g_mps2: mav_dynamics::THESIS_GRAVITY_MPS2,
        ixz_over_ixx: 0.0,
        ixz_over_izz: 0.0,
    };
    reference.check()?;
    Ok(reference)
}

/// The reference condition of [`linearize_trim`]: `still` with the air-relative airspeed,
/// the aircraft's gravity and `I_xz` (one model evaluation for the air data).
fn trim_reference<A: AeroModel, W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<A, W, E>,
    trim: &TrimPoint,
    options: &LinearizeOptions,
    still: ReferenceCondition,
) -> Result<ReferenceCondition> {
    let out = aircraft.outputs(options.time_s, &trim.state, &trim.controls)?;
    let i = aircraft.mass().inertia();
    let reference = ReferenceCondition {
        airspeed_mps: out.air.airspeed_mps,
        g_mps2: aircraft.gravity_mps2(),
        ..still
    }
    .with_inertia(i.ixx(), i.izz(), i.ixz())?;
    reference.check()?;
    Ok(reference)
}

/// The lateral states `v, p, r, phi, psi` and inputs `delta_VT, delta_S` in the full model.
const LATERAL_STATES: [usize; 5] = [full::V, full::P, full::R, full::PHI, full::PSI];
const LATERAL_INPUTS: [usize; 2] = [full::DELTA_VT, full::DELTA_S];

/// The lateral model from the full-model entries `a(i, j)` = `A[LATERAL_STATES[i],
/// LATERAL_STATES[j]]`, `b(i, k)` = `B[LATERAL_STATES[i], LATERAL_INPUTS[k]]` and the
/// reference airspeed: `A' = T^-1 A T`, `B' = T^-1 B`, `T = diag(V, 1, 1, 1, 1)`.
fn lateral_system(
    a: impl Fn(usize, usize) -> f64,
    b: impl Fn(usize, usize) -> f64,
    airspeed_mps: f64,
) -> Result<StateSpace> {
    let t = [airspeed_mps, 1.0, 1.0, 1.0, 1.0];
    let a = DMatrix::from_fn(5, 5, |i, j| a(i, j) * t[j] / t[i]);
    let b = DMatrix::from_fn(5, 2, |i, k| b(i, k) / t[i]);
    crate::models::lateral_labelled(a, b)
}

/// The decoupled lateral-directional model of an aircraft at a trim point, directly: the
/// same system as `linearize_trim(aircraft, trim, options)?.lateral()` (the same numbers:
/// the same steps and model evaluations), from the 5 lateral state columns and the 2
/// lateral input columns only, i.e. 14 model evaluations (+ 1 for the air data) instead of
/// 33 (+ 1). The cut drops the same couplings as [`Linearization::lateral`] (module docs).
///
/// # Errors
/// As [`linearize_trim`].
pub fn linearize_lateral<A: AeroModel, W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<A, W, E>,
    trim: &TrimPoint,
    options: &LinearizeOptions,
) -> Result<StateSpace> {
    let e = trim.state.euler();
    let euler = [e.roll_rad, e.pitch_rad, e.yaw_rad];
    let (x0, u0) = operating_point(&trim.state, &trim.controls, euler, options)?;
    let t = options.time_s;
    let base = Point::new(&EulerChart, x0)?;
    let mut a = [[0.0; full::N_STATES]; 5];
    for (col, &j) in a.iter_mut().zip(LATERAL_STATES.iter()) {
        *col = state_column(aircraft, &EulerChart, t, &base, &u0, j, options)?;
    }
    let mut b = [[0.0; full::N_STATES]; 2];
    for (col, &j) in b.iter_mut().zip(LATERAL_INPUTS.iter()) {
        *col = input_column(aircraft, &EulerChart, t, &base, &u0, j, options)?;
    }
    let reference = trim_reference(aircraft, trim, options, still_air_reference(&x0)?)?;
    let ls = LATERAL_STATES;
    lateral_system(
        |i, j| a[j][ls[i]],
        |i, k| b[k][ls[i]],
        reference.airspeed_mps,
    )
}

impl Linearization {
    /// The decoupled longitudinal model, states `u, w, q, theta (, h)` and input `delta_HT`,
    /// in the form and order of [`crate::models::longitudinal_model`]. Use
    /// `self.system.select(..)` for other cuts (for example with the thrust input).
    ///
    /// # Errors
    /// None in practice (the labels exist); the `Result` carries [`StateSpace::select`]'s.
    pub fn longitudinal(&self, options: LongitudinalOptions) -> Result<StateSpace> {
        let states: &[&str] = if options.altitude {
            &["u", "w", "q", "theta", "h"]
        } else {
            &["u", "w", "q", "theta"]
        };
        self.system.select(states, &["delta_ht"], states)
    }

    /// The decoupled lateral-directional model, states `beta, p, r, phi, psi` and inputs
    /// `delta_VT, delta_S`, in the form and order of [`crate::models::lateral_model`]
    /// (`v = V beta`, module docs).
    ///
    /// # Errors
    /// As [`Linearization::longitudinal`].
    pub fn lateral(&self) -> Result<StateSpace> {
        let (a, b) = (self.system.a(), self.system.b());
        let (ls, li) = (LATERAL_STATES, LATERAL_INPUTS);
        lateral_system(
            |i, j| a[(ls[i], ls[j])],
            |i, k| b[(ls[i], li[k])],
            self.reference.airspeed_mps,
        )
    }

    /// Body-axis longitudinal derivatives read back from [`Linearization::longitudinal`]
    /// ([`crate::models::longitudinal_derivatives`]).
    ///
    /// # Errors
    /// As [`crate::models::longitudinal_derivatives`].
    pub fn longitudinal_derivatives(&self) -> Result<Axes<Body, LongitudinalDerivatives>> {
        models::longitudinal_derivatives(
            &self.longitudinal(LongitudinalOptions::default())?,
            &self.reference,
        )
    }

    /// Body-axis lateral-directional derivatives read back from [`Linearization::lateral`]
    /// ([`crate::models::lateral_derivatives`]; the cross control terms the thesis neglects
    /// are filled).
    ///
    /// # Errors
    /// As [`crate::models::lateral_derivatives`].
    pub fn lateral_derivatives(&self) -> Result<Axes<Body, LateralDerivatives>> {
        models::lateral_derivatives(&self.lateral()?, &self.reference)
    }

    /// The angle of attack of the operating point, `atan2(W_e, U_e)` (rad).
    pub fn alpha_e_rad(&self) -> f64 {
        self.reference.w_e_mps.atan2(self.reference.u_e_mps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Point::with` (one element of the model state moved) gives exactly the point that
    /// `Point::new` builds from scratch, for every state.
    #[test]
    fn analytic_perturbed_point_equals_rebuilt_point() {
        let x = [
            14.8, 0.3, 2.1, 0.05, -0.02, 0.01, 0.2, 0.15, 1.1, 12.0, -4.0, 100.0,
        ];
        let base = Point::new(&EulerChart, x).unwrap();
        for j in 0..full::N_STATES {
            for h in [1e-5, -3e-6] {
                let moved = base.with(&EulerChart, j, x[j] + h).unwrap();
                let mut y = x;
                y[j] += h;
                let fresh = Point::new(&EulerChart, y).unwrap();
                assert_eq!(moved.x, fresh.x, "state {j}");
                assert_eq!(moved.model, fresh.model, "state {j}");
                assert_eq!(moved.cache, fresh.cache, "state {j}");
            }
        }
    }
}
