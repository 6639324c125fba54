name: table_3_6_synth_lmd_narrow
description: |
  table_3_6_synth_lmd_pretrained with the CPU-profile C3D pre-trained on the
  narrow manipulation set instead (the stand-in for MIME, 8 classes of one
  arm's manipulation from 4 viewpoints; the thesis's NN:MIME, §4.3.5;
  `make pretrain`, weights/c3d_cpu_narrow8.*). The thesis column is still
  NN:UCF101's Table 3.6: the thesis gives no LMD clustering for NN:MIME.
produces:
- Table 3.6 (NN:MIME stand-in)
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
    path: experiments/../weights/c3d_cpu_narrow8.safetensors
  num_classes: 8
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
