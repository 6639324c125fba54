name: table_3_6_synth_lmd_cpu_random
description: |
  The control for table_3_6_synth_lmd_pretrained: the same CPU-profile C3D
  and input normalisation with seeded random weights instead of the
  pre-trained ones, so the difference between the two tables is what
  pre-training on the generic action set did (every layer, cosine, PCA).
produces:
- Table 3.6 (CPU-profile random control)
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
    kind: random
    seed: 0
  num_classes: 20
  frames: 16
  size: null
  layers:
  - - pool5
  - - fc6
  - - fc7
  - - fc8
  - - pool5
    - fc6
  - - pool5
    - fc7
  - - pool5
    - fc8
  - - fc6
    - fc7
  - - fc6
    - fc8
  - - fc7
    - fc8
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
