extends: base/thesis_demos.yaml
name: table_3_6_synth_lmd_pretrained_bf16
description: |
  table_3_6_synth_lmd_pretrained computed in bf16 (oneDNN's bf16 kernels:
  AMX tiles on a CPU with them, avx512_bf16 dot products otherwise, as
  run.json's machine says; activations bf16 between the convolutions, fc
  layers in f32) instead of
  f32: the effect of the fast precision on Table 3.6's ARI per tap with the
  CPU-profile C3D pre-trained by this project on SynthLMD (stand-in for LMD).
  Reproduction uses f32.
produces: ["Table 3.6 (SynthLMD, bf16)"]
data:
  source: synth_lmd
  classes: [reach, push, reach_push]
extractor:
  profile: cpu
  num_classes: 20
  weights: ../weights/c3d_cpu_generic20.safetensors
  layers: [pool5, fc6, fc7, fc8, pool5+fc6, pool5+fc7, pool5+fc8, fc6+fc7, fc6+fc8, fc7+fc8]
  backend: onednn
  precision: bf16
analysis:
  metrics: [ari, cosine, pca_ari]
