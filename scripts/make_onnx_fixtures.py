#!/usr/bin/env python3
"""Small ONNX models and onnxruntime's outputs on known clips, for
o2a-model's ONNX extractor test (crates/o2a-model/tests/onnx.rs).

Two models are built with the `onnx` package alone (no torch, no
TensorFlow), with seeded random weights:

- `video_ncthw.onnx`: a clip network in PyTorch's layout, input
  (1, 3, 8, 32, 32) -> Conv3d 3x3x3 (4 channels, SAME padding) -> Relu ->
  MaxPool 2x2x2 -> GlobalAveragePool -> Flatten (output "pooled", 4) ->
  Gemm (output "logits", 5). The test reads the non-final output "pooled".
- `frame_nhwc.onnx`: a frame network in TensorFlow's layout, input
  (1, 24, 24, 3) -> Transpose to NCHW -> Conv 3x3 (6 channels) -> Relu ->
  GlobalAveragePool -> Flatten (output "features", 6).

The clips are the formula frames of `frame(t, y, x, c)` below (the test
computes the same pixels), as many frames as each model takes and at its
size, so sampling and resizing are the identity and the test checks the
runtime and the layout/range handling. Preprocessing follows the extractor's
documented rule: x = lo + (hi - lo) * pixel / 255, then (x - mean) / std per
channel.

    python3 scripts/make_onnx_fixtures.py crates/o2a-model/tests/fixtures

Needs numpy, onnx and onnxruntime (pip install numpy onnx onnxruntime)."""
import json
import sys
from pathlib import Path

import numpy as np
import onnx
import onnxruntime as ort
from onnx import TensorProto, helper, numpy_helper

out = Path(sys.argv[1])
rng = np.random.default_rng(20261215)


def frame(t, h, w):
    """uint8 frames (t, h, w, 3) by formula; the Rust test writes the same."""
    tt, yy, xx, cc = np.meshgrid(
        np.arange(t), np.arange(h), np.arange(w), np.arange(3), indexing="ij"
    )
    return ((tt * 37 + yy * 11 + xx * 7 + cc * 53 + (yy * xx) % 13) % 256).astype(np.uint8)


def init(name, a):
    return numpy_helper.from_array(a.astype(np.float32), name)


def save(model, name):
    onnx.checker.check_model(model)
    onnx.save(model, out / name)
    return ort.InferenceSession(str(out / name), providers=["CPUExecutionProvider"])


# Video model, NCTHW, range [0, 1], ImageNet-like mean/std.
w3 = rng.normal(scale=0.3, size=(4, 3, 3, 3, 3))
b3 = rng.normal(scale=0.1, size=(4,))
wg = rng.normal(scale=0.5, size=(5, 4))
bg = rng.normal(scale=0.1, size=(5,))
g = helper.make_graph(
    [
        helper.make_node("Conv", ["clip", "w3", "b3"], ["c"], pads=[1] * 6, kernel_shape=[3, 3, 3]),
        helper.make_node("Relu", ["c"], ["r"]),
        helper.make_node("MaxPool", ["r"], ["p"], kernel_shape=[2, 2, 2], strides=[2, 2, 2]),
        helper.make_node("GlobalAveragePool", ["p"], ["gap"]),
        helper.make_node("Flatten", ["gap"], ["pooled"]),
        helper.make_node("Gemm", ["pooled", "wg", "bg"], ["logits"], transB=1),
    ],
    "video",
    [helper.make_tensor_value_info("clip", TensorProto.FLOAT, [1, 3, 8, 32, 32])],
    [
        helper.make_tensor_value_info("logits", TensorProto.FLOAT, [1, 5]),
        helper.make_tensor_value_info("pooled", TensorProto.FLOAT, [1, 4]),
    ],
    [init("w3", w3), init("b3", b3), init("wg", wg), init("bg", bg)],
)
video = save(helper.make_model(g, opset_imports=[helper.make_opsetid("", 13)]), "video_ncthw.onnx")
mean = np.array([0.485, 0.456, 0.406])
std = np.array([0.229, 0.224, 0.225])
f = frame(8, 32, 32).astype(np.float64) / 255.0
x = ((f - mean) / std).transpose(3, 0, 1, 2)[None].astype(np.float32)
pooled, logits = video.run(["pooled", "logits"], {"clip": x})

# Frame model, NHWC, range [-1, 1], no mean/std; the clip vector is the mean
# over its frames of the per-frame output.
w2 = rng.normal(scale=0.3, size=(6, 3, 3, 3))
b2 = rng.normal(scale=0.1, size=(6,))
g = helper.make_graph(
    [
        helper.make_node("Transpose", ["image"], ["nchw"], perm=[0, 3, 1, 2]),
        helper.make_node("Conv", ["nchw", "w2", "b2"], ["c"], kernel_shape=[3, 3]),
        helper.make_node("Relu", ["c"], ["r"]),
        helper.make_node("GlobalAveragePool", ["r"], ["gap"]),
        helper.make_node("Flatten", ["gap"], ["features"]),
    ],
    "frames",
    [helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 24, 24, 3])],
    [helper.make_tensor_value_info("features", TensorProto.FLOAT, [1, 6])],
    [init("w2", w2), init("b2", b2)],
)
frames = save(helper.make_model(g, opset_imports=[helper.make_opsetid("", 13)]), "frame_nhwc.onnx")
fr = frame(4, 24, 24).astype(np.float64) / 255.0 * 2.0 - 1.0
per_frame = [frames.run(["features"], {"image": fr[i][None].astype(np.float32)})[0][0] for i in range(4)]
features = np.mean(np.stack(per_frame), axis=0)

golden = {
    "generator": f"onnx {onnx.__version__}, onnxruntime {ort.__version__}",
    "video_ncthw": {"pooled": pooled[0].tolist(), "logits": logits[0].tolist()},
    "frame_nhwc": {"features": features.tolist()},
}
(out / "onnx_golden.json").write_text(json.dumps(golden, indent=1) + "\n")
