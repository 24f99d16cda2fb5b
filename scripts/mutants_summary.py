#!/usr/bin/env python3
"""Counts and cost per mutant of a mutation-testing run of scripts/mutants.sh (issue 17).

    scripts/mutants_summary.py RUN_DIR [RECHECK_DIR ...]

RUN_DIR is a quick pass's output (e.g. target/mutants-sample), the RECHECK_DIRs the outputs of
its rechecks (`scripts/mutants.sh recheck`, each with a recheck.tsv; default: every
RUN_DIR-recheck* directory). A mutant the quick pass missed counts as caught if a recheck caught
it, and as missed only if the whole suite missed it too. Times are cargo-mutants' phase durations
(outcomes.json) and the recheck's own, in seconds.
"""
import csv
import glob
import json
import os
import statistics as st
import sys


def stats(xs):
    if not xs:
        return "-"
    return f"median {st.median(xs):.1f}, mean {st.mean(xs):.1f}, max {max(xs):.1f} (n = {len(xs)})"


def main():
    run = sys.argv[1].rstrip("/")
    rechecks = sys.argv[2:] or sorted(glob.glob(run + "-recheck*"))
    with open(os.path.join(run, "mutants.out", "outcomes.json")) as f:
        j = json.load(f)
    quick = []
    for o in j["outcomes"]:
        if o["scenario"] == "Baseline":
            continue
        ph = {p["phase"]: p["duration"] for p in o["phase_results"]}
        quick.append((o["scenario"]["Mutant"]["name"], o["summary"], ph))
    counts = {}
    for _, s, _ in quick:
        counts[s] = counts.get(s, 0) + 1
    print(f"{run}: {j['total_mutants']} mutants listed, {len(quick)} tried")
    print("  quick pass:", counts)
    print("  build:", stats([ph["Build"] for _, _, ph in quick if "Build" in ph]))
    print("  test: ", stats([ph["Test"] for _, _, ph in quick if "Test" in ph]))
    total = [sum(ph.values()) for _, _, ph in quick]
    print("  total:", stats(total), f"sum {sum(total) / 60:.1f} min")
    results = {}
    for d in rechecks:
        p = os.path.join(d, "recheck.tsv")
        if not os.path.exists(p):
            continue
        with open(p) as f:
            rows = list(csv.DictReader(f, delimiter="\t"))
        full = [r for r in rows if "quick recheck" not in (r["failed"] or "") and "(run:" not in (r["failed"] or "")]
        print(f"  recheck {d}: {len(rows)} rows")
        if full and not d.endswith("quick"):
            print("    build:", stats([float(r["build_s"]) for r in full]))
            print("    test: ", stats([float(r["test_s"]) for r in full]))
        for r in rows:
            results.setdefault(r["mutant"], (r["outcome"], r["failed"] or "", d))
    final = dict(counts)
    final["MissedMutant"] = 0
    for n, s, _ in quick:
        if s != "MissedMutant":
            continue
        outcome, failed, d = results.get(n, ("not rechecked", "", ""))
        print(f"    {outcome:14} {n}  {failed}")
        key = {"caught": "CaughtMutant", "missed": "MissedMutant", "timeout": "Timeout"}.get(outcome, "NotRechecked")
        final[key] = final.get(key, 0) + 1
    print("  after the recheck:", final)


main()
