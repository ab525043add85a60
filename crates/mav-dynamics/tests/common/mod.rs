//! Shared fixtures (also used by the benches through `#[path]`).
#![allow(dead_code, unreachable_pub)]

use mav_aero::thesis::thesis_mav;
use mav_aero::{AeroError, AeroInput, AeroModel, AeroOutput, ComponentBuildUp, Surfaces};
use mav_dynamics::environment::{ConstantDensity, ConstantWind};
use mav_dynamics::frames::{Euler321, Rot, Vec3};
use mav_dynamics::{Aircraft, Controls, State};

/// An aerodynamic model that produces nothing (free fall, torque-free body).
#[derive(Debug, Clone, Copy)]
pub struct NoAero;

impl AeroModel for NoAero {
    fn evaluate(&self, _input: &AeroInput) -> Result<AeroOutput, AeroError> {
        Ok(AeroOutput::default())
    }
}

/// Reconstructed level trim of thesis Table 3.1 (T 2.1941 N, alpha = theta 0.1677, dHT -0.052,
/// dS 0.0904; reconstructed digits 2.19422, 0.167697, -0.052021, 0.090391) at V = 15 m/s.
pub const LEVEL_TRIM: (f64, f64, f64, f64) = (2.19422, 0.167697, -0.052021, 0.090391);

/// The level trim as a state and controls at an altitude.
pub fn level_trim_state(altitude_m: f64) -> (State, Controls) {
    let (t, a, dht, ds) = LEVEL_TRIM;
    let state = State {
        position_ned: Vec3::new(0.0, 0.0, -altitude_m),
        velocity_body: Vec3::new(15.0 * a.cos(), 0.0, 15.0 * a.sin()),
        attitude: Rot::from_euler(Euler321 {
            roll_rad: 0.0,
            pitch_rad: a,
            yaw_rad: 0.0,
        }),
        rates_body: Vec3::zeros(),
    };
    let controls = Controls {
        surfaces: Surfaces {
            delta_ht_rad: dht,
            delta_vt_rad: 0.0,
            delta_s_rad: ds,
        },
        thrust_n: t,
    };
    (state, controls)
}

/// The thesis MAV in calm air at constant density.
pub fn thesis_aircraft() -> Aircraft<ComponentBuildUp, ConstantWind, ConstantDensity> {
    let v = thesis_mav();
    Aircraft::new(
        v.aero,
        v.mass,
        ConstantWind::default(),
        ConstantDensity::SEA_LEVEL,
    )
}
