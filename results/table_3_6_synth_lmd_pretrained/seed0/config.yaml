name: table_3_6_synth_lmd_pretrained
description: |
  Tables 3.6/3.7 (ARI per tap and concatenation), 3.8 (class cosine
  similarity) and 6.3 (ARI after PCA to 70% of the variance) and the PCA
  projections (Figs 3.9-3.12) on SynthLMD (stand-in for LMD) with the
  CPU-profile C3D pre-trained by this project on the generic action set
  (stand-in for UCF101; `make pretrain`, weights/c3d_cpu_generic20.*). The
  input normalisation comes from the weights file. The thesis's rows used
  the paper profile pre-trained on UCF101 (NN:UCF101).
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
