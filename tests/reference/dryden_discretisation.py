#!/usr/bin/env python3
"""RMS of the Dryden rate gusts of mav-dynamics' discrete filters against the MIL-F-8785C
spectra, for internal steps of tau/N (docs/monte-carlo.md, "Turbulence").

The filters are those of `mav_dynamics::environment::Dryden` (the parameters of its RMS
tests: sigma_v,w 0.8, 0.6 m/s, L_v,w 50, 30 m, V 15 m/s, b 0.43 m, sampled at 10 ms). Their
stationary variance is the white noise's variance (pi/dt per held sample) times the sum of
the squared impulse response; the spectra's variance is the integral of Phi over omega
(Simpson's rule over ln omega, as the Rust test). Two forms of q_g, r_g: the lag state's
derivative at the step's start, (w_g - q_f)/tau ("start", the earlier code), and its mean
over the step, (q_f(k+1) - q_f(k))/dt ("mean", the code now). Python 3 standard library
only; prints one line per N.
"""
import math

V, B = 15.0, 0.43
SV, SW, LV, LW = 0.8, 0.6, 50.0, 30.0
TP, TR = 4 * B / (math.pi * V), 3 * B / (math.pi * V)
TV, TW = LV / V, LW / V
SHORTEST = min(TV, TW, TP, TR)
SAMPLE_DT = 0.01


def integrate(f):
    a, b, n = math.log(1e-6), math.log(1e8), 40000
    h = (b - a) / n
    g = lambda x: f(math.exp(x)) * math.exp(x)
    s = g(a) + g(b) + sum(g(a + i * h) * (4 if i % 2 else 2) for i in range(1, n))
    return s * h / 3


def phi_lin(s, l):
    return lambda w: s * s * l / (math.pi * V) * (1 + 3 * (l * w / V) ** 2) / (1 + (l * w / V) ** 2) ** 2


PHI_Q = lambda w: (w / V) ** 2 / (1 + (TP * w) ** 2) * phi_lin(SW, LW)(w)
PHI_R = lambda w: (w / V) ** 2 / (1 + (TR * w) ** 2) * phi_lin(SV, LV)(w)
VAR = {"q": integrate(PHI_Q), "r": integrate(PHI_R)}


def discrete_var(which, n_per_tau, form):
    sub = max(1, math.ceil(SAMPLE_DT / (SHORTEST / n_per_tau)))
    dt = SAMPLE_DT / sub
    tau_lin, sigma, length, tau_rot = (TV, SV, LV, TR) if which == "r" else (TW, SW, LW, TP)
    k = sigma * math.sqrt(length / (math.pi * V))
    a, af = math.exp(-dt / tau_lin), math.exp(-dt / tau_rot)
    x1 = x2 = f = acc = 0.0
    for i in range(int(60 * max(TV, TW) / dt)):
        e = 1.0 if i == 0 else 0.0
        x1 = a * x1 + (1 - a) * e
        x2 = a * x2 + (1 - a) * x1
        g = k * (x2 + math.sqrt(3) * (x1 - x2))
        fp, f = f, af * f + (1 - af) * g
        y = (g - fp) / (tau_rot * V) if form == "start" else (f - fp) / (dt * V)
        acc += y * y
    return acc * math.pi / dt, sub


for n in [50, 20, 10, 5, 2]:
    cells = []
    for form in ["start", "mean"]:
        for which in ["q", "r"]:
            var, sub = discrete_var(which, n, form)
            cells.append(f"{which} {form} {math.sqrt(var / VAR[which]) - 1:+.2%}")
    print(f"tau/{n:<3} ({sub:>2} steps per 10 ms): " + ", ".join(cells))
