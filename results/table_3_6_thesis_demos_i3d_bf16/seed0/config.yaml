name: table_3_6_thesis_demos_i3d_bf16
description: |
  table_3_6_thesis_demos_i3d computed in bf16 (oneDNN's bf16 kernels: AMX
  tiles on a CPU with them, avx512_bf16 dot products otherwise, as run.json's
  machine says; activations bf16 between layers) instead of f32: the effect
  of the fast precision on Table 3.6's ARI per tap (and Tables 3.8 / 6.3)
  with the Kinetics-400 I3D on the real thesis demonstrations. Reproduction
  uses f32.
produces:
- Table 3.6 (real demos, I3D Kinetics-400, bf16)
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
  arch: i3d
  profile: paper
  weights:
    kind: file
    path: vendor/weights/i3d_kinetics400.safetensors
  num_classes: 400
  frames: 16
  size: 224
  layers:
  - - mixed4f
  - - mixed5c
  - - logits
  - - mixed5c
    - logits
  mean: null
  scale: null
  backend: onednn
  precision: bf16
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
