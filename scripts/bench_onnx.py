#!/usr/bin/env python3
"""The onnxruntime peer of `o2a bench c3d`: builds the same C3D graph (thesis
Table 3.2, c3d-pytorch naming) from the exported safetensors weights, times
each conv3d layer shape and the whole clip with the same input, checks that
its pool5 output equals o2a's, and appends its rows to the CSV.

    pip install onnx onnxruntime safetensors numpy
    o2a bench c3d --profile paper          # writes target/bench-c3d/ and results/bench/c3d.csv
    python3 scripts/bench_onnx.py target/bench-c3d results/bench/c3d.csv [repeats]
    o2a bench onnx                         # o2a's ONNX extractor (tract) on the graph saved here
"""
import os, sys
import numpy as np
import onnx
from onnx import helper, TensorProto, numpy_helper
import onnxruntime as ort

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ort_peer import session, timed  # noqa: E402
from safetensors.numpy import load_file

export, csv_path = sys.argv[1], sys.argv[2]
repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 5
W = load_file(os.path.join(export, "weights.safetensors"))
x = np.load(os.path.join(export, "input.npy")).astype(np.float32)
ours = np.load(os.path.join(export, "pool5.npy"))
CONVS = ["conv1", "conv2", "conv3a", "conv3b", "conv4a", "conv4b", "conv5a", "conv5b"]
POOLS = {"conv1": [1, 2, 2], "conv2": [2, 2, 2], "conv3b": [2, 2, 2], "conv4b": [2, 2, 2]}



def c3d_graph(shape):
    nodes, inits, prev = [], [], "x"
    for name in CONVS:
        inits += [numpy_helper.from_array(W[f"{name}.weight"], f"{name}.weight"),
                  numpy_helper.from_array(W[f"{name}.bias"], f"{name}.bias")]
        nodes.append(helper.make_node("Conv", [prev, f"{name}.weight", f"{name}.bias"], [f"{name}_c"],
                                      kernel_shape=[3, 3, 3], pads=[1] * 6))
        nodes.append(helper.make_node("Relu", [f"{name}_c"], [f"{name}_r"]))
        prev = f"{name}_r"
        if name in POOLS:
            k = POOLS[name]
            nodes.append(helper.make_node("MaxPool", [prev], [f"{name}_p"], kernel_shape=k, strides=k))
            prev = f"{name}_p"
    # zero pad (0,1,1) on the leading side, then pool5 (see o2a-model c3d.rs)
    inits.append(numpy_helper.from_array(np.array([0, 0, 0, 1, 1, 0, 0, 0, 0, 0], np.int64), "pads"))
    nodes.append(helper.make_node("Pad", [prev, "pads"], ["padded"], mode="constant"))
    nodes.append(helper.make_node("MaxPool", ["padded"], ["pool5_5d"], kernel_shape=[2, 2, 2], strides=[2, 2, 2]))
    nodes.append(helper.make_node("Flatten", ["pool5_5d"], ["pool5"], axis=1))
    g = helper.make_graph(nodes, "c3d", [helper.make_tensor_value_info("x", TensorProto.FLOAT, shape)],
                          [helper.make_tensor_value_info("pool5", TensorProto.FLOAT, None)], inits)
    return helper.make_model(g, opset_imports=[helper.make_opsetid("", 17)])

def conv_graph(c, t, h, w, o):
    wt = np.random.default_rng(0).uniform(-0.05, 0.05, (o, c, 3, 3, 3)).astype(np.float32)
    g = helper.make_graph([helper.make_node("Conv", ["x", "w"], ["y"], kernel_shape=[3, 3, 3], pads=[1] * 6)], "conv",
                          [helper.make_tensor_value_info("x", TensorProto.FLOAT, [1, c, t, h, w])],
                          [helper.make_tensor_value_info("y", TensorProto.FLOAT, None)],
                          [numpy_helper.from_array(wt, "w")])
    return helper.make_model(g, opset_imports=[helper.make_opsetid("", 17)])

rows = []
profile = "paper" if W["conv1.weight"].shape[0] == 64 else "cpu"
for line in open(csv_path).read().splitlines()[1:]:
    f = line.split(",")
    if f[0] == "o2a-candle" and f[2].startswith("conv"):
        c, t, h, w = map(int, f[3].split("->")[0].split("x"))
        o = int(f[3].split("->")[1])
        secs = timed(session(conv_graph(c, t, h, w, o)), {"x": np.random.rand(1, c, t, h, w).astype(np.float32)}, repeats)
        rows.append(f"onnxruntime-{ort.__version__},{profile},{f[2]},{f[3]},{secs:.6f},{repeats},{os.cpu_count()}")
c3d = c3d_graph(list(x.shape))
# Saved for o2a's ONNX extractor (`o2a bench onnx`, tract-onnx) to time the same graph.
onnx.save(c3d, os.path.join(export, "c3d_pool5.onnx"))
sess = session(c3d)
theirs = sess.run(None, {"x": x})[0]
diff = float(np.abs(theirs - ours).max())
scale = float(np.abs(ours).max())
print(f"pool5: max |onnxruntime - o2a| = {diff:.3e} (max |pool5| = {scale:.3e})")
secs = timed(sess, {"x": x}, repeats)
# The shape is written as AxBxC so every row splits on commas into the same
# fields (an earlier version wrote "[1, 3, ...]" here and the ratio line below
# read the shape's second number as the time).
shape = "x".join(str(v) for v in x.shape)
rows.append(f"onnxruntime-{ort.__version__},{profile},clip_pool5,{shape},{secs:.6f},{repeats},{os.cpu_count()}")
# Batched extraction (o2a's `clip_pool5_batch8` rows): seconds per clip.
BATCH = 8
xb = np.repeat(x, BATCH, axis=0)
secs = timed(session(c3d_graph(list(xb.shape))), {"x": xb}, repeats) / BATCH
shape = "x".join(str(v) for v in xb.shape)
rows.append(f"onnxruntime-{ort.__version__},{profile},clip_pool5_batch{BATCH},{shape},{secs:.6f},{repeats},{os.cpu_count()}")
with open(csv_path, "a") as f:
    for r in rows:
        f.write(r + "\n")
ours_rows = [l.split(",") for l in open(csv_path).read().splitlines()[1:] if l.startswith("o2a")]
for r in rows:
    case, s = r.split(",")[2], float(r.split(",")[4])
    for f in ours_rows:
        if f[2] == case:
            o = float(f[4])
            print(f"{case:<12} onnxruntime {s:8.4f} s   {f[0]:<16} {o:8.4f} s   ratio o2a/ort {o / s:5.2f}")
if diff > 1e-3 * max(scale, 1.0):
    sys.exit(f"pool5 differs from onnxruntime by {diff}")
