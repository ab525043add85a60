//! The component build-up model of the thesis (ch.3 §2, eqs 3.1-3.16, 4.29-4.36, App. B).
//!
//! ```text
//! qbar = rho V^2 / 2,  q_t = rho V_exit^2 / 2 = n^2 qbar        (duct-exit dynamic pressure)
//! V_exit = V cos(alpha) + sqrt(T / (rho A))   (eq 3.14, first form: the one that fits the trims)
//!          (or V cos(alpha)/2 + sqrt((V cos(alpha)/2)^2 + T/(rho A)), momentum theory);
//!          at V = 0 both give q_t = T / (2 A): the tails and stators keep the fan's flow
//!
//! wing-body (wind axes):   [-D, C, -L] = qbar S [-C_D(a), C_y(b), -C_L(a)]
//!   moments (stability):   [l, m, n]   = qbar S b [C_l(b), C_m(a), C_n(b)]
//!   strip-theory damping:  l_s += rho V J [-(C_La + C_D) p_s + 2 C_L r_s]          (App. B3)
//!                          n_s += rho V J [ (C_Da - C_L) p_s - 2 C_D r_s]
//! outside the envelope (with a PostStall table): w (the above) + (1 - w) (flat plate), C^1
//! horizontal tail, in the duct flow along body x (incidence a_h = d_HT + q l_HT / V_rate,
//! V_rate = max(V, sqrt(T / (rho A)), V_floor): V in cruise, the fan's exit velocity in hover):
//!   F = q_t S [-C_D,HT(a_h), 0, -C_L,HT(a_h)]
//!   M = q_t S b C_m,HT(d_HT) - l_HT q_t S [C_L,HT(a_h) - C_L,HT(d_HT)]          (rate damping)
//! vertical tail (incidence a_v = d_VT + r l_VT / V_rate):
//!   F = q_t S [-C_D,VT(a_v), C_Y,VT(a_v), 0],  N = -l_VT F_y  (or a moment curve like the HT)
//! stators: F = q_t S [-C_D,S(d_S), 0, 0],  L = q_t S b C_l,S(d_S)
//! motor reaction torque: L = k_Q T
//! ```
//! Every moment coefficient, pitch included, is normalised with `qbar S b` (thesis eq 3.37).

use mav_frames::{Stability, Vec3, Wind};
use serde::{Deserialize, Serialize};

use crate::AeroError;
use crate::axes::{Wrench, stability_to_body, wind_to_body};
use crate::compiled::{Compiled, CurveSet, SurfaceCurves};
use crate::curve::{CurveValue, Eval, RangeError};
use crate::input::{AeroInput, AirData, EnvelopeFlags, FlowAngles};
use crate::model::{AeroModel, AeroOutput};
use crate::plausibility::{Implausible, Plausibility};
use crate::spec::{AeroSpec, DuctFlowLaw, PostStall, ReferenceGeometry, positive};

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
    // `#[inline]`: `evaluate` (inlined into dependents) calls it; out of line, a dependent's
    // `evaluate` took 100-140 ns instead of 60-66 ns (the wrench comes back through memory).
    #[inline]
    pub fn total(&self) -> Wrench {
        // The wing-body last: it waits on alpha and beta, the others do not.
        self.wing_body + ((self.horizontal_tail + self.vertical_tail) + (self.stators + self.motor))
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

#[inline]
fn outside(r: [f64; 2], x: f64) -> bool {
    x < r[0] || x > r[1]
}

/// The error of a build-up input set that failed the hot path's one test: the first non-finite
/// value (in [`AirData`](crate::AirData), surfaces, thrust order), else a negative airspeed, else a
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
    /// Validates a description into a model, with the default [`Plausibility`] (policy
    /// `Error`): [`ComponentBuildUp::new_with`] without the warnings.
    ///
    /// # Errors
    /// As [`ComponentBuildUp::new_with`].
    pub fn new(spec: AeroSpec) -> Result<Self, AeroError> {
        Self::new_with(spec, &Plausibility::default()).map(|(m, _)| m)
    }

    /// Validates a description into a model, the tail arms checked against
    /// `plausibility.arm_m`; the findings of a `Warn` policy are returned beside it.
    ///
    /// # Errors
    /// Non-positive or non-finite geometry, a non-finite arm, strip integral, motor constant
    /// or duct factor, a negative strip integral, unordered envelope ranges, invalid curves;
    /// an arm outside its plausible range under the `Error` policy ([`AeroError::Implausible`]);
    /// bad plausibility ranges ([`AeroError::InvalidRange`]).
    pub fn new_with(
        spec: AeroSpec,
        plausibility: &Plausibility,
    ) -> Result<(Self, Vec<Implausible>), AeroError> {
        plausibility.validate()?;
        spec.validate()?;
        let mut warnings = Vec::new();
        spec.check_plausibility(plausibility, &mut warnings)?;
        let compiled = Compiled::of(&spec);
        Ok((ComponentBuildUp { spec, compiled }, warnings))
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

    /// The post-stall model in use (`None`: the fits alone, extrapolated by their policies).
    pub fn post_stall(&self) -> Option<&PostStall> {
        self.spec.post_stall.as_ref()
    }

    /// The same model with another post-stall model, or none (`None`: the thesis's fits alone
    /// at every angle, as before the post-stall model existed).
    ///
    /// # Errors
    /// As the `[aero.post_stall]` table of a vehicle file: non-finite coefficients, a
    /// non-positive normal force or blend width, a blend that reaches a pole
    /// ([`AeroError::BlendTooWide`]).
    pub fn with_post_stall(mut self, post_stall: Option<PostStall>) -> Result<Self, AeroError> {
        self.spec.post_stall = post_stall;
        self.spec.validate()?;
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
        let induced_squared =
            thrust_n.max(0.0) / (density_kgpm3 * self.spec.geometry.duct_exit_area_m2);
        let induced = induced_squared.sqrt();
        let exit = match self.spec.duct_law {
            DuctFlowLaw::CosAlphaPlusInduced => airspeed_mps * cos_alpha + induced,
            DuctFlowLaw::OnePlusInduced => airspeed_mps + induced,
            DuctFlowLaw::ConstantFactor { factor } => factor.sqrt() * airspeed_mps,
            DuctFlowLaw::Momentum => {
                let half = 0.5 * airspeed_mps * cos_alpha;
                half + (half * half + induced_squared).sqrt()
            }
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
        let e = &self.spec.envelope;
        let (alpha, beta) = (input.air.alpha_rad, input.air.beta_rad);
        // Beyond the fits' range with a post-stall model: out of line, decided before anything
        // is computed (a call, even a cold one, in the middle of the build-up cost the thesis
        // range a quarter of its time).
        let post_stall = self.spec.post_stall.is_some()
            & (outside(e.alpha_rad, alpha) | outside(e.beta_rad, beta));
        match &self.compiled {
            Compiled::Extrapolating(curves) if !post_stall => {
                self.build_up::<_, false>(curves, input, angles)
            }
            _ => self.build_up_cold(input, angles),
        }
    }

    /// The build-up on curves with range policies or beyond cubics, or beyond the envelope
    /// with a post-stall model, kept out of line so that the hot path's code and registers are
    /// the extrapolating cubics' alone.
    #[inline(never)]
    fn build_up_cold(
        &self,
        input: &AeroInput,
        angles: &FlowAngles,
    ) -> Result<Breakdown, AeroError> {
        match &self.compiled {
            Compiled::Extrapolating(curves) => self.build_up::<_, true>(curves, input, angles),
            Compiled::Cubic(curves) => self.build_up::<_, true>(curves, input, angles),
            Compiled::None => self.build_up::<_, true>(&CurveSet::of(&self.spec), input, angles),
        }
    }

    /// The build-up on a set of the spec's curves (as they are, or compiled); the post-stall
    /// model only if `POST_STALL` (otherwise its inputs are inside the envelope, or it has
    /// none).
    #[inline(always)]
    fn build_up<C: Eval, const POST_STALL: bool>(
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
        let (mut alpha, beta) = (air.alpha_rad, air.beta_rad);
        // The post-stall model reads alpha modulo 2 pi (the same sines and cosines).
        if POST_STALL && s.post_stall.is_some() && alpha.abs() > core::f64::consts::PI {
            alpha = wrap_pi(alpha);
        }
        let sca = angles.alpha;
        let duct = self.duct_flow_cos(v, sca.1, air.density_kgpm3, thrust_n);
        let qs = duct.freestream_dynamic_pressure_pa * area;
        let qsb = qs * span;
        let mut wing_body = wing_body_fit(s, curves, &air, alpha, beta, angles, qs, qsb)?;
        let e = &s.envelope;

        // Tails and stators in the duct-exit flow along body x (eqs 3.4-3.8, 3.12, 3.14-3.16).
        let qt_s = duct.dynamic_pressure_pa * area;
        // The tails' own flow speed bounds the rate term's: at V >= sqrt(T/(rho A)) this is the
        // thesis's `q l / V`; below, the fan's static exit velocity (docs/vtol.md).
        // (Finite inputs: a comparison, not `f64::max`, which also orders NaN.)
        let larger = |a: f64, b: f64| if a > b { a } else { b };
        let inv_v_rate = 1.0 / larger(larger(v, duct.induced_mps), s.rate_min_airspeed_mps);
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
            force_n: Vec3::new(-ht_drag, 0.0, -ht_lift),
            moment_nm: Vec3::new(0.0, ht_moment, 0.0),
        };
        let (a_v, vt_side, vt_drag, vt_moment) = tails.surface(
            &curves.vertical_tail,
            s.vertical_tail.arm_m,
            d.delta_vt_rad,
            air.r_radps,
            "delta_vt",
        )?;
        let vertical_tail = Wrench {
            force_n: Vec3::new(-vt_drag, vt_side, 0.0),
            moment_nm: Vec3::new(0.0, 0.0, vt_moment),
        };
        let st_drag = eval(&curves.stators[0], d.delta_s_rad, "delta_s")?;
        let st_roll = eval(&curves.stators[1], d.delta_s_rad, "delta_s")?;
        let stators = Wrench {
            force_n: Vec3::new(-st_drag.value * qt_s, 0.0, 0.0),
            moment_nm: Vec3::new(st_roll.value * qt_s * span, 0.0, 0.0),
        };
        let motor = Wrench {
            force_n: Vec3::ZERO,
            moment_nm: Vec3::new(s.motor.torque_per_thrust_m * thrust_n, 0.0, 0.0),
        };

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
        // Inside the envelope the fits stay as they are.
        if let (true, Some(plate)) = (POST_STALL, &s.post_stall) {
            if envelope.contains(EnvelopeFlags::ALPHA) | envelope.contains(EnvelopeFlags::BETA) {
                let w = blend_weight(alpha, plate.fits_alpha(e), plate.blend_alpha_rad)
                    * blend_weight(beta, plate.fits_beta(e), plate.blend_beta_rad);
                wing_body = plate.blend(wing_body, w, angles, qs, qsb);
            }
        }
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

/// The thesis's wing-body fits: forces in wind axes, moments in stability axes (eqs 3.1-3.3,
/// 3.9-3.11), with the strip-theory damping, turned to body axes.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn wing_body_fit<C: Eval>(
    s: &AeroSpec,
    curves: &CurveSet<C>,
    air: &AirData,
    alpha: f64,
    beta: f64,
    angles: &FlowAngles,
    qs: f64,
    qsb: f64,
) -> Result<Wrench, AeroError> {
    let (sca, scb) = (angles.alpha, angles.beta);
    let wb = &s.wing_body;
    let [c_lift, c_drag, c_pitch, c_side, c_roll, c_yaw] = &curves.wing_body;
    let cl = eval(c_lift, alpha, "alpha")?;
    let cd = eval(c_drag, alpha, "alpha")?;
    let cm = eval(c_pitch, alpha, "alpha")?;
    let cy = eval(c_side, beta, "beta")?;
    let croll = eval(c_roll, beta, "beta")?;
    let cn = eval(c_yaw, beta, "beta")?;
    let force_wind = Vec3::<Wind>::new(-cd.value * qs, cy.value * qs, -cl.value * qs);
    // Strip-theory roll and yaw damping in stability axes (App. B3, eqs B.50-B.55).
    let (sa, ca) = sca;
    let p_s = air.p_radps * ca + air.r_radps * sa;
    let r_s = -air.p_radps * sa + air.r_radps * ca;
    let k = air.density_kgpm3 * air.airspeed_mps * wb.strip_integral_m4;
    // k p_s and 2 k r_s are formed while the coefficients of alpha are computed.
    let (kp, kr) = (k * p_s, 2.0 * k * r_s);
    let l_damp = kr * cl.value - kp * (cl.slope + cd.value);
    let n_damp = kp * (cd.slope - cl.value) - kr * cd.value;
    let moment_stab = Vec3::<Stability>::new(
        croll.value * qsb + l_damp,
        cm.value * qsb,
        cn.value * qsb + n_damp,
    );
    Ok(Wrench {
        force_n: wind_to_body(force_wind, sca, scb),
        moment_nm: stability_to_body(moment_stab, sca),
    })
}

/// `x` modulo 2 pi, in (-pi, pi].
/// (Without `round`, which is a library call on the baseline x86-64; a finite `x` beyond
/// 2^63 turns is not reduced further, it stays finite.)
#[inline(always)]
fn wrap_pi(x: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let r = x - TAU * ((x / TAU) as i64 as f64);
    if r > PI {
        r - TAU
    } else if r <= -PI {
        r + TAU
    } else {
        r
    }
}

/// The blend weight of one angle: 1 on `[lo, hi]`, the smooth step `3 t^2 - 2 t^3` over `width`
/// beyond each end (`t` from 1 at the end to 0 one width out: value and slope continuous), 0
/// further out.
#[inline(always)]
pub(crate) fn blend_weight(x: f64, [lo, hi]: [f64; 2], width: f64) -> f64 {
    let beyond = (x - hi).max(lo - x).max(0.0);
    let t = (1.0 - beyond / width).max(0.0);
    t * t * (3.0 - 2.0 * t)
}

impl PostStall {
    /// The flat-plate wrench at unit air velocity `u` in body axes (see [`PostStall`]).
    #[inline]
    pub(crate) fn plate(&self, angles: &FlowAngles, qs: f64, qsb: f64) -> Wrench {
        let ((sa, ca), (sb, cb)) = (angles.alpha, angles.beta);
        let (ux, uy, uz) = (ca * cb, sb, sa * cb);
        Wrench {
            force_n: Vec3::new(
                -qs * self.axial_force_0 * ux,
                -qs * self.side_force_90 * uy,
                -qs * self.normal_force_90 * uz,
            ),
            moment_nm: Vec3::new(
                qsb * self.roll_90 * uy,
                qsb * self.pitch_90 * uz,
                qsb * self.yaw_90 * uy,
            ),
        }
    }

    /// The fits' wrench blended with the plate's with weight `w < 1` on the fits.
    #[inline(always)]
    fn blend(&self, fit: Wrench, w: f64, angles: &FlowAngles, qs: f64, qsb: f64) -> Wrench {
        let plate = self.plate(angles, qs, qsb);
        if w == 0.0 {
            return plate;
        }
        let mix = |a: Vec3<mav_frames::Body>, b: Vec3<mav_frames::Body>| a * w + b * (1.0 - w);
        Wrench {
            force_n: mix(fit.force_n, plate.force_n),
            moment_nm: mix(fit.moment_nm, plate.moment_nm),
        }
    }
}

/// The duct-exit flow over the tails: `q_t S`, the span, `1 / V_rate`.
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
    #[inline]
    fn duct_flow_at(&self, input: &AeroInput) -> Option<DuctFlow> {
        let air = &input.air;
        Some(self.duct_flow(
            air.airspeed_mps,
            air.alpha_rad,
            air.density_kgpm3,
            input.thrust_n,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::Cubic;
    use crate::input::AirData;
    use mav_frames::Surfaces;

    proptest::proptest! {
        /// The compiled curves give the model of the spec's curves: the thesis model with and
        /// without compilation agree to rounding on every component, inside the envelope and
        /// beyond it.
        #[test]
        fn prop_compiled_model_is_the_spec_model(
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
                    (g.force_n.x(), w.force_n.x()), (g.force_n.y(), w.force_n.y()),
                    (g.force_n.z(), w.force_n.z()), (g.moment_nm.x(), w.moment_nm.x()),
                    (g.moment_nm.y(), w.moment_nm.y()), (g.moment_nm.z(), w.moment_nm.z()),
                ] {
                    proptest::prop_assert!((x - y).abs() <= 1e-13 * scale, "{} vs {}", x, y);
                }
            }
            }
        }
    }
}
