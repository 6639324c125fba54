extends: ../base/thesis_demos.yaml
name: nightly_table_3_6_synth_lmd
description: "Nightly: Baseline-R pool5 ARI and cosine similarity on SynthLMD (Table 3.6/3.8), 3 clustering seeds."
produces: ["nightly"]
data:
  source: synth_lmd
  classes: [reach, push, reach_push]
extractor:
  weights: random
  weights_seed: 0
  layers: [pool5]
analysis:
  clustering_seeds: 3
