"""Shared fixtures of the kinspline Python tests: random key sets and the command-line binary
(the Rust library's reference results for the bit-for-bit tests)."""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


def random_keys(n: int = 20, seed: int = 0, uneven: bool = True, step_angle: float = 0.4):
    """A smooth-ish random motion: times with uneven spacing, quaternions (N, 4) scalar first
    whose consecutive steps stay below `step_angle` rad, translations (N, 3)."""
    rng = np.random.default_rng(seed)
    dt = rng.uniform(0.05, 0.3, n - 1) if uneven else np.full(n - 1, 0.1)
    times = np.concatenate([[0.0], np.cumsum(dt)])
    q = np.empty((n, 4))
    q[0] = [1.0, 0.0, 0.0, 0.0]
    for i in range(1, n):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(0.05, step_angle)
        step = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])
        q[i] = quat_mul(q[i - 1], step)
        q[i] /= np.linalg.norm(q[i])
    d = np.cumsum(rng.normal(scale=5.0, size=(n, 3)), axis=0)
    return times, q, d


def quat_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def quat_to_matrix(q):
    w, x, y, z = np.moveaxis(np.asarray(q), -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The release `kinspline` binary of this workspace ($KINSPLINE_BIN, or target/release),
    built with cargo when absent (so the comparison with the Rust library never skips).

    Release, because the extension module is a release build: the bits agree between equal
    optimisation levels, while an unoptimised (debug) build gives helical-mode translations
    that differ in the last bits (7e-15 of 30 here)."""
    env = os.environ.get("KINSPLINE_BIN")
    if env:
        return pathlib.Path(env)
    p = REPO / "target" / "release" / "kinspline"
    if not p.exists():
        cargo = shutil.which("cargo")
        assert cargo, "the kinspline binary is not built and cargo is not on PATH"
        subprocess.run([cargo, "build", "-q", "--release", "-p", "kinspline-cli"], cwd=REPO, check=True)
    return p
