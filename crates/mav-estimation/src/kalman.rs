//! A generic linear Kalman filter over nalgebra static types, with a control
//! input.
//!
//! ```text
//! model:    x[k+1] = A x[k] + B u[k] + w[k],   w ~ N(0, Q)
//!           z[k]   = C x[k] + v[k],            v ~ N(0, R)
//! predict:  x⁻ = A x + B u
//!           P⁻ = A P Aᵀ + Q
//! update:   y  = z − C x⁻                      (innovation)
//!           S  = C P⁻ Cᵀ + R
//!           K  = P⁻ Cᵀ S⁻¹                     (S⁻¹ through Cholesky)
//!           x  = x⁻ + K y
//!           P  = (I − K C) P⁻                              (Standard)
//!           P  = (I − K C) P⁻ (I − K C)ᵀ + K R Kᵀ          (Joseph)
//! ```
//!
//! `N` is the state size, `M` the measurement size, `L` the input size.
//! Everything lives on the stack; `predict`, `update` and `step` allocate
//! nothing.
//!
//! Guards: non-finite inputs are rejected before anything is computed; the
//! innovation covariance and the posterior covariance are Cholesky-factorised
//! and a non-positive pivot is reported as
//! [`EstimationError::NotPositiveDefinite`]. On any error the filter is left
//! exactly as it was.

use nalgebra::{SMatrix, SVector};

use crate::{EstimationError, Result};

/// The linear model `(A, B, C, Q, R)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearModel<const N: usize, const M: usize, const L: usize> {
    /// State transition `A` (N×N).
    pub a: SMatrix<f64, N, N>,
    /// Input matrix `B` (N×L).
    pub b: SMatrix<f64, N, L>,
    /// Measurement matrix `C` (M×N).
    pub c: SMatrix<f64, M, N>,
    /// Process-noise covariance `Q` (N×N, symmetric positive semi-definite).
    pub q: SMatrix<f64, N, N>,
    /// Measurement-noise covariance `R` (M×M, symmetric positive definite).
    pub r: SMatrix<f64, M, M>,
}

/// How the posterior covariance is formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum CovarianceUpdate {
    /// `P = (I − K C) P⁻`, the textbook form (cheapest).
    Standard,
    /// `P = (I − K C) P⁻ (I − K C)ᵀ + K R Kᵀ`, Joseph's form: symmetric and
    /// positive semi-definite by construction (filterpy's choice).
    #[default]
    Joseph,
}

/// Options of [`KalmanFilter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalmanOptions {
    /// Posterior covariance form.
    pub covariance_update: CovarianceUpdate,
    /// Largest accepted `|M[i,j] − M[j,i]|` relative to the largest diagonal
    /// entry when checking `Q`, `R` and `P₀` for symmetry.
    pub symmetry_tolerance: f64,
}

impl Default for KalmanOptions {
    fn default() -> Self {
        Self {
            covariance_update: CovarianceUpdate::Joseph,
            symmetry_tolerance: 1e-9,
        }
    }
}

/// What an update did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateReport<const N: usize, const M: usize> {
    /// Innovation `y = z − C x⁻`.
    pub innovation: SVector<f64, M>,
    /// Innovation covariance `S`.
    pub innovation_covariance: SMatrix<f64, M, M>,
    /// Gain `K`.
    pub gain: SMatrix<f64, N, M>,
    /// Normalised innovation squared `yᵀ S⁻¹ y` (χ² with M degrees of
    /// freedom when the filter is consistent).
    pub nis: f64,
}

/// A linear Kalman filter with state size `N`, measurement size `M` and
/// input size `L`.
///
/// ```
/// use mav_estimation::{KalmanFilter, KalmanOptions, LinearModel};
/// use nalgebra::{Matrix1, Matrix1x2, Matrix2, Vector1, Vector2, Matrix2x1};
/// let dt = 0.02;
/// // the thesis's pitch model (ch.5 sec. 1.4) in textbook form
/// let model = LinearModel {
///     a: Matrix2::new(1.0, -dt, 0.0, 1.0),
///     b: Matrix2x1::new(dt, 0.0),
///     c: Matrix1x2::new(1.0, 0.0),
///     q: Matrix2::new(0.00005, 0.00089, 0.00089, 0.01788),
///     r: Matrix1::new(0.012),
/// };
/// let mut kf = KalmanFilter::new(model, Vector2::zeros(), model.q, KalmanOptions::default())?;
/// let report = kf.step(&Vector1::new(0.1), &Vector1::new(0.01))?;
/// assert!(report.nis >= 0.0);
/// // bad input is rejected and the filter is left untouched
/// let before = kf.clone();
/// assert!(kf.step(&Vector1::new(0.1), &Vector1::new(f64::NAN)).is_err());
/// assert_eq!(kf, before);
/// # Ok::<(), mav_estimation::EstimationError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KalmanFilter<const N: usize, const M: usize, const L: usize> {
    model: LinearModel<N, M, L>,
    options: KalmanOptions,
    x: SVector<f64, N>,
    p: SMatrix<f64, N, N>,
}

impl<const N: usize, const M: usize, const L: usize> KalmanFilter<N, M, L> {
    /// A filter with initial state `x0` and covariance `p0`.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] for any non-finite entry,
    /// [`EstimationError::NotSymmetric`] if `Q`, `R` or `P₀` is not symmetric,
    /// [`EstimationError::NotPositiveDefinite`] if `R` or `P₀` is not positive
    /// definite or `Q` is not positive semi-definite,
    /// [`EstimationError::Negative`] for a negative symmetry tolerance.
    pub fn new(
        model: LinearModel<N, M, L>,
        x0: SVector<f64, N>,
        p0: SMatrix<f64, N, N>,
        options: KalmanOptions,
    ) -> Result<Self> {
        crate::math::non_negative("symmetry tolerance", options.symmetry_tolerance)?;
        all_finite("state transition A", model.a.as_slice())?;
        all_finite("input matrix B", model.b.as_slice())?;
        all_finite("measurement matrix C", model.c.as_slice())?;
        all_finite("initial state x0", x0.as_slice())?;
        check_covariance(
            "process noise Q",
            &model.q,
            options.symmetry_tolerance,
            true,
        )?;
        check_covariance(
            "measurement noise R",
            &model.r,
            options.symmetry_tolerance,
            false,
        )?;
        check_covariance(
            "initial covariance P0",
            &p0,
            options.symmetry_tolerance,
            false,
        )?;
        Ok(Self {
            model,
            options,
            x: x0,
            p: p0,
        })
    }

    /// The state estimate.
    pub fn state(&self) -> &SVector<f64, N> {
        &self.x
    }

    /// The state covariance.
    pub fn covariance(&self) -> &SMatrix<f64, N, N> {
        &self.p
    }

    /// The model.
    pub fn model(&self) -> &LinearModel<N, M, L> {
        &self.model
    }

    /// The options.
    pub fn options(&self) -> &KalmanOptions {
        &self.options
    }

    /// Replaces state and covariance.
    ///
    /// # Errors
    /// As [`KalmanFilter::new`] for `x` and `p`; the filter is unchanged on error.
    pub fn reset(&mut self, x: SVector<f64, N>, p: SMatrix<f64, N, N>) -> Result<()> {
        all_finite("state x", x.as_slice())?;
        check_covariance("covariance P", &p, self.options.symmetry_tolerance, false)?;
        self.x = x;
        self.p = p;
        Ok(())
    }

    /// Time update with input `u`.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] if `u` (or the predicted state, after an
    /// overflow) is not finite; the filter is unchanged on error.
    pub fn predict(&mut self, u: &SVector<f64, L>) -> Result<()> {
        all_finite("input u", u.as_slice())?;
        let (x, p) = self.predicted(u);
        all_finite("predicted state", x.as_slice())?;
        all_finite("predicted covariance", p.as_slice())?;
        self.x = x;
        self.p = p;
        Ok(())
    }

    /// Measurement update with measurement `z`.
    ///
    /// # Errors
    /// [`EstimationError::NonFinite`] if `z` is not finite,
    /// [`EstimationError::NotPositiveDefinite`] if the innovation covariance or
    /// the posterior covariance is not positive definite; the filter is
    /// unchanged on error.
    pub fn update(&mut self, z: &SVector<f64, M>) -> Result<UpdateReport<N, M>> {
        all_finite("measurement z", z.as_slice())?;
        let (x, p, report) = self.updated(&self.x, &self.p, z)?;
        self.x = x;
        self.p = p;
        Ok(report)
    }

    /// `predict(u)` then `update(z)`, atomically: either both happen or the
    /// filter is unchanged.
    ///
    /// # Errors
    /// As [`KalmanFilter::predict`] and [`KalmanFilter::update`].
    pub fn step(&mut self, u: &SVector<f64, L>, z: &SVector<f64, M>) -> Result<UpdateReport<N, M>> {
        all_finite("input u", u.as_slice())?;
        all_finite("measurement z", z.as_slice())?;
        let (xp, pp) = self.predicted(u);
        all_finite("predicted state", xp.as_slice())?;
        all_finite("predicted covariance", pp.as_slice())?;
        let (x, p, report) = self.updated(&xp, &pp, z)?;
        self.x = x;
        self.p = p;
        Ok(report)
    }

    fn predicted(&self, u: &SVector<f64, L>) -> (SVector<f64, N>, SMatrix<f64, N, N>) {
        let m = &self.model;
        let x = m.a * self.x + m.b * u;
        let p = m.a * self.p * m.a.transpose() + m.q;
        (x, p)
    }

    fn updated(
        &self,
        x: &SVector<f64, N>,
        p: &SMatrix<f64, N, N>,
        z: &SVector<f64, M>,
    ) -> Result<(SVector<f64, N>, SMatrix<f64, N, N>, UpdateReport<N, M>)> {
        let m = &self.model;
        let innovation = z - m.c * x;
        let pct = p * m.c.transpose();
        let s = m.c * pct + m.r;
        let l = cholesky("innovation covariance", &s)?;
        let s_inv = cholesky_inverse(&l);
        let gain = pct * s_inv;
        let x_new = x + gain * innovation;
        let i_kc = SMatrix::<f64, N, N>::identity() - gain * m.c;
        let p_new = match self.options.covariance_update {
            CovarianceUpdate::Standard => i_kc * p,
            CovarianceUpdate::Joseph => i_kc * p * i_kc.transpose() + gain * m.r * gain.transpose(),
        };
        all_finite("updated state", x_new.as_slice())?;
        all_finite("posterior covariance", p_new.as_slice())?;
        // guard against loss of positive definiteness (round-off, bad models)
        cholesky("posterior covariance", &symmetric_part(&p_new))?;
        let nis = (innovation.transpose() * s_inv * innovation)[(0, 0)];
        Ok((
            x_new,
            p_new,
            UpdateReport {
                innovation,
                innovation_covariance: s,
                gain,
                nis,
            },
        ))
    }
}

pub(crate) fn all_finite(name: &'static str, values: &[f64]) -> Result<()> {
    for &value in values {
        crate::math::finite(name, value)?;
    }
    Ok(())
}

fn symmetric_part<const N: usize>(m: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    (m + m.transpose()) * 0.5
}

/// Checks a covariance: finite, symmetric within `tol` (relative to the
/// largest diagonal entry), positive definite (or semi-definite when
/// `semi` is set).
pub(crate) fn check_covariance<const N: usize>(
    name: &'static str,
    m: &SMatrix<f64, N, N>,
    tol: f64,
    semi: bool,
) -> Result<()> {
    all_finite(name, m.as_slice())?;
    let mut scale = 0.0_f64;
    for i in 0..N {
        scale = scale.max(crate::math::abs(m[(i, i)]));
    }
    for i in 0..N {
        for j in (i + 1)..N {
            let difference = crate::math::abs(m[(i, j)] - m[(j, i)]);
            if difference > tol * scale {
                return Err(EstimationError::NotSymmetric {
                    name,
                    row: i,
                    col: j,
                    difference,
                });
            }
        }
    }
    if semi {
        // semi-definite: a negative diagonal is the only cheap certain
        // failure; then factorise with a tiny ridge so that exact zeros pass
        for i in 0..N {
            if m[(i, i)] < 0.0 {
                return Err(EstimationError::NotPositiveDefinite {
                    name,
                    index: i,
                    pivot: m[(i, i)],
                });
            }
        }
        let ridge = if scale > 0.0 { scale * 1e-12 } else { 1.0 };
        let shifted = symmetric_part(m) + SMatrix::<f64, N, N>::identity() * ridge;
        cholesky(name, &shifted).map(|_| ())
    } else {
        cholesky(name, &symmetric_part(m)).map(|_| ())
    }
}

/// Lower Cholesky factor of a symmetric matrix (only the lower triangle is
/// read); a pivot `<= 0` or NaN is an error.
pub(crate) fn cholesky<const N: usize>(
    name: &'static str,
    m: &SMatrix<f64, N, N>,
) -> Result<SMatrix<f64, N, N>> {
    let mut l = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if d.is_nan() || d <= 0.0 {
            return Err(EstimationError::NotPositiveDefinite {
                name,
                index: j,
                pivot: d,
            });
        }
        let d = crate::math::sqrt(d);
        l[(j, j)] = d;
        for i in (j + 1)..N {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    Ok(l)
}

/// `(L Lᵀ)⁻¹` from a lower Cholesky factor with positive diagonal.
fn cholesky_inverse<const N: usize>(l: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    // inverse of L by forward substitution, then L⁻ᵀ L⁻¹
    let mut li = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        li[(j, j)] = 1.0 / l[(j, j)];
        for i in (j + 1)..N {
            let mut s = 0.0;
            for k in j..i {
                s -= l[(i, k)] * li[(k, j)];
            }
            li[(i, j)] = s / l[(i, i)];
        }
    }
    li.transpose() * li
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    #[test]
    fn analytic_cholesky_inverse_is_an_inverse() {
        let m = Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0);
        let l = cholesky("m", &m).unwrap();
        let residual = (l * l.transpose() - m).norm();
        assert!(residual < 1e-14, "{residual}");
        let inv = cholesky_inverse(&l);
        let residual = (inv * m - Matrix3::identity()).norm();
        assert!(residual < 1e-14, "{residual}");
    }

    #[test]
    fn analytic_cholesky_reports_the_failing_pivot() {
        let m = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        match cholesky("m", &m) {
            Err(EstimationError::NotPositiveDefinite { index, pivot, .. }) => {
                assert_eq!(index, 1);
                assert!((pivot + 3.0).abs() < 1e-15);
            }
            other => panic!("{other:?}"),
        }
    }
}
