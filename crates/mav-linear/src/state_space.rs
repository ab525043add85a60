//! Continuous-time linear state-space systems with named states, inputs and outputs.
//!
//! ```text
//! x' = A x + B u        A: n x n, B: n x m
//! y  = C x + D u        C: p x n, D: p x m
//! ```

use crate::error::{LinearError, Result};
use crate::linalg::{self, C64};
use crate::small;
use crate::tf::TransferFunction;
use nalgebra::DMatrix;

/// A validated continuous-time state-space model `(A, B, C, D)` with labels.
///
/// Construction checks every dimension and that every entry is finite.
///
/// ```
/// use mav_linear::StateSpace;
/// use nalgebra::DMatrix;
/// let m = |v| DMatrix::from_element(1, 1, v);
/// let sys = StateSpace::new(m(-1.0), m(1.0), m(1.0), m(0.0))?;
/// assert_eq!(sys.poles()?[0].re, -1.0);
/// # Ok::<(), mav_linear::LinearError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    states: Vec<String>,
    inputs: Vec<String>,
    outputs: Vec<String>,
}

/// Eigenvalues and unit-norm right eigenvectors (columns) of `A`, sorted by the crate rule
/// (ascending modulus, then ascending real part, then positive imaginary part first). An
/// eigenvector is defined up to a complex factor of modulus 1: see [`StateSpace::eigen`] for
/// the one chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigen {
    /// Eigenvalues.
    pub values: Vec<C64>,
    /// Eigenvectors, column `i` belongs to `values(i)`.
    pub vectors: DMatrix<C64>,
}

pub(crate) fn check(name: &'static str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<()> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(LinearError::DimensionMismatch {
            name,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: rows,
            expected_cols: cols,
        });
    }
    if m.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    for j in 0..cols {
        for i in 0..rows {
            let v = m[(i, j)];
            if !v.is_finite() {
                return Err(LinearError::NonFinite {
                    name,
                    row: i,
                    col: j,
                    value: v,
                });
            }
        }
    }
    Ok(())
}

/// Dimensions and finiteness of `(A, B, C, D)`, in that order.
fn check_matrices(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
) -> Result<()> {
    let n = a.nrows();
    check("A", a, n, n)?;
    let m = b.ncols();
    check("B", b, n, m)?;
    let p = c.nrows();
    check("C", c, p, n)?;
    check("D", d, p, m)
}

/// One label per state, input and output (`expected` = (n, m, p)).
fn check_label_counts(
    states: usize,
    inputs: usize,
    outputs: usize,
    expected: (usize, usize, usize),
) -> Result<()> {
    for (kind, got, expected) in [
        ("state", states, expected.0),
        ("input", inputs, expected.1),
        ("output", outputs, expected.2),
    ] {
        if got != expected {
            return Err(LinearError::LabelCount {
                kind,
                got,
                expected,
            });
        }
    }
    Ok(())
}

fn default_labels(prefix: &str, n: usize) -> Vec<String> {
    (0..n).map(|i| format!("{prefix}{i}")).collect()
}

impl StateSpace {
    /// Builds a system from its four matrices, with labels `x0.., u0.., y0..`.
    ///
    /// # Errors
    /// [`LinearError::DimensionMismatch`] if `B`, `C` or `D` do not fit `A` (square, n x n),
    /// [`LinearError::NonFinite`] for a NaN or infinite entry (with its position).
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> Result<Self> {
        check_matrices(&a, &b, &c, &d)?;
        let (n, m, p) = (a.nrows(), b.ncols(), c.nrows());
        Ok(Self {
            a,
            b,
            c,
            d,
            states: default_labels("x", n),
            inputs: default_labels("u", m),
            outputs: default_labels("y", p),
        })
    }

    /// [`StateSpace::new`] followed by [`StateSpace::with_labels`], without building the
    /// default labels first (the same checks, in the same order).
    pub(crate) fn labelled(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        states: &[&str],
        inputs: &[&str],
        outputs: &[&str],
    ) -> Result<Self> {
        check_matrices(&a, &b, &c, &d)?;
        check_label_counts(
            states.len(),
            inputs.len(),
            outputs.len(),
            (a.nrows(), b.ncols(), c.nrows()),
        )?;
        let own = |l: &[&str]| l.iter().map(|s| (*s).to_owned()).collect();
        Ok(Self {
            a,
            b,
            c,
            d,
            states: own(states),
            inputs: own(inputs),
            outputs: own(outputs),
        })
    }

    /// Replaces the labels.
    ///
    /// # Errors
    /// [`LinearError::LabelCount`] if a list does not have one label per state/input/output.
    pub fn with_labels(
        mut self,
        states: &[&str],
        inputs: &[&str],
        outputs: &[&str],
    ) -> Result<Self> {
        check_label_counts(
            states.len(),
            inputs.len(),
            outputs.len(),
            (self.n_states(), self.n_inputs(), self.n_outputs()),
        )?;
        self.states = states.iter().map(|s| (*s).to_owned()).collect();
        self.inputs = inputs.iter().map(|s| (*s).to_owned()).collect();
        self.outputs = outputs.iter().map(|s| (*s).to_owned()).collect();
        Ok(self)
    }

    /// `A` (n x n).
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// `B` (n x m).
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    /// `C` (p x n).
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    /// `D` (p x m).
    pub fn d(&self) -> &DMatrix<f64> {
        &self.d
    }
    /// Number of states n.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs m.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs p.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }
    /// State labels.
    pub fn states(&self) -> &[String] {
        &self.states
    }
    /// Input labels.
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }
    /// Output labels.
    pub fn outputs(&self) -> &[String] {
        &self.outputs
    }

    fn find(kind: &'static str, labels: &[String], label: &str) -> Result<usize> {
        labels
            .iter()
            .position(|l| l == label)
            .ok_or_else(|| LinearError::UnknownLabel {
                kind,
                label: label.to_owned(),
            })
    }
    /// Index of a state label.
    ///
    /// # Errors
    /// [`LinearError::UnknownLabel`].
    pub fn state_index(&self, label: &str) -> Result<usize> {
        Self::find("state", &self.states, label)
    }
    /// Index of an input label.
    ///
    /// # Errors
    /// [`LinearError::UnknownLabel`].
    pub fn input_index(&self, label: &str) -> Result<usize> {
        Self::find("input", &self.inputs, label)
    }
    /// Index of an output label.
    ///
    /// # Errors
    /// [`LinearError::UnknownLabel`].
    pub fn output_index(&self, label: &str) -> Result<usize> {
        Self::find("output", &self.outputs, label)
    }

    fn check_io(&self, input: usize, output: usize) -> Result<()> {
        if input >= self.n_inputs() {
            return Err(LinearError::IndexOutOfRange {
                kind: "input",
                index: input,
                count: self.n_inputs(),
            });
        }
        if output >= self.n_outputs() {
            return Err(LinearError::IndexOutOfRange {
                kind: "output",
                index: output,
                count: self.n_outputs(),
            });
        }
        Ok(())
    }

    /// The single-input single-output subsystem from `input` to `output`.
    ///
    /// # Errors
    /// [`LinearError::IndexOutOfRange`].
    pub fn siso(&self, input: usize, output: usize) -> Result<StateSpace> {
        self.check_io(input, output)?;
        Ok(StateSpace {
            a: self.a.clone(),
            b: self.b.columns(input, 1).into_owned(),
            c: self.c.rows(output, 1).into_owned(),
            d: DMatrix::from_element(1, 1, self.d[(output, input)]),
            states: self.states.clone(),
            inputs: vec![self.inputs[input].clone()],
            outputs: vec![self.outputs[output].clone()],
        })
    }

    /// The subsystem on the named states, inputs and outputs (rows and columns of A, B, C,
    /// D picked by label, in the order given). Use it to cut the decoupled longitudinal or
    /// lateral model out of a full linearisation; couplings to the dropped states are lost.
    ///
    /// # Errors
    /// [`LinearError::UnknownLabel`] for a label that does not exist.
    pub fn select(&self, states: &[&str], inputs: &[&str], outputs: &[&str]) -> Result<StateSpace> {
        let si = states
            .iter()
            .map(|l| self.state_index(l))
            .collect::<Result<Vec<_>>>()?;
        let ii = inputs
            .iter()
            .map(|l| self.input_index(l))
            .collect::<Result<Vec<_>>>()?;
        let oi = outputs
            .iter()
            .map(|l| self.output_index(l))
            .collect::<Result<Vec<_>>>()?;
        let a = DMatrix::from_fn(si.len(), si.len(), |i, j| self.a[(si[i], si[j])]);
        let b = DMatrix::from_fn(si.len(), ii.len(), |i, j| self.b[(si[i], ii[j])]);
        let c = DMatrix::from_fn(oi.len(), si.len(), |i, j| self.c[(oi[i], si[j])]);
        let d = DMatrix::from_fn(oi.len(), ii.len(), |i, j| self.d[(oi[i], ii[j])]);
        StateSpace::labelled(a, b, c, d, states, inputs, outputs)
    }

    /// Poles: eigenvalues of `A`, sorted by the crate rule (ascending modulus, then real part,
    /// positive imaginary part first), conjugate pairs made exactly symmetric.
    ///
    /// # Errors
    /// [`LinearError::EigenNotConverged`].
    pub fn poles(&self) -> Result<Vec<C64>> {
        let mut p = self.eigenvalues_unsorted()?;
        linalg::symmetrize(&mut p, 1e-13);
        linalg::sort_roots(&mut p);
        Ok(p)
    }

    /// `A` in a kernel buffer of size `N >= n`.
    fn small_a<const N: usize>(&self) -> small::Mat<N> {
        let n = self.n_states();
        let mut m = small::Mat::<N>::zeros(n);
        for j in 0..n {
            for i in 0..n {
                m.set(i, j, self.a[(i, j)]);
            }
        }
        m
    }

    /// Eigenvalues of `A`: the allocation-free QR kernel for n <= 12 (in a 4 x 4, 6 x 6 or
    /// 12 x 12 buffer), faer otherwise (and as the fallback if the kernel does not converge).
    fn eigenvalues_unsorted(&self) -> Result<Vec<C64>> {
        let n = self.n_states();
        if n <= small::MAX {
            let mut out = vec![C64::new(0.0, 0.0); n];
            let converged = match n {
                0..=4 => small::eigenvalues(self.small_a::<4>(), &mut out),
                5..=6 => small::eigenvalues(self.small_a::<6>(), &mut out),
                _ => small::eigenvalues(self.small_a::<{ small::MAX }>(), &mut out),
            };
            if converged && out.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
                return Ok(out);
            }
        }
        linalg::eigenvalues(&self.a)
    }

    /// The `n - r` zeros of the SISO pair by the kernel (`N >= n`); `false` if it fails.
    fn small_zeros<const N: usize>(
        &self,
        input: usize,
        output: usize,
        r: usize,
        gain: f64,
        out: &mut [C64],
    ) -> bool {
        let n = self.n_states();
        let a = self.small_a::<N>();
        let mut b = [0.0; N];
        let mut c = [0.0; N];
        for i in 0..n {
            b[i] = self.b[(i, input)];
            c[i] = self.c[(output, i)];
        }
        small::siso_zeros(&a, &b, &c, r, gain, out)
    }

    /// Eigenvalues and eigenvectors of `A`, sorted like [`StateSpace::poles`] (conjugate
    /// pairs exactly symmetric, the member with `im > 0` first). Unit 2-norm eigenvectors.
    ///
    /// For n <= 12 with distinct eigenvalues (every two more than `1e-8 (1 + ||A||_F)`
    /// apart, a conjugate pair included): the QR kernel's eigenvalues and inverse-iteration
    /// vectors (each rotated so that its largest-modulus entry is real and positive, the
    /// partner of a pair its conjugate, each checked by its residual
    /// `|A v - lambda v| <= 1e-13 n (1 + ||A||_F)`). Otherwise, or if a check fails: faer's
    /// decomposition (vectors normalised to unit 2-norm, phase as faer returns them).
    ///
    /// # Errors
    /// [`LinearError::EigenNotConverged`].
    pub fn eigen(&self) -> Result<Eigen> {
        let small = match self.n_states() {
            0 => None,
            1..=4 => self.small_eigen::<4>(),
            5..=6 => self.small_eigen::<6>(),
            7..=small::MAX => self.small_eigen::<{ small::MAX }>(),
            _ => None,
        };
        match small {
            Some(e) => Ok(e),
            None => self.faer_eigen(),
        }
    }

    /// [`StateSpace::eigen`] by the kernels (`N >= n`); `None` where faer must do it.
    fn small_eigen<const N: usize>(&self) -> Option<Eigen> {
        let n = self.n_states();
        let a = self.small_a::<N>();
        let mut values = vec![C64::new(0.0, 0.0); n];
        if !small::eigenvalues(a, &mut values)
            || values
                .iter()
                .any(|z| !z.re.is_finite() || !z.im.is_finite())
        {
            return None;
        }
        linalg::symmetrize(&mut values, 1e-13);
        linalg::sort_roots(&mut values);
        let gap = 1e-8 * (1.0 + self.a.norm());
        for i in 0..n {
            for j in (i + 1)..n {
                if linalg::modulus(values[i] - values[j]) <= gap {
                    return None;
                }
            }
        }
        let mut vectors = DMatrix::<C64>::zeros(n, n);
        let mut v = [C64::new(0.0, 0.0); N];
        for k in 0..n {
            let lambda = values[k];
            if k > 0 && lambda.im < 0.0 && values[k - 1] == lambda.conj() {
                for i in 0..n {
                    vectors[(i, k)] = vectors[(i, k - 1)].conj();
                }
                continue;
            }
            if !small::eigenvector(&a, lambda, &mut v) {
                return None;
            }
            for i in 0..n {
                vectors[(i, k)] = v[i];
            }
        }
        Some(Eigen { values, vectors })
    }

    /// [`StateSpace::eigen`] by faer.
    fn faer_eigen(&self) -> Result<Eigen> {
        let (vals, vecs) = linalg::eigen(&self.a)?;
        let mut idx: Vec<usize> = (0..vals.len()).collect();
        let mut keyed: Vec<C64> = vals.clone();
        linalg::symmetrize(&mut keyed, 1e-13);
        idx.sort_by(|&i, &j| {
            let (a, b) = (keyed[i], keyed[j]);
            a.norm()
                .total_cmp(&b.norm())
                .then(a.re.total_cmp(&b.re))
                .then(b.im.total_cmp(&a.im))
        });
        let values = idx.iter().map(|&i| keyed[i]).collect();
        let vectors = DMatrix::from_fn(vecs.nrows(), vecs.ncols(), |r, k| vecs[(r, idx[k])]);
        Ok(Eigen { values, vectors })
    }

    /// Markov parameters `C A^k B` (k = 0..n-1) of a SISO pair and the relative degree
    /// (`0` if `D != 0`; `None` if the transfer function is identically zero).
    fn relative_degree(&self, input: usize, output: usize) -> (Option<usize>, f64) {
        let n = self.n_states();
        let d = self.d[(output, input)];
        if d != 0.0 {
            return (Some(0), d);
        }
        let mut stack = [0.0; 2 * small::MAX];
        let mut heap = Vec::new();
        let buf: &mut [f64] = if n <= small::MAX {
            &mut stack[..2 * n]
        } else {
            heap.resize(2 * n, 0.0);
            &mut heap
        };
        let (v, w) = buf.split_at_mut(n);
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = self.b[(i, input)];
        }
        let a_norm = self.a.norm().max(f64::MIN_POSITIVE);
        let cn = self.c.row(output).norm();
        let mut scale = cn * v.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..n {
            let mk: f64 = (0..n).map(|i| self.c[(output, i)] * v[i]).sum();
            // Relative test: C A^k B against |C| |A|^k |B|; exact structural zeros are 0.
            if mk != 0.0 && mk.abs() > 1e-12 * scale {
                return (Some(k + 1), mk);
            }
            for (i, wi) in w.iter_mut().enumerate() {
                *wi = (0..n).map(|j| self.a[(i, j)] * v[j]).sum();
            }
            v.copy_from_slice(w);
            scale *= a_norm;
        }
        (None, 0.0)
    }

    /// Transfer function from `input` to `output` in factored form (gain, zeros, poles).
    ///
    /// ```text
    /// G(s) = C (sI - A)^-1 B + D = K prod(s - z_i) / prod(s - p_i)
    /// poles: eigenvalues of A (faer)
    /// zeros: finite generalised eigenvalues of the Rosenbrock pencil
    ///        (A B; C D) - s (I 0; 0 0)   (QZ, Emami-Naeini & Van Dooren 1982)
    ///        the n - r most finite ones, r = relative degree from the Markov parameters
    /// K:     D if D != 0, otherwise the first non-zero Markov parameter C A^(r-1) B
    /// ```
    /// No pole-zero cancellation is done here (see [`TransferFunction::cancel`]).
    ///
    /// # Errors
    /// [`LinearError::IndexOutOfRange`], [`LinearError::EigenNotConverged`].
    pub fn transfer_function(&self, input: usize, output: usize) -> Result<TransferFunction> {
        self.check_io(input, output)?;
        let poles = self.poles()?;
        self.transfer_function_with_poles(input, output, poles)
    }

    /// Transfer function by labels, see [`StateSpace::transfer_function`].
    ///
    /// # Errors
    /// [`LinearError::UnknownLabel`], [`LinearError::EigenNotConverged`].
    pub fn transfer_function_by_label(
        &self,
        input: &str,
        output: &str,
    ) -> Result<TransferFunction> {
        self.transfer_function(self.input_index(input)?, self.output_index(output)?)
    }

    /// All transfer functions, `(output)(input)`, sharing one eigenvalue computation.
    ///
    /// # Errors
    /// [`LinearError::EigenNotConverged`].
    pub fn transfer_functions(&self) -> Result<Vec<Vec<TransferFunction>>> {
        let poles = self.poles()?;
        (0..self.n_outputs())
            .map(|o| {
                (0..self.n_inputs())
                    .map(|i| self.transfer_function_with_poles(i, o, poles.clone()))
                    .collect()
            })
            .collect()
    }

    /// The transfer function with the (sorted) poles already computed (moved into it).
    fn transfer_function_with_poles(
        &self,
        input: usize,
        output: usize,
        poles: Vec<C64>,
    ) -> Result<TransferFunction> {
        let n = self.n_states();
        let (r, gain) = self.relative_degree(input, output);
        let Some(r) = r else {
            return TransferFunction::new(0.0, Vec::new(), poles);
        };
        let nz = n - r.min(n);
        let mut zeros = Vec::with_capacity(nz);
        if nz > 0 && n <= small::MAX {
            zeros.resize(nz, C64::new(0.0, 0.0));
            let converged = match n {
                0..=4 => self.small_zeros::<4>(input, output, r, gain, &mut zeros),
                5..=6 => self.small_zeros::<6>(input, output, r, gain, &mut zeros),
                _ => self.small_zeros::<{ small::MAX }>(input, output, r, gain, &mut zeros),
            };
            if !converged {
                zeros.clear();
            }
        }
        if nz > 0 && zeros.is_empty() {
            let (l, m) = self.pencil(&[input], &[output]);
            let mut ev = linalg::generalized_eigenvalues(&l, &m)?;
            // most finite first: largest |beta| / (|alpha| + |beta|)
            ev.sort_by(|x, y| {
                let fx = x.1.norm() / (x.0.norm() + x.1.norm());
                let fy = y.1.norm() / (y.0.norm() + y.1.norm());
                fy.total_cmp(&fx)
            });
            zeros.extend(ev.iter().take(nz).map(|(a, b)| a / b));
        }
        linalg::symmetrize(&mut zeros, 1e-10);
        linalg::sort_roots(&mut zeros);
        TransferFunction::new(gain, zeros, poles)
    }

    fn pencil(&self, inputs: &[usize], outputs: &[usize]) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n_states();
        let m = inputs.len();
        let p = outputs.len();
        let mut l = DMatrix::zeros(n + p, n + m);
        let mut e = DMatrix::zeros(n + p, n + m);
        l.view_mut((0, 0), (n, n)).copy_from(&self.a);
        for (k, &i) in inputs.iter().enumerate() {
            l.view_mut((0, n + k), (n, 1)).copy_from(&self.b.column(i));
        }
        for (k, &o) in outputs.iter().enumerate() {
            l.view_mut((n + k, 0), (1, n)).copy_from(&self.c.row(o));
            for (q, &i) in inputs.iter().enumerate() {
                l[(n + k, n + q)] = self.d[(o, i)];
            }
        }
        for i in 0..n {
            e[(i, i)] = 1.0;
        }
        (l, e)
    }

    /// Invariant (transmission) zeros of a square system (as many outputs as inputs): the
    /// finite generalised eigenvalues of the Rosenbrock pencil. For a SISO system the count is
    /// `n - r` (relative degree, as in [`StateSpace::transfer_function`]); for a MIMO system
    /// an eigenvalue counts as finite if `|s| <= 1e8 (1 + ||(A B; C D)||_F)`.
    ///
    /// # Errors
    /// [`LinearError::NotSquare`], [`LinearError::EigenNotConverged`].
    pub fn zeros(&self) -> Result<Vec<C64>> {
        let (m, p) = (self.n_inputs(), self.n_outputs());
        if m != p {
            return Err(LinearError::NotSquare {
                inputs: m,
                outputs: p,
            });
        }
        if m == 1 {
            return Ok(self.transfer_function(0, 0)?.zeros().to_vec());
        }
        let ins: Vec<usize> = (0..m).collect();
        let (l, e) = self.pencil(&ins, &ins);
        let limit = 1e8 * (1.0 + l.norm());
        let ev = linalg::generalized_eigenvalues(&l, &e)?;
        let mut z: Vec<C64> = ev
            .iter()
            .filter(|(a, b)| b.norm() > 0.0 && (a / b).norm() <= limit)
            .map(|(a, b)| a / b)
            .collect();
        linalg::symmetrize(&mut z, 1e-10);
        linalg::sort_roots(&mut z);
        Ok(z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_rng::lcg;

    fn system(a: DMatrix<f64>) -> StateSpace {
        let n = a.nrows();
        StateSpace::new(
            a,
            DMatrix::zeros(n, 1),
            DMatrix::zeros(1, n),
            DMatrix::zeros(1, 1),
        )
        .unwrap()
    }

    /// The kernel decomposition (QR + inverse iteration) and faer's agree on random
    /// matrices of every kernel size: the same eigenvalues (1e-10 relative) and the same
    /// eigenvector directions (|v^H w| = 1 to 1e-8 for unit vectors; two implementations).
    #[test]
    fn prop_kernel_eigen_matches_faer() {
        let mut seed = 5u64;
        let mut kernel_used = 0;
        for n in 1..=small::MAX {
            for _ in 0..6 {
                let scale = 10f64.powf(2.0 * lcg(&mut seed));
                let a = DMatrix::from_fn(n, n, |i, _| {
                    lcg(&mut seed) * if i == 0 { scale } else { 1.0 }
                });
                let sys = system(a.clone());
                let Some(ours) = (match n {
                    1..=4 => sys.small_eigen::<4>(),
                    5..=6 => sys.small_eigen::<6>(),
                    _ => sys.small_eigen::<{ small::MAX }>(),
                }) else {
                    continue;
                };
                kernel_used += 1;
                assert_eq!(sys.eigen().unwrap(), ours);
                let theirs = sys.faer_eigen().unwrap();
                let big = theirs.values.iter().map(|z| z.norm()).fold(1.0, f64::max);
                for k in 0..n {
                    let (l1, l2) = (ours.values[k], theirs.values[k]);
                    assert!((l1 - l2).norm() <= 1e-10 * big, "n {n}: {l1} vs {l2}");
                    let (v, w) = (ours.vectors.column(k), theirs.vectors.column(k));
                    let dot: C64 = v.iter().zip(w.iter()).map(|(x, y)| x.conj() * y).sum();
                    assert!(
                        (dot.norm() - 1.0).abs() <= 1e-8,
                        "n {n}, {l1}: |v^H w| = {}",
                        dot.norm()
                    );
                    assert!((v.norm() - 1.0).abs() <= 1e-14);
                }
            }
        }
        assert!(kernel_used >= 60, "kernel used {kernel_used} times of 72");
    }

    /// The thesis's lateral and longitudinal models (distinct eigenvalues, one of them 0)
    /// take the kernel path.
    #[test]
    fn analytic_thesis_models_take_the_kernel_path() {
        use crate::models::{
            LateralOptions, LongitudinalOptions, lateral_model, longitudinal_model,
        };
        use crate::{MuConvention, thesis};
        let r = thesis::reference_condition();
        let lat = lateral_model(&thesis::table_4_3(), &r, LateralOptions::default()).unwrap();
        assert!(lat.small_eigen::<6>().is_some());
        let lon_d = thesis::table_4_2(MuConvention::AsPrinted);
        let lon = longitudinal_model(&lon_d, &r, LongitudinalOptions::default()).unwrap();
        assert!(lon.small_eigen::<4>().is_some());
    }

    /// Repeated eigenvalues go to faer, which returns independent vectors; the kernel alone
    /// would start both from the same vector.
    #[test]
    fn analytic_repeated_eigenvalues_keep_independent_vectors() {
        let a = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-1.0, -1.0, -2.0]));
        let sys = system(a);
        assert!(sys.small_eigen::<4>().is_none());
        let e = sys.eigen().unwrap();
        let v = e.vectors.map(|z| z.re);
        assert!(v.determinant().abs() > 0.5, "{v}");
    }
}
