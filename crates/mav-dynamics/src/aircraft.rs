//! The 6-DOF model of a rigid aircraft (thesis eqs 3.17-3.22), flat earth, constant gravity.
//!
//! ```text
//! m (v' + w x v) = F_aero + F_thrust + C_bn [0, 0, m g]          (3.17-3.19)
//! I w' + w x (I w) = M_aero (incl. motor torque)                 (3.20-3.22, Ixz included)
//! p'_ned = C_nb v,   q' = q (x) [0, w] / 2                       (kinematics, quaternion)
//! air-relative: v_r = v - C_bn W_ned - v_gust,   w_r = w - w_gust
//! V = |v_r|, alpha = atan2(w_r, u_r), beta = asin(v_r / V)
//! thrust: T along body x
//! ground contact (optional, crate::contact): F_aero += F_contact, M_aero += M_contact
//! ```

use mav_aero::{AeroInput, AeroModel, AeroOutput, AirData, MassProperties};
use nalgebra::{Matrix3, Vector3};

use crate::DynamicsError;
use crate::contact::{ContactWrench, GroundContact};
use crate::environment::{Atmosphere, WindField, WindSample};
use crate::frames::{Body, Ned, Vec3};
use crate::integrate::System;
use crate::state::{AirRelative, State, StateVector};

/// Standard gravity used by the thesis, m/s^2 (ch.3 sec.2.1).
pub const THESIS_GRAVITY_MPS2: f64 = 9.81;

// `Aircraft::evaluate` writes the derivative as one array in this layout.
const _: () = assert!(
    State::POSITION == 0
        && State::VELOCITY == 3
        && State::ATTITUDE == 6
        && State::RATES == 10
        && State::LEN == 13
);

/// The aircraft's inputs, held over a step (the workspace's one control-input type).
pub use mav_frames::Controls;

/// Everything the model computes at one state besides the derivative.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    /// Air-relative velocity, airspeed, alpha, beta.
    pub air: AirRelative,
    /// The wind that acted.
    pub wind: WindSample,
    /// Density, kg/m^3.
    pub density_kgpm3: f64,
    /// The aerodynamic result (wrench incl. motor torque, envelope flags).
    pub aero: AeroOutput,
    /// Body accelerations [u', v', w'] (m/s^2) and [p', q', r'] (rad/s^2).
    pub accelerations: [f64; 6],
    /// The ground-contact wrench (zero without a [`GroundContact`], or in the air).
    pub contact: ContactWrench,
}

impl Outputs {
    /// The aerodynamic input of these air data with `controls` and the body rates relative to
    /// the air `rates_radps` (`[p, q, r]`, rad/s; zero for a point's derivatives without its
    /// rate terms): what the trims and the linearisation ask the aerodynamic model at a state.
    #[must_use]
    pub fn aero_input(&self, controls: &Controls, rates_radps: [f64; 3]) -> AeroInput {
        AeroInput {
            air: AirData {
                airspeed_mps: self.air.airspeed_mps,
                alpha_rad: self.air.alpha_rad,
                beta_rad: self.air.beta_rad,
                density_kgpm3: self.density_kgpm3,
                p_radps: rates_radps[0],
                q_radps: rates_radps[1],
                r_radps: rates_radps[2],
            },
            surfaces: controls.surfaces,
            thrust_n: controls.thrust_n,
        }
    }
}

/// A rigid aircraft in an atmosphere and a wind: a [`System`] of the 13-element state.
#[derive(Debug, Clone)]
pub struct Aircraft<A, W, E> {
    aero: A,
    mass: MassProperties,
    rates: RateEquations,
    inv_mass: f64,
    wind: W,
    atmosphere: E,
    gravity_mps2: f64,
    ground: Option<GroundContact>,
}

impl<A: AeroModel, W: WindField, E: Atmosphere> Aircraft<A, W, E> {
    /// An aircraft with the thesis's gravity (9.81 m/s^2).
    pub fn new(aero: A, mass: MassProperties, wind: W, atmosphere: E) -> Self {
        Aircraft {
            aero,
            mass,
            rates: RateEquations::new(mass.inertia()),
            inv_mass: 1.0 / mass.mass_kg(),
            wind,
            atmosphere,
            gravity_mps2: THESIS_GRAVITY_MPS2,
            ground: None,
        }
    }

    /// The same aircraft with another gravity.
    ///
    /// # Errors
    /// A non-finite or negative gravity.
    pub fn with_gravity(mut self, gravity_mps2: f64) -> Result<Self, DynamicsError> {
        if !(gravity_mps2.is_finite() && gravity_mps2 >= 0.0) {
            return Err(DynamicsError::BadParameter {
                name: "gravity_mps2",
                value: gravity_mps2,
            });
        }
        self.gravity_mps2 = gravity_mps2;
        Ok(self)
    }

    /// The same aircraft in another wind.
    pub fn with_wind<W2: WindField>(self, wind: W2) -> Aircraft<A, W2, E> {
        Aircraft {
            aero: self.aero,
            mass: self.mass,
            rates: self.rates,
            inv_mass: self.inv_mass,
            wind,
            atmosphere: self.atmosphere,
            gravity_mps2: self.gravity_mps2,
            ground: self.ground,
        }
    }

    /// The same aircraft with a ground contact: its force and moment join the aerodynamic
    /// wrench, and [`simulate`](crate::simulate) reports touchdowns and lift-offs instead of
    /// stopping at [`SimOptions::ground_altitude_m`](crate::SimOptions::ground_altitude_m).
    pub fn with_ground_contact(mut self, ground: GroundContact) -> Self {
        self.ground = Some(ground);
        self
    }

    /// The same aircraft without a ground contact (the default).
    pub fn without_ground_contact(mut self) -> Self {
        self.ground = None;
        self
    }

    /// The ground contact, if any.
    pub fn ground_contact(&self) -> Option<&GroundContact> {
        self.ground.as_ref()
    }

    /// The aerodynamic model.
    pub fn aero(&self) -> &A {
        &self.aero
    }
    /// Mass properties.
    pub fn mass(&self) -> &MassProperties {
        &self.mass
    }
    /// The wind field.
    pub fn wind(&self) -> &W {
        &self.wind
    }
    /// The atmosphere.
    pub fn atmosphere(&self) -> &E {
        &self.atmosphere
    }
    /// Gravity, m/s^2.
    pub fn gravity_mps2(&self) -> f64 {
        self.gravity_mps2
    }

    /// Derivative and outputs at a state.
    ///
    /// # Errors
    /// [`DynamicsError::Aero`] if the aerodynamic model refuses the evaluation.
    #[inline(always)]
    pub fn evaluate(
        &self,
        t_s: f64,
        x: &StateVector,
        u: &Controls,
    ) -> Result<(StateVector, Outputs), DynamicsError> {
        // The quaternion is used as stored (body -> NED, scalar first); the kinematics keep it
        // close to unit length and the driver can renormalise between steps.
        let (p0, v0, q0, w0) = (
            State::POSITION,
            State::VELOCITY,
            State::ATTITUDE,
            State::RATES,
        );
        let (qw, qx, qy, qz) = (x[q0], x[q0 + 1], x[q0 + 2], x[q0 + 3]);
        let n2 = qw * qw + qx * qx + qy * qy + qz * qz;
        let s = if n2 > 0.0 { 1.0 / n2 } else { 1.0 };
        // C_nb = I + s K of a (possibly slightly non-unit) quaternion, normalised in the formula
        // (s = 1 / |q|^2): the products with K do not wait for the division.
        let k = Matrix3::new(
            -2.0 * (qy * qy + qz * qz),
            2.0 * (qx * qy - qw * qz),
            2.0 * (qx * qz + qw * qy),
            2.0 * (qx * qy + qw * qz),
            -2.0 * (qx * qx + qz * qz),
            2.0 * (qy * qz - qw * qx),
            2.0 * (qx * qz - qw * qy),
            2.0 * (qy * qz + qw * qx),
            -2.0 * (qx * qx + qy * qy),
        );
        let c_nb = Matrix3::identity() + k * s;
        let position = Vec3::<Ned>::new(x[p0], x[p0 + 1], x[p0 + 2]);
        let v = Vector3::new(x[v0], x[v0 + 1], x[v0 + 2]);
        let w = Vector3::new(x[w0], x[w0 + 1], x[w0 + 2]);
        let wind = self.wind.sample(t_s, &position);
        let wind_ned = wind.mean_ned.vector();
        let v_rel = v - (wind_ned + k.tr_mul(wind_ned) * s) - wind.gust_body.vector();
        let w_rel = w - wind.gust_rates_body.vector();
        // alpha, beta and their sines and cosines from the velocity (no trigonometric calls).
        let (air, angles) = AirRelative::with_flow_angles(Vec3::<Body>::from_vector(v_rel));
        let density = self.atmosphere.density_kgpm3(-position.down());
        let input = AeroInput {
            air: AirData {
                airspeed_mps: air.airspeed_mps,
                alpha_rad: air.alpha_rad,
                beta_rad: air.beta_rad,
                density_kgpm3: density,
                p_radps: w_rel.x,
                q_radps: w_rel.y,
                r_radps: w_rel.z,
            },
            surfaces: u.surfaces,
            thrust_n: u.thrust_n,
        };
        let aero = self
            .aero
            .evaluate_with_angles(&input, &angles)
            .map_err(|source| DynamicsError::Aero {
                time_s: t_s,
                source,
            })?;
        let f = aero.wrench.force_n.vector();
        // Gravity in body axes: g times the third row of C_nb (off the aerodynamic path).
        let g = self.gravity_mps2;
        let gravity_body = Vector3::new(g * c_nb[(2, 0)], g * c_nb[(2, 1)], g * c_nb[(2, 2)]);
        // The aerodynamic force last: the thrust, gravity and w x v terms do not wait for it.
        let other = Vector3::new(u.thrust_n * self.inv_mass, 0.0, 0.0) + gravity_body - w.cross(&v);
        // Without a ground contact the arithmetic is exactly the contact-free model's.
        let (v_dot, w_dot, contact) = match &self.ground {
            None => (
                f * self.inv_mass + other,
                self.rates.rate_derivative(&w, &aero.wrench.moment_nm),
                ContactWrench::default(),
            ),
            Some(ground) => {
                let contact = ground.wrench(position.vector(), &c_nb, &v, &w);
                (
                    (f + contact.force_n.vector()) * self.inv_mass + other,
                    self.rates
                        .rate_derivative(&w, &(aero.wrench.moment_nm + contact.moment_nm)),
                    contact,
                )
            }
        };
        let p_dot = c_nb * v;
        // q' = 1/2 q (x) [0, w]
        let q_dot = [
            0.5 * (-qx * w.x - qy * w.y - qz * w.z),
            0.5 * (qw * w.x + qy * w.z - qz * w.y),
            0.5 * (qw * w.y - qx * w.z + qz * w.x),
            0.5 * (qw * w.z + qx * w.y - qy * w.x),
        ];
        // In the order of the state's index constants (checked at compile time at the top of this file).
        let dx = StateVector::from_column_slice(&[
            p_dot.x, p_dot.y, p_dot.z, v_dot.x, v_dot.y, v_dot.z, q_dot[0], q_dot[1], q_dot[2],
            q_dot[3], w_dot.x, w_dot.y, w_dot.z,
        ]);
        let outputs = Outputs {
            air,
            wind,
            density_kgpm3: density,
            aero,
            accelerations: [v_dot.x, v_dot.y, v_dot.z, w_dot.x, w_dot.y, w_dot.z],
            contact,
        };
        Ok((dx, outputs))
    }

    /// Outputs at a state (airspeed, alpha, beta, wind, aero, accelerations).
    ///
    /// # Errors
    /// As [`Aircraft::evaluate`].
    pub fn outputs(&self, t_s: f64, state: &State, u: &Controls) -> Result<Outputs, DynamicsError> {
        self.evaluate(t_s, &state.to_vector(), u).map(|(_, o)| o)
    }
}

/// The moment equations 3.20-3.22 solved for the body-rate derivatives, for an inertia tensor
/// with x-z symmetry (Ixy = Iyz = 0, the form `mav_aero::Inertia` holds):
///
/// ```text
/// p' = (c1 r + c2 p) q + c3 L + c4 N
/// q' = c5 p r - c6 (p^2 - r^2) + c7 M
/// r' = (c8 p - c2 r) q + c4 L + c9 N
/// ```
///
/// with `G = Ixx Izz - Ixz^2` and c1 = ((Iyy - Izz) Izz - Ixz^2) / G, c2 = (Ixx - Iyy + Izz) Ixz / G,
/// c3 = Izz / G, c4 = Ixz / G, c5 = (Izz - Ixx) / Iyy, c6 = Ixz / Iyy, c7 = 1 / Iyy,
/// c8 = (Ixx (Ixx - Iyy) + Ixz^2) / G, c9 = Ixx / G (Stevens, Lewis & Johnson, *Aircraft Control
/// and Simulation*, sec. 1.7). This is `I^-1 (M - w x I w)` to rounding, with 16 products
/// instead of 33.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RateEquations {
    c: [f64; 9],
}

impl RateEquations {
    fn new(inertia: &mav_aero::Inertia) -> Self {
        let (ixx, iyy, izz, ixz) = (inertia.ixx(), inertia.iyy(), inertia.izz(), inertia.ixz());
        // Positive definite (validated by `Inertia::new`): G > 0 and Iyy > 0.
        let g = ixx * izz - ixz * ixz;
        RateEquations {
            c: [
                ((iyy - izz) * izz - ixz * ixz) / g,
                (ixx - iyy + izz) * ixz / g,
                izz / g,
                ixz / g,
                (izz - ixx) / iyy,
                ixz / iyy,
                1.0 / iyy,
                (ixx * (ixx - iyy) + ixz * ixz) / g,
                ixx / g,
            ],
        }
    }

    /// `[p', q', r']` from the body rates and the moment `[L, M, N]`.
    #[inline(always)]
    fn rate_derivative(&self, w: &Vector3<f64>, moment: &Vec3<Body>) -> Vector3<f64> {
        let c = &self.c;
        let (p, q, r) = (w.x, w.y, w.z);
        let (l, m, n) = (moment.x(), moment.y(), moment.z());
        // The gyroscopic terms do not wait for the moment.
        Vector3::new(
            (c[0] * r + c[1] * p) * q + (c[2] * l + c[3] * n),
            (c[4] * p * r - c[5] * (p * p - r * r)) + c[6] * m,
            (c[7] * p - c[1] * r) * q + (c[3] * l + c[8] * n),
        )
    }
}

impl<A: AeroModel, W: WindField, E: Atmosphere> System<13> for Aircraft<A, W, E> {
    type Input = Controls;
    // Always inlined into the integrator's stages: called out of line, the derivative returns
    // its 13 values through memory with scalar stores, and the stage arithmetic reads them
    // back as 16-byte pairs that cannot be forwarded from the store buffer (each stage waits
    // for the stores to retire). Inlined: RK4 step -6 %, DP45 attempt -20 % (docs/performance.md).
    #[inline(always)]
    fn derivative(
        &self,
        t_s: f64,
        x: &StateVector,
        u: &Controls,
    ) -> Result<StateVector, DynamicsError> {
        self.evaluate(t_s, x, u).map(|(dx, _)| dx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        /// The c1..c9 form is `I^-1 (M - w x I w)` with the full tensor (Ixz of either sign).
        #[test]
        fn prop_rate_equations_are_the_inverse_inertia_form(
            ixx in 0.01f64..1.0, iyy in 0.01f64..1.0, izz in 0.01f64..1.0, k in -0.9f64..0.9,
            p in -5.0f64..5.0, q in -5.0f64..5.0, r in -5.0f64..5.0,
            l in -2.0f64..2.0, m in -2.0f64..2.0, n in -2.0f64..2.0,
        ) {
            let ixz = k * (ixx * izz).sqrt();
            let Ok(inertia) = mav_aero::Inertia::new(ixx, iyy, izz, ixz) else {
                return Ok(()); // outside the triangle inequality
            };
            let t = Matrix3::from_fn(|i, j| inertia.matrix()[i][j]);
            let w = Vector3::new(p, q, r);
            let want = t.try_inverse().unwrap() * (Vector3::new(l, m, n) - w.cross(&(t * w)));
            let got = RateEquations::new(&inertia)
                .rate_derivative(&w, &Vec3::new(l, m, n));
            let scale = 1.0 + want.norm();
            proptest::prop_assert!((got - want).norm() <= 1e-12 * scale, "{got} vs {want}");
        }
    }
}
