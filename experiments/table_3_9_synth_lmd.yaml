extends: base/thesis_demos.yaml
name: table_3_9_synth_lmd
description: |
  Table 3.9 / Fig 3.13: K-means ARI of pool5 and fc6 on SynthLMD (stand-in
  for LMD) with the extractor of every epoch's checkpoint of the CPU-profile
  pre-training on the generic action set (stand-in for UCF101), beside that
  checkpoint's test accuracy. The thesis trained NN:UCF101 from 48 to 96
  hours (test accuracy 60.7% to 80.6%). Needs the checkpoints of
  `make pretrain` (results/pretrain_cpu_generic/seed0/checkpoints/, not
  committed); the row for the final weights is computed too.
produces: ["Table 3.9", "Fig 3.13"]
data:
  source: synth_lmd
  classes: [reach, push, reach_push]
extractor:
  profile: cpu
  num_classes: 20
  weights: ../weights/c3d_cpu_generic20.safetensors
  layers: [pool5, fc6]
analysis:
  metrics: [ari, checkpoint_ari]
  checkpoints: ../results/pretrain_cpu_generic/seed0/checkpoints
