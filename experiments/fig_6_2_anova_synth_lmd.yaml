extends: base/thesis_demos.yaml
name: fig_6_2_anova_synth_lmd
description: |
  Appendix 6.3, Fig 6.2: ANOVA F-value feature selection fitted on a
  supplementary two-class set (move vs displace, 10 videos each; the
  generated stand-in synth-lmd-sup), then K-means ARI on SynthLMD with the
  top 20/40/60/80/100% of pool5 and fc6 features. Seeded random weights (no
  pre-trained weights exist yet).
produces: ["Fig 6.2"]
data:
  source: synth_lmd
  classes: [reach, push, reach_push]
extractor:
  weights: random
  weights_seed: 0
  layers: [pool5, fc6]
analysis:
  metrics: [ari, anova_ari]
  anova_fractions: [0.2, 0.4, 0.6, 0.8, 1.0]
