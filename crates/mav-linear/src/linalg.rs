//! Dense eigen problems through faer. faer types stay inside this module.

use crate::error::{LinearError, Result};
use faer::Mat;
use nalgebra::{Complex, DMatrix};

/// `Complex<f64>` as used in the public API (nalgebra's re-export of `num_complex`).
pub type C64 = Complex<f64>;

fn to_faer(a: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

fn c(z: faer::c64) -> C64 {
    C64::new(z.re, z.im)
}

/// Eigenvalues of a square real matrix (unsorted).
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<C64>> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let m = to_faer(a);
    let s = m
        .eigenvalues()
        .map_err(|_| LinearError::EigenNotConverged { n })?;
    if s.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
        return Err(LinearError::EigenNotConverged { n });
    }
    Ok(s.into_iter().map(c).collect())
}

/// Eigenvalues and right eigenvectors (columns, unit 2-norm) of a square real matrix.
pub(crate) fn eigen(a: &DMatrix<f64>) -> Result<(Vec<C64>, DMatrix<C64>)> {
    let n = a.nrows();
    if n == 0 {
        return Ok((Vec::new(), DMatrix::zeros(0, 0)));
    }
    let m = to_faer(a);
    let e = m
        .eigen()
        .map_err(|_| LinearError::EigenNotConverged { n })?;
    let s = e.S();
    let u = e.U();
    let values: Vec<C64> = (0..n).map(|i| c(s[i])).collect();
    let mut vectors = DMatrix::from_fn(n, n, |i, j| c(u[(i, j)]));
    for mut col in vectors.column_iter_mut() {
        let norm = col.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if norm > 0.0 {
            col.iter_mut().for_each(|z| *z /= norm);
        }
    }
    let finite = |z: &C64| z.re.is_finite() && z.im.is_finite();
    if !values.iter().all(finite) || !vectors.iter().all(finite) {
        return Err(LinearError::EigenNotConverged { n });
    }
    Ok((values, vectors))
}

/// Generalised eigenvalues `(alpha, beta)` of the pencil `A - s E`: `s = alpha / beta`.
///
/// faer's `generalized_eigen` (QZ, then the right eigenvectors) step by step, with a larger
/// workspace: in faer 0.24 the eigenvector step outgrows the workspace `gevd_scratch` asks
/// for and panics on a complex pair or a 1 x 1 pencil. Same algorithm, same results.
pub(crate) fn generalized_eigenvalues(
    a: &DMatrix<f64>,
    e: &DMatrix<f64>,
) -> Result<Vec<(C64, C64)>> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::{evd::ComputeEigenvectors, gevd, temp_mat_scratch};
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let mut ma = to_faer(a);
    let mut me = to_faer(e);
    let mut u = Mat::<f64>::zeros(n, n);
    let zeros = || faer::diag::Diag::<f64>::zeros(n);
    let (mut re, mut im, mut beta) = (zeros(), zeros(), zeros());
    let par = faer::get_global_parallelism();
    let req = gevd::gevd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::Yes,
        par,
        Default::default(),
    )
    // what the eigenvector step takes besides: two column norms, a right-hand side and a
    // product of up to two columns
    .and(temp_mat_scratch::<f64>(n, 1))
    .and(temp_mat_scratch::<f64>(n, 1))
    .and(temp_mat_scratch::<f64>(n, 2))
    .and(temp_mat_scratch::<f64>(n, 2));
    let mut buf = MemBuffer::new(req);
    gevd::gevd_real(
        ma.as_mut(),
        me.as_mut(),
        re.as_mut(),
        im.as_mut(),
        beta.as_mut(),
        None,
        Some(u.as_mut()),
        par,
        MemStack::new(&mut buf),
        Default::default(),
    )
    .map_err(|_| LinearError::EigenNotConverged { n })?;
    let (re, im, beta) = (re.column_vector(), im.column_vector(), beta.column_vector());
    // as faer pairs them: the second member of a complex pair is the conjugate of the first
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    while j < n {
        let b = |k: usize| C64::new(beta[k], 0.0);
        if im[j] == 0.0 || j + 1 == n {
            out.push((C64::new(re[j], im[j]), b(j)));
            j += 1;
        } else {
            out.push((C64::new(re[j], im[j]), b(j)));
            out.push((C64::new(re[j], -im[j]), b(j + 1)));
            j += 2;
        }
    }
    Ok(out)
}

/// Roots of a real polynomial given in descending powers (leading zeros dropped), as the
/// eigenvalues of its companion matrix; a degree above [`crate::MAX_ORDER`] is refused.
pub(crate) fn poly_roots(coeffs: &[f64]) -> Result<Vec<C64>> {
    let first = coeffs.iter().position(|&x| x != 0.0);
    let Some(first) = first else {
        return Err(LinearError::DegeneratePolynomial {
            name: "p",
            reason: "all coefficients are zero",
        });
    };
    let p = &coeffs[first..];
    // trailing zero coefficients are exact roots at the origin (an integrator `s` in a
    // denominator): kept exact rather than left to the eigenvalue iteration (~1e-17 off)
    let at_origin = p.iter().rev().take_while(|&&x| x == 0.0).count();
    if at_origin > 0 {
        crate::error::at_most("polynomial degree", p.len() - 1, crate::MAX_ORDER)?;
        let mut roots = poly_roots(&p[..p.len() - at_origin])?;
        roots.extend(core::iter::repeat_n(C64::new(0.0, 0.0), at_origin));
        return Ok(roots);
    }
    for (i, &x) in p.iter().enumerate() {
        crate::error::finite("polynomial coefficient", x).map_err(|_| LinearError::NonFinite {
            name: "polynomial coefficient",
            row: 0,
            col: i,
            value: x,
        })?;
    }
    let n = p.len() - 1;
    if n == 0 {
        return Ok(Vec::new());
    }
    crate::error::at_most("polynomial degree", n, crate::MAX_ORDER)?;
    let lead = p[0];
    let mut comp = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        comp[(0, j)] = -p[j + 1] / lead;
    }
    if let Some(j) = comp.row(0).iter().position(|v| !v.is_finite()) {
        // a coefficient over a tiny leading one overflows
        return Err(LinearError::NonFinite {
            name: "companion matrix (coefficient / leading coefficient)",
            row: 0,
            col: j,
            value: comp[(0, j)],
        });
    }
    for i in 1..n {
        comp[(i, i - 1)] = 1.0;
    }
    eigenvalues(&comp)
}

/// `|z|`: `sqrt(re^2 + im^2)` where that neither overflows nor underflows, `hypot` otherwise
/// (the same value to rounding, at a fraction of the cost on the hot paths).
#[inline]
pub(crate) fn modulus(z: C64) -> f64 {
    let s = z.re * z.re + z.im * z.im;
    if s.is_finite() && s >= f64::MIN_POSITIVE {
        s.sqrt()
    } else {
        z.norm()
    }
}

/// The crate's order of roots: ascending modulus (`ka`, `kb`), then ascending real part, then
/// the member with positive imaginary part first.
#[inline]
fn root_order(ka: f64, a: C64, kb: f64, b: C64) -> core::cmp::Ordering {
    ka.total_cmp(&kb)
        .then(a.re.total_cmp(&b.re))
        .then(b.im.total_cmp(&a.im))
}

/// Sorts roots by the crate's stated rule: ascending modulus, then ascending real part,
/// then the member with positive imaginary part first. Up to 16 roots: a stable insertion
/// sort on moduli computed once (the order of a stable `sort_by` with the same rule).
pub(crate) fn sort_roots(r: &mut [C64]) {
    const STACK: usize = 16;
    let n = r.len();
    if n > STACK {
        r.sort_by(|a, b| root_order(modulus(*a), *a, modulus(*b), *b));
        return;
    }
    let mut key = [0.0; STACK];
    for (k, z) in key.iter_mut().zip(r.iter()) {
        *k = modulus(*z);
    }
    for i in 1..n {
        let (zi, ki) = (r[i], key[i]);
        let mut j = i;
        while j > 0 && root_order(ki, zi, key[j - 1], r[j - 1]).is_lt() {
            r[j] = r[j - 1];
            key[j] = key[j - 1];
            j -= 1;
        }
        r[j] = zi;
        key[j] = ki;
    }
}

/// Makes a set of roots of a real polynomial exactly conjugate-symmetric: members with
/// `|im| <= tol * (1 + |z|)` become real, the others are paired with their nearest conjugate
/// and the pair is replaced by its mean.
pub(crate) fn symmetrize(r: &mut [C64], tol: f64) {
    let n = r.len();
    let mut stack = [false; 32];
    let mut heap = Vec::new();
    let used: &mut [bool] = if n <= stack.len() {
        &mut stack[..n]
    } else {
        heap.resize(n, false);
        &mut heap
    };
    for i in 0..n {
        if used[i] {
            continue;
        }
        let z = r[i];
        if z.im == 0.0 || z.im.abs() <= tol * (1.0 + modulus(z)) {
            r[i] = C64::new(z.re, 0.0);
            used[i] = true;
            continue;
        }
        used[i] = true;
        // An exact conjugate next to it (as the QR kernels deliver pairs) is the nearest
        // one at distance 0, and its mean is the pair itself.
        if i + 1 < n && !used[i + 1] && r[i + 1] == z.conj() {
            used[i + 1] = true;
            continue;
        }
        let mut best = None;
        let mut best_d = f64::INFINITY;
        for (j, w) in r.iter().enumerate().skip(i + 1) {
            if used[j] || w.im * z.im >= 0.0 {
                continue;
            }
            let d = modulus(w - z.conj());
            if d < best_d {
                best_d = d;
                best = Some(j);
            }
        }
        if let Some(j) = best {
            used[j] = true;
            let re = 0.5 * (z.re + r[j].re);
            let im = 0.5 * (z.im.abs() + r[j].im.abs());
            r[i] = C64::new(re, im * z.im.signum());
            r[j] = C64::new(re, -im * z.im.signum());
        }
    }
}

/// Expands `prod (s - r_i)` into descending real coefficients (imaginary parts dropped).
pub(crate) fn poly_from_roots(roots: &[C64]) -> Vec<f64> {
    let mut p = vec![C64::new(1.0, 0.0)];
    for &r in roots {
        p.push(C64::new(0.0, 0.0));
        for k in (1..p.len()).rev() {
            let prev = p[k - 1];
            p[k] -= r * prev;
        }
    }
    p.into_iter().map(|z| z.re).collect()
}

/// Evaluates a real polynomial (descending powers) at a complex point (Horner).
pub(crate) fn polyval(p: &[f64], s: C64) -> C64 {
    p.iter().fold(C64::new(0.0, 0.0), |acc, &a| acc * s + a)
}

/// Descending-power derivative.
pub(crate) fn polyder(p: &[f64]) -> Vec<f64> {
    let n = p.len();
    if n <= 1 {
        return vec![0.0];
    }
    p[..n - 1]
        .iter()
        .enumerate()
        .map(|(i, &a)| a * (n - 1 - i) as f64)
        .collect()
}

/// Product of two descending-power polynomials.
pub(crate) fn polymul(a: &[f64], b: &[f64]) -> Vec<f64> {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// Difference `a - b` of descending-power polynomials (aligned at the constant term).
pub(crate) fn polysub(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len().max(b.len());
    let mut out = vec![0.0; n];
    for (i, &x) in a.iter().enumerate() {
        out[n - a.len() + i] += x;
    }
    for (i, &y) in b.iter().enumerate() {
        out[n - b.len() + i] -= y;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The insertion sort on precomputed moduli orders like a stable `sort_by` with the
    /// same rule, including ties (equal moduli, equal real parts, conjugate pairs, -0.0).
    #[test]
    fn analytic_sort_roots_equals_stable_sort_by() {
        let mut seed = 3u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 33) % 7) as f64 - 3.0
        };
        for n in 0..=20 {
            for _ in 0..50 {
                let mut r: Vec<C64> = (0..n).map(|_| C64::new(next(), next())).collect();
                if n > 1 {
                    r[n - 1] = C64::new(-0.0, r[0].im);
                }
                let mut want = r.clone();
                want.sort_by(|a, b| {
                    modulus(*a)
                        .total_cmp(&modulus(*b))
                        .then(a.re.total_cmp(&b.re))
                        .then(b.im.total_cmp(&a.im))
                });
                sort_roots(&mut r);
                let bits = |v: &[C64]| -> Vec<(u64, u64)> {
                    v.iter().map(|z| (z.re.to_bits(), z.im.to_bits())).collect()
                };
                assert_eq!(bits(&r), bits(&want), "n {n}");
            }
        }
    }

    /// The adjacent-exact-conjugate shortcut leaves pairs as the general search would, and
    /// near-conjugates are still averaged.
    #[test]
    fn analytic_symmetrize_pairs() {
        let mut r = vec![
            C64::new(-1.0, 2.0),
            C64::new(-1.0, -2.0),
            C64::new(-3.0, 1e-15),
            C64::new(0.5, 1.0),
            C64::new(0.5 + 1e-12, -1.0 - 2e-12),
        ];
        symmetrize(&mut r, 1e-13);
        assert_eq!(r[0], C64::new(-1.0, 2.0));
        assert_eq!(r[1], C64::new(-1.0, -2.0));
        assert_eq!(r[2], C64::new(-3.0, 0.0));
        assert_eq!(r[3], r[4].conj());
        assert!((r[3] - C64::new(0.5, 1.0)).norm() < 2e-12);
    }
}
