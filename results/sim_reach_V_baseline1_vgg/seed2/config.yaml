name: sim_reach_V_baseline1_vgg
description: |
  sim_reach_V_baseline1 with the earlier Baseline-1 stand-in: VGG16's trunk
  at widths /8 on 112x112 frames, trained by this project on the generic
  action set's frames to recognise the actors' shapes (28% test accuracy).
  Everything else as sim_reach_V_baseline1 (3 runs x 10 episodes).
produces:
- Baseline-1 on the VGG16/8 stand-in (reduced)
kind: sim
seed: 2
data:
  source: simulator
  path: null
  classes: []
  vectors: null
  labels: null
  split: null
extractor:
  arch: c3d
  profile: cpu
  weights:
    kind: random
    seed: 0
  num_classes: 20
  frames: 16
  size: null
  layers:
  - - pool5
  mean: null
  scale: null
  backend: auto
  precision: f32
analysis:
  metrics:
  - ari
  kmeans:
    k: null
    n_init: 10
    max_iter: 300
    tol: 0.0001
  clustering_seeds: 5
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
sim:
  task: reach
  shift: V
  degree: null
  demo: Simulator
  runs: 3
  episodes: 10
  steps: null
  top_k: 2
  reward: sparse
  dense_frames: 16
  state: proprio
  render_size: 112
  threads: 2
  methods:
  - Baseline1
  - Oracle
  frame_cnn:
    arch: vgg
    weights:
      kind: file
      path: experiments/../weights/vgg_cpu_shapes.safetensors
    width_div: 8
    size: 112
  ddpg:
    actor_lr: 0.0001
    critic_lr: 0.001
    gamma: 0.99
    tau: 0.001
    batch_size: 64
    buffer_size: 10000
    hidden:
    - 400
    - 300
    ou_theta: 0.15
    ou_sigma: 0.2
    noise_decay_episodes: 10.0
    noise_final: 0.1
    updates_per_step: 1
  extents:
  - 0.2
  - 0.4
  - 0.6
  - 0.8
  - 1.0
