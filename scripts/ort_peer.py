"""What the onnxruntime peers (bench_onnx.py, bench_onnx_i3d.py) share: a
CPU session on all cores with full graph optimisation, and the median of
`repeats` timed runs after a warm-up."""
import os
import time

import numpy as np
import onnxruntime as ort


def session(model):
    so = ort.SessionOptions()
    so.intra_op_num_threads = os.cpu_count() or 1
    so.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
    return ort.InferenceSession(model.SerializeToString(), so, providers=["CPUExecutionProvider"])


def timed(sess, feed, repeats):
    sess.run(None, feed)
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        sess.run(None, feed)
        ts.append(time.perf_counter() - t)
    return float(np.median(ts))
