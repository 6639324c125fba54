name: pretrain_cpu_generic
description: |
  Pre-training the CPU-profile C3D for action recognition on the generic
  action set (the simulator-generated stand-in for UCF101), as Table 3.3
  did on UCF101: cross-entropy, Adagrad, batch 16, dropout .5, a checkpoint
  with test accuracy each epoch (Fig 3.6; kept for Table 3.9).
  He initialisation instead of Keras's Glorot: with Glorot the narrow CPU
  profile's activations shrink about 3x per conv layer and the loss stayed
  at ln(20) (ln(8) on the narrow set); with He it starts to fall (narrow
  set: test accuracy 0.125 -> 0.375 in 6 epochs). lr 0.01 diverges.
produces: ["Table 3.3 (stand-in)", "Fig 3.6 (stand-in)"]
kind: pretrain
seed: 0
data:
  source: generic_actions
extractor:
  arch: c3d
  profile: cpu
  weights: random
  weights_seed: 0
  num_classes: 20
  # Input normalisation (pixel - mean) / scale with this set's channel means
  # and std (measured over 400 random frames of generic-actions v3). With it
  # the narrow set reached 0.78 test accuracy in 4 epochs, against 0.375 in
  # 6 without. Table 3.3's code fed pixels without a mean. The weights file
  # records it, so extraction uses the same.
  mean: [132.4, 135.6, 133.4]
  scale: 72.9
pretrain:
  init: he          # see above; Table 3.3's Keras code used Glorot
  epochs: 8
  batch_size: 16
  lr: 0.001         # Table 3.3
  dropout: 0.5
