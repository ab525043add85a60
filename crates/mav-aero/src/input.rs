//! What one evaluation takes: the air-relative flight condition, the surfaces and the thrust,
//! the flow angles' sines and cosines, and which of the inputs left the envelope.
//!
//! ```text
//! AeroInput = { air: AirData { V, alpha, beta, rho, p, q, r }, surfaces, thrust T }
//! air-relative body velocity (u, v, w) -> V, alpha = atan2(w, u), beta = asin(v / V)
//!                                         and their sines and cosines (AirAngles)
//! ```

use mav_frames::{Body, Surfaces, Vec3};
use serde::{Deserialize, Serialize};

/// Air-relative flight condition at the centre of gravity.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AirData {
    /// True airspeed V, m/s (>= 0).
    pub airspeed_mps: f64,
    /// Angle of attack of the duct axis, rad.
    pub alpha_rad: f64,
    /// Sideslip angle, rad.
    pub beta_rad: f64,
    /// Air density, kg/m^3.
    pub density_kgpm3: f64,
    /// Body roll rate relative to the air, rad/s.
    pub p_radps: f64,
    /// Body pitch rate relative to the air, rad/s.
    pub q_radps: f64,
    /// Body yaw rate relative to the air, rad/s.
    pub r_radps: f64,
}

/// Everything an aerodynamic evaluation depends on.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AeroInput {
    /// Air-relative flight condition.
    pub air: AirData,
    /// Surface deflections.
    pub surfaces: Surfaces,
    /// Fan thrust, N: the duct-exit flow depends on it.
    pub thrust_n: f64,
}

/// Which inputs of an evaluation lay outside the model's validity envelope (a bit set).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct EnvelopeFlags(u8);

impl EnvelopeFlags {
    /// Angle of attack outside the fits.
    pub const ALPHA: EnvelopeFlags = EnvelopeFlags(1);
    /// Sideslip outside the fits.
    pub const BETA: EnvelopeFlags = EnvelopeFlags(2);
    /// Horizontal-tail deflection (incidence) outside the fits.
    pub const DELTA_HT: EnvelopeFlags = EnvelopeFlags(4);
    /// Vertical-tail deflection (incidence) outside the fits.
    pub const DELTA_VT: EnvelopeFlags = EnvelopeFlags(8);
    /// Stator deflection outside the fits.
    pub const DELTA_S: EnvelopeFlags = EnvelopeFlags(16);
    /// Negative thrust (the duct law takes no induced velocity then).
    pub const THRUST: EnvelopeFlags = EnvelopeFlags(32);

    const NAMES: [&'static str; 6] = ["alpha", "beta", "delta_ht", "delta_vt", "delta_s", "thrust"];

    /// No input outside the envelope.
    pub fn is_inside(self) -> bool {
        self.0 == 0
    }

    /// Whether every flag of `other` is set.
    pub fn contains(self, other: EnvelopeFlags) -> bool {
        self.0 & other.0 == other.0
    }

    /// Names of the inputs that were outside.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        (0..Self::NAMES.len())
            .filter(move |k| self.0 & (1 << k) != 0)
            .map(|k| Self::NAMES[k])
    }

    #[inline]
    pub(crate) fn set_if(&mut self, flag: EnvelopeFlags, outside: bool) {
        if outside {
            self.0 |= flag.0;
        }
    }
}

/// Sines and cosines of the angle of attack and sideslip of an [`AirData`] (a 6-DOF model
/// evaluates the aerodynamics four times per RK4 step, and two `sin_cos` calls were a fifth of
/// it; [`AirAngles::from_body_velocity`] has them from the velocity without trigonometry).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowAngles {
    /// `(sin alpha, cos alpha)`.
    pub alpha: (f64, f64),
    /// `(sin beta, cos beta)`.
    pub beta: (f64, f64),
}

impl FlowAngles {
    /// From the angles themselves (two `sin_cos` calls).
    #[inline]
    pub fn from_angles(alpha_rad: f64, beta_rad: f64) -> Self {
        FlowAngles {
            alpha: alpha_rad.sin_cos(),
            beta: beta_rad.sin_cos(),
        }
    }
}

/// Airspeed, angle of attack and sideslip of an air-relative body velocity `(u, v, w)`, with
/// their sines and cosines:
///
/// ```text
/// V_xz = sqrt(u^2 + w^2),  V = sqrt(V_xz^2 + v^2)
/// alpha = atan2(w, u),     sin a = w / V_xz,  cos a = u / V_xz
/// beta = atan2(v, V_xz),   sin b = v / V,     cos b = V_xz / V    (= asin(v / V))
/// ```
///
/// `atan2` is evaluated in straight-line arithmetic: alpha within two units in the last place
/// of the platform's `atan2(w, u)`, beta within three of `atan2(v, V_xz)` (its ratio is formed
/// as `|v| (1 / V_xz^2) V_xz`, so that no division waits for the square root). At zero
/// airspeed both angles are 0; where the velocity has no x-z component the sines and cosines
/// come from the angles (alpha = atan2(0, 0), beta = +-pi/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirAngles {
    /// `V = |(u, v, w)|`, m/s.
    pub airspeed_mps: f64,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Sideslip, rad.
    pub beta_rad: f64,
    /// Their sines and cosines.
    pub flow: FlowAngles,
}

impl AirAngles {
    /// From the air-relative body velocity `(u, v, w)`, m/s (see the type's docs).
    // Always inlined, as are the build-up's entry points: with one codegen unit or fat LTO
    // the optimiser otherwise calls them out of line and an RK4 step of the 6-DOF model
    // slows by a third (docs/performance.md).
    #[inline(always)]
    pub fn from_body_velocity(velocity: Vec3<Body>) -> Self {
        let (u, v, w) = (velocity.x(), velocity.y(), velocity.z());
        let (u2, v2, w2) = (u * u, v * v, w * w);
        let vxz2 = u2 + w2;
        let speed2 = vxz2 + v2;
        let (vxz, speed) = (vxz2.sqrt(), speed2.sqrt());
        // 1 / sqrt(s) as (1 / s) sqrt(s): the division does not wait for the square root.
        let (inv_xz, inv_v) = ((1.0 / vxz2) * vxz, (1.0 / speed2) * speed);
        let alpha_rad = crate::trig::atan2_squared(w, u, w2, u2);
        // beta's ratio from 1 / V_xz: no division after the square root.
        let beta_rad = crate::trig::atan2_squared_inv(v, vxz, v2, vxz2, inv_xz);
        // 1 / V_xz^2 and 1 / V^2 finite and non-zero (the angles' sines and cosines otherwise).
        let flow = if vxz2 > 1e-300 && speed2 < 1e300 {
            FlowAngles {
                alpha: (w * inv_xz, u * inv_xz),
                beta: ((v * inv_v).clamp(-1.0, 1.0), (vxz * inv_v).min(1.0)),
            }
        } else {
            FlowAngles::from_angles(alpha_rad, beta_rad)
        };
        AirAngles {
            airspeed_mps: speed,
            alpha_rad,
            beta_rad,
            flow,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::AeroModel;

    proptest::proptest! {
        /// The velocity-derived angles are the platform's `atan2(w, u)`, `asin(v / V)`, and
        /// their sines and cosines give the model of the angles themselves:
        /// `evaluate_with_angles(from_body_velocity)` equals `evaluate` to rounding.
        #[test]
        fn prop_flow_angles_from_velocity_match_the_angles(
            u in -5.0f64..25.0, v in -5.0f64..5.0, w in -5.0f64..8.0,
            p in -1.0f64..1.0, q in -1.0f64..1.0, r in -1.0f64..1.0,
            thrust_n in 0.0f64..4.0,
        ) {
            let model = crate::thesis::thesis_mav().aero;
            let speed = (u * u + v * v + w * w).sqrt();
            proptest::prop_assume!(speed > 1e-3);
            let (alpha, beta) = (w.atan2(u), (v / speed).asin());
            let input = AeroInput {
                air: AirData {
                    airspeed_mps: speed,
                    alpha_rad: alpha,
                    beta_rad: beta,
                    density_kgpm3: 1.225,
                    p_radps: p,
                    q_radps: q,
                    r_radps: r,
                },
                surfaces: Surfaces { delta_ht_rad: -0.05, delta_vt_rad: 0.01, delta_s_rad: 0.09 },
                thrust_n,
            };
            let angles = AirAngles::from_body_velocity(Vec3::new(u, v, w));
            proptest::prop_assert!((angles.airspeed_mps - speed).abs() <= 4e-16 * speed);
            // Two ulp of atan2; asin(v / V) amplifies the rounding of v / V by 1 / cos(beta).
            proptest::prop_assert!((angles.alpha_rad - alpha).abs() <= 2e-15);
            proptest::prop_assert!(
                (angles.beta_rad - beta).abs() <= 2e-15 + 1e-15 / beta.cos().max(1e-8)
            );
            let fa = angles.flow;
            let a = FlowAngles::from_angles(alpha, beta);
            for (x, y) in [fa.alpha, fa.beta].iter().zip([a.alpha, a.beta]) {
                proptest::prop_assert!((x.0 - y.0).abs() < 1e-14 && (x.1 - y.1).abs() < 1e-14);
            }
            let got = model.evaluate_with_angles(&input, &fa).unwrap().wrench;
            let want = model.evaluate(&input).unwrap().wrench;
            let scale = 1.0 + 0.5 * 1.225 * speed * speed;
            for (x, y) in [
                (got.force_n.x(), want.force_n.x()), (got.force_n.y(), want.force_n.y()),
                (got.force_n.z(), want.force_n.z()), (got.moment_nm.x(), want.moment_nm.x()),
                (got.moment_nm.y(), want.moment_nm.y()), (got.moment_nm.z(), want.moment_nm.z()),
            ] {
                proptest::prop_assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
            }
        }
    }

    /// Alpha and beta against the platform's `atan2` in units of `eps |angle|`, over a
    /// deterministic spread of velocities (both signs, |beta| up to 80 deg, 1e-3 to 1e3 m/s).
    #[test]
    fn analytic_flow_angles_within_two_and_three_ulp_of_the_platform() {
        let mut worst = [0.0f64; 2];
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200_000 {
            let scale = 10f64.powf(6.0 * uniform() - 3.0);
            let (u, w) = (
                scale * (2.0 * uniform() - 1.0),
                scale * (2.0 * uniform() - 1.0),
            );
            let v = (u.hypot(w)) * (6.0 * uniform() - 3.0);
            let a = AirAngles::from_body_velocity(Vec3::new(u, v, w));
            let want = [w.atan2(u), v.atan2((u * u + w * w).sqrt())];
            for (k, (got, want)) in [a.alpha_rad, a.beta_rad].into_iter().zip(want).enumerate() {
                if got != want {
                    worst[k] = worst[k].max((got - want).abs() / (f64::EPSILON * want.abs()));
                }
            }
        }
        // Seen: 1.08 and 2.09 (beta's ratio |v| (1 / V_xz^2) V_xz carries two more roundings).
        assert!(
            worst[0] <= 2.0 && worst[1] <= 3.0,
            "worst ulp (alpha, beta) {worst:?}"
        );
    }

    #[test]
    fn analytic_flow_angles_fall_back_without_an_xz_velocity() {
        // Straight sideways: alpha = atan2(0, 0) = 0, beta = asin(1) = pi/2.
        let half_pi = core::f64::consts::FRAC_PI_2;
        let a = AirAngles::from_body_velocity(Vec3::new(0.0, 3.0, 0.0));
        assert_eq!(
            (a.airspeed_mps, a.alpha_rad, a.beta_rad),
            (3.0, 0.0, half_pi)
        );
        assert_eq!(a.flow, FlowAngles::from_angles(0.0, half_pi));
        assert!((a.flow.beta.0 - 1.0).abs() < 1e-15 && a.flow.beta.1.abs() < 1e-15);
        // At rest every angle is 0; a non-finite velocity gives non-finite angles.
        let rest = AirAngles::from_body_velocity(Vec3::ZERO);
        assert_eq!(
            (rest.airspeed_mps, rest.alpha_rad, rest.beta_rad),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(rest.flow, FlowAngles::from_angles(0.0, 0.0));
        let nan = AirAngles::from_body_velocity(Vec3::new(f64::NAN, 0.0, 1.0));
        assert!(nan.airspeed_mps.is_nan() && nan.alpha_rad.is_nan() && nan.flow.alpha.0.is_nan());
    }
}
