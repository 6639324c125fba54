name: table_3_6_thesis_demos_pretrained
description: |
  table_3_6_synth_lmd_pretrained on the real thesis demonstrations (reach vs
  push, 9 videos): the CPU-profile C3D pre-trained on the generic action set
  (stand-in for UCF101), every tap and concatenation, cosine similarity, ARI
  after PCA, and the PCA projections (Figs 6.3-6.5).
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
