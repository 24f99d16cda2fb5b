"""The Python package gives the Rust library's results bit for bit: the same keys and options
through `kinspline interpolate` (the library behind the command line, its output at f64
round-trip precision) and through `kinspline.Spline`."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import kinspline
from conftest import quat_to_matrix, random_keys

# (Python keywords, the same options on the command line)
CONFIGURATIONS = [
    ({}, []),
    ({"preset": "paper"}, ["--preset", "paper"]),
    ({"preset": "time-aware"}, ["--preset", "time-aware"]),
    ({"preset": "c2"}, ["--preset", "c2"]),
    ({"preset": "screw"}, ["--preset", "screw"]),
    ({"preset": "paper", "sync": "cumulative", "time_weight": 0.1}, ["--preset", "paper", "--sync", "cumulative", "--time-weight", "0.1"]),
    ({"preset": "c2", "rotation": "time-aware"}, ["--preset", "c2", "--rotation", "time-aware"]),
    ({"preset": "c2", "ends": "natural"}, ["--preset", "c2", "--ends", "natural"]),
    ({"preset": "paper", "reference": "identity", "axis_min_angle": 2.0}, ["--preset", "paper", "--reference", "identity", "--axis-min-angle", "2"]),
    ({"translation": "helical", "sync": "eq6"}, ["--translation", "helical", "--sync", "eq6"]),
    ({"preset": "time-aware", "closed": True, "period": 5.0}, ["--preset", "time-aware", "--closed", "--period", "5"]),
    ({"preset": "c2", "clamp": True}, ["--preset", "c2", "--clamp"]),
]


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def run_cli(cli, tmp_path, times, q, d, queries, flags, form="quaternion", velocities=True):
    keys = tmp_path / "keys.csv"
    at = tmp_path / "at.csv"
    out = tmp_path / "out.csv"
    kinspline.write_table(keys, times, q, d, form=form)
    np.savetxt(at, queries, header="time", comments="", fmt="%.17g")
    subprocess.run(
        [str(cli), "interpolate", str(keys), "--at", str(at), *(["--velocities"] if velocities else []),
         "--rotation-form", "quaternion", "-o", str(out), *flags],
        check=True,
        capture_output=True,
    )
    return read_csv(out)


@pytest.mark.parametrize("keywords,flags", CONFIGURATIONS, ids=[" ".join(f) or "default" for _, f in CONFIGURATIONS])
def test_spline_equals_the_command_line_bit_for_bit(cli, tmp_path, keywords, flags):
    times, q, d = random_keys(24, seed=3)
    queries = np.sort(np.random.default_rng(1).uniform(times[0], times[-1], 300))
    queries[:3] = times[:3]  # the keys themselves too
    s = kinspline.Spline(times, q, d, **keywords)
    # Poses alone: the library's batch evaluation, as `spline(t)`.
    ref = run_cli(cli, tmp_path, times, q, d, queries, flags, velocities=False)
    quat, trans = s(queries)
    assert np.array_equal(quat, np.stack([ref[c] for c in ("qw", "qx", "qy", "qz")], -1))
    assert np.array_equal(trans, np.stack([ref[c] for c in ("x", "y", "z")], -1))
    # With velocities: the library's samples, as `spline.velocities(t)`.
    ref = run_cli(cli, tmp_path, times, q, d, queries, flags)
    w, _, v = s.velocities(queries)
    assert np.array_equal(w, np.stack([ref[c] for c in ("wx", "wy", "wz")], -1))
    assert np.array_equal(v, np.stack([ref[c] for c in ("vx", "vy", "vz")], -1))


def test_matrix_keys_equal_the_command_line_reading_matrices(cli, tmp_path):
    times, q, d = random_keys(15, seed=8)
    m = quat_to_matrix(q)
    queries = np.linspace(times[0], times[-1], 101)
    ref = run_cli(cli, tmp_path, times, m, d, queries, [], form="matrix")
    # The table holds the matrices the writer derived from the nearest rotations: read them
    # back so that Python gets exactly the numbers the command line read.
    table = kinspline.read_table(tmp_path / "keys.csv")[0]
    raw = np.loadtxt(tmp_path / "keys.csv", delimiter=",", skiprows=1)
    matrices = raw[:, 1:10].reshape(-1, 3, 3)
    quat, trans = kinspline.Spline(table["times"], matrices, table["translations"])(queries)
    assert np.array_equal(quat, np.stack([ref[c] for c in ("qw", "qx", "qy", "qz")], -1))
    assert np.array_equal(trans, np.stack([ref[c] for c in ("x", "y", "z")], -1))


def test_helical_axes_equal_the_ham_command(cli, tmp_path):
    times, q, d = random_keys(12, seed=4)
    keys = tmp_path / "keys.csv"
    out = tmp_path / "ham.csv"
    kinspline.write_table(keys, times, q, d)
    subprocess.run([str(cli), "ham", str(keys), "-o", str(out)], check=True, capture_output=True)
    ref = read_csv(out)
    h = kinspline.helical_axes(times, q, d)
    phi_col = next(c for c in ref if c.startswith("phi"))
    scale = np.pi / 180 if "deg" in phi_col else 1.0
    np.testing.assert_allclose(h["phi"], ref[phi_col] * scale, rtol=0, atol=1e-12)
    assert np.array_equal(h["t_ham"], ref["t_ham"])
    assert np.array_equal(h["n"], np.stack([ref[c] for c in ("nx", "ny", "nz")], -1))
    assert np.array_equal(h["q_l"], np.stack([ref[c] for c in ("qlx", "qly", "qlz")], -1))
