name: table_3_6_thesis_demos_i3d_random
description: |
  Baseline-R for the I3D rows of table_3_6_thesis_demos_i3d: the same
  architecture, taps and analyses with seeded random weights (Glorot uniform,
  identity BatchNorm), on the real thesis demonstrations.
produces:
- Table 3.6 (real demos, I3D Baseline-R)
- Table 3.8 (real demos, I3D random)
kind: analysis
seed: 0
data:
  source: thesis_demos
  path: null
  classes:
  - reach
  - push
  vectors: null
  labels: null
  split: null
extractor:
  arch: i3d
  profile: paper
  weights:
    kind: random
    seed: 0
  num_classes: 400
  frames: 16
  size: 224
  layers:
  - - mixed4f
  - - mixed5c
  - - logits
  - - mixed5c
    - logits
  mean: null
  scale: null
  backend: auto
  precision: f32
analysis:
  metrics:
  - ari
  - cosine
  - pca_ari
  kmeans:
    k: null
    n_init: 10
    max_iter: 300
    tol: 0.0001
  clustering_seeds: 10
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
