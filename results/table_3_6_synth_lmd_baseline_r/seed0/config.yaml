name: table_3_6_synth_lmd_baseline_r
description: |
  Baseline-R (pool5 of C3D, Table 3.2, with seeded random weights) on
  SynthLMD, the simulator-generated stand-in for LMD (reach, push,
  reach-push; 17 videos each): the Baseline-R row of Table 3.6 and the
  random-weights matrix of Table 3.8. The pre-trained rows are in
  table_3_6_synth_lmd_pretrained.
produces:
- Table 3.6 (Baseline-R)
- Table 3.8 (random)
kind: analysis
seed: 0
data:
  source: synth_lmd
  path: null
  classes:
  - reach
  - push
  - reach_push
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
