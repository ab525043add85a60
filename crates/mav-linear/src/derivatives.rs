//! Named stability and control derivatives, the axes they are expressed in, and the
//! stability <-> body transformation (thesis eqs 4.7-4.23).
//!
//! Conventions (thesis eqs 4.1-4.6): forces are divided by the mass, moments by the moment of
//! inertia of their own axis; `w` derivatives are per (m/s) of `w` (`X_w = X_alpha / U_e`,
//! eq 4.11).
//!
//! ```text
//! stability -> body (rotation by alpha_e about y, eqs 4.7-4.8, 4.16-4.17):
//!   c = cos alpha_e, s = sin alpha_e, R = [[c, -s], [s, c]]
//!   [X_u X_w; Z_u Z_w]_b = R [X_u X_w; Z_u Z_w]_s R^T            (4.21, 4.22)
//!   [X_q; Z_q]_b = R [X_q; Z_q]_s,  [X_d; Z_d]_b = R [X_d; Z_d]_s
//!   [M_u M_w]_b = [M_u M_w]_s R^T   (M_u,b = M_u c - M_w s,  M_w,b = M_u s + M_w c)  (4.23)
//!   M_q, M_d unchanged
//! ```
//! The thesis's Table 4.2 prints `M_u,b = -0.0758`, which equals `X_w,s sin alpha_e`; the
//! exact rotation gives `+1.1492` (docs/model.md#i1). [`MuConvention`] selects either.
//!
//! The axes are types: a stability-axis table cannot be passed where a body-axis one is
//! expected.
//!
//! ```
//! use mav_linear::{Axes, Stability, LongitudinalDerivatives, MuConvention, ReferenceCondition};
//! use mav_linear::models::{longitudinal_model, LongitudinalOptions};
//! let d: Axes<Stability, LongitudinalDerivatives> = Axes::new(LongitudinalDerivatives::default());
//! let r = ReferenceCondition::level(15.0, 0.1677, 9.81).unwrap();
//! // rotate to body axes first: this compiles
//! let b = d.to_body(0.1677, MuConvention::Corrected).unwrap();
//! let _ = longitudinal_model(&b, &r, LongitudinalOptions::default());
//! ```
//!
//! ```compile_fail
//! use mav_linear::{Axes, Stability, LongitudinalDerivatives, ReferenceCondition};
//! use mav_linear::models::{longitudinal_model, LongitudinalOptions};
//! let d: Axes<Stability, LongitudinalDerivatives> = Axes::new(LongitudinalDerivatives::default());
//! let r = ReferenceCondition::level(15.0, 0.1677, 9.81).unwrap();
//! // error: expected `Axes<Body, _>`, found `Axes<Stability, _>`
//! let _ = longitudinal_model(&d, &r, LongitudinalOptions::default());
//! ```

use crate::error::{Result, finite};
use core::marker::PhantomData;

pub use mav_frames::{Body, Stability};

mod sealed {
    pub trait Sealed {}
    impl Sealed for mav_frames::Stability {}
    impl Sealed for mav_frames::Body {}
}

/// The axes a derivative table can be expressed in: `mav_frames`'s [`Stability`] and [`Body`]
/// markers (sealed: no other frame). The name for messages is the frame's
/// [`Frame::NAME`](mav_frames::Frame::NAME).
pub trait AxisSystem: sealed::Sealed + mav_frames::Frame + Default {}

impl AxisSystem for Stability {}
impl AxisSystem for Body {}

/// A value (a derivative table) tagged with the axes it is expressed in.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Axes<F: AxisSystem, T> {
    value: T,
    _axes: PhantomData<F>,
}

impl<F: AxisSystem, T> Axes<F, T> {
    /// Tags `value` as expressed in axes `F`.
    pub fn new(value: T) -> Self {
        Self {
            value,
            _axes: PhantomData,
        }
    }
    /// The untagged value.
    pub fn get(&self) -> &T {
        &self.value
    }
    /// Consumes the tag.
    pub fn into_inner(self) -> T {
        self.value
    }
}

/// Longitudinal stability and control derivatives (thesis Table 4.1 / 4.2 symbols).
///
/// Units: `x_u, x_w, z_u, z_w` (1/s); `x_q, z_q` (m/s/rad); `m_u, m_w` (rad/(s m));
/// `m_q` (1/s); `*_delta_ht` per radian of horizontal-tail deflection.
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LongitudinalDerivatives {
    pub x_u: f64,
    pub x_w: f64,
    pub x_q: f64,
    pub x_delta_ht: f64,
    pub z_u: f64,
    pub z_w: f64,
    pub z_q: f64,
    pub z_delta_ht: f64,
    pub m_u: f64,
    pub m_w: f64,
    pub m_q: f64,
    pub m_delta_ht: f64,
}

/// Lateral-directional derivatives (thesis Table 4.3 symbols, body axes in the thesis).
///
/// `y_*` are side-force derivatives divided by the mass, `l_*` rolling moment divided by
/// `I_xx`, `n_*` yawing moment divided by `I_zz`. The cross terms the thesis neglects
/// (`y_delta_s`, `l_delta_vt`, `n_delta_s`) are kept so that a full model can fill them.
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LateralDerivatives {
    pub y_beta: f64,
    pub y_p: f64,
    pub y_r: f64,
    pub y_delta_vt: f64,
    pub y_delta_s: f64,
    pub l_beta: f64,
    pub l_p: f64,
    pub l_r: f64,
    pub l_delta_vt: f64,
    pub l_delta_s: f64,
    pub n_beta: f64,
    pub n_p: f64,
    pub n_r: f64,
    pub n_delta_vt: f64,
    pub n_delta_s: f64,
}

impl LongitudinalDerivatives {
    /// The thesis's symbols (Tables 4.1/4.2), in the order of the fields and of
    /// [`named`](Self::named).
    pub const SYMBOLS: [&'static str; 12] = [
        "X_u", "X_w", "X_q", "X_dHT", "Z_u", "Z_w", "Z_q", "Z_dHT", "M_u", "M_w", "M_q", "M_dHT",
    ];

    /// Every derivative with its thesis symbol ([`SYMBOLS`](Self::SYMBOLS) order): what a
    /// table printer or a comparison loops over.
    #[must_use]
    pub fn named(&self) -> [(&'static str, f64); 12] {
        let v = [
            self.x_u,
            self.x_w,
            self.x_q,
            self.x_delta_ht,
            self.z_u,
            self.z_w,
            self.z_q,
            self.z_delta_ht,
            self.m_u,
            self.m_w,
            self.m_q,
            self.m_delta_ht,
        ];
        core::array::from_fn(|k| (Self::SYMBOLS[k], v[k]))
    }
}

impl LateralDerivatives {
    /// The thesis's symbols (Table 4.3), in the order of the fields and of
    /// [`named`](Self::named).
    pub const SYMBOLS: [&'static str; 15] = [
        "Y_beta", "Y_p", "Y_r", "Y_dVT", "Y_dS", "L_beta", "L_p", "L_r", "L_dVT", "L_dS", "N_beta",
        "N_p", "N_r", "N_dVT", "N_dS",
    ];

    /// Every derivative with its thesis symbol ([`SYMBOLS`](Self::SYMBOLS) order).
    #[must_use]
    pub fn named(&self) -> [(&'static str, f64); 15] {
        let v = [
            self.y_beta,
            self.y_p,
            self.y_r,
            self.y_delta_vt,
            self.y_delta_s,
            self.l_beta,
            self.l_p,
            self.l_r,
            self.l_delta_vt,
            self.l_delta_s,
            self.n_beta,
            self.n_p,
            self.n_r,
            self.n_delta_vt,
            self.n_delta_s,
        ];
        core::array::from_fn(|k| (Self::SYMBOLS[k], v[k]))
    }
}

/// How `M_u` is carried from stability to body axes (docs/model.md#i1).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum MuConvention {
    /// The exact rotation, eq 4.23: `M_u,b = M_u,s c - M_w,s s` (+1.1492 for the thesis MAV).
    #[default]
    Corrected,
    /// The thesis's Table 4.2 slip: `M_u,b = X_w,s sin(alpha_e)` (-0.0758).
    AsPrinted,
}

impl LongitudinalDerivatives {
    fn check(&self) -> Result<()> {
        for (name, v) in [
            ("x_u", self.x_u),
            ("x_w", self.x_w),
            ("x_q", self.x_q),
            ("x_delta_ht", self.x_delta_ht),
            ("z_u", self.z_u),
            ("z_w", self.z_w),
            ("z_q", self.z_q),
            ("z_delta_ht", self.z_delta_ht),
            ("m_u", self.m_u),
            ("m_w", self.m_w),
            ("m_q", self.m_q),
            ("m_delta_ht", self.m_delta_ht),
        ] {
            finite(name, v)?;
        }
        Ok(())
    }

    /// Rotation by `angle` (stability -> body for `angle = alpha_e`, body -> stability for
    /// `-alpha_e`), exact.
    fn rotate(&self, angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        // F' = R F R^T for the force/velocity block, R = [[c, -s], [s, c]]
        let (xu, xw, zu, zw) = (self.x_u, self.x_w, self.z_u, self.z_w);
        let x_u = xu * c * c + zw * s * s - (xw + zu) * s * c;
        let x_w = xw * c * c - zu * s * s + (xu - zw) * s * c;
        let z_u = zu * c * c - xw * s * s + (xu - zw) * s * c;
        let z_w = zw * c * c + xu * s * s + (xw + zu) * s * c;
        Self {
            x_u,
            x_w,
            x_q: self.x_q * c - self.z_q * s,
            x_delta_ht: self.x_delta_ht * c - self.z_delta_ht * s,
            z_u,
            z_w,
            z_q: self.z_q * c + self.x_q * s,
            z_delta_ht: self.z_delta_ht * c + self.x_delta_ht * s,
            m_u: self.m_u * c - self.m_w * s,
            m_w: self.m_u * s + self.m_w * c,
            m_q: self.m_q,
            m_delta_ht: self.m_delta_ht,
        }
    }
}

impl LateralDerivatives {
    pub(crate) fn check(&self) -> Result<()> {
        for (name, v) in [
            ("y_beta", self.y_beta),
            ("y_p", self.y_p),
            ("y_r", self.y_r),
            ("y_delta_vt", self.y_delta_vt),
            ("y_delta_s", self.y_delta_s),
            ("l_beta", self.l_beta),
            ("l_p", self.l_p),
            ("l_r", self.l_r),
            ("l_delta_vt", self.l_delta_vt),
            ("l_delta_s", self.l_delta_s),
            ("n_beta", self.n_beta),
            ("n_p", self.n_p),
            ("n_r", self.n_r),
            ("n_delta_vt", self.n_delta_vt),
            ("n_delta_s", self.n_delta_s),
        ] {
            finite(name, v)?;
        }
        Ok(())
    }
}

impl Axes<Stability, LongitudinalDerivatives> {
    /// Stability -> body axes by the exact rotation through `alpha_e_rad` (eqs 4.21-4.23),
    /// with `M_u` per `mu`.
    ///
    /// # Errors
    /// [`crate::LinearError::NonFinite`] for a non-finite angle or derivative.
    pub fn to_body(
        &self,
        alpha_e_rad: f64,
        mu: MuConvention,
    ) -> Result<Axes<Body, LongitudinalDerivatives>> {
        finite("alpha_e_rad", alpha_e_rad)?;
        self.value.check()?;
        let mut b = self.value.rotate(alpha_e_rad);
        if mu == MuConvention::AsPrinted {
            b.m_u = self.value.x_w * alpha_e_rad.sin();
        }
        Ok(Axes::new(b))
    }
}

impl Axes<Body, LongitudinalDerivatives> {
    /// Body -> stability axes (the inverse exact rotation; `M_u` is rotated exactly).
    ///
    /// # Errors
    /// [`crate::LinearError::NonFinite`] for a non-finite angle or derivative.
    pub fn to_stability(
        &self,
        alpha_e_rad: f64,
    ) -> Result<Axes<Stability, LongitudinalDerivatives>> {
        finite("alpha_e_rad", alpha_e_rad)?;
        self.value.check()?;
        Ok(Axes::new(self.value.rotate(-alpha_e_rad)))
    }
}

/// The reference (trim) condition the linear models are built about (thesis eqs 4.37, 4.38).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceCondition {
    /// Reference airspeed `V` (m/s) (the `V beta'` term and `h' = V theta - w`).
    pub airspeed_mps: f64,
    /// Body-x velocity `U_e` (m/s).
    pub u_e_mps: f64,
    /// Body-z velocity `W_e` (m/s).
    pub w_e_mps: f64,
    /// Pitch attitude `Theta_e` (rad).
    pub theta_e_rad: f64,
    /// Gravity (m/s^2).
    pub g_mps2: f64,
    /// Product of inertia ratio `I_xz / I_xx` (0 in the thesis model, docs/model.md#parameters).
    pub ixz_over_ixx: f64,
    /// Product of inertia ratio `I_xz / I_zz`.
    pub ixz_over_izz: f64,
}

impl ReferenceCondition {
    /// Level flight at airspeed `V` and angle of attack `alpha_e`: `U_e = V cos alpha_e`,
    /// `W_e = V sin alpha_e`, `Theta_e = alpha_e`, `I_xz = 0` (inferred: reproduces eq 4.42).
    ///
    /// # Errors
    /// [`crate::LinearError::InvalidParameter`] if `V <= 0` or `g <= 0`,
    /// [`crate::LinearError::NonFinite`].
    pub fn level(airspeed_mps: f64, alpha_e_rad: f64, g_mps2: f64) -> Result<Self> {
        crate::error::positive("airspeed_mps", airspeed_mps)?;
        finite("alpha_e_rad", alpha_e_rad)?;
        crate::error::positive("g_mps2", g_mps2)?;
        let (s, c) = alpha_e_rad.sin_cos();
        Ok(Self {
            airspeed_mps,
            u_e_mps: airspeed_mps * c,
            w_e_mps: airspeed_mps * s,
            theta_e_rad: alpha_e_rad,
            g_mps2,
            ixz_over_ixx: 0.0,
            ixz_over_izz: 0.0,
        })
    }

    /// Sets the product of inertia (`I_xx`, `I_zz`, `I_xz` in kg m^2).
    ///
    /// # Errors
    /// [`crate::LinearError::InvalidParameter`] for non-positive `I_xx`/`I_zz` or
    /// `I_xz^2 >= I_xx I_zz` (the lateral mass matrix would be singular).
    pub fn with_inertia(mut self, ixx: f64, izz: f64, ixz: f64) -> Result<Self> {
        crate::error::positive("ixx", ixx)?;
        crate::error::positive("izz", izz)?;
        finite("ixz", ixz)?;
        if ixz * ixz >= ixx * izz {
            return Err(crate::LinearError::InvalidParameter {
                name: "ixz",
                value: ixz,
                reason: "must satisfy ixz^2 < ixx izz",
            });
        }
        self.ixz_over_ixx = ixz / ixx;
        self.ixz_over_izz = ixz / izz;
        Ok(self)
    }

    pub(crate) fn check(&self) -> Result<()> {
        crate::error::positive("airspeed_mps", self.airspeed_mps)?;
        for (n, v) in [
            ("u_e_mps", self.u_e_mps),
            ("w_e_mps", self.w_e_mps),
            ("theta_e_rad", self.theta_e_rad),
            ("g_mps2", self.g_mps2),
            ("ixz_over_ixx", self.ixz_over_ixx),
            ("ixz_over_izz", self.ixz_over_izz),
        ] {
            finite(n, v)?;
        }
        if self.ixz_over_ixx * self.ixz_over_izz >= 1.0 {
            return Err(crate::LinearError::InvalidParameter {
                name: "ixz_over_ixx",
                value: self.ixz_over_ixx,
                reason: "lateral mass matrix is singular (ixz^2 >= ixx izz)",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod named_tests {
    use super::*;

    /// Each symbol names its own field: fields set to 1, 2, 3, ... in declaration order come
    /// back in that order under the symbol spelled from the field's name.
    #[test]
    fn analytic_named_derivatives_follow_the_fields() {
        let lon = LongitudinalDerivatives {
            x_u: 1.0,
            x_w: 2.0,
            x_q: 3.0,
            x_delta_ht: 4.0,
            z_u: 5.0,
            z_w: 6.0,
            z_q: 7.0,
            z_delta_ht: 8.0,
            m_u: 9.0,
            m_w: 10.0,
            m_q: 11.0,
            m_delta_ht: 12.0,
        };
        let got = lon.named();
        assert_eq!(got[3], ("X_dHT", 4.0));
        assert_eq!(got[8], ("M_u", 9.0));
        for (k, (_, v)) in got.iter().enumerate() {
            assert_eq!(*v, (k + 1) as f64);
        }
        let lat = LateralDerivatives {
            y_beta: 1.0,
            y_p: 2.0,
            y_r: 3.0,
            y_delta_vt: 4.0,
            y_delta_s: 5.0,
            l_beta: 6.0,
            l_p: 7.0,
            l_r: 8.0,
            l_delta_vt: 9.0,
            l_delta_s: 10.0,
            n_beta: 11.0,
            n_p: 12.0,
            n_r: 13.0,
            n_delta_vt: 14.0,
            n_delta_s: 15.0,
        };
        let got = lat.named();
        assert_eq!(got[4], ("Y_dS", 5.0));
        assert_eq!(got[9], ("L_dS", 10.0));
        assert_eq!(got[14], ("N_dS", 15.0));
        for (k, (_, v)) in got.iter().enumerate() {
            assert_eq!(*v, (k + 1) as f64);
        }
    }
}
