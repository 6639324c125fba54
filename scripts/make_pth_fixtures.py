#!/usr/bin/env python3
"""Writes PyTorch checkpoints of a tiny C3D (c3d-pytorch naming) in both of
torch.save's formats, without torch (its wheel needs >1 GB of CUDA libraries
here): the zip format of torch >= 1.6 and the legacy format of torch < 1.6,
in which the public c3d-pytorch Sports-1M file `c3d.pickle` was saved.

The pickles are what torch.save writes: fake `torch`, `torch._utils`
modules make the pickler emit the same GLOBAL opcodes
(`torch._utils._rebuild_tensor_v2`, `torch.FloatStorage`) and persistent ids
(torch/serialization.py: `_save` and `_legacy_save`).

Tensor k (in name order) holds float32 values (k + 1) * 0.01 * arange(n) - 1,
so a reader can check every value. Usage:
    python3 scripts/make_pth_fixtures.py crates/o2a-model/tests/fixtures
"""
import collections
import io
import pickle
import struct
import sys
import types
import zipfile

import numpy as np

torch = types.ModuleType("torch")
torch_utils = types.ModuleType("torch._utils")
sys.modules["torch"] = torch
sys.modules["torch._utils"] = torch_utils


class FloatStorage:
    pass


FloatStorage.__module__ = "torch"
torch.FloatStorage = FloatStorage


def _rebuild_tensor_v2(storage, offset, size, stride, requires_grad, hooks):
    raise RuntimeError("only for pickling")


_rebuild_tensor_v2.__module__ = "torch._utils"
torch_utils._rebuild_tensor_v2 = _rebuild_tensor_v2
torch._utils = torch_utils


class Storage:
    def __init__(self, key, data):
        self.key, self.data = key, data


class FakeTensor:
    def __init__(self, storage, shape):
        self.storage, self.shape = storage, shape

    def __reduce__(self):
        stride, acc = [], 1
        for d in reversed(self.shape):
            stride.insert(0, acc)
            acc *= d
        return (
            _rebuild_tensor_v2,
            (self.storage, 0, tuple(self.shape), tuple(stride), False, collections.OrderedDict()),
        )


def c3d_shapes(ch, fc, nc, pool5):
    names = ["conv1", "conv2", "conv3a", "conv3b", "conv4a", "conv4b", "conv5a", "conv5b"]
    shapes, cin = [], 3
    for n, c in zip(names, ch):
        shapes += [(n + ".weight", (c, cin, 3, 3, 3)), (n + ".bias", (c,))]
        cin = c
    for n, (i, o) in [("fc6", (pool5, fc)), ("fc7", (fc, fc)), ("fc8", (fc, nc))]:
        shapes += [(n + ".weight", (o, i)), (n + ".bias", (o,))]
    return sorted(shapes)


def state_dict(shapes, prefix=""):
    sd, storages = collections.OrderedDict(), []
    for k, (name, shape) in enumerate(shapes):
        n = int(np.prod(shape))
        data = ((k + 1) * 0.01 * np.arange(n) - 1).astype("<f4")
        st = Storage(str(k), data)
        storages.append(st)
        sd[prefix + name] = FakeTensor(st, shape)
    return sd, storages


class ZipPickler(pickle.Pickler):
    def persistent_id(self, obj):
        if isinstance(obj, Storage):
            return ("storage", FloatStorage, obj.key, "cpu", obj.data.size)
        return None


class LegacyPickler(pickle.Pickler):
    def persistent_id(self, obj):
        if isinstance(obj, Storage):
            return ("storage", FloatStorage, obj.key, "cpu", obj.data.size, None)
        return None


def write_zip(path, sd, storages):
    buf = io.BytesIO()
    ZipPickler(buf, protocol=2).dump(sd)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_STORED) as z:
        z.writestr("archive/data.pkl", buf.getvalue())
        z.writestr("archive/byteorder", "little")
        for st in storages:
            z.writestr("archive/data/" + st.key, st.data.tobytes())
        z.writestr("archive/version", "3\n")


def write_legacy(path, sd, storages):
    with open(path, "wb") as f:
        pickle.dump(0x1950A86A20F9469CFC6C, f, protocol=2)  # MAGIC_NUMBER
        pickle.dump(1001, f, protocol=2)  # PROTOCOL_VERSION
        pickle.dump(
            {"protocol_version": 1001, "little_endian": True,
             "type_sizes": {"short": 2, "int": 4, "long": 4}},
            f, protocol=2)
        LegacyPickler(f, protocol=2).dump(sd)
        keys = sorted(st.key for st in storages)
        pickle.dump(keys, f, protocol=2)
        by_key = {st.key: st for st in storages}
        for k in keys:
            d = by_key[k].data
            f.write(struct.pack("<q", d.size))
            f.write(d.tobytes())


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    # The tiny C3D of the tests: channels 1..8 wide, fc 4, NC 3, 16x32x32 input -> pool5 8*1*1*1.
    shapes = c3d_shapes([1, 2, 2, 2, 2, 2, 2, 2], 4, 3, 2 * 1 * 1 * 1)
    sd, st = state_dict(shapes)
    write_zip(f"{out}/c3d_tiny_zip.pth", sd, st)
    write_legacy(f"{out}/c3d_tiny_legacy.pickle", sd, st)
    sd, st = state_dict(shapes, prefix="module.")
    write_zip(f"{out}/c3d_tiny_dataparallel.pth", sd, st)
    print("\n".join(f"{n} {s}" for n, s in shapes))
