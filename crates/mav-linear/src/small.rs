//! Allocation-free dense kernels for small systems (n <= `MAX`): isolation of exactly
//! decoupled states (the permutation step of LAPACK `dgebal`), balancing, reduction to
//! Hessenberg form and the Francis double-shift QR iteration for eigenvalues (EISPACK
//! `balanc`/`elmhes`/`hqr`, as in Press et al., *Numerical Recipes*, 2nd ed., sec. 11.5-11.6),
//! eigenvectors by inverse iteration, and the zero dynamics of a SISO system.
//!
//! ```text
//! eigenvector of lambda (Wilkinson's inverse iteration, as LAPACK `dlaein`):
//!   LU = P (A - lambda I)  (complex, partial pivoting; a pivot below eps ||A||_F is set to
//!   eps ||A||_F), x_0 = (1, ..., 1), x_(k+1) = (A - lambda I)^-1 x_k / max|.|, k = 0, 1;
//!   v = x_2 / |x_2|, rotated so that its largest-modulus entry is real and positive;
//!   accepted if |A v - lambda v| <= 1e-13 n (1 + ||A||_F), else the caller falls back
//!
//! SISO zeros (relative degree r, m = C A^(r-1) B != 0, D = 0):
//!   A_z = A - B (C A^r) / m ;  N = null([C; C A; ...; C A^(r-1)])  (orthonormal, Householder)
//!   N is A_z-invariant and the zeros are eig(N^T A_z N)   ((n - r) x (n - r))
//! with D != 0: zeros = eig(A - B C / D)
//! ```
//! (the residual test of the eigenvector closes the first block: the fallback is faer.)

// Index loops mirror the reference algorithms line by line, which keeps them checkable.
#![allow(clippy::needless_range_loop)]

use crate::linalg::C64;
use nalgebra::ComplexField;

/// Largest state dimension handled here (larger systems go through faer).
pub(crate) const MAX: usize = 12;

/// Row-major n x n matrix in a fixed `N x N` buffer (callers keep `i, j < n <= N`). The
/// buffer size is a type parameter so that small systems (the 4- and 5-state models and
/// their zero dynamics) copy and clear 4 x 4 or 6 x 6 buffers, not 12 x 12 ones.
#[derive(Clone, Copy)]
pub(crate) struct Mat<const N: usize> {
    pub(crate) n: usize,
    a: [[f64; N]; N],
}

impl<const N: usize> Mat<N> {
    pub(crate) fn zeros(n: usize) -> Self {
        debug_assert!(n <= N);
        Self {
            n,
            a: [[0.0; N]; N],
        }
    }
    #[inline(always)]
    pub(crate) fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i][j]
    }
    #[inline(always)]
    pub(crate) fn set(&mut self, i: usize, j: usize, v: f64) {
        self.a[i][j] = v;
    }
    #[inline(always)]
    fn get_mut(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self.a[i][j]
    }
}

fn balance<const N: usize>(m: &mut Mat<N>) {
    const RADIX: f64 = 2.0;
    let n = m.n;
    let sqrdx = RADIX * RADIX;
    let mut done = false;
    let mut sweeps = 0;
    while !done && sweeps < 100 {
        done = true;
        sweeps += 1;
        for i in 0..n {
            let mut r = 0.0;
            let mut c = 0.0;
            for j in 0..n {
                if j != i {
                    c += m.at(j, i).abs();
                    r += m.at(i, j).abs();
                }
            }
            // A sum that overflows cannot be balanced (and `c = inf` never leaves the
            // `c > g` loop below).
            if c != 0.0 && r != 0.0 && c.is_finite() && r.is_finite() {
                let mut g = r / RADIX;
                let mut f = 1.0;
                let s = c + r;
                while c < g {
                    f *= RADIX;
                    c *= sqrdx;
                }
                g = r * RADIX;
                while c > g {
                    f /= RADIX;
                    c /= sqrdx;
                }
                if (c + r) / f < 0.95 * s {
                    done = false;
                    let g = 1.0 / f;
                    for j in 0..n {
                        *m.get_mut(i, j) *= g;
                        *m.get_mut(j, i) *= f;
                    }
                }
            }
        }
    }
}

fn hessenberg<const N: usize>(m: &mut Mat<N>) {
    let n = m.n;
    for k in 1..n.saturating_sub(1) {
        let mut x = 0.0f64;
        let mut piv = k;
        for j in k..n {
            if m.at(j, k - 1).abs() > x.abs() {
                x = m.at(j, k - 1);
                piv = j;
            }
        }
        if piv != k {
            for j in (k - 1)..n {
                let t = m.at(piv, j);
                m.set(piv, j, m.at(k, j));
                m.set(k, j, t);
            }
            for j in 0..n {
                let t = m.at(j, piv);
                m.set(j, piv, m.at(j, k));
                m.set(j, k, t);
            }
        }
        if x != 0.0 {
            for i in (k + 1)..n {
                let mut y = m.at(i, k - 1);
                if y != 0.0 {
                    y /= x;
                    m.set(i, k - 1, y);
                    for j in k..n {
                        let v = m.at(i, j) - y * m.at(k, j);
                        m.set(i, j, v);
                    }
                    for j in 0..n {
                        let v = m.at(j, k) + y * m.at(j, i);
                        m.set(j, k, v);
                    }
                }
            }
        }
    }
    for i in 0..n {
        for j in 0..i.saturating_sub(1) {
            m.set(i, j, 0.0);
        }
    }
}

/// Eigenvalues of an upper Hessenberg matrix (destroyed). Returns `false` if the iteration
/// does not converge in 30 iterations per eigenvalue.
fn hqr<const N: usize>(m: &mut Mat<N>, wr: &mut [f64], wi: &mut [f64]) -> bool {
    let n = m.n;
    let mut anorm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            anorm += m.at(i, j).abs();
        }
    }
    // 1-based indices below, as in the reference algorithm: a(i, j) = m[i - 1][j - 1]
    let a = |m: &Mat<N>, i: usize, j: usize| m.at(i - 1, j - 1);
    let mut nn = n;
    let mut t = 0.0;
    let (mut p, mut q, mut r): (f64, f64, f64);
    let (mut x, mut y, mut z, mut w): (f64, f64, f64, f64);
    while nn >= 1 {
        let mut its = 0;
        loop {
            let mut l = nn;
            while l >= 2 {
                let mut s = a(m, l - 1, l - 1).abs() + a(m, l, l).abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a(m, l, l - 1).abs() + s == s {
                    m.set(l - 1, l - 2, 0.0);
                    break;
                }
                l -= 1;
            }
            x = a(m, nn, nn);
            if l == nn {
                wr[nn - 1] = x + t;
                wi[nn - 1] = 0.0;
                nn -= 1;
            } else {
                y = a(m, nn - 1, nn - 1);
                w = a(m, nn, nn - 1) * a(m, nn - 1, nn);
                if l == nn - 1 {
                    p = 0.5 * (y - x);
                    q = p * p + w;
                    z = q.abs().sqrt();
                    x += t;
                    if q >= 0.0 {
                        z = p + z.copysign(p);
                        wr[nn - 2] = x + z;
                        wr[nn - 1] = if z != 0.0 { x - w / z } else { x + z };
                        wi[nn - 2] = 0.0;
                        wi[nn - 1] = 0.0;
                    } else {
                        wr[nn - 2] = x + p;
                        wr[nn - 1] = x + p;
                        wi[nn - 2] = -z;
                        wi[nn - 1] = z;
                    }
                    nn = nn.saturating_sub(2);
                } else {
                    if its == 30 {
                        return false;
                    }
                    if its == 10 || its == 20 {
                        t += x;
                        for i in 1..=nn {
                            *m.get_mut(i - 1, i - 1) -= x;
                        }
                        let s = a(m, nn, nn - 1).abs() + a(m, nn - 1, nn - 2).abs();
                        x = 0.75 * s;
                        y = x;
                        w = -0.4375 * s * s;
                    }
                    its += 1;
                    let mut mm = nn - 2;
                    loop {
                        z = a(m, mm, mm);
                        r = x - z;
                        let s = y - z;
                        p = (r * s - w) / a(m, mm + 1, mm) + a(m, mm, mm + 1);
                        q = a(m, mm + 1, mm + 1) - z - r - s;
                        r = a(m, mm + 2, mm + 1);
                        let s = p.abs() + q.abs() + r.abs();
                        p /= s;
                        q /= s;
                        r /= s;
                        if mm == l {
                            break;
                        }
                        let u = a(m, mm, mm - 1).abs() * (q.abs() + r.abs());
                        let v = p.abs()
                            * (a(m, mm - 1, mm - 1).abs() + z.abs() + a(m, mm + 1, mm + 1).abs());
                        if u + v == v {
                            break;
                        }
                        mm -= 1;
                    }
                    for i in (mm + 2)..=nn {
                        m.set(i - 1, i - 3, 0.0);
                        if i != mm + 2 {
                            m.set(i - 1, i - 4, 0.0);
                        }
                    }
                    let mut k = mm;
                    while k < nn {
                        if k != mm {
                            p = a(m, k, k - 1);
                            q = a(m, k + 1, k - 1);
                            r = 0.0;
                            if k != nn - 1 {
                                r = a(m, k + 2, k - 1);
                            }
                            x = p.abs() + q.abs() + r.abs();
                            if x != 0.0 {
                                p /= x;
                                q /= x;
                                r /= x;
                            }
                        }
                        let s = (p * p + q * q + r * r).sqrt().copysign(p);
                        if s != 0.0 {
                            if k == mm {
                                if l != mm {
                                    let v = -a(m, k, k - 1);
                                    m.set(k - 1, k - 2, v);
                                }
                            } else {
                                m.set(k - 1, k - 2, -s * x);
                            }
                            p += s;
                            x = p / s;
                            y = q / s;
                            z = r / s;
                            q /= p;
                            r /= p;
                            // Row and column updates as in the reference algorithm
                            // (`for j in k..=nn` on rows k..k+2, `for i in l..=mmin` on
                            // columns k..k+2, 1-based), over slices so that the index
                            // checks happen once per loop, not per element.
                            let mmin = if nn < k + 3 { nn } else { k + 3 };
                            let (head, tail) = m.a.split_at_mut(k);
                            let r0 = &mut head[k - 1][k - 1..nn];
                            let (mid, low) = tail.split_at_mut(1);
                            let r1 = &mut mid[0][k - 1..nn];
                            if k != nn - 1 {
                                let r2 = &mut low[0][k - 1..nn];
                                for ((a0, a1), a2) in
                                    r0.iter_mut().zip(r1.iter_mut()).zip(r2.iter_mut())
                                {
                                    let mut pp = *a0 + q * *a1;
                                    pp += r * *a2;
                                    *a2 -= pp * z;
                                    *a1 -= pp * y;
                                    *a0 -= pp * x;
                                }
                                for row in m.a[l - 1..mmin].iter_mut() {
                                    let c = &mut row[k - 1..k + 2];
                                    let mut pp = x * c[0] + y * c[1];
                                    pp += z * c[2];
                                    c[2] -= pp * r;
                                    c[1] -= pp * q;
                                    c[0] -= pp;
                                }
                            } else {
                                for (a0, a1) in r0.iter_mut().zip(r1.iter_mut()) {
                                    let pp = *a0 + q * *a1;
                                    *a1 -= pp * y;
                                    *a0 -= pp * x;
                                }
                                for row in m.a[l - 1..mmin].iter_mut() {
                                    let c = &mut row[k - 1..k + 1];
                                    let pp = x * c[0] + y * c[1];
                                    c[1] -= pp * q;
                                    c[0] -= pp;
                                }
                            }
                        }
                        k += 1;
                    }
                }
            }
            if nn < 2 || l >= nn.saturating_sub(1) {
                break;
            }
        }
    }
    true
}

/// Eigenvalues of a general small matrix (consumed), written into `out[..n]`.
pub(crate) fn eigenvalues<const N: usize>(w: Mat<N>, out: &mut [C64]) -> bool {
    if w.n >= 3 && has_isolated(&w) {
        return eigenvalues_isolated(w, out);
    }
    eigenvalues_dense(w, out)
}

/// Whether a row or a column is exactly zero off the diagonal.
fn has_isolated<const N: usize>(w: &Mat<N>) -> bool {
    let n = w.n;
    (0..n).any(|j| {
        (0..n).all(|i| i == j || w.a[i][j] == 0.0)
            || w.a[j][..n]
                .iter()
                .enumerate()
                .all(|(k, x)| k == j || *x == 0.0)
    })
}

/// Isolation (the permutation step of LAPACK `dgebal`): a state whose row or column is
/// exactly zero off the diagonal, among the states left, makes the matrix block triangular
/// under a permutation; its diagonal entry is an eigenvalue, exactly, and the others are
/// those of the matrix without that row and column (e.g. the heading of the lateral model:
/// psi enters no derivative). Repeated until no state is isolated, then the dense kernel.
#[inline(never)]
fn eigenvalues_isolated<const N: usize>(w: Mat<N>, out: &mut [C64]) -> bool {
    let n = w.n;
    let mut keep = [0usize; N];
    for (i, k) in keep.iter_mut().enumerate().take(n) {
        *k = i;
    }
    let mut m = n;
    let mut p = 0;
    while p < m {
        let j = keep[p];
        let column = (0..m).all(|q| q == p || w.at(keep[q], j) == 0.0);
        if column || (0..m).all(|q| q == p || w.at(j, keep[q]) == 0.0) {
            out[m - 1] = C64::new(w.at(j, j), 0.0);
            keep.copy_within(p + 1..m, p);
            m -= 1;
            p = 0;
        } else {
            p += 1;
        }
    }
    let mut sub = Mat::<N>::zeros(m);
    for (i, &ki) in keep[..m].iter().enumerate() {
        for (k, &kk) in keep[..m].iter().enumerate() {
            sub.set(i, k, w.at(ki, kk));
        }
    }
    eigenvalues_dense(sub, &mut out[..m])
}

/// Eigenvalues of a matrix without isolated states (or of size <= 2).
fn eigenvalues_dense<const N: usize>(mut w: Mat<N>, out: &mut [C64]) -> bool {
    let n = w.n;
    // 1x1 and 2x2 in closed form (the zero dynamics of most SISO pairs are this small):
    // lambda = m +- sqrt(h^2 + b c), m = (a + d)/2, h = (a - d)/2, with the real pair
    // computed as m + s and det / (m + s) to avoid cancellation.
    if n == 1 {
        out[0] = C64::new(w.at(0, 0), 0.0);
        return true;
    }
    if n == 2 {
        let (a, b, c, d) = (w.at(0, 0), w.at(0, 1), w.at(1, 0), w.at(1, 1));
        let (m, h) = (0.5 * (a + d), 0.5 * (a - d));
        let disc = h * h + b * c;
        if !disc.is_finite() {
            return false;
        }
        if disc >= 0.0 {
            let big = m + disc.sqrt().copysign(m);
            let det = a * d - b * c;
            let small = if big != 0.0 {
                det / big
            } else {
                m - disc.sqrt()
            };
            out[0] = C64::new(big, 0.0);
            out[1] = C64::new(small, 0.0);
        } else {
            let im = (-disc).sqrt();
            out[0] = C64::new(m, im);
            out[1] = C64::new(m, -im);
        }
        return true;
    }
    balance(&mut w);
    hessenberg(&mut w);
    let mut wr = [0.0; N];
    let mut wi = [0.0; N];
    if !hqr(&mut w, &mut wr[..n], &mut wi[..n]) {
        return false;
    }
    for k in 0..n {
        out[k] = C64::new(wr[k], wi[k]);
    }
    true
}

/// Unit right eigenvector of `a` for its eigenvalue `lambda` (module docs) into `out[..n]`,
/// in real arithmetic for a real `lambda` (a real vector) and complex otherwise.
/// Returns `false` if the residual test fails (the caller then uses faer).
pub(crate) fn eigenvector<const N: usize>(a: &Mat<N>, lambda: C64, out: &mut [C64]) -> bool {
    if lambda.im == 0.0 {
        let mut v = [0.0; N];
        let ok = inverse_iteration(a, lambda.re, &mut v);
        for (o, x) in out.iter_mut().zip(v.iter()) {
            *o = C64::new(*x, 0.0);
        }
        ok
    } else {
        inverse_iteration(a, lambda, out)
    }
}

/// Inverse iteration (module docs) in the field `T` (`f64` or `C64`).
fn inverse_iteration<T, const N: usize>(a: &Mat<N>, lambda: T, out: &mut [T]) -> bool
where
    T: ComplexField<RealField = f64> + Copy,
{
    let n = a.n;
    if n == 0 {
        return true;
    }
    let zero = T::zero();
    let mut norm2 = 0.0;
    let mut m = [[zero; N]; N];
    for i in 0..n {
        for j in 0..n {
            let v = a.at(i, j);
            norm2 += v * v;
            m[i][j] = T::from_real(v);
        }
        m[i][i] -= lambda;
    }
    let norm = norm2.sqrt();
    let tiny = f64::EPSILON * norm.max(f64::MIN_POSITIVE);
    // LU with partial pivoting (row swaps applied to the whole rows, recorded in piv)
    let mut piv = [0usize; N];
    for k in 0..n {
        let mut p = k;
        for i in (k + 1)..n {
            if m[i][k].norm1() > m[p][k].norm1() {
                p = i;
            }
        }
        piv[k] = p;
        if p != k {
            m.swap(p, k);
        }
        if m[k][k].norm1() < tiny {
            m[k][k] = T::from_real(tiny);
        }
        let inv = T::one() / m[k][k];
        for i in (k + 1)..n {
            let f = m[i][k] * inv;
            m[i][k] = f;
            if f != zero {
                for j in (k + 1)..n {
                    let u = m[k][j];
                    m[i][j] -= f * u;
                }
            }
        }
    }
    let mut x = [T::one(); N];
    for _ in 0..2 {
        for k in 0..n {
            x.swap(k, piv[k]);
        }
        for i in 1..n {
            let mut s = x[i];
            for j in 0..i {
                s -= m[i][j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for j in (i + 1)..n {
                s -= m[i][j] * x[j];
            }
            x[i] = s / m[i][i];
        }
        let big = x[..n].iter().map(|z| z.norm1()).fold(0.0, f64::max);
        if !(big.is_finite() && big > 0.0) {
            return false;
        }
        let inv = T::from_real(1.0 / big);
        for z in x[..n].iter_mut() {
            *z *= inv;
        }
    }
    // unit 2-norm, largest-modulus entry real and positive
    let mut k_max = 0;
    let mut sum = 0.0;
    for k in 0..n {
        let s = x[k].modulus_squared();
        sum += s;
        if s > x[k_max].modulus_squared() {
            k_max = k;
        }
    }
    let top = x[k_max];
    let scale = top.conjugate() * T::from_real(1.0 / (top.modulus() * sum.sqrt()));
    for k in 0..n {
        out[k] = x[k] * scale;
    }
    out[k_max] = T::from_real(out[k_max].real());
    // residual |A v - lambda v|
    let mut res2 = 0.0;
    for i in 0..n {
        let mut s = -(lambda * out[i]);
        for j in 0..n {
            s += out[j] * T::from_real(a.at(i, j));
        }
        res2 += s.modulus_squared();
    }
    res2.sqrt() <= 1e-13 * n as f64 * (1.0 + norm)
}

/// Zeros of the SISO system `(A, b, c, d)` with relative degree `r` (`r = 0` iff `d != 0`)
/// and leading Markov parameter `lead` (`d` or `c A^(r-1) b`). Writes `n - r` zeros into
/// `out`; returns `false` if the QR iteration fails.
pub(crate) fn siso_zeros<const N: usize>(
    a: &Mat<N>,
    b: &[f64],
    c: &[f64],
    r: usize,
    lead: f64,
    out: &mut [C64],
) -> bool {
    let n = a.n;
    let nz = n - r;
    if nz == 0 {
        return true;
    }
    // rows R_k = c A^k, k = 0..=r (r < n <= N)
    let mut rows = [[0.0; N]; N];
    rows[0][..n].copy_from_slice(&c[..n]);
    for k in 1..=r {
        for j in 0..n {
            let mut s = 0.0;
            for i in 0..n {
                s += rows[k - 1][i] * a.at(i, j);
            }
            rows[k][j] = s;
        }
    }
    // A_z = A - b (c A^r) / lead
    let mut az = *a;
    for i in 0..n {
        let f = b[i] / lead;
        if f != 0.0 {
            for j in 0..n {
                *az.get_mut(i, j) -= f * rows[r][j];
            }
        }
    }
    if r == 0 {
        return eigenvalues(az, out);
    }
    // Householder QR of R^T (n x r): Q = H_0 ... H_(r-1); null space = Q[:, r..n]
    let mut q = Mat::<N>::zeros(n);
    for i in 0..n {
        q.set(i, i, 1.0);
    }
    let mut rt = [[0.0; N]; N]; // rt[k] = column k of R^T = row k of R, being reduced
    for k in 0..r {
        rt[k][..n].copy_from_slice(&rows[k][..n]);
    }
    for k in 0..r {
        // Householder vector v on entries k..n of column k
        let norm = rt[k][k..n].iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let alpha = -norm.copysign(rt[k][k]);
        let mut v = [0.0; N];
        v[k..n].copy_from_slice(&rt[k][k..n]);
        v[k] -= alpha;
        let vn2: f64 = v[k..n].iter().map(|x| x * x).sum();
        if vn2 == 0.0 {
            continue;
        }
        // apply H = I - 2 v v^T / (v^T v) to the remaining columns of R^T
        for col in rt.iter_mut().take(r).skip(k) {
            let d: f64 = (k..n).map(|i| v[i] * col[i]).sum::<f64>() * 2.0 / vn2;
            for i in k..n {
                col[i] -= d * v[i];
            }
        }
        // Q <- Q H
        for i in 0..n {
            let d: f64 = (k..n).map(|j| q.at(i, j) * v[j]).sum::<f64>() * 2.0 / vn2;
            for j in k..n {
                *q.get_mut(i, j) -= d * v[j];
            }
        }
    }
    // Z = N^T A_z N with N = Q[:, r..n]
    let mut t = [[0.0; N]; N]; // t = A_z N (n x nz)
    for i in 0..n {
        for jj in 0..nz {
            let mut s = 0.0;
            for k in 0..n {
                s += az.at(i, k) * q.at(k, r + jj);
            }
            t[i][jj] = s;
        }
    }
    let mut zmat = Mat::<N>::zeros(nz);
    for ii in 0..nz {
        for jj in 0..nz {
            let mut s = 0.0;
            for k in 0..n {
                s += q.at(k, r + ii) * t[k][jj];
            }
            zmat.set(ii, jj, s);
        }
    }
    eigenvalues(zmat, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    use crate::test_rng::lcg;

    /// The kernels give the same numbers in every buffer size that holds the matrix (the
    /// arithmetic does not depend on `N`).
    #[test]
    fn analytic_buffer_size_does_not_change_results() {
        fn run<const N: usize>(src: &[[f64; MAX]; MAX], n: usize) -> (Vec<C64>, Vec<C64>) {
            let mut m = Mat::<N>::zeros(n);
            for i in 0..n {
                for j in 0..n {
                    m.set(i, j, src[i][j]);
                }
            }
            let mut ev = vec![C64::new(0.0, 0.0); n];
            assert!(eigenvalues(m, &mut ev));
            let b: [f64; N] = core::array::from_fn(|i| if i < n { src[i][0] + 0.5 } else { 0.0 });
            let c: [f64; N] = core::array::from_fn(|i| if i < n { src[0][i] } else { 0.0 });
            let lead: f64 = (0..n).map(|i| c[i] * b[i]).sum();
            let mut z = vec![C64::new(0.0, 0.0); n - 1];
            assert!(siso_zeros(&m, &b, &c, 1, lead, &mut z));
            (ev, z)
        }
        let mut seed = 11u64;
        for n in 2..=4 {
            let mut src = [[0.0; MAX]; MAX];
            for row in src.iter_mut().take(n) {
                for v in row.iter_mut().take(n) {
                    *v = lcg(&mut seed);
                }
            }
            let big = run::<MAX>(&src, n);
            assert_eq!(run::<4>(&src, n), big, "n {n}");
            assert_eq!(run::<6>(&src, n), big, "n {n}");
        }
    }

    /// Isolated states (a row or a column zero off the diagonal, the lateral model's psi)
    /// are split off exactly: the eigenvalues are faer's, and an isolated diagonal entry
    /// comes back bit for bit; the dense kernel on the whole matrix agrees to rounding.
    #[test]
    fn analytic_isolated_states_split_off_exactly() {
        let mut seed = 21u64;
        for n in 3..=MAX {
            for t in 0..8 {
                let mut m = Mat::<MAX>::zeros(n);
                for i in 0..n {
                    for j in 0..n {
                        m.set(i, j, lcg(&mut seed));
                    }
                }
                // zero the off-diagonal column j0 and (for odd t) the row j1
                let (j0, j1) = (t % n, (3 * t + 1) % n);
                for i in 0..n {
                    if i != j0 {
                        m.set(i, j0, 0.0);
                    }
                    if t % 2 == 1 && i != j1 {
                        m.set(j1, i, 0.0);
                    }
                }
                assert!(has_isolated(&m));
                let mut ours = vec![C64::new(0.0, 0.0); n];
                assert!(eigenvalues(m, &mut ours));
                assert!(ours.contains(&C64::new(m.at(j0, j0), 0.0)), "n {n}, t {t}");
                let mut dense = vec![C64::new(0.0, 0.0); n];
                assert!(eigenvalues_dense(m, &mut dense));
                let d = DMatrix::from_fn(n, n, |i, j| m.at(i, j));
                let theirs = crate::linalg::eigenvalues(&d).unwrap();
                let big = theirs.iter().map(|z| z.norm()).fold(1.0, f64::max);
                for z in theirs.iter().chain(dense.iter()) {
                    let best = ours
                        .iter()
                        .map(|w| (w - z).norm())
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        best <= 1e-9 * big,
                        "n {n}, t {t}: {z} missing, nearest {best:e}"
                    );
                }
            }
        }
    }

    /// The QR kernel and faer agree on random matrices of every size (two implementations).
    #[test]
    fn prop_kernel_matches_faer() {
        let mut seed = 7u64;
        for n in 1..=MAX {
            for _ in 0..5 {
                let mut m = Mat::<MAX>::zeros(n);
                let scale = 10f64.powf(3.0 * lcg(&mut seed));
                for i in 0..n {
                    for j in 0..n {
                        m.set(i, j, lcg(&mut seed) * if i == 0 { scale } else { 1.0 });
                    }
                }
                let mut ours = vec![C64::new(0.0, 0.0); n];
                assert!(eigenvalues(m, &mut ours));
                let d = DMatrix::from_fn(n, n, |i, j| m.at(i, j));
                let theirs = crate::linalg::eigenvalues(&d).unwrap();
                let big = theirs.iter().map(|z| z.norm()).fold(0.0, f64::max);
                for z in &theirs {
                    let best = ours
                        .iter()
                        .map(|w| (w - z).norm())
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        best <= 1e-9 * (1.0 + big),
                        "n {n}: {z} missing, nearest {best:e}"
                    );
                }
            }
        }
    }
}
