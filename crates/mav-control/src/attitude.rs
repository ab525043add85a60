//! Attitude control at any attitude, beyond the thesis: for hover and transition.
//!
//! The thesis's loops (Table 4.7) act on Euler angles, which are singular at the tail-sitter's
//! 90 deg pitch (roll and heading are not defined there). This controller works on the
//! rotation itself:
//!
//! ```text
//! q_e = q⁻¹ ⊗ q_ref                       body-axes rotation from the attitude to the reference
//! e   = 2 sign(w_e) [x_e, y_e, z_e]       its rotation vector for small errors, the shorter
//!                                         way round always (|e| ≤ 2, |rotation| ≤ pi)
//! omega_dem = clamp(K_att e, ±omega_max)  body-rate demand, rad/s
//! alpha_dem = K_rate (omega_dem − omega)  body angular-acceleration demand, rad/s²
//! M   = J alpha_dem + omega × (J omega)   body moment demand, N m (J: principal inertias)
//! delta_S, delta_HT, delta_VT = M_x / M_dS, M_y / M_dHT, M_z / M_dVT   (clamped)
//! ```
//!
//! The axes are the body's: x along the fuselage (in hover: up), y right, z down. Roll about
//! x is flown with the stators, pitch about y with the horizontal tail, yaw about z with the
//! vertical tail. `M_d*` is each surface's control power at the flight condition, N m per
//! rad, signed (in hover the tails and stators sit in the fan's exit flow,
//! `q_exit = T/(2A)`: docs/vtol.md); the caller takes it from the aerodynamic model. No
//! heap, no Euler angles, `Copy`.

use mav_frames::{Body, Ned, Rot, Surfaces, Vec3};

use crate::block::Limits;
use crate::error::{ControlError, Result, finite, positive};
use crate::math::sqrt;

/// Gains per body axis `[x, y, z]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeGains {
    /// Attitude error to body-rate demand `K_att`, 1/s.
    pub attitude_per_s: [f64; 3],
    /// Rate error to angular-acceleration demand `K_rate`, 1/s.
    pub rate_per_s: [f64; 3],
    /// Largest body-rate demand `omega_max`, rad/s.
    pub max_rate_rps: [f64; 3],
}

impl AttitudeGains {
    /// The same gains on every axis: a rate loop of bandwidth `rate_per_s` and an attitude
    /// loop `rate_per_s / separation` slower, rates within `max_rate_rps`.
    ///
    /// # Errors
    /// A value not finite and > 0.
    pub fn uniform(rate_per_s: f64, separation: f64, max_rate_rps: f64) -> Result<Self> {
        positive("attitude rate gain", rate_per_s)?;
        positive("attitude loop separation", separation)?;
        positive("attitude rate limit", max_rate_rps)?;
        let g = Self {
            attitude_per_s: [rate_per_s / separation; 3],
            rate_per_s: [rate_per_s; 3],
            max_rate_rps: [max_rate_rps; 3],
        };
        g.validate()?;
        Ok(g)
    }

    /// # Errors
    /// A gain or rate limit not finite and > 0.
    pub fn validate(&self) -> Result<()> {
        for k in 0..3 {
            positive("attitude gain", self.attitude_per_s[k])?;
            positive("attitude rate gain", self.rate_per_s[k])?;
            positive("attitude rate limit", self.max_rate_rps[k])?;
        }
        Ok(())
    }
}

/// The tilt-safe attitude controller; see the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeController {
    gains: AttitudeGains,
    inertia_kgm2: [f64; 3],
}

impl AttitudeController {
    /// A controller with `gains` for a vehicle of principal inertias `inertia_kgm2`
    /// (`[Ixx, Iyy, Izz]`, kg m²).
    ///
    /// # Errors
    /// As [`AttitudeGains::validate`]; an inertia not finite and > 0.
    pub fn new(gains: AttitudeGains, inertia_kgm2: [f64; 3]) -> Result<Self> {
        gains.validate()?;
        for i in inertia_kgm2 {
            positive("inertia", i)?;
        }
        Ok(Self {
            gains,
            inertia_kgm2,
        })
    }

    /// The gains.
    #[must_use]
    pub fn gains(&self) -> &AttitudeGains {
        &self.gains
    }

    /// The attitude error `e` (body axes, rad for small errors): twice the vector part of
    /// `q⁻¹ ⊗ q_ref`, its scalar part made non-negative, so the error points the shorter way
    /// round. Its norm is `2 sin(phi / 2)` for a rotation `phi` between the two attitudes.
    #[must_use]
    pub fn error(attitude: &Rot<Body, Ned>, reference: &Rot<Body, Ned>) -> [f64; 3] {
        let qe = attitude.quaternion().inverse() * reference.quaternion();
        let s = if qe.w < 0.0 { -2.0 } else { 2.0 };
        [s * qe.i, s * qe.j, s * qe.k]
    }

    /// The body angular-acceleration demand, rad/s² (`[0; 3]` for a non-finite rate).
    #[must_use]
    pub fn angular_acceleration(
        &self,
        attitude: &Rot<Body, Ned>,
        reference: &Rot<Body, Ned>,
        rates_rps: [f64; 3],
    ) -> [f64; 3] {
        if rates_rps.iter().any(|w| !w.is_finite()) {
            return [0.0; 3];
        }
        self.demand(attitude, reference, rates_rps)
    }

    /// The angular-acceleration demand for finite rates.
    fn demand(
        &self,
        attitude: &Rot<Body, Ned>,
        reference: &Rot<Body, Ned>,
        rates_rps: [f64; 3],
    ) -> [f64; 3] {
        let e = Self::error(attitude, reference);
        let g = &self.gains;
        core::array::from_fn(|k| {
            let w = (g.attitude_per_s[k] * e[k]).clamp(-g.max_rate_rps[k], g.max_rate_rps[k]);
            g.rate_per_s[k] * (w - rates_rps[k])
        })
    }

    /// The body moment demand, N m: `J alpha_dem + omega × (J omega)`.
    #[must_use]
    pub fn moment(
        &self,
        attitude: &Rot<Body, Ned>,
        reference: &Rot<Body, Ned>,
        rates_rps: [f64; 3],
    ) -> [f64; 3] {
        if rates_rps.iter().any(|w| !w.is_finite()) {
            return [0.0; 3];
        }
        let a = self.demand(attitude, reference, rates_rps);
        let j = self.inertia_kgm2;
        let w = Vec3::<Body>::new(rates_rps[0], rates_rps[1], rates_rps[2]);
        let h = Vec3::<Body>::new(j[0] * w.x(), j[1] * w.y(), j[2] * w.z());
        let gyro = w.cross(&h);
        [
            j[0] * a[0] + gyro.x(),
            j[1] * a[1] + gyro.y(),
            j[2] * a[2] + gyro.z(),
        ]
    }

    /// The surface increments for a moment demand: `M_x / M_dS`, `M_y / M_dHT`, `M_z / M_dVT`
    /// from the control powers `power_nm_per_rad` (`[stators, horizontal tail, vertical
    /// tail]`, signed, N m per rad), each clamped into its `limits` (`[delta_S, delta_HT,
    /// delta_VT]`, rad).
    ///
    /// # Errors
    /// [`ControlError::NotPositive`] for a control power of magnitude below 1e-9 N m per rad
    /// (the surface has no authority there: a hover without thrust), a non-finite one.
    pub fn surfaces(
        moment_nm: [f64; 3],
        power_nm_per_rad: [f64; 3],
        limits: [Limits; 3],
    ) -> Result<Surfaces> {
        let names = [
            "stator control power",
            "horizontal-tail control power",
            "vertical-tail control power",
        ];
        let mut d = [0.0; 3];
        for k in 0..3 {
            let p = finite(names[k], power_nm_per_rad[k])?;
            if p.abs() < 1e-9 {
                return Err(ControlError::NotPositive {
                    name: names[k],
                    value: p.abs(),
                });
            }
            let m = if moment_nm[k].is_finite() {
                moment_nm[k]
            } else {
                0.0
            };
            d[k] = limits[k].clamp(m / p);
        }
        Ok(Surfaces {
            delta_s_rad: d[0],
            delta_ht_rad: d[1],
            delta_vt_rad: d[2],
        })
    }
}

/// Hover position hold (beyond the thesis): the attitude reference that leans the thrust
/// (body x, up in hover) towards the horizontal acceleration a position loop asks for, for
/// [`AttitudeController`] to fly.
///
/// ```text
/// a   = k_p (p_ref − p) − k_v v             north, east; |a| ≤ g tan(tilt_max)
/// t   = (a_n, a_e, −g) / |…|                the thrust direction wanted, NED (up: −z)
/// x_h = R_hover e_x                         the hover's thrust direction
/// q   = normalise(1 + x_h · t, x_h × t)     the shortest rotation from x_h to t (no trig)
/// R_ref = q ⊗ R_hover
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoverHold {
    /// Position error to acceleration `k_p`, 1/s².
    pub position_per_s2: f64,
    /// Velocity to acceleration `k_v`, 1/s.
    pub velocity_per_s: f64,
    /// Largest lean of the thrust from the vertical, rad (below pi/2).
    pub max_tilt_rad: f64,
}

impl HoverHold {
    /// A second-order position loop of natural frequency `omega_rps` and damping `zeta`
    /// (`k_p = omega²`, `k_v = 2 zeta omega`), leaning at most `max_tilt_rad`.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn second_order(omega_rps: f64, zeta: f64, max_tilt_rad: f64) -> Result<Self> {
        let h = Self {
            position_per_s2: omega_rps * omega_rps,
            velocity_per_s: 2.0 * zeta * omega_rps,
            max_tilt_rad,
        };
        h.validate()?;
        Ok(h)
    }

    /// # Errors
    /// A gain not finite and > 0; a tilt limit outside (0, pi/2).
    pub fn validate(&self) -> Result<()> {
        positive("hover position gain", self.position_per_s2)?;
        positive("hover velocity gain", self.velocity_per_s)?;
        positive("hover tilt limit", self.max_tilt_rad)?;
        if self.max_tilt_rad >= core::f64::consts::FRAC_PI_2 {
            return Err(ControlError::OutOfRange {
                name: "hover tilt limit",
                value: self.max_tilt_rad,
                lo: 0.0,
                hi: core::f64::consts::FRAC_PI_2,
            });
        }
        Ok(())
    }

    /// The horizontal acceleration demand, north and east, m/s² (`[0; 2]` for a non-finite
    /// input), within `g tan(max_tilt)`.
    #[must_use]
    pub fn acceleration(
        &self,
        position_error_ne_m: [f64; 2],
        velocity_ne_mps: [f64; 2],
        gravity_mps2: f64,
    ) -> [f64; 2] {
        let inputs = [
            position_error_ne_m[0],
            position_error_ne_m[1],
            velocity_ne_mps[0],
            velocity_ne_mps[1],
            gravity_mps2,
        ];
        if inputs.iter().any(|x| !x.is_finite()) {
            return [0.0; 2];
        }
        let a = [
            self.position_per_s2 * position_error_ne_m[0]
                - self.velocity_per_s * velocity_ne_mps[0],
            self.position_per_s2 * position_error_ne_m[1]
                - self.velocity_per_s * velocity_ne_mps[1],
        ];
        let (s, c) = crate::math::sin_cos(self.max_tilt_rad);
        let max = gravity_mps2.abs() * s / c;
        let n = sqrt(a[0] * a[0] + a[1] * a[1]);
        if n > max {
            [a[0] * max / n, a[1] * max / n]
        } else {
            a
        }
    }

    /// The attitude reference: `hover` leaned so that its body x points along the thrust
    /// direction the acceleration demand needs (see the type's docs), and the demand.
    #[must_use]
    pub fn reference(
        &self,
        hover: &Rot<Body, Ned>,
        position_error_ne_m: [f64; 2],
        velocity_ne_mps: [f64; 2],
        gravity_mps2: f64,
    ) -> (Rot<Body, Ned>, [f64; 2]) {
        let a = self.acceleration(position_error_ne_m, velocity_ne_mps, gravity_mps2);
        let g = gravity_mps2.abs();
        let n = sqrt(a[0] * a[0] + a[1] * a[1] + g * g);
        if n == 0.0 {
            return (*hover, a);
        }
        let t = Vec3::<Ned>::new(a[0] / n, a[1] / n, -g / n);
        let x = *hover * Vec3::<Body>::new(1.0, 0.0, 0.0);
        let u = x.cross(&t);
        let w = 1.0 + x.dot(&t);
        if w < 1e-9 {
            // the thrust would have to turn half round: hold the hover attitude
            return (*hover, a);
        }
        let tilt = Rot::<Ned, Ned>::from_wxyz(w, u.x(), u.y(), u.z());
        (tilt * *hover, a)
    }
}
