name: pretrain_cpu_generic
description: |
  Pre-training the CPU-profile C3D for action recognition on the generic
  action set (the simulator-generated stand-in for UCF101), as Table 3.3
  did on UCF101: cross-entropy, Adagrad, batch 16, dropout .5, a checkpoint
  with test accuracy each epoch (Fig 3.6; kept for Table 3.9).
  He initialisation instead of Keras's Glorot: with Glorot the narrow CPU
  profile's activations shrink about 3x per conv layer and the loss stayed
  at ln(20) (ln(8) on the narrow set); with He it starts to fall (narrow
  set: test accuracy 0.125 -> 0.375 in 6 epochs). lr 0.01 diverges.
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
  split: null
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
  mean:
  - 132.4
  - 135.6
  - 133.4
  scale: 72.9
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
  epochs: 8
  batch_size: 16
  lr: 0.001
  dropout: 0.5
  network: c3d
  label: class
sim: null
