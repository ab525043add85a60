//! SISO transfer functions in factored (zero-pole-gain) form.
//!
//! ```text
//! G(s) = K (s - z_1)...(s - z_m) / ((s - p_1)...(s - p_n))     (denominator monic)
//! ```
//! `K` is the root-locus gain, the leading numerator coefficient: the number the thesis
//! prints in front of its factored transfer functions (eqs 4.45-4.47, 4.53-4.55).

use crate::error::{LinearError, Result};
use crate::linalg::{self, C64};
use core::fmt;

/// A SISO transfer function `K prod(s - z) / prod(s - p)`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    gain: f64,
    zeros: Vec<C64>,
    poles: Vec<C64>,
}

/// One frequency-response point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodePoint {
    /// Angular frequency (rad/s).
    pub omega_rad_s: f64,
    /// `20 log10 |G(j omega)|` (dB).
    pub magnitude_db: f64,
    /// Phase of `G(j omega)` (deg), unwrapped continuously along the frequency grid.
    pub phase_deg: f64,
}

fn check_roots(name: &'static str, r: &[C64]) -> Result<()> {
    for (i, z) in r.iter().enumerate() {
        if !z.re.is_finite() || !z.im.is_finite() {
            return Err(LinearError::NonFinite {
                name,
                row: i,
                col: 0,
                value: if z.re.is_finite() { z.im } else { z.re },
            });
        }
    }
    Ok(())
}

impl TransferFunction {
    /// Builds `gain * prod(s - zeros) / prod(s - poles)`.
    ///
    /// # Errors
    /// [`LinearError::NonFinite`] for a non-finite gain, zero or pole.
    pub fn new(gain: f64, zeros: Vec<C64>, poles: Vec<C64>) -> Result<Self> {
        crate::error::finite("gain", gain)?;
        check_roots("zeros", &zeros)?;
        check_roots("poles", &poles)?;
        Ok(Self { gain, zeros, poles })
    }

    /// Unchecked constructor for values that are finite by construction.
    pub(crate) fn raw(gain: f64, zeros: Vec<C64>, poles: Vec<C64>) -> Self {
        Self { gain, zeros, poles }
    }

    /// Builds a transfer function from polynomial coefficients in descending powers
    /// (as the thesis prints eqs 4.56 and 4.62). Leading zeros are dropped.
    ///
    /// # Errors
    /// [`LinearError::DegeneratePolynomial`] if a polynomial is all zeros,
    /// [`LinearError::NonFinite`], [`LinearError::EigenNotConverged`].
    pub fn from_coefficients(num: &[f64], den: &[f64]) -> Result<Self> {
        let lead = |p: &[f64], name| {
            p.iter()
                .copied()
                .find(|&x| x != 0.0)
                .ok_or(LinearError::DegeneratePolynomial {
                    name,
                    reason: "all coefficients are zero",
                })
        };
        let ln = lead(num, "numerator")?;
        let ld = lead(den, "denominator")?;
        let mut zeros = linalg::poly_roots(num)?;
        let mut poles = linalg::poly_roots(den)?;
        linalg::symmetrize(&mut zeros, 1e-10);
        linalg::symmetrize(&mut poles, 1e-10);
        linalg::sort_roots(&mut zeros);
        linalg::sort_roots(&mut poles);
        Self::new(ln / ld, zeros, poles)
    }

    /// Root-locus gain `K` (leading numerator coefficient, monic denominator).
    pub fn gain(&self) -> f64 {
        self.gain
    }
    /// Zeros (sorted: ascending modulus, then real part, positive imaginary first).
    pub fn zeros(&self) -> &[C64] {
        &self.zeros
    }
    /// Poles (same order rule).
    pub fn poles(&self) -> &[C64] {
        &self.poles
    }
    /// Numerator coefficients, descending powers: `K prod(s - z)`.
    pub fn numerator(&self) -> Vec<f64> {
        linalg::poly_from_roots(&self.zeros)
            .into_iter()
            .map(|c| c * self.gain)
            .collect()
    }
    /// Denominator coefficients, descending powers, monic: `prod(s - p)`.
    pub fn denominator(&self) -> Vec<f64> {
        linalg::poly_from_roots(&self.poles)
    }

    /// `G(s)` at a complex point (from the factored form).
    pub fn eval(&self, s: C64) -> C64 {
        self.eval_without(s, |_| false)
    }

    /// How many zeros and how many poles lie exactly at `s`.
    fn roots_at(&self, s: C64) -> (usize, usize) {
        let count = |r: &[C64]| r.iter().filter(|z| **z == s).count();
        (count(&self.zeros), count(&self.poles))
    }

    /// `K prod(s - z) / prod(s - p)` over the roots that `skip` does not pick, folded in
    /// order (zeros, then poles): the one product behind [`Self::eval`], the DC gain and the
    /// Bode points on a root.
    fn eval_without(&self, s: C64, skip: impl Fn(&C64) -> bool) -> C64 {
        let num = self
            .zeros
            .iter()
            .filter(|z| !skip(z))
            .fold(C64::new(self.gain, 0.0), |acc, z| acc * (s - z));
        self.poles
            .iter()
            .filter(|p| !skip(p))
            .fold(num, |acc, p| acc / (s - p))
    }

    /// Steady-state gain `G(0)`.
    ///
    /// Roots exactly at the origin cancel pairwise (a zero against a pole); if poles are left
    /// there the gain is infinite, signed as `G(s)` for small `s > 0` (`1/s`: `+inf`, `-1/s`:
    /// `-inf`); if zeros are left, it is 0. Otherwise `G(0)` from the factored form, and where
    /// that overflows on the way (zeros and poles far from the origin, e.g. at `1e200`) the
    /// same product in logarithms. Never NaN.
    pub fn dc_gain(&self) -> f64 {
        let origin = C64::new(0.0, 0.0);
        let at_origin = |z: &C64| *z == origin;
        let (zeros_at_0, poles_at_0) = self.roots_at(origin);
        // K prod'(0 - z) / prod'(0 - p) without the roots at the origin, as `eval` folds it
        // (with no root at the origin: `eval(0).re`, bit for bit).
        let mut residue = self.eval_without(origin, at_origin).re;
        if residue.is_nan() {
            residue = self.log_residue();
        }
        match zeros_at_0.cmp(&poles_at_0) {
            core::cmp::Ordering::Equal => residue,
            core::cmp::Ordering::Greater => 0.0,
            core::cmp::Ordering::Less if residue == 0.0 => 0.0,
            core::cmp::Ordering::Less => f64::INFINITY.copysign(residue),
        }
    }

    /// `Re(K prod'(-z) / prod'(-p))` (roots at the origin left out) through logarithms of the
    /// moduli and a sum of arguments, for when the direct product overflows.
    fn log_residue(&self) -> f64 {
        if self.gain == 0.0 {
            return 0.0;
        }
        // ln|z| without overflow: ln(max) + ln(1 + (min/max)^2)/2
        let ln_abs = |z: C64| {
            let (a, b) = (z.re.abs().max(z.im.abs()), z.re.abs().min(z.im.abs()));
            a.ln() + 0.5 * (b / a).mul_add(b / a, 1.0).ln()
        };
        let mut ln_mag = self.gain.abs().ln();
        let mut arg = if self.gain < 0.0 {
            core::f64::consts::PI
        } else {
            0.0
        };
        for (roots, sign) in [(&self.zeros, 1.0), (&self.poles, -1.0)] {
            for z in roots.iter().filter(|z| z.re != 0.0 || z.im != 0.0) {
                ln_mag += sign * ln_abs(-*z);
                arg += sign * (-*z).arg();
            }
        }
        ln_mag.exp() * arg.cos()
    }

    /// Product `self * other`.
    pub fn series(&self, other: &TransferFunction) -> TransferFunction {
        let mut zeros = self.zeros.clone();
        zeros.extend_from_slice(&other.zeros);
        let mut poles = self.poles.clone();
        poles.extend_from_slice(&other.poles);
        linalg::sort_roots(&mut zeros);
        linalg::sort_roots(&mut poles);
        TransferFunction {
            gain: self.gain * other.gain,
            zeros,
            poles,
        }
    }

    /// `-G`: the negated transfer function.
    pub fn negate(&self) -> TransferFunction {
        TransferFunction {
            gain: -self.gain,
            ..self.clone()
        }
    }

    /// Removes pole-zero pairs closer than `tol * (1 + |p|)` (the minimal form the thesis
    /// prints: e.g. the heading pole at 0 cancels in phi/delta_S, eq 4.55).
    pub fn cancel(&self, tol: f64) -> TransferFunction {
        let mut zeros = self.zeros.clone();
        let mut poles = Vec::with_capacity(self.poles.len());
        for &p in &self.poles {
            let hit = zeros
                .iter()
                .enumerate()
                .map(|(i, z)| (i, (z - p).norm()))
                .filter(|&(_, d)| d <= tol * (1.0 + p.norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match hit {
                Some((i, _)) => {
                    zeros.remove(i);
                }
                None => poles.push(p),
            }
        }
        TransferFunction {
            gain: self.gain,
            zeros,
            poles,
        }
    }

    /// A minimal state-space realisation (controllable canonical form). Needs a proper
    /// transfer function (no more zeros than poles).
    ///
    /// # Errors
    /// [`LinearError::DegeneratePolynomial`] if there are more zeros than poles or no poles,
    /// [`LinearError::TooLarge`] for more than [`crate::MAX_ORDER`] poles,
    /// [`LinearError::NonFinite`] if a coefficient of the polynomials overflows.
    pub fn to_state_space(&self) -> Result<crate::StateSpace> {
        use nalgebra::DMatrix;
        let n = self.poles.len();
        if self.zeros.len() > n || n == 0 {
            return Err(LinearError::DegeneratePolynomial {
                name: "transfer function",
                reason: "needs at least one pole and no more zeros than poles",
            });
        }
        crate::error::at_most("transfer function order", n, crate::MAX_ORDER)?;
        let den = self.denominator(); // monic, n + 1 coefficients
        let mut num = vec![0.0; n + 1 - self.zeros.len() - 1];
        num.extend(self.numerator());
        let d = num[0];
        // strictly proper remainder: num - d den (coefficients s^(n-1) .. s^0)
        let rem: Vec<f64> = (1..=n).map(|k| num[k] - d * den[k]).collect();
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n.saturating_sub(1) {
            a[(i, i + 1)] = 1.0;
        }
        for j in 0..n {
            a[(n - 1, j)] = -den[n - j];
        }
        let mut b = DMatrix::zeros(n, 1);
        b[(n - 1, 0)] = 1.0;
        let c = DMatrix::from_fn(1, n, |_, j| rem[n - 1 - j]);
        crate::StateSpace::new(a, b, c, DMatrix::from_element(1, 1, d))
    }

    /// Frequency response at the given angular frequencies (rad/s) (any order; the phase is
    /// unwrapped along the given sequence).
    ///
    /// At a frequency that is exactly a pole or a zero (a root `j omega`), the roots there
    /// cancel pairwise, as in [`Self::dc_gain`]; a pole left over makes the magnitude
    /// `+inf` dB, a zero left over `-inf` dB. The phase there is that of the other factors:
    /// the mean of the limits from either side along the axis (a root's own factor turns by
    /// 180 deg across it, +-90 deg from the mean), never NaN.
    pub fn bode(&self, omegas_rad_s: &[f64]) -> Vec<BodePoint> {
        let mut out = Vec::with_capacity(omegas_rad_s.len());
        let mut prev: Option<f64> = None;
        for &w in omegas_rad_s {
            let s = C64::new(0.0, w);
            let (zeros_on, poles_on) = self.roots_at(s);
            let g = self.eval_without(s, |r| *r == s);
            let magnitude_db = match zeros_on.cmp(&poles_on) {
                core::cmp::Ordering::Less if g != C64::new(0.0, 0.0) => f64::INFINITY,
                core::cmp::Ordering::Equal | core::cmp::Ordering::Less => 20.0 * g.norm().log10(),
                core::cmp::Ordering::Greater => f64::NEG_INFINITY,
            };
            let mut ph = g.arg().to_degrees();
            if let Some(p) = prev {
                ph -= 360.0 * ((ph - p) / 360.0).round();
            }
            if ph.is_finite() {
                // a point where G overflowed does not spoil the unwrapping
                prev = Some(ph);
            }
            out.push(BodePoint {
                omega_rad_s: w,
                magnitude_db,
                phase_deg: ph,
            });
        }
        out
    }
}

fn fmt_factor(f: &mut fmt::Formatter<'_>, r: &C64, prec: usize) -> fmt::Result {
    let sign = if -r.re >= 0.0 { '+' } else { '-' };
    if r.im == 0.0 {
        if r.re == 0.0 {
            write!(f, "s")
        } else {
            write!(f, "(s {sign} {:.prec$})", r.re.abs())
        }
    } else {
        write!(
            f,
            "(s {sign} {:.prec$} ± {:.prec$}i)",
            r.re.abs(),
            r.im.abs()
        )
    }
}

fn fmt_roots(f: &mut fmt::Formatter<'_>, roots: &[C64], prec: usize) -> fmt::Result {
    if roots.is_empty() {
        return write!(f, "1");
    }
    for r in roots.iter().filter(|r| r.im >= 0.0) {
        fmt_factor(f, r, prec)?;
    }
    Ok(())
}

/// Factored form as the thesis prints it: `K (s + a)(s + b ± ci) / ((s + ...)...)`, with a
/// conjugate pair written once. The precision (default 2 decimals) follows `{:.N}`.
impl fmt::Display for TransferFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let prec = f.precision().unwrap_or(2);
        write!(f, "{:.prec$} ", self.gain)?;
        fmt_roots(f, &self.zeros, prec)?;
        write!(f, " / ")?;
        fmt_roots(f, &self.poles, prec)
    }
}
