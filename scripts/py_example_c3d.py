#!/usr/bin/env python3
"""The worked example of docs/python.md: a C3D trial -> poses -> default spline -> 100 Hz with
velocities -> a matplotlib figure.

    python scripts/py_example_c3d.py [TRIAL.c3d] [OUT.png]

Default trial: the Optotrak wheelchair-racing recording of the shared data
(../shared/data/kineticstoolkit/kinematics_racing_propulsion.c3d, 70 Hz, metres), right
forearm cluster; default figure: docs/figures/python-example.png.
"""

from __future__ import annotations

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import kinspline

ROOT = pathlib.Path(__file__).resolve().parents[1]
trial = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT.parent / "shared/data/kineticstoolkit/kinematics_racing_propulsion.c3d"
out = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else ROOT / "docs/figures/python-example.png"

# 1. Marker cluster -> poses (least-squares registration per frame). The file says 69.9926 Hz;
#    the Optotrak originals say 70.
tracks = kinspline.markers_to_poses(trial, {"forearm": ["ForearmR1", "ForearmR2", "ForearmR3"]}, rate=70.0)
f = tracks["forearm"]
# Keep every 2nd frame (35 Hz keys), as if the trial had been recorded at half the rate.
keys = slice(None, None, 2)
times, rotations, translations = f["times"][keys], f["rotations"][keys], f["translations"][keys]

# 2. The default spline (chosen by cross-validation on the keys).
spline = kinspline.Spline(times, rotations, translations)
print("choice:", spline.choice["name"])

# 3. 100 Hz with velocities.
t = np.arange(times[0], times[-1], 0.01)
quat, trans = spline(t)
omega, _, velocity = spline.velocities(t)
speed = np.linalg.norm(velocity, axis=1)

# Held-out frames (the frames between the keys) against the spline, as a check.
held = np.setdiff1d(np.arange(len(f["times"])), np.arange(len(f["times"]))[keys])
held = held[f["times"][held] <= times[-1]]
_, at_held = spline(f["times"][held])
error_mm = 1000 * np.linalg.norm(at_held - f["translations"][held], axis=1)
print(f"{len(times)} keys, {len(t)} samples at 100 Hz; held-out position error "
      f"mean {error_mm.mean():.2f} mm, max {error_mm.max():.2f} mm")

# 4. Plot.
fig, ax = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
ax[0].plot(t, trans * 1000, lw=1)
ax[0].plot(times, translations * 1000, "k.", ms=2)
ax[0].set_ylabel("forearm origin (mm)")
ax[0].legend(["x", "y", "z", "keys (35 Hz)"], loc="upper right", fontsize=8)
ax[1].plot(t, omega, lw=1)
ax[1].set_ylabel("ω, space frame (rad/s)")
ax[1].legend(["ωx", "ωy", "ωz"], loc="upper right", fontsize=8)
ax[2].plot(t, speed, lw=1)
ax[2].set_ylabel("origin speed (m/s)")
ax[2].set_xlabel("time (s)")
ax[2].set_xlim(0, 3)  # the first three strokes
fig.suptitle(f"Right forearm, wheelchair racing: default spline ({spline.choice['name']}) through 35 Hz keys, at 100 Hz")
fig.tight_layout()
out.parent.mkdir(parents=True, exist_ok=True)
fig.savefig(out, dpi=110)
print("wrote", out)
