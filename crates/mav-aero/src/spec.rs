//! The description of a component build-up model: plain data (what a vehicle TOML holds),
//! and its validation.
//!
//! ```text
//! AeroSpec = geometry (S, b, A_exit) + duct law + envelope + V_rate,min
//!          + wing_body { C_L, C_D, C_m (alpha); C_y, C_l, C_n (beta); J }
//!          + horizontal_tail, vertical_tail { lift, drag, moment?, arm }
//!          + stators { C_D,S, C_l,S } + motor { k_Q }
//! ```
//! Checked when a [`ComponentBuildUp`](crate::ComponentBuildUp) is built: positive finite
//! geometry, ordered envelope ranges, finite arms and constants, valid curves.

use serde::{Deserialize, Serialize};

use crate::AeroError;
use crate::curve::Curve;
use crate::plausibility::{Implausible, Plausibility};

/// The duct-exit velocity law (thesis eqs 3.14-3.16), a run-time choice.
///
/// In a TOML file: `kind = "cos_alpha_plus_induced"`, `"one_plus_induced"`, `"momentum"` or
/// `"constant_factor"` with `factor = ...`; any other key is refused (as everywhere in a vehicle
/// description), and so is a `factor` beside another kind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "DuctLawSpec", into = "DuctLawSpec")]
pub enum DuctFlowLaw {
    /// `V_exit = V cos(alpha) + sqrt(T/(rho A))`: the only form that reproduces both Table 3.1
    /// trims with one exit area (docs/model.md, "Parameters").
    CosAlphaPlusInduced,
    /// `V_exit = V + sqrt(T/(rho A))`: the small-angle form of eq 3.14.
    OnePlusInduced,
    /// `q_t = factor * qbar` with a constant factor: the thesis's derivatives used 1.52361
    /// (docs/model.md, inconsistency I2).
    ConstantFactor {
        /// The dynamic-pressure factor (takes the place of `n^2`).
        factor: f64,
    },
    /// Momentum theory of a duct with no wake contraction past the exit:
    /// `T = rho A V_exit (V_exit - V cos(alpha))`, so
    /// `V_exit = V cos(alpha) / 2 + sqrt((V cos(alpha) / 2)^2 + T/(rho A))`. The same exit flow
    /// as the first two at `V = 0` (`q_exit = T / (2 A)`); in cruise it gives a smaller exit
    /// velocity than the thesis's law (docs/vtol.md, "The duct flow at any airspeed").
    Momentum,
}

/// The serialised form of a [`DuctFlowLaw`]: one table with a `kind` and, for the constant
/// factor only, its `factor`. (An internally tagged enum would let unknown keys through beside a
/// unit variant.)
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DuctLawSpec {
    kind: DuctLawKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    factor: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum DuctLawKind {
    CosAlphaPlusInduced,
    OnePlusInduced,
    ConstantFactor,
    Momentum,
}

impl TryFrom<DuctLawSpec> for DuctFlowLaw {
    type Error = &'static str;
    fn try_from(s: DuctLawSpec) -> Result<Self, &'static str> {
        match (s.kind, s.factor) {
            (DuctLawKind::CosAlphaPlusInduced, None) => Ok(DuctFlowLaw::CosAlphaPlusInduced),
            (DuctLawKind::OnePlusInduced, None) => Ok(DuctFlowLaw::OnePlusInduced),
            (DuctLawKind::Momentum, None) => Ok(DuctFlowLaw::Momentum),
            (DuctLawKind::ConstantFactor, Some(factor)) => {
                Ok(DuctFlowLaw::ConstantFactor { factor })
            }
            (DuctLawKind::ConstantFactor, None) => {
                Err("missing field `factor` (kind `constant_factor` needs it)")
            }
            (_, Some(_)) => Err("unknown field `factor` (only kind `constant_factor` has one)"),
        }
    }
}

impl From<DuctFlowLaw> for DuctLawSpec {
    fn from(law: DuctFlowLaw) -> Self {
        let (kind, factor) = match law {
            DuctFlowLaw::CosAlphaPlusInduced => (DuctLawKind::CosAlphaPlusInduced, None),
            DuctFlowLaw::OnePlusInduced => (DuctLawKind::OnePlusInduced, None),
            DuctFlowLaw::ConstantFactor { factor } => (DuctLawKind::ConstantFactor, Some(factor)),
            DuctFlowLaw::Momentum => (DuctLawKind::Momentum, None),
        };
        DuctLawSpec { kind, factor }
    }
}

/// Validity envelope of the fits; evaluations outside are flagged in
/// [`EnvelopeFlags`](crate::EnvelopeFlags).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Envelope {
    /// Angle of attack range, rad.
    pub alpha_rad: [f64; 2],
    /// Sideslip range, rad.
    pub beta_rad: [f64; 2],
    /// Horizontal-tail incidence range, rad.
    pub delta_ht_rad: [f64; 2],
    /// Vertical-tail incidence range, rad.
    pub delta_vt_rad: [f64; 2],
    /// Stator deflection range, rad.
    pub delta_s_rad: [f64; 2],
}

/// Reference geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceGeometry {
    /// Wing reference area S, m^2.
    pub wing_area_m2: f64,
    /// Span b (the length of every moment normalisation), m.
    pub span_m: f64,
    /// Duct exit area A of eq 3.14, m^2.
    pub duct_exit_area_m2: f64,
}

/// Wing and duct together (thesis eqs 3.1-3.3, 3.9-3.11), coefficients of `qbar S` and
/// `qbar S b`. Lift, drag and side force act in wind axes; the moments are stability-axis
/// moments (eqs 4.25-4.26 rotate them to body axes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WingBody {
    /// Lift coefficient C_L(alpha).
    pub lift: Curve,
    /// Drag coefficient C_D(alpha).
    pub drag: Curve,
    /// Pitching-moment coefficient C_m(alpha).
    pub pitch: Curve,
    /// Side-force coefficient C_y(beta).
    pub side: Curve,
    /// Rolling-moment coefficient C_l(beta).
    pub roll: Curve,
    /// Yawing-moment coefficient C_n(beta).
    pub yaw: Curve,
    /// Strip integral `J = integral_0^{b/2} c(y) y^2 dy`, m^4, for roll and yaw damping
    /// (thesis eqs 4.30-4.33, App. B).
    pub strip_integral_m4: f64,
}

/// A tail surface in the duct-exit flow (the thesis's HT and VT, eqs 3.4-3.7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DuctSurface {
    /// Lift (HT, up) or side-force (VT, right) coefficient of the incidence.
    pub lift: Curve,
    /// Drag coefficient of the incidence.
    pub drag: Curve,
    /// Own moment coefficient of the deflection about the c.g. (`qbar S b`), if the data has
    /// one (the HT: eq 3.6). Without it the moment is `-arm x force`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment: Option<Curve>,
    /// Distance from the c.g. back to the surface's aerodynamic centre, m (l_HT, l_VT): the
    /// arm of the rate-induced incidence and of its force.
    pub arm_m: f64,
}

/// The stators in the duct exit (eqs 3.8, 3.12): drag and rolling moment only.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stators {
    /// Drag coefficient C_D,S(delta_S).
    pub drag: Curve,
    /// Rolling-moment coefficient C_l,S(delta_S) (`qbar S b`).
    pub roll: Curve,
}

/// The motor's reaction torque on the airframe, `L = k_Q T` about body x, and the thrust it can
/// give (data for the controllers and the simulation: the aerodynamic model takes the thrust as
/// an input and does not clamp it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motor {
    /// k_Q, m (negative for the opposite sense of rotation).
    pub torque_per_thrust_m: f64,
    /// Least thrust the fan gives, N (`None`: not stated).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_thrust_n: Option<f64>,
    /// Greatest thrust the fan gives, N (`None`: not stated).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_thrust_n: Option<f64>,
}

impl Motor {
    /// A motor of torque constant `k_Q` with no thrust limits stated.
    pub fn new(torque_per_thrust_m: f64) -> Self {
        Motor {
            torque_per_thrust_m,
            min_thrust_n: None,
            max_thrust_n: None,
        }
    }

    /// `[min, max]` thrust, N, the unstated ends as 0 and infinity.
    pub fn thrust_range_n(&self) -> [f64; 2] {
        [
            self.min_thrust_n.unwrap_or(0.0),
            self.max_thrust_n.unwrap_or(f64::INFINITY),
        ]
    }
}

/// The wing-body outside the CFD range: a flat-plate model in body axes, blended with the fits
/// (docs/vtol.md, "The model outside the CFD range").
///
/// ```text
/// u = (cos a cos b, sin b, sin a cos b)          (unit air velocity in body axes)
/// plate:  F = -qbar S [C_X u_x, C_Y u_y, C_N u_z],   M = qbar S b [C_l u_y, C_m u_z, C_n u_y]
/// weight: w = s(alpha) s(beta),  s = 1 inside the envelope, 3t^2 - 2t^3 over the blend width
///         (t = 1 at the envelope's edge, 0 one width beyond), 0 further out
/// wrench = w (fits) + (1 - w) (plate)            (C^1 in alpha and beta)
/// ```
/// Inside the envelope the plate is not evaluated: the fits' outputs are unchanged, bit for bit.
/// Alpha is taken modulo 2 pi into (-pi, pi].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PostStall {
    /// Flat-plate normal-force coefficient of the wing plane at 90 deg (C_N,90 = C_D,90), on S.
    pub normal_force_90: f64,
    /// Axial-force coefficient along body x at 0 deg (the plate's skin friction), on S.
    pub axial_force_0: f64,
    /// Side-force coefficient of the side plane (duct, fin) at 90 deg sideslip, on S.
    pub side_force_90: f64,
    /// Rolling-moment coefficient per unit side component `u_y` (qbar S b).
    pub roll_90: f64,
    /// Pitching-moment coefficient per unit normal component `u_z` (qbar S b).
    pub pitch_90: f64,
    /// Yawing-moment coefficient per unit side component `u_y` (qbar S b).
    pub yaw_90: f64,
    /// Width beyond the fits' alpha range over which the fits give way to the plate, rad.
    pub blend_alpha_rad: f64,
    /// Width beyond the fits' beta range over which the fits give way to the plate, rad.
    pub blend_beta_rad: f64,
    /// The alpha range over which the fits act alone, rad (`None`: the envelope's): the CFD
    /// range, or wider where the fits, extrapolated by their policies, still hold (a data
    /// edge that is not a stall). It must contain the envelope's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fits_alpha_rad: Option<[f64; 2]>,
    /// The beta range over which the fits act alone, rad (`None`: the envelope's); it must
    /// contain the envelope's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fits_beta_rad: Option<[f64; 2]>,
}

/// The description of a component build-up model: plain data, checked by
/// [`ComponentBuildUp::new`](crate::ComponentBuildUp::new).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroSpec {
    /// Reference geometry.
    pub geometry: ReferenceGeometry,
    /// Duct-exit velocity law.
    pub duct_law: DuctFlowLaw,
    /// Validity envelope of the fits.
    pub envelope: Envelope,
    /// Floor, m/s, of the speed in the rate-induced tail incidences `q l / V_rate`, with
    /// `V_rate = max(V, sqrt(T/(rho A)), floor)`: it acts only where there is no flow at all
    /// (no airspeed and no thrust), and keeps the incidences finite there.
    pub rate_min_airspeed_mps: f64,
    /// The wing-body outside the CFD range (`None`: the fits, extrapolated by their policies).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub post_stall: Option<PostStall>,
    /// Wing and duct.
    pub wing_body: WingBody,
    /// Horizontal tail.
    pub horizontal_tail: DuctSurface,
    /// Vertical tail.
    pub vertical_tail: DuctSurface,
    /// Stators.
    pub stators: Stators,
    /// Motor reaction torque.
    pub motor: Motor,
}

impl AeroSpec {
    /// Checks the description: the checks of
    /// [`ComponentBuildUp::new`](crate::ComponentBuildUp::new), in this order.
    pub(crate) fn validate(&self) -> Result<(), AeroError> {
        let g = &self.geometry;
        positive("aero.geometry.wing_area_m2", g.wing_area_m2)?;
        positive("aero.geometry.span_m", g.span_m)?;
        positive("aero.geometry.duct_exit_area_m2", g.duct_exit_area_m2)?;
        if let DuctFlowLaw::ConstantFactor { factor } = self.duct_law {
            positive("aero.duct_law.factor", factor)?;
        }
        let e = &self.envelope;
        ordered("aero.envelope.alpha_rad", e.alpha_rad)?;
        ordered("aero.envelope.beta_rad", e.beta_rad)?;
        ordered("aero.envelope.delta_ht_rad", e.delta_ht_rad)?;
        ordered("aero.envelope.delta_vt_rad", e.delta_vt_rad)?;
        ordered("aero.envelope.delta_s_rad", e.delta_s_rad)?;
        positive("aero.rate_min_airspeed_mps", self.rate_min_airspeed_mps)?;
        let wb = &self.wing_body;
        finite("aero.wing_body.strip_integral_m4", wb.strip_integral_m4)?;
        if wb.strip_integral_m4 < 0.0 {
            return Err(AeroError::NonPositive {
                field: "aero.wing_body.strip_integral_m4".into(),
                value: wb.strip_integral_m4,
            });
        }
        for (name, c) in [
            ("lift", &wb.lift),
            ("drag", &wb.drag),
            ("pitch", &wb.pitch),
            ("side", &wb.side),
            ("roll", &wb.roll),
            ("yaw", &wb.yaw),
        ] {
            c.validate(&format!("aero.wing_body.{name}"))?;
        }
        for (name, s) in [
            ("horizontal_tail", &self.horizontal_tail),
            ("vertical_tail", &self.vertical_tail),
        ] {
            finite(&format!("aero.{name}.arm_m"), s.arm_m)?;
            s.lift.validate(&format!("aero.{name}.lift"))?;
            s.drag.validate(&format!("aero.{name}.drag"))?;
            if let Some(m) = &s.moment {
                m.validate(&format!("aero.{name}.moment"))?;
            }
        }
        self.stators.drag.validate("aero.stators.drag")?;
        self.stators.roll.validate("aero.stators.roll")?;
        finite(
            "aero.motor.torque_per_thrust_m",
            self.motor.torque_per_thrust_m,
        )?;
        let m = &self.motor;
        if let Some(t) = m.min_thrust_n {
            finite("aero.motor.min_thrust_n", t)?;
        }
        if let Some(t) = m.max_thrust_n {
            positive("aero.motor.max_thrust_n", t)?;
        }
        let [lo, hi] = m.thrust_range_n();
        if lo > hi {
            return Err(AeroError::InvalidRange {
                field: "aero.motor.max_thrust_n".into(),
                lo,
                hi,
            });
        }
        if let Some(p) = &self.post_stall {
            p.validate(e)?;
        }
        Ok(())
    }
}

impl PostStall {
    /// The alpha range over which the fits act alone (the envelope's by default), rad.
    #[inline(always)]
    #[must_use]
    pub fn fits_alpha(&self, envelope: &Envelope) -> [f64; 2] {
        self.fits_alpha_rad.unwrap_or(envelope.alpha_rad)
    }

    /// The beta range over which the fits act alone (the envelope's by default), rad.
    #[inline(always)]
    #[must_use]
    pub fn fits_beta(&self, envelope: &Envelope) -> [f64; 2] {
        self.fits_beta_rad.unwrap_or(envelope.beta_rad)
    }

    /// Finite coefficients, a positive plate normal force, and blend widths that keep the blend
    /// off the poles (alpha = +-180 deg, beta = +-90 deg), where only the plate is defined.
    fn validate(&self, envelope: &Envelope) -> Result<(), AeroError> {
        use core::f64::consts::{FRAC_PI_2, PI};
        positive("aero.post_stall.normal_force_90", self.normal_force_90)?;
        for (field, v) in [
            ("aero.post_stall.axial_force_0", self.axial_force_0),
            ("aero.post_stall.side_force_90", self.side_force_90),
            ("aero.post_stall.roll_90", self.roll_90),
            ("aero.post_stall.pitch_90", self.pitch_90),
            ("aero.post_stall.yaw_90", self.yaw_90),
        ] {
            finite(field, v)?;
        }
        for (field, range, [elo, ehi]) in [
            (
                "aero.post_stall.fits_alpha_rad",
                self.fits_alpha_rad,
                envelope.alpha_rad,
            ),
            (
                "aero.post_stall.fits_beta_rad",
                self.fits_beta_rad,
                envelope.beta_rad,
            ),
        ] {
            if let Some([lo, hi]) = range {
                finite(field, lo)?;
                finite(field, hi)?;
                if lo > elo || hi < ehi {
                    return Err(AeroError::FitsRangeTooNarrow {
                        field: field.to_owned(),
                        lo,
                        hi,
                        envelope_lo: elo,
                        envelope_hi: ehi,
                    });
                }
            }
        }
        for (field, width, [lo, hi], pole) in [
            (
                "aero.post_stall.blend_alpha_rad",
                self.blend_alpha_rad,
                self.fits_alpha(envelope),
                PI,
            ),
            (
                "aero.post_stall.blend_beta_rad",
                self.blend_beta_rad,
                self.fits_beta(envelope),
                FRAC_PI_2,
            ),
        ] {
            positive(field, width)?;
            // The widest blend that ends before the nearer pole.
            let max = (pole - hi).min(lo + pole);
            if width >= max {
                return Err(AeroError::BlendTooWide {
                    field: field.to_owned(),
                    value: width,
                    max,
                });
            }
        }
        Ok(())
    }
}

impl AeroSpec {
    /// The tail arms against `plausibility.arm_m` (findings of a `Warn` policy to `warnings`).
    pub(crate) fn check_plausibility(
        &self,
        plausibility: &Plausibility,
        warnings: &mut Vec<Implausible>,
    ) -> Result<(), AeroError> {
        for (field, arm) in [
            ("aero.horizontal_tail.arm_m", self.horizontal_tail.arm_m),
            ("aero.vertical_tail.arm_m", self.vertical_tail.arm_m),
        ] {
            plausibility.note(field, arm, plausibility.arm_m, warnings)?;
        }
        Ok(())
    }
}

pub(crate) fn positive(field: &str, value: f64) -> Result<(), AeroError> {
    if !value.is_finite() {
        Err(AeroError::NonFinite {
            field: field.to_owned(),
            value,
        })
    } else if value <= 0.0 {
        Err(AeroError::NonPositive {
            field: field.to_owned(),
            value,
        })
    } else {
        Ok(())
    }
}

fn finite(field: &str, value: f64) -> Result<(), AeroError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(AeroError::NonFinite {
            field: field.to_owned(),
            value,
        })
    }
}

fn ordered(field: &str, r: [f64; 2]) -> Result<(), AeroError> {
    finite(&format!("{field}[0]"), r[0])?;
    finite(&format!("{field}[1]"), r[1])?;
    if r[0] < r[1] {
        Ok(())
    } else {
        Err(AeroError::InvalidCurve {
            field: field.to_owned(),
            reason: "range must be [lo, hi] with lo < hi",
        })
    }
}
