name: sim_reach_I_generic
description: |
  sim_reach_I with O2A on the CPU-profile C3D pre-trained here on the
  generic action set (the NN:UCF101 stand-in: 20 classes,
  pretrain_cpu_generic): the NN:UCF101 panel of Fig 4.10 and §4.3.5's
  comparison of pre-training sets. Baseline-R, the I3D O2A and the oracle
  are sim_reach_I's, from the same demonstration and scene.
produces:
- Fig 4.10 (NN:UCF101 stand-in)
- §4.3.5 (NN:UCF101 stand-in)
kind: sim
seed: 1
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
    kind: file
    path: experiments/../weights/c3d_cpu_generic20.safetensors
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
  shift: I
  degree: null
  demo: Thesis
  scene: thesis
  runs: 10
  episodes: 20
  steps: null
  top_k: 2
  reward: sparse
  dense_frames: 16
  state: proprio
  render_size: 112
  threads: 2
  methods:
  - !O2a
    - pool5
  - !O2a
    - fc6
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
    noise_decay_episodes: 20.0
    noise_final: 0.1
    updates_per_step: 1
  extents:
  - 0.2
  - 0.4
  - 0.6
  - 0.8
  - 1.0
