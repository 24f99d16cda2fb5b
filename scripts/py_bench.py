#!/usr/bin/env python3
"""kinspline's Python package beside scipy, in one process, on the same keys and queries.

    RAYON_NUM_THREADS=1 python scripts/py_bench.py            # prints a Markdown table

Times (best of REPEATS runs of the process's CPU time, `time.process_time`, so that other
load on a shared machine does not count; one thread: kinspline's pool and numpy's and scipy's
OpenBLAS pools are limited to one thread before they start):

* 10^4 keys -> 10^6 sorted queries: kinspline's default, C2 and time-aware (poses: quaternion +
  translation)
  against scipy's RotationSpline + CubicSpline (rotation + translation); the drop-in
  kinspline.scipy.RotationSpline and Slerp against scipy's (Rotation objects out, both sides).
* Call overhead: one call with 10 queries.
* Building from numpy arrays: per key, at 10^4 keys.
"""

from __future__ import annotations

import os

os.environ.setdefault("RAYON_NUM_THREADS", "1")
# numpy's and scipy's OpenBLAS pools of one thread: scipy's side then runs on one core, as
# kinspline's does, and no pool thread's spinning is counted in the CPU time (perf showed the two
# pool threads of a default start spinning for the first half second, 40 % of its samples).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import platform
import time

import numpy as np
import scipy
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import RotationSpline as ScipyRotationSpline
from scipy.spatial.transform import Slerp as ScipySlerp

import kinspline
from kinspline.scipy import RotationSpline, Slerp

KEYS = 10_000
QUERIES = 1_000_000
REPEATS = 5
SMALL_CALLS = 20_000


def best(fn, repeats=REPEATS):
    times = []
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return min(times)


def per_call(fn, calls=SMALL_CALLS):
    """Best of REPEATS loops of `calls` calls, per call."""
    def loop():
        for _ in range(calls):
            fn()
    return best(loop) / calls


def keys(n, seed=0):
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.005, 0.015, n))
    rotvecs = np.cumsum(rng.normal(scale=0.02, size=(n, 3)), axis=0)
    rotations = Rotation.from_rotvec(rotvecs)
    quats = rotations.as_quat()[:, [3, 0, 1, 2]].copy()
    translations = np.cumsum(rng.normal(scale=1.0, size=(n, 3)), axis=0)
    return times, rotations, quats, translations


def main():
    times, rotations, quats, d = keys(KEYS)
    tq = np.sort(np.random.default_rng(1).uniform(times[0], times[-1], QUERIES))
    t10 = np.sort(np.random.default_rng(2).uniform(times[0], times[-1], 10))
    rows = []

    scipy_rs, scipy_cs = ScipyRotationSpline(times, rotations), CubicSpline(times, d)
    t_scipy = best(lambda: (scipy_rs(tq), scipy_cs(tq)))
    t_scipy_rot = best(lambda: scipy_rs(tq))
    t_scipy_slerp = best(lambda: ScipySlerp(times, rotations)(tq))
    default = kinspline.Spline(times, quats, d)
    c2 = kinspline.Spline(times, quats, d, preset="c2")
    time_aware = kinspline.Spline(times, quats, d, preset="time-aware")
    t_default = best(lambda: default(tq))
    t_c2 = best(lambda: c2(tq))
    t_time_aware = best(lambda: time_aware(tq))
    dropin = RotationSpline(times, rotations)
    t_dropin = best(lambda: dropin(tq))
    t_dropin_slerp = best(lambda: Slerp(times, rotations)(tq))
    rows += [
        (f"poses, {KEYS} keys -> {QUERIES} queries", "scipy RotationSpline + CubicSpline", t_scipy, 1.0),
        ("", f"kinspline default ({default.choice['name']})", t_default, t_scipy / t_default),
        ("", "kinspline c2", t_c2, t_scipy / t_c2),
        ("", "kinspline time-aware (Bézier rotation, Catmull–Rom)", t_time_aware, t_scipy / t_time_aware),
        ("rotations (Rotation objects)", "scipy RotationSpline", t_scipy_rot, 1.0),
        ("", "kinspline.scipy.RotationSpline", t_dropin, t_scipy_rot / t_dropin),
        ("slerp incl. construction", "scipy Slerp", t_scipy_slerp, 1.0),
        ("", "kinspline.scipy.Slerp", t_dropin_slerp, t_scipy_slerp / t_dropin_slerp),
    ]
    call_default = per_call(lambda: default(t10))
    call_scalar = per_call(lambda: default(0.5))
    call_scipy = per_call(lambda: (scipy_rs(t10), scipy_cs(t10)), calls=2000)
    build_default = best(lambda: kinspline.Spline(times, quats, d)) / KEYS
    build_c2 = best(lambda: kinspline.Spline(times, quats, d, preset="c2")) / KEYS
    build_scipy = best(lambda: (ScipyRotationSpline(times, rotations), CubicSpline(times, d))) / KEYS

    print(f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
          f"kinspline {kinspline.__version__}, RAYON_NUM_THREADS={os.environ['RAYON_NUM_THREADS']}, "
          f"OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}, "
          f"best of {REPEATS}, process CPU time\n")
    print("| task | implementation | time | speed-up vs scipy |")
    print("|---|---|---|---|")
    for task, name, t, ratio in rows:
        print(f"| {task} | {name} | {t * 1e3:.1f} ms | {ratio:.1f}× |")
    print()
    print("| per call / per key | kinspline | scipy |")
    print("|---|---|---|")
    print(f"| call with 10 queries (default spline; scipy: RotationSpline + CubicSpline) | {call_default * 1e6:.2f} µs | {call_scipy * 1e6:.1f} µs |")
    print(f"| call with one Python float | {call_scalar * 1e6:.2f} µs | |")
    print(f"| build from numpy, per key ({KEYS} keys), default (incl. cross-validation) | {build_default * 1e6:.2f} µs | |")
    print(f"| build from numpy, per key ({KEYS} keys), c2 | {build_c2 * 1e6:.2f} µs | {build_scipy * 1e6:.2f} µs |")


if __name__ == "__main__":
    main()
