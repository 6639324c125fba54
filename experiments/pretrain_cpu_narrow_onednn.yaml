extends: pretrain_cpu_narrow.yaml
name: pretrain_cpu_narrow_onednn
description: |
  pretrain_cpu_narrow with C3D's convolutions trained on oneDNN's training
  primitives (forward-training, backward-data, backward-weights) instead of
  candle's im2col + gemm: same data, seed, initial weights and settings, so
  its time and test accuracy stand beside the candle run's (issue 16). Its
  weights are not the committed ones: oneDNN sums in another order, and
  training magnifies the last-digit differences.
produces: []
pretrain:
  backend: onednn
