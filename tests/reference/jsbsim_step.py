#!/usr/bin/env python3
"""Anchors for docs/performance.md: wall time of one JSBSim step of its bundled c172x, and of
its full trim.

Run: pip install jsbsim==1.3.3 && python3 tests/reference/jsbsim_step.py
Tool: JSBSim 1.3.3 (PyPI `jsbsim`), CPython 3.11. Not used by CI; the figure it prints is
quoted in docs/performance.md beside `cargo bench -p mav-dynamics` measured the same day.

The aircraft is trimmed in level cruise, then stepped at its default 120 Hz (dt = 1/120 s),
in batches, from Python: `fdm.run()` is one integration step of the whole model (aero,
propulsion, ground reactions, atmosphere, its default integrators). The per-call Python
overhead (measured on a no-op C call) is reported so it can be subtracted.
"""
import os
import statistics
import sys
import tempfile
import time

import jsbsim

N = 20_000
REPEATS = 7


def make():
    # The bundled c172x writes a CSV log into the working directory: keep it out of the repo.
    os.chdir(tempfile.mkdtemp(prefix="jsbsim-"))
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())  # the bundled aircraft data
    fdm.set_debug_level(0)
    fdm.load_model("c172x")
    fdm.disable_output()  # the bundled c172x would log a CSV
    fdm["ic/h-sl-ft"] = 3000.0
    fdm["ic/vc-kts"] = 100.0
    fdm["ic/gamma-deg"] = 0.0
    fdm["ic/psi-true-deg"] = 0.0
    fdm["fcs/throttle-cmd-norm"] = 0.7
    fdm["fcs/mixture-cmd-norm"] = 0.87
    fdm["propulsion/set-running"] = -1  # all engines running before the IC
    fdm.run_ic()
    try:
        fdm["simulation/do_simple_trim"] = 1  # full trim, level
    except Exception as e:  # a failed trim still leaves a flying aircraft
        print(f"trim: {e}", file=sys.stderr)
    return fdm


def main():
    fdm = make()
    for _ in range(1000):
        fdm.run()
    per_step = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        for _ in range(N):
            fdm.run()
        per_step.append((time.perf_counter() - t0) / N)
    # Python call overhead of a trivial bound method, for reference.
    f = fdm.get_sim_time
    t0 = time.perf_counter()
    for _ in range(N):
        f()
    overhead = (time.perf_counter() - t0) / N
    print(f"jsbsim {jsbsim.__version__} c172x dt={fdm.get_delta_t():.5f} s")
    print(f"step: median {statistics.median(per_step)*1e6:.2f} us, "
          f"min {min(per_step)*1e6:.2f} us over {REPEATS}x{N} steps")
    print(f"python call overhead (get_sim_time): {overhead*1e6:.3f} us")
    print(f"altitude after run: {fdm['position/h-sl-ft']:.1f} ft, "
          f"vc {fdm['velocities/vc-kts']:.1f} kts")
    # The anchor of mav-trim's bench: JSBSim's full (longitudinal + lateral) trim, timed from
    # a fresh initial condition each time.
    trims = []
    for _ in range(REPEATS):
        fdm.run_ic()
        t0 = time.perf_counter()
        fdm["simulation/do_simple_trim"] = 1
        trims.append(time.perf_counter() - t0)
    print(f"full trim: median {statistics.median(trims)*1e3:.2f} ms, "
          f"min {min(trims)*1e3:.2f} ms over {REPEATS}")


if __name__ == "__main__":
    main()
