extends: ../base/sim.yaml
name: nightly_sim_push_V
description: "Nightly: push under shift V at a reduced protocol (3 runs x 6 episodes, the 6 methods of base/sim.yaml, the thesis scene, the real demonstration)."
produces: ["nightly"]
sim:
  task: push
  shift: V
  runs: 3
  episodes: 6
