extends: base/thesis_demos.yaml
name: table_3_6_synth_lmd_narrow
description: |
  table_3_6_synth_lmd_pretrained with the CPU-profile C3D pre-trained on the
  narrow manipulation set instead (the stand-in for MIME, 8 classes of one
  arm's manipulation from 4 viewpoints; the thesis's NN:MIME, §4.3.5;
  `make pretrain`, weights/c3d_cpu_narrow8.*). The thesis column is still
  NN:UCF101's Table 3.6: the thesis gives no LMD clustering for NN:MIME.
produces: ["Table 3.6 (NN:MIME stand-in)"]
data:
  source: synth_lmd
  classes: [reach, push, reach_push]
extractor:
  profile: cpu
  num_classes: 8
  weights: ../weights/c3d_cpu_narrow8.safetensors
  layers: [pool5, fc6, fc7, fc8, pool5+fc6, pool5+fc7, pool5+fc8, fc6+fc7, fc6+fc8, fc7+fc8]
analysis:
  metrics: [ari, cosine, pca_ari]
