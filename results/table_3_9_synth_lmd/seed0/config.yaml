name: table_3_9_synth_lmd
description: |
  Table 3.9 / Fig 3.13: K-means ARI of pool5 and fc6 on SynthLMD (stand-in
  for LMD) with the extractor of every epoch's checkpoint of the CPU-profile
  pre-training on the generic action set (stand-in for UCF101), beside that
  checkpoint's test accuracy. The thesis trained NN:UCF101 from 48 to 96
  hours (test accuracy 60.7% to 80.6%). Needs the checkpoints of
  `make pretrain` (results/pretrain_cpu_generic/seed0/checkpoints/, not
  committed); the row for the final weights is computed too.
produces:
- Table 3.9
- Fig 3.13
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
  profile: cpu
  weights:
    kind: file
    path: experiments/../weights/c3d_cpu_generic20.safetensors
  num_classes: 20
  frames: 16
  size: null
  layers:
  - - pool5
  - - fc6
  mean: null
  scale: null
  backend: auto
  precision: f32
analysis:
  metrics:
  - ari
  - checkpoint_ari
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
  checkpoints: experiments/../results/pretrain_cpu_generic/seed0/checkpoints
pretrain: null
sim: null
