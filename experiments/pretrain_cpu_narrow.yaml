name: pretrain_cpu_narrow
description: |
  The NN:MIME counterpart of pretrain_cpu_generic (§4.3.5): the CPU-profile
  C3D pre-trained for recognition on the narrow manipulation set (the
  simulator-generated stand-in for MIME: 8 classes, one arm, 4 fixed
  viewpoints), with Table 3.3's settings.
produces: ["§4.3.5 NN:MIME (stand-in)"]
kind: pretrain
seed: 0
data:
  source: narrow_manipulation
extractor:
  arch: c3d
  profile: cpu
  weights: random
  weights_seed: 0
  num_classes: 8
  # (pixel - mean) / scale with this set's channel means and std (400 random
  # frames): with it test accuracy reached 0.78 in 4 epochs, against 0.375
  # in 6 without (mean 128, scale 64 in that comparison).
  mean: [244.2, 244.1, 244.6]
  scale: 29.6
pretrain:
  init: he          # as pretrain_cpu_generic: Glorot does not train this profile
  epochs: 10
  batch_size: 16
  lr: 0.001
  dropout: 0.5
