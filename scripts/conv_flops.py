#!/usr/bin/env python3
"""Known answers for `C3dConfig::flops` and `I3dConfig::flops` (tests in
crates/o2a-model/tests/c3d.rs and i3d.rs), counted another way: per axis,
the input's indicator (1 inside, 0 on the padding) is summed over every
output's window with numpy, and a convolution's in-frame multiply-adds are
C_in x C_out times the product of its three axes' sums.

    python3 scripts/conv_flops.py
"""
import numpy as np


def axis(n, k, s, before, after):
    ind = np.concatenate([np.zeros(before), np.ones(n), np.zeros(after)])
    window = np.convolve(ind, np.ones(k), mode="valid")  # every stride-1 window
    return int(window[::s].sum())


def same(n, k, s):
    out = -(-n // s)
    total = max((out - 1) * s + k - n, 0)
    return total // 2, total - total // 2


def conv(cin, cout, t, h, w, k, s, pad):
    (bt, at), (bh, ah), (bw, aw) = pad(t), pad(h), pad(w)
    return 2 * cin * cout * axis(t, k, s, bt, at) * axis(h, k, s, bh, ah) * axis(w, k, s, bw, aw)


# C3D, Table 3.2: eight 3x3x3 convolutions, stride 1, padding 1
ch = [64, 128, 256, 256, 512, 512, 512, 512]
inputs = [(3, 16, 112), (64, 16, 56), (128, 8, 28), (256, 8, 28), (256, 4, 14), (512, 4, 14), (512, 2, 7), (512, 2, 7)]
pool5 = sum(conv(c, o, t, s, s, 3, 1, lambda n: (1, 1)) for (c, t, s), o in zip(inputs, ch))
print("c3d paper pool5", pool5, "fc6", pool5 + 2 * 8192 * 4096)

# I3D (i3d.py's widths [b0, b1a, b1b, b2a, b2b, b3]), TF SAME padding
MIXED = [[64, 96, 128, 16, 32, 32], [128, 128, 192, 32, 96, 64], [192, 96, 208, 16, 48, 64],
         [160, 112, 224, 24, 64, 64], [128, 128, 256, 24, 64, 64], [112, 144, 288, 32, 64, 64],
         [256, 160, 320, 32, 128, 128], [256, 160, 320, 32, 128, 128], [384, 192, 384, 48, 128, 128]]


def unit(cin, cout, t, s, k, stride=1):
    return conv(cin, cout, t, s, s, k, stride, lambda n: same(n, k, stride))


total = unit(3, 64, 16, 224, 7, 2) + unit(64, 64, 8, 56, 1) + unit(64, 192, 8, 56, 3)
cin = 192
vol = [(8, 28)] * 2 + [(4, 14)] * 5 + [(2, 7)] * 2
for i, (w, (t, s)) in enumerate(zip(MIXED, vol)):
    b0, b1a, b1b, b2a, b2b, b3 = w
    total += (unit(cin, b0, t, s, 1) + unit(cin, b1a, t, s, 1) + unit(b1a, b1b, t, s, 3)
              + unit(cin, b2a, t, s, 1) + unit(b2a, b2b, t, s, 3) + unit(cin, b3, t, s, 1))
    cin = b0 + b1b + b2b + b3
    if i == 6:
        print("i3d mixed_4f", total)
print("i3d mixed_5c", total, "logits", total + unit(1024, 400, 1, 1, 1))
