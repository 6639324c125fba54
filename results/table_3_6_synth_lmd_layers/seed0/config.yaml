name: table_3_6_synth_lmd_layers
description: |
  Every tap and concatenation of C3D (Tables 3.6 and 3.7), the class cosine
  similarity matrices (Table 3.8), ARI after PCA keeping 70% of the variance
  (Table 6.3) and the PCA projections (Figs 3.9-3.12) on SynthLMD, the
  simulator-generated stand-in for LMD, with the paper profile (Table 3.2)
  and seeded random weights: every row is a random-weights row. The
  pre-trained rows (the CPU profile this project trained) are in
  table_3_6_synth_lmd_pretrained; c3d-pytorch's Sports-1M weights load here
  with `extractor.weights: c3d.pickle` and num_classes 487.
produces:
- Table 3.6
- Table 3.7
- Table 3.8
- Table 6.3
- Figs 3.9-3.12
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
