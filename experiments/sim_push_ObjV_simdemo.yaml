extends: base/sim.yaml
name: sim_push_ObjV_simdemo
description: "sim_push_ObjV learning from the simulator's scripted demonstrator, recorded in the demonstration domain of the thesis scene, instead of the thesis's real demonstration."
produces: ["Table 4.5 (simulated demonstration)", "Fig 4.7 (simulated demonstration)"]
sim:
  task: push
  shift: ObjV
  demo: simulator
