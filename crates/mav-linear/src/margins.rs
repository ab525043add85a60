//! Gain and phase margins of an open loop `L(s)` in negative feedback
//! ([`TransferFunction::margins`]).
//!
//! ```text
//! phase crossover w_180:  L(j w) real and negative (phase −180 deg mod 360)
//!                         gain margin GM = 1 / |L(j w_180)|,  GM_dB = 20 log10 GM
//! gain crossover  w_c:    |L(j w_c)| = 1
//!                         phase margin PM = (arg L(j w_c) mod 360 deg) − 180 deg ∈ [−180, 180)
//! ```
//!
//! The crossovers are found on a logarithmic frequency grid and each bracket is refined by
//! bisection in `ln w` (at most [`MAX_BISECTIONS`] steps, down to a relative width of 1e-14).
//! The phase crossover is located by the sign change of `Im L(j w)` where `Re L < 0`, so no
//! phase unwrapping is involved and a phase that winds several turns is handled as one that
//! does not; a sign change of `Im L` through a pole on the imaginary axis (where `|L|` is
//! infinite, not `Im L = 0`) is not a crossover and is dropped.
//!
//! A loop with as many zeros as poles at the origin whose `L(0)` is negative has a phase
//! crossover at `w = 0` (python-control reports it too).
//!
//! Of several crossovers, the reported margin is the one nearest instability, as
//! python-control's `stability_margins` picks it: the gain margin with the smallest
//! `|ln GM|` (a margin below 1, a gain *decrease* that destabilises, counts as much as one
//! above), the phase margin with the smallest `|PM|`. All crossovers are kept in
//! [`Margins::phase_crossovers`] and [`Margins::gain_crossovers`].
//!
//! The grid spans two decades beyond the loop's characteristic frequencies: the moduli and
//! imaginary parts of its poles and zeros, and the asymptotic crossovers `|c_0|^(1/k)` at low
//! frequency (`L ≈ c_0 / s^k` with `k` net integrators) and `|K|^(1/r)` at high frequency
//! (`L ≈ K / s^r`, relative degree `r`). A biproper loop (`r = 0`) whose high-frequency gain
//! `|K|` is 1 within rounding has crossovers that need not exist at any finite frequency; the
//! search stops at the grid's end. A phase that stays at −180 deg over an interval (`L(j w)`
//! real, e.g. an undamped pole pair with no other dynamics) has no isolated crossover and is
//! not reported.
//!
//! ```
//! use mav_linear::{C64, TransferFunction};
//!
//! // K/(s (s + 1)(s + 2)): the phase is −180 deg at w = sqrt 2, where |L| = K/6
//! let origin = C64::new(0.0, 0.0);
//! let l = TransferFunction::new(4.0, vec![], vec![origin, C64::new(-1.0, 0.0), C64::new(-2.0, 0.0)])?;
//! let m = l.margins()?;
//! let gm = m.gain.unwrap();
//! assert!((gm.margin - 1.5).abs() < 1e-12);
//! assert!((gm.phase_crossover_rad_s - 2f64.sqrt()).abs() < 1e-12);
//! let pm = m.phase.unwrap();
//! assert!((pm.margin_deg - 11.425).abs() < 1e-3); // python-control: 11.424981844921433
//! // 2/(s (s + 1)): the phase never reaches −180 deg, an infinite gain margin
//! let l = TransferFunction::new(2.0, vec![], vec![origin, C64::new(-1.0, 0.0)])?;
//! assert!(l.margins()?.gain.is_none());
//! # Ok::<(), mav_linear::LinearError>(())
//! ```

use crate::TransferFunction;
use crate::error::{LinearError, Result};
use crate::linalg::C64;

/// Points per decade of the search grid (before the roots' own frequencies are merged in).
pub const POINTS_PER_DECADE: usize = 50;
/// The most grid points of one search (a loop whose roots span more decades than
/// `MAX_GRID_POINTS / POINTS_PER_DECADE` gets a coarser grid).
pub const MAX_GRID_POINTS: usize = 20_000;
/// The most bisection steps refining one crossover.
pub const MAX_BISECTIONS: usize = 200;
/// The search grid stays within `[1 / FREQUENCY_LIMIT_RAD_S, FREQUENCY_LIMIT_RAD_S]` rad/s.
pub const FREQUENCY_LIMIT_RAD_S: f64 = 1e12;

/// A phase crossover: where `L(j w)` is real and negative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainMargin {
    /// `1 / |L(j w_180)|`: the loop-gain factor that puts the closed loop on the stability
    /// boundary (below 1: a gain *decrease* does).
    pub margin: f64,
    /// `20 log10` of [`Self::margin`], dB.
    pub margin_db: f64,
    /// The phase-crossover frequency `w_180`, rad/s.
    pub phase_crossover_rad_s: f64,
}

/// A gain crossover: where `|L(j w)| = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseMargin {
    /// `(arg L(j w_c) mod 360) − 180`, deg, in `[−180, 180)`.
    pub margin_deg: f64,
    /// The gain-crossover frequency `w_c`, rad/s.
    pub gain_crossover_rad_s: f64,
}

/// The stability margins of an open loop ([`TransferFunction::margins`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    /// The gain margin nearest instability (smallest `|ln GM|`); `None` when the phase never
    /// crosses −180 deg (an infinite gain margin).
    pub gain: Option<GainMargin>,
    /// The phase margin nearest instability (smallest `|PM|`); `None` when `|L|` never
    /// crosses 1 (no gain crossover).
    pub phase: Option<PhaseMargin>,
    /// Every phase crossover found, ascending frequency.
    pub phase_crossovers: Vec<GainMargin>,
    /// Every gain crossover found, ascending frequency.
    pub gain_crossovers: Vec<PhaseMargin>,
    /// The frequency interval searched, rad/s.
    pub searched_rad_s: (f64, f64),
}

impl Margins {
    /// The gain margin in dB, or `None` when there is no phase crossover.
    #[must_use]
    pub fn gain_margin_db(&self) -> Option<f64> {
        self.gain.map(|g| g.margin_db)
    }
    /// The phase margin in degrees, or `None` when there is no gain crossover.
    #[must_use]
    pub fn phase_margin_deg(&self) -> Option<f64> {
        self.phase.map(|p| p.margin_deg)
    }
}

/// `L(j w)` folded as `K prod (s − z_i)/(s − p_i)` pairwise, then the poles (or zeros) left
/// over: the paired factors tend to 1 at high frequency, so a high-order loop does not
/// overflow on the way to a finite value.
fn eval_balanced(tf: &TransferFunction, omega_rad_s: f64) -> C64 {
    let s = C64::new(0.0, omega_rad_s);
    let (z, p) = (tf.zeros(), tf.poles());
    let paired = z.len().min(p.len());
    let mut acc = C64::new(tf.gain(), 0.0);
    for i in 0..paired {
        acc *= (s - z[i]) / (s - p[i]);
    }
    for zi in &z[paired..] {
        acc *= s - zi;
    }
    for pi in &p[paired..] {
        acc /= s - pi;
    }
    acc
}

/// Natural logarithm of `|z|` without overflow.
fn ln_abs(z: C64) -> f64 {
    let (a, b) = (z.re.abs().max(z.im.abs()), z.re.abs().min(z.im.abs()));
    a.ln() + 0.5 * (b / a).mul_add(b / a, 1.0).ln()
}

/// The search interval: two decades beyond the characteristic frequencies.
fn search_interval(tf: &TransferFunction) -> (f64, f64) {
    let origin = C64::new(0.0, 0.0);
    let mut ln_chars: Vec<f64> = Vec::new();
    let mut ln_c0 = tf.gain().abs().ln();
    let mut net_integrators: i64 = 0;
    for (roots, sign) in [(tf.zeros(), 1.0), (tf.poles(), -1.0)] {
        for r in roots {
            if *r == origin {
                net_integrators -= sign as i64;
                continue;
            }
            let l = ln_abs(*r);
            ln_chars.push(l);
            ln_c0 += sign * l;
            if r.im != 0.0 {
                ln_chars.push(r.im.abs().ln());
            }
        }
    }
    if net_integrators != 0 {
        ln_chars.push(ln_c0 / net_integrators as f64);
    }
    let relative_degree = tf.poles().len() as f64 - tf.zeros().len() as f64;
    if relative_degree > 0.0 {
        ln_chars.push(tf.gain().abs().ln() / relative_degree);
    }
    ln_chars.push(0.0); // 1 rad/s: a loop with no dynamics at all still gets a grid
    let limit = FREQUENCY_LIMIT_RAD_S.ln();
    let two_decades = 100f64.ln();
    let lo = ln_chars.iter().copied().fold(f64::INFINITY, f64::min) - two_decades;
    let hi = ln_chars.iter().copied().fold(f64::NEG_INFINITY, f64::max) + two_decades;
    (lo.clamp(-limit, limit).exp(), hi.clamp(-limit, limit).exp())
}

/// The grid: log-spaced over the interval, with the roots' moduli and imaginary parts merged
/// in (a lightly damped pair's peak is narrower than a grid cell; its frequency splits it).
fn grid(tf: &TransferFunction, lo: f64, hi: f64) -> Vec<f64> {
    let decades = (hi / lo).log10();
    let n = ((decades * POINTS_PER_DECADE as f64).ceil() as usize).clamp(2, MAX_GRID_POINTS);
    let (llo, lhi) = (lo.ln(), hi.ln());
    let mut w: Vec<f64> = (0..=n)
        .map(|k| (llo + (lhi - llo) * k as f64 / n as f64).exp())
        .collect();
    for r in tf.zeros().iter().chain(tf.poles()) {
        for f in [r.norm(), r.im.abs()] {
            if f > lo && f < hi {
                w.push(f);
            }
        }
    }
    w.sort_by(f64::total_cmp);
    w.dedup();
    w
}

/// Bisection in `ln w` on `[a, b]` where `f` changes sign; returns the midpoint of the final
/// bracket.
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa_negative = f(a) < 0.0;
    for _ in 0..MAX_BISECTIONS {
        if b / a - 1.0 <= 1e-14 {
            break;
        }
        let m = (a * b).sqrt();
        if (f(m) < 0.0) == fa_negative {
            a = m;
        } else {
            b = m;
        }
    }
    (a * b).sqrt()
}

impl TransferFunction {
    /// How many zeros and how many poles lie exactly at the origin.
    fn roots_at_origin(&self) -> (usize, usize) {
        let origin = C64::new(0.0, 0.0);
        let count = |r: &[C64]| r.iter().filter(|z| **z == origin).count();
        (count(self.zeros()), count(self.poles()))
    }

    /// Gain and phase margins of `self` as the open loop `L(s)` of a negative-feedback loop;
    /// see the [module docs](crate::margins) for the definitions, the search and its limits.
    ///
    /// A zero loop, or a constant one, has no crossover (`gain` and `phase` are `None`); so
    /// has a loop whose `|L|` stays on one side of 1 (no phase margin) or whose phase never
    /// passes through −180 deg (an infinite gain margin, `None`). Never NaN, never an
    /// infinity.
    ///
    /// # Errors
    /// [`LinearError::ImproperLoop`] for more zeros than poles (`|L(j w)|` grows without
    /// bound: the margins of such a loop are not defined by a finite search).
    pub fn margins(&self) -> Result<Margins> {
        let (zeros, poles) = (self.zeros().len(), self.poles().len());
        if zeros > poles {
            return Err(LinearError::ImproperLoop { zeros, poles });
        }
        let (lo, hi) = search_interval(self);
        let mut out = Margins {
            gain: None,
            phase: None,
            phase_crossovers: Vec::new(),
            gain_crossovers: Vec::new(),
            searched_rad_s: (lo, hi),
        };
        if self.gain() == 0.0 || poles == 0 {
            return Ok(out);
        }
        // w = 0: a loop without net integrators whose L(0) is real and negative starts on
        // the negative real axis (a gain 1/|L(0)| puts a closed-loop pole at the origin)
        let (zeros_at_0, poles_at_0) = self.roots_at_origin();
        if zeros_at_0 == poles_at_0 {
            let dc = self.dc_gain();
            if dc < 0.0 && (1.0 / dc).is_finite() {
                let gm = -1.0 / dc;
                out.phase_crossovers.push(GainMargin {
                    margin: gm,
                    margin_db: 20.0 * gm.log10(),
                    phase_crossover_rad_s: 0.0,
                });
            }
        }
        let w = grid(self, lo, hi);
        let l: Vec<C64> = w.iter().map(|&x| eval_balanced(self, x)).collect();
        let finite = |z: &C64| z.re.is_finite() && z.im.is_finite();
        let ln_mag = |x: f64| ln_abs(eval_balanced(self, x));
        let imag = |x: f64| eval_balanced(self, x).im;
        for k in 1..w.len() {
            let (a, b) = (l[k - 1], l[k]);
            if !finite(&a) || !finite(&b) {
                continue;
            }
            // gain crossover: ln|L| changes sign (0 counts with the negatives, so an exact 1
            // on a grid point is found once, by the bracket that ends there)
            if a.norm() != 0.0 && b.norm() != 0.0 && (ln_abs(a) <= 0.0) != (ln_abs(b) <= 0.0) {
                let wc = bisect(ln_mag, w[k - 1], w[k]);
                let g = eval_balanced(self, wc);
                if finite(&g) {
                    let pm = g.im.atan2(g.re).to_degrees().rem_euclid(360.0) - 180.0;
                    out.gain_crossovers.push(PhaseMargin {
                        margin_deg: if pm >= 180.0 { -180.0 } else { pm },
                        gain_crossover_rad_s: wc,
                    });
                }
            }
            // phase crossover: Im L changes sign (0 counts with the positives) with Re L < 0
            if (a.im < 0.0) != (b.im < 0.0) {
                let w180 = bisect(imag, w[k - 1], w[k]);
                let g = eval_balanced(self, w180);
                let m = g.norm();
                // a sign change through a pole on the axis: |L| huge, Im L not small
                let real = g.im.abs() <= 1e-6 * m;
                if finite(&g) && g.re < 0.0 && m > 0.0 && real {
                    let gm = 1.0 / m;
                    if gm.is_finite() {
                        out.phase_crossovers.push(GainMargin {
                            margin: gm,
                            margin_db: 20.0 * gm.log10(),
                            phase_crossover_rad_s: w180,
                        });
                    }
                }
            }
        }
        out.gain = out
            .phase_crossovers
            .iter()
            .copied()
            .min_by(|x, y| x.margin.ln().abs().total_cmp(&y.margin.ln().abs()));
        out.phase = out
            .gain_crossovers
            .iter()
            .copied()
            .min_by(|x, y| x.margin_deg.abs().total_cmp(&y.margin_deg.abs()));
        Ok(out)
    }
}
