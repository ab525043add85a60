//! The 13-element rigid-body state and its derived outputs.
//!
//! ```text
//! index  0..3   position_ned   [north, east, down], m
//!        3..6   velocity_body  [u, v, w], m/s (inertial velocity in body axes)
//!        6..10  attitude       quaternion body -> NED, [w, x, y, z] (scalar first)
//!       10..13  rates_body     [p, q, r], rad/s
//! ```

use mav_aero::{AirAngles, FlowAngles};
use nalgebra::SVector;

use crate::frames::{Body, Euler321, Ned, Rot, Vec3};

/// The state as a vector.
pub type StateVector = SVector<f64, 13>;

/// The rigid-body state: position, velocity, attitude, rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Position of the c.g., NED, m.
    pub position_ned: Vec3<Ned>,
    /// Inertial velocity of the c.g. in body axes (u, v, w), m/s.
    pub velocity_body: Vec3<Body>,
    /// Attitude: body -> NED.
    pub attitude: Rot<Body, Ned>,
    /// Body angular rates (p, q, r), rad/s.
    pub rates_body: Vec3<Body>,
}

impl State {
    /// Index of the north position.
    pub const POSITION: usize = 0;
    /// Index of u.
    pub const VELOCITY: usize = 3;
    /// Index of the quaternion's scalar part.
    pub const ATTITUDE: usize = 6;
    /// Index of p.
    pub const RATES: usize = 10;
    /// Length of the state vector.
    pub const LEN: usize = 13;
    /// Names of the vector's elements, in order.
    pub const FIELD_NAMES: [&'static str; 13] = [
        "position_ned.north",
        "position_ned.east",
        "position_ned.down",
        "velocity_body.u",
        "velocity_body.v",
        "velocity_body.w",
        "attitude.w",
        "attitude.x",
        "attitude.y",
        "attitude.z",
        "rates_body.p",
        "rates_body.q",
        "rates_body.r",
    ];

    /// The state as a vector (layout in the module docs).
    pub fn to_vector(&self) -> StateVector {
        let q = self.attitude.quaternion().quaternion();
        let (p, v, w) = (
            self.position_ned.vector(),
            self.velocity_body.vector(),
            self.rates_body.vector(),
        );
        StateVector::from_column_slice(&[
            p.x, p.y, p.z, v.x, v.y, v.z, q.w, q.i, q.j, q.k, w.x, w.y, w.z,
        ])
    }

    /// The state of a vector; the quaternion is normalised.
    pub fn from_vector(x: &StateVector) -> Self {
        let q = Self::ATTITUDE;
        State {
            position_ned: xyz(x, Self::POSITION),
            velocity_body: xyz(x, Self::VELOCITY),
            attitude: Rot::from_wxyz(x[q], x[q + 1], x[q + 2], x[q + 3]),
            rates_body: xyz(x, Self::RATES),
        }
    }

    /// Altitude above the flat-earth origin, m (= -down).
    pub fn altitude_m(&self) -> f64 {
        -self.position_ned.down()
    }

    /// Euler angles (3-2-1).
    pub fn euler(&self) -> Euler321 {
        self.attitude.to_euler()
    }

    /// Inertial velocity in NED, m/s.
    pub fn velocity_ned(&self) -> Vec3<Ned> {
        self.attitude * self.velocity_body
    }

    /// Ground track angle atan2(v_east, v_north), rad.
    pub fn ground_track_rad(&self) -> f64 {
        let v = self.velocity_ned();
        v.east().atan2(v.north())
    }

    /// Inertial flight-path angle asin(-v_down / |v|), rad (0 at rest).
    pub fn flight_path_rad(&self) -> f64 {
        let v = self.velocity_ned();
        let n = v.norm();
        if n > 0.0 {
            (-v.down() / n).clamp(-1.0, 1.0).asin()
        } else {
            0.0
        }
    }
}

/// The three elements of `x` from index `k`, as a vector of frame `F`.
#[inline]
fn xyz<F>(x: &StateVector, k: usize) -> Vec3<F> {
    Vec3::new(x[k], x[k + 1], x[k + 2])
}

/// Air-relative quantities of a state in a wind.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AirRelative {
    /// Airspeed V, m/s.
    pub airspeed_mps: f64,
    /// Angle of attack atan2(w_r, u_r), rad.
    pub alpha_rad: f64,
    /// Sideslip asin(v_r / V) = atan2(v_r, sqrt(u_r^2 + w_r^2)), rad (0 at zero airspeed).
    pub beta_rad: f64,
    /// Air-relative velocity in body axes, m/s.
    pub velocity_body: Vec3<Body>,
}

impl AirRelative {
    /// From the air-relative body velocity.
    pub fn from_velocity(v: Vec3<Body>) -> Self {
        Self::with_flow_angles(v).0
    }

    /// From the air-relative body velocity, with the sines and cosines of alpha and beta
    /// (see [`AirAngles::from_body_velocity`]).
    #[inline(always)]
    pub fn with_flow_angles(v: Vec3<Body>) -> (Self, FlowAngles) {
        let a = AirAngles::from_body_velocity(v);
        let air = AirRelative {
            airspeed_mps: a.airspeed_mps,
            alpha_rad: a.alpha_rad,
            beta_rad: a.beta_rad,
            velocity_body: v,
        };
        (air, a.flow)
    }
}
