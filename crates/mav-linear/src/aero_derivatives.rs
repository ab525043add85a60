//! The thesis's analytic derivatives ([`crate::formulas`]) fed from OUR aerodynamic model:
//! [`DerivativeInputs`] from a `mav-aero` [`ComponentBuildUp`] at an operating point
//! (usually a `mav-trim` trim point).
//!
//! ```text
//! qbar = rho V^2 / 2 and U_e = V (the thesis's convention, docs/model.md#parameters; also the V of
//! the model's rate incidences q l_HT / V, r l_VT / V)
//! wing-body C_L, C_D, C_m and their alpha slopes: the model's curves and their analytic
//!   slopes at alpha_e; C_y,beta, C_l,beta, C_n,beta: the slopes at beta_e
//! tail: C_L,HT, dC_L,HT/d delta, dC_D,HT/d delta, dC_m,HT/d delta at delta_HT of the point
//!   (no HT moment curve: dC_m/d delta = -l_HT/b dC_L/d delta); D_t = C_D,HT + C_D,VT + C_D,S
//! stators: dC_l,S/d delta at delta_S
//! N_d: TailFactor::ThesisTables = 1.52361 (every printed derivative, docs/model.md#parameters)
//!      TailFactor::Consistent   = n^2 = q_t / qbar of the point's duct flow (2.2182 at the
//!                                 thesis level trim; docs/model.md#i2)
//! ```
//! The formulas have a single tail slope (HT lift = VT side force, eqs 3.4/3.7) and treat the
//! vertical tail's yaw moment as `-l_VT F_y`: a model whose VT slope differs from its HT slope
//! at the point, or whose VT has its own moment curve, is refused
//! ([`LinearError::InvalidParameter`]).

use mav_aero::{AeroInput, ComponentBuildUp, MassProperties};
use mav_dynamics::environment::{Atmosphere, WindField};
use mav_dynamics::{Aircraft, Controls, State};
use mav_trim::TrimPoint;

use crate::error::{LinearError, Result, finite, positive};
use crate::formulas::DerivativeInputs;

/// The tail/stator dynamic-pressure factor `N_d` of the printed derivatives (inferred; it
/// equals |C_y,beta| to 5 digits; docs/model.md, "Reconstructed parameters" and I2).
pub const THESIS_TABLES_TAIL_FACTOR: f64 = 1.52361;

/// Which tail/stator dynamic-pressure factor the derivative formulas use.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum TailFactor {
    /// `N_d = 1.52361`, as every derivative of the thesis's tables (docs/model.md#i2).
    ThesisTables,
    /// `N_d = n^2 = q_t / qbar` of the operating point's duct flow: consistent with the trim
    /// and with the nonlinear model (2.2182 at the thesis level trim).
    #[default]
    Consistent,
}

/// Derivative inputs from a component build-up model, mass properties and an aerodynamic
/// operating point (air data with zero rates, surfaces, thrust; module docs).
///
/// # Errors
/// [`LinearError::InvalidParameter`] for a non-positive airspeed or density, a VT slope that
/// differs from the HT slope, or a VT moment curve; [`LinearError::Aero`] if a curve refuses
/// the point (the `Error` out-of-range policy); [`LinearError::NonFinite`].
pub fn derivative_inputs(
    aero: &ComponentBuildUp,
    mass: &MassProperties,
    point: &AeroInput,
    tail: TailFactor,
) -> Result<DerivativeInputs> {
    let air = point.air;
    let v = positive("airspeed_mps", air.airspeed_mps)?;
    let rho = positive("density_kgpm3", air.density_kgpm3)?;
    let alpha = finite("alpha_rad", air.alpha_rad)?;
    let beta = finite("beta_rad", air.beta_rad)?;
    let d = point.surfaces;
    finite("delta_ht_rad", d.delta_ht_rad)?;
    finite("delta_vt_rad", d.delta_vt_rad)?;
    finite("delta_s_rad", d.delta_s_rad)?;
    finite("thrust_n", point.thrust_n)?;
    let spec = aero.spec();
    let ev = |c: &mav_aero::Curve, x: f64, q: &'static str| c.eval(x).map_err(|e| e.named(q));
    let wb = &spec.wing_body;
    let (cl, cd, cm) = (
        ev(&wb.lift, alpha, "alpha")?,
        ev(&wb.drag, alpha, "alpha")?,
        ev(&wb.pitch, alpha, "alpha")?,
    );
    let (cy, croll, cn) = (
        ev(&wb.side, beta, "beta")?,
        ev(&wb.roll, beta, "beta")?,
        ev(&wb.yaw, beta, "beta")?,
    );
    let ht = &spec.horizontal_tail;
    let vt = &spec.vertical_tail;
    let ht_l = ev(&ht.lift, d.delta_ht_rad, "delta_ht")?;
    let ht_d = ev(&ht.drag, d.delta_ht_rad, "delta_ht")?;
    let span = spec.geometry.span_m;
    let cm_delta_ht = match &ht.moment {
        Some(c) => ev(c, d.delta_ht_rad, "delta_ht")?.slope,
        None => -ht.arm_m / span * ht_l.slope,
    };
    let vt_l = ev(&vt.lift, d.delta_vt_rad, "delta_vt")?;
    let vt_d = ev(&vt.drag, d.delta_vt_rad, "delta_vt")?;
    if (vt_l.slope - ht_l.slope).abs() > 1e-12 * ht_l.slope.abs().max(1.0) {
        return Err(LinearError::InvalidParameter {
            name: "vertical_tail.lift slope",
            value: vt_l.slope,
            reason: "the formulas take one tail slope: it must equal the horizontal tail's",
        });
    }
    if vt.moment.is_some() {
        return Err(LinearError::InvalidParameter {
            name: "vertical_tail.moment",
            value: f64::NAN,
            reason: "the formulas take the VT yaw moment as -l_VT F_y (no moment curve)",
        });
    }
    let st_d = ev(&spec.stators.drag, d.delta_s_rad, "delta_s")?;
    let st_l = ev(&spec.stators.roll, d.delta_s_rad, "delta_s")?;
    let tail_factor = match tail {
        TailFactor::ThesisTables => THESIS_TABLES_TAIL_FACTOR,
        TailFactor::Consistent => aero
            .duct_flow(v, alpha, rho, point.thrust_n)
            .factor()
            .unwrap_or(f64::NAN),
    };
    let i = mass.inertia();
    let inputs = DerivativeInputs {
        qbar_pa: 0.5 * rho * v * v,
        wing_area_m2: spec.geometry.wing_area_m2,
        span_m: span,
        u_e_mps: v,
        alpha_e_rad: alpha,
        mass_kg: mass.mass_kg(),
        ixx_kgm2: i.ixx(),
        iyy_kgm2: i.iyy(),
        izz_kgm2: i.izz(),
        l_ht_m: ht.arm_m,
        l_vt_m: vt.arm_m,
        wing_c_y2_integral_m4: wb.strip_integral_m4,
        cl_wb: cl.value,
        cd_wb: cd.value,
        cl_alpha_wb: cl.slope,
        cd_alpha_wb: cd.slope,
        cm_alpha_wb: cm.slope,
        tail_factor: finite("tail_factor", tail_factor)?,
        cl_ht: ht_l.value,
        cl_delta_tail: ht_l.slope,
        cd_delta_ht: ht_d.slope,
        cm_delta_ht,
        tail_stator_drag: ht_d.value + vt_d.value + st_d.value,
        cy_beta: cy.slope,
        cl_beta: croll.slope,
        cn_beta: cn.slope,
        cl_delta_s: st_l.slope,
    };
    Ok(inputs)
}

/// [`derivative_inputs`] at a state of an aircraft (its air data, density and mass; the
/// aircraft's aerodynamic model must be a [`ComponentBuildUp`]).
///
/// # Errors
/// As [`derivative_inputs`]; [`LinearError::Model`] if the aircraft refuses the state.
pub fn derivative_inputs_at<W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<ComponentBuildUp, W, E>,
    state: &State,
    controls: &Controls,
    tail: TailFactor,
) -> Result<DerivativeInputs> {
    let out = aircraft.outputs(0.0, state, controls)?;
    let point = out.aero_input(controls, [0.0; 3]);
    derivative_inputs(aircraft.aero(), aircraft.mass(), &point, tail)
}

/// [`derivative_inputs_at`] a `mav-trim` trim point.
///
/// # Errors
/// As [`derivative_inputs_at`].
pub fn derivative_inputs_at_trim<W: WindField, E: Atmosphere>(
    aircraft: &Aircraft<ComponentBuildUp, W, E>,
    trim: &TrimPoint,
    tail: TailFactor,
) -> Result<DerivativeInputs> {
    derivative_inputs_at(aircraft, &trim.state, &trim.controls, tail)
}
