//! Ground contact: points fixed in body axes that meet a flat ground plane through a
//! spring-damper normal force and a regularised Coulomb friction (the tail-sitter resting on
//! its tail, as the prototype rests on the table in thesis ch.5 sec.3).
//!
//! ```text
//! point i at r_i (body axes, from the c.g.):
//!   position      p_i = p + C_nb r_i                 (NED)
//!   velocity      v_i = C_nb (v + w x r_i)           (NED)
//!   penetration   d_i = p_i,down - d_ground          (d_ground = -ground altitude)
//! when d_i > 0:
//!   normal        N_i = max(0, k d_i + c d_i')       (d_i' = v_i,down; never pulls)
//!   friction      F_t,i = -mu N_i v_t,i / sqrt(|v_t,i|^2 + v_s^2)   (v_t = [v_north, v_east])
//!   force (NED)   F_i = [F_t,i, -N_i]
//! wrench at the c.g.:  F = sum C_bn F_i,   M = sum r_i x C_bn F_i
//! stored energy        E_s = sum over d_i > 0 of k d_i^2 / 2
//! ```
//!
//! The friction's magnitude is `mu N |v_t| / sqrt(|v_t|^2 + v_s^2) < mu N`: Coulomb's `mu N`
//! opposite the sliding velocity, smoothed over the velocity scale `v_s` so that the force is
//! continuous and the fixed-step integrators stay stable (`v_s` small against the sliding
//! speeds, large enough that `mu N h / (v_s m)` stays below RK4's limit; docs/vtol.md, "Ground
//! contact").
//!
//! The contact takes energy and never gives it: with `E = T + V + E_s` (kinetic, potential,
//! springs), `E' = -c d'^2 - mu N |v_t|^2 / sqrt(|v_t|^2 + v_s^2) <= 0` per point in contact
//! (and `E' = k d d' < 0` when the clamp holds `N` at zero).

use nalgebra::{Matrix3, Vector3};

use crate::DynamicsError;
use crate::frames::{Body, Ned, Vec3};
use crate::state::State;

/// Most contact points a [`GroundContact`] holds (they live in a fixed array: no allocation).
pub const MAX_CONTACT_POINTS: usize = 8;

/// The material of the contact, the same at every point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParameters {
    /// Normal stiffness of one point, N/m (positive).
    pub stiffness_npm: f64,
    /// Normal damping of one point, N s/m (zero or positive).
    pub damping_nspm: f64,
    /// Coulomb friction coefficient (zero or positive).
    pub friction_coefficient: f64,
    /// Velocity scale of the friction's regularisation, m/s (positive).
    pub friction_velocity_mps: f64,
}

/// The thesis tail-sitter's contact: assumptions G1-G4 of docs/vtol.md, "Ground contact".
///
/// * G2 stiffness: 375 N/m per point, so that the weight `m g = 0.4587 * 9.81 = 4.4998 N`
///   (mass of the preset, `mav_aero::thesis`; g of thesis ch.3 sec.2.1) on 4 points deflects
///   them by `m g / (4 k) = 3.0 mm`.
/// * G3 damping: 13.1 N s/m per point, critical for the vertical mode,
///   `c = 2 sqrt(k m / 4) = 2 sqrt(375 * 0.114675) = 13.115`.
/// * G4 friction: `mu = 0.5` (a plastic edge on a table), regularised over 0.1 m/s.
pub const THESIS_CONTACT: ContactParameters = ContactParameters {
    stiffness_npm: 375.0,
    damping_nspm: 13.1,
    friction_coefficient: 0.5,
    friction_velocity_mps: 0.1,
};

/// Assumption G1: the thesis tail-sitter rests on 4 points 0.17 m behind the c.g. along body
/// -x (the duct exit and the tail tips; the thesis gives no c.g. position), on a ring of
/// radius 0.1 m (the duct's "about 20 cm" diameter of thesis ch.3, with its duct-exit
/// correction, eqs 3.13-3.16), at the tails' 4 tips: +-y (horizontal tail) and +-z
/// (vertical tail).
pub const THESIS_CONTACT_POINTS_M: [[f64; 3]; 4] = [
    [-0.17, 0.1, 0.0],
    [-0.17, 0.0, 0.1],
    [-0.17, -0.1, 0.0],
    [-0.17, 0.0, -0.1],
];

/// The contact force and moment about the c.g. at one state, body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactWrench {
    /// Force, N.
    pub force_n: Vec3<Body>,
    /// Moment about the c.g., N m.
    pub moment_nm: Vec3<Body>,
    /// Points that penetrate the ground.
    pub points_in_contact: usize,
}

/// The lowest contact point of a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowestPoint {
    /// Its index in [`GroundContact::points`].
    pub index: usize,
    /// Its height above the ground plane, m (negative: it penetrates).
    pub height_m: f64,
}

/// Contact points fixed in body axes, their material and the ground plane: an optional part
/// of an [`Aircraft`](crate::Aircraft) ([`with_ground_contact`](crate::Aircraft::with_ground_contact)).
///
/// ```
/// use mav_dynamics::contact::GroundContact;
/// use mav_dynamics::frames::{Rot, Vec3};
/// use mav_dynamics::State;
/// let ground = GroundContact::thesis_tail_sitter();
/// // Tail down (pitch 90 deg: body x up), the tail tips 3 mm into the ground.
/// let state = State {
///     position_ned: Vec3::new(0.0, 0.0, -0.167),
///     velocity_body: Vec3::zeros(),
///     attitude: Rot::from_wxyz(0.5f64.sqrt(), 0.0, 0.5f64.sqrt(), 0.0),
///     rates_body: Vec3::zeros(),
/// };
/// let w = ground.wrench_at(&state);
/// assert_eq!(w.points_in_contact, 4);
/// assert!((w.force_n.x() - 4.0 * 375.0 * 0.003).abs() < 1e-9); // along body x: up
/// # Ok::<(), mav_dynamics::DynamicsError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundContact {
    points: [Vector3<f64>; MAX_CONTACT_POINTS],
    len: usize,
    parameters: ContactParameters,
    ground_down_m: f64,
}

impl GroundContact {
    /// Contact points (body axes, m, from the c.g.) of one material on the ground plane at
    /// `ground_altitude_m`.
    ///
    /// # Errors
    /// [`DynamicsError::ContactPointCount`] for no points or more than
    /// [`MAX_CONTACT_POINTS`]; [`DynamicsError::ContactPoint`] for a point with a NaN or
    /// infinite coordinate; [`DynamicsError::ContactParameter`] for a stiffness or friction
    /// velocity that is not positive and finite, a damping or friction coefficient that is
    /// negative or not finite, or a ground altitude that is not finite.
    pub fn new(
        points: &[Vec3<Body>],
        parameters: ContactParameters,
        ground_altitude_m: f64,
    ) -> Result<Self, DynamicsError> {
        if points.is_empty() || points.len() > MAX_CONTACT_POINTS {
            return Err(DynamicsError::ContactPointCount {
                count: points.len(),
                max: MAX_CONTACT_POINTS,
            });
        }
        let mut stored = [Vector3::zeros(); MAX_CONTACT_POINTS];
        for (index, (p, s)) in points.iter().zip(stored.iter_mut()).enumerate() {
            if !p.is_finite() {
                return Err(DynamicsError::ContactPoint {
                    index,
                    position_m: p.to_array(),
                });
            }
            *s = *p.vector();
        }
        let ContactParameters {
            stiffness_npm,
            damping_nspm,
            friction_coefficient,
            friction_velocity_mps,
        } = parameters;
        let positive = |name, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(DynamicsError::ContactParameter {
                    name,
                    value,
                    valid: "positive and finite",
                })
            }
        };
        let non_negative = |name, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(DynamicsError::ContactParameter {
                    name,
                    value,
                    valid: "zero or positive, finite",
                })
            }
        };
        positive("stiffness_npm", stiffness_npm)?;
        non_negative("damping_nspm", damping_nspm)?;
        non_negative("friction_coefficient", friction_coefficient)?;
        positive("friction_velocity_mps", friction_velocity_mps)?;
        if !ground_altitude_m.is_finite() {
            return Err(DynamicsError::ContactParameter {
                name: "ground_altitude_m",
                value: ground_altitude_m,
                valid: "finite",
            });
        }
        Ok(GroundContact {
            points: stored,
            len: points.len(),
            parameters,
            ground_down_m: -ground_altitude_m,
        })
    }

    /// `count` points evenly spaced on a ring of `radius_m` about body x, at `x_m` along it
    /// (the first on +y, then towards +z), of one material on the ground plane at
    /// `ground_altitude_m`.
    ///
    /// # Errors
    /// As [`GroundContact::new`] (a non-finite radius or station gives a non-finite point).
    pub fn ring(
        count: usize,
        radius_m: f64,
        x_m: f64,
        parameters: ContactParameters,
        ground_altitude_m: f64,
    ) -> Result<Self, DynamicsError> {
        if count == 0 || count > MAX_CONTACT_POINTS {
            return Err(DynamicsError::ContactPointCount {
                count,
                max: MAX_CONTACT_POINTS,
            });
        }
        let mut points = [Vec3::<Body>::zeros(); MAX_CONTACT_POINTS];
        for (i, p) in points.iter_mut().take(count).enumerate() {
            let (s, c) = (core::f64::consts::TAU * i as f64 / count as f64).sin_cos();
            *p = Vec3::new(x_m, radius_m * c, radius_m * s);
        }
        Self::new(&points[..count], parameters, ground_altitude_m)
    }

    /// The thesis tail-sitter on the ground at altitude 0: the points of
    /// [`THESIS_CONTACT_POINTS_M`] (assumption G1) with [`THESIS_CONTACT`] (G2-G4).
    pub fn thesis_tail_sitter() -> Self {
        let mut points = [Vector3::zeros(); MAX_CONTACT_POINTS];
        for (p, q) in points.iter_mut().zip(THESIS_CONTACT_POINTS_M) {
            *p = Vector3::from(q);
        }
        GroundContact {
            points,
            len: THESIS_CONTACT_POINTS_M.len(),
            parameters: THESIS_CONTACT,
            ground_down_m: 0.0,
        }
    }

    /// The same contact on a ground plane at another altitude.
    ///
    /// # Errors
    /// [`DynamicsError::ContactParameter`] for a non-finite altitude.
    pub fn with_ground_altitude(mut self, ground_altitude_m: f64) -> Result<Self, DynamicsError> {
        if !ground_altitude_m.is_finite() {
            return Err(DynamicsError::ContactParameter {
                name: "ground_altitude_m",
                value: ground_altitude_m,
                valid: "finite",
            });
        }
        self.ground_down_m = -ground_altitude_m;
        Ok(self)
    }

    /// The contact points, body axes from the c.g., m.
    pub fn points(&self) -> impl ExactSizeIterator<Item = Vec3<Body>> + '_ {
        self.points[..self.len]
            .iter()
            .map(|p| Vec3::from_vector(*p))
    }
    /// How many points.
    pub fn len(&self) -> usize {
        self.len
    }
    /// Always false (a contact has at least one point).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The material.
    pub fn parameters(&self) -> &ContactParameters {
        &self.parameters
    }
    /// Altitude of the ground plane, m.
    pub fn ground_altitude_m(&self) -> f64 {
        -self.ground_down_m
    }

    /// The deflection of each point when `n` points carry a weight `m g` evenly,
    /// `m g / (n k)`, m.
    pub fn static_deflection_m(&self, mass_kg: f64, gravity_mps2: f64) -> f64 {
        mass_kg * gravity_mps2 / (self.len as f64 * self.parameters.stiffness_npm)
    }

    /// The contact wrench at a state (body axes, about the c.g.).
    pub fn wrench_at(&self, state: &State) -> ContactWrench {
        let c_nb = state.attitude.dcm();
        self.wrench(
            state.position_ned.vector(),
            &c_nb,
            state.velocity_body.vector(),
            state.rates_body.vector(),
        )
    }

    /// The contact wrench from the position (NED), `C_nb`, the body velocity and the body
    /// rates (the module's equations; no allocation, at most [`MAX_CONTACT_POINTS`] points).
    #[inline]
    pub(crate) fn wrench(
        &self,
        position_ned: &Vector3<f64>,
        c_nb: &Matrix3<f64>,
        v_body: &Vector3<f64>,
        w_body: &Vector3<f64>,
    ) -> ContactWrench {
        let ContactParameters {
            stiffness_npm: k,
            damping_nspm: c,
            friction_coefficient: mu,
            friction_velocity_mps: vs,
        } = self.parameters;
        let down_row = c_nb.row(2);
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        let mut in_contact = 0;
        for r in &self.points[..self.len] {
            let depth = position_ned.z + down_row.dot(&r.transpose()) - self.ground_down_m;
            if depth <= 0.0 {
                continue;
            }
            in_contact += 1;
            let v_ned = c_nb * (v_body + w_body.cross(r));
            let normal = (k * depth + c * v_ned.z).max(0.0);
            let slide = mu * normal / (v_ned.x * v_ned.x + v_ned.y * v_ned.y + vs * vs).sqrt();
            let f_ned = Vector3::new(-slide * v_ned.x, -slide * v_ned.y, -normal);
            let f_body = c_nb.tr_mul(&f_ned);
            force += f_body;
            moment += r.cross(&f_body);
        }
        ContactWrench {
            force_n: Vec3::from_vector(force),
            moment_nm: Vec3::from_vector(moment),
            points_in_contact: in_contact,
        }
    }

    /// The lowest point of a state and its height above the ground plane.
    pub fn lowest_point(&self, state: &State) -> LowestPoint {
        self.lowest(&state.position_ned, &state.attitude.dcm())
    }

    #[inline]
    pub(crate) fn lowest(&self, position_ned: &Vec3<Ned>, c_nb: &Matrix3<f64>) -> LowestPoint {
        let down_row = c_nb.row(2);
        let mut lowest = LowestPoint {
            index: 0,
            height_m: f64::INFINITY,
        };
        for (index, r) in self.points[..self.len].iter().enumerate() {
            let height = self.ground_down_m - position_ned.down() - down_row.dot(&r.transpose());
            if height < lowest.height_m {
                lowest = LowestPoint {
                    index,
                    height_m: height,
                };
            }
        }
        lowest
    }

    /// Energy stored in the springs of the points that penetrate, `sum k d^2 / 2`, J.
    pub fn stored_energy_j(&self, state: &State) -> f64 {
        let c_nb = state.attitude.dcm();
        let down_row = c_nb.row(2);
        let k = self.parameters.stiffness_npm;
        self.points[..self.len]
            .iter()
            .map(|r| {
                let d =
                    state.position_ned.down() + down_row.dot(&r.transpose()) - self.ground_down_m;
                if d > 0.0 { 0.5 * k * d * d } else { 0.0 }
            })
            .sum()
    }
}

/// Pitch and roll of `C_nb` (3-2-1), rad, accurate through pitch +-90 deg: pitch =
/// `atan2(-C_20, sqrt(C_21^2 + C_22^2))` (no `asin` of a number near 1), roll =
/// `atan2(C_21, C_22)`, set to 0 within [`GIMBAL_LOCK_EPS`](crate::frames::GIMBAL_LOCK_EPS)
/// of +-90 deg pitch (`1 - |C_20|` below it), where roll and yaw are one rotation, as
/// [`Euler321::from_dcm`](crate::frames::Euler321::from_dcm) does.
pub fn pitch_roll_rad(c_nb: &Matrix3<f64>) -> (f64, f64) {
    let (c20, c21, c22) = (c_nb[(2, 0)], c_nb[(2, 1)], c_nb[(2, 2)]);
    let pitch = (-c20).atan2(c21.hypot(c22));
    let roll = if 1.0 - c20.abs() < crate::frames::GIMBAL_LOCK_EPS {
        0.0
    } else {
        c21.atan2(c22)
    };
    (pitch, roll)
}

/// Most [`ContactEvent`]s one [`Recording`](crate::Recording) keeps; later ones are counted
/// in [`Recording::contact_events_dropped`](crate::Recording::contact_events_dropped).
pub const MAX_CONTACT_EVENTS: usize = 1024;

/// Whether a [`ContactEvent`] begins or ends a contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactEventKind {
    /// The first point reaches the ground.
    Touchdown,
    /// The last point leaves it.
    LiftOff,
}

/// A touchdown or lift-off found by [`simulate`](crate::simulate) (a change between no
/// point and some point in the ground over one physics step).
///
/// `time_s` is the instant the point crossed the ground plane, interpolated linearly in its
/// height over the physics step; the speed is the c.g.'s at that instant, from the end of the
/// step that is off the ground (the state before a touchdown, after a lift-off) and its
/// acceleration (`v + a (t_cross - t_free)`, exact in free fall); the attitude is that
/// state's (at most one physics step away).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactEvent {
    /// Touchdown or lift-off.
    pub kind: ContactEventKind,
    /// Time, s.
    pub time_s: f64,
    /// The point that touched first (touchdown) or left last (lift-off), an index of
    /// [`GroundContact::points`].
    pub point: usize,
    /// Vertical speed of the c.g., m/s, positive down.
    pub vertical_speed_mps: f64,
    /// Pitch (3-2-1), rad, from [`pitch_roll_rad`].
    pub pitch_rad: f64,
    /// Roll (3-2-1), rad, from [`pitch_roll_rad`].
    pub roll_rad: f64,
}

impl core::fmt::Display for ContactEvent {
    /// `touchdown at 12.30 s: 0.42 m/s down, pitch 88.1 deg, roll 0.3 deg (point 2)`.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let kind = match self.kind {
            ContactEventKind::Touchdown => "touchdown",
            ContactEventKind::LiftOff => "lift-off",
        };
        let (speed, way) = if self.vertical_speed_mps >= 0.0 {
            (self.vertical_speed_mps, "down")
        } else {
            (-self.vertical_speed_mps, "up")
        };
        write!(
            f,
            "{kind} at {:.2} s: {speed:.2} m/s {way}, pitch {:.1} deg, roll {:.1} deg (point {})",
            self.time_s,
            self.pitch_rad.to_degrees(),
            self.roll_rad.to_degrees(),
            self.point
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_ring_of_four_is_the_thesis_points() {
        let ring = GroundContact::ring(4, 0.1, -0.17, THESIS_CONTACT, 0.0).unwrap();
        let preset = GroundContact::thesis_tail_sitter();
        for (a, b) in ring.points().zip(preset.points()) {
            assert!((a.vector() - b.vector()).norm() < 1e-15, "{a:?} vs {b:?}");
        }
        assert_eq!(ring.len(), 4);
    }
}
