extends: base/sim.yaml
name: sim_reach_V_baseline1
description: |
  Baseline-1 on a real ImageNet network, end to end at a reduced protocol
  (3 runs x 10 episodes): reach under V with the reward from EfficientNet-Lite0
  features averaged over the clip (the default frame network), beside the
  oracle. sim_reach_V_baseline1_vgg is the same run with this project's
  self-trained VGG16/8 stand-in; compare their Pearson r with the oracle.
produces: ["Baseline-1 on ImageNet EfficientNet-Lite0 (reduced)"]
sim:
  # As its committed results were run, before issue 18's rerun: the wide
  # scene and the scripted demonstrator.
  scene: wide
  demo: simulator
  task: reach
  shift: V
  runs: 3
  episodes: 10
  methods: [baseline_1, oracle]
