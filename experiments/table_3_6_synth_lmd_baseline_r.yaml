extends: base/thesis_demos.yaml
name: table_3_6_synth_lmd_baseline_r
description: |
  Baseline-R (pool5 of C3D, Table 3.2, with seeded random weights) on
  SynthLMD, the simulator-generated stand-in for LMD (reach, push,
  reach-push; 17 videos each): the Baseline-R row of Table 3.6 and the
  random-weights matrix of Table 3.8. The pre-trained rows are in
  table_3_6_synth_lmd_pretrained.
produces: ["Table 3.6 (Baseline-R)", "Table 3.8 (random)"]
data:
  source: synth_lmd
  classes: [reach, push, reach_push]
extractor:
  weights: random
  weights_seed: 0
  layers: [pool5]
