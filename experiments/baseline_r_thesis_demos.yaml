extends: base/thesis_demos.yaml
name: baseline_r_thesis_demos
description: |
  Baseline-R (pool5 of C3D with seeded random weights) on the real thesis
  demonstrations, reach vs push: the Baseline-R row of Table 3.6 and the
  random-weights matrix of Table 3.8, on real data (9 videos, 2 classes)
  rather than LMD (51 videos, 3 classes).
produces: ["Table 3.6 (Baseline-R)", "Table 3.8 (random)"]
extractor:
  weights: random
  weights_seed: 0
  layers: [pool5]
