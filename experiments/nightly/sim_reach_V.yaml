extends: ../base/sim.yaml
name: nightly_sim_reach_V
description: "Nightly: reach under shift V at a reduced protocol (3 runs x 6 episodes, the 6 methods of base/sim.yaml, the thesis scene, the real demonstration)."
produces: ["nightly"]
sim:
  task: reach
  shift: V
  runs: 3
  episodes: 6
