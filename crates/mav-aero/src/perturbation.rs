//! Coefficient perturbation: scale any curve, map a function over every coefficient curve
//! of a spec. What a Monte Carlo or a sensitivity study of the aerodynamic data needs.
//!
//! ```text
//! scaled curve:  polynomial  c_i -> k c_i          (same range, same out-of-range policy)
//!                table       y_i -> k y_i          (same breakpoints, same policy)
//! the curves of a spec, in the order of COEFFICIENT_CURVES:
//!   wing_body.{lift, drag, pitch, side, roll, yaw}
//!   horizontal_tail.{lift, drag, moment}, vertical_tail.{lift, drag, moment}
//!   stators.{drag, roll}
//! ```
//! A surface without an own moment curve has no `moment` entry (`None`). The motor torque
//! `k_Q T` is a constant, not a curve: no map touches it; nor the geometry, the duct law or
//! the envelope.

use crate::curve::Curve;
use crate::error::AeroError;
use crate::spec::AeroSpec;

/// How many coefficient curves a spec names ([`COEFFICIENT_CURVES`]).
pub const N_COEFFICIENT_CURVES: usize = 14;

/// The names of a spec's coefficient curves (their TOML paths), in the order of
/// [`AeroSpec::curves`] and [`AeroSpec::map_curves`].
pub const COEFFICIENT_CURVES: [&str; N_COEFFICIENT_CURVES] = [
    "wing_body.lift",
    "wing_body.drag",
    "wing_body.pitch",
    "wing_body.side",
    "wing_body.roll",
    "wing_body.yaw",
    "horizontal_tail.lift",
    "horizontal_tail.drag",
    "horizontal_tail.moment",
    "vertical_tail.lift",
    "vertical_tail.drag",
    "vertical_tail.moment",
    "stators.drag",
    "stators.roll",
];

impl Curve {
    /// The curve times `factor` (a polynomial's coefficients or a table's values), built
    /// through the public constructors: same range and out-of-range policy.
    ///
    /// # Errors
    /// A non-finite factor (the constructors' check).
    pub fn scaled(&self, factor: f64) -> Result<Curve, AeroError> {
        match self {
            Curve::Polynomial(p) => {
                let c: Vec<f64> = p.coefficients().iter().map(|c| c * factor).collect();
                Curve::polynomial(&c, self.range(), self.out_of_range())
            }
            Curve::Table(t) => {
                let y: Vec<f64> = t.y().iter().map(|y| y * factor).collect();
                Curve::table(t.x(), &y, self.out_of_range())
            }
        }
    }
}

impl AeroSpec {
    /// The coefficient curves in the order of [`COEFFICIENT_CURVES`] (`None`: a surface
    /// without an own moment curve).
    #[must_use]
    pub fn curves(&self) -> [Option<&Curve>; N_COEFFICIENT_CURVES] {
        let (wb, ht, vt, st) = (
            &self.wing_body,
            &self.horizontal_tail,
            &self.vertical_tail,
            &self.stators,
        );
        [
            Some(&wb.lift),
            Some(&wb.drag),
            Some(&wb.pitch),
            Some(&wb.side),
            Some(&wb.roll),
            Some(&wb.yaw),
            Some(&ht.lift),
            Some(&ht.drag),
            ht.moment.as_ref(),
            Some(&vt.lift),
            Some(&vt.drag),
            vt.moment.as_ref(),
            Some(&st.drag),
            Some(&st.roll),
        ]
    }

    fn curves_mut(&mut self) -> [Option<&mut Curve>; N_COEFFICIENT_CURVES] {
        let (wb, ht, vt, st) = (
            &mut self.wing_body,
            &mut self.horizontal_tail,
            &mut self.vertical_tail,
            &mut self.stators,
        );
        [
            Some(&mut wb.lift),
            Some(&mut wb.drag),
            Some(&mut wb.pitch),
            Some(&mut wb.side),
            Some(&mut wb.roll),
            Some(&mut wb.yaw),
            Some(&mut ht.lift),
            Some(&mut ht.drag),
            ht.moment.as_mut(),
            Some(&mut vt.lift),
            Some(&mut vt.drag),
            vt.moment.as_mut(),
            Some(&mut st.drag),
            Some(&mut st.roll),
        ]
    }

    /// The spec with every coefficient curve replaced by `f(index, curve)`, `index` into
    /// [`COEFFICIENT_CURVES`] (a missing moment curve is skipped). Everything else is kept.
    ///
    /// # Errors
    /// The first error of `f`.
    pub fn map_curves(
        &self,
        mut f: impl FnMut(usize, &Curve) -> Result<Curve, AeroError>,
    ) -> Result<AeroSpec, AeroError> {
        let mut out = self.clone();
        for (k, c) in out.curves_mut().into_iter().enumerate() {
            if let Some(c) = c {
                *c = f(k, c)?;
            }
        }
        Ok(out)
    }

    /// The spec with each coefficient curve scaled by its factor (`factors` in the order
    /// of [`COEFFICIENT_CURVES`]; the factor of a missing moment curve is ignored).
    ///
    /// # Errors
    /// A non-finite factor.
    pub fn scaled(&self, factors: &[f64; N_COEFFICIENT_CURVES]) -> Result<AeroSpec, AeroError> {
        self.map_curves(|k, c| c.scaled(factors[k]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_scaled_spec_scales_each_curve_alone() {
        let v = crate::thesis::thesis_mav();
        let spec = v.aero.spec();
        assert_eq!(&spec.scaled(&[1.0; N_COEFFICIENT_CURVES]).unwrap(), spec);
        // Factor 1.1 on one curve at a time: that curve's value is 1.1x the nominal at any
        // argument in its range, every other curve is unchanged. The curves are read here
        // field by field, not through `curves()`, so a wrong order would show.
        let fields = |s: &AeroSpec| -> Vec<Option<Curve>> {
            let (wb, ht, vt) = (&s.wing_body, &s.horizontal_tail, &s.vertical_tail);
            vec![
                Some(wb.lift.clone()),
                Some(wb.drag.clone()),
                Some(wb.pitch.clone()),
                Some(wb.side.clone()),
                Some(wb.roll.clone()),
                Some(wb.yaw.clone()),
                Some(ht.lift.clone()),
                Some(ht.drag.clone()),
                ht.moment.clone(),
                Some(vt.lift.clone()),
                Some(vt.drag.clone()),
                vt.moment.clone(),
                Some(s.stators.drag.clone()),
                Some(s.stators.roll.clone()),
            ]
        };
        let nominal = fields(spec);
        for i in 0..N_COEFFICIENT_CURVES {
            let mut f = [1.0; N_COEFFICIENT_CURVES];
            f[i] = 1.1;
            let scaled = fields(&spec.scaled(&f).unwrap());
            for (j, (a, b)) in nominal.iter().zip(&scaled).enumerate() {
                let (Some(a), Some(b)) = (a, b) else {
                    assert!(a.is_none() && b.is_none());
                    continue;
                };
                let [lo, hi] = a.range();
                for x in [lo, 0.3 * lo + 0.7 * hi, hi] {
                    let (ya, yb) = (a.eval(x).unwrap().value, b.eval(x).unwrap().value);
                    let k = if i == j { 1.1 } else { 1.0 };
                    assert!(
                        (yb - k * ya).abs() <= 1e-12 * ya.abs().max(1.0),
                        "{} at {x}: {yb} vs {k} x {ya}",
                        COEFFICIENT_CURVES[j]
                    );
                }
            }
        }
    }

    #[test]
    fn bad_input_non_finite_factor_is_rejected() {
        let v = crate::thesis::thesis_mav();
        assert!(
            v.aero
                .spec()
                .scaled(&[f64::NAN; N_COEFFICIENT_CURVES])
                .is_err()
        );
    }
}
