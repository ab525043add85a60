#!/usr/bin/env python3
"""Reference data for mav-linear's `val_python_control_*` tests.

Run once (CI does not need Python):
    pip install control==0.10.2 numpy scipy
    python3 gen_python_control.py > python_control.toml

For every system: poles (`StateSpace.poles`), zeros (`StateSpace.zeros`, square systems;
python-control without Slycot uses scipy's QZ on the Rosenbrock pencil, and we drop infinite
eigenvalues and those with |s| > 1e8 (1 + ||[A B; C D]||_F), the same rule as mav-linear),
and for every input/output pair: `ss2tf` coefficients, SISO zeros and `step_response`
samples on an explicit time grid.

The thesis systems are built here independently from Tables 4.2/4.3 and eqs 4.37/4.38
(thesis: Nguyen H. Q., M.Eng. thesis, NTU 2010), with U_e = V cos(a), W_e = V sin(a),
Theta_e = a, a = 0.1677, V = 15, g = 9.81, Ixz = 0.
"""
import platform
import sys

import control as ct
import numpy as np
import scipy

assert ct.__version__ == "0.10.2", ct.__version__


def fmt(x):
    return repr(float(x))


def arr(v):
    return "[" + ", ".join(fmt(x) for x in v) + "]"


def mat(m):
    m = np.atleast_2d(m)
    return "[" + ", ".join(arr(r) for r in m) + "]"


def finite_zeros(sys):
    a, b, c, d = sys.A, sys.B, sys.C, sys.D
    lnorm = np.linalg.norm(np.block([[a, b], [c, d]]))
    z = np.asarray(sys.zeros(), dtype=complex)
    return np.array([x for x in z if np.isfinite(x) and abs(x) <= 1e8 * (1 + lnorm)])


def relative_degree_zeros(sys):
    """SISO zeros: python-control's zeros, keeping the n - r most finite ones is done in
    Rust; here keep the finite ones with |s| below the same bound."""
    return finite_zeros(sys)


def thesis_lon(altitude):
    V, a, g = 15.0, 0.1677, 9.81
    Ue, We, Th = V * np.cos(a), V * np.sin(a), a
    Xu, Xw, Xq, Xd = -0.3765, 0.137, 0.0097, 0.5622
    Zu, Zw, Zq, Zd = -0.6522, -4.0564, -0.1504, -8.7461
    Mu, Mw, Mq, Md = -0.0758, -6.7886, -4.043, -254.3564
    A = [[Xu, Xw, Xq - We, -g * np.cos(Th)],
         [Zu, Zw, Zq + Ue, -g * np.sin(Th)],
         [Mu, Mw, Mq, 0.0],
         [0.0, 0.0, 1.0, 0.0]]
    B = [[Xd], [Zd], [Md], [0.0]]
    A = np.array(A)
    B = np.array(B)
    if altitude:
        A = np.block([[A, np.zeros((4, 1))], [np.array([[0.0, -1.0, 0.0, V, 0.0]])]])
        B = np.vstack([B, [[0.0]]])
    n = A.shape[0]
    return A, B, np.eye(n), np.zeros((n, 1))


def thesis_lat():
    V, a, g = 15.0, 0.1677, 9.81
    Ue, We, Th = V * np.cos(a), V * np.sin(a), a
    Yb, Yp, Yr, Ydv = -34.7894, 0.0, 0.1465, 8.7461
    Lb, Lp, Lr, Lds = -28.0786, -15.2959, 2.8508, -189.3693
    Nb, Np, Nr, Ndv = 5.1798, -0.2313, -3.0209, -175.7121
    A = np.array([[Yb / V, (Yp + We) / V, (Yr - Ue) / V, g * np.cos(Th) / V, 0.0],
                  [Lb, Lp, Lr, 0.0, 0.0],
                  [Nb, Np, Nr, 0.0, 0.0],
                  [0.0, 1.0, 0.0, 0.0, 0.0],
                  [0.0, 0.0, 1.0, 0.0, 0.0]])
    B = np.array([[Ydv / V, 0.0], [0.0, Lds], [Ndv, 0.0], [0.0, 0.0], [0.0, 0.0]])
    return A, B, np.eye(5), np.zeros((5, 2))


def random_system(rng, n, m, p, stable, with_d):
    # random eigenvalues (real and complex pairs) in a random basis
    A = rng.normal(size=(n, n))
    ev = np.linalg.eigvals(A)
    shift = -np.max(ev.real) - rng.uniform(0.2, 1.0) if stable else -np.max(ev.real) + rng.uniform(0.2, 0.8)
    A = A + shift * np.eye(n)
    B = rng.normal(size=(n, m))
    C = rng.normal(size=(p, n))
    D = rng.normal(size=(p, m)) if with_d else np.zeros((p, m))
    return A, B, C, D


def emit(name, kind, A, B, C, D, out):
    sys_ = ct.ss(A, B, C, D)
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    poles = sys_.poles()
    out.append("[[system]]")
    out.append(f'name = "{name}"')
    out.append(f'kind = "{kind}"')
    out.append(f"a = {mat(A)}")
    out.append(f"b = {mat(B)}")
    out.append(f"c = {mat(C)}")
    out.append(f"d = {mat(D)}")
    out.append(f"poles_re = {arr(poles.real)}")
    out.append(f"poles_im = {arr(poles.imag)}")
    if m == p and m > 1:
        z = finite_zeros(sys_)
        out.append(f"zeros_re = {arr(z.real)}")
        out.append(f"zeros_im = {arr(z.imag)}")
    unstable = max(poles.real)
    t_final = 10.0 if unstable <= 0.05 else min(10.0, 5.0 / unstable)
    n_samples = 41
    T = np.linspace(0.0, t_final, n_samples)
    for i in range(m):
        for o in range(p):
            siso = sys_[o, i]
            tf = ct.ss2tf(siso)
            num = np.atleast_1d(np.squeeze(tf.num[0][0]))
            den = np.atleast_1d(np.squeeze(tf.den[0][0]))
            z = relative_degree_zeros(siso)
            y = ct.step_response(siso, T).outputs
            y = np.atleast_1d(np.squeeze(y))
            out.append("[[system.pair]]")
            out.append(f"input = {i}")
            out.append(f"output = {o}")
            out.append(f"num = {arr(num)}")
            out.append(f"den = {arr(den)}")
            out.append(f"zeros_re = {arr(z.real)}")
            out.append(f"zeros_im = {arr(z.imag)}")
            out.append(f"t_final = {fmt(t_final)}")
            out.append(f"n_samples = {n_samples}")
            out.append(f"step = {arr(y)}")
    out.append("")


def main():
    out = [
        "# Generated by gen_python_control.py (this folder); do not edit.",
        f"# python-control {ct.__version__}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"python {platform.python_version()}, slycot: not installed",
        "",
    ]
    A, B, C, D = thesis_lon(False)
    emit("thesis_longitudinal", "thesis", A, B, C, D, out)
    A, B, C, D = thesis_lon(True)
    emit("thesis_longitudinal_altitude", "thesis", A, B, C, D, out)
    A, B, C, D = thesis_lat()
    emit("thesis_lateral", "thesis", A, B, C, D, out)
    rng = np.random.default_rng(20100101)
    k = 0
    # 24 random systems: SISO and MIMO (square and not), stable and unstable, with/without D
    for (n, m, p) in [(2, 1, 1), (3, 1, 1), (4, 1, 1), (5, 1, 1), (6, 1, 1), (3, 2, 2),
                      (4, 2, 2), (5, 3, 3), (4, 2, 3), (5, 1, 2), (6, 2, 2), (3, 3, 1)]:
        for stable in (True, False):
            with_d = (k % 3 == 2)
            A, B, C, D = random_system(rng, n, m, p, stable, with_d)
            emit(f"random_{k:02}_n{n}_m{m}_p{p}_{'stable' if stable else 'unstable'}", "random",
                 A, B, C, D, out)
            k += 1
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
