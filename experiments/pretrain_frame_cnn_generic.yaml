name: pretrain_frame_cnn_generic
description: |
  Baseline-1's default frame CNN (§4.3.3): VGG16's 13 conv layers at widths
  /8 on 112x112 frames (sim.frame_cnn's defaults), trained on the generic
  action set (stand-in for UCF101) as a clip classifier on the mean of its
  features over 4 uniformly sampled frames, with a linear layer on top.
  Without ImageNet VGG16 weights (not obtainable here) this is the
  project's default Baseline-1 network. The generic set's classes differ by
  motion while appearance is drawn independently of the class, so what a
  frame-averaged network can learn is limited: the positions its features
  average over. Measured 2026-12-13: test accuracy 4.5% after epoch 1
  (chance 5%; about 14 min for that epoch beside another job, with candle's
  conv2d backward), so no weights from it are committed. Baseline-1's
  default is trained on the same frames with an appearance label instead:
  pretrain_frame_cnn_shapes.yaml. On the narrow set (whose classes differ in
  where the arm goes) this network reached 25% after one epoch (chance 12.5%).
produces: ["Baseline-1 frame CNN (stand-in for ImageNet VGG16)"]
kind: pretrain
seed: 0
data:
  source: generic_actions
extractor:
  arch: c3d          # the pre-training data path; the network is set below
  profile: cpu
  weights: random
  weights_seed: 0
  num_classes: 20
pretrain:
  network: frame_cnn
  frame_cnn: {width_div: 8, size: 112, frames: 4}
  init: he
  epochs: 2         # about 7 min an epoch on 2 cores (candle's conv2d backward)
  batch_size: 16
  lr: 0.001
  dropout: 0.5
