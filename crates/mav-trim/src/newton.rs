//! The damped Newton iteration that every trim of the crate solves with: the general trim
//! ([`crate::trim`], 8 unknowns) and the hover and corridor trims ([`crate::trim_hover`],
//! [`crate::trim_steady_level`], [`crate::transition_corridor`], 6 unknowns).
//!
//! ```text
//! r0 = r(z0)
//! while |r| > tolerance and fewer than max_iterations:
//!     J[:, j] = (r(z + h_j e_j) - r(z)) / h_j,   h_j = jacobian_step (1 + |z_j|)
//!     J dz = -r                                  (LU with partial pivoting)
//!     s = 1, shrink, shrink^2, ...:  z_s = clamp(z + s dz, bounds)
//!         accept the first z_s with |r(z_s)| < |r|, or the one with s < min_step
//! ```
//!
//! Generic over the dimension `N` on fixed-size nalgebra types: nothing is allocated in the
//! iteration.

use nalgebra::{Const, DimMin, SMatrix, SVector};

use crate::solver::TrimError;

/// The parameters of [`solve`]; the callers check them (positive finite tolerance and
/// Jacobian step, an iteration bound in `1..=MAX_ITERATIONS`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NewtonOptions {
    /// Converged when the residual norm is at most this.
    pub tolerance: f64,
    /// Most Newton iterations.
    pub max_iterations: usize,
    /// Relative forward-difference step of the Jacobian: column `j` steps `z_j` by
    /// `jacobian_step (1 + |z_j|)`.
    pub jacobian_step: f64,
    /// The backtracking line search.
    pub line_search: LineSearch,
}

/// The backtracking line search on the residual norm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LineSearch {
    /// The factor each rejected step is multiplied by (in `(0, 1)`).
    pub shrink: f64,
    /// A trial step below this is accepted whatever its residual (the search ends there).
    pub min_step: f64,
}

impl LineSearch {
    /// Halving from the full step, down to a step below `1e-4` (15 trials at most).
    pub(crate) const HALVING: LineSearch = LineSearch {
        shrink: 0.5,
        min_step: 1e-4,
    };
}

/// No bound on an unknown during the line search.
pub(crate) const UNBOUNDED: [f64; 2] = [f64::NEG_INFINITY, f64::INFINITY];

/// How a trim's Newton solve went, for `N` equations: [`TrimReport`](crate::TrimReport)
/// (8, in the order of [`RESIDUAL_NAMES`](crate::RESIDUAL_NAMES)) and
/// [`TransitionReport`](crate::TransitionReport) (6, in the order of
/// [`TRANSITION_RESIDUAL_NAMES`](crate::TRANSITION_RESIDUAL_NAMES)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonReport<const N: usize> {
    /// Newton iterations.
    pub iterations: usize,
    /// Model evaluations: 1, then `N` per Jacobian and one per line-search trial.
    pub evaluations: usize,
    /// Final residual norm.
    pub residual_norm: f64,
    /// Final residuals, in the order of the trim's residual names.
    pub residuals: [f64; N],
}

/// Solves `residual(z) = 0` from `z0` by the damped Newton iteration of the module; during
/// the line search each unknown is kept in its `bounds` (`[min, max]`, infinite for none),
/// as `f64::clamp` does.
///
/// # Errors
/// The residual's own error; [`TrimError::SingularJacobian`] when the Newton step cannot be
/// solved for or is not finite; [`TrimError::NotConverged`] (iterations, final residual norm,
/// tolerance, and the worst equation named from `names` with its residual) when the residual
/// norm is NaN or above the tolerance after `max_iterations`.
pub(crate) fn solve<const N: usize>(
    z0: SVector<f64, N>,
    bounds: &[[f64; 2]; N],
    names: &[&'static str; N],
    options: &NewtonOptions,
    mut residual: impl FnMut(&SVector<f64, N>) -> Result<SVector<f64, N>, TrimError>,
) -> Result<(SVector<f64, N>, NewtonReport<N>), TrimError>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let NewtonOptions {
        tolerance,
        max_iterations,
        jacobian_step,
        line_search,
    } = *options;
    let mut z = z0;
    let mut r = residual(&z)?;
    let mut norm = r.norm();
    let mut evaluations = 1;
    let mut iterations = 0;
    while norm > tolerance && iterations < max_iterations {
        iterations += 1;
        let mut jac = SMatrix::<f64, N, N>::zeros();
        for j in 0..N {
            let h = jacobian_step * (1.0 + z[j].abs());
            let mut zp = z;
            zp[j] += h;
            let rp = residual(&zp)?;
            jac.set_column(j, &((rp - r) / h));
        }
        evaluations += N;
        let Some(dz) = jac
            .lu()
            .solve(&(-r))
            .filter(|dz| dz.iter().all(|v| v.is_finite()))
        else {
            return Err(TrimError::SingularJacobian {
                iteration: iterations,
            });
        };
        let mut step = 1.0;
        loop {
            let mut zn = z + dz * step;
            for (x, &[lo, hi]) in zn.iter_mut().zip(bounds) {
                // `clamp`, without its panic on a bad range (a NaN stays NaN).
                if *x < lo {
                    *x = lo;
                } else if *x > hi {
                    *x = hi;
                }
            }
            let rn = residual(&zn)?;
            evaluations += 1;
            let norm_n = rn.norm();
            if norm_n < norm || step < line_search.min_step {
                z = zn;
                r = rn;
                norm = norm_n;
                break;
            }
            step *= line_search.shrink;
        }
    }
    if norm.is_nan() || norm > tolerance {
        let (k, worst_value) = r.iter().enumerate().fold((0, 0.0f64), |best, (k, v)| {
            if v.abs() > best.1.abs() {
                (k, *v)
            } else {
                best
            }
        });
        return Err(TrimError::NotConverged {
            iterations,
            residual: norm,
            tolerance,
            worst: names[k],
            worst_value,
        });
    }
    let report = NewtonReport {
        iterations,
        evaluations,
        residual_norm: norm,
        residuals: r.into(),
    };
    Ok((z, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    const OPTIONS: NewtonOptions = NewtonOptions {
        tolerance: 1e-12,
        max_iterations: 50,
        jacobian_step: 1e-7,
        line_search: LineSearch::HALVING,
    };
    const FREE: [[f64; 2]; 2] = [UNBOUNDED; 2];
    const NAMES: [&str; 2] = ["a", "b"];

    /// A linear system converges in one full step (to the forward differences' accuracy):
    /// 1 + 2 (Jacobian) + 1 (trial) evaluations.
    #[test]
    fn analytic_linear_system_in_one_step() {
        let f =
            |z: &SVector<f64, 2>| Ok(SVector::<f64, 2>::new(2.0 * z[0] + z[1] - 3.0, z[0] - z[1]));
        let o = NewtonOptions {
            tolerance: 1e-6,
            ..OPTIONS
        };
        let (z, report) =
            solve(SVector::zeros(), &FREE, &NAMES, &o, f).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            (z[0] - 1.0).abs() < 1e-6 && (z[1] - 1.0).abs() < 1e-6,
            "{z:?}"
        );
        assert_eq!((report.iterations, report.evaluations), (1, 4));
        assert!(report.residual_norm <= 1e-6);
    }

    /// A start that is already a root takes no iteration and one evaluation.
    #[test]
    fn analytic_root_at_the_start() {
        let f = |z: &SVector<f64, 2>| Ok(*z);
        let (_, report) =
            solve(SVector::zeros(), &FREE, &NAMES, &OPTIONS, f).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((report.iterations, report.evaluations), (0, 1));
    }

    /// The bounds hold the line search: a root outside them is not reached, and the worst
    /// equation is named.
    #[test]
    fn analytic_bounds_and_not_converged() {
        let f = |z: &SVector<f64, 2>| Ok(SVector::<f64, 2>::new(z[0], z[1] - 5.0));
        let bounds = [[-1.0, 1.0], [-1.0, 1.0]];
        let o = NewtonOptions {
            max_iterations: 3,
            ..OPTIONS
        };
        let e = solve(SVector::zeros(), &bounds, &NAMES, &o, f).err();
        assert_eq!(
            e,
            Some(TrimError::NotConverged {
                iterations: 3,
                residual: 4.0,
                tolerance: 1e-12,
                worst: "b",
                worst_value: -4.0,
            })
        );
    }

    /// A residual that does not depend on an unknown: a singular Jacobian at iteration 1.
    #[test]
    fn analytic_singular_jacobian() {
        let f = |z: &SVector<f64, 2>| Ok(SVector::<f64, 2>::new(z[0] - 1.0, 1.0));
        let e = solve(SVector::zeros(), &FREE, &NAMES, &OPTIONS, f).err();
        assert_eq!(e, Some(TrimError::SingularJacobian { iteration: 1 }));
    }
}
