name: leaderboard
description: |
  Reward landscape (Figs 4.18-4.19 generalised): in every task x shift cell,
  scripted trials of graded extent in the learning domain, scored by
  r = -||x_D - x_R|| (Eq 4.1) against the simulator's demonstration and each
  real thesis demonstration of the task, compared with their physics
  completion (Table 4.1): Pearson, Spearman, pairwise ranking accuracy, with
  95% bootstrap intervals. Clustering: K-means ARI (Table 3.5, mean over 10 clustering seeds) and cosine
  similarity (Eq 3.4) on the real thesis demonstrations and on SynthLMD (the
  generated stand-in for LMD).
produces:
- Leaderboard (§2.6's protocol)
- Figs 4.18-4.19 (every cell)
kind: leaderboard
seed: 0
data:
  source: simulator
  path: null
  classes: []
  vectors: null
  labels: null
  split: null
extractor: null
analysis:
  metrics:
  - ari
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
leaderboard:
  profile: full
  tasks:
  - reach
  - push
  - reach_push
  shifts:
  - I
  - V
  - Obj
  - ObjV
  - BG
  - M
  - LL
  - LR
  demos:
  - simulator
  - thesis
  extents:
  - 0.1
  - 0.2
  - 0.3
  - 0.4
  - 0.5
  - 0.6
  - 0.7
  - 0.8
  - 0.9
  - 1.0
  trials_per_extent: 3
  torque_noise: 0.1
  render_size: 112
  scene: thesis
  steps: null
  bootstrap: 1000
  clustering:
  - thesis_demos
  - synth_lmd
  extractors:
  - name: baseline_r
    net: !action_net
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
      mean: null
      scale: null
      backend: auto
      precision: f32
  - name: c3d_generic
    net: !action_net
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
      mean: null
      scale: null
      backend: auto
      precision: f32
  - name: c3d_narrow
    net: !action_net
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
      mean: null
      scale: null
      backend: auto
      precision: f32
  - name: i3d
    net: !action_net
      arch: i3d
      profile: paper
      weights:
        kind: file
        path: vendor/weights/i3d_kinetics400.safetensors
      num_classes: 400
      frames: 16
      size: null
      layers:
      - - mixed4f
      - - mixed5c
      - - logits
      mean: null
      scale: null
      backend: auto
      precision: f32
  - name: baseline_1
    net: !frame_cnn
      arch: efficientnet_lite0
      weights:
        kind: file
        path: vendor/weights/efficientnet_lite0.safetensors
      width_div: 8
      size: 112
  - name: baseline_2
    net: hog
