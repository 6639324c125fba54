name: sim_reach_V_baseline1
description: |
  Baseline-1 on a real ImageNet network, end to end at a reduced protocol
  (3 runs x 10 episodes): reach under V with the reward from EfficientNet-Lite0
  features averaged over the clip (the default frame network), beside the
  oracle. sim_reach_V_baseline1_vgg is the same run with this project's
  self-trained VGG16/8 stand-in; compare their Pearson r with the oracle.
produces:
- Baseline-1 on ImageNet EfficientNet-Lite0 (reduced)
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
    arch: efficientnet_lite0
    weights:
      kind: file
      path: vendor/weights/efficientnet_lite0.safetensors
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
