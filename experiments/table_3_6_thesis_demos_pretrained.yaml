extends: base/thesis_demos.yaml
name: table_3_6_thesis_demos_pretrained
description: |
  table_3_6_synth_lmd_pretrained on the real thesis demonstrations (reach vs
  push, 9 videos): the CPU-profile C3D pre-trained on the generic action set
  (stand-in for UCF101), every tap and concatenation, cosine similarity, ARI
  after PCA, and the PCA projections (Figs 6.3-6.5).
produces: ["Table 3.6 (real demos)", "Table 3.7 (real demos)", "Table 6.3 (real demos)", "Figs 6.3-6.5"]
extractor:
  profile: cpu
  num_classes: 20
  weights: ../weights/c3d_cpu_generic20.safetensors
  layers: [pool5, fc6, fc7, fc8, pool5+fc6, pool5+fc7, pool5+fc8, fc6+fc7, fc6+fc8, fc7+fc8]
analysis:
  metrics: [ari, cosine, pca_ari]
