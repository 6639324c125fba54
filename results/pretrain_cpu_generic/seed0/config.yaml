name: pretrain_cpu_generic
description: |
  Pre-training the CPU-profile C3D for action recognition on the generic
  action set (the simulator-generated stand-in for UCF101), as Table 3.3
  did on UCF101: cross-entropy, Adagrad, batch 16, dropout .5, a checkpoint
  with test accuracy each epoch (Fig 3.6; kept for Table 3.9).
  Status (2026-12-13): runs at about 3.5 min an epoch on 2 cores, but the
  loss has not left ln(20) within 2 epochs; see the issue note.
produces:
- Table 3.3 (stand-in)
- Fig 3.6 (stand-in)
kind: pretrain
seed: 0
data:
  source: generic_actions
  path: null
  classes: []
  vectors: null
  labels: null
extractor:
  arch: c3d
  profile: cpu
  weights:
    kind: random
    seed: 0
  num_classes: 20
  frames: 16
  size: null
  layers:
  - - pool5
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
pretrain:
  epochs: 6
  batch_size: 16
  lr: 0.001
  dropout: 0.5
sim: null
