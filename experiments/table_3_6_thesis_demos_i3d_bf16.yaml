extends: base/thesis_demos.yaml
name: table_3_6_thesis_demos_i3d_bf16
description: |
  table_3_6_thesis_demos_i3d computed in bf16 (oneDNN's bf16 kernels: AMX
  tiles on a CPU with them, avx512_bf16 dot products otherwise, as run.json's
  machine says; activations bf16 between layers) instead of f32: the effect
  of the fast precision on Table 3.6's ARI per tap (and Tables 3.8 / 6.3)
  with the Kinetics-400 I3D on the real thesis demonstrations. Reproduction
  uses f32.
produces: ["Table 3.6 (real demos, I3D Kinetics-400, bf16)"]
extractor:
  arch: i3d
  frames: 16
  size: 224
  layers: [mixed_4f, mixed_5c, logits, mixed_5c+logits]
  backend: onednn
  precision: bf16
analysis:
  metrics: [ari, cosine, pca_ari]
