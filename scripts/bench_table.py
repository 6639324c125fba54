#!/usr/bin/env python3
"""Prints the README's speed table from results/bench/*.csv (written by
`make bench`, each with its peer measured in the same run), so every speed
claim in README.md is regenerated from those files:

    python3 scripts/bench_table.py results/bench > /tmp/speed.md

Whole-clip rows: each o2a implementation beside onnxruntime on the same
weights and input, with the ratio o2a / onnxruntime (below 1: o2a faster).
"""
import csv
import os
import sys

root = sys.argv[1] if len(sys.argv) > 1 else "results/bench"


def rows(name):
    p = os.path.join(root, name)
    if not os.path.exists(p):
        return []
    with open(p) as f:
        return list(csv.DictReader(f))


print("| network, case | implementation | median s | onnxruntime s (same run) | ratio o2a / onnxruntime |")
print("|---|---|---:|---:|---:|")
for name, label in [("c3d.csv", "C3D paper profile"), ("i3d.csv", "I3D Kinetics-400")]:
    r = rows(name)
    peer = {x["case"]: float(x["median_secs"]) for x in r if x["impl"].startswith("onnxruntime")}
    for x in r:
        if x["impl"].startswith("o2a") and x["case"].startswith("clip_"):
            s = float(x["median_secs"])
            p = peer.get(x["case"])
            ratio = f"{s / p:.2f}" if p else "—"
            ps = f"{p:.3f}" if p else "—"
            print(f"| {label}, {x['case']} ({x['shape']}) | {x['impl']} | {s:.3f} | {ps} | {ratio} |")
env = rows("env.csv")
peer = {x["case"]: float(x["us_per_env_step"]) for x in env if x["impl"].startswith("mujoco-python")}
for x in env:
    if x["impl"].startswith("o2a"):
        s = float(x["us_per_env_step"])
        p = peer.get(x["case"])
        print(f"| simulator, {x['case']} ({x['task']} {x['shift']}) | {x['impl']} | {s / 1e6:.6f} | {p / 1e6:.6f} (MuJoCo Python) | {s / p:.2f} |")
serve = rows("serve.csv")
local = {x["method"]: float(x["median_secs"]) for x in serve if x["impl"] == "in-process"}
for x in serve:
    if x["impl"] != "o2a-serve":
        continue
    what = f"{x['method']}, {x['frames']} frames of {x['size']}x{x['size']}"
    s = float(x["median_secs"])
    if x["case"] == "reward_latency":
        p = local.get(x["method"])
        print(f"| reward service, one reward over HTTP ({what}) | o2a-serve | {s:.4f} | {p:.4f} (in-process reward) | {s / p:.2f} |")
    elif x["case"].startswith("throughput"):
        unit = "rewards" if x["case"] == "throughput_rewards" else "requests"
        print(f"| reward service, {x['clients']} clients at once ({what}) | o2a-serve | {s:.4f} per {unit[:-1]} | {float(x['per_sec']):.1f} {unit}/s | — |")
for x in rows("ddpg.csv"):
    print(f"| DDPG / rewards, {x['case']} | o2a | {float(x['ms']) / 1e3:.4f} | — (no peer) | — |")
