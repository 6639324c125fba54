extends: ../base/sim.yaml
name: nightly_sim_reach_V
description: "Nightly: reach under shift V at a reduced protocol (3 runs x 6 episodes, 5 methods)."
produces: ["nightly"]
sim:
  # As its committed results were run, before issue 18's rerun: the wide
  # scene and the scripted demonstrator.
  scene: wide
  demo: simulator
  methods: [o2a_pool5, o2a_fc6, baseline_1, baseline_2, oracle]
  task: reach
  shift: V
  runs: 3
  episodes: 6
