extends: base/thesis_demos.yaml
name: table_3_6_synth_lmd_layers
description: |
  Every tap and concatenation of C3D (Tables 3.6 and 3.7), the class cosine
  similarity matrices (Table 3.8), ARI after PCA keeping 70% of the variance
  (Table 6.3) and the PCA projections (Figs 3.9-3.12) on SynthLMD, the
  simulator-generated stand-in for LMD, with the paper profile (Table 3.2)
  and seeded random weights: every row is a random-weights row. The
  pre-trained rows (the CPU profile this project trained) are in
  table_3_6_synth_lmd_pretrained; c3d-pytorch's Sports-1M weights load here
  with `extractor.weights: c3d.pickle` and num_classes 487.
produces: ["Table 3.6", "Table 3.7", "Table 3.8", "Table 6.3", "Figs 3.9-3.12"]
data:
  source: synth_lmd
  classes: [reach, push, reach_push]
extractor:
  weights: random
  weights_seed: 0
  layers: [pool5, fc6, fc7, fc8, pool5+fc6, pool5+fc7, pool5+fc8, fc6+fc7, fc6+fc8, fc7+fc8]
analysis:
  metrics: [ari, cosine, pca_ari]
