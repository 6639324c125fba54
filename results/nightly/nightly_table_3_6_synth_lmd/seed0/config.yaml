name: nightly_table_3_6_synth_lmd
description: 'Nightly: Baseline-R pool5 ARI and cosine similarity on SynthLMD (Table 3.6/3.8), 3 clustering seeds.'
produces:
- nightly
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
analysis:
  metrics:
  - ari
  - cosine
  kmeans:
    k: null
    n_init: 10
    max_iter: 300
    tol: 0.0001
  clustering_seeds: 3
  pca_variance: 0.7
  anova_fractions:
  - 0.2
  - 0.4
  - 0.6
  - 0.8
  - 1.0
  supplementary: null
pretrain: null
sim: null
