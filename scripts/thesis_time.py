#!/usr/bin/env python3
"""How long the committed runs that `make thesis` regenerates took: the
wall time of each (run.json's `started` to `finished`), summed per group of
runs, beside the total. Runs that were resumed (run.json `resumed` > 0) span
sessions and are left out of the sums and listed.

The committed runs ran on more than one machine and some beside other jobs,
so the sum is an estimate of `make thesis`'s time, not a measurement of it
(`make thesis` prints that when it finishes).

Below the table, the time of the DDPG updates alone: the updates the sim
runs make (one per step once the buffer holds a batch, Algorithm 1; counted
from each committed run's episodes.csv, trajectories.csv and config.yaml)
times the time of one update that `o2a bench ddpg` measured
(results/bench/ddpg.csv, Table 4.4's sizes). An update runs on one thread
(o2a-learners' gemm calls take no parallelism) and a sim run trains
`sim.threads` units at once, so that time is divided by the bench's core
count: the least the updates could take if every core did nothing else.
Simulating, rendering and the rewards' networks come on top of it.

Then the runs under several seeds (README, "Several seeds"): per group and
task, the seeds committed, the commits of the seeds beyond 0, and the time
of a run.

usage: scripts/thesis_time.py [results]
"""
import csv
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
# The seeds beyond a file's own that `make thesis` runs it under: a line
# `for s in "--seed 1" "--seed 2"; do for f in experiments/....yaml ...`.
asked = {n: {0} for n in named}
for line in out.splitlines():
    for n in re.findall(r"experiments/([A-Za-z0-9_]+)\.yaml", line):
        asked[n] |= {int(x) for x in re.findall(r'"--seed ([0-9]+)"', line)}

GROUPS = [
    ("The extra seeds (sim-seeds: reach, push, the layouts, both from the simulator's demonstration, the networks, the pre-training sets, STO)", r" seed[1-9][0-9]*$"),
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


def seeds(name):
    """The seeds of an experiment: those `make thesis` runs it under
    (sim-seeds' `--seed N` beside the file's own 0) and any other committed
    run folder `seed<N>`, seed 0 first."""
    d = os.path.join(root, name)
    found = [int(f[4:]) for f in os.listdir(d) if re.fullmatch(r"seed[0-9]+", f)] if os.path.isdir(d) else []
    return sorted(set(found) | asked.get(name, {0}))


sums = {g: [0.0, 0] for g, _ in GROUPS}
machines = {}
resumed, absent = [], []
# run.json of each complete run: {experiment: {seed: meta}}.
complete = {}
for name, seed in [(n, s) for n in named for s in seeds(n)]:
    p = os.path.join(root, name, f"seed{seed}", "run.json")
    experiment = name
    if seed != 0:
        name = f"{name} seed{seed}"
    if not os.path.exists(p):
        absent.append(name)
        continue
    meta = json.load(open(p))
    if meta.get("status") != "complete":
        absent.append(f"{name} ({meta.get('status')})")
        continue
    complete.setdefault(experiment, {})[seed] = meta
    # run.json names its machines since 2026-12-24; a run on two kinds of
    # machine is a mixture of their floating point (README, "Using it").
    kind = " then ".join(meta.get("machines", [])) or "not recorded"
    machines[kind] = machines.get(kind, 0) + 1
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

# The runs under more than one seed, per group and task: which seeds are
# committed, the commits that computed the seeds beyond 0, and how long a
# run took (run.json; some shared the cores with a build or the tests).
several = {}
for name, metas in complete.items():
    if len(metas) < 2:
        continue
    group = next(g for g, pat in GROUPS[1:] if re.search(pat, name))
    task = re.match(r"^sim_(reach|push)_", name)
    key = (group, task.group(1) if task else "")
    row = several.setdefault(key, {"files": 0, "seeds": {}, "commits": [], "secs": []})
    row["files"] += 1
    for x, meta in sorted(metas.items()):
        row["seeds"][x] = row["seeds"].get(x, 0) + 1
        if x > 0 and meta["git_commit"][:7] not in row["commits"]:
            row["commits"].append(meta["git_commit"][:7])
        if x > 0 and meta.get("resumed", 0) == 0:
            row["secs"].append(minutes(meta) * 60)
if several:
    print("\n| runs under several seeds | task | files | seed (files) | commits of seeds 1+ | seconds a run, seeds 1+ (median) |")
    print("|---|---|---:|---|---|---|")
    order = [g for g, _ in GROUPS]
    for (g, task), r in sorted(several.items(), key=lambda kv: (order.index(kv[0][0]), kv[0][1] != "reach")):
        secs = sorted(r["secs"])
        mid = secs[len(secs) // 2] if secs else 0
        span = f"{secs[0]:.0f}-{secs[-1]:.0f} ({mid:.0f})" if secs else "—"
        seeds_ = ", ".join(f"{x} ({n})" for x, n in sorted(r["seeds"].items()))
        print(f"| {g} | {task or '—'} | {r['files']} | {seeds_} | {', '.join(r['commits'])} | {span} |")
print("\n| machine (run.json) | committed runs |")
print("|---|---:|")
for kind, n in sorted(machines.items()):
    print(f"| {kind} | {n} |")
if resumed:
    print(f"\nresumed, so not timed: {', '.join(resumed)}")
if absent:
    print(f"\nnot committed, so not timed (make thesis computes them): {', '.join(absent)}")


def field(text, indent, key):
    """A scalar of o2a's resolved config.yaml: `key` at `indent` spaces."""
    m = re.search(rf"^{' ' * indent}{key}: (\S+)$", text, re.M)
    return m.group(1) if m else None


bench = os.path.join(root, "bench", "ddpg.csv")
if os.path.exists(bench):
    rows = {r["case"]: r for r in csv.DictReader(open(bench))}
    row = rows["ddpg_update_400_300_batch64"]
    updates, sim_runs = 0, 0
    for name, seed in [(n, s) for n in named for s in seeds(n)]:
        run = os.path.join(root, name, f"seed{seed}")
        if not os.path.exists(os.path.join(run, "trajectories.csv")):
            continue  # not finished
        text = open(os.path.join(run, "config.yaml")).read()
        if field(text, 0, "kind") != "sim":
            continue
        # Steps per episode as the run took them: a recorded path
        # (trajectories.csv) holds its start and one point per step.
        paths = csv.DictReader(open(os.path.join(run, "trajectories.csv")))
        steps = max(int(p["step"]) for p in paths)
        batch = int(field(text, 4, "batch_size"))
        per_step = int(field(text, 4, "updates_per_step"))
        # One row per episode a unit (a method's run) learned from.
        episodes = list(csv.DictReader(open(os.path.join(run, "episodes.csv"))))
        units = {(e["method"], e["run"]) for e in episodes}
        # Algorithm 1 starts updating once the buffer holds one batch.
        updates += len(episodes) * steps * per_step - len(units) * (batch - 1) * per_step
        sim_runs += 1
    ms, cores = float(row["ms"]), int(row["threads"])
    updates_min = updates * ms / cores / 6e4
    print(
        f"\nDDPG updates alone: the {sim_runs} sim runs make {updates}; at {ms:.2f} ms each "
        f"({bench}), one per core on {cores} cores, they take {updates_min:.0f} min "
        f"({updates_min / 60:.1f} h) before any simulating, rendering or reward network"
    )
