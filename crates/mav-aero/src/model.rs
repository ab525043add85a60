//! The component build-up model of the thesis (ch.3 §2, eqs 3.1-3.16, 4.29-4.36, App. B).
//!
//! ```text
//! qbar = rho V^2 / 2,  q_t = rho V_exit^2 / 2 = n^2 qbar        (duct-exit dynamic pressure)
//! V_exit = V cos(alpha) + sqrt(T / (rho A))   (eq 3.14, first form: the one that fits the trims)
//!
//! wing-body (wind axes):   [-D, C, -L] = qbar S [-C_D(a), C_y(b), -C_L(a)]
//!   moments (stability):   [l, m, n]   = qbar S b [C_l(b), C_m(a), C_n(b)]
//!   strip-theory damping:  l_s += rho V J [-(C_La + C_D) p_s + 2 C_L r_s]          (App. B3)
//!                          n_s += rho V J [ (C_Da - C_L) p_s - 2 C_D r_s]
//! horizontal tail, in the duct flow along body x (incidence a_h = d_HT + q l_HT / V):
//!   F = q_t S [-C_D,HT(a_h), 0, -C_L,HT(a_h)]
//!   M = q_t S b C_m,HT(d_HT) - l_HT q_t S [C_L,HT(a_h) - C_L,HT(d_HT)]          (rate damping)
//! vertical tail (incidence a_v = d_VT + r l_VT / V):
//!   F = q_t S [-C_D,VT(a_v), C_Y,VT(a_v), 0],  N = -l_VT F_y  (or a moment curve like the HT)
//! stators: F = q_t S [-C_D,S(d_S), 0, 0],  L = q_t S b C_l,S(d_S)
//! motor reaction torque: L = k_Q T
//! ```
//! Every moment coefficient, pitch included, is normalised with `qbar S b` (thesis eq 3.37).

use serde::{Deserialize, Serialize};

use crate::AeroError;
use crate::axes::{BodyVector, Wrench, stability_to_body, wind_to_body};
use crate::curve::{Cubic, Curve, CurveValue, Eval, Extrapolating, RangeError};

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

/// Control-surface deflections, rad (thesis sign conventions: positive `delta_ht` gives tail
/// lift up and a nose-down moment; positive `delta_vt` gives side force to the right and a
/// nose-left yaw moment; positive `delta_s` gives a negative rolling moment).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Surfaces {
    /// Horizontal tail, rad.
    pub delta_ht_rad: f64,
    /// Vertical tail, rad.
    pub delta_vt_rad: f64,
    /// Stators (asymmetric deflection), rad.
    pub delta_s_rad: f64,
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

    fn set_if(&mut self, flag: EnvelopeFlags, outside: bool) {
        if outside {
            self.0 |= flag.0;
        }
    }
}

/// The duct-exit flow at one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DuctFlow {
    /// Induced velocity `sqrt(T/(rho A))`, m/s.
    pub induced_mps: f64,
    /// Exit velocity, m/s (for the constant-factor law: `sqrt(factor) V`).
    pub exit_mps: f64,
    /// Dynamic pressure acting on tails and stators, Pa (`n^2 qbar`).
    pub dynamic_pressure_pa: f64,
    /// Free-stream dynamic pressure `qbar`, Pa.
    pub freestream_dynamic_pressure_pa: f64,
}

impl DuctFlow {
    /// The dynamic-pressure factor `q_t / qbar` (= n^2), `None` at zero airspeed.
    pub fn factor(&self) -> Option<f64> {
        (self.freestream_dynamic_pressure_pa > 0.0)
            .then(|| self.dynamic_pressure_pa / self.freestream_dynamic_pressure_pa)
    }

    /// The velocity ratio `n = V_exit / V` of eq 3.16, `None` at zero airspeed.
    pub fn n(&self) -> Option<f64> {
        self.factor().map(f64::sqrt)
    }
}

/// The duct-exit velocity law (thesis eqs 3.14-3.16), a run-time choice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DuctFlowLaw {
    /// `V_exit = V cos(alpha) + sqrt(T/(rho A))`: the only form that reproduces both Table 3.1
    /// trims with one exit area (reference b).
    CosAlphaPlusInduced,
    /// `V_exit = V + sqrt(T/(rho A))`: the small-angle form of eq 3.14.
    OnePlusInduced,
    /// `q_t = factor * qbar` with a constant factor: the thesis's derivatives used 1.52361
    /// (reference b, c.1 item 2).
    ConstantFactor {
        /// The dynamic-pressure factor (takes the place of `n^2`).
        factor: f64,
    },
}

/// Validity envelope of the fits; evaluations outside are flagged in [`EnvelopeFlags`].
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

/// The motor's reaction torque on the airframe, `L = k_Q T` about body x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motor {
    /// k_Q, m (negative for the opposite sense of rotation).
    pub torque_per_thrust_m: f64,
}

/// The description of a component build-up model: plain data, checked by
/// [`ComponentBuildUp::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroSpec {
    /// Reference geometry.
    pub geometry: ReferenceGeometry,
    /// Duct-exit velocity law.
    pub duct_law: DuctFlowLaw,
    /// Validity envelope of the fits.
    pub envelope: Envelope,
    /// Airspeed floor, m/s, of the rate-induced tail incidences `q l / V` (keeps hover finite).
    pub rate_min_airspeed_mps: f64,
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

/// Per-component contributions of one evaluation, body axes about the c.g.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Breakdown {
    /// Wing and duct.
    pub wing_body: Wrench,
    /// Horizontal tail.
    pub horizontal_tail: Wrench,
    /// Vertical tail.
    pub vertical_tail: Wrench,
    /// Stators.
    pub stators: Wrench,
    /// Motor reaction torque.
    pub motor: Wrench,
    /// The duct-exit flow that acted on tails and stators.
    pub duct: DuctFlow,
    /// Inputs that were outside the envelope.
    pub envelope: EnvelopeFlags,
}

impl Breakdown {
    /// The sum of all components.
    pub fn total(&self) -> Wrench {
        // The wing-body last: it waits on alpha and beta, the others do not.
        self.wing_body + ((self.horizontal_tail + self.vertical_tail) + (self.stators + self.motor))
    }
}

/// Result of [`AeroModel::evaluate`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroOutput {
    /// Aerodynamic force and moment (with the motor reaction torque), body axes about the c.g.
    /// Thrust itself is not included: it is the propulsion model's.
    pub wrench: Wrench,
    /// Inputs that were outside the validity envelope.
    pub envelope: EnvelopeFlags,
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
    /// From the air-relative body velocity `[u, v, w]`, m/s (see the type's docs).
    // Always inlined, as are the build-up's entry points: with one codegen unit or fat LTO
    // the optimiser otherwise calls them out of line and an RK4 step of the 6-DOF model
    // slows by a third (docs/performance.md).
    #[inline(always)]
    pub fn from_body_velocity(velocity: [f64; 3]) -> Self {
        let [u, v, w] = velocity;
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

/// An aerodynamic model: body-axis force and moment from air data, surfaces and thrust.
pub trait AeroModel {
    /// Evaluates the model. Allocation-free for the models of this crate.
    ///
    /// # Errors
    /// Non-finite inputs, or a curve with the `Error` policy evaluated outside its range.
    fn evaluate(&self, input: &AeroInput) -> Result<AeroOutput, AeroError>;

    /// [`AeroModel::evaluate`] with the sines and cosines of `input.air.alpha_rad` and
    /// `beta_rad` supplied by the caller (they must be those of the same angles, e.g.
    /// [`AirAngles::from_body_velocity`]). Models that use them skip their trigonometric
    /// calls; the default ignores them.
    ///
    /// # Errors
    /// As [`AeroModel::evaluate`].
    #[inline]
    fn evaluate_with_angles(
        &self,
        input: &AeroInput,
        angles: &FlowAngles,
    ) -> Result<AeroOutput, AeroError> {
        let _ = angles;
        self.evaluate(input)
    }
}

impl<M: AeroModel + ?Sized> AeroModel for &M {
    #[inline]
    fn evaluate(&self, input: &AeroInput) -> Result<AeroOutput, AeroError> {
        (**self).evaluate(input)
    }
    #[inline]
    fn evaluate_with_angles(
        &self,
        input: &AeroInput,
        angles: &FlowAngles,
    ) -> Result<AeroOutput, AeroError> {
        (**self).evaluate_with_angles(input, angles)
    }
}

/// The thesis's component build-up: wing-body, horizontal and vertical tails and stators in
/// the duct-exit flow, and the motor reaction torque. Validated on construction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "AeroSpec", into = "AeroSpec")]
pub struct ComponentBuildUp {
    spec: AeroSpec,
    /// The spec's curves compiled for the hot path.
    compiled: Compiled,
}

/// The curves compiled for the hot path: when every one is a polynomial of degree <= 3 (the
/// thesis's are), padded cubics, without a policy branch if every one extrapolates (the
/// thesis's do); otherwise the spec's curves are evaluated as they are.
#[derive(Debug, Clone, PartialEq)]
enum Compiled {
    Extrapolating(CurveSet<Extrapolating>),
    Cubic(CurveSet<Cubic>),
    None,
}

impl Compiled {
    fn of(spec: &AeroSpec) -> Self {
        match CurveSet::of(spec).map(|c| Cubic::compile(c)) {
            Some(cubic) => match cubic.map(Extrapolating::new) {
                Some(e) => Compiled::Extrapolating(e),
                None => Compiled::Cubic(cubic),
            },
            None => Compiled::None,
        }
    }
}

/// The curves of a build-up by role: the spec's own (`&Curve`) or compiled ([`Cubic`]).
#[derive(Debug, Clone, PartialEq)]
struct CurveSet<C> {
    /// Wing-body lift, drag, pitch (alpha); side, roll, yaw (beta).
    wing_body: [C; 6],
    horizontal_tail: SurfaceCurves<C>,
    vertical_tail: SurfaceCurves<C>,
    /// Stator drag and roll.
    stators: [C; 2],
}

#[derive(Debug, Clone, PartialEq)]
struct SurfaceCurves<C> {
    lift: C,
    drag: C,
    moment: Option<C>,
}

impl<'a> CurveSet<&'a Curve> {
    fn of(spec: &'a AeroSpec) -> Self {
        let wb = &spec.wing_body;
        let surface = |s: &'a DuctSurface| SurfaceCurves {
            lift: &s.lift,
            drag: &s.drag,
            moment: s.moment.as_ref(),
        };
        CurveSet {
            wing_body: [&wb.lift, &wb.drag, &wb.pitch, &wb.side, &wb.roll, &wb.yaw],
            horizontal_tail: surface(&spec.horizontal_tail),
            vertical_tail: surface(&spec.vertical_tail),
            stators: [&spec.stators.drag, &spec.stators.roll],
        }
    }
}

impl<C> CurveSet<C> {
    /// `f` of every curve, or `None` if `f` refuses one.
    fn map<D>(&self, f: impl Fn(&C) -> Option<D>) -> Option<CurveSet<D>> {
        let surface = |s: &SurfaceCurves<C>| -> Option<SurfaceCurves<D>> {
            Some(SurfaceCurves {
                lift: f(&s.lift)?,
                drag: f(&s.drag)?,
                moment: match &s.moment {
                    Some(m) => Some(f(m)?),
                    None => None,
                },
            })
        };
        let [l, d, m, y, r, n] = &self.wing_body;
        let [st_drag, st_roll] = &self.stators;
        Some(CurveSet {
            wing_body: [f(l)?, f(d)?, f(m)?, f(y)?, f(r)?, f(n)?],
            horizontal_tail: surface(&self.horizontal_tail)?,
            vertical_tail: surface(&self.vertical_tail)?,
            stators: [f(st_drag)?, f(st_roll)?],
        })
    }
}
impl TryFrom<AeroSpec> for ComponentBuildUp {
    type Error = AeroError;
    fn try_from(spec: AeroSpec) -> Result<Self, AeroError> {
        ComponentBuildUp::new(spec)
    }
}

impl From<ComponentBuildUp> for AeroSpec {
    fn from(m: ComponentBuildUp) -> Self {
        m.spec
    }
}

fn positive(field: &str, value: f64) -> Result<(), AeroError> {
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

#[inline]
fn outside(r: [f64; 2], x: f64) -> bool {
    x < r[0] || x > r[1]
}

/// The error of a build-up input set that failed the hot path's one test: the first non-finite
/// value (in [`AirData`], surfaces, thrust order), else a negative airspeed, else a
/// non-positive density.
#[cold]
#[inline(never)]
fn input_error(values: &[f64; 11]) -> AeroError {
    const NAMES: [&str; 11] = [
        "airspeed_mps",
        "alpha_rad",
        "beta_rad",
        "density_kgpm3",
        "p_radps",
        "q_radps",
        "r_radps",
        "delta_ht_rad",
        "delta_vt_rad",
        "delta_s_rad",
        "thrust_n",
    ];
    let positive = |k: usize| AeroError::OutOfRange {
        quantity: NAMES[k],
        value: values[k],
        lo: 0.0,
        hi: f64::INFINITY,
    };
    const AIRSPEED: usize = 0;
    const DENSITY: usize = 3;
    match values.iter().position(|v| !v.is_finite()) {
        Some(k) => AeroError::NonFiniteInput {
            quantity: NAMES[k],
            value: values[k],
        },
        None if values[AIRSPEED] < 0.0 => positive(AIRSPEED),
        None => positive(DENSITY),
    }
}

#[inline(always)]
fn eval<C: Eval>(curve: &C, x: f64, quantity: &'static str) -> Result<CurveValue, AeroError> {
    curve.eval(x).map_err(|e: RangeError| e.named(quantity))
}

impl ComponentBuildUp {
    /// Validates a description into a model.
    ///
    /// # Errors
    /// Non-positive or non-finite geometry, a non-finite arm, strip integral, motor constant
    /// or duct factor, a negative strip integral, unordered envelope ranges, invalid curves.
    pub fn new(spec: AeroSpec) -> Result<Self, AeroError> {
        let g = &spec.geometry;
        positive("aero.geometry.wing_area_m2", g.wing_area_m2)?;
        positive("aero.geometry.span_m", g.span_m)?;
        positive("aero.geometry.duct_exit_area_m2", g.duct_exit_area_m2)?;
        if let DuctFlowLaw::ConstantFactor { factor } = spec.duct_law {
            positive("aero.duct_law.factor", factor)?;
        }
        let e = &spec.envelope;
        ordered("aero.envelope.alpha_rad", e.alpha_rad)?;
        ordered("aero.envelope.beta_rad", e.beta_rad)?;
        ordered("aero.envelope.delta_ht_rad", e.delta_ht_rad)?;
        ordered("aero.envelope.delta_vt_rad", e.delta_vt_rad)?;
        ordered("aero.envelope.delta_s_rad", e.delta_s_rad)?;
        positive("aero.rate_min_airspeed_mps", spec.rate_min_airspeed_mps)?;
        let wb = &spec.wing_body;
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
            ("horizontal_tail", &spec.horizontal_tail),
            ("vertical_tail", &spec.vertical_tail),
        ] {
            finite(&format!("aero.{name}.arm_m"), s.arm_m)?;
            s.lift.validate(&format!("aero.{name}.lift"))?;
            s.drag.validate(&format!("aero.{name}.drag"))?;
            if let Some(m) = &s.moment {
                m.validate(&format!("aero.{name}.moment"))?;
            }
        }
        spec.stators.drag.validate("aero.stators.drag")?;
        spec.stators.roll.validate("aero.stators.roll")?;
        finite(
            "aero.motor.torque_per_thrust_m",
            spec.motor.torque_per_thrust_m,
        )?;
        let compiled = Compiled::of(&spec);
        Ok(ComponentBuildUp { spec, compiled })
    }

    /// The description this model was built from.
    pub fn spec(&self) -> &AeroSpec {
        &self.spec
    }

    /// The reference geometry.
    pub fn geometry(&self) -> &ReferenceGeometry {
        &self.spec.geometry
    }

    /// The duct-exit velocity law in use.
    pub fn duct_law(&self) -> DuctFlowLaw {
        self.spec.duct_law
    }

    /// The same model with another duct-exit velocity law.
    ///
    /// # Errors
    /// A constant factor that is not positive and finite.
    pub fn with_duct_law(mut self, law: DuctFlowLaw) -> Result<Self, AeroError> {
        if let DuctFlowLaw::ConstantFactor { factor } = law {
            positive("aero.duct_law.factor", factor)?;
        }
        self.spec.duct_law = law;
        Ok(self)
    }

    /// The duct-exit flow for an airspeed, angle of attack, density and thrust (eqs 3.14-3.16).
    #[inline]
    pub fn duct_flow(
        &self,
        airspeed_mps: f64,
        alpha_rad: f64,
        density_kgpm3: f64,
        thrust_n: f64,
    ) -> DuctFlow {
        self.duct_flow_cos(airspeed_mps, alpha_rad.cos(), density_kgpm3, thrust_n)
    }

    #[inline]
    fn duct_flow_cos(
        &self,
        airspeed_mps: f64,
        cos_alpha: f64,
        density_kgpm3: f64,
        thrust_n: f64,
    ) -> DuctFlow {
        let qbar = 0.5 * density_kgpm3 * airspeed_mps * airspeed_mps;
        let induced =
            (thrust_n.max(0.0) / (density_kgpm3 * self.spec.geometry.duct_exit_area_m2)).sqrt();
        let exit = match self.spec.duct_law {
            DuctFlowLaw::CosAlphaPlusInduced => airspeed_mps * cos_alpha + induced,
            DuctFlowLaw::OnePlusInduced => airspeed_mps + induced,
            DuctFlowLaw::ConstantFactor { factor } => factor.sqrt() * airspeed_mps,
        };
        let dynamic_pressure_pa = match self.spec.duct_law {
            DuctFlowLaw::ConstantFactor { factor } => factor * qbar,
            _ => 0.5 * density_kgpm3 * exit * exit,
        };
        DuctFlow {
            induced_mps: induced,
            exit_mps: exit,
            dynamic_pressure_pa,
            freestream_dynamic_pressure_pa: qbar,
        }
    }

    /// Evaluates the model component by component.
    ///
    /// # Errors
    /// Non-finite inputs, negative airspeed or non-positive density, or a curve with the
    /// `Error` policy evaluated outside its range.
    pub fn breakdown(&self, input: &AeroInput) -> Result<Breakdown, AeroError> {
        self.breakdown_with_angles(
            input,
            &FlowAngles::from_angles(input.air.alpha_rad, input.air.beta_rad),
        )
    }

    /// [`ComponentBuildUp::breakdown`] with the sines and cosines of alpha and beta given
    /// (see [`FlowAngles`]).
    ///
    /// # Errors
    /// As [`ComponentBuildUp::breakdown`].
    #[inline(always)]
    pub fn breakdown_with_angles(
        &self,
        input: &AeroInput,
        angles: &FlowAngles,
    ) -> Result<Breakdown, AeroError> {
        match &self.compiled {
            Compiled::Extrapolating(curves) => self.build_up(curves, input, angles),
            _ => self.build_up_cold(input, angles),
        }
    }

    /// The build-up on curves with range policies or beyond cubics, kept out of line so that
    /// the hot path's code and registers are the extrapolating cubics' alone.
    #[inline(never)]
    fn build_up_cold(
        &self,
        input: &AeroInput,
        angles: &FlowAngles,
    ) -> Result<Breakdown, AeroError> {
        match &self.compiled {
            Compiled::Cubic(curves) => self.build_up(curves, input, angles),
            _ => self.build_up(&CurveSet::of(&self.spec), input, angles),
        }
    }

    /// The build-up on a set of the spec's curves (as they are, or compiled).
    #[inline(always)]
    fn build_up<C: Eval>(
        &self,
        curves: &CurveSet<C>,
        input: &AeroInput,
        angles: &FlowAngles,
    ) -> Result<Breakdown, AeroError> {
        let AeroInput {
            air,
            surfaces: d,
            thrust_n,
        } = *input;
        let values = [
            air.airspeed_mps,
            air.alpha_rad,
            air.beta_rad,
            air.density_kgpm3,
            air.p_radps,
            air.q_radps,
            air.r_radps,
            d.delta_ht_rad,
            d.delta_vt_rad,
            d.delta_s_rad,
            thrust_n,
        ];
        // One branch for all; the error is built out of line.
        let finite = values.iter().fold(true, |all, v| all & v.is_finite());
        if !finite | (air.airspeed_mps < 0.0) | (air.density_kgpm3 <= 0.0) {
            return Err(input_error(&values));
        }
        let s = &self.spec;
        let (area, span) = (s.geometry.wing_area_m2, s.geometry.span_m);
        let v = air.airspeed_mps;
        let (alpha, beta) = (air.alpha_rad, air.beta_rad);
        let (sca, scb) = (angles.alpha, angles.beta);
        let duct = self.duct_flow_cos(v, sca.1, air.density_kgpm3, thrust_n);
        let qs = duct.freestream_dynamic_pressure_pa * area;
        let qsb = qs * span;

        // Wing-body: forces in wind axes, moments in stability axes (eqs 3.1-3.3, 3.9-3.11).
        let wb = &s.wing_body;
        let [c_lift, c_drag, c_pitch, c_side, c_roll, c_yaw] = &curves.wing_body;
        let cl = eval(c_lift, alpha, "alpha")?;
        let cd = eval(c_drag, alpha, "alpha")?;
        let cm = eval(c_pitch, alpha, "alpha")?;
        let cy = eval(c_side, beta, "beta")?;
        let croll = eval(c_roll, beta, "beta")?;
        let cn = eval(c_yaw, beta, "beta")?;
        let force_wind = BodyVector::new(-cd.value * qs, cy.value * qs, -cl.value * qs);
        // Strip-theory roll and yaw damping in stability axes (App. B3, eqs B.50-B.55).
        let (sa, ca) = sca;
        let p_s = air.p_radps * ca + air.r_radps * sa;
        let r_s = -air.p_radps * sa + air.r_radps * ca;
        let k = air.density_kgpm3 * v * wb.strip_integral_m4;
        // k p_s and 2 k r_s are formed while the coefficients of alpha are computed.
        let (kp, kr) = (k * p_s, 2.0 * k * r_s);
        let l_damp = kr * cl.value - kp * (cl.slope + cd.value);
        let n_damp = kp * (cd.slope - cl.value) - kr * cd.value;
        let moment_stab = BodyVector::new(
            croll.value * qsb + l_damp,
            cm.value * qsb,
            cn.value * qsb + n_damp,
        );
        let wing_body = Wrench {
            force_n: wind_to_body(force_wind, sca, scb),
            moment_nm: stability_to_body(moment_stab, sca),
        };

        // Tails and stators in the duct-exit flow along body x (eqs 3.4-3.8, 3.12, 3.14-3.16).
        let qt_s = duct.dynamic_pressure_pa * area;
        let inv_v_rate = 1.0 / v.max(s.rate_min_airspeed_mps);
        let tails = DuctExit {
            inv_v_rate,
            qt_s,
            span,
        };
        let (a_h, ht_lift, ht_drag, ht_moment) = tails.surface(
            &curves.horizontal_tail,
            s.horizontal_tail.arm_m,
            d.delta_ht_rad,
            air.q_radps,
            "delta_ht",
        )?;
        let horizontal_tail = Wrench {
            force_n: BodyVector::new(-ht_drag, 0.0, -ht_lift),
            moment_nm: BodyVector::new(0.0, ht_moment, 0.0),
        };
        let (a_v, vt_side, vt_drag, vt_moment) = tails.surface(
            &curves.vertical_tail,
            s.vertical_tail.arm_m,
            d.delta_vt_rad,
            air.r_radps,
            "delta_vt",
        )?;
        let vertical_tail = Wrench {
            force_n: BodyVector::new(-vt_drag, vt_side, 0.0),
            moment_nm: BodyVector::new(0.0, 0.0, vt_moment),
        };
        let st_drag = eval(&curves.stators[0], d.delta_s_rad, "delta_s")?;
        let st_roll = eval(&curves.stators[1], d.delta_s_rad, "delta_s")?;
        let stators = Wrench {
            force_n: BodyVector::new(-st_drag.value * qt_s, 0.0, 0.0),
            moment_nm: BodyVector::new(st_roll.value * qt_s * span, 0.0, 0.0),
        };
        let motor = Wrench {
            force_n: BodyVector::ZERO,
            moment_nm: BodyVector::new(s.motor.torque_per_thrust_m * thrust_n, 0.0, 0.0),
        };

        let e = &s.envelope;
        let mut envelope = EnvelopeFlags::default();
        envelope.set_if(EnvelopeFlags::ALPHA, outside(e.alpha_rad, alpha));
        envelope.set_if(EnvelopeFlags::BETA, outside(e.beta_rad, beta));
        envelope.set_if(EnvelopeFlags::DELTA_HT, outside(e.delta_ht_rad, a_h));
        envelope.set_if(EnvelopeFlags::DELTA_VT, outside(e.delta_vt_rad, a_v));
        envelope.set_if(
            EnvelopeFlags::DELTA_S,
            outside(e.delta_s_rad, d.delta_s_rad),
        );
        envelope.set_if(EnvelopeFlags::THRUST, thrust_n < 0.0);
        Ok(Breakdown {
            wing_body,
            horizontal_tail,
            vertical_tail,
            stators,
            motor,
            duct,
            envelope,
        })
    }
}

/// The duct-exit flow over the tails: `q_t S`, the span, `1 / max(V, V_min)`.
struct DuctExit {
    inv_v_rate: f64,
    qt_s: f64,
    span: f64,
}

impl DuctExit {
    /// Incidence `deflection + rate arm / V` (the rate-induced part, eqs 3.4-3.7), and force
    /// along the surface normal, drag and moment of a duct surface (see the module docs).
    #[inline(always)]
    fn surface<C: Eval>(
        &self,
        s: &SurfaceCurves<C>,
        arm_m: f64,
        deflection: f64,
        rate_radps: f64,
        quantity: &'static str,
    ) -> Result<(f64, f64, f64, f64), AeroError> {
        let DuctExit {
            inv_v_rate,
            qt_s,
            span,
        } = *self;
        let incidence = deflection + rate_radps * arm_m * inv_v_rate;
        let lift = eval(&s.lift, incidence, quantity)?.value * qt_s;
        let drag = eval(&s.drag, incidence, quantity)?.value * qt_s;
        let moment = match &s.moment {
            Some(cm) => {
                let static_lift = eval(&s.lift, deflection, quantity)?.value * qt_s;
                eval(cm, deflection, quantity)?.value * qt_s * span - arm_m * (lift - static_lift)
            }
            None => -arm_m * lift,
        };
        Ok((incidence, lift, drag, moment))
    }
}

impl AeroModel for ComponentBuildUp {
    #[inline]
    fn evaluate(&self, input: &AeroInput) -> Result<AeroOutput, AeroError> {
        self.evaluate_with_angles(
            input,
            &FlowAngles::from_angles(input.air.alpha_rad, input.air.beta_rad),
        )
    }
    #[inline(always)]
    fn evaluate_with_angles(
        &self,
        input: &AeroInput,
        angles: &FlowAngles,
    ) -> Result<AeroOutput, AeroError> {
        let b = self.breakdown_with_angles(input, angles)?;
        Ok(AeroOutput {
            wrench: b.total(),
            envelope: b.envelope,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        /// The velocity-derived angles are the platform's `atan2(w, u)`, `asin(v / V)`, and
        /// their sines and cosines give the model of the angles themselves:
        /// `evaluate_with_angles(from_body_velocity)` equals `evaluate` to rounding.
        #[test]
        fn analytic_flow_angles_from_velocity_match_the_angles(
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
            let angles = AirAngles::from_body_velocity([u, v, w]);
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
                (got.force_n.x, want.force_n.x), (got.force_n.y, want.force_n.y),
                (got.force_n.z, want.force_n.z), (got.moment_nm.x, want.moment_nm.x),
                (got.moment_nm.y, want.moment_nm.y), (got.moment_nm.z, want.moment_nm.z),
            ] {
                proptest::prop_assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
            }
        }
    }

    proptest::proptest! {
        /// The compiled curves give the model of the spec's curves: the thesis model with and
        /// without compilation agree to rounding on every component, inside the envelope and
        /// beyond it.
        #[test]
        fn compiled_model_is_the_spec_model(
            speed in 0.0f64..30.0, alpha in -0.6f64..1.6, beta in -0.5f64..0.5,
            p in -2.0f64..2.0, q in -2.0f64..2.0, r in -2.0f64..2.0,
            dht in -0.5f64..0.5, dvt in -0.5f64..0.5, ds in -0.3f64..0.3, thrust_n in 0.0f64..6.0,
        ) {
            let compiled = crate::thesis::thesis_mav().aero;
            proptest::prop_assert!(matches!(compiled.compiled, Compiled::Extrapolating(_)));
            let general = ComponentBuildUp { spec: compiled.spec.clone(), compiled: Compiled::None };
            let mut ranged = general.clone();
            ranged.compiled = match CurveSet::of(&ranged.spec).map(|c| Cubic::compile(c)) {
                Some(c) => Compiled::Cubic(c),
                None => Compiled::None,
            };
            proptest::prop_assert!(matches!(ranged.compiled, Compiled::Cubic(_)));
            let input = AeroInput {
                air: AirData {
                    airspeed_mps: speed, alpha_rad: alpha, beta_rad: beta, density_kgpm3: 1.225,
                    p_radps: p, q_radps: q, r_radps: r,
                },
                surfaces: Surfaces { delta_ht_rad: dht, delta_vt_rad: dvt, delta_s_rad: ds },
                thrust_n,
            };
            let want = general.breakdown(&input).unwrap();
            for got in [compiled.breakdown(&input).unwrap(), ranged.breakdown(&input).unwrap()] {
            proptest::prop_assert_eq!(got.envelope, want.envelope);
            let scale = 1.0 + 0.5 * 1.225 * (speed + 10.0).powi(2);
            for (g, w) in [
                (got.wing_body, want.wing_body), (got.horizontal_tail, want.horizontal_tail),
                (got.vertical_tail, want.vertical_tail), (got.stators, want.stators),
                (got.motor, want.motor),
            ] {
                for (x, y) in [
                    (g.force_n.x, w.force_n.x), (g.force_n.y, w.force_n.y),
                    (g.force_n.z, w.force_n.z), (g.moment_nm.x, w.moment_nm.x),
                    (g.moment_nm.y, w.moment_nm.y), (g.moment_nm.z, w.moment_nm.z),
                ] {
                    proptest::prop_assert!((x - y).abs() <= 1e-13 * scale, "{} vs {}", x, y);
                }
            }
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
            let a = AirAngles::from_body_velocity([u, v, w]);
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
        let a = AirAngles::from_body_velocity([0.0, 3.0, 0.0]);
        assert_eq!(
            (a.airspeed_mps, a.alpha_rad, a.beta_rad),
            (3.0, 0.0, half_pi)
        );
        assert_eq!(a.flow, FlowAngles::from_angles(0.0, half_pi));
        assert!((a.flow.beta.0 - 1.0).abs() < 1e-15 && a.flow.beta.1.abs() < 1e-15);
        // At rest every angle is 0; a non-finite velocity gives non-finite angles.
        let rest = AirAngles::from_body_velocity([0.0, 0.0, 0.0]);
        assert_eq!(
            (rest.airspeed_mps, rest.alpha_rad, rest.beta_rad),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(rest.flow, FlowAngles::from_angles(0.0, 0.0));
        let nan = AirAngles::from_body_velocity([f64::NAN, 0.0, 1.0]);
        assert!(nan.airspeed_mps.is_nan() && nan.alpha_rad.is_nan() && nan.flow.alpha.0.is_nan());
    }
}
