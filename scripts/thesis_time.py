#!/usr/bin/env python3
"""How long the committed runs that `make thesis` regenerates took: the
wall time of each (run.json's `started` to `finished`), summed per group of
runs, beside the total. Runs that were resumed (run.json `resumed` > 0) span
sessions and are left out of the sums and listed.

The committed runs ran on more than one machine and some beside other jobs,
so the sum is an estimate of `make thesis`'s time, not a measurement of it
(`make thesis` prints that when it finishes).

usage: scripts/thesis_time.py [results]
"""
import datetime as dt
import json
import os
import re
import subprocess
import sys

root = sys.argv[1] if len(sys.argv) > 1 else "results"
here = os.path.dirname(os.path.abspath(__file__))
out = subprocess.run(
    ["make", "-n", "thesis", "O2A=o2a"],
    cwd=os.path.join(here, ".."),
    capture_output=True,
    text=True,
    check=True,
).stdout
named = sorted(set(re.findall(r"experiments/([A-Za-z0-9_]+)\.yaml", out)))

GROUPS = [
    ("Chapter 4, learned from the simulator's demonstration (sim-simdemo)", r"^sim_.*_simdemo$"),
    ("§4.3.5, the two pre-training sets (sim-pretraining)", r"^sim_.*_(narrow|generic)$"),
    ("reach under V with other networks (sim-networks)", r"^sim_reach_V_"),
    ("Chapter 4 from the real demonstrations (sim-reach, sim-push, sim-layout)", r"^sim_"),
    ("§4.4 in simulation, STO (real-robot)", r"^real_"),
    ("pre-training (pretrain, table-4.7, pretrain-onednn)", r"^pretrain_"),
    ("Chapter 3 and the rest (table-3.6, table-3.9, fig-6.2, fig-4.18)", r""),
]


def minutes(meta):
    t = [dt.datetime.fromisoformat(meta[k].replace("Z", "+00:00")) for k in ("started", "finished")]
    return (t[1] - t[0]).total_seconds() / 60


sums = {g: [0.0, 0] for g, _ in GROUPS}
resumed, absent = [], []
for name in named:
    p = os.path.join(root, name, "seed0", "run.json")
    if not os.path.exists(p):
        absent.append(name)
        continue
    meta = json.load(open(p))
    if meta.get("resumed", 0) > 0:
        resumed.append(name)
        continue
    for g, pat in GROUPS:
        if re.search(pat, name):
            sums[g][0] += minutes(meta)
            sums[g][1] += 1
            break

print("| runs | committed runs timed | minutes |")
print("|---|---:|---:|")
for g, _ in GROUPS:
    m, n = sums[g]
    print(f"| {g} | {n} | {m:.0f} |")
total = sum(m for m, _ in sums.values())
print(f"| total | {sum(n for _, n in sums.values())} | {total:.0f} ({total / 60:.1f} h) |")
if resumed:
    print(f"\nresumed, so not timed: {', '.join(resumed)}")
if absent:
    print(f"\nnot committed: {', '.join(absent)}")
