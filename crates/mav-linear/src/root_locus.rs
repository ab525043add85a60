//! Root locus of `1 + K L(s) = 0`, `K >= 0`, with the critical gains computed exactly.
//!
//! ```text
//! L(s) = N(s)/D(s)  ->  closed-loop characteristic polynomial  P_K(s) = D(s) + K N(s)
//! imaginary-axis crossings: P_K(j w) = 0
//!     Im D(jw) Re N(jw) - Re D(jw) Im N(jw) = 0     (a real polynomial in w, w >= 0)
//!     K = -(Re D Re N + Im D Im N) / |N(jw)|^2 > 0
//! real-axis break-away / break-in points: dK/ds = 0 with K(s) = -D(s)/N(s)
//!     D'(s) N(s) - D(s) N'(s) = 0,  s real,  K(s) > 0
//! ```
//! The thesis's convention (ch.4 §7; docs/model.md#control): the servo and amplifier block is
//! `G_c = K_a/(s + 10)` (eq 4.58), `K_a > 0`, and because the plant gain is negative the loop
//! is `1 + G_c(s)(-G(s)) = 0`, i.e. `L(s) = -G(s)/(s + 10)` with `K = K_a`
//! ([`thesis_loop`]).
//!
//! The locus is traced with adaptive gain steps: a step is halved until no root moves more
//! than `max_move (1 + |r|)`, and doubled after easy steps; the critical gains are always
//! sampled. Branches are continued by nearest-root matching.

use crate::error::{LinearError, Result, at_most, positive};
use crate::linalg::{self, C64};
use crate::tf::TransferFunction;

/// A gain at which the locus does something notable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalPoint {
    /// Loop gain K.
    pub gain: f64,
    /// The closed-loop root there (for a crossing, `j w` with `w >= 0`).
    pub s: C64,
}

/// The largest [`RootLocusOptions::max_points`] accepted: the locus keeps every sample (one
/// root per branch), so the bound is on its memory.
pub const MAX_LOCUS_POINTS: usize = 1_000_000;

/// Options of [`root_locus`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootLocusOptions {
    /// Largest gain; `None`: 3 x the largest critical gain, or `10 (1 + max|p|)^r / |K_L|`
    /// (r = pole excess) if there is none.
    pub k_max: Option<f64>,
    /// Largest root movement per step, relative to `1 + |r|`.
    pub max_move: f64,
    /// Upper bound on the number of gain samples (at most [`MAX_LOCUS_POINTS`]); reaching it
    /// before `k_max` is an error ([`LinearError::LocusPointLimit`]).
    pub max_points: usize,
}

impl Default for RootLocusOptions {
    fn default() -> Self {
        Self {
            k_max: None,
            max_move: 0.05,
            max_points: 4000,
        }
    }
}

/// One gain sample of the locus: `roots(i)` continues branch `i`.
#[derive(Debug, Clone, PartialEq)]
pub struct LocusPoint {
    /// Gain K.
    pub gain: f64,
    /// Closed-loop roots, one per branch.
    pub roots: Vec<C64>,
}

/// A traced root locus with its critical gains.
#[derive(Debug, Clone, PartialEq)]
pub struct RootLocus {
    /// Samples in increasing gain, starting at K = 0 (the open-loop poles).
    pub points: Vec<LocusPoint>,
    /// Imaginary-axis crossings (ascending gain).
    pub imaginary_axis: Vec<CriticalPoint>,
    /// Real-axis break-away / break-in points (ascending gain).
    pub real_axis: Vec<CriticalPoint>,
}

impl RootLocus {
    /// Smallest gain above which the closed loop has a root with positive real part, judged
    /// at the crossings (`None` if no crossing makes it unstable).
    pub fn first_unstable_gain(&self, l: &TransferFunction) -> Option<f64> {
        self.imaginary_axis.iter().map(|c| c.gain).find(|&k| {
            closed_loop_poles(l, k * (1.0 + 1e-6))
                .map(|r| r.iter().any(|z| z.re > 0.0))
                .unwrap_or(false)
        })
    }
}

/// The thesis's loop: `L(s) = -G(s) / (s + 10)`, so that `1 + K_a L = 1 + G_c (-G)` with
/// `G_c = K_a/(s + 10)` (eq 4.58; docs/model.md#control).
pub fn thesis_loop(plant: &TransferFunction) -> TransferFunction {
    let servo = TransferFunction::raw(1.0, Vec::new(), vec![C64::new(-10.0, 0.0)]);
    plant.negate().series(&servo)
}

fn num_den(l: &TransferFunction) -> (Vec<f64>, Vec<f64>) {
    (l.numerator(), l.denominator())
}

fn char_poly(num: &[f64], den: &[f64], k: f64) -> Vec<f64> {
    let kn: Vec<f64> = num.iter().map(|c| c * k).collect();
    linalg::polysub(den, &kn.iter().map(|c| -c).collect::<Vec<_>>())
}

/// Closed-loop poles of `1 + K L = 0`.
///
/// # Errors
/// [`LinearError::DegeneratePolynomial`] if the characteristic polynomial vanishes,
/// [`LinearError::NonFinite`] for a non-finite gain.
pub fn closed_loop_poles(l: &TransferFunction, k: f64) -> Result<Vec<C64>> {
    crate::error::finite("gain", k)?;
    let (num, den) = num_den(l);
    let mut r = linalg::poly_roots(&char_poly(&num, &den, k))?;
    linalg::symmetrize(&mut r, 1e-12);
    linalg::sort_roots(&mut r);
    Ok(r)
}

/// The closed loop `K L / (1 + K L)` (unity negative feedback through `K L`): the zeros of
/// `L`, the closed-loop poles, gain `K K_L`.
///
/// # Errors
/// As [`closed_loop_poles`].
pub fn closed_loop(l: &TransferFunction, k: f64) -> Result<TransferFunction> {
    let poles = closed_loop_poles(l, k)?;
    TransferFunction::new(k * l.gain(), l.zeros().to_vec(), poles)
}

fn split_jw(p: &[f64]) -> (Vec<f64>, Vec<f64>) {
    // p(jw) = Re(w) + j Im(w), both descending in w, same length as p
    let n = p.len();
    let mut re = vec![0.0; n];
    let mut im = vec![0.0; n];
    for (i, &a) in p.iter().enumerate() {
        let k = n - 1 - i;
        match k % 4 {
            0 => re[i] = a,
            1 => im[i] = a,
            2 => re[i] = -a,
            _ => im[i] = -a,
        }
    }
    (re, im)
}

fn real_roots(p: &[f64], tol: f64) -> Result<Vec<f64>> {
    if p.iter().all(|&c| c == 0.0) {
        return Ok(Vec::new());
    }
    let roots = linalg::poly_roots(p)?;
    let dp = linalg::polyder(p);
    let mut out: Vec<f64> = roots
        .iter()
        .filter(|z| z.im.abs() <= tol * (1.0 + z.norm()))
        .map(|z| {
            // Newton polish on the real polynomial
            let mut x = z.re;
            for _ in 0..3 {
                let f = linalg::polyval(p, C64::new(x, 0.0)).re;
                let d = linalg::polyval(&dp, C64::new(x, 0.0)).re;
                if d == 0.0 || !(f / d).is_finite() {
                    break;
                }
                let nx = x - f / d;
                if (nx - x).abs() > 1e-6 * (1.0 + x.abs()) {
                    break; // do not jump to another root
                }
                x = nx;
            }
            x
        })
        .collect();
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * (1.0 + b.abs()));
    Ok(out)
}

/// Gains where a branch crosses (or touches) the imaginary axis, `K > 0`, ascending.
///
/// # Errors
/// [`LinearError::EigenNotConverged`] from the polynomial root finder.
pub fn imaginary_axis_crossings(l: &TransferFunction) -> Result<Vec<CriticalPoint>> {
    let (num, den) = num_den(l);
    let (nr, ni) = split_jw(&num);
    let (dr, di) = split_jw(&den);
    let f = linalg::polysub(&linalg::polymul(&di, &nr), &linalg::polymul(&dr, &ni));
    let mut out = Vec::new();
    for w in real_roots(&f, 1e-7)? {
        if w < 0.0 && w.abs() > 1e-12 {
            continue;
        }
        let w = w.max(0.0);
        let s = C64::new(0.0, w);
        let n = linalg::polyval(&num, s);
        let d = linalg::polyval(&den, s);
        if n.norm_sqr() == 0.0 {
            continue;
        }
        let k = -(d * n.conj()).re / n.norm_sqr();
        if k > 1e-12 && k.is_finite() {
            out.push(CriticalPoint { gain: k, s });
        }
    }
    out.sort_by(|a, b| a.gain.total_cmp(&b.gain));
    Ok(out)
}

/// Gains where branches meet on (break away from / break into) the real axis, `K > 0`,
/// ascending.
///
/// # Errors
/// [`LinearError::EigenNotConverged`] from the polynomial root finder.
pub fn real_axis_break_points(l: &TransferFunction) -> Result<Vec<CriticalPoint>> {
    let (num, den) = num_den(l);
    let g = linalg::polysub(
        &linalg::polymul(&linalg::polyder(&den), &num),
        &linalg::polymul(&den, &linalg::polyder(&num)),
    );
    let mut out = Vec::new();
    for x in real_roots(&g, 1e-7)? {
        let s = C64::new(x, 0.0);
        let n = linalg::polyval(&num, s).re;
        if n == 0.0 {
            continue;
        }
        let k = -linalg::polyval(&den, s).re / n;
        if k > 1e-12 && k.is_finite() {
            out.push(CriticalPoint { gain: k, s });
        }
    }
    out.sort_by(|a, b| a.gain.total_cmp(&b.gain));
    Ok(out)
}

fn match_roots(prev: &[C64], new: &[C64], out: &mut Vec<C64>, used: &mut Vec<bool>) {
    out.clear();
    used.clear();
    used.resize(new.len(), false);
    for p in prev {
        let mut best = usize::MAX;
        let mut bd = f64::INFINITY;
        for (j, z) in new.iter().enumerate() {
            if !used[j] {
                let d = (z - p).norm();
                if d < bd {
                    bd = d;
                    best = j;
                }
            }
        }
        if best != usize::MAX {
            used[best] = true;
            out.push(new[best]);
        }
    }
}

/// Traces the root locus of `1 + K L(s) = 0` for `K` from 0 to `k_max`.
///
/// The tracer takes at most `max_points` accepted samples; between two of them it halves a
/// rejected step at most about `log2(k_max / h_min) = log2(1e7)` times (`h_min = 1e-7
/// k_max`), so the work is bounded.
///
/// # Errors
/// [`LinearError::InvalidParameter`] for a non-positive `k_max` or `max_move`, a zero loop
/// gain (`1 + K 0 = 0` has no locus: the closed-loop poles are the open-loop ones at every
/// `K`), or a `k_max` at which `K N(s)` overflows f64; [`LinearError::DegeneratePolynomial`]
/// if `L` has no poles; [`LinearError::Improper`] for more zeros than poles;
/// [`LinearError::TooLarge`] for `max_points` above [`MAX_LOCUS_POINTS`] (or a polynomial
/// degree above [`crate::MAX_ORDER`]); [`LinearError::LocusPointLimit`] if `max_points`
/// samples do not reach `k_max`.
pub fn root_locus(l: &TransferFunction, opts: &RootLocusOptions) -> Result<RootLocus> {
    positive("max_move", opts.max_move)?;
    at_most("max_points", opts.max_points, MAX_LOCUS_POINTS)?;
    if l.poles().is_empty() {
        return Err(LinearError::DegeneratePolynomial {
            name: "loop denominator",
            reason: "the loop has no poles",
        });
    }
    if l.zeros().len() > l.poles().len() {
        return Err(LinearError::Improper {
            zeros: l.zeros().len(),
            poles: l.poles().len(),
        });
    }
    if l.gain() == 0.0 {
        return Err(LinearError::InvalidParameter {
            name: "loop gain",
            value: l.gain(),
            reason: "must be non-zero (with L = 0 the closed-loop poles are the open-loop poles at every gain)",
        });
    }
    let imaginary_axis = imaginary_axis_crossings(l)?;
    let real_axis = real_axis_break_points(l)?;
    let k_max = match opts.k_max {
        Some(k) => positive("k_max", k)?,
        None => {
            let kc = imaginary_axis
                .iter()
                .chain(real_axis.iter())
                .map(|c| c.gain)
                .fold(0.0, f64::max);
            if kc > 0.0 {
                3.0 * kc
            } else {
                let pmax = l.poles().iter().map(|p| p.norm()).fold(0.0, f64::max);
                let excess = l.poles().len().saturating_sub(l.zeros().len()) as i32;
                let g = l.gain().abs().max(f64::MIN_POSITIVE);
                10.0 * (1.0 + pmax).powi(excess.max(1)) / g
            }
        }
    };
    // Every characteristic polynomial D + K N with K <= k_max must be finite.
    let (num, den) = num_den(l);
    let n_max = num.iter().map(|c| c.abs()).fold(0.0, f64::max);
    if !k_max.is_finite() || !(k_max * n_max).is_finite() {
        return Err(LinearError::InvalidParameter {
            name: "k_max",
            value: k_max,
            reason: "K times the loop numerator overflows f64 (give a smaller k_max)",
        });
    }
    let mut stops: Vec<f64> = imaginary_axis
        .iter()
        .chain(real_axis.iter())
        .map(|c| c.gain)
        .filter(|&k| k < k_max)
        .collect();
    stops.push(k_max);
    stops.sort_by(f64::total_cmp);
    let mut prev = l.poles().to_vec();
    let n_branches = prev.len();
    let mut points = vec![LocusPoint {
        gain: 0.0,
        roots: prev.clone(),
    }];
    let mut k = 0.0;
    let mut h = k_max / 200.0;
    let h_min = k_max * 1e-7;
    let mut matched = Vec::with_capacity(n_branches);
    let mut used = Vec::with_capacity(n_branches);
    let mut stop_i = 0;
    while k < k_max && points.len() < opts.max_points {
        // The stops ascend and end at k_max, where the loop ends: one is always left.
        let Some(&target) = stops.get(stop_i) else {
            break;
        };
        let forced = k + h >= target;
        let k_new = if forced { target } else { k + h };
        let roots = linalg::poly_roots(&char_poly(&num, &den, k_new))?;
        if roots.len() != n_branches {
            // degree drop (proper loop with K = -1/K_L): skip this gain
            k = k_new;
            if forced {
                stop_i += 1;
            }
            continue;
        }
        match_roots(&prev, &roots, &mut matched, &mut used);
        let movement = prev
            .iter()
            .zip(matched.iter())
            .map(|(a, b)| (b - a).norm() / (1.0 + a.norm()))
            .fold(0.0, f64::max);
        if movement > opts.max_move && h > h_min && (k_new - k) > h_min {
            h = (0.5 * (k_new - k)).max(h_min);
            continue;
        }
        if movement < 0.25 * opts.max_move {
            h *= 2.0;
        }
        k = k_new;
        if forced {
            stop_i += 1;
        }
        prev.clone_from(&matched);
        points.push(LocusPoint {
            gain: k,
            roots: matched.clone(),
        });
    }
    if k < k_max {
        return Err(LinearError::LocusPointLimit {
            max_points: opts.max_points,
            gain: k,
            k_max,
        });
    }
    Ok(RootLocus {
        points,
        imaginary_axis,
        real_axis,
    })
}
