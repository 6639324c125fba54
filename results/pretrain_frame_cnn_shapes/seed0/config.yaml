name: pretrain_frame_cnn_shapes
description: |
  Baseline-1's default frame CNN (§4.3.3), the stand-in for ImageNet VGG16:
  VGG16's 13 conv layers at widths /8 on 112x112 frames (sim.frame_cnn's
  defaults), trained on frames of the generic action set to recognise what
  they show, the actors' shapes (14 labels: one or two of box, cylinder,
  ellipsoid, sphere, as an unordered set), as ImageNet trained VGG16 to
  recognise objects. A linear layer on the mean of the features of 4
  uniformly sampled frames classifies each clip. The generic set's action
  classes are no use for a frame network: they differ by motion while
  appearance is drawn independently of the class (pretrain_frame_cnn_generic
  stayed at chance). Convolutions train through the Conv3d op with 1x3x3
  kernels (FrameCnn::forward_train), whose backward is fast.
produces:
- Baseline-1 frame CNN (stand-in for ImageNet VGG16)
kind: pretrain
seed: 0
data:
  source: generic_actions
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
  num_classes: 14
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
pretrain:
  init: he
  epochs: 4
  batch_size: 16
  lr: 0.001
  dropout: 0.5
  network: !frame_cnn
    width_div: 8
    size: 112
    frames: 4
  label: shapes
sim: null
