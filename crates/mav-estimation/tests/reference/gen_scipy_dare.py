"""Steady-state gains of the thesis's pitch filter (ch.5 sec. 1.4) from scipy's discrete
algebraic Riccati solver: an oracle independent of the crate's recursion.

Model (crates/mav-estimation/src/pitch.rs): A = [[1, -dt], [0, 1]], C = [1, 0],
Sz = 0.012, Sw = [[0.00005, 0.00089], [0.00089, 0.01788]]. The predicted steady covariance
P solves P = A P A' - A P C' (C P C' + Sz)^-1 C P A' + Sw, i.e.
scipy.linalg.solve_discrete_are(A', C', Sw, Sz); the one-step-predictor (Simon, Fig 5.4)
gain is K = A P C' / (C P C' + Sz). Run: python3 gen_scipy_dare.py (printed values are
copied into tests/pitch_filter.rs). Generated with scipy 1.14.1, numpy 2.2.6 (output in gen_scipy_dare.txt).
"""
import numpy as np
import scipy
from scipy.linalg import solve_discrete_are

print(f"# scipy {scipy.__version__}, numpy {np.__version__}")
sz = 0.012
sw = np.array([[0.00005, 0.00089], [0.00089, 0.01788]])
c = np.array([[1.0, 0.0]])
for dt in (0.01, 0.02):
    a = np.array([[1.0, -dt], [0.0, 1.0]])
    p = solve_discrete_are(a.T, c.T, sw, np.array([[sz]]))
    s = (c @ p @ c.T)[0, 0] + sz
    k = (a @ p @ c.T)[:, 0] / s
    print(f"dt = {dt}: K_simon = [{k[0]:.12f}, {k[1]:.12f}]")
