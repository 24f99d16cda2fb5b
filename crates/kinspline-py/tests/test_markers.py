"""`kinspline.markers_to_poses`: a generated TRC trial (known motion) and a real C3D recording."""

from __future__ import annotations

import os
import pathlib

import numpy as np
import pytest

import kinspline
from conftest import REPO, quat_to_matrix, random_keys


def write_trc(path, times, markers, labels):
    n = len(labels)
    lines = [
        "PathFileType\t4\t(X/Y/Z)\ttrial.trc",
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames",
        f"100\t100\t{len(times)}\t{n}\tmm\t100\t1\t{len(times)}",
        "Frame#\tTime\t" + "\t".join(f"{l}\t\t" for l in labels),
        "\t\t" + "\t".join(f"X{i}\tY{i}\tZ{i}" for i in range(1, n + 1)),
        "",
    ]
    for f, (t, row) in enumerate(zip(times, markers)):
        lines.append(f"{f + 1}\t{float(t)!r}\t" + "\t".join(f"{float(x)!r}\t{float(y)!r}\t{float(z)!r}" for x, y, z in row))
    path.write_text("\n".join(lines) + "\n")


def test_a_rigid_cluster_gives_back_its_motion(tmp_path):
    _, q, d = random_keys(30, seed=6, uneven=False, step_angle=0.1)
    times = np.arange(30) / 100.0
    body = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 60.0, 0.0], [20.0, 30.0, 40.0]])
    r = quat_to_matrix(q)
    markers = np.einsum("fij,mj->fmi", r, body) + d[:, None, :]
    path = tmp_path / "trial.trc"
    write_trc(path, times, markers, ["A", "B", "C", "D"])
    poses = kinspline.markers_to_poses(path, {"plate": ["A", "B", "C", "D"]})["plate"]
    assert poses["missing"] == 0 and len(poses["times"]) == 30
    np.testing.assert_allclose(poses["times"], times, atol=1e-12)
    # Relative to the first frame, the tracked rotation is the generated one.
    tracked = quat_to_matrix(poses["rotations"])
    expected = np.einsum("fij,kj->fik", r, r[0])
    np.testing.assert_allclose(tracked, expected, atol=1e-9)
    assert np.max(poses["rms"]) < 1e-9
    with pytest.raises(kinspline.ReadError, match="marker 'E' is not in the file"):
        kinspline.markers_to_poses(path, {"plate": ["A", "B", "E"]})


def shared_c3d():
    p = REPO.parent / "shared" / "data" / "kineticstoolkit" / "kinematics_racing_propulsion.c3d"
    if not p.exists():
        if os.environ.get("KINSPLINE_REQUIRE_SHARED_DATA") == "1":
            raise AssertionError(f"KINSPLINE_REQUIRE_SHARED_DATA=1 but {p} does not exist")
        pytest.skip(f"the shared recordings are not at {p}")
    return p


def test_a_real_c3d_trial_to_a_dense_spline():
    path = shared_c3d()
    tracks = kinspline.markers_to_poses(path, {"forearm": ["ForearmR1", "ForearmR2", "ForearmR3"]}, rate=70.0)
    f = tracks["forearm"]
    assert len(f["times"]) == 700 and f["missing"] == 0
    s = kinspline.Spline(f["times"], f["rotations"], f["translations"])
    grid = np.arange(f["times"][0], f["times"][-1], 0.01)
    quat, trans = s(grid)
    w, _, v = s.velocities(grid)
    assert quat.shape == (len(grid), 4) and np.all(np.isfinite(w)) and np.all(np.isfinite(v))
    # Through the keys (the recording's own frames).
    np.testing.assert_allclose(s(f["times"])[1], f["translations"], atol=1e-12)


def test_the_worked_example_of_the_docs_runs(tmp_path):
    """docs/python.md's example, as the script it is printed from."""
    import subprocess
    import sys

    pytest.importorskip("matplotlib")
    path = shared_c3d()
    out = tmp_path / "example.png"
    run = subprocess.run([sys.executable, str(REPO / "scripts" / "py_example_c3d.py"), str(path), str(out)],
                         check=True, capture_output=True, text=True)
    assert out.stat().st_size > 10_000
    assert "350 keys, 998 samples at 100 Hz" in run.stdout
