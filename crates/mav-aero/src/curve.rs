//! Coefficient building blocks: polynomials and 1-D tables with an explicit out-of-range policy.
//!
//! ```text
//! Polynomial:  c(x) = sum_k a_k x^k            (coefficients in ascending powers)
//! Table1D:     piecewise-linear through (x_i, y_i), x strictly increasing
//! ```
//! Every curve has a validity range (`[lo, hi]`; a table's is `[x_0, x_n]`). What happens
//! outside it is the curve's [`OutOfRange`] policy, never silent: `Clamp` holds the end value,
//! `Extrapolate` continues the polynomial or the end segment, `Error` returns
//! [`AeroError::OutOfRange`]. Whatever the policy, [`Curve::eval`] says whether `x` was inside.

use serde::{Deserialize, Serialize};

use crate::AeroError;

/// What a curve does when evaluated outside its validity range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OutOfRange {
    /// Evaluate at the nearest end of the range (the value is held).
    Clamp,
    /// Continue the polynomial, or the end segment of a table (the thesis's behaviour).
    #[default]
    Extrapolate,
    /// Refuse: the evaluation returns [`AeroError::OutOfRange`].
    Error,
}

/// A curve evaluated outside its range with the [`OutOfRange::Error`] policy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeError {
    /// The argument.
    pub x: f64,
    /// Lower end of the range.
    pub lo: f64,
    /// Upper end of the range.
    pub hi: f64,
}

impl RangeError {
    /// The crate error for this range error, naming the model input.
    pub fn named(self, quantity: &'static str) -> AeroError {
        AeroError::OutOfRange {
            quantity,
            value: self.x,
            lo: self.lo,
            hi: self.hi,
        }
    }
}

/// One evaluation of a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveValue {
    /// The coefficient.
    pub value: f64,
    /// Its derivative with respect to the argument (the slope of the active segment for a
    /// table; zero where a clamp holds the value).
    pub slope: f64,
    /// Whether the argument was inside the validity range.
    pub in_range: bool,
}

/// A polynomial in ascending powers with a validity range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PolynomialSpec", into = "PolynomialSpec")]
pub struct Polynomial {
    coefficients: Vec<f64>,
    range: [f64; 2],
    out_of_range: OutOfRange,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PolynomialSpec {
    coefficients: Vec<f64>,
    range: [f64; 2],
    #[serde(default)]
    out_of_range: OutOfRange,
}

impl PolynomialSpec {
    /// The validated polynomial, `field` naming it in the error.
    pub(crate) fn build(self, field: &str) -> Result<Polynomial, AeroError> {
        let p = Polynomial {
            coefficients: self.coefficients,
            range: self.range,
            out_of_range: self.out_of_range,
        };
        p.validate(field)?;
        Ok(p)
    }
}

impl TryFrom<PolynomialSpec> for Polynomial {
    type Error = AeroError;
    fn try_from(s: PolynomialSpec) -> Result<Self, AeroError> {
        Polynomial::new(s.coefficients, s.range, s.out_of_range)
    }
}

impl From<Polynomial> for PolynomialSpec {
    fn from(p: Polynomial) -> Self {
        PolynomialSpec {
            coefficients: p.coefficients,
            range: p.range,
            out_of_range: p.out_of_range,
        }
    }
}

fn check_range(field: &str, range: [f64; 2]) -> Result<(), AeroError> {
    for (k, v) in range.iter().enumerate() {
        if !v.is_finite() {
            return Err(AeroError::NonFinite {
                field: format!("{field}.range[{k}]"),
                value: *v,
            });
        }
    }
    if range[0] >= range[1] {
        return Err(AeroError::InvalidCurve {
            field: field.to_owned(),
            reason: "range must be [lo, hi] with lo < hi",
        });
    }
    Ok(())
}

fn check_finite(field: &str, name: &str, values: &[f64]) -> Result<(), AeroError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(AeroError::NonFinite {
            field: format!("{field}.{name}[{k}]"),
            value: values[k],
        }),
        None => Ok(()),
    }
}

impl Polynomial {
    /// A polynomial `sum_k coefficients[k] x^k`, valid on `range = [lo, hi]`.
    ///
    /// # Errors
    /// No coefficients, a non-finite coefficient or range bound, or `lo >= hi`.
    pub fn new(
        coefficients: Vec<f64>,
        range: [f64; 2],
        out_of_range: OutOfRange,
    ) -> Result<Self, AeroError> {
        let p = Polynomial {
            coefficients,
            range,
            out_of_range,
        };
        p.validate("polynomial")?;
        Ok(p)
    }

    fn validate(&self, field: &str) -> Result<(), AeroError> {
        if self.coefficients.is_empty() {
            return Err(AeroError::InvalidCurve {
                field: field.to_owned(),
                reason: "a polynomial needs a coefficient",
            });
        }
        check_finite(field, "coefficients", &self.coefficients)?;
        check_range(field, self.range)
    }

    /// Coefficients in ascending powers.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// Value and derivative at `x` (Horner), without any range handling.
    #[inline(always)]
    pub fn value_and_slope(&self, x: f64) -> (f64, f64) {
        // The low degrees of aerodynamic fits are unrolled (the hot path of the aero model);
        // every arm is the same Horner recurrence as the general loop.
        match *self.coefficients.as_slice() {
            [a0] => (a0, 0.0),
            [a0, a1] => (a0 + a1 * x, a1),
            [a0, a1, a2] => (a0 + x * (a1 + x * a2), a1 + 2.0 * a2 * x),
            [a0, a1, a2, a3] => (
                a0 + x * (a1 + x * (a2 + x * a3)),
                a1 + x * (2.0 * a2 + 3.0 * a3 * x),
            ),
            _ => {
                let mut value = 0.0;
                let mut slope = 0.0;
                for &a in self.coefficients.iter().rev() {
                    slope = slope * x + value;
                    value = value * x + a;
                }
                (value, slope)
            }
        }
    }
}

/// A piecewise-linear table with strictly increasing abscissae.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TableSpec", into = "TableSpec")]
pub struct Table1D {
    x: Vec<f64>,
    y: Vec<f64>,
    out_of_range: OutOfRange,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TableSpec {
    x: Vec<f64>,
    y: Vec<f64>,
    #[serde(default)]
    out_of_range: OutOfRange,
}

impl TableSpec {
    /// The validated table, `field` naming it in the error.
    pub(crate) fn build(self, field: &str) -> Result<Table1D, AeroError> {
        let t = Table1D {
            x: self.x,
            y: self.y,
            out_of_range: self.out_of_range,
        };
        t.validate(field)?;
        Ok(t)
    }
}

impl TryFrom<TableSpec> for Table1D {
    type Error = AeroError;
    fn try_from(s: TableSpec) -> Result<Self, AeroError> {
        Table1D::new(s.x, s.y, s.out_of_range)
    }
}

impl From<Table1D> for TableSpec {
    fn from(t: Table1D) -> Self {
        TableSpec {
            x: t.x,
            y: t.y,
            out_of_range: t.out_of_range,
        }
    }
}

impl Table1D {
    /// A table through `(x[i], y[i])`, valid on `[x[0], x[n-1]]`.
    ///
    /// # Errors
    /// Fewer than two points, lengths that differ, non-finite values, or abscissae that do not
    /// increase strictly.
    pub fn new(x: Vec<f64>, y: Vec<f64>, out_of_range: OutOfRange) -> Result<Self, AeroError> {
        let t = Table1D { x, y, out_of_range };
        t.validate("table")?;
        Ok(t)
    }

    fn validate(&self, field: &str) -> Result<(), AeroError> {
        if self.x.len() != self.y.len() || self.x.len() < 2 {
            return Err(AeroError::TableShape {
                field: field.to_owned(),
                x_len: self.x.len(),
                y_len: self.y.len(),
            });
        }
        check_finite(field, "x", &self.x)?;
        check_finite(field, "y", &self.y)?;
        for k in 1..self.x.len() {
            if self.x[k] <= self.x[k - 1] {
                return Err(AeroError::NonIncreasingAbscissa {
                    field: field.to_owned(),
                    index: k,
                    previous: self.x[k - 1],
                    value: self.x[k],
                });
            }
        }
        Ok(())
    }

    /// The abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The ordinates.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Linear interpolation, and linear extrapolation beyond the ends.
    #[inline(always)]
    fn value_and_slope(&self, x: f64) -> (f64, f64) {
        let n = self.x.len();
        // Segment k spans [x[k], x[k+1]]; binary search keeps long tables cheap.
        let k = match self.x.partition_point(|&xi| xi <= x) {
            0 => 0,
            p if p >= n => n - 2,
            p => p - 1,
        };
        let slope = (self.y[k + 1] - self.y[k]) / (self.x[k + 1] - self.x[k]);
        (self.y[k] + slope * (x - self.x[k]), slope)
    }
}

/// A coefficient as a function of one variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Curve {
    /// A polynomial with a validity range.
    Polynomial(Polynomial),
    /// A piecewise-linear table.
    Table(Table1D),
}

impl Curve {
    /// Shorthand for a polynomial curve (see [`Polynomial::new`]).
    ///
    /// # Errors
    /// As [`Polynomial::new`].
    pub fn polynomial(
        coefficients: &[f64],
        range: [f64; 2],
        out_of_range: OutOfRange,
    ) -> Result<Self, AeroError> {
        Polynomial::new(coefficients.to_vec(), range, out_of_range).map(Curve::Polynomial)
    }

    /// Shorthand for a table curve (see [`Table1D::new`]).
    ///
    /// # Errors
    /// As [`Table1D::new`].
    pub fn table(x: &[f64], y: &[f64], out_of_range: OutOfRange) -> Result<Self, AeroError> {
        Table1D::new(x.to_vec(), y.to_vec(), out_of_range).map(Curve::Table)
    }

    /// The validity range `[lo, hi]`.
    #[inline(always)]
    pub fn range(&self) -> [f64; 2] {
        match self {
            Curve::Polynomial(p) => p.range,
            Curve::Table(t) => [t.x[0], t.x[t.x.len() - 1]],
        }
    }

    /// The out-of-range policy.
    #[inline(always)]
    pub fn out_of_range(&self) -> OutOfRange {
        match self {
            Curve::Polynomial(p) => p.out_of_range,
            Curve::Table(t) => t.out_of_range,
        }
    }

    /// The same curve with another out-of-range policy.
    #[must_use]
    pub fn with_out_of_range(mut self, policy: OutOfRange) -> Self {
        match &mut self {
            Curve::Polynomial(p) => p.out_of_range = policy,
            Curve::Table(t) => t.out_of_range = policy,
        }
        self
    }

    /// Checks the curve's data; `field` names it in the error.
    ///
    /// # Errors
    /// As [`Polynomial::new`] and [`Table1D::new`].
    pub fn validate(&self, field: &str) -> Result<(), AeroError> {
        match self {
            Curve::Polynomial(p) => p.validate(field),
            Curve::Table(t) => t.validate(field),
        }
    }

    /// Value and slope at `x`, applying the out-of-range policy.
    ///
    /// # Errors
    /// [`RangeError`] when `x` is outside the range and the policy is [`OutOfRange::Error`].
    #[inline(always)]
    pub fn eval(&self, x: f64) -> Result<CurveValue, RangeError> {
        apply_range(x, self.range(), self.out_of_range(), |arg| match self {
            Curve::Polynomial(p) => p.value_and_slope(arg),
            Curve::Table(t) => t.value_and_slope(arg),
        })
    }
}

/// The out-of-range policy around an evaluation `f(arg) = (value, slope)`.
#[inline(always)]
fn apply_range(
    x: f64,
    [lo, hi]: [f64; 2],
    policy: OutOfRange,
    f: impl FnOnce(f64) -> (f64, f64),
) -> Result<CurveValue, RangeError> {
    let in_range = x >= lo && x <= hi;
    let (arg, held) = if in_range {
        (x, false)
    } else {
        match policy {
            OutOfRange::Extrapolate => (x, false),
            OutOfRange::Clamp => (x.clamp(lo, hi), true),
            OutOfRange::Error => return Err(RangeError { x, lo, hi }),
        }
    };
    let (value, slope) = f(arg);
    Ok(CurveValue {
        value,
        slope: if held { 0.0 } else { slope },
        in_range,
    })
}

/// A curve the aerodynamic model can evaluate: a [`Curve`], or one compiled for the hot path.
pub(crate) trait Eval {
    /// As [`Curve::eval`].
    fn eval(&self, x: f64) -> Result<CurveValue, RangeError>;
}

impl Eval for &Curve {
    #[inline(always)]
    fn eval(&self, x: f64) -> Result<CurveValue, RangeError> {
        Curve::eval(self, x)
    }
}

/// A polynomial curve of degree at most 3 compiled for the hot path: the coefficients padded
/// with zeros to a cubic (the padded terms are exact zeros, so the value is the polynomial's
/// to rounding), the slope's coefficients `[a1, 2 a2, 3 a3]` precomputed, the range and policy
/// inline. No length dispatch, no indirection. Evaluated in Estrin's form
/// `(a0 + a1 x) + x^2 (a2 + a3 x)`: two multiply-add levels instead of Horner's three (the
/// model's derivative waits on the curves of alpha and beta).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cubic {
    degree: Degree,
    value: [f64; 4],
    slope: [f64; 3],
    range: [f64; 2],
    out_of_range: OutOfRange,
}

/// The degree class of a compiled cubic: the extrapolating evaluation skips the padded terms
/// (a branch that predicts perfectly, and a shorter dependency chain for the linear fits).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Degree {
    Linear,
    Quadratic,
    Cubic,
}

/// `a0 + a1 x + a2 x^2 + a3 x^3` in Estrin's form.
#[inline(always)]
fn cubic(x: f64, [a0, a1, a2, a3]: [f64; 4]) -> f64 {
    (a0 + a1 * x) + (x * x) * (a2 + a3 * x)
}

impl Cubic {
    /// The compiled form of a polynomial of degree <= 3; `None` for other curves.
    pub(crate) fn compile(curve: &Curve) -> Option<Self> {
        let Curve::Polynomial(p) = curve else {
            return None;
        };
        if p.coefficients.len() > 4 {
            return None;
        }
        let mut a = [0.0; 4];
        a[..p.coefficients.len()].copy_from_slice(&p.coefficients);
        Some(Cubic {
            degree: match p.coefficients.len() {
                0..=2 => Degree::Linear,
                3 => Degree::Quadratic,
                _ => Degree::Cubic,
            },
            value: a,
            slope: [a[1], 2.0 * a[2], 3.0 * a[3]],
            range: p.range,
            out_of_range: p.out_of_range,
        })
    }
}

/// A compiled cubic whose policy is [`OutOfRange::Extrapolate`]: the polynomial everywhere, with
/// no policy branch (`in_range` still says whether `x` was inside).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Extrapolating(Cubic);

impl Extrapolating {
    /// `Some` for a cubic that extrapolates.
    pub(crate) fn new(cubic: &Cubic) -> Option<Self> {
        (cubic.out_of_range == OutOfRange::Extrapolate).then_some(Extrapolating(*cubic))
    }
}

impl Eval for Extrapolating {
    #[inline(always)]
    fn eval(&self, x: f64) -> Result<CurveValue, RangeError> {
        let c = &self.0;
        let ([a0, a1, a2, a3], [d0, d1, d2], [lo, hi]) = (c.value, c.slope, c.range);
        let (value, slope) = match c.degree {
            Degree::Linear => (a0 + a1 * x, d0),
            Degree::Quadratic => ((a0 + a1 * x) + (x * x) * a2, d0 + d1 * x),
            Degree::Cubic => (cubic(x, [a0, a1, a2, a3]), (d0 + d1 * x) + (x * x) * d2),
        };
        Ok(CurveValue {
            value,
            slope,
            in_range: x >= lo && x <= hi,
        })
    }
}

impl Eval for Cubic {
    #[inline(always)]
    fn eval(&self, x: f64) -> Result<CurveValue, RangeError> {
        let ([a0, a1, a2, a3], [d0, d1, d2]) = (self.value, self.slope);
        apply_range(x, self.range, self.out_of_range, |x| {
            (cubic(x, [a0, a1, a2, a3]), (d0 + d1 * x) + (x * x) * d2)
        })
    }
}

/// Most unknowns [`fit_least_squares`] takes: 32. Its normal matrix has `n^2` entries and
/// its elimination `n^3` steps; beyond a few tens of powers the normal equations have no
/// accuracy left in double precision anyway.
pub const MAX_FIT_UNKNOWNS: usize = 32;

/// Least-squares fit of `y ~ sum_j c_j x^powers[j]`, the way the thesis fitted its CFD tables
/// (eqs 3.1-3.12 from App. A). Returns the coefficients in the order of `powers`.
///
/// # Errors
/// Lengths that differ, non-finite data, more than [`MAX_FIT_UNKNOWNS`] powers
/// ([`AeroError::TooManyUnknowns`]), or a singular normal matrix (too few distinct points, or
/// data whose powers overflow: [`AeroError::SingularFit`]).
pub fn fit_least_squares(x: &[f64], y: &[f64], powers: &[i32]) -> Result<Vec<f64>, AeroError> {
    if x.len() != y.len() {
        return Err(AeroError::TableShape {
            field: "fit".into(),
            x_len: x.len(),
            y_len: y.len(),
        });
    }
    check_finite("fit", "x", x)?;
    check_finite("fit", "y", y)?;
    let m = powers.len();
    if m > MAX_FIT_UNKNOWNS {
        return Err(AeroError::TooManyUnknowns {
            unknowns: m,
            max: MAX_FIT_UNKNOWNS,
        });
    }
    if m == 0 || x.len() < m {
        return Err(AeroError::SingularFit {
            points: x.len(),
            unknowns: m,
        });
    }
    // Normal equations (A^T A) c = A^T y, solved by Gaussian elimination with partial pivoting.
    let mut a = vec![vec![0.0; m + 1]; m];
    for (&xi, &yi) in x.iter().zip(y) {
        for r in 0..m {
            let br = xi.powi(powers[r]);
            for c in 0..m {
                a[r][c] += br * xi.powi(powers[c]);
            }
            a[r][m] += br * yi;
        }
    }
    let scale = a
        .iter()
        .map(|row| row[..m].iter().fold(0.0_f64, |s, v| s.max(v.abs())))
        .fold(0.0, f64::max);
    for col in 0..m {
        let pivot = (col..m)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        if a[pivot][col].abs() <= 1e-13 * scale.max(f64::MIN_POSITIVE) {
            return Err(AeroError::SingularFit {
                points: x.len(),
                unknowns: m,
            });
        }
        a.swap(col, pivot);
        let pivot_row = a[col].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / pivot_row[col];
                for (v, p) in row.iter_mut().zip(&pivot_row).skip(col) {
                    *v -= f * p;
                }
            }
        }
    }
    let c: Vec<f64> = (0..m).map(|r| a[r][m] / a[r][r]).collect();
    // Defensive: an overflow inside the elimination leaves no representable solution (the
    // pivot test above catches the overflowing data we know of).
    if c.iter().any(|v| !v.is_finite()) {
        return Err(AeroError::SingularFit {
            points: x.len(),
            unknowns: m,
        });
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_polynomial_value_and_slope() {
        // 1 + 2x + 3x^2 at x = 2: value 17, slope 2 + 6x = 14.
        let p = Polynomial::new(vec![1.0, 2.0, 3.0], [0.0, 1.0], OutOfRange::Extrapolate).unwrap();
        assert_eq!(p.value_and_slope(2.0), (17.0, 14.0));
    }

    proptest::proptest! {
        /// The unrolled low degrees and the general Horner loop agree with the power sums
        /// `sum a_k x^k` and `sum k a_k x^(k-1)` for every degree up to 6.
        #[test]
        fn prop_polynomial_matches_power_sum(
            a in proptest::collection::vec(-10.0f64..10.0, 1..8),
            x in -2.0f64..2.0,
        ) {
            let p = Polynomial::new(a.clone(), [-2.0, 2.0], OutOfRange::Error).unwrap();
            let (v, s) = p.value_and_slope(x);
            let v_ref: f64 = a.iter().enumerate().map(|(k, c)| c * x.powi(k as i32)).sum();
            let s_ref: f64 = a.iter().enumerate().skip(1).map(|(k, c)| k as f64 * c * x.powi(k as i32 - 1)).sum();
            let scale: f64 = a.iter().map(|c| c.abs()).sum::<f64>() * 64.0;
            proptest::prop_assert!((v - v_ref).abs() <= 1e-13 * scale, "value {v} vs {v_ref}");
            proptest::prop_assert!((s - s_ref).abs() <= 1e-13 * scale * 8.0, "slope {s} vs {s_ref}");
        }
    }

    proptest::proptest! {
        /// A compiled cubic is its polynomial, with the same range handling under each policy
        /// (value to rounding, slope, in-range flag, the same error).
        #[test]
        fn prop_compiled_cubic_is_the_curve(
            a in proptest::collection::vec(-10.0f64..10.0, 1..5),
            x in -3.0f64..3.0,
            policy in proptest::sample::select(vec![
                OutOfRange::Clamp, OutOfRange::Extrapolate, OutOfRange::Error,
            ]),
        ) {
            let curve = Curve::polynomial(&a, [-1.0, 2.0], policy).unwrap();
            let cubic = Cubic::compile(&curve).unwrap();
            let scale: f64 = 1.0 + a.iter().map(|c| c.abs()).sum::<f64>() * 27.0;
            let compiled = match Extrapolating::new(&cubic) {
                Some(e) => {
                    proptest::prop_assert_eq!(policy, OutOfRange::Extrapolate);
                    Eval::eval(&e, x)
                }
                None => Eval::eval(&cubic, x),
            };
            match (compiled, curve.eval(x)) {
                (Ok(c), Ok(r)) => {
                    proptest::prop_assert!((c.value - r.value).abs() <= 1e-15 * scale);
                    proptest::prop_assert!((c.slope - r.slope).abs() <= 1e-15 * scale);
                    proptest::prop_assert_eq!(c.in_range, r.in_range);
                }
                (Err(c), Err(r)) => proptest::prop_assert_eq!(c, r),
                (c, r) => proptest::prop_assert!(false, "compiled {:?}, curve {:?}", c, r),
            }
        }
    }

    #[test]
    fn analytic_only_polynomials_up_to_cubics_compile() {
        let quartic = Curve::polynomial(&[1.0; 5], [0.0, 1.0], OutOfRange::Clamp).unwrap();
        let table = Curve::table(&[0.0, 1.0], &[0.0, 2.0], OutOfRange::Clamp).unwrap();
        assert!(Cubic::compile(&quartic).is_none() && Cubic::compile(&table).is_none());
    }

    #[test]
    fn analytic_table_policies() {
        let t = Curve::table(&[0.0, 1.0, 2.0], &[0.0, 2.0, 3.0], OutOfRange::Extrapolate).unwrap();
        let v = t.eval(1.5).unwrap();
        assert!((v.value - 2.5).abs() < 1e-15 && (v.slope - 1.0).abs() < 1e-15 && v.in_range);
        let v = t.eval(3.0).unwrap();
        assert!((v.value - 4.0).abs() < 1e-15 && !v.in_range);
        let c = t
            .clone()
            .with_out_of_range(OutOfRange::Clamp)
            .eval(-1.0)
            .unwrap();
        assert_eq!((c.value, c.slope, c.in_range), (0.0, 0.0, false));
        let e = t.with_out_of_range(OutOfRange::Error).eval(2.5);
        assert_eq!(
            e,
            Err(RangeError {
                x: 2.5,
                lo: 0.0,
                hi: 2.0
            })
        );
    }

    #[test]
    fn analytic_least_squares_recovers_exact_polynomial() {
        let x = [0.0, 0.5, 1.0, 1.5];
        let y: Vec<f64> = x.iter().map(|v| 0.3 - 2.0 * v * v).collect();
        let c = fit_least_squares(&x, &y, &[0, 2]).unwrap();
        assert!((c[0] - 0.3).abs() < 1e-12 && (c[1] + 2.0).abs() < 1e-12);
        assert!(matches!(
            fit_least_squares(&[1.0], &[1.0], &[0, 1]),
            Err(AeroError::SingularFit { .. })
        ));
        assert!(matches!(
            fit_least_squares(&[1.0, 1.0], &[1.0, 2.0], &[0, 1]),
            Err(AeroError::SingularFit { .. })
        ));
    }

    /// The normal matrix is `n^2` for `n` powers: a long list of powers (with as many
    /// points) was an allocation and an `n^3` elimination that no fit can use.
    #[test]
    fn bad_input_fit_with_too_many_powers() {
        let x: Vec<f64> = (0..40).map(f64::from).collect();
        let powers: Vec<i32> = (0..33).collect();
        assert_eq!(
            fit_least_squares(&x, &x, &powers),
            Err(AeroError::TooManyUnknowns {
                unknowns: 33,
                max: 32
            })
        );
        // 32 are taken (and found singular in double precision, as the cap's docs say).
        assert_eq!(
            fit_least_squares(&x, &x, &powers[..32]),
            Err(AeroError::SingularFit {
                points: 40,
                unknowns: 32
            })
        );
    }

    #[test]
    fn bad_input_curves_are_rejected_with_the_values() {
        assert_eq!(
            Table1D::new(vec![0.0, 0.2, 0.2], vec![1.0, 2.0, 3.0], OutOfRange::Clamp),
            Err(AeroError::NonIncreasingAbscissa {
                field: "table".into(),
                index: 2,
                previous: 0.2,
                value: 0.2
            })
        );
        assert!(matches!(
            Table1D::new(vec![0.0, 1.0], vec![1.0], OutOfRange::Clamp),
            Err(AeroError::TableShape {
                x_len: 2,
                y_len: 1,
                ..
            })
        ));
        assert!(matches!(
            Polynomial::new(vec![1.0, f64::NAN], [0.0, 1.0], OutOfRange::Clamp),
            Err(AeroError::NonFinite { ref field, .. }) if field == "polynomial.coefficients[1]"
        ));
        assert!(matches!(
            Polynomial::new(vec![], [0.0, 1.0], OutOfRange::Clamp),
            Err(AeroError::InvalidCurve { .. })
        ));
        assert!(matches!(
            Polynomial::new(vec![1.0], [1.0, 0.0], OutOfRange::Clamp),
            Err(AeroError::InvalidCurve { .. })
        ));
    }
}
