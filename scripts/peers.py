#!/usr/bin/env python3
"""Peers on the same held-out frames as `kinspline validate`.

Reads a kinspline pose table (time, qw, qx, qy, qz, x, y, z, optional body), keeps every K-th
pose and the last (the same decimation as `kinspline validate --decimate K`), interpolates the
held-out instants with

  * scipy's RotationSpline (rotation) + CubicSpline (translation, not-a-knot),
  * piecewise slerp (scipy Slerp) + linear translation,
  * numpy-quaternion's squad (rotation) + CubicSpline (translation),

and prints the mean ± SD of the rotation error (geodesic angle, degrees) and of the translation
error (distance of the body origins, in the table's units).

Install the measured versions with:  pip install -r scripts/requirements.txt
Usage:  python3 scripts/peers.py GOLD.csv --decimate 5 [--json OUT.json]
"""
import argparse
import csv
import json
import sys

import numpy as np
import quaternion  # numpy-quaternion
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline, Slerp


def read(path):
    bodies = {}
    with open(path, newline="", encoding="utf-8-sig") as f:
        for row in csv.DictReader(f):
            b = bodies.setdefault(row.get("body"), {"t": [], "q": [], "p": []})
            b["t"].append(float(row["time"]))
            b["q"].append([float(row[k]) for k in ("qx", "qy", "qz", "qw")])  # scipy: scalar last
            b["p"].append([float(row[k]) for k in ("x", "y", "z")])
    return {k: {n: np.array(v) for n, v in b.items()} for k, b in bodies.items()}


def decimate(n, k):
    keys = list(range(0, n, k))
    if keys[-1] != n - 1:
        keys.append(n - 1)
    held = [i for i in range(n) if i not in set(keys)]
    return np.array(keys), np.array(held)


def errors(r_gold, p_gold, r_pred, p_pred):
    rot = np.degrees((r_gold.inv() * r_pred).magnitude())
    tra = np.linalg.norm(p_gold - p_pred, axis=1)
    return rot, tra


def run(body, k):
    t, q, p = body["t"], body["q"], body["p"]
    keys, held = decimate(len(t), k)
    tk, th = t[keys], t[held]
    rk = Rotation.from_quat(q[keys])
    r_gold, p_gold = Rotation.from_quat(q[held]), p[held]
    out = {}
    pos_cubic = CubicSpline(tk, p[keys], axis=0)(th)
    out["scipy RotationSpline + CubicSpline"] = errors(r_gold, p_gold, RotationSpline(tk, rk)(th), pos_cubic)
    lin = np.stack([np.interp(th, tk, p[keys][:, c]) for c in range(3)], axis=1)
    out["slerp + linear"] = errors(r_gold, p_gold, Slerp(tk, rk)(th), lin)
    qk = quaternion.from_float_array(q[keys][:, [3, 0, 1, 2]])
    qk = quaternion.unflip_rotors(qk)
    sq = quaternion.squad(qk, tk, th)
    sq_xyzw = quaternion.as_float_array(sq)[:, [1, 2, 3, 0]]
    out["numpy-quaternion squad + CubicSpline"] = errors(r_gold, p_gold, Rotation.from_quat(sq_xyzw), pos_cubic)
    return len(t), len(keys), len(held), out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("gold")
    ap.add_argument("--decimate", "-k", type=int, required=True)
    ap.add_argument("--json")
    ap.add_argument("--markdown", action="store_true", help="print Markdown table rows")
    a = ap.parse_args()
    results = []
    for name, body in read(a.gold).items():
        n, nk, nh, out = run(body, a.decimate)
        if not a.markdown:
            print(f"{'body ' + name + ': ' if name else ''}{n} poses, {nk} keys, {nh} held out")
        for method, (rot, tra) in out.items():
            if a.markdown:
                print(f"| {method} | {rot.mean():.4f} ± {rot.std(ddof=1):.4f} | {tra.mean():.4g} ± {tra.std(ddof=1):.4g} | | | | | |")
            else:
                print(f"  {method:<40} rotation {rot.mean():.4f} ± {rot.std(ddof=1):.4f}°   translation {tra.mean():.6g} ± {tra.std(ddof=1):.6g}")
            results.append({"body": name, "method": method, "rotation_deg_mean": rot.mean(), "rotation_deg_sd": rot.std(ddof=1),
                            "translation_mean": tra.mean(), "translation_sd": tra.std(ddof=1)})
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
