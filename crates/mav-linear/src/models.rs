//! The thesis's decoupled linear models (eqs 4.37, 4.38; docs/model.md#linear-models) as state
//! space.
//!
//! ```text
//! Longitudinal, x = [u, w, q, theta (, h)], u = [delta_HT]:
//!   u'     = X_u u + X_w w + (X_q - W_e) q - g cos(Theta_e) theta + X_d dHT
//!   w'     = Z_u u + Z_w w + (Z_q + U_e) q - g sin(Theta_e) theta + Z_d dHT
//!   q'     = M_u u + M_w w + M_q q + M_d dHT
//!   theta' = q
//!   h'     = V theta - w                      (eqs 4.59-4.61 with alpha = w / V)
//!
//! Lateral-directional, x = [beta, p, r, phi, psi], u = [delta_VT, delta_S]:
//!   V beta'           = Y_b beta + (Y_p + W_e) p + (Y_r - U_e) r + g cos(Theta_e) phi
//!                       + Y_dVT dVT + Y_dS dS
//!   p' - (Ixz/Ixx) r' = L_b beta + L_p p + L_r r + L_dVT dVT + L_dS dS
//!   r' - (Ixz/Izz) p' = N_b beta + N_p p + N_r r + N_dVT dVT + N_dS dS
//!   phi' = p,  psi' = r          (thesis kinematics; see LateralOptions::exact_kinematics)
//! ```
//! The `p', r'` pair is solved through the 2 x 2 mass matrix `[[1, -Ixz/Ixx], [-Ixz/Izz, 1]]`.
//! The outputs are all the states (`C = I`, `D = 0`).

use crate::derivatives::{
    Axes, Body, LateralDerivatives, LongitudinalDerivatives, ReferenceCondition,
};
use crate::error::Result;
use crate::state_space::StateSpace;
use nalgebra::DMatrix;

/// Index constants of the longitudinal state vector.
pub mod lon {
    /// `u` (m/s), body-x velocity perturbation.
    pub const U: usize = 0;
    /// `w` (m/s), body-z velocity perturbation.
    pub const W: usize = 1;
    /// `q` (rad/s), pitch rate.
    pub const Q: usize = 2;
    /// `theta` (rad), pitch attitude perturbation.
    pub const THETA: usize = 3;
    /// `h` (m), altitude perturbation (only with `LongitudinalOptions::altitude`).
    pub const H: usize = 4;
    /// Input index of `delta_HT` (rad).
    pub const DELTA_HT: usize = 0;
}

/// Index constants of the lateral-directional state vector.
pub mod lat {
    /// `beta` (rad), sideslip.
    pub const BETA: usize = 0;
    /// `p` (rad/s), roll rate.
    pub const P: usize = 1;
    /// `r` (rad/s), yaw rate.
    pub const R: usize = 2;
    /// `phi` (rad), bank.
    pub const PHI: usize = 3;
    /// `psi` (rad), heading.
    pub const PSI: usize = 4;
    /// Input index of `delta_VT` (rad).
    pub const DELTA_VT: usize = 0;
    /// Input index of `delta_S` (rad).
    pub const DELTA_S: usize = 1;
}

/// Options of [`longitudinal_model`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LongitudinalOptions {
    /// Append the altitude state `h` (`h' = V theta - w`, eq 4.61).
    pub altitude: bool,
}

/// Options of [`lateral_model`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LateralOptions {
    /// Use the exact linearised Euler kinematics `phi' = p + tan(Theta_e) r`,
    /// `psi' = r / cos(Theta_e)` instead of the thesis's `phi' = p`, `psi' = r`.
    pub exact_kinematics: bool,
}

/// Longitudinal state space of eq 4.37 from body-axis derivatives.
///
/// # Errors
/// [`crate::LinearError::NonFinite`] / [`crate::LinearError::InvalidParameter`] for a bad
/// derivative or reference condition.
pub fn longitudinal_model(
    d: &Axes<Body, LongitudinalDerivatives>,
    r: &ReferenceCondition,
    opts: LongitudinalOptions,
) -> Result<StateSpace> {
    r.check()?;
    let d = *d.get();
    let n = if opts.altitude { 5 } else { 4 };
    let g = r.g_mps2;
    let (st, ct) = r.theta_e_rad.sin_cos();
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, 1);
    a[(lon::U, lon::U)] = d.x_u;
    a[(lon::U, lon::W)] = d.x_w;
    a[(lon::U, lon::Q)] = d.x_q - r.w_e_mps;
    a[(lon::U, lon::THETA)] = -g * ct;
    a[(lon::W, lon::U)] = d.z_u;
    a[(lon::W, lon::W)] = d.z_w;
    a[(lon::W, lon::Q)] = d.z_q + r.u_e_mps;
    a[(lon::W, lon::THETA)] = -g * st;
    a[(lon::Q, lon::U)] = d.m_u;
    a[(lon::Q, lon::W)] = d.m_w;
    a[(lon::Q, lon::Q)] = d.m_q;
    a[(lon::THETA, lon::Q)] = 1.0;
    b[(lon::U, 0)] = d.x_delta_ht;
    b[(lon::W, 0)] = d.z_delta_ht;
    b[(lon::Q, 0)] = d.m_delta_ht;
    if opts.altitude {
        a[(lon::H, lon::W)] = -1.0;
        a[(lon::H, lon::THETA)] = r.airspeed_mps;
    }
    let states: &[&str] = if opts.altitude {
        &["u", "w", "q", "theta", "h"]
    } else {
        &["u", "w", "q", "theta"]
    };
    StateSpace::labelled(
        a,
        b,
        DMatrix::identity(n, n),
        DMatrix::zeros(n, 1),
        states,
        &["delta_ht"],
        states,
    )
}

/// Lateral-directional state space of eq 4.38 from body-axis derivatives.
///
/// # Errors
/// [`crate::LinearError::NonFinite`] / [`crate::LinearError::InvalidParameter`] for a bad
/// derivative or reference condition (including a singular inertia mass matrix).
pub fn lateral_model(
    d: &Axes<Body, LateralDerivatives>,
    r: &ReferenceCondition,
    opts: LateralOptions,
) -> Result<StateSpace> {
    r.check()?;
    let d = *d.get();
    d.check()?;
    let v = r.airspeed_mps;
    let g = r.g_mps2;
    let (st, ct) = r.theta_e_rad.sin_cos();
    let mut a = DMatrix::zeros(5, 5);
    let mut b = DMatrix::zeros(5, 2);
    a[(lat::BETA, lat::BETA)] = d.y_beta / v;
    a[(lat::BETA, lat::P)] = (d.y_p + r.w_e_mps) / v;
    a[(lat::BETA, lat::R)] = (d.y_r - r.u_e_mps) / v;
    a[(lat::BETA, lat::PHI)] = g * ct / v;
    b[(lat::BETA, lat::DELTA_VT)] = d.y_delta_vt / v;
    b[(lat::BETA, lat::DELTA_S)] = d.y_delta_s / v;
    // [1, -kx; -kz, 1] [p'; r'] = [rows L; rows N]  ->  inverse / det
    let (kx, kz) = (r.ixz_over_ixx, r.ixz_over_izz);
    let det = 1.0 - kx * kz;
    let l_row = [d.l_beta, d.l_p, d.l_r, d.l_delta_vt, d.l_delta_s];
    let n_row = [d.n_beta, d.n_p, d.n_r, d.n_delta_vt, d.n_delta_s];
    let p_row: [f64; 5] = core::array::from_fn(|k| (l_row[k] + kx * n_row[k]) / det);
    let r_row: [f64; 5] = core::array::from_fn(|k| (n_row[k] + kz * l_row[k]) / det);
    for (j, col) in [lat::BETA, lat::P, lat::R].into_iter().enumerate() {
        a[(lat::P, col)] = p_row[j];
        a[(lat::R, col)] = r_row[j];
    }
    b[(lat::P, lat::DELTA_VT)] = p_row[3];
    b[(lat::P, lat::DELTA_S)] = p_row[4];
    b[(lat::R, lat::DELTA_VT)] = r_row[3];
    b[(lat::R, lat::DELTA_S)] = r_row[4];
    if opts.exact_kinematics {
        a[(lat::PHI, lat::P)] = 1.0;
        a[(lat::PHI, lat::R)] = st / ct;
        a[(lat::PSI, lat::R)] = 1.0 / ct;
    } else {
        a[(lat::PHI, lat::P)] = 1.0;
        a[(lat::PSI, lat::R)] = 1.0;
    }
    lateral_labelled(a, b)
}

/// The lateral-directional system of eq 4.38 with its labels: states `beta, p, r, phi, psi`
/// (all measured), inputs `delta_vt, delta_s`.
///
/// # Errors
/// As [`StateSpace::labelled`].
pub(crate) fn lateral_labelled(a: DMatrix<f64>, b: DMatrix<f64>) -> Result<StateSpace> {
    let states = ["beta", "p", "r", "phi", "psi"];
    StateSpace::labelled(
        a,
        b,
        DMatrix::identity(5, 5),
        DMatrix::zeros(5, 2),
        &states,
        &["delta_vt", "delta_s"],
        &states,
    )
}

fn check_shape(sys: &StateSpace, n_min: usize, m: usize, what: &'static str) -> Result<()> {
    let n = sys.n_states();
    if n < n_min || sys.n_inputs() != m {
        return Err(crate::LinearError::DimensionMismatch {
            name: what,
            rows: n,
            cols: sys.n_inputs(),
            expected_rows: n_min,
            expected_cols: m,
        });
    }
    Ok(())
}

/// The inverse of [`longitudinal_model`]: reads the body-axis derivatives back from the
/// `u, w, q, theta` rows and the first input column of a longitudinal system (for example a
/// numerical linearisation of a nonlinear model, reduced to these states), given the
/// reference condition it was built about.
///
/// # Errors
/// [`crate::LinearError::DimensionMismatch`] for fewer than 4 states or no input,
/// [`crate::LinearError::NonFinite`] / [`crate::LinearError::InvalidParameter`] for a bad
/// reference condition.
pub fn longitudinal_derivatives(
    sys: &StateSpace,
    r: &ReferenceCondition,
) -> Result<Axes<Body, LongitudinalDerivatives>> {
    r.check()?;
    check_shape(sys, 4, 1, "longitudinal system (states x inputs)")?;
    let a = sys.a();
    let b = sys.b();
    Ok(Axes::new(LongitudinalDerivatives {
        x_u: a[(lon::U, lon::U)],
        x_w: a[(lon::U, lon::W)],
        x_q: a[(lon::U, lon::Q)] + r.w_e_mps,
        x_delta_ht: b[(lon::U, 0)],
        z_u: a[(lon::W, lon::U)],
        z_w: a[(lon::W, lon::W)],
        z_q: a[(lon::W, lon::Q)] - r.u_e_mps,
        z_delta_ht: b[(lon::W, 0)],
        m_u: a[(lon::Q, lon::U)],
        m_w: a[(lon::Q, lon::W)],
        m_q: a[(lon::Q, lon::Q)],
        m_delta_ht: b[(lon::Q, 0)],
    }))
}

/// The inverse of [`lateral_model`]: reads the body-axis derivatives back from the
/// `beta, p, r` rows and the two input columns (`delta_VT`, `delta_S`) of a lateral system,
/// undoing the `V beta'` scaling and the `I_xz` mass matrix.
///
/// # Errors
/// As [`longitudinal_derivatives`] (needs at least 3 states and exactly 2 inputs).
pub fn lateral_derivatives(
    sys: &StateSpace,
    r: &ReferenceCondition,
) -> Result<Axes<Body, LateralDerivatives>> {
    r.check()?;
    check_shape(sys, 3, 2, "lateral system (states x inputs)")?;
    let a = sys.a();
    let b = sys.b();
    let v = r.airspeed_mps;
    let (kx, kz) = (r.ixz_over_ixx, r.ixz_over_izz);
    // [L; N] = [[1, -kx], [-kz, 1]] [p'; r']
    let col = |k: usize| -> (f64, f64) {
        let (pd, rd) = if k < 3 {
            (a[(lat::P, k)], a[(lat::R, k)])
        } else {
            (b[(lat::P, k - 3)], b[(lat::R, k - 3)])
        };
        (pd - kx * rd, rd - kz * pd)
    };
    let (l_beta, n_beta) = col(lat::BETA);
    let (l_p, n_p) = col(lat::P);
    let (l_r, n_r) = col(lat::R);
    let (l_delta_vt, n_delta_vt) = col(3 + lat::DELTA_VT);
    let (l_delta_s, n_delta_s) = col(3 + lat::DELTA_S);
    Ok(Axes::new(LateralDerivatives {
        y_beta: a[(lat::BETA, lat::BETA)] * v,
        y_p: a[(lat::BETA, lat::P)] * v - r.w_e_mps,
        y_r: a[(lat::BETA, lat::R)] * v + r.u_e_mps,
        y_delta_vt: b[(lat::BETA, lat::DELTA_VT)] * v,
        y_delta_s: b[(lat::BETA, lat::DELTA_S)] * v,
        l_beta,
        l_p,
        l_r,
        l_delta_vt,
        l_delta_s,
        n_beta,
        n_p,
        n_r,
        n_delta_vt,
        n_delta_s,
    }))
}
