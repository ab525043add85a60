//! The thesis's analytic stability and control derivatives (Table 4.1, App. C1.1,
//! eqs 4.24-4.36) as functions of plain aerodynamic inputs, so that any aero model can feed
//! them (docs/model.md#derivatives).
//!
//! ```text
//! c = cos a_e, s = sin a_e, k = qS/(m U_e), rho = 2 qbar / U_e^2
//! C_D = C_D,WB + N_d [D_t c + C_L,HT s]          (tail forces along body axes)
//! C_L = C_L,WB + N_d [C_L,HT c - D_t s]
//! X_u = -2 C_D k      Z_u = -2 C_L k      M_u = 0
//! X_w = -(C_Da,WB - C_L) k      Z_w = -(C_La,WB + C_D) k      M_w = C_ma,WB qSb/(Iyy U_e)
//! X_q = -(C_Dd c + C_Ld s) N_d l_HT k   Z_q = -(C_Ld c - C_Dd s) N_d l_HT k
//! M_q = -C_Ld N_d l_HT^2 qS/(Iyy U_e)
//! X_d = -(C_Dd c + C_Ld s) N_d qS/m     Z_d = -(C_Ld c - C_Dd s) N_d qS/m
//! M_d = C_md,HT N_d qSb/Iyy
//!   (stability axes; C_Ld = dC_L,HT/d delta, C_Dd = dC_D,HT/d delta at the trim deflection)
//!
//! Body axes (lateral, eqs 4.24-4.36):
//! Y_b = C_yb qS/m     L_b = [C_lb c - C_nb s] qSb/Ixx     N_b = [C_lb s + C_nb c] qSb/Izz
//! Y_p = 0             Y_r = C_La,VT N_d qS l_VT/(m U_e)
//! L_p = -(rho U_e J/Ixx) [(C_La + C_D) c^2 + 2 C_D s^2 + (C_Da + C_L) s c]
//! L_r = -(rho U_e J/Ixx) [-2 C_L c^2 + (C_Da - C_L) s^2 + (C_La - C_D) s c]
//! N_p = +(rho U_e J/Izz) [(C_Da - C_L) c^2 - 2 C_L s^2 + (C_D - C_La) s c]
//! N_r = +(rho U_e J/Izz) [-2 C_D c^2 - (C_La + C_D) s^2 + (C_Da + C_L) s c]
//!       - C_La,VT N_d l_VT^2 qS/(Izz U_e)
//!   (C_L, C_D, C_La, C_Da of the wing-body at alpha_e; J = int_0^{b/2} c(y) y^2 dy)
//! Y_dVT = C_La,VT N_d qS/m      N_dVT = -C_La,VT N_d qS l_VT/Izz      L_dS = C_ldS N_d qSb/Ixx
//! ```
//! `N_d` is the tail/stator dynamic-pressure factor. The thesis uses `N_d = 1.52361` in every
//! derivative although its trims use `n^2 = 2.218` (docs/model.md#i2); the caller chooses.

use crate::derivatives::{Axes, Body, LateralDerivatives, LongitudinalDerivatives, Stability};
use crate::error::{Result, finite, positive};

/// Plain inputs of the derivative formulas. SI units, radians; every coefficient is
/// dimensionless and every moment coefficient is normalised by `qbar S b` (thesis eq 3.37).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivativeInputs {
    /// Dynamic pressure `qbar` (Pa).
    pub qbar_pa: f64,
    /// Wing reference area `S` (m^2).
    pub wing_area_m2: f64,
    /// Span `b` (m).
    pub span_m: f64,
    /// Reference speed `U_e` used in the derivative denominators (m/s) (the thesis uses V).
    pub u_e_mps: f64,
    /// Angle of attack `alpha_e` (rad).
    pub alpha_e_rad: f64,
    /// Mass (kg).
    pub mass_kg: f64,
    /// `I_xx` (kg m^2).
    pub ixx_kgm2: f64,
    /// `I_yy` (kg m^2).
    pub iyy_kgm2: f64,
    /// `I_zz` (kg m^2).
    pub izz_kgm2: f64,
    /// cg to horizontal-tail aerodynamic centre (m).
    pub l_ht_m: f64,
    /// cg to vertical-tail aerodynamic centre (m).
    pub l_vt_m: f64,
    /// `J = int_0^{b/2} c(y) y^2 dy` (m^4).
    pub wing_c_y2_integral_m4: f64,
    /// Wing-body `C_L` at `alpha_e`.
    pub cl_wb: f64,
    /// Wing-body `C_D` at `alpha_e`.
    pub cd_wb: f64,
    /// Wing-body `dC_L/dalpha` (1/rad).
    pub cl_alpha_wb: f64,
    /// Wing-body `dC_D/dalpha` at `alpha_e` (1/rad).
    pub cd_alpha_wb: f64,
    /// Wing-body `dC_m/dalpha` (1/rad).
    pub cm_alpha_wb: f64,
    /// Tail/stator dynamic-pressure factor `N_d`.
    pub tail_factor: f64,
    /// Horizontal-tail `C_L,HT` at the trim deflection.
    pub cl_ht: f64,
    /// Tail lift slope `dC_L,HT/d delta` (also the VT side-force slope) (1/rad).
    pub cl_delta_tail: f64,
    /// `dC_D,HT/d delta` at the trim deflection (1/rad).
    pub cd_delta_ht: f64,
    /// `dC_m,HT/d delta` (1/rad).
    pub cm_delta_ht: f64,
    /// Sum of tail and stator drag coefficients `D_t = C_D,S + C_D,VT + C_D,HT`.
    pub tail_stator_drag: f64,
    /// Wing-body `C_y,beta` (1/rad).
    pub cy_beta: f64,
    /// Wing-body `C_l,beta` (1/rad).
    pub cl_beta: f64,
    /// Wing-body `C_n,beta` (1/rad).
    pub cn_beta: f64,
    /// Stator `C_l,delta_S` (1/rad).
    pub cl_delta_s: f64,
}

impl DerivativeInputs {
    fn check(&self) -> Result<()> {
        for (n, v) in [
            ("qbar_pa", self.qbar_pa),
            ("wing_area_m2", self.wing_area_m2),
            ("span_m", self.span_m),
            ("u_e_mps", self.u_e_mps),
            ("mass_kg", self.mass_kg),
            ("ixx_kgm2", self.ixx_kgm2),
            ("iyy_kgm2", self.iyy_kgm2),
            ("izz_kgm2", self.izz_kgm2),
        ] {
            positive(n, v)?;
        }
        for (n, v) in [
            ("alpha_e_rad", self.alpha_e_rad),
            ("l_ht_m", self.l_ht_m),
            ("l_vt_m", self.l_vt_m),
            ("wing_c_y2_integral_m4", self.wing_c_y2_integral_m4),
            ("cl_wb", self.cl_wb),
            ("cd_wb", self.cd_wb),
            ("cl_alpha_wb", self.cl_alpha_wb),
            ("cd_alpha_wb", self.cd_alpha_wb),
            ("cm_alpha_wb", self.cm_alpha_wb),
            ("tail_factor", self.tail_factor),
            ("cl_ht", self.cl_ht),
            ("cl_delta_tail", self.cl_delta_tail),
            ("cd_delta_ht", self.cd_delta_ht),
            ("cm_delta_ht", self.cm_delta_ht),
            ("tail_stator_drag", self.tail_stator_drag),
            ("cy_beta", self.cy_beta),
            ("cl_beta", self.cl_beta),
            ("cn_beta", self.cn_beta),
            ("cl_delta_s", self.cl_delta_s),
        ] {
            finite(n, v)?;
        }
        Ok(())
    }

    /// Total `(C_L, C_D)` in stability axes including the tail/stator forces along body x.
    pub fn total_lift_drag(&self) -> (f64, f64) {
        let (s, c) = self.alpha_e_rad.sin_cos();
        let nd = self.tail_factor;
        let cd = self.cd_wb + nd * (self.tail_stator_drag * c + self.cl_ht * s);
        let cl = self.cl_wb + nd * (self.cl_ht * c - self.tail_stator_drag * s);
        (cl, cd)
    }

    /// Longitudinal derivatives in stability axes (App. C1.1 form, `M_u = 0`).
    ///
    /// # Errors
    /// [`crate::LinearError::InvalidParameter`] for non-positive `qbar`, `S`, `b`, `U_e`,
    /// mass or inertias; [`crate::LinearError::NonFinite`] for any non-finite input.
    pub fn longitudinal(&self) -> Result<Axes<Stability, LongitudinalDerivatives>> {
        self.check()?;
        let (s, c) = self.alpha_e_rad.sin_cos();
        let qs = self.qbar_pa * self.wing_area_m2;
        let qsb = qs * self.span_m;
        let m = self.mass_kg;
        let ue = self.u_e_mps;
        let k = qs / (m * ue);
        let nd = self.tail_factor;
        let (cl, cd) = self.total_lift_drag();
        let cld = self.cl_delta_tail;
        let cdd = self.cd_delta_ht;
        let fx = cdd * c + cld * s;
        let fz = cld * c - cdd * s;
        Ok(Axes::new(LongitudinalDerivatives {
            x_u: -2.0 * cd * k,
            x_w: -(self.cd_alpha_wb - cl) * k,
            x_q: -fx * nd * self.l_ht_m * k,
            x_delta_ht: -fx * nd * qs / m,
            z_u: -2.0 * cl * k,
            z_w: -(self.cl_alpha_wb + cd) * k,
            z_q: -fz * nd * self.l_ht_m * k,
            z_delta_ht: -fz * nd * qs / m,
            m_u: 0.0,
            m_w: self.cm_alpha_wb * qsb / (self.iyy_kgm2 * ue),
            m_q: -cld * nd * self.l_ht_m * self.l_ht_m * qs / (self.iyy_kgm2 * ue),
            m_delta_ht: self.cm_delta_ht * nd * qsb / self.iyy_kgm2,
        }))
    }

    /// Lateral-directional derivatives in body axes (eqs 4.24-4.36).
    ///
    /// # Errors
    /// As [`DerivativeInputs::longitudinal`].
    pub fn lateral(&self) -> Result<Axes<Body, LateralDerivatives>> {
        self.check()?;
        let (s, c) = self.alpha_e_rad.sin_cos();
        let qs = self.qbar_pa * self.wing_area_m2;
        let qsb = qs * self.span_m;
        let m = self.mass_kg;
        let ue = self.u_e_mps;
        let rho = 2.0 * self.qbar_pa / (ue * ue);
        let (ixx, izz) = (self.ixx_kgm2, self.izz_kgm2);
        let nd = self.tail_factor;
        let (cl, cd, cla, cda) = (self.cl_wb, self.cd_wb, self.cl_alpha_wb, self.cd_alpha_wb);
        let j = self.wing_c_y2_integral_m4;
        let (c2, s2, sc) = (c * c, s * s, s * c);
        let kvt = self.cl_delta_tail * nd;
        let lvt = self.l_vt_m;
        Ok(Axes::new(LateralDerivatives {
            y_beta: self.cy_beta * qs / m,
            y_p: 0.0,
            y_r: kvt * qs * lvt / (m * ue),
            y_delta_vt: kvt * qs / m,
            y_delta_s: 0.0,
            l_beta: (self.cl_beta * c - self.cn_beta * s) * qsb / ixx,
            l_p: -(rho * ue * j / ixx) * ((cla + cd) * c2 + 2.0 * cd * s2 + (cda + cl) * sc),
            l_r: -(rho * ue * j / ixx) * (-2.0 * cl * c2 + (cda - cl) * s2 + (cla - cd) * sc),
            l_delta_vt: 0.0,
            l_delta_s: self.cl_delta_s * nd * qsb / ixx,
            n_beta: (self.cl_beta * s + self.cn_beta * c) * qsb / izz,
            n_p: (rho * ue * j / izz) * ((cda - cl) * c2 - 2.0 * cl * s2 + (cd - cla) * sc),
            n_r: (rho * ue * j / izz) * (-2.0 * cd * c2 - (cla + cd) * s2 + (cda + cl) * sc)
                - kvt * lvt * lvt * qs / (izz * ue),
            n_delta_vt: -kvt * qs * lvt / izz,
            n_delta_s: 0.0,
        }))
    }
}
