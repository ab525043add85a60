#!/usr/bin/env python3
"""Times one predict+update of filterpy's KalmanFilter on the thesis pitch model
(the anchor quoted in mav-estimation's bench report).

    pip install filterpy==2.0.0 numpy
    python3 time_filterpy.py
"""
import platform
import timeit

import filterpy
import numpy as np
from filterpy.kalman import KalmanFilter

dt = 0.02
kf = KalmanFilter(dim_x=2, dim_z=1, dim_u=1)
kf.F = np.array([[1.0, -dt], [0.0, 1.0]])
kf.B = np.array([[dt], [0.0]])
kf.H = np.array([[1.0, 0.0]])
kf.R = np.array([[0.012]])
kf.Q = np.array([[0.00005, 0.00089], [0.00089, 0.01788]])
kf.P = kf.Q.copy()
u = np.array([[0.1]])
z = np.array([[0.01]])


def step():
    kf.predict(u=u)
    kf.update(z)


n = 20000
best = min(timeit.repeat(step, number=n, repeat=5)) / n
print(f"filterpy {filterpy.__version__}, numpy {np.__version__}, python {platform.python_version()}: "
      f"{best * 1e6:.2f} us per predict+update (best of 5 x {n})")
