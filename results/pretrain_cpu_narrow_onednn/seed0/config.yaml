name: pretrain_cpu_narrow_onednn
description: |
  pretrain_cpu_narrow with C3D's convolutions trained on oneDNN's training
  primitives (forward-training, backward-data, backward-weights) instead of
  candle's im2col + gemm: same data, seed, initial weights and settings, so
  its time and test accuracy stand beside the candle run's (issue 16). Its
  weights are not the committed ones: oneDNN sums in another order, and
  training magnifies the last-digit differences.
produces: []
kind: pretrain
seed: 0
data:
  source: narrow_manipulation
  path: null
  classes: []
  vectors: null
  labels: null
  split: null
extractor:
  arch: c3d
  profile: cpu
  weights:
    kind: random
    seed: 0
  num_classes: 8
  frames: 16
  size: null
  layers:
  - - pool5
  mean:
  - 244.2
  - 244.1
  - 244.6
  scale: 29.6
  backend: auto
  precision: f32
analysis:
  metrics:
  - ari
  kmeans:
    k: null
    n_init: 10
    max_iter: 300
    tol: 0.0001
  clustering_seeds: 5
  pca_variance: 0.7
  anova_fractions:
  - 0.2
  - 0.4
  - 0.6
  - 0.8
  - 1.0
  supplementary: null
  checkpoints: null
pretrain:
  init: he
  epochs: 10
  batch_size: 16
  lr: 0.001
  dropout: 0.5
  network: c3d
  label: class
  backend: onednn
sim: null
