name: pretrain_paper_ucf101
description: |
  NN:UCF101 as Table 3.3 trained it, for a user who has UCF101
  (data_manifests/ucf101.yaml; put it at <data>/ucf101 or set data.path):
  the paper-profile C3D (78,409,573 parameters, NC=101), batch 16, Adagrad
  lr 0.001, dropout .5, the thesis's seeded random 9,990/3,330 split
  (data.split: official1..3 for the official ones). The thesis trained 48 h
  on 2 K80 GPUs; on a CPU this is days. Not run here: UCF101 cannot be
  downloaded on these machines.
produces: ["Table 3.3", "Fig 3.6"]
kind: pretrain
seed: 0
data:
  source: ucf101
  split: thesis_random
extractor:
  arch: c3d
  profile: paper
  weights: random
  weights_seed: 0
  num_classes: 101
pretrain:
  epochs: 20
  batch_size: 16
  lr: 0.001
  dropout: 0.5
