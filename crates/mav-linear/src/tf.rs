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
        let num = self
            .zeros
            .iter()
            .fold(C64::new(self.gain, 0.0), |acc, z| acc * (s - z));
        self.poles.iter().fold(num, |acc, p| acc / (s - p))
    }

    /// Steady-state gain `G(0)` (infinite if a pole sits at the origin).
    pub fn dc_gain(&self) -> f64 {
        self.eval(C64::new(0.0, 0.0)).re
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
    /// [`LinearError::DegeneratePolynomial`] if there are more zeros than poles or no poles.
    pub fn to_state_space(&self) -> Result<crate::StateSpace> {
        use nalgebra::DMatrix;
        let n = self.poles.len();
        if self.zeros.len() > n || n == 0 {
            return Err(LinearError::DegeneratePolynomial {
                name: "transfer function",
                reason: "needs at least one pole and no more zeros than poles",
            });
        }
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
    pub fn bode(&self, omegas_rad_s: &[f64]) -> Vec<BodePoint> {
        let mut out = Vec::with_capacity(omegas_rad_s.len());
        let mut prev: Option<f64> = None;
        for &w in omegas_rad_s {
            let g = self.eval(C64::new(0.0, w));
            let mut ph = g.arg().to_degrees();
            if let Some(p) = prev {
                ph -= 360.0 * ((ph - p) / 360.0).round();
            }
            prev = Some(ph);
            out.push(BodePoint {
                omega_rad_s: w,
                magnitude_db: 20.0 * g.norm().log10(),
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
