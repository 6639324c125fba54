name: table_3_6_thesis_demos_layers
description: |
  The analyses of table_3_6_synth_lmd_layers on the real thesis
  demonstrations (reach vs push, 9 videos): ARI per tap and concatenation
  (Tables 3.6/3.7), cosine similarity (Table 3.8), ARI after PCA (Table 6.3)
  and the PCA projections with reach and push merged (Figs 6.3-6.5). Paper
  profile with seeded random weights; the pre-trained CPU-profile rows are
  in table_3_6_thesis_demos_pretrained.
produces:
- Table 3.6 (real demos)
- Table 3.7 (real demos)
- Table 6.3 (real demos)
- Figs 6.3-6.5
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
