#!/usr/bin/env python3
"""How far kinspline.scipy's two charts are from scipy, and from themselves on reversed keys.

    python scripts/py_dropin_difference.py          # prints a Markdown table (docs/python.md)

For key sets of growing step size (random walks of the rotation vector, uneven times), on 2000
queries spread over the keys: the largest angle (rad) between

* the drop-in's default (scipy's construction) and scipy itself;
* scipy's spline and scipy's spline of the reversed keys at the mirrored times (direction
  dependence of the start-of-segment chart);
* the same for chart="midpoint" (kinspline's C² spline);
* chart="midpoint" and scipy, over all queries and away from the ends (keys 3..N-4).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import RotationSpline as ScipyRotationSpline

from kinspline.scipy import RotationSpline


def angle(a, b):
    return np.max((a.inv() * b).magnitude())


def main():
    print("| step scale (rad) | keys | drop-in vs scipy | scipy fwd vs reversed | midpoint fwd vs reversed | midpoint vs scipy (all / interior) |")
    print("|---|---|---|---|---|---|")
    for scale in (0.01, 0.05, 0.2, 0.5):
        worst = np.zeros(6)
        for seed in range(10):
            rng = np.random.default_rng(seed)
            n = 40
            times = np.cumsum(rng.uniform(0.5, 1.5, n))
            rot = Rotation.from_rotvec(np.cumsum(rng.normal(scale=scale, size=(n, 3)), axis=0))
            t = np.linspace(times[0], times[-1], 2000)
            mirrored, t_rev = times[0] + times[-1] - times[::-1], times[0] + times[-1] - t
            inner = (t >= times[3]) & (t <= times[-4])
            sc, mid = ScipyRotationSpline(times, rot), RotationSpline(times, rot, chart="midpoint")
            values = [
                angle(RotationSpline(times, rot)(t), sc(t)),
                angle(sc(t), ScipyRotationSpline(mirrored, rot[::-1])(t_rev)),
                angle(mid(t), RotationSpline(mirrored, rot[::-1], chart="midpoint")(t_rev)),
                angle(mid(t), sc(t)),
                angle(mid(t[inner]), sc(t[inner])),
            ]
            worst[: len(values)] = np.maximum(worst[: len(values)], values)
        print(f"| {scale} | 40 (10 sets) | {worst[0]:.1e} | {worst[1]:.1e} | {worst[2]:.1e} | {worst[3]:.1e} / {worst[4]:.1e} |")


if __name__ == "__main__":
    main()
