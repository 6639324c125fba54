name: pretrain_cpu_narrow
description: |
  The NN:MIME counterpart of pretrain_cpu_generic (§4.3.5): the CPU-profile
  C3D pre-trained for recognition on the narrow manipulation set (the
  simulator-generated stand-in for MIME: 8 classes, one arm, 4 fixed
  viewpoints), with Table 3.3's settings.
produces:
- §4.3.5 NN:MIME (stand-in)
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
sim: null
