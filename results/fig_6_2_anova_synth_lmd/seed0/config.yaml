name: fig_6_2_anova_synth_lmd
description: |
  Appendix 6.3, Fig 6.2: ANOVA F-value feature selection fitted on a
  supplementary two-class set (move vs displace, 10 videos each; the
  generated stand-in synth-lmd-sup), then K-means ARI on SynthLMD with the
  top 20/40/60/80/100% of pool5 and fc6 features. Seeded random weights (no
  pre-trained weights exist yet).
produces:
- Fig 6.2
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
  - - fc6
  mean: null
  scale: null
  backend: auto
  precision: f32
analysis:
  metrics:
  - ari
  - anova_ari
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
