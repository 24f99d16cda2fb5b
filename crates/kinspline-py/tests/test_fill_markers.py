"""`kinspline fill-markers` read back by an independent C3D library (issue 15, item 4): ezc3d
reads the file written from each shared C3D recording and finds the input's labels, rates,
frame counts, parameters, events and analog data, every untouched point sample bit for bit, and
the filled samples where kinspline says it put them (its `--list`), marked (residual 0) and
listed in the KINSPLINE parameter group."""

from __future__ import annotations

import csv
import os
import struct
import subprocess

import numpy as np
import pytest

from conftest import REPO

ezc3d = pytest.importorskip("ezc3d")

DATA = REPO.parent / "shared" / "data"

# (file, clusters, --max-gap): the gappy clusters of each recording (../shared/data/README.md).
CASES = [
    (
        "kineticstoolkit/kinematics_racing_propulsion.c3d",
        [
            ["GloveR1", "GloveR2", "GloveR3"],
            ["ScapulaR1", "ScapulaR2", "ScapulaR3"],
            ["ScapulaL1", "ScapulaL2", "ScapulaL3"],
            ["ForearmL1", "ForearmL2", "ForearmL3"],
        ],
        "20f",
    ),
    (
        "kineticstoolkit/kinematics_basket_sprint.c3d",
        [
            [f"ArmL:Marker{i}" for i in range(1, 5)],
            [f"SWL:Marker{i}" for i in range(1, 5)],
            [f"WheelchairL:Marker{i}" for i in range(1, 5)],
        ],
        "40f",
    ),
    (
        "ezc3d-testfiles/Vicon.c3d",
        [
            [
                f"boite:{m}"
                for m in [
                    "gauche_ext",
                    "gauche_int",
                    "droite_int",
                    "droite_ext",
                    "avant_gauche",
                    "avant_droit",
                    "arriere_droit",
                    "arriere_gauche",
                ]
            ],
            [f"Daphnee:{m}" for m in ["INDEX", "LASTC", "MEDH", "LATH"]],
            [f"Daphnee:{m}" for m in ["LARMm", "LARMl", "LARM_elb", "LARM_ant"]],
        ],
        "10f",
    ),
]


def shared(name):
    p = DATA / name
    if not p.exists():
        if os.environ.get("KINSPLINE_REQUIRE_SHARED_DATA") == "1":
            raise AssertionError(f"KINSPLINE_REQUIRE_SHARED_DATA=1 but {p} does not exist")
        pytest.skip(f"the shared recordings are not at {p}")
    return p


def missing(points, residuals):
    """kinspline's rule (and the shared data's conventions): NaN, residual < 0, or (0, 0, 0)."""
    xyz = points[:3]
    return np.isnan(xyz).any(axis=0) | (residuals[0] < 0) | (xyz == 0).all(axis=0)


def same(a, b):
    """Equal values, NaN equal to NaN, for parameter values of any type."""
    if isinstance(a, list) or isinstance(b, list):
        return list(a) == list(b)
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind in "fc" and b.dtype.kind in "fc":
        return a.shape == b.shape and np.array_equal(a, b, equal_nan=True)
    return a.shape == b.shape and np.array_equal(a, b)


@pytest.mark.parametrize("name,clusters,max_gap", CASES, ids=[c[0].split("/")[1] for c in CASES])
def test_ezc3d_reads_the_filled_file_as_kinspline_wrote_it(tmp_path, cli, name, clusters, max_gap):
    src = shared(name)
    before = src.read_bytes()
    out = tmp_path / "filled.c3d"
    listing = tmp_path / "filled.csv"
    args = [str(cli), "fill-markers", str(src), "--max-gap", max_gap, "-o", str(out), "--list", str(listing)]
    for c in clusters:
        args += ["--cluster", ",".join(c)]
    run = subprocess.run(args, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert src.read_bytes() == before, "the input is unchanged"

    a = ezc3d.c3d(str(src), extract_forceplat_data=False)
    b = ezc3d.c3d(str(out), extract_forceplat_data=False)

    # Header: points, analogs, frame range, rates, events.
    for part in ["points", "analogs"]:
        for key in ["size", "frame_rate", "first_frame", "last_frame"]:
            assert a["header"][part][key] == b["header"][part][key], (part, key)
    assert a["header"]["events"] == b["header"]["events"]

    # Every parameter of the input, unchanged (POINT:DATA_START moves with a grown section).
    for group, params in a["parameters"].items():
        for pname, p in params.items():
            if pname.startswith("__") or (group, pname) == ("POINT", "DATA_START"):
                continue
            q = b["parameters"][group][pname]
            assert same(p["value"], q["value"]), (group, pname)
            assert p["type"] == q["type"], (group, pname)
    assert set(b["parameters"]) == set(a["parameters"]) | {"KINSPLINE"}
    assert b["parameters"]["POINT"]["LABELS"]["value"] == a["parameters"]["POINT"]["LABELS"]["value"]
    assert same(b["parameters"]["POINT"]["RATE"]["value"], a["parameters"]["POINT"]["RATE"]["value"])
    assert same(b["parameters"]["POINT"]["SCALE"]["value"], a["parameters"]["POINT"]["SCALE"]["value"])

    # Analog data: byte for byte.
    assert a["data"]["analogs"].shape == b["data"]["analogs"].shape
    assert a["data"]["analogs"].tobytes() == b["data"]["analogs"].tobytes()

    # The filled samples: the KINSPLINE group's runs, kinspline's listing, and the data agree.
    k = b["parameters"]["KINSPLINE"]
    runs = np.concatenate(
        [np.asarray(k[n]["value"]).reshape(3, -1).T for n in sorted(k, key=lambda n: (len(n), n)) if n.startswith("FILL_RUNS")]
    )
    # The runs count in the file's frame numbers: from TRIAL:ACTUAL_START_FIELD when the file
    # has it (low word first), else from the header's first frame (word 4; these files are
    # Intel). ezc3d's own first_frame is 0-based and cannot tell a header 0 from a 1.
    trial = a["parameters"].get("TRIAL", {})
    if "ACTUAL_START_FIELD" in trial:
        w = np.asarray(trial["ACTUAL_START_FIELD"]["value"]).astype(int)
        first = int(w[0]) + (int(w[1]) << 16 if len(w) > 1 else 0)
    else:
        first = struct.unpack("<H", before[6:8])[0]
    filled = np.zeros(a["data"]["points"].shape[1:], dtype=bool)
    for point, f0, f1 in runs.astype(int):
        filled[point - 1, f0 - first : f1 - first + 1] = True
    labels = a["parameters"]["POINT"]["LABELS"]["value"]
    with open(listing) as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == filled.sum() == int(k["FILLED"]["value"][0]) > 0
    pa, pb = a["data"]["points"], b["data"]["points"]
    ra, rb = a["data"]["meta_points"]["residuals"], b["data"]["meta_points"]["residuals"]
    for r in rows:
        f, p = int(r["frame"]), labels.index(r["label"])
        assert filled[p, f], r
        want = np.array([float(r["x"]), float(r["y"]), float(r["z"])], dtype=np.float32).astype(np.float64)
        np.testing.assert_array_equal(pb[:3, p, f], want)
    # Filled: missing before, present after with residual 0; no cluster marker left out.
    was_missing = missing(pa, ra)
    assert was_missing[filled].all()
    assert not missing(pb, rb)[filled].any()
    assert (rb[0][filled] == 0).all()
    # Untouched: every other sample, coordinates, residuals and camera masks, bit for bit.
    keep = ~filled
    assert pa[:, keep].tobytes() == pb[:, keep].tobytes()
    assert ra[:, keep].tobytes() == rb[:, keep].tobytes()
    ca, cb = a["data"]["meta_points"]["camera_masks"], b["data"]["meta_points"]["camera_masks"]
    assert ca[:, keep].tobytes() == cb[:, keep].tobytes()
    # Only cluster markers were filled.
    in_cluster = {labels.index(m) for c in clusters for m in c}
    assert set(np.nonzero(filled.any(axis=1))[0]) <= in_cluster
