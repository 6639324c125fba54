name: real_sweep_V
description: 'Thesis §4.4: sweep learned by STO on the UR5-like arm under domain shift V, from one real demonstration; Fig 4.24.'
produces:
- fig-4.24
- fig-4.23
kind: sto
seed: 2
data:
  source: simulator
  path: null
  classes: []
  vectors: null
  labels: null
  split: null
extractor:
  arch: c3d
  profile: paper
  weights:
    kind: random
    seed: 0
  num_classes: 101
  frames: 16
  size: null
  layers:
  - - pool5
  mean: null
  scale: null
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
pretrain: null
sim: null
sto:
  task: sweep
  shift: V
  demo: Thesis
  runs: 2
  iterations: 6
  candidates: 8
  noise_std: 0.04
  patience: 3
  waypoints: 6
  steps: 32
  render_size: 112
  init_offset:
  - -0.06
  - 0.0
  threads: 1
  methods:
  - !O2a
    - mixed5c
  - !BaselineR
    - pool5
  frame_cnn:
    arch: efficientnet_lite0
    weights:
      kind: file
      path: vendor/weights/efficientnet_lite0.safetensors
    width_div: 8
    size: 112
