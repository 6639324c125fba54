#!/usr/bin/env python3
"""Prints README.md's leaderboard table from reports/leaderboard.md (the
report `o2a report` writes from results/leaderboard), so the README's
figures, its seconds per clip included, are copied by code, not by hand.

Usage: python3 scripts/readme_leaderboard.py [reports/leaderboard.md]
"""
import sys


def main(path):
    lines = open(path, encoding="utf-8").read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("| rank | extractor |"))
    head = [c.strip() for c in lines[start].strip("|").split("|")]
    col = {name: i for i, name in enumerate(head)}
    ari = [n for n in head if n.startswith("ARI ")]
    print("| rank | extractor | score: mean ρ [95%] | ρ, simulator's demo | ρ, real thesis demos | "
          + "ARI " + " / ".join(a[4:] for a in ari) + " | s per clip |")
    print("|---:|---|---:|---:|---:|---:|---:|")
    for l in lines[start + 2:]:
        if not l.startswith("|"):
            break
        c = [x.strip() for x in l.strip("|").split("|")]
        first = lambda name: c[col[name]].split(" [")[0]
        aris = " / ".join(c[col[a]].split(" ±")[0] for a in ari)
        print(f"| {c[col['rank']]} | {c[col['extractor']]} | {c[col['score (mean ρ)']]} | "
              f"{first('ρ, simulator demo')} | {first('ρ, real demos')} | {aris} | "
              f"{c[col['seconds per clip']]} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "reports/leaderboard.md")
