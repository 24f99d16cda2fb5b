#!/usr/bin/env python3
"""Peers on the same held-out frames as `kinspline validate`.

Reads a kinspline pose table (time, qw, qx, qy, qz, x, y, z, optional body), keeps every K-th
pose and the last (the same decimation as `kinspline validate --decimate K`), interpolates the
held-out instants with

  * scipy's RotationSpline (rotation) + CubicSpline (translation, not-a-knot),
  * piecewise slerp (scipy Slerp) + linear translation,
  * numpy-quaternion's squad (rotation) + CubicSpline (translation),
  * the `splines` library's Catmull–Rom (splines.quaternion.CatmullRom for the rotation,
    splines.CatmullRom for the translation, both on the real parameter, natural ends),

and prints the mean ± SD of the rotation error (geodesic angle, degrees) and of the translation
error (distance of the body origins, in the table's units).

Install the measured versions with:  pip install -r scripts/requirements.txt
Usage:  python3 scripts/peers.py GOLD.csv (--decimate 5 | --leave-one-out) [--json OUT.json]
        [--ledger LEDGER.csv --family NAME]

--leave-one-out predicts each interior pose from all the others (static scans). --ledger
replaces the rows of family NAME in LEDGER.csv (written atomically; the other families' rows
are kept) with each method's errors pooled over all bodies.
"""
import argparse
import csv
import json
import os
import sys
import tempfile

import numpy as np
import quaternion  # numpy-quaternion
import splines
import splines.quaternion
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


def predict(tk, rk_xyzw, pk, th):
    """Every peer's prediction at th from the keys: {method: (Rotation, positions)}."""
    rk = Rotation.from_quat(rk_xyzw)
    out = {}
    pos_cubic = CubicSpline(tk, pk, axis=0)(th)
    out["scipy RotationSpline + CubicSpline"] = (RotationSpline(tk, rk)(th), pos_cubic)
    lin = np.stack([np.interp(th, tk, pk[:, c]) for c in range(3)], axis=1)
    out["slerp + linear"] = (Slerp(tk, rk)(th), lin)
    qk = quaternion.from_float_array(rk_xyzw[:, [3, 0, 1, 2]])
    qk = quaternion.unflip_rotors(qk)
    sq = quaternion.squad(qk, tk, th)
    sq_xyzw = quaternion.as_float_array(sq)[:, [1, 2, 3, 0]]
    out["numpy-quaternion squad + CubicSpline"] = (Rotation.from_quat(sq_xyzw), pos_cubic)
    uq = [splines.quaternion.UnitQuaternion.from_unit_xyzw(q) for q in rk_xyzw]
    cr_r = splines.quaternion.CatmullRom(uq, grid=list(tk)).evaluate(list(th))
    cr_p = splines.CatmullRom(pk, grid=list(tk)).evaluate(th)
    out["splines Catmull-Rom"] = (Rotation.from_quat([q.xyzw for q in cr_r]), np.asarray(cr_p))
    return out


def run(body, k):
    """Errors of every peer: decimation by k, or leave-one-out when k is None."""
    t, q, p = body["t"], body["q"], body["p"]
    folds = []
    if k is None:
        for j in range(1, len(t) - 1):
            keys = np.array([i for i in range(len(t)) if i != j])
            folds.append((keys, np.array([j])))
    else:
        folds.append(decimate(len(t), k))
    acc = {}
    for keys, held in folds:
        preds = predict(t[keys], q[keys], p[keys], t[held])
        for method, (r, pos) in preds.items():
            rot, tra = errors(Rotation.from_quat(q[held]), p[held], r, pos)
            a = acc.setdefault(method, ([], []))
            a[0].extend(rot)
            a[1].extend(tra)
    out = {m: (np.array(r), np.array(x)) for m, (r, x) in acc.items()}
    nkeys = len(folds[0][0])
    nheld = sum(len(h) for _, h in folds)
    return len(t), nkeys, nheld, out


def write_ledger(path, family, pooled):
    """Replaces family's rows of the ledger CSV (atomically), keeping every other row."""
    header = "family,method,rotation_deg_mean,translation_mean,count"
    rows = []
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        if lines and lines[0] != header:
            sys.exit(f"{path}:1: not a peers ledger (header {lines[0]!r})")
        rows = [line for line in lines[1:] if line and line.split(",")[0] != family]
    for method, (rot, tra) in pooled.items():
        rows.append(f"{family},{method},{rot.mean():.10g},{tra.mean():.10g},{len(rot)}")
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".ledger-")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write("\n".join([header] + rows) + "\n")
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("gold")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--decimate", "-k", type=int)
    g.add_argument("--leave-one-out", action="store_true")
    ap.add_argument("--json")
    ap.add_argument("--ledger", help="ledger CSV whose rows of --family are replaced")
    ap.add_argument("--family", help="family name for --ledger")
    ap.add_argument("--markdown", action="store_true", help="print Markdown table rows")
    a = ap.parse_args()
    if bool(a.ledger) != bool(a.family):
        ap.error("--ledger and --family go together")
    results = []
    pooled = {}
    for name, body in read(a.gold).items():
        n, nk, nh, out = run(body, None if a.leave_one_out else a.decimate)
        for method, (rot, tra) in out.items():
            pr = pooled.setdefault(method, (np.empty(0), np.empty(0)))
            pooled[method] = (np.concatenate([pr[0], rot]), np.concatenate([pr[1], tra]))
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
    if a.ledger:
        write_ledger(a.ledger, a.family, pooled)


if __name__ == "__main__":
    sys.exit(main())
