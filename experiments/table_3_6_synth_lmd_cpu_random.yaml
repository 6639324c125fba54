extends: base/thesis_demos.yaml
name: table_3_6_synth_lmd_cpu_random
description: |
  The control for table_3_6_synth_lmd_pretrained: the same CPU-profile C3D
  and input normalisation with seeded random weights instead of the
  pre-trained ones, so the difference between the two tables is what
  pre-training on the generic action set did (every layer, cosine, PCA).
produces: ["Table 3.6 (CPU-profile random control)"]
data:
  source: synth_lmd
  classes: [reach, push, reach_push]
extractor:
  profile: cpu
  num_classes: 20
  weights: random
  weights_seed: 0
  mean: [132.4, 135.6, 133.4]   # as experiments/pretrain_cpu_generic.yaml
  scale: 72.9
  layers: [pool5, fc6, fc7, fc8, pool5+fc6, pool5+fc7, pool5+fc8, fc6+fc7, fc6+fc8, fc7+fc8]
analysis:
  metrics: [ari, cosine, pca_ari]
