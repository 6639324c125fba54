extends: base/thesis_demos.yaml
name: table_3_6_thesis_demos_i3d_random
description: |
  Baseline-R for the I3D rows of table_3_6_thesis_demos_i3d: the same
  architecture, taps and analyses with seeded random weights (Glorot uniform,
  identity BatchNorm), on the real thesis demonstrations.
produces: ["Table 3.6 (real demos, I3D Baseline-R)", "Table 3.8 (real demos, I3D random)"]
extractor:
  arch: i3d
  weights: random
  weights_seed: 0
  frames: 16
  size: 224
  layers: [mixed_4f, mixed_5c, logits, mixed_5c+logits]
analysis:
  metrics: [ari, cosine, pca_ari]
