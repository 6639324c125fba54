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
# `serve`: only the reward service's table (results/bench/serve.csv, from
# `o2a bench serve`), which the README gives in its own section.
# `peak`: only the f32 timings against this machine's FMA peak
# (results/bench/peak.csv, from `o2a bench peak`).
only_serve = len(sys.argv) > 2 and sys.argv[2] == "serve"
only_peak = len(sys.argv) > 2 and sys.argv[2] == "peak"
# `batch`: only each o2a batch row's seconds per clip over its single clip's
# (issue 16: a batch at least as efficient per clip). CSVs written since
# `time_alternating` (crates/o2a-model/src/bench.rs) time the two in
# alternation; older ones timed all single clips, then all batches.
only_batch = len(sys.argv) > 2 and sys.argv[2] == "batch"


def rows(name):
    p = os.path.join(root, name)
    if not os.path.exists(p):
        return []
    with open(p) as f:
        return list(csv.DictReader(f))


def serve_table():
    serve = rows("serve.csv")
    local = {x["method"]: float(x["median_secs"]) for x in serve if x["impl"] == "in-process"}
    print("| reward method, trial | case | o2a-serve, median s | in-process reward s (same run) | ratio |")
    print("|---|---|---:|---:|---:|")
    for x in serve:
        if x["impl"] != "o2a-serve":
            continue
        what = f"{x['method']}, {x['frames']} frames of {x['size']}x{x['size']}"
        s = float(x["median_secs"])
        if x["case"] == "reward_latency":
            p = local[x["method"]]
            print(f"| {what} | one reward over HTTP, one client | {s:.4f} | {p:.4f} | {s / p:.2f} |")
        elif x["case"] == "server_extract":
            print(f"| {what} | of which the extractor, in the server | {s:.4f} | — | — |")
        else:
            unit = "reward" if x["case"] == "throughput_rewards" else "request"
            print(f"| {what} | {x['clients']} clients at once, {x['trials']} trials: s per {unit} ({float(x['per_sec']):.1f} {unit}s/s) | {s:.4f} | — | — |")


# A goal of issue 16, set beside the peak: C3D f32 at 0.75x onnxruntime's time.
GOAL = 0.75


def peak_table():
    """Each f32 whole-clip timing as a share of its floor, the clip's
    in-frame FLOP over the measured f32 FMA peak (1.00 = the peak), and what
    the goal would need."""
    peak = {(x["network"], x["case"]): x for x in rows("peak.csv")}
    if not peak:
        print(f"(no peak.csv in {root})")
        return
    any_peak = next(iter(peak.values()))
    print(
        f"f32 FMA peak: {float(any_peak['peak_gflop_per_s']):.1f} GFLOP/s "
        f"({any_peak['isa']}, {any_peak['threads']} threads, best of {any_peak['repeats']})"
    )
    print()
    print("| network, case | GFLOP | floor s | implementation | median s | share of the peak |")
    print("|---|---:|---:|---|---:|---:|")
    for name, net, label in [("c3d.csv", "c3d", "C3D paper profile"), ("i3d.csv", "i3d", "I3D Kinetics-400")]:
        r = [x for x in rows(name) if x["case"].startswith("clip_") and "bf16" not in x["impl"]]
        ort = {x["case"]: float(x["median_secs"]) for x in r if x["impl"].startswith("onnxruntime")}
        for x in r:
            case = x["case"].removesuffix("_batch8")
            p = peak.get((net, case))
            if p is None:
                continue
            floor, s = float(p["floor_secs"]), float(x["median_secs"])
            what = f"{label}, {x['case']}"
            print(f"| {what} | {float(p['gflop']):.1f} | {floor:.3f} | {x['impl']} | {s:.3f} | {floor / s:.2f} |")
            if x["impl"].startswith("onnxruntime") and net == "c3d":
                g = GOAL * s
                print(f"| {what} | {float(p['gflop']):.1f} | {floor:.3f} | goal: {GOAL}x onnxruntime | {g:.3f} | {floor / g:.2f} |")


def batch_table():
    print("| network, case | implementation | single clip s | batch of 8, s per clip | batch / single |")
    print("|---|---|---:|---:|---:|")
    for name, label in [("c3d.csv", "C3D paper profile"), ("i3d.csv", "I3D Kinetics-400")]:
        r = rows(name)
        single = {(x["impl"], x["case"]): float(x["median_secs"]) for x in r}
        for x in r:
            if not (x["impl"].startswith("o2a") and x["case"].endswith("_batch8")):
                continue
            one = single.get((x["impl"], x["case"].removesuffix("_batch8")))
            if one is None:
                continue
            b = float(x["median_secs"])
            print(f"| {label}, {x['case'].removesuffix('_batch8')} | {x['impl']} | {one:.3f} | {b:.3f} | {b / one:.2f} |")


if only_batch:
    batch_table()
    sys.exit(0)
if only_serve:
    serve_table()
    sys.exit(0)
if only_peak:
    peak_table()
    sys.exit(0)

print("| network, case | implementation | median s | peer s, same run (onnxruntime unless named) | ratio o2a / peer |")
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
# Pre-training steps (`o2a bench train`): no onnxruntime peer (it does not
# train); oneDNN's row is set beside candle's from the same run.
train = rows("train.csv")
on_candle = {x["case"]: float(x["median_secs"]) for x in train if x["impl"] == "o2a-candle"}
for x in train:
    s = float(x["median_secs"])
    what = f"C3D CPU profile, {x['case']} ({x['shape']})"
    if x["impl"] == "o2a-candle":
        print(f"| {what} | o2a-candle | {s:.3f} | — (no training peer) | — |")
    else:
        p = on_candle[x["case"]]
        print(f"| {what} | {x['impl']} | {s:.3f} | {p:.3f} (o2a-candle) | {s / p:.2f} |")
env = rows("env.csv")
peer = {x["case"]: float(x["us_per_env_step"]) for x in env if x["impl"].startswith("mujoco-python")}
for x in env:
    if x["impl"].startswith("o2a"):
        s = float(x["us_per_env_step"])
        p = peer.get(x["case"])
        print(f"| simulator, {x['case']} ({x['task']} {x['shift']}) | {x['impl']} | {s / 1e6:.6f} | {p / 1e6:.6f} (MuJoCo Python) | {s / p:.2f} |")
PER_ELEMENT = "_per_element_softplus"
ddpg = rows("ddpg.csv")
ddpg_ms = {x["case"]: float(x["ms"]) for x in ddpg}
for x in ddpg:
    case = x["case"]
    if case.endswith(PER_ELEMENT):
        continue
    ms = float(x["ms"])
    peer = ddpg_ms.get(case + PER_ELEMENT)
    if peer is None:
        print(f"| DDPG / rewards, {case} | o2a | {ms / 1e3:.4f} | — (no peer) | — |")
    else:
        print(
            f"| DDPG / rewards, {case} | o2a, four-lane glibc softplus | {ms / 1e3:.4f} "
            f"| {peer / 1e3:.4f} (o2a, per-element libm softplus) | {ms / peer:.2f} |"
        )
