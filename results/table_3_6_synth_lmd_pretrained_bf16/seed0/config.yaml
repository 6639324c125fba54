name: table_3_6_synth_lmd_pretrained_bf16
description: |
  table_3_6_synth_lmd_pretrained computed in bf16 (oneDNN's bf16 kernels:
  AMX tiles on a CPU with them, avx512_bf16 dot products otherwise, as
  run.json's machine says; activations bf16 between the convolutions, fc
  layers in f32) instead of
  f32: the effect of the fast precision on Table 3.6's ARI per tap with the
  CPU-profile C3D pre-trained by this project on SynthLMD (stand-in for LMD).
  Reproduction uses f32.
produces:
- Table 3.6 (SynthLMD, bf16)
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
