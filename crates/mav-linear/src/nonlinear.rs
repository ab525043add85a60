//! Numerical linearisation of a nonlinear 6-DOF model of `mav-dynamics` about an operating
//! point (usually a `mav-trim` trim point), to the full state space and to the decoupled
//! longitudinal and lateral-directional models of eqs 4.37 / 4.38 (reference a.8).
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
use mav_dynamics::{Aircraft, Controls, State, System};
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
    /// `f(x0, u0)`: the minimal-state derivative at the operating point (zero at a trim,
    /// up to the trim tolerance), in the order of [`full::STATES`].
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

/// The minimal-state derivative `f(x, u)` (module docs).
fn reduced<S: System<13, Input = Controls>>(
    model: &S,
    t_s: f64,
    x: &[f64; full::N_STATES],
    u: &[f64; full::N_INPUTS],
) -> Result<[f64; full::N_STATES]> {
    let (sf, cf) = x[full::PHI].sin_cos();
    let (st, ct) = x[full::THETA].sin_cos();
    if ct.abs() < 1e-6 {
        return Err(LinearError::InvalidParameter {
            name: "theta",
            value: x[full::THETA],
            reason: "Euler angles are singular at |theta| = pi/2",
        });
    }
    let dx = model.derivative(t_s, &state_of(x).to_vector(), &controls_of(u))?;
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
    let t = options.time_s;
    let residual = reduced(model, t, &x0, &u0)?;
    let mut a = DMatrix::zeros(full::N_STATES, full::N_STATES);
    let mut b = DMatrix::zeros(full::N_STATES, full::N_INPUTS);
    for j in 0..full::N_STATES {
        let h = step(x0[j], options);
        let (mut xp, mut xm) = (x0, x0);
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (reduced(model, t, &xp, &u0)?, reduced(model, t, &xm, &u0)?);
        for i in 0..full::N_STATES {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    for j in 0..full::N_INPUTS {
        let h = step(u0[j], options);
        let (mut up, mut um) = (u0, u0);
        up[j] += h;
        um[j] -= h;
        let (fp, fm) = (reduced(model, t, &x0, &up)?, reduced(model, t, &x0, &um)?);
        for i in 0..full::N_STATES {
            b[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let n = full::N_STATES;
    let system = StateSpace::new(
        a,
        b,
        DMatrix::identity(n, n),
        DMatrix::zeros(n, full::N_INPUTS),
    )?
    .with_labels(&full::STATES, &full::INPUTS, &full::STATES)?;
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
    let out = aircraft.outputs(options.time_s, &trim.state, &trim.controls)?;
    let i = aircraft.mass().inertia();
    lin.reference = ReferenceCondition {
        airspeed_mps: out.air.airspeed_mps,
        g_mps2: aircraft.gravity_mps2(),
        ..lin.reference
    }
    .with_inertia(i.ixx(), i.izz(), i.ixz())?;
    lin.reference.check()?;
    Ok(lin)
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
        let sub = self.system.select(
            &["v", "p", "r", "phi", "psi"],
            &["delta_vt", "delta_s"],
            &["v", "p", "r", "phi", "psi"],
        )?;
        let vref = self.reference.airspeed_mps;
        let t = [vref, 1.0, 1.0, 1.0, 1.0];
        let a = DMatrix::from_fn(5, 5, |i, j| sub.a()[(i, j)] * t[j] / t[i]);
        let b = DMatrix::from_fn(5, 2, |i, j| sub.b()[(i, j)] / t[i]);
        let states = ["beta", "p", "r", "phi", "psi"];
        StateSpace::new(a, b, DMatrix::identity(5, 5), DMatrix::zeros(5, 2))?.with_labels(
            &states,
            &["delta_vt", "delta_s"],
            &states,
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
