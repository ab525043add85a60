#!/usr/bin/env python3
"""Anchor timings of python-control for mav-linear's benches (same fixtures).

    pip install control==0.10.2 numpy scipy
    python3 bench_python_control.py

Prints the median wall time of: poles of the lateral model (Table 4.3), all 10 ss2tf of the
lateral model, one SISO ss2tf (theta/dHT, Table 4.2), a 2001-sample step response
(theta/dHT), and the default root locus of the pitch loop on TF 4.56 with
G_c = K_a/(s + 10), 1 + G_c (-G) = 0 (thesis ch.4 sec.7).
"""
import platform
import timeit

import matplotlib

matplotlib.use("Agg")
import control as ct  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np
import scipy

V, a, g = 15.0, 0.1677, 9.81
Ue, We = V * np.cos(a), V * np.sin(a)
A_lon = np.array([[-0.3765, 0.137, 0.0097 - We, -g * np.cos(a)],
                  [-0.6522, -4.0564, -0.1504 + Ue, -g * np.sin(a)],
                  [-0.0758, -6.7886, -4.043, 0.0],
                  [0.0, 0.0, 1.0, 0.0]])
B_lon = np.array([[0.5622], [-8.7461], [-254.3564], [0.0]])
theta = ct.ss(A_lon, B_lon, [[0, 0, 0, 1.0]], [[0.0]])
A_lat = np.array([[-34.7894 / V, We / V, (0.1465 - Ue) / V, g * np.cos(a) / V, 0.0],
                  [-28.0786, -15.2959, 2.8508, 0.0, 0.0],
                  [5.1798, -0.2313, -3.0209, 0.0, 0.0],
                  [0.0, 1.0, 0.0, 0.0, 0.0],
                  [0.0, 0.0, 1.0, 0.0, 0.0]])
B_lat = np.array([[8.7461 / V, 0.0], [0.0, -189.3693], [-175.7121, 0.0], [0.0, 0.0], [0.0, 0.0]])
lat = ct.ss(A_lat, B_lat, np.eye(5), np.zeros((5, 2)))
G = ct.tf([-254.3564, -1066.3888, -387.4048], [1.0, 8.4689, 118.7992, 42.7402, 36.1987])
L = -G * ct.tf([1.0], [1.0, 10.0])
T = np.linspace(0.0, 20.0, 2001)


def all_tfs():
    for i in range(2):
        for o in range(5):
            ct.ss2tf(lat[o, i])


def med(f, number):
    return np.median(timeit.repeat(f, number=number, repeat=7)) / number


print(f"# python-control {ct.__version__}, numpy {np.__version__}, scipy {scipy.__version__}, "
      f"python {platform.python_version()}")
for name, f, n in [
    ("lateral poles", lambda: lat.poles(), 2000),
    ("lateral poles + 10 ss2tf", lambda: (lat.poles(), all_tfs()), 50),
    ("SISO ss2tf theta/dHT", lambda: ct.ss2tf(theta), 500),
    ("step 2001 samples theta/dHT", lambda: ct.step_response(theta, T), 50),
    ("root_locus_map default (pitch loop)", lambda: ct.root_locus_map(L), 5),
    ("root_locus default, with plot (pitch loop)", lambda: (ct.root_locus(L), plt.close("all")), 3),
]:
    print(f"{name:40s} {med(f, n) * 1e6:12.1f} us")
