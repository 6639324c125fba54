extends: base/sim.yaml
kind: graded
description: "§4.3.7, Figs 4.18-4.19: rewards of 5 reach-push clips of graded completion against one demonstration (learning domain under the viewpoint shift V)."
produces: ["Fig 4.18", "Fig 4.19"]
sim:
  # As its committed results were run, before issue 18's rerun: the wide
  # scene and the scripted demonstrator.
  scene: wide
  demo: simulator
  methods: [o2a_pool5, o2a_fc6, baseline_1, baseline_2, oracle]
  task: reach_push
  shift: V
  extents: [0.2, 0.4, 0.6, 0.8, 1.0]
