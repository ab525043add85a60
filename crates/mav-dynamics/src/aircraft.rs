//! The 6-DOF model of a rigid aircraft (thesis eqs 3.17-3.22), flat earth, constant gravity.
//!
//! ```text
//! m (v' + w x v) = F_aero + F_thrust + C_bn [0, 0, m g]          (3.17-3.19)
//! I w' + w x (I w) = M_aero (incl. motor torque)                 (3.20-3.22, Ixz included)
//! p'_ned = C_nb v,   q' = q (x) [0, w] / 2                       (kinematics, quaternion)
//! air-relative: v_r = v - C_bn W_ned - v_gust,   w_r = w - w_gust
//! V = |v_r|, alpha = atan2(w_r, u_r), beta = asin(v_r / V)
//! thrust: T along body x
//! ```

use mav_aero::{AeroInput, AeroModel, AeroOutput, AirData, MassProperties, Surfaces};
use nalgebra::{Matrix3, SVector, Vector3};

use crate::DynamicsError;
use crate::environment::{Atmosphere, WindField, WindSample};
use crate::frames::{Body, Vec3};
use crate::integrate::System;
use crate::state::{AirRelative, State, StateVector};

/// Standard gravity used by the thesis, m/s^2 (ch.3 sec.2.1).
pub const THESIS_GRAVITY_MPS2: f64 = 9.81;

/// The aircraft's inputs, held over a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Surface deflections.
    pub surfaces: Surfaces,
    /// Thrust along body x, N.
    pub thrust_n: f64,
}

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
}

/// A rigid aircraft in an atmosphere and a wind: a [`System`] of the 13-element state.
#[derive(Debug, Clone)]
pub struct Aircraft<A, W, E> {
    aero: A,
    mass: MassProperties,
    inertia: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
    inv_mass: f64,
    wind: W,
    atmosphere: E,
    gravity_mps2: f64,
}

impl<A: AeroModel, W: WindField, E: Atmosphere> Aircraft<A, W, E> {
    /// An aircraft with the thesis's gravity (9.81 m/s^2).
    pub fn new(aero: A, mass: MassProperties, wind: W, atmosphere: E) -> Self {
        let inertia = Matrix3::from_fn(|r, c| mass.inertia().matrix()[r][c]);
        // Validated positive definite by `Inertia::new`, so the inverse exists.
        let inertia_inv = inertia.try_inverse().unwrap_or_else(Matrix3::identity);
        Aircraft {
            aero,
            mass,
            inertia,
            inertia_inv,
            inv_mass: 1.0 / mass.mass_kg(),
            wind,
            atmosphere,
            gravity_mps2: THESIS_GRAVITY_MPS2,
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
            inertia: self.inertia,
            inertia_inv: self.inertia_inv,
            inv_mass: self.inv_mass,
            wind,
            atmosphere: self.atmosphere,
            gravity_mps2: self.gravity_mps2,
        }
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
        let (qw, qx, qy, qz) = (x[6], x[7], x[8], x[9]);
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
        let position = Vec3::new(x[0], x[1], x[2]);
        let v = Vector3::new(x[3], x[4], x[5]);
        let w = Vector3::new(x[10], x[11], x[12]);
        let wind = self.wind.sample(t_s, &position);
        let wind_ned = wind.mean_ned.vector();
        let v_rel = v - (wind_ned + k.tr_mul(wind_ned) * s) - wind.gust_body.vector();
        let w_rel = w - wind.gust_rates_body.vector();
        // alpha, beta and their sines and cosines from the velocity (no trigonometric calls).
        let (air, angles) = AirRelative::with_flow_angles(Vec3::<Body>::from_vector(v_rel));
        let density = self.atmosphere.density_kgpm3(-x[2]);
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
        let f = aero.wrench.force_n;
        // Gravity in body axes: g times the third row of C_nb (off the aerodynamic path).
        let g = self.gravity_mps2;
        let gravity_body = Vector3::new(g * c_nb[(2, 0)], g * c_nb[(2, 1)], g * c_nb[(2, 2)]);
        // The aerodynamic force last: the thrust, gravity and w x v terms do not wait for it.
        let other = Vector3::new(u.thrust_n * self.inv_mass, 0.0, 0.0) + gravity_body - w.cross(&v);
        let v_dot = Vector3::new(f.x, f.y, f.z) * self.inv_mass + other;
        let mo = aero.wrench.moment_nm;
        let moment = Vector3::new(mo.x, mo.y, mo.z);
        // I^-1 (M - w x I w), with I^-1 M and I^-1 (w x I w) apart: the gyroscopic part does
        // not wait for the aerodynamic moment.
        let gyro = self.inertia_inv * w.cross(&(self.inertia * w));
        let w_dot = self.inertia_inv * moment - gyro;
        let p_dot = c_nb * v;
        // q' = 1/2 q (x) [0, w]
        let q_dot = [
            0.5 * (-qx * w.x - qy * w.y - qz * w.z),
            0.5 * (qw * w.x + qy * w.z - qz * w.y),
            0.5 * (qw * w.y - qx * w.z + qz * w.x),
            0.5 * (qw * w.z + qx * w.y - qy * w.x),
        ];
        let dx = SVector::<f64, 13>::from_column_slice(&[
            p_dot.x, p_dot.y, p_dot.z, v_dot.x, v_dot.y, v_dot.z, q_dot[0], q_dot[1], q_dot[2],
            q_dot[3], w_dot.x, w_dot.y, w_dot.z,
        ]);
        let outputs = Outputs {
            air,
            wind,
            density_kgpm3: density,
            aero,
            accelerations: [v_dot.x, v_dot.y, v_dot.z, w_dot.x, w_dot.y, w_dot.z],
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

impl<A: AeroModel, W: WindField, E: Atmosphere> System<13> for Aircraft<A, W, E> {
    type Input = Controls;
    #[inline]
    fn derivative(
        &self,
        t_s: f64,
        x: &StateVector,
        u: &Controls,
    ) -> Result<StateVector, DynamicsError> {
        self.evaluate(t_s, x, u).map(|(dx, _)| dx)
    }
}
