#!/usr/bin/env python3
"""Evaluation speed of the Python peers on the keys and queries of kinspline's evaluation bench
(crates/kinspline/benches/common.rs): 10^4 keys of the same motion at 200 Hz, 10^6 query values
spread over the range (sorted). Prints million poses per second (rotation + translation).

Install:  pip install -r scripts/requirements.txt
Run:      python3 scripts/peers_speed.py
"""
import time

import numpy as np
import quaternion
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

KEYS, QUERIES, REPEAT = 10_000, 1_000_000, 3


def keys():
    t = np.arange(KEYS) / 200.0
    r = np.stack([0.9 * np.sin(1.3 * t), 0.4 * np.cos(0.7 * t + 0.3), 0.25 * np.sin(0.2 * t)], axis=1)
    d = np.stack([300.0 * np.sin(0.8 * t), 120.0 * np.cos(0.3 * t), 50.0 * np.cos(1.7 * t)], axis=1)
    return t, Rotation.from_rotvec(r), d


def best(f):
    times = []
    for _ in range(REPEAT):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    t, rot, d = keys()
    q = np.linspace(t[0], t[-1], QUERIES)
    rs = RotationSpline(t, rot)
    cs = CubicSpline(t, d, axis=0)
    s = best(lambda: (rs(q), cs(q)))
    print(f"scipy RotationSpline + CubicSpline: {QUERIES / s / 1e6:.2f} M poses/s ({s:.3f} s per 10^6)")
    qk = quaternion.unflip_rotors(quaternion.from_float_array(rot.as_quat()[:, [3, 0, 1, 2]]))
    s = best(lambda: (quaternion.squad(qk, t, q), cs(q)))
    print(f"numpy-quaternion squad + CubicSpline: {QUERIES / s / 1e6:.2f} M poses/s ({s:.3f} s per 10^6)")
    s = best(lambda: rs(q))
    print(f"scipy RotationSpline alone: {QUERIES / s / 1e6:.2f} M rotations/s")


if __name__ == "__main__":
    main()
