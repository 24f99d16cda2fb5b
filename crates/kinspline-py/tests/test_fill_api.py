"""`kinspline.fill_markers`: a generated TRC trial of a rigid cluster with known motion, with
one marker hidden (the pose is still measured from the other three, so the fill is exact) and
the whole cluster hidden (the pose is interpolated); the file written equals the command
line's, bit for bit; and its errors."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import kinspline
from conftest import quat_to_matrix
from test_markers import write_trc

LABELS = ["A", "B", "C", "D"]
BODY = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 60.0, 0.0], [20.0, 30.0, 40.0]])
# Frames of the two gaps: marker D alone, then the whole cluster.
ONE = slice(10, 15)
ALL = slice(30, 36)


def motion(t):
    """A smooth motion (rad, mm, s): quaternions (N, 4) scalar first and translations (N, 3)."""
    r = np.stack([0.5 * np.sin(2 * t), 0.3 * np.cos(1.5 * t), 0.4 * t], axis=-1)
    angle = np.linalg.norm(r, axis=-1, keepdims=True)
    q = np.concatenate([np.cos(angle / 2), np.sin(angle / 2) * r / angle], axis=-1)
    d = np.stack([100 * np.sin(t), 50 * t, 20 * np.cos(2 * t)], axis=-1)
    return q, d


@pytest.fixture
def trial(tmp_path):
    times = np.arange(60) / 100.0
    q, d = motion(times)
    truth = np.einsum("fij,mj->fmi", quat_to_matrix(q), BODY) + d[:, None, :]
    hidden = truth.copy()
    hidden[ONE, 3] = np.nan
    hidden[ALL] = np.nan
    path = tmp_path / "trial.trc"
    write_trc(path, times, hidden, LABELS)
    return path, truth


def test_the_gaps_are_filled_from_the_cluster_pose(trial):
    path, truth = trial
    out = kinspline.fill_markers(path, {"plate": LABELS})
    assert out["labels"] == LABELS and out["positions"].shape == (60, 4, 3) and out["rate"] == 100.0
    filled = np.zeros((60, 4), bool)
    filled[ONE, 3] = True
    filled[ALL] = True
    np.testing.assert_array_equal(out["filled"], filled)
    assert not np.isnan(out["positions"]).any()
    # One marker hidden: the pose from the other three is exact (a rigid cluster).
    np.testing.assert_allclose(out["positions"][ONE, 3], truth[ONE, 3], atol=1e-9)
    # The whole cluster hidden for six frames of a smooth motion: the pose spline's error,
    # well under a micrometre at this rate.
    err = np.linalg.norm(out["positions"][ALL] - truth[ALL], axis=-1)
    assert 0 < err.max() < 1e-3, err.max()
    # Measured samples are returned as read.
    keep = ~filled
    np.testing.assert_allclose(out["positions"][keep], truth[keep], rtol=1e-15, atol=1e-12)
    c = out["clusters"]["plate"]
    assert c["filled"] == 5 + 6 * 4 and c["interpolated_frames"] == 6 and c["refused"] == [] and c["outside"] == 0
    # A gap over max_gap stays empty and is reported.
    short = kinspline.fill_markers(path, {"plate": LABELS}, max_gap=5)
    assert short["clusters"]["plate"]["refused"] == [(30, 35)]
    assert np.isnan(short["positions"][ALL]).all() and not short["filled"][ALL].any()


def test_the_written_file_is_the_command_line_s(trial, tmp_path, cli):
    path, _ = trial
    mine = tmp_path / "python.trc"
    theirs = tmp_path / "cli.trc"
    kinspline.fill_markers(path, {"plate": LABELS}, output=mine)
    subprocess.run([cli, "fill-markers", str(path), "--cluster", ",".join(LABELS), "-o", str(theirs)], check=True, capture_output=True)
    # The TRC header names its own file: compare after it.
    assert mine.read_text().split("\n", 1)[1] == theirs.read_text().split("\n", 1)[1]
    again = kinspline.fill_markers(mine, {"plate": LABELS})
    assert not again["filled"].any() and not np.isnan(again["positions"]).any()


def test_bad_requests_are_refused_with_the_reason(trial, tmp_path):
    path, _ = trial
    before = path.read_bytes()
    with pytest.raises(OSError, match="refusing to overwrite an input"):
        kinspline.fill_markers(path, {"plate": LABELS}, output=path)
    assert path.read_bytes() == before
    with pytest.raises(kinspline.OptionError, match="a TRC input is written as trc"):
        kinspline.fill_markers(path, {"plate": LABELS}, output=tmp_path / "out.c3d")
    with pytest.raises(kinspline.OptionError, match="marker 'C' is in clusters p and q"):
        kinspline.fill_markers(path, {"p": ["A", "B", "C"], "q": ["C", "D", "A"]})
    with pytest.raises(kinspline.ReadError, match="cluster plate: marker 'E' is not in the file"):
        kinspline.fill_markers(path, {"plate": ["A", "B", "E"]})
    assert not (tmp_path / "out.c3d").exists()


def test_a_real_c3d_is_filled_as_the_command_line_fills_it(tmp_path, cli):
    from test_fill_markers import CASES, shared

    name, clusters, max_gap = CASES[1]  # the gappy OptiTrack sprint
    path = shared(name)
    mine, theirs = tmp_path / "python.c3d", tmp_path / "cli.c3d"
    out = kinspline.fill_markers(path, {c[0]: c for c in clusters}, max_gap=int(max_gap[:-1]), output=mine)
    args = [cli, "fill-markers", str(path), "--max-gap", max_gap, "-o", str(theirs)]
    for c in clusters:
        args += ["--cluster", ",".join(c)]
    subprocess.run(args, check=True, capture_output=True)
    assert mine.read_bytes() == theirs.read_bytes()
    assert out["filled"].sum() == sum(c["filled"] for c in out["clusters"].values()) > 0
    # Where the pose is measured through a marker's gap, the weight of the marker's own line:
    # one entry per cluster marker and gap length, each estimated from hidden runs.
    own = out["clusters"]["ArmL:Marker1"]["own_track"]
    assert own, "the sprint's ArmL cluster has gaps of one marker with a measured pose"
    for o in own:
        assert o["marker"].startswith("ArmL:Marker") and o["length"] >= 1 and o["runs"] >= 0
        weights = (o["rigid"], o["bridged"], o["line"])
        assert all(0.0 <= w <= 1.0 for w in weights) and abs(sum(weights) - 1.0) < 1e-12
    assert any(o["runs"] > 0 and o["line"] > 0.0 for o in own)
    assert any(o["runs"] > 0 and o["bridged"] > 0.0 for o in own)
    # Where the whole cluster is hidden throughout a gap: per gap length, one entry per cluster
    # marker with the weights of the bridged pose, the marker's own line and its own cubic.
    hidden = out["clusters"]["ArmL:Marker1"]["hidden_cluster"]
    assert hidden and len(hidden) % 4 == 0, "the sprint's ArmL cluster has gaps of the whole cluster"
    for h in hidden:
        assert h["marker"].startswith("ArmL:Marker") and h["length"] >= 1 and h["runs"] >= 0
        weights = (h["bridged"], h["line"], h["cubic"])
        assert all(0.0 <= w <= 1.0 for w in weights) and abs(sum(weights) - 1.0) < 1e-12
    assert any(h["runs"] > 0 for h in hidden)


def test_clusters_filled_together_may_bridge_a_gap_relative_to_each_other(tmp_path, cli):
    from test_fill_markers import CASES, shared

    name, clusters, max_gap = CASES[1]  # the gappy OptiTrack sprint, three clusters
    path = shared(name)
    named = {c[0]: c for c in clusters}
    together = kinspline.fill_markers(path, named, max_gap=int(max_gap[:-1]))
    alone = kinspline.fill_markers(path, named, max_gap=int(max_gap[:-1]), relative=False, output=tmp_path / "a.c3d")
    # Per cluster and length of its pose gaps: the choice, scored on hidden runs where another
    # cluster is measured throughout.
    for body, c in together["clusters"].items():
        assert c["relative"], f"{body} has pose gaps"
        for r in c["relative"]:
            assert r["length"] >= 1 and 0 <= r["gaps"] <= r["of"] and r["runs"] >= 0
            # A reference chosen for a length bridges only the gaps it is measured throughout.
            assert r["gaps"] == 0 or r["reference"] is not None
            assert r["reference"] is None or (r["reference"] in named and r["reference"] != body)
            if r["reference"] is not None:
                assert r["runs"] >= 5 and r["relative_error"] < r["own_error"]
            if r["runs"] > 0:
                assert r["compared_with"] in named and r["own_error"] > 0 and r["relative_error"] > 0
        assert alone["clusters"][body]["relative"] == []
    # Without relative bridging the file is the command line's with --no-relative.
    args = [cli, "fill-markers", str(path), "--max-gap", max_gap, "--no-relative", "-o", str(tmp_path / "b.c3d")]
    for c in clusters:
        args += ["--cluster", ",".join(c)]
    subprocess.run(args, check=True, capture_output=True)
    assert (tmp_path / "a.c3d").read_bytes() == (tmp_path / "b.c3d").read_bytes()


def _turn(axis, angle):
    """Rotation matrices (N, 3, 3) about a coordinate axis (0, 1, 2) by angles (N,)."""
    c, s = np.cos(angle), np.sin(angle)
    m = np.zeros(angle.shape + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[:, axis, axis] = 1.0
    m[:, i, i], m[:, i, j], m[:, j, i], m[:, j, j] = c, -s, s, c
    return m


def test_a_hidden_hand_is_bridged_relative_to_the_forearm(tmp_path):
    # A forearm swinging half a metre and turning ±1.2 rad at about 1 Hz; a hand on a slow hinge
    # 250 mm along it, hidden for 40 frames: the forearm carries it across.
    t = np.arange(600) / 100.0
    r_forearm = _turn(2, 1.2 * np.sin(6 * t)) @ _turn(0, 0.4 * np.cos(6 * t))
    d_forearm = np.stack([500 * np.sin(6 * t), 300 * np.cos(6 * t), 900 + 0 * t], axis=-1)
    r_hand = r_forearm @ _turn(2, 0.3 * np.sin(1.3 * t))
    d_hand = d_forearm + r_forearm @ np.array([250.0, 0.0, 0.0])
    forearm = np.einsum("fij,mj->fmi", r_forearm, BODY) + d_forearm[:, None, :]
    hand = np.einsum("fij,mj->fmi", r_hand, BODY) + d_hand[:, None, :]
    gap = slice(300, 340)
    hidden = hand.copy()
    hidden[gap] = np.nan
    labels = [f"F{i}" for i in range(4)] + [f"H{i}" for i in range(4)]
    path = tmp_path / "arm.trc"
    write_trc(path, t, np.concatenate([forearm, hidden], axis=1), labels)
    clusters = {"forearm": labels[:4], "hand": labels[4:]}
    together = kinspline.fill_markers(path, clusters, max_gap=40)
    alone = kinspline.fill_markers(path, clusters, max_gap=40, relative=False)
    [choice] = together["clusters"]["hand"]["relative"]
    assert (choice["length"], choice["reference"], choice["gaps"], choice["of"]) == (40, "forearm", 1, 1)
    assert choice["runs"] >= 5 and choice["relative_error"] < 0.1 * choice["own_error"]
    error = lambda out: np.linalg.norm(out["positions"][gap, 4:] - hand[gap], axis=-1).mean()
    assert error(together) < 0.1 * error(alone)
    assert together["filled"][gap, 4:].all() and not together["filled"][:, :4].any()
