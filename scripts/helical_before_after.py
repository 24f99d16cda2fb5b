#!/usr/bin/env python3
"""The paper preset's translation error before and after the helical-translation fix (issue 18).

Usage:
    git show a1d4998:docs/validation.md > before.md
    ONLY=paper,time-aware-helical,time-aware PEERS=0 scripts/validation.sh > after.md
    python3 scripts/helical_before_after.py before.md after.md

`before.md` is this page as it stood at commit a1d4998 (the tables of the code before the fix);
`after.md` is the same study (K = 5) rerun on the current code. Prints a Markdown table.
"""
import sys


def sections(path, start=None):
    text = open(path, encoding="utf-8").read()
    if start:
        text = text[text.index(start):]
    out, cur = [], None
    for line in text.splitlines():
        if line.startswith("### "):
            cur = {"name": line[4:]}
            out.append(cur)
        elif cur is not None and line.startswith("| ") and not line.startswith(("| configuration", "|---")):
            cells = [c.strip() for c in line.strip("|").split("|")]
            cur[cells[0]] = cells
    return out


def mean(cell):
    return float(cell.split("±")[0])


def main():
    before = sections(sys.argv[1], "## Results")[:8]
    after = sections(sys.argv[2])[:8]
    print("| recording | paper, before | paper, after | time-aware-helical, before | after | time-aware (direct) | paper after / direct |")
    print("|---|---|---|---|---|---|---|")
    for b, a in zip(before, after):
        pb, pa = b["paper"][2], a["paper"][2]
        hb, ha = b["time-aware-helical"][2], a["time-aware-helical"][2]
        d = a["time-aware"][2]
        print(f"| {a['name']} | {pb} | {pa} | {hb} | {ha} | {d} | {mean(pa) / mean(d):.1f}× |")


if __name__ == "__main__":
    main()
