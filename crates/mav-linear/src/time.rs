//! Time responses by exact zero-order-hold discretisation.
//!
//! ```text
//! exp([[A, B], [0, 0]] dt) = [[Phi, Gamma], [0, I]]     (Pade 13, scaling and squaring,
//!                                                        Higham 2005)
//! x[k+1] = Phi x[k] + Gamma u[k],  y[k] = C x[k] + D u[k],  t_k = k dt
//! ```
//! For a piecewise-constant input (a step) the samples are exact up to rounding. The impulse
//! response is `y(t_k) = C Phi^k B` (the `D delta(t)` term is not sampled).

use crate::MAX_ORDER;
use crate::error::{LinearError, Result, at_most, positive};
use crate::state_space::{StateSpace, check};
use nalgebra::DMatrix;

/// Matrix exponential by the degree-13 Pade approximant with scaling and squaring
/// (N. J. Higham, SIAM J. Matrix Anal. Appl. 26(4), 2005, Algorithm 2.3 for m = 13).
///
/// The number of squarings `s = ceil(log2(||A||_1 / theta_13))` is at most 1022 for a
/// finite 1-norm and at most `1024 + log2 n` when the 1-norm itself overflows (it is then
/// computed from the largest entry), so the work is bounded for every finite argument.
///
/// # Errors
/// [`LinearError::DimensionMismatch`] for a non-square matrix, [`LinearError::NonFinite`]
/// for a non-finite entry, [`LinearError::ExpmOverflow`] when the exponential is not
/// representable in f64 (an entry reaches an infinity or NaN, e.g. `exp(diag(1e300))`).
pub fn expm(a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LinearError::DimensionMismatch {
            name: "expm argument",
            rows: n,
            cols: a.ncols(),
            expected_rows: n,
            expected_cols: n,
        });
    }
    if let Some((k, v)) = a.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(LinearError::NonFinite {
            name: "expm argument",
            row: k % n.max(1),
            col: k / n.max(1),
            value: *v,
        });
    }
    const B: [f64; 14] = [
        64764752532480000.0,
        32382376266240000.0,
        7771770303897600.0,
        1187353796428800.0,
        129060195264000.0,
        10559470521600.0,
        670442572800.0,
        33522128640.0,
        1323241920.0,
        40840800.0,
        960960.0,
        16380.0,
        182.0,
        1.0,
    ];
    const THETA13: f64 = 5.371920351148152;
    let norm1 = (0..n)
        .map(|j| a.column(j).iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let largest = || a.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let s = if norm1.is_finite() {
        if norm1 > THETA13 {
            (norm1 / THETA13).log2().ceil() as i32
        } else {
            0
        }
    } else {
        // The 1-norm overflows although every entry is finite: log2 of it from the largest
        // entry and the column sums of A / largest (each at most n).
        let big = largest();
        let scaled = (0..n)
            .map(|j| a.column(j).iter().map(|x| x.abs() / big).sum::<f64>())
            .fold(0.0, f64::max);
        (big.log2() + scaled.log2() - THETA13.log2()).ceil() as i32
    };
    // 2^-s in two factors when 2^s itself would overflow (s > 1023 only if the 1-norm
    // overflows).
    let a = if s <= 1023 {
        a * 2f64.powi(-s)
    } else {
        a * 2f64.powi(-(s - 500)) * 2f64.powi(-500)
    };
    let id = DMatrix::<f64>::identity(n, n);
    let a2 = &a * &a;
    let a4 = &a2 * &a2;
    let a6 = &a2 * &a4;
    let u_inner = &a6 * (&a6 * B[13] + &a4 * B[11] + &a2 * B[9])
        + &a6 * B[7]
        + &a4 * B[5]
        + &a2 * B[3]
        + &id * B[1];
    let u = &a * u_inner;
    let v = &a6 * (&a6 * B[12] + &a4 * B[10] + &a2 * B[8])
        + &a6 * B[6]
        + &a4 * B[4]
        + &a2 * B[2]
        + &id * B[0];
    let p = &v + &u;
    let q = &v - &u;
    let lu = q.lu();
    let mut r = lu.solve(&p).ok_or(LinearError::InvalidParameter {
        name: "expm argument norm",
        value: norm1,
        reason: "Pade denominator is singular",
    })?;
    let overflow = |r: &DMatrix<f64>| {
        r.iter()
            .position(|v| !v.is_finite())
            .map(|k| LinearError::ExpmOverflow {
                row: k % n,
                col: k / n,
                largest: largest(),
            })
    };
    if let Some(e) = overflow(&r) {
        return Err(e);
    }
    for _ in 0..s {
        r = &r * &r;
        if let Some(e) = overflow(&r) {
            return Err(e);
        }
    }
    Ok(r)
}

/// A zero-order-hold discretisation of a [`StateSpace`].
#[derive(Debug, Clone, PartialEq)]
pub struct Discrete {
    /// `Phi = exp(A dt)`.
    pub phi: DMatrix<f64>,
    /// `Gamma = int_0^dt exp(A t) dt B`.
    pub gamma: DMatrix<f64>,
    /// `C`.
    pub c: DMatrix<f64>,
    /// `D`.
    pub d: DMatrix<f64>,
    /// Sample time (s).
    pub dt_s: f64,
}

/// Sampled response: `y(output)(k)` at `t(k)`.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeResponse {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Outputs, one vector per output.
    pub y: Vec<Vec<f64>>,
}

impl Discrete {
    /// Exact ZOH discretisation with sample time `dt_s`.
    ///
    /// # Errors
    /// [`LinearError::InvalidParameter`] for `dt_s <= 0`, [`LinearError::NonFinite`],
    /// [`LinearError::TooLarge`] if `n + m` exceeds [`MAX_ORDER`], [`LinearError::ExpmOverflow`]
    /// if `exp(A dt)` is not representable.
    pub fn zoh(sys: &StateSpace, dt_s: f64) -> Result<Self> {
        positive("dt_s", dt_s)?;
        let (n, m) = (sys.n_states(), sys.n_inputs());
        // n and m are dimensions of allocated matrices (A is n x n), so n + m cannot overflow.
        at_most("states + inputs", n + m, MAX_ORDER)?;
        let mut big = DMatrix::zeros(n + m, n + m);
        big.view_mut((0, 0), (n, n)).copy_from(&(sys.a() * dt_s));
        big.view_mut((0, n), (n, m)).copy_from(&(sys.b() * dt_s));
        let e = expm(&big)?;
        Ok(Self {
            phi: e.view((0, 0), (n, n)).into_owned(),
            gamma: e.view((0, n), (n, m)).into_owned(),
            c: sys.c().clone(),
            d: sys.d().clone(),
            dt_s,
        })
    }

    /// Unit-step response of every output to `input`, written into `out(output)(k)`
    /// (`out.len()` outputs, each of the same length = number of samples). `x` is scratch
    /// space of length at least 2 n. Allocates nothing.
    ///
    /// # Errors
    /// [`LinearError::Empty`] for a system without states, [`LinearError::DimensionMismatch`]
    /// for matrices that do not fit each other (the fields are public) or a bad buffer shape,
    /// [`LinearError::NonFinite`] for a non-finite entry, [`LinearError::IndexOutOfRange`]
    /// for a bad input index, [`LinearError::ResponseOverflow`] if the response leaves the
    /// range of f64 (`out` then holds it up to there and non-finite values after).
    pub fn step_into(&self, input: usize, x: &mut [f64], out: &mut [Vec<f64>]) -> Result<()> {
        self.run(input, x, out)?;
        self.check_response("step", out)
    }

    /// Impulse response `C Phi^k B` into `out` (see [`Discrete::step_into`]).
    ///
    /// # Errors
    /// As [`Discrete::step_into`], and [`LinearError::DimensionMismatch`] if `b` (the column
    /// of `B` for the input, the state right after the impulse) does not have n entries.
    pub fn impulse_into(&self, b: &[f64], x: &mut [f64], out: &mut [Vec<f64>]) -> Result<()> {
        self.check_matrices()?;
        let n = self.phi.nrows();
        self.check_buffers(x, out)?;
        if b.len() != n {
            return Err(LinearError::DimensionMismatch {
                name: "b",
                rows: b.len(),
                cols: 1,
                expected_rows: n,
                expected_cols: 1,
            });
        }
        if let Some(i) = b.iter().position(|v| !v.is_finite()) {
            return Err(LinearError::NonFinite {
                name: "b",
                row: i,
                col: 0,
                value: b[i],
            });
        }
        let (cur, next) = x[..2 * n].split_at_mut(n);
        cur.copy_from_slice(b);
        let len = out.first().map_or(0, Vec::len);
        for k in 0..len {
            for (o, row) in out.iter_mut().enumerate() {
                let mut y = 0.0;
                for (j, xj) in cur.iter().enumerate() {
                    y += self.c[(o, j)] * xj;
                }
                if let Some(slot) = row.get_mut(k) {
                    *slot = y;
                }
            }
            for (i, ni) in next.iter_mut().enumerate() {
                let mut s = 0.0;
                for (j, xj) in cur.iter().enumerate() {
                    s += self.phi[(i, j)] * xj;
                }
                *ni = s;
            }
            cur.copy_from_slice(next);
        }
        self.check_response("impulse", out)
    }

    /// The four matrices fit each other (`Phi` n x n with n > 0, `Gamma` n x m, `C` p x n,
    /// `D` p x m) and are finite.
    fn check_matrices(&self) -> Result<()> {
        let n = self.phi.nrows();
        let (m, p) = (self.gamma.ncols(), self.c.nrows());
        if n == 0 {
            return Err(LinearError::Empty {
                states: 0,
                inputs: m,
                outputs: p,
            });
        }
        check("Phi", &self.phi, n, n)?;
        check("Gamma", &self.gamma, n, m)?;
        check("C", &self.c, p, n)?;
        check("D", &self.d, p, m)
    }

    fn check_buffers(&self, x: &[f64], out: &[Vec<f64>]) -> Result<()> {
        // n is the order of the allocated n x n matrix Phi: 2 n does not overflow.
        let n = self.phi.nrows();
        if x.len() < 2 * n {
            return Err(LinearError::DimensionMismatch {
                name: "scratch",
                rows: x.len(),
                cols: 1,
                expected_rows: 2 * n,
                expected_cols: 1,
            });
        }
        if out.len() != self.c.nrows() {
            return Err(LinearError::DimensionMismatch {
                name: "output buffer",
                rows: out.len(),
                cols: 0,
                expected_rows: self.c.nrows(),
                expected_cols: 0,
            });
        }
        let len = out.first().map_or(0, Vec::len);
        if let Some(row) = out.iter().find(|r| r.len() != len) {
            return Err(LinearError::DimensionMismatch {
                name: "output buffer row",
                rows: row.len(),
                cols: 1,
                expected_rows: len,
                expected_cols: 1,
            });
        }
        Ok(())
    }

    /// The first non-finite sample of the response, as an error.
    fn check_response(&self, kind: &'static str, out: &[Vec<f64>]) -> Result<()> {
        for (output, row) in out.iter().enumerate() {
            if let Some(sample) = row.iter().position(|v| !v.is_finite()) {
                return Err(LinearError::ResponseOverflow {
                    kind,
                    output,
                    sample,
                    time_s: sample as f64 * self.dt_s,
                });
            }
        }
        Ok(())
    }

    fn run(&self, input: usize, x: &mut [f64], out: &mut [Vec<f64>]) -> Result<()> {
        self.check_matrices()?;
        let n = self.phi.nrows();
        if input >= self.gamma.ncols() {
            return Err(LinearError::IndexOutOfRange {
                kind: "input",
                index: input,
                count: self.gamma.ncols(),
            });
        }
        self.check_buffers(x, out)?;
        let (cur, next) = x[..2 * n].split_at_mut(n);
        cur.iter_mut().for_each(|v| *v = 0.0);
        // In range: Gamma is n x m and D is p x m (checked), input < m.
        let g = &self.gamma.as_slice()[input * n..(input + 1) * n];
        let phi = self.phi.as_slice(); // column-major
        let p = self.c.nrows();
        let c = self.c.as_slice(); // column-major p x n
        let d = &self.d.as_slice()[input * p..(input + 1) * p]; // column `input` of D
        macro_rules! fixed {
            ($($n:literal),*) => {
                match n {
                    $($n => step_fixed::<$n>(phi, g, c, d, out),)*
                    _ => step_dyn(n, phi, g, c, d, cur, next, out),
                }
            };
        }
        fixed!(1, 2, 3, 4, 5, 6, 7, 8);
        Ok(())
    }
}

/// Step recursion with the state size known at compile time (kept in registers).
fn step_fixed<const N: usize>(phi: &[f64], g: &[f64], c: &[f64], d: &[f64], out: &mut [Vec<f64>]) {
    let mut a = [[0.0; N]; N]; // a[i][j] = Phi(i, j)
    let mut gv = [0.0; N];
    for i in 0..N {
        gv[i] = g[i];
        for j in 0..N {
            a[i][j] = phi[j * N + i];
        }
    }
    let p = d.len();
    let mut x = [0.0; N];
    let len = out.first().map_or(0, Vec::len);
    for k in 0..len {
        for (o, row) in out.iter_mut().enumerate() {
            let mut y = d[o];
            for j in 0..N {
                y += c[j * p + o] * x[j];
            }
            if let Some(slot) = row.get_mut(k) {
                *slot = y;
            }
        }
        let mut nx = [0.0; N];
        for i in 0..N {
            // pairwise sum: shorter dependency chain than a running sum
            let mut terms = [0.0; N];
            for j in 0..N {
                terms[j] = a[i][j] * x[j];
            }
            let mut w = N;
            while w > 1 {
                let h = w / 2;
                for t in 0..h {
                    terms[t] += terms[w - 1 - t];
                }
                w -= h;
            }
            nx[i] = gv[i] + terms[0];
        }
        x = nx;
    }
}

/// Step recursion for any state size.
#[allow(clippy::too_many_arguments)]
fn step_dyn(
    n: usize,
    phi: &[f64],
    g: &[f64],
    c: &[f64],
    d: &[f64],
    cur: &mut [f64],
    next: &mut [f64],
    out: &mut [Vec<f64>],
) {
    let p = d.len();
    let len = out.first().map_or(0, Vec::len);
    for k in 0..len {
        for (o, row) in out.iter_mut().enumerate() {
            let mut y = d[o];
            for (j, xj) in cur.iter().enumerate() {
                y += c[j * p + o] * xj;
            }
            if let Some(slot) = row.get_mut(k) {
                *slot = y;
            }
        }
        next.copy_from_slice(g);
        for (j, col) in phi.chunks_exact(n).enumerate() {
            let xj = cur[j];
            for (ni, a) in next.iter_mut().zip(col) {
                *ni += a * xj;
            }
        }
        cur.copy_from_slice(next);
    }
}

/// The largest number of samples of a time response ([`StateSpace::step`],
/// [`StateSpace::impulse`]): the response holds `(outputs + 1) x n_samples` f64 values, 8 MB
/// per output at the cap.
pub const MAX_SAMPLES: usize = 1_000_000;

fn grid(t_final_s: f64, n_samples: usize) -> Result<(f64, Vec<f64>)> {
    positive("t_final_s", t_final_s)?;
    if n_samples < 2 {
        return Err(LinearError::InvalidParameter {
            name: "n_samples",
            value: n_samples as f64,
            reason: "must be >= 2",
        });
    }
    at_most("n_samples", n_samples, MAX_SAMPLES)?;
    let dt = t_final_s / (n_samples - 1) as f64;
    Ok((dt, (0..n_samples).map(|k| k as f64 * dt).collect()))
}

impl StateSpace {
    fn check_has_states(&self) -> Result<()> {
        if self.n_states() == 0 {
            return Err(LinearError::Empty {
                states: 0,
                inputs: self.n_inputs(),
                outputs: self.n_outputs(),
            });
        }
        Ok(())
    }

    /// Unit-step response of all outputs to `input` on `n_samples` equally spaced times from 0
    /// to `t_final_s` (exact ZOH, zero initial state).
    ///
    /// # Errors
    /// [`LinearError::Empty`] for a system without states (a pure gain `D` has no dynamics
    /// to sample), [`LinearError::InvalidParameter`] for `t_final_s <= 0` or fewer than 2
    /// samples, [`LinearError::TooLarge`] for more than [`MAX_SAMPLES`] samples (or
    /// `n + m` above [`MAX_ORDER`]), [`LinearError::IndexOutOfRange`] for a bad input,
    /// [`LinearError::ExpmOverflow`] / [`LinearError::ResponseOverflow`] when the
    /// discretisation or the response leaves the range of f64.
    pub fn step(&self, input: usize, t_final_s: f64, n_samples: usize) -> Result<TimeResponse> {
        self.check_has_states()?;
        let (dt, t) = grid(t_final_s, n_samples)?;
        let disc = Discrete::zoh(self, dt)?;
        let mut y = vec![vec![0.0; n_samples]; self.n_outputs()];
        let mut x = vec![0.0; 2 * self.n_states()];
        disc.step_into(input, &mut x, &mut y)?;
        Ok(TimeResponse { t, y })
    }

    /// Impulse response `C exp(A t) B[:, input]` of all outputs (see [`StateSpace::step`]).
    ///
    /// # Errors
    /// As [`StateSpace::step`].
    pub fn impulse(&self, input: usize, t_final_s: f64, n_samples: usize) -> Result<TimeResponse> {
        self.check_has_states()?;
        if input >= self.n_inputs() {
            return Err(LinearError::IndexOutOfRange {
                kind: "input",
                index: input,
                count: self.n_inputs(),
            });
        }
        let (dt, t) = grid(t_final_s, n_samples)?;
        let disc = Discrete::zoh(self, dt)?;
        let mut y = vec![vec![0.0; n_samples]; self.n_outputs()];
        let mut x = vec![0.0; 2 * self.n_states()];
        let b: Vec<f64> = self.b().column(input).iter().copied().collect();
        disc.impulse_into(&b, &mut x, &mut y)?;
        Ok(TimeResponse { t, y })
    }
}
