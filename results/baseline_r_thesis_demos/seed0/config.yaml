name: baseline_r_thesis_demos
description: |
  Baseline-R (pool5 of C3D with seeded random weights) on the real thesis
  demonstrations, reach vs push: the Baseline-R row of Table 3.6 and the
  random-weights matrix of Table 3.8, on real data (9 videos, 2 classes)
  rather than LMD (51 videos, 3 classes).
produces:
- Table 3.6 (Baseline-R)
- Table 3.8 (random)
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
  - cosine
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
