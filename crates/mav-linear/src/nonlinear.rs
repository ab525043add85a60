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
use mav_dynamics::frames::{Euler321, Rot, Vec3};
use mav_dynamics::{Aircraft, Controls, State, StateVector, System};
use mav_trim::TrimPoint;
use nalgebra::DMatrix;

use crate::derivatives::ReferenceCondition;
use crate::derivatives::{Axes, Body, LateralDerivatives, LongitudinalDerivatives};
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
    /// Model evaluations used (`2 (12 + 4) + 1`).
    pub evaluations: usize,
}

fn state_of(x: &[f64; full::N_STATES]) -> State {
    State {
        position_ned: Vec3::new(x[full::NORTH], x[full::EAST], -x[full::H]),
        velocity_body: Vec3::new(x[full::U], x[full::V], x[full::W]),
        attitude: Rot::from_euler(Euler321 {
            roll_rad: x[full::PHI],
            pitch_rad: x[full::THETA],
            yaw_rad: x[full::PSI],
        }),
        rates_body: Vec3::new(x[full::P], x[full::Q], x[full::R]),
    }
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

/// A minimal state with its 13-element model state and the sines and cosines of `phi`,
/// `theta` that the Euler kinematics need.
#[derive(Clone, Copy)]
struct Point {
    x: [f64; full::N_STATES],
    model: StateVector,
    sin_phi: f64,
    cos_phi: f64,
    sin_theta: f64,
    cos_theta: f64,
}

impl Point {
    /// Builds the point from scratch (Euler angles -> quaternion, sines and cosines).
    fn new(x: [f64; full::N_STATES]) -> Result<Self> {
        let (sin_phi, cos_phi) = x[full::PHI].sin_cos();
        let (sin_theta, cos_theta) = x[full::THETA].sin_cos();
        if cos_theta.abs() < 1e-6 {
            return Err(LinearError::InvalidParameter {
                name: "theta",
                value: x[full::THETA],
                reason: "Euler angles are singular at |theta| = pi/2",
            });
        }
        Ok(Self {
            x,
            model: state_of(&x).to_vector(),
            sin_phi,
            cos_phi,
            sin_theta,
            cos_theta,
        })
    }

    /// The point with state `j` set to `value`. A velocity, rate or position moves one
    /// element of the model state (the same numbers [`Point::new`] would give); an Euler
    /// angle rebuilds the attitude.
    fn with(&self, j: usize, value: f64) -> Result<Self> {
        let mut x = self.x;
        x[j] = value;
        let k = match j {
            full::U | full::V | full::W => State::VELOCITY + j - full::U,
            full::P | full::Q | full::R => State::RATES + j - full::P,
            full::NORTH | full::EAST => State::POSITION + j - full::NORTH,
            full::H => State::POSITION + 2,
            _ => return Self::new(x),
        };
        let mut p = Self { x, ..*self };
        p.model[k] = if j == full::H { -value } else { value };
        Ok(p)
    }
}

/// The minimal-state derivative `f(x, u)` (module docs).
fn reduced<S: System<13, Input = Controls>>(
    model: &S,
    t_s: f64,
    pt: &Point,
    u: &[f64; full::N_INPUTS],
) -> Result<[f64; full::N_STATES]> {
    let (sf, cf, st, ct) = (pt.sin_phi, pt.cos_phi, pt.sin_theta, pt.cos_theta);
    let dx = model.derivative(t_s, &pt.model, &controls_of(u))?;
    let x = &pt.x;
    let (p, q, r) = (x[full::P], x[full::Q], x[full::R]);
    let qr = q * sf + r * cf;
    let mut f = [0.0; full::N_STATES];
    f[full::U] = dx[State::VELOCITY];
    f[full::V] = dx[State::VELOCITY + 1];
    f[full::W] = dx[State::VELOCITY + 2];
    f[full::P] = dx[State::RATES];
    f[full::Q] = dx[State::RATES + 1];
    f[full::R] = dx[State::RATES + 2];
    f[full::PHI] = p + qr * st / ct;
    f[full::THETA] = q * cf - r * sf;
    f[full::PSI] = qr / ct;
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

/// The operating point as minimal state and inputs (checked finite), after checking the
/// options.
fn operating_point(
    state: &State,
    controls: &Controls,
    options: &LinearizeOptions,
) -> Result<([f64; full::N_STATES], [f64; full::N_INPUTS])> {
    positive("step_factor", options.step_factor)?;
    positive("min_scale", options.min_scale)?;
    finite("time_s", options.time_s)?;
    let euler = state.euler();
    let (v, w) = (state.velocity_body, state.rates_body);
    let p = state.position_ned;
    let x0 = [
        v.x(),
        v.y(),
        v.z(),
        w.x(),
        w.y(),
        w.z(),
        euler.roll_rad,
        euler.pitch_rad,
        euler.yaw_rad,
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

/// Column `j` of `A`: `(f(x0 + h e_j) - f(x0 - h e_j)) / (2 h)` (two model evaluations).
fn state_column<S: System<13, Input = Controls>>(
    model: &S,
    t_s: f64,
    base: &Point,
    u0: &[f64; full::N_INPUTS],
    j: usize,
    options: &LinearizeOptions,
) -> Result<[f64; full::N_STATES]> {
    let xj = base.x[j];
    central(step(xj, options), |d| {
        reduced(model, t_s, &base.with(j, xj + d)?, u0)
    })
}

/// Column `j` of `B` (two model evaluations).
fn input_column<S: System<13, Input = Controls>>(
    model: &S,
    t_s: f64,
    base: &Point,
    u0: &[f64; full::N_INPUTS],
    j: usize,
    options: &LinearizeOptions,
) -> Result<[f64; full::N_STATES]> {
    central(step(u0[j], options), |d| {
        let mut u = *u0;
        u[j] += d;
        reduced(model, t_s, base, &u)
    })
}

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
    let (x0, u0) = operating_point(state, controls, options)?;
    let t = options.time_s;
    let base = Point::new(x0)?;
    let residual = reduced(model, t, &base, &u0)?;
    let mut a = DMatrix::zeros(full::N_STATES, full::N_STATES);
    let mut b = DMatrix::zeros(full::N_STATES, full::N_INPUTS);
    for j in 0..full::N_STATES {
        let col = state_column(model, t, &base, &u0, j, options)?;
        a.column_mut(j).copy_from_slice(&col);
    }
    for j in 0..full::N_INPUTS {
        let col = input_column(model, t, &base, &u0, j, options)?;
        b.column_mut(j).copy_from_slice(&col);
    }
    let n = full::N_STATES;
    let system = StateSpace::labelled(
        a,
        b,
        DMatrix::identity(n, n),
        DMatrix::zeros(n, full::N_INPUTS),
        &full::STATES,
        &full::INPUTS,
        &full::STATES,
    )?;
    let reference = still_air_reference(&x0)?;
    Ok(Linearization {
        system,
        reference,
        residual,
        evaluations: 2 * (full::N_STATES + full::N_INPUTS) + 1,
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
    let (x0, u0) = operating_point(&trim.state, &trim.controls, options)?;
    let t = options.time_s;
    let base = Point::new(x0)?;
    let mut a = [[0.0; full::N_STATES]; 5];
    for (col, &j) in a.iter_mut().zip(LATERAL_STATES.iter()) {
        *col = state_column(aircraft, t, &base, &u0, j, options)?;
    }
    let mut b = [[0.0; full::N_STATES]; 2];
    for (col, &j) in b.iter_mut().zip(LATERAL_INPUTS.iter()) {
        *col = input_column(aircraft, t, &base, &u0, j, options)?;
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
        let base = Point::new(x).unwrap();
        for j in 0..full::N_STATES {
            for h in [1e-5, -3e-6] {
                let moved = base.with(j, x[j] + h).unwrap();
                let mut y = x;
                y[j] += h;
                let fresh = Point::new(y).unwrap();
                assert_eq!(moved.x, fresh.x, "state {j}");
                assert_eq!(moved.model, fresh.model, "state {j}");
                let trig = |p: &Point| [p.sin_phi, p.cos_phi, p.sin_theta, p.cos_theta];
                assert_eq!(trig(&moved), trig(&fresh), "state {j}");
            }
        }
    }
}
